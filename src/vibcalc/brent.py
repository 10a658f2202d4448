"""Brent's method for a root of f(x) = 0 between two points where f changes sign, step for step as scipy's
``brentq`` (its C routine ``scipy/optimize/Zeros/brentq.c``): inverse quadratic interpolation, the secant,
or bisection, with the same tests in the same order on the same doubles, so the same root to the last bit.

Why it exists: importing ``scipy.optimize`` loads scipy.linalg, scipy.sparse and its own solvers (≈ 0.3 s of
CPU idle); ``vibcalc.dop853``'s crossings and the continuous members' frequency equations need nothing of it
but this loop. ``tests/test_brent.py`` checks the roots bit for bit against scipy's ``brentq``.

Brent, *Algorithms for Minimization without Derivatives* (1973), ch. 4.

>>> round(brentq(lambda x: x * x - 2, 0.0, 2.0, 1e-15, 1e-15), 12)
1.414213562373
"""

from __future__ import annotations

import math
from collections.abc import Callable

EPS = 2.220446049250313e-16  # the spacing of doubles at 1
SMALLEST_RTOL = 4 * EPS  # scipy's ``_rtol``: brentq refuses a smaller relative tolerance


def brentq(f: Callable[[float], float], a: float, b: float, xtol: float, rtol: float, maxiter: int = 100) -> float:
    """``scipy.optimize.brentq(f, a, b, xtol=xtol, rtol=rtol, maxiter=maxiter)``: its root and its errors
    (ValueError for a bad tolerance, no sign change or a NaN value of f; RuntimeError when it does not
    converge in ``maxiter`` steps).

    >>> brentq(lambda x: x - 1.0, 1.0, 2.0, 1e-15, 1e-15)  # a root at an end
    1.0
    """
    if xtol <= 0:
        raise ValueError(f"xtol too small ({xtol:g} <= 0)")
    if rtol < SMALLEST_RTOL:
        raise ValueError(f"rtol too small ({rtol:g} < {SMALLEST_RTOL:g})")
    if maxiter < 0:
        raise ValueError("maxiter should be > 0")

    def value(x: float) -> float:
        y = float(f(x))
        if math.isnan(y):
            raise ValueError(f"The function value at x={x} is NaN; solver cannot continue.")
        return y

    root, outcome = _steps(value, float(a), float(b), float(xtol), float(rtol), maxiter)
    if outcome == "sign":
        raise ValueError("f(a) and f(b) must have different signs")
    if outcome == "steps":
        raise RuntimeError(f"Failed to converge after {maxiter} iterations.")
    return root


def brent(f: Callable[[float], float], a: float, b: float, xtol: float, rtol: float, maxiter: int = 100) -> float:
    """A root of f between a and b (where f changes sign, or is 0 at one end) by :func:`brentq`'s steps;
    where round-off left the same sign at both ends, the end nearer 0, and after ``maxiter`` steps the last
    point (an event's time in a step of an integration, never an error).

    >>> round(brent(lambda x: x * x - 2, 0.0, 2.0, 1e-15, 1e-15), 12)
    1.414213562373
    """
    root, _ = _steps(f, a, b, xtol, rtol, maxiter)
    return root


def _steps(f: Callable[[float], float], a: float, b: float, xtol: float, rtol: float, maxiter: int):
    """brentq.c's loop: (the root, "root"), or (the end nearer 0, "sign") when f has the same sign at both
    ends, or (the last point, "steps") after ``maxiter`` steps."""
    xpre, xcur = a, b
    xblk = fblk = spre = scur = 0.0
    fpre, fcur = f(xpre), f(xcur)
    if fpre == 0:
        return xpre, "root"
    if fcur == 0:
        return xcur, "root"
    if math.copysign(1.0, fpre) == math.copysign(1.0, fcur):  # C's signbit test
        return (xpre if abs(fpre) < abs(fcur) else xcur), "sign"
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and math.copysign(1.0, fpre) != math.copysign(1.0, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur, "root"
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            try:
                if xpre == xblk:  # the secant
                    stry = -fcur * (xcur - xpre) / (fcur - fpre)
                else:  # inverse quadratic interpolation
                    dpre = (fpre - fcur) / (xpre - xcur)
                    dblk = (fblk - fcur) / (xblk - xcur)
                    stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
                accepted = 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta)
            except ZeroDivisionError:  # C's ±inf or NaN here fails the comparison: the bisection
                accepted = False
            if accepted:
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = f(xcur)
    return xcur, "steps"
