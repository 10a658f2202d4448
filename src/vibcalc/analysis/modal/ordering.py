"""The order of symbolic roots ω²: by value where sympy can prove it for the parameters' assumptions."""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.runtime.deadline import Deadline


def _sign(difference: Any, deadline: Deadline) -> int | None:
    """+1 / −1 when ``difference`` is provably positive / negative, 0 when it is 0, None when undecided."""
    for form in (difference, None):
        if form is None:
            limit = deadline.limits.simplify_ops
            form, ok = deadline.attempt_within(sp.count_ops(difference), limit, sp.factor, difference)
            if not ok:
                return None
        if form == 0:
            return 0
        if form.is_positive:
            return 1
        if form.is_negative:
            return -1
    return None


def order_roots(roots: tuple, deadline: Deadline) -> tuple[tuple, bool]:
    """``roots`` sorted from the smallest, and True; or unchanged and False when some pair's order
    cannot be proved (it then depends on the parameters' values, or sympy could not tell).

    >>> k, m = sp.symbols("k m", positive=True)
    >>> order_roots((2 * k / m, k * (2 - sp.sqrt(2)) / m, k * (2 + sp.sqrt(2)) / m), Deadline())
    ((k*(2 - sqrt(2))/m, 2*k/m, k*(sqrt(2) + 2)/m), True)
    >>> k1, k2 = sp.symbols("k1 k2", positive=True)
    >>> order_roots((k1 / m, k2 / m), Deadline())[1]
    False
    """
    ordered: list = []
    for root in roots:  # insertion: every comparison must be decided
        place = len(ordered)
        for i, other in enumerate(ordered):
            sign = _sign(sp.expand(root - other), deadline)
            if sign is None:
                return tuple(roots), False
            if sign < 0:
                place = i
                break
        ordered.insert(place, root)
    # insertion stopped at the first larger root: check the rest of the order is proved too
    for a, b in zip(ordered, ordered[1:]):
        sign = _sign(sp.expand(b - a), deadline)
        if sign is None or sign < 0:
            return tuple(roots), False
    return tuple(ordered), True
