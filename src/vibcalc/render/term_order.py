"""The order a sum's terms are printed in, found once per sum.

sympy's printers write a sum in the order ``Add.as_ordered_terms()`` gives (each term's monomial in the sum's
generators, then sorted): a 20-link pendulum's equations print 1,350 sums, 400 of them different (the
differences θᵢ − θⱼ inside each sine and cosine come back in every equation), and that order was a third of
the printing. The order depends on the sum alone, so it is remembered as the positions of the sum's own
terms: a sum equal to one seen before gets its own terms back in that order.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any


def ordered_terms(expr: Any) -> list:
    """``expr.as_ordered_terms()``: the same terms (``expr``'s own objects) in the same order.

    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> ordered_terms(y**2 + x + 1) == (y**2 + x + 1).as_ordered_terms()
    True
    """
    positions = _positions(expr) if getattr(expr, "is_Add", False) else None
    if positions is None:
        return list(expr.as_ordered_terms())
    args = expr.args
    return [args[i] for i in positions]


@lru_cache(maxsize=8192)
def _positions(expr: Any) -> tuple[int, ...] | None:
    """Where each of ``expr.as_ordered_terms()`` stands in ``expr.args``; None when a term is not one of
    them (then nothing is remembered to stand in for the terms)."""
    where = {id(arg): i for i, arg in enumerate(expr.args)}
    positions = tuple(where.get(id(term), -1) for term in expr.as_ordered_terms())
    if -1 in positions or len(set(positions)) != len(expr.args):
        return None
    return positions
