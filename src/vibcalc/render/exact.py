"""Expression strings that read back exactly (the JSON ``expr`` fields, docs/json.md).

sympy's own ``str`` does not round-trip: read back with ``sympify``, a symbol
``E`` becomes Euler's number, ``I`` the imaginary unit, ``beta`` a function,
``lambda`` a syntax error, and ``preview`` runs LaTeX. Here every symbol and
coordinate is printed under a *key*: its own name when that is safe (a Python
identifier, not a keyword, not a name sympy defines, unchanged by Unicode
normalisation), else the name with ``_`` appended until it is unique. The
document's ``symbols`` table maps each key back to the name and assumptions,
so a reader rebuilds the very same objects and hands them to sympy's parser as
its ``local_dict`` (the recipe is in docs/json.md; vibcalc itself never parses).

Floats are printed as ``Float('…', precision=…)`` so they keep every bit.
"""

from __future__ import annotations

import keyword
import unicodedata
from collections.abc import Callable, Iterable
from contextvars import ContextVar
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.precedence import precedence
from sympy.printing.str import StrPrinter

from vibcalc.render.term_order import ordered_terms

_PENDING: ContextVar[list | None] = ContextVar("vibcalc_pending_expressions", default=None)
_TOKEN = "\x00vibcalc-expr-{}\x00"  # a placeholder no printed expression contains


def _safe(key: str) -> bool:
    return (
        key.isidentifier()
        and not keyword.iskeyword(key)
        and unicodedata.normalize("NFKC", key) == key
        and not hasattr(sp, key)  # E, I, N, S, beta, preview, sqrt, Integer...: what the reader's namespace holds
    )


def _atoms(expr) -> Iterable:
    if isinstance(expr, sp.Basic):
        yield from expr.atoms(sp.Symbol)
        for applied in expr.atoms(AppliedUndef):
            yield applied.func


def _assumptions(obj) -> dict[str, bool]:
    # the assumptions the object was made with (what Symbol(name, **them) needs), not their consequences
    given = obj._assumptions_orig if isinstance(obj, sp.Symbol) else getattr(obj, "_kwargs", None)
    return {k: bool(v) for k, v in sorted((given or {}).items()) if v is not None}


def symbol_table(expressions: Iterable) -> tuple[dict, dict[str, dict]]:
    """``(object -> key, key -> {"name", "kind", "assumptions"})`` for every symbol and
    undefined function (a coordinate) in ``expressions``."""
    objects = {obj for expr in expressions for obj in _atoms(expr)}
    names = {str(obj.name) if isinstance(obj, sp.Symbol) else obj.__name__ for obj in objects}
    keys: dict = {}
    table: dict[str, dict] = {}
    used: set[str] = set()
    for obj in sorted(objects, key=lambda o: (_name(o), isinstance(o, sp.Symbol), str(_assumptions(o)))):
        name = _name(obj)
        key = name if name.isidentifier() else "_" + "".join(c if (c.isalnum() or c == "_") else "_" for c in name)
        while not _safe(key) or key in used or (key != name and key in names):
            key += "_"
        used.add(key)
        keys[obj] = key
        table[key] = {
            "name": name,
            "kind": "symbol" if isinstance(obj, sp.Symbol) else "function",
            "assumptions": _assumptions(obj),
        }
    return keys, dict(sorted(table.items()))


def _name(obj) -> str:
    return str(obj.name) if isinstance(obj, sp.Symbol) else str(obj.__name__)


