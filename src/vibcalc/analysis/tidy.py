"""Closed forms in the shape a textbook prints them (the same values, other forms)."""

from __future__ import annotations

import sympy as sp


def tidy_signs(expr: sp.Expr) -> sp.Expr:
    """A quotient with the minus signs pulled out of its numerator and denominator and their common
    factors taken out, as a textbook prints it: −2g/(−3R + 3r) is 2g/(3(R − r)); the same value.

    >>> g, R, r = sp.symbols("g R r", positive=True)
    >>> tidy_signs(-2*g/(-3*R + 3*r))
    2*g/(3*(R - r))
    """
    if not isinstance(expr, sp.Expr) or expr.is_Number or sp.count_ops(expr) > 200:
        return expr
    numerator, denominator = sp.fraction(sp.factor_terms(expr))
    sign = 1
    if numerator.could_extract_minus_sign():
        numerator, sign = -numerator, -sign
    if denominator.could_extract_minus_sign():
        denominator, sign = -denominator, -sign
    top, top_rest = sp.factor_terms(numerator).as_coeff_Mul()
    bottom, bottom_rest = sp.factor_terms(denominator).as_coeff_Mul()
    tidied = sign * (top / bottom) * top_rest / bottom_rest
    if sp.count_ops(tidied) > sp.count_ops(expr) + 2 or sp.cancel(sp.together(tidied - expr)) != 0:
        return expr  # no tidier, or (never seen) not the same value: the form as it was
    return tidied
