"""Tests on an expression alone that prove sympy's ``simplify`` or ``trigsimp`` would return it as it is, so
that the call (15-40 ms each) is not made: each is checked against sympy by hypothesis and on every such
expression of the bundled problems (tests/test_tidy_memo.py)."""

from __future__ import annotations

from typing import Any

import sympy as sp


def left_by_trigsimp(expanded: sp.Expr) -> bool:
    """Whether ``expanded`` is one term that ``trigsimp`` returns as it is: a rational times symbols to integer
    powers (:func:`plain_monomial`) times one sine or cosine, or its square, or sines and cosines to the first
    power of angles that no sum or multiple formula relates (their parts beside a rational all different), each
    angle a product of symbols and coordinates with a rational (Ωt, θ): a shaken pendulum's
    Ω²a²m sin²Ωt/2 and −Ωalm sin θ sin Ωt, at 15-40 ms a trigsimp.

    >>> W, t, a, m = sp.symbols("Omega t a m")
    >>> left_by_trigsimp(-W*a*m*sp.sin(a)*sp.sin(W*t)), left_by_trigsimp(m*sp.sin(t)*sp.cos(2*t))
    (True, False)
    """
    if not isinstance(expanded, sp.Expr) or expanded.is_Add:
        return False
    trig = [f for f in sp.Mul.make_args(expanded) if f.has(sp.sin, sp.cos)]
    if not trig or not plain_monomial(sp.Mul(*[f for f in sp.Mul.make_args(expanded) if f not in trig])):
        return False
    bases = [f.base if f.is_Pow else f for f in trig]
    powers = [f.exp if f.is_Pow else sp.S.One for f in trig]
    if not all(isinstance(b, (sp.sin, sp.cos)) and b.args[0].free_symbols and plain_angle(b.args[0]) for b in bases):
        return False
    if len(trig) == 1:
        return powers[0] in (sp.S.One, sp.Integer(2))
    parts = [b.args[0].as_coeff_Mul()[1] for b in bases]
    return all(p is sp.S.One for p in powers) and len(set(parts)) == len(parts)


def plain_monomial(expr: Any) -> bool:
    """Whether ``expr`` is a rational times symbols to integer powers (−3Ωmr²/2, g/l): ``simplify`` and
    ``trigsimp`` return such a product as it is.

    >>> m, r, t = sp.symbols("m r t")
    >>> plain_monomial(-3 * m * r**2 / 2), plain_monomial(m * sp.sin(t)), plain_monomial(m + r)
    (True, False, False)
    """
    return isinstance(expr, sp.Expr) and all(plain_factor(f) for f in sp.Mul.make_args(expr))


def plain_factor(factor: sp.Expr) -> bool:
    """A rational, a symbol, or a symbol to an integer power."""
    return bool(
        factor.is_Rational or factor.is_Symbol or (factor.is_Pow and factor.base.is_Symbol and factor.exp.is_Integer)
    )


def plain_angle(angle: sp.Expr) -> bool:
    """A symbol, a coordinate q(t), or a rational times a product of them (Ωt)."""
    from sympy.core.function import AppliedUndef

    return all(f.is_Rational or f.is_Symbol or isinstance(f, AppliedUndef) for f in sp.Mul.make_args(angle))
