"""The order of symbolic roots ω²: by value where sympy can prove it for the parameters' assumptions."""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.runtime.deadline import Deadline

_POLYNOMIAL_OPS = 400  # a longer polynomial is not tried (a count of operations, never a time)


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
        if form.is_positive or proved_positive(form):
            return 1
        if form.is_negative or proved_positive(-form):
            return -1
    return None


def proved_positive(expr: Any) -> bool:
    """Whether ``expr`` is provably > 0 for every positive value of its symbols, by its structure: a product
    or a real power of proved-positive factors, or a polynomial that is a sum of squares and positive terms
    (:func:`positive_polynomial`) — the discriminant under the two roots (A ∓ √D)/B of a cart-pendulum,
    where sympy's own ``is_positive`` cannot tell. False means "not proved", never "not positive".

    >>> g, k, l, M, m = sp.symbols("g k l M m", positive=True)
    >>> proved_positive(sp.sqrt(sp.expand((g * (M + m) + k * l) ** 2 - 4 * M * g * k * l)) / (M * l))
    True
    """
    if expr.is_positive:
        return True
    if expr.is_Mul:
        return all(proved_positive(f) for f in expr.args)
    if expr.is_Pow and expr.exp.is_real:
        return proved_positive(expr.base)
    if expr.is_Add:
        return positive_polynomial(expr)
    return False


def positive_polynomial(expr: Any) -> bool:
    """Whether a polynomial in positive symbols is provably > 0: each negative term −c·u·v is absorbed by
    two positive terms a·u² and b·v² with 4ab ≥ c² (a·u² − c·u·v + b·v² = (√a·u − √b·v)² + … ≥ 0), taken
    greedily, and what is left has only positive coefficients, at least one (every monomial of positive
    symbols is > 0). A sufficient test, never a guess: False when it cannot show it.

    >>> x, y = sp.symbols("x y", positive=True)
    >>> positive_polynomial(x**2 - 2 * x * y + y**2 + x), positive_polynomial(x**2 - 3 * x * y + y**2)
    (True, False)
    """
    symbols = sorted(expr.free_symbols, key=str)
    if not symbols or not all(s.is_positive for s in symbols) or sp.count_ops(expr) > _POLYNOMIAL_OPS:
        return False
    try:
        poly = sp.Poly(sp.expand(expr), *symbols)
    except sp.PolynomialError:
        return False
    terms = {monomial: coefficient for monomial, coefficient in poly.terms()}
    if not all(c.is_Rational for c in terms.values()):
        return False
    for monomial, c in sorted(terms.items()):
        if c >= 0:
            continue
        need = -c  # absorb it: a·u² + b·v² with u·v the monomial, 4ab ≥ need²
        for square_u, a in sorted(terms.items()):
            if a <= 0 or square_u == monomial or any(e % 2 for e in square_u):
                continue
            square_v = tuple(2 * e - eu for e, eu in zip(monomial, square_u))
            if square_v == square_u or any(e < 0 or e % 2 for e in square_v) or terms.get(square_v, 0) <= 0:
                continue
            b = need**2 / (4 * a)  # the least b that a can pair with
            if terms[square_v] >= b:
                terms[square_u], terms[square_v], terms[monomial] = 0, terms[square_v] - b, sp.Integer(0)
                break
        else:
            return False
    return all(c >= 0 for c in terms.values()) and any(c > 0 for c in terms.values())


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
