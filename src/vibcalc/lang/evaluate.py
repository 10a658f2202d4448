"""Evaluate expressions of the problem language into sympy expressions or points.

Only whitelisted sympy constructors are called (the operator table and the
function tables below); user text is never handed to ``sympify`` or ``eval``.
Every value is bounded as it is built (number sizes, exponents, expression
size and depth), as pint's ``pint_eval`` bounds its operators, so no input
can make the builder hang or recurse past Python's limit. The bounds are
documented in docs/format.md ("Limits").

Why it is over 400 lines: it is one job, the name table and the evaluation of
every kind of expression node, and each node's bound is checked where its
value is built; the typed wrappers are already in :mod:`vibcalc.lang.typed`.
"""

from __future__ import annotations

import difflib
import math
import re
from fractions import Fraction

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import ModelError, ProblemWarning, Source, Span, codes
from vibcalc.lang import nodes as syn
from vibcalc.lang.bounds import MAX_EXPONENT, MAX_NUMBER_DIGITS, MAX_RESULT_DIGITS, nodes_allowed, too_large
from vibcalc.lang.functions import (
    ALL_FUNCTIONS,
    AXES,
    GEOMETRY_FUNCTIONS,
    SCALAR_FUNCTIONS,
    TWO_ARGUMENT_FUNCTIONS,
)
from vibcalc.lang.sums import with_term

TIME = sp.Symbol("t")

RESERVED = {"O": "the origin", "t": "time", "pi": "the number π"}


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _describe(value) -> str:
    return "a point or vector" if isinstance(value, m.Vec) else "a number"


def parameter_symbol(name: str, value=None) -> sp.Symbol:
    """A parameter's symbol. Without a value it is taken as positive (masses,
    lengths, stiffnesses), which lets sympy simplify √(k²) to k; with a value,
    the sign of the value decides, so symbolic work stays true for it."""
    if value is None or value > 0:
        return sp.Symbol(name, positive=True)
    if value < 0:
        return sp.Symbol(name, negative=True)
    return sp.Symbol(name, real=True)


class _Entry:
    __slots__ = ("kind", "span", "value")

    def __init__(self, kind: str, value, span: Span):
        self.kind = kind  # coordinate, parameter, let, point
        self.value = value
        self.span = span


class NameTable:
    """The name table: what is declared, of which kind and where, and the errors that name it."""

    def __init__(self, source: Source):
        self.source = source
        self.names: dict[str, _Entry] = {}
        self.declared_later: dict[str, Span] = {}
        self.coordinates: list[m.Coordinate] = []
        self.dimension: int | None = None
        self.dimension_span: Span | None = None
        self.warnings: list[ProblemWarning] = []
        self.used_parameters: set[str] = set()  # the parameters some expression has read
        self._within_bounds: dict = {}  # subexpressions found within the bounds: (nodes, height), bounds.too_large
        self._found_real: set = set()  # subexpressions whose constant parts were all found real (typed.check_real)
        # subexpressions found without a velocity, without t (typed.check_dependence)
        self._without: dict = {"velocity": set(), "time": set()}

    # ---------------------------------------------------------------- errors
    def error(self, message: str, span: Span | None, **kw) -> ModelError:
        return ModelError(message, span, source=self.source, **kw)

    # ----------------------------------------------------------------- names
    def declare(self, name: str, span: Span, kind: str, value) -> None:
        if name in RESERVED:
            raise self.error(
                f"'{name}' is predefined ({RESERVED[name]}) and cannot be redefined",
                span,
                hint="choose another name",
                code=codes.NAME,
            )
        if name in ALL_FUNCTIONS:
            raise self.error(
                f"'{name}' is the name of a function and cannot be redefined",
                span,
                hint="choose another name",
                code=codes.NAME,
            )
        if name in self.names:
            first = self.names[name]
            raise self.error(
                f"'{name}' is declared twice",
                span,
                hint=f"it is already a {first.kind} on line {first.span.line}",
                code=codes.NAME,
            )
        self.names[name] = _Entry(kind, value, span)

    def undefined(self, name: str, span: Span) -> ModelError:
        if name in self.declared_later:
            line = self.declared_later[name].line
            return self.error(
                f"'{name}' is used before it is defined",
                span,
                hint=f"it is defined on line {line}; move that line up",
                code=codes.NAME,
            )
        dotted = re.fullmatch(r"(\w+?)_?(d?dot)", name)
        if dotted and dotted.group(1) in self.names and self.names[dotted.group(1)].kind == "coordinate":
            base, primes = dotted.group(1), "'" * (len(dotted.group(2)) - 2)
            return self.error(
                f"undefined name '{name}'",
                span,
                hint=f"time derivatives are written with a prime: {base}{primes}"
                + (f" (and {base}'' for the acceleration)" if len(primes) == 1 else ""),
                code=codes.NAME,
            )
        candidates = list(self.names) + list(RESERVED)
        close = difflib.get_close_matches(name, candidates, n=1, cutoff=0.5)
        if close:
            hint = f"did you mean '{close[0]}'?"
        else:
            hint = "declare it in 'parameters:' or 'coordinates:', or define it with 'let' or 'point'"
        return self.error(f"undefined name '{name}'", span, hint=hint, code=codes.NAME)


