"""The sign of a stiffness or ω² in symbols, where sympy alone cannot decide it."""

from __future__ import annotations

from typing import Any

import sympy as sp


def real_roots_positive(expr: Any) -> tuple[Any, tuple]:
    """``expr`` with its one square root √B of a real B of unknown sign as a positive symbol, and B (else ``expr``).

    A stiffness or ω² at a real equilibrium is real: where it holds one √B (the stiffness of a pendulum under
    a moment at θ = asin(M0/(m g l)) is m g l √(1 − (M0/(m g l))²)), B ≥ 0 wherever that equilibrium exists
    (B = 0 where two equilibria meet). Its sign is then the sign of the rest; B > 0 is the condition.

    >>> k, c = sp.symbols("k c", positive=True)
    >>> (-k * sp.sqrt(k - c)).is_negative, real_roots_positive(-k * sp.sqrt(k - c))[0].is_negative
    (None, True)
    """
    if not isinstance(expr, sp.Basic):
        return expr, ()
    roots = {}
    for power in expr.atoms(sp.Pow):
        base, exponent = power.as_base_exp()
        if (
            exponent.is_Rational
            and exponent.q == 2
            and base.is_real
            and base.is_nonnegative is None
            and not base.has(sp.Pow(sp.Integer(-1), sp.Rational(1, 2)))
        ):
            roots[power] = (base, exponent.p)
    if len({base for base, _ in roots.values()}) != 1:  # √B₁·√B₂ is real with both B < 0 too: not decided here
        return expr, ()
    named: dict = {}
    swap = {}
    for power, (base, p) in roots.items():
        root = named.setdefault(base, sp.Dummy("r", positive=True))
        swap[power] = root**p
    return expr.xreplace(swap), tuple(named)