class _ExactPrinter(StrPrinter):
    def __init__(self, keys: dict) -> None:
        super().__init__({"order": None})
        self.keys = keys

    def _as_ordered_terms(self, expr, order=None):
        return ordered_terms(expr) if (order or self.order) is None else super()._as_ordered_terms(expr, order)

    def _print(self, expr, **kwargs) -> str:
        # before the printer's dispatch on the class's name: a coordinate's class is
        # named after it, so a coordinate called "Add" would be printed as a sum
        if isinstance(expr, AppliedUndef):
            return f"{self.keys[expr.func]}({', '.join(self._print(arg) for arg in expr.args)})"
        if isinstance(expr, sp.Symbol):
            return self.keys[expr]
        if isinstance(expr, sp.Float):  # a subclass (the working's short-printed ShownFloat) reads back as Float
            return sp.srepr(expr if type(expr) is sp.Float else sp.Float._new(expr._mpf_, expr._prec, zero=False))
        if type(expr).__name__ == "ConjugatePair":  # the working's s₁,₂ = a ± bi (steps.conjugate_pair)
            return f"FiniteSet({', '.join(self._print(root) for root in expr.roots.args)})"
        if isinstance(expr, sp.MatrixBase):
            rows = ", ".join("[" + ", ".join(self._print(x) for x in expr.row(i)) + "]" for i in range(expr.rows))
            return f"ImmutableMatrix([{rows}])" if expr.rows else f"zeros({expr.rows}, {expr.cols})"
        if isinstance(expr, sp.Mul) and _coefficient_into_a_sum(expr):
            # 2*g/(3*(R - r)) would read back as 2*g/(3*R - 3*r), another expression: the coefficient apart
            coefficient, rest = expr.as_coeff_Mul()
            return f"({coefficient.p}/{coefficient.q})*{self.parenthesize(rest, 50)}"
        if isinstance(expr, sp.Mul):
            text = super()._print(expr, **kwargs)
            if _number_first(self, expr, text):
                # -(a + b)*x/2 would read back as (-a - b)*x/2 (the reader's number meets the sum alone and is
                # distributed into it): the number last, where it meets the whole product
                coefficient, rest = expr.as_coeff_Mul()
                return f"{self.parenthesize(rest, precedence(expr))}*({coefficient.p}/{coefficient.q})"
            return text
        if isinstance(expr, sp.Equality) and sp.Eq(*expr.args) != expr:
            # an equation sympy would decide (M = [[m]] is False): read back as it stands
            return f"Eq({self._print(expr.lhs)}, {self._print(expr.rhs)}, evaluate=False)"
        return super()._print(expr, **kwargs)


def _number_first(printer: StrPrinter, expr, text: str) -> bool:
    """Whether str() wrote the product ``expr`` (``text``) as -(a + b)*… or 3*(a + b)*…: a rational
    coefficient, then a sum, then more factors. Read back, the coefficient multiplies the sum alone and
    sympy distributes it (−(a + b) is −a − b), another tree than the product's."""
    coefficient, rest = expr.as_coeff_Mul()
    factors = sp.Mul.make_args(rest)
    if not (coefficient.is_Rational and coefficient != 1 and len(factors) > 1):
        return False
    for factor in factors:
        if isinstance(factor, sp.Add):
            inner = f"({printer._print(factor)})"
            for lead in ("-", f"{coefficient.p}*"):
                if text.startswith(lead + inner) and not text[len(lead + inner) :].startswith("**"):
                    return True
    return False


def _coefficient_into_a_sum(expr) -> bool:
    """A product whose fraction coefficient str() would write into a denominator sum's brackets."""
    coefficient, rest = expr.as_coeff_Mul()
    if not (coefficient.is_Rational and coefficient.q != 1):
        return False
    return any(
        isinstance(f, sp.Pow) and f.exp.is_negative and isinstance(f.base, sp.Add) for f in sp.Mul.make_args(rest)
    )


def exact_string(expr, keys: dict | None = None) -> str:
    """``expr`` printed under the keys of a symbol table (its own, if none is given)."""
    if keys is None:
        keys = symbol_table([expr])[0]
    return _ExactPrinter(keys).doprint(expr)


def sympy_string(expr) -> str:
    """The exact string of ``expr``; inside :func:`exact_document`, a placeholder
    that the document's end replaces with it."""
    pending = _PENDING.get()
    if pending is None:
        return exact_string(expr)
    pending.append(expr)
    return _TOKEN.format(len(pending) - 1)


def exact_document(build: Callable[[], Any]) -> tuple[Any, dict[str, dict]]:
    """Run ``build()`` (which renders expressions with :func:`sympy_string`), then print
    every expression under one symbol table for the whole document: ``(document, table)``."""
    pending: list = []
    reset = _PENDING.set(pending)
    try:
        document = build()
    finally:
        _PENDING.reset(reset)
    keys, table = symbol_table(pending)
    printer = _ExactPrinter(keys)
    strings = {_TOKEN.format(i): printer.doprint(expr) for i, expr in enumerate(pending)}

    def fill(value):
        if isinstance(value, str):
            return strings.get(value, value)
        if isinstance(value, dict):
            return {k: fill(v) for k, v in value.items()}
        if isinstance(value, list):
            return [fill(v) for v in value]
        return value

    return fill(document), table
