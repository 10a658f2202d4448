"""Writing an expression of q(t) the way a person would (for the working)."""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.deadline import Deadline, unlimited


def tidy(expr: Any, deadline: Deadline | None = None, budget_ops: int = 300) -> Any:
    """Group ``expr`` by its velocity and acceleration monomials (ẍ, ẋ², ẋθ̇, ...),
    each coefficient simplified on its own.

    Simplifying the small coefficients separately is what keeps a 10-link
    pendulum's equations quick; past the deadline's ``tidy`` share (for the
    whole expression) the remaining coefficients are left expanded.

    >>> t = sp.Symbol("t"); x = sp.Function("x")(t)
    >>> tidy(sp.sin(x)**2 * x.diff(t) + sp.cos(x)**2 * x.diff(t))
    Derivative(x(t), t)
    """
    if not isinstance(expr, sp.Expr) or expr == 0:
        return expr
    deadline = deadline or unlimited()
    groups: dict = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        motion: list = []
        rest: list = []
        for factor in sp.Mul.make_args(term):
            base = factor.base if factor.is_Pow else factor
            (motion if isinstance(base, sp.Derivative) else rest).append(factor)
        groups.setdefault(sp.Mul(*motion), []).append(sp.Mul(*rest))
    end = deadline.remaining() - deadline.shares.tidy
    pieces = []
    for monomial in sorted(groups, key=_motion_order):
        coefficient = sp.Add(*groups[monomial])
        left = deadline.remaining() - end
        if left > 0 and coefficient.has(sp.sin, sp.cos) and coefficient.count_ops() <= budget_ops:
            simplified, ok = deadline.attempt(lambda c=coefficient: sp.expand(sp.trigsimp(c)), share=left)
            if ok and simplified.count_ops() <= coefficient.count_ops():
                coefficient = simplified
        pieces.append(coefficient * monomial)
    return sp.Add(*pieces)


def _motion_order(monomial: sp.Expr) -> tuple:
    """Accelerations first, then velocities, then the rest (as a person writes)."""
    orders = [d.derivative_count for d in monomial.atoms(sp.Derivative)]
    return (-max(orders, default=0), sp.default_sort_key(monomial))
