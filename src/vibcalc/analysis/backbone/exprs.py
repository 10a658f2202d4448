"""Numbers as sympy objects for the backbone's expansions, without parsing anything."""

from __future__ import annotations

from typing import Any

import sympy as sp


def as_expr(value: Any) -> sp.Basic:
    """A number or a sympy object as a sympy object; text is refused, never parsed (no sympify).

    >>> as_expr(2) + as_expr(0.5)
    2.50000000000000
    """
    import numbers

    if isinstance(value, sp.Basic):
        return value
    if isinstance(value, numbers.Integral):
        return sp.Integer(int(value))
    if isinstance(value, numbers.Rational):
        return sp.Rational(int(value.numerator), int(value.denominator))
    if isinstance(value, numbers.Real):
        return sp.Float(float(value))
    if isinstance(value, numbers.Complex):
        return sp.Float(value.real) + sp.I * sp.Float(value.imag)
    raise TypeError(f"not a number or a sympy object: {type(value).__name__}")
