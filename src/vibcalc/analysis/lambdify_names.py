"""The arguments lambdify is given: Dummies renamed as lambdify would rename them, once and in a fixed
order, so that its code does not follow sympy's process-wide Dummy counter.

>>> import sympy as sp
>>> u = [sp.Dummy("u0"), sp.Dummy("u1")]
>>> plain_arguments([u], [u[0] - 2 * u[1]], {})
([[_Dummy_1, _Dummy_0]], [-2*_Dummy_0 + _Dummy_1])
"""

from __future__ import annotations

from typing import Any

import sympy as sp


class Dummy(sp.Symbol):
    """A symbol that sorts, compares and prints as sympy's Dummy of the same name and index (the class's
    name is part of its sort key), and that lambdify does not rename, since it is not one: the
    arguments :func:`lambdify_numeric` names itself."""

    is_Dummy = True
    dummy_index: int

    def __new__(cls, name: str, index: int) -> Dummy:
        obj = sp.Symbol.__xnew__(cls, name)
        obj.dummy_index = index
        return obj

    def _hashable_content(self) -> tuple:
        return (*sp.Symbol._hashable_content(self), self.dummy_index)

    def sort_key(self, order: Any = None) -> tuple:
        return self.class_key(), (2, (self.name, self.dummy_index)), sp.S.One.sort_key(), sp.S.One


def plain_arguments(args: Any, expr: Any, options: dict) -> tuple[Any, Any] | None:
    """Dummy arguments (a list of them, or one such list) and ``expr`` renamed as lambdify would rename
    them, to arguments it leaves alone, or None. lambdify renames each Dummy argument to a new Dummy
    (a Symbol of that name for a lone expression), one pass through ``expr`` per argument, named by
    sympy's process-wide counter: the printed terms follow the names, so the code's roundings followed
    what ran before (``Dummy_99`` sorts after ``Dummy_100``). Here: one pass, the same kind of symbol
    in lambdify's order with fixed names (the k-th it would make is ``Dummy_<k>``, all of one width),
    and the counter advanced as lambdify would, so the later Dummies keep their names. None (lambdify
    renames) where another symbol is in ``expr``, or with ``cse``."""
    from sympy.core.sorting import ordered

    if options.get("cse") or not isinstance(args, list | tuple):
        return None
    nested = len(args) == 1 and isinstance(args[0], list | tuple)
    inner = args[0] if nested else args
    if not inner or not all(isinstance(a, sp.Dummy) for a in inner) or len(set(inner)) != len(inner):
        return None
    leaves = list(sp.flatten(expr)) if isinstance(expr, list | tuple) else [expr]
    if not all(isinstance(e, sp.Basic) or type(e) in (int, float) for e in leaves):
        return None
    known = set(inner)
    if any(isinstance(e, sp.Basic) and not e.free_symbols <= known for e in leaves):
        return None
    made = [a for a, _ in reversed(list(ordered(zip(inner, range(len(inner))))))]
    width = len(str(len(made) - 1))
    if isinstance(expr, sp.Expr):  # lambdify's uniquely_named_symbol: a Symbol named as the Dummy
        plain = {a: sp.Symbol(f"Dummy_{k:0{width}d}") for k, a in enumerate(made)}
    else:
        plain = {a: Dummy(f"Dummy_{k:0{width}d}", k) for k, a in enumerate(made)}
    for _ in made:
        sp.Dummy()  # the counter where lambdify's renaming leaves it
    renamed = [plain[a] for a in inner]
    expr = _renamed_nested(expr, plain) if isinstance(expr, list | tuple) else expr.xreplace(plain)
    return ([renamed] if nested else renamed), expr


def _renamed_nested(expr: Any, mapping: dict) -> Any:
    """``expr`` (nested lists or tuples) with ``mapping`` applied to each entry."""
    if isinstance(expr, list | tuple):
        return type(expr)(_renamed_nested(e, mapping) for e in expr)
    return expr.xreplace(mapping) if hasattr(expr, "xreplace") else expr
