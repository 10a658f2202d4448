"""The form the working shows an energy, a matrix entry or a coefficient in: the shortest of a few equal
rewritings (the expression itself, factored, cancelled, with sin² + cos² = 1 used), chosen by a rule on the
expression alone, never on time or load; an expression over :data:`SHOWN_FORM_OPS` operations, or with
more than :data:`SHOWN_FORM_FUNCTIONS` sines and cosines, is shown as it is, so the cost is bounded. Remembered: the
same coefficients come back in T, in L and in the matrices.

It finds what the stages' own tidying leaves: K at the equilibrium of a spring between two points,
``g·m·(−g·m/k − l₀)/(g·m/k + l₀)² + g·m/(g·m/k + l₀) + k`` (the Hessian with the equilibrium put in, each
term tidied apart), which is k; a rolling cylinder's M, ``a²·m·sin²α + a²·m·cos²α + a²·m/2``; a spring's
length ``√(r²·sin²θ + r²·cos²θ)``, which is |r|.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import sympy as sp

from vibcalc.lang.operations import count_operations

SHOWN_FORM_OPS = 60
"""The largest expression (sympy's operation count) whose rewritings are tried: factor and cancel of one
this size take milliseconds."""


SHOWN_FORM_FUNCTIONS = 2
"""The most distinct trigonometric functions (sin α, cos(θ₁ − θ₂)) an expression may hold for its rewritings to be
tried: factor and cancel take each as a generator, and their cost grows fast with the count (a 10-link
pendulum's V, g·l·m·(10·cos θ₁ + 9·cos θ₂ + …), is left as it is)."""


@lru_cache(maxsize=4096)
def shown_form(expr: Any) -> Any:
    """``expr`` as the working shows it: equal to it, and the shortest of its rewritings (the first on a tie,
    so an expression already short is kept as it is). Each root's radicand is rewritten so first, whatever
    the size of the whole.

    >>> k, m, g, l = sp.symbols("k m g l", positive=True)
    >>> shown_form(g * m * (-g * m / k - l) / (g * m / k + l) ** 2 + g * m / (g * m / k + l) + k)
    k
    """
    if not isinstance(expr, sp.Expr) or expr.is_Atom:
        return expr
    roots = {p for p in expr.atoms(sp.Pow) if not p.exp.is_Integer and not p.base.is_Atom}
    if roots:
        expr = expr.xreplace({p: _root(shown_form(p.base), p.exp) for p in roots})
    if not _has_sum(expr) or count_operations(expr) > SHOWN_FORM_OPS or len(_functions(expr)) > SHOWN_FORM_FUNCTIONS:
        return expr  # a product of powers and functions: nothing to factor, cancel or add up
    candidates = []  # the expression itself first: it is kept on a tie
    for form in (expr, *_pythagorean(expr)):
        candidates += [form, sp.factor(form), sp.cancel(form)]
    return min(candidates, key=count_operations)


def shown_energy(expr: Any) -> Any:
    """An energy (T, V, L) as the working shows it: still a sum of its terms, each term's coefficient of
    its velocities (its factor free of them) as :func:`shown_form` writes it.

    >>> t, m, R, r = sp.symbols("t m R r"); th = sp.Function("theta")(t)
    >>> shown_energy((3 * R**2 * m / 4 - 3 * R * m * r / 2 + 3 * m * r**2 / 4) * th.diff(t) ** 2)
    3*m*(-R + r)**2*Derivative(theta(t), t)**2/4
    """
    if not isinstance(expr, sp.Expr) or not expr.is_Add:
        return shown_form(expr)
    terms = []
    for term in expr.args:
        factors = sp.Mul.make_args(term)
        motion = [f for f in factors if (f.base if f.is_Pow else f).has(sp.Derivative)]
        rest = [f for f in factors if f not in motion]
        terms.append(shown_form(sp.Mul(*rest)) * sp.Mul(*motion))
    return sp.Add(*terms)


def shown_matrix(matrix: sp.Matrix) -> sp.Matrix:
    """:func:`shown_form` of each entry (a number as it is)."""
    return matrix.applyfunc(lambda e: e if e.is_Number else shown_form(e))


def _root(base: sp.Expr, exponent: sp.Expr) -> sp.Expr:
    """base**exponent, with √(x²) = |x| for a real x: a real symbol, or a coordinate q(t) (every coordinate
    of a problem is a real number: a length, an angle)."""
    from sympy.core.function import AppliedUndef

    if exponent == sp.Rational(1, 2) and base.is_Pow and base.exp == 2:
        x = base.base
        if x.is_extended_real or isinstance(x, AppliedUndef):
            return sp.Abs(x)
    return sp.Pow(base, exponent)


def _pythagorean(expr: sp.Expr) -> list:
    """``expr`` expanded with sin²a = 1 − cos²a for each of its angles, and with cos²a = 1 − sin²a."""
    angles = {f.args[0] for f in expr.atoms(sp.sin, sp.cos)}
    if not angles:
        return []
    return [
        sp.expand(expr.xreplace({old(a) ** 2: 1 - new(a) ** 2 for a in angles}))
        for old, new in ((sp.sin, sp.cos), (sp.cos, sp.sin))
    ]


def _functions(expr: sp.Expr) -> set:
    """The distinct trigonometric functions of ``expr`` (sin α, cos(θ₁ − θ₂)), each a generator of its
    polynomial."""
    return expr.atoms(sp.sin, sp.cos, sp.tan)


def _has_sum(expr: sp.Expr) -> bool:
    """Whether ``expr`` holds a sum other than inside a function's argument (sin(θ₁ − θ₂)) or a root's
    radicand (already rewritten)."""
    if expr.is_Add:
        return True
    if expr.is_Pow:
        return expr.exp.is_Integer and _has_sum(expr.base)
    return expr.is_Mul and any(_has_sum(a) for a in expr.args)
