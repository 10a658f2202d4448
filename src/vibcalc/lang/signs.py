"""A coordinate's declared sign or bound (``coordinates: r > 0``), read from the syntax tree.

The bound is a real number, so that the equilibria can be checked against it and its sign can decide sympy's
sign of the coordinate (:attr:`vibcalc.model.CoordinateRange.assumptions`); the equilibria outside are set
aside by :mod:`vibcalc.analysis.equilibria.ranges`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import codes
from vibcalc.lang import nodes as syn

if TYPE_CHECKING:
    from vibcalc.lang.draft import Draft


def names_in(node) -> list[syn.Name]:
    """The names an expression of the syntax tree reads, in order.

    >>> from vibcalc.errors import Span
    >>> at = Span(1, 1, 2)
    >>> [n.id for n in names_in(syn.BinOp(at, "*", syn.Number(at, "2"), syn.Name(at, "k")))]
    ['k']
    """
    if isinstance(node, syn.Name):
        return [node]
    children: tuple = ()
    if isinstance(node, syn.BinOp):
        children = (node.left, node.right)
    elif isinstance(node, syn.Neg | syn.Derivative | syn.Component):
        children = (node.operand,)
    elif isinstance(node, syn.Call):
        children = node.args
    elif isinstance(node, syn.Vector):
        children = node.items
    return [name for child in children for name in names_in(child)]


def coordinate_range(draft: Draft, item: syn.Ranged, listed: set[str]) -> m.CoordinateRange:
    """``r > 0``: the side of a number the coordinate is declared to stay on. The bound is a real number
    (a parameter's value may be in it): the equilibria are checked against it, and its sign decides sympy's
    sign of the coordinate."""
    for name in names_in(item.bound):
        entry = draft.names.get(name.id)
        kind = entry.kind if entry is not None else None
        if kind == "coordinate" or name.id in listed or (entry is None and name.id in draft.declared_later):
            what = (
                "a coordinate"
                if kind == "coordinate" or name.id in listed
                else f"defined on line {draft.declared_later[name.id].line}, so it has no value here"
            )
            raise draft.error(
                f"the bound of '{item.id}' must be a number, and '{name.id}' is {what}",
                name.span,
                hint=f"write a number, e.g. 'coordinates: {item.id} > 0'; a parameter in a bound needs its value "
                "on a 'parameters:' line above the coordinates",
                code=codes.NOT_REAL,
            )
    value = draft.expr(item.bound)
    if isinstance(value, m.Vec):
        raise draft.error(
            f"the bound of '{item.id}' is a point or vector, not a number",
            item.bound.span,
            hint=f"a coordinate's bound is a number: coordinates: {item.id} > 0",
            code=codes.WRONG_KIND,
        )
    bound = value.xreplace({p.symbol: p.value for p in draft.parameters if p.value is not None})
    if bound.free_symbols:
        names = ", ".join(sorted(f"'{s_}'" for s_ in bound.free_symbols))
        raise draft.error(
            f"the bound of '{item.id}' must be a number, and {sp.sstr(value)} is not: {names} has no value, "
            f"so which side of it {item.id} stays on cannot be checked",
            item.bound.span,
            hint=f"write a number, e.g. 'coordinates: {item.id} > 0', or give the parameter a value "
            "on a 'parameters:' line above this one",
            code=codes.NOT_REAL,
        )
    if not (bound.is_extended_real and bound.is_finite):
        raise draft.error(
            f"the bound of '{item.id}' must be a real number, not {sp.sstr(bound)}",
            item.bound.span,
            hint=f"e.g. 'coordinates: {item.id} > 0'",
            code=codes.NOT_REAL,
        )
    return m.CoordinateRange(item.id, item.relation, bound, item.span)