class Evaluator(NameTable):
    """The evaluation of syntax nodes against the name table."""

    # ----------------------------------------------------------- expressions
    def number(self, node: syn.Number):
        digits = node.text.lower().split("e")[0].replace(".", "").lstrip("0")
        exponent = int(node.text.lower().split("e")[1]) if "e" in node.text.lower() else 0
        if len(digits) > MAX_NUMBER_DIGITS or abs(exponent) > 300:
            raise self.error(
                "number is too large or too precise",
                node.span,
                hint=f"at most {MAX_NUMBER_DIGITS} digits and exponents up to e300",
                code=codes.TOO_LARGE,
            )
        value = Fraction(node.text)
        return sp.Rational(value.numerator, value.denominator)

    def expr(self, node):
        """Evaluate a syntax node to a sympy expression or a :class:`Vec`, within the bounds."""
        method = getattr(self, "_expr_" + type(node).__name__)
        value = method(node)
        if not isinstance(node, (syn.Name, syn.Number)):
            self.bound(value, node)
        return value

    def bound(self, value, node) -> None:
        """Refuse values too large to work with (see :func:`vibcalc.lang.bounds.too_large`)."""
        parts = value.components if isinstance(value, m.Vec) else (value,)
        problem = too_large(parts, nodes_allowed(len(self.coordinates)), self._within_bounds)
        if problem is not None:
            message, hint = problem
            raise self.error(message, node.span, hint=hint, code=codes.TOO_LARGE)

    def _expr_Number(self, node):
        return self.number(node)

    def _expr_Name(self, node: syn.Name):
        name = node.id
        if name == "pi":
            return sp.pi
        if name == "t":
            return TIME
        if name == "O":
            return m.Vec(())
        entry = self.names.get(name)
        if entry is None:
            if name in ALL_FUNCTIONS:
                raise self.error(
                    f"'{name}' is a function and needs arguments",
                    node.span,
                    hint=f"write {name}(...)",
                    code=codes.NAME,
                )
            raise self.undefined(name, node.span)
        if entry.kind == "parameter":
            self.used_parameters.add(name)
        return entry.value

    def _expr_Vector(self, node: syn.Vector):
        items = []
        for item in node.items:
            value = self.expr(item)
            if isinstance(value, m.Vec):
                raise self.error(
                    "a component of a vector must be a number, not a point",
                    item.span,
                    hint="write points as (x, y) with scalar components",
                    code=codes.WRONG_KIND,
                )
            items.append(value)
        if len(items) > 3:
            raise self.error(f"a point has 2 or 3 components, not {len(items)}", node.span, code=codes.WRONG_KIND)
        return m.Vec(tuple(items))

    def _expr_Neg(self, node: syn.Neg):
        value = self.expr(node.operand)
        if isinstance(value, m.Vec):
            return m.Vec(tuple(-c for c in value.components))
        return -value

    def _combine_vectors(self, node, left: m.Vec, right: m.Vec, sign: int) -> m.Vec:
        if not left.components:
            return right if sign > 0 else m.Vec(tuple(-c for c in right.components))
        if not right.components:
            return left
        if len(left.components) != len(right.components):
            raise self.error(
                f"cannot combine a {len(left.components)}-D and a {len(right.components)}-D vector",
                node.span,
                hint="all points of a problem are either 2-D or 3-D",
                code=codes.WRONG_KIND,
            )
        # with_term: a point built link by link (P[i-1] + ...) puts the new term in place, not its i terms re-sorted
        return m.Vec(tuple(with_term(a, sign * b) for a, b in zip(left.components, right.components)))

    def _expr_BinOp(self, node: syn.BinOp):
        left = self.expr(node.left)
        right = self.expr(node.right)
        lvec, rvec = isinstance(left, m.Vec), isinstance(right, m.Vec)
        op = node.op
        if op in "+-":
            if lvec and rvec:
                return self._combine_vectors(node, left, right, 1 if op == "+" else -1)
            if lvec or rvec:
                raise self.error(
                    f"cannot {'add' if op == '+' else 'subtract'} {_describe(left)} and {_describe(right)}",
                    node.span,
                    hint="use P.x, P.y or P.z for a point's components",
                    code=codes.WRONG_KIND,
                )
            if isinstance(left, sp.Expr) and isinstance(right, sp.Expr):  # a − b is sympy's Add(a, −b), unflattened
                return with_term(left, right if op == "+" else -right)
            return left + right if op == "+" else left - right
        if op == "*":
            if lvec and rvec:
                raise self.error("cannot multiply two vectors", node.span, hint="use dot(u, v)", code=codes.WRONG_KIND)
            if lvec:
                return m.Vec(tuple(c * right for c in left.components))
            if rvec:
                return m.Vec(tuple(left * c for c in right.components))
            return left * right
        if op == "/":
            if rvec:
                raise self.error("cannot divide by a vector", node.right.span, code=codes.WRONG_KIND)
            if right == 0:
                raise self.error("division by zero", node.right.span, code=codes.NOT_REAL)
            if lvec:
                return m.Vec(tuple(c / right for c in left.components))
            return left / right
        # power
        if lvec or rvec:
            raise self.error(
                "cannot raise a vector to a power, or by one",
                node.span,
                hint="use norm(v)^2 or dot(v, v)",
                code=codes.WRONG_KIND,
            )
        return self.power(node, left, right)

    def power(self, node: syn.BinOp, base, exponent):
        if exponent.is_number:
            value = complex(exponent.evalf(20))
            if abs(value) > MAX_EXPONENT:
                raise self.error(
                    f"exponent is too large (|exponent| ≤ {MAX_EXPONENT})",
                    node.right.span,
                    hint="vibcalc bounds powers so that an expression cannot hang it",
                    code=codes.TOO_LARGE,
                )
            if base.is_number and base != 0:
                size = abs(value.real) * abs(math.log10(abs(complex(base.evalf(20)))) or 1)
                if size > MAX_RESULT_DIGITS:
                    raise self.error(
                        "this power is too large to compute",
                        node.span,
                        hint=f"results are bounded to about 10^{MAX_RESULT_DIGITS}",
                        code=codes.TOO_LARGE,
                    )
            if base == 0 and value.real < 0:
                raise self.error("division by zero (0 to a negative power)", node.span, code=codes.NOT_REAL)
        return sp.Pow(base, exponent)

    def _expr_Call(self, node: syn.Call):
        name = node.func
        entry = self.names.get(name)
        if entry is not None and entry.kind == "member":  # b(a): the member's displacement at x = a
            return self.member_point(node)
        args = [self.expr(a) for a in node.args]
        wanted = (
            1 if name in SCALAR_FUNCTIONS else 2 if name in TWO_ARGUMENT_FUNCTIONS else GEOMETRY_FUNCTIONS.get(name)
        )
        if wanted is None:
            close = difflib.get_close_matches(name, sorted(ALL_FUNCTIONS), n=1, cutoff=0.5)
            if name in ("diff", "d", "der", "derivative", "Derivative", "ddt", "dt"):
                hint = "time derivatives are written with a prime: x' for dx/dt, x'' for the second derivative"
            elif name in self.names:
                hint = "multiplication is written with '*': " + f"{name}*(...)"
            elif name in self.declared_later:
                hint = (
                    f"'{name}' is declared on line {self.declared_later[name].line}: a member's line comes before "
                    f"the springs that name its points ({name}(a))"
                )
            elif close:
                hint = f"did you mean '{close[0]}'?"
            else:
                hint = "functions: " + ", ".join(sorted(ALL_FUNCTIONS))
            raise self.error(f"unknown function '{name}'", node.func_span, hint=hint, code=codes.FUNCTION)
        if len(args) != wanted:
            raise self.error(
                f"{name}() takes {_plural(wanted, 'argument')}, not {len(args)}",
                node.span,
                code=codes.FUNCTION,
            )
        if name in GEOMETRY_FUNCTIONS:
            return self.geometry(node, name, args)
        for arg, arg_node in zip(args, node.args):
            if isinstance(arg, m.Vec):
                raise self.error(
                    f"{name}() takes numbers, not a point or vector",
                    arg_node.span,
                    hint="use norm(v) or dist(A, B) for lengths",
                    code=codes.WRONG_KIND,
                )
        if name in SCALAR_FUNCTIONS:
            if name in ("sin", "cos", "tan"):
                self.check_radians(node)
            if name == "log" and args[0] == 0:
                raise self.error("log(0) is undefined", node.span, code=codes.NOT_REAL)
            return SCALAR_FUNCTIONS[name](args[0])
        return TWO_ARGUMENT_FUNCTIONS[name](*args)

    def member_point(self, node: syn.Call):
        """``b(a)``, a point of a continuous member (the language's member statements build it)."""
        raise self.error(f"'{node.func}' is not a function", node.func_span, code=codes.FUNCTION)

    def check_radians(self, node: syn.Call) -> None:
        """``sin(30)``: a bare number beyond a turn is most likely meant in degrees."""
        arg = node.args[0]
        sign = 1
        if isinstance(arg, syn.Neg):
            sign, arg = -1, arg.operand
        if isinstance(arg, syn.Number):
            value = sign * self.number(arg)
            if abs(value) > 2 * sp.pi:
                self.warn(
                    f"{node.func}({sp.sstr(value)}): the argument is in radians ({sp.sstr(value)} rad is "
                    f"{float(abs(value) / (2 * sp.pi)):.1f} turns)",
                    node.span,
                    f"for {sp.sstr(value)}° write {node.func}({sp.sstr(value * sp.pi / 180)}), or name the angle: "
                    f"'parameters: alpha = {sp.sstr(value)} deg'",
                    code=codes.DEGREES,
                )

    def warn(self, message: str, span: Span, hint: str, code: str = codes.GRAVITY_UNUSED) -> None:
        warning = ProblemWarning(message, span, hint=hint, source=self.source, code=code)
        if not any(w.message == message and w.span == span for w in self.warnings):  # a value may be read twice
            self.warnings.append(warning)

    def geometry(self, node: syn.Call, name: str, args):
        for arg, arg_node in zip(args, node.args):
            if not isinstance(arg, m.Vec):
                raise self.error(
                    f"{name}() takes points or vectors, not a number",
                    arg_node.span,
                    hint="a point is written (x, y) or named with 'point'",
                    code=codes.WRONG_KIND,
                )
        if name == "norm":
            return sp.sqrt(sum(c**2 for c in args[0].components))
        if name == "dist":
            diff = self._combine_vectors(node, args[1], args[0], -1)
            return sp.sqrt(sum(c**2 for c in diff.components))
        a, b = args
        if not a.components or not b.components:
            return sp.Integer(0)
        if len(a.components) != len(b.components):
            raise self.error("dot() of vectors of different dimensions", node.span, code=codes.WRONG_KIND)
        return sum(x * y for x, y in zip(a.components, b.components))

    def _expr_Component(self, node: syn.Component):
        value = self.expr(node.operand)
        if not isinstance(value, m.Vec):
            raise self.error(
                f"'.{node.axis}' takes a point or vector, not a number", node.operand.span, code=codes.WRONG_KIND
            )
        if node.axis not in AXES:
            raise self.error(
                f"unknown component '.{node.axis}'",
                node.axis_span,
                hint="components are .x, .y and .z",
                code=codes.FUNCTION,
            )
        index = AXES[node.axis]
        if not value.components:
            return sp.Integer(0)
        if index >= len(value.components):
            raise self.error(
                f"a {len(value.components)}-D point has no '.{node.axis}' component",
                node.axis_span,
                code=codes.WRONG_KIND,
            )
        return value.components[index]

    def _expr_Derivative(self, node: syn.Derivative):
        value = self.expr(node.operand)
        parts = value.components if isinstance(value, m.Vec) else (value,)
        moving = any(p.has(TIME) for p in parts)
        if not moving:
            params = sorted({str(s) for p in parts for s in p.free_symbols})
            if params:
                raise self.error(
                    f"derivative of a parameter ('{params[0]}' is constant in time)",
                    node.span,
                    hint="only coordinates and expressions of them change with time",
                    code=codes.WRONG_KIND,
                )
            raise self.error("derivative of a constant", node.span, code=codes.WRONG_KIND)
        if isinstance(value, m.Vec):
            return m.Vec(tuple(sp.diff(c, TIME, node.order) for c in value.components))
        return sp.diff(value, TIME, node.order)
