"""The exact backbone in numbers: the turning points from the energy and the period integral.

The energy ½M(q)q̇² + W(q) = E with E = W(q₀ + A) (released from rest at the deviation A); both
turning points found from the energy, and T = 2∫ √(M(q)/(2(E − W(q)))) dq between them, with
q = c + h sin φ: the integrand is then smooth and periodic in φ and the midpoint rule converges
exponentially (doubled until two agree). Energy differences are integrals of W' where they are
small, so that a small amplitude keeps its digits. The turning points are polished in mpmath at 50
digits (near a barrier E − W(q) is a difference of two nearly equal energies, whose double-precision round-off
moves the turning point by ε|W|/|W'|: 2e-9 rad for a pendulum 5e-8 below the top, a 1e-3 error in ω), and
every ω carries an error bound: the quadrature's last change plus the change of ω when the amplitude moves by
8 ulps (the rounding of every position, the amplitude's own included), doubled.

Why it is over 400 lines: it is one job, the period integral of one conservative coordinate, and its parts
(the turning points in doubles and in mpmath, the barrier test, the quadrature, the error bound) share the
energy and its derivatives; the system's reading is in :mod:`vibcalc.analysis.backbone.system`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.backbone.exprs import as_expr
from vibcalc.analysis.backbone.system import Conservative
from vibcalc.analysis.support import lambdify_numeric
from vibcalc.errors import PhysicsError, UsageError, codes

RTOL = 1e-13  # the period quadrature's relative agreement between two point counts
NOISE = 1e-10  # the agreement accepted when doubling the points stops improving it (round-off)
MAX_NODES = 1 << 18  # beyond this the amplitude is too near the separatrix for the quadrature

# ---- the exact curve ------------------------------------------------------------------------


@dataclass(frozen=True)
class BackbonePoint:
    """The free oscillation released from rest at q₀ + A: its turning points, energy, period and
    frequency (exact, to the quadrature), and the first correction's frequency."""

    amplitude: float
    lower: float  # the turning points q₋ < q₊ (absolute coordinates)
    upper: float
    energy: float  # E − W(q₀)
    period: float
    omega: float
    omega_first: float | None  # ω₀(1 + cA²); None without a closed form in numbers
    nodes: int  # quadrature points used
    error: float = 0.0  # a bound on |ω − ω(A)| [rad/s]: quadrature and round-off (the digits it supports are shown)


@dataclass(frozen=True)
class Numbers:
    """W(q), W'(q) and M(q) as numpy functions, about the equilibrium q₀ (a float)."""

    W: Any
    dW: Any
    M: Any
    q0: float
    W0: float
    name: str
    W_mp: Any = None  # W(q) in mpmath (None: not available): the turning points' last digits

    def at(self, q: Any) -> Any:
        import numpy as np

        return np.asarray(self.W(q), dtype=float) - self.W0


def numbers(system: Conservative) -> Numbers:
    """The system's functions in numbers (every parameter must have a value)."""
    import numpy as np

    q = system.q
    values = system.values
    W = as_expr(system.potential).xreplace(values)
    M = as_expr(system.mass).xreplace(values)
    q0 = as_expr(system.equilibrium).xreplace(values)
    if W.free_symbols - {q} or M.free_symbols - {q} or q0.free_symbols:
        raise UsageError(
            "backbone: the exact curve needs a value for every parameter",
            hint="give them in the file or with --set",
            code=codes.BAD_VALUE,
        )

    def vectorised(expr: Any) -> Any:
        f = lambdify_numeric([q], expr)
        return lambda x: np.broadcast_to(np.asarray(f(x), dtype=float), np.shape(x)).copy()

    q0f = float(sp.N(q0))
    W_fn = vectorised(W)
    try:
        W_mp = lambdify_numeric([q], W, modules="mpmath")
    except Exception:  # noqa: BLE001 - a function mpmath has not: the double-precision turning points stand
        W_mp = None
    return Numbers(W_fn, vectorised(sp.diff(W, q)), vectorised(M), q0f, float(W_fn(q0f)), str(q), W_mp)


MP_DIGITS = 50  # the turning points' working precision


def _mp_gap(numbers_: Numbers, x: float, release: float) -> Any:
    """W(x) − W(release) in mpmath at MP_DIGITS (None where mpmath cannot evaluate W)."""
    import mpmath

    if numbers_.W_mp is None:
        return None
    try:
        with mpmath.workdps(MP_DIGITS):
            value = numbers_.W_mp(mpmath.mpf(x)) - numbers_.W_mp(mpmath.mpf(release))
            return value if isinstance(value, mpmath.mpf) else None
    except Exception:  # noqa: BLE001 - outside mpmath's reach: the double-precision value stands
        return None


def _polish_bracket(numbers_: Numbers, release: float, a: float, b: float) -> float | None:
    """The turning point (W(x) = W(release), x between a and b) to the last bit, by bisection in mpmath;
    None where mpmath cannot evaluate W or does not see one crossing there (the double-precision search
    then decides)."""
    import mpmath

    fa, fb = _mp_gap(numbers_, a, release), _mp_gap(numbers_, b, release)
    if fa is None or fb is None:
        return None
    if fa == 0:
        return a
    if fb == 0:
        return b
    if (fa > 0) == (fb > 0):
        return None
    with mpmath.workdps(MP_DIGITS):
        level = numbers_.W_mp(mpmath.mpf(release))
        lo, hi, flo = mpmath.mpf(a), mpmath.mpf(b), fa
        for _ in range(400):
            mid = (lo + hi) / 2
            if float(lo) == float(hi) or mid in (lo, hi):
                break
            fm = numbers_.W_mp(mid) - level
            if fm == 0:
                return float(mid)
            if (fm > 0) == (flo > 0):
                lo, flo = mid, fm
            else:
                hi = mid
        return float((lo + hi) / 2)


def _coordinate_text(numbers_: Numbers, q: float) -> str:
    from vibcalc.steps import symbol_text

    return f"{symbol_text(numbers_.name)} = {_nice(q)}"


def _nice(value: float) -> str:
    """A coordinate's value, as π multiples when it is one (the separatrix of a pendulum at θ = π)."""
    ratio = value / math.pi
    if value and abs(ratio - round(ratio)) < 1e-9:
        n = round(ratio)
        return "π" if n == 1 else ("−π" if n == -1 else f"{n}π")
    return f"{value:.6g}"


def _samples(reach: float, far: bool) -> Any:
    """Distances from q₀ to look at: fine near, coarser far (``far``: out to 10⁶ times ``reach``)."""
    import numpy as np

    near = np.linspace(0.0, reach, 513)
    if not far:
        return near
    return np.concatenate([near, reach * np.linspace(1, 16, 481)[1:], reach * np.geomspace(16, 1e6, 400)[1:]])


def _side(numbers_: Numbers, direction: float, distances: Any) -> tuple[Any, Any]:
    """W − W₀ along one side: the points q₀ + direction·u, and the values (errors → inf)."""
    import numpy as np

    points = numbers_.q0 + direction * distances
    with np.errstate(all="ignore"):
        values = numbers_.at(points)
        near = int(np.count_nonzero(distances <= 16 * distances[min(512, len(distances) - 1)]))
        # near q₀ the sum of W' integrated between neighbouring samples: the digits kept at a small amplitude
        x, w = _gauss()
        a, b = points[: near - 1], points[1:near]
        s = ((a + b) / 2)[:, None] + ((b - a) / 2)[:, None] * x[None, :]
        steps = (b - a) / 2 * (numbers_.dW(s) @ w)
        values[:near] = np.concatenate([[0.0], np.cumsum(steps)])
    return points, np.where(np.isfinite(values), values, np.nan)


def _refined_maximum(numbers_: Numbers, a: float, b: float) -> tuple[float, float]:
    """The maximum of W between a and b (around a local maximum of the samples): (q, W − W₀), where W'
    changes sign (by Brent's method), else by a bounded search."""
    from scipy.optimize import brentq, minimize_scalar

    lo, hi = min(a, b), max(a, b)
    slope_lo, slope_hi = float(numbers_.dW(lo)), float(numbers_.dW(hi))
    if slope_lo > 0 > slope_hi:
        top = float(brentq(lambda x: float(numbers_.dW(x)), lo, hi, xtol=1e-300, rtol=1e-15, maxiter=200))
    else:
        found = minimize_scalar(lambda x: -float(numbers_.at(x)), bounds=(lo, hi), method="bounded")
        top = float(found.x)
    return top, float(numbers_.at(top))


def _root(numbers_: Numbers, energy: float, a: float, b: float, release: float | None = None) -> float:
    """Where W − W₀ = ``energy`` between a and b; with ``release`` (where W − W₀ is the energy) the gap is
    the integral of W' from there (:func:`drop`), which keeps its digits at a small amplitude."""
    from scipy.optimize import brentq

    if release is None:
        f = lambda x: float(numbers_.at(x)) - energy  # noqa: E731
    else:
        reach = max(abs(a - release), abs(b - release))
        panels = min(256, max(4, math.ceil(8 * reach / max(abs(release - numbers_.q0), 1e-300))))
        f = lambda x: -float(drop(numbers_, x, release, panels)[0])  # noqa: E731
    fa, fb = f(a), f(b)
    # round-off of the energy gap: its own digits, and the slope times the round-off of a position (an
    # equilibrium far from 0 at a small amplitude: an ulp of q moves W by W'·ulp, far above 1e-12 of E)
    slope = max(abs(float(numbers_.dW(a))), abs(float(numbers_.dW(b))))
    noise = 1e-12 * abs(energy) + 64 * math.ulp(max(abs(a), abs(b))) * slope
    if release is not None:
        polished = _polish_bracket(numbers_, release, a, b)
        if polished is not None:
            return polished
    if fb <= 0 and fb >= -noise:  # the sample is the turning point to round-off (a symmetric potential)
        return b
    if fa >= 0 and fa <= noise:
        return a
    if (fa > 0) == (fb > 0):
        # W sampled says the release energy is crossed between a and b, the integral of W' says it is not:
        # the two disagree beyond round-off only where W is not smooth (a kink: |x|, a cable's end point)
        raise PhysicsError(
            "backbone: the potential energy is not smooth along the motion (a kink: |x|, or a cable through "
            "its end point), so the period integral cannot be trusted there",
            hint="give an amplitude that keeps the motion off the kink",
            code=codes.PHYSICS,
        )
    return float(brentq(f, a, b, xtol=1e-300, rtol=1e-15, maxiter=200))


def _barrier_holds(numbers_: Numbers, top: float, height: float, energy: float, release: float) -> bool:
    """Whether the barrier at ``top`` (W − W₀ = ``height`` there) is at least the release energy; within
    round-off of it (a release a few 1e-9 below a pendulum's top) decided in mpmath."""
    if abs(height - energy) > 1e-12 * abs(energy):
        return height >= energy
    gap = _mp_gap(numbers_, top, release)
    return height >= energy if gap is None else gap > 0


def _barriers(numbers_: Numbers, points: Any, values: Any, first: bool = False) -> list[tuple[float, float]]:
    """The local maxima of W along the samples, refined: (q, W − W₀), nearest first (``first``: that one only)."""
    import numpy as np

    inner = values[1:-1]
    tops = np.nonzero((inner > values[:-2]) & (inner >= values[2:]))[0] + 1
    out = []
    for i in tops[:1] if first else tops:
        out.append(_refined_maximum(numbers_, float(points[i - 1]), float(points[i + 1])))
    return out


def _other_turning_point(
    numbers_: Numbers, energy: float, direction: float, reach: float, release: float, source: Any
) -> float:
    """The turning point on the side ``direction`` of q₀ where W − W₀ first reaches ``energy``."""
    import numpy as np

    points, values = _side(numbers_, direction, _samples(reach, far=True))
    highest: tuple[float, float] | None = None
    for i in range(1, len(values)):
        if np.isnan(values[i]):
            raise PhysicsError(
                f"backbone: on the other side the motion reaches {_coordinate_text(numbers_, float(points[i]))}, "
                "where the potential energy has no value",
                hint="give a smaller amplitude",
                source=source,
                code=codes.PHYSICS,
            )
        if values[i] >= energy:
            return _root(numbers_, energy, float(points[i - 1]), float(points[i]), release)
        if i >= 2 and values[i - 1] > values[i - 2] and values[i - 1] >= values[i]:
            top, height = _refined_maximum(numbers_, float(points[i - 2]), float(points[i]))
            if _barrier_holds(numbers_, top, height, energy, release):
                return _root(numbers_, energy, float(points[i - 2]), top, release)
            if highest is None:
                highest = (top, height)
    if highest is not None:
        barrier = _coordinate_text(numbers_, highest[0])
        raise PhysicsError(
            f"backbone: not periodic at this amplitude: its energy is above the barrier at {barrier} on the "
            "other side, and the motion goes over it and does not return",
            hint=f"give a smaller amplitude (the barrier's energy is {highest[1]:.6g} above the equilibrium's)",
            source=source,
            code=codes.PHYSICS,
        )
    raise PhysicsError(
        "backbone: not periodic at this amplitude: on the other side the potential energy never rises to the "
        "release energy, so the motion does not return",
        hint="give a smaller amplitude",
        source=source,
        code=codes.PHYSICS,
    )


def turning_points(numbers_: Numbers, amplitude: float, source: Any = None) -> tuple[float, float, float]:
    """(q₋, q₊, E − W₀) of the oscillation released from rest at q₀ + amplitude, or a refusal: past a
    separatrix (W rises to the release energy on the way), or not periodic (the other side's barrier)."""
    import numpy as np

    if not math.isfinite(amplitude) or amplitude == 0:
        raise UsageError("backbone: the amplitude must be a finite number other than 0", code=codes.BAD_VALUE)
    direction = 1.0 if amplitude > 0 else -1.0
    reach = abs(amplitude)
    release = numbers_.q0 + amplitude
    energy = float(-drop(numbers_, release, numbers_.q0, 64)[0])  # W(q₀ + A) − W₀, its digits kept
    points, values = _side(numbers_, direction, _samples(reach, far=False))
    if np.isnan(values).any():
        bad = float(points[int(np.argmax(np.isnan(values)))])
        raise PhysicsError(
            f"backbone: the potential energy has no value at {_coordinate_text(numbers_, bad)}",
            hint="give a smaller amplitude",
            source=source,
            code=codes.PHYSICS,
        )
    tops = [(q, h) for q, h in _barriers(numbers_, points, values) if h >= energy * (1 - 1e-12)]
    slope = float(numbers_.dW(release)) * direction
    scale = abs(float(numbers_.dW(numbers_.q0 + amplitude / 2))) + 1e-300
    if tops or slope <= 1e-9 * scale:
        where = tops[0][0] if tops else release
        on = "on" if not tops or abs(where - release) < 1e-9 * max(1.0, reach) else "past"
        raise PhysicsError(
            f"backbone: does not oscillate: {on} the separatrix at {_coordinate_text(numbers_, where)}",
            hint="the potential energy has a maximum there: released beyond it the motion never comes back "
            "through this equilibrium (it escapes, or swings about another one), and released on it it takes "
            "forever to leave; give a smaller amplitude",
            source=source,
            code=codes.PHYSICS,
        )
    if energy <= 0:
        raise PhysicsError(
            "backbone: the potential energy at the release point is not above the equilibrium's",
            hint="the equilibrium must be a minimum of the potential energy",
            source=source,
            code=codes.PHYSICS,
        )
    other = _other_turning_point(numbers_, energy, -direction, reach, release, source)
    return (min(release, other), max(release, other), energy)


@functools.cache
def _gauss() -> tuple[Any, Any]:
    """The 20-point Gauss–Legendre nodes and weights on [−1, 1]."""
    import numpy as np

    return np.polynomial.legendre.leggauss(20)


def drop(numbers_: Numbers, a: Any, b: float, panels: int = 4) -> Any:
    """W(b) − W(a) as the integral of W' (Gauss–Legendre, 20 points on each of ``panels`` panels): no
    digits lost to the difference of two nearly equal energies, as at a small amplitude. ``a`` an array."""
    import numpy as np

    return _rise(numbers_, b, b - np.atleast_1d(np.asarray(a, dtype=float)), panels)


def _rise(numbers_: Numbers, end: float, span: Any, panels: int = 4) -> Any:
    """W(end) − W(end − span) as the integral of W' over the ``span`` itself (an array, signed): the
    width is exact, not the difference of two rounded positions (which, beside a turning point far
    from q = 0, is a few ulps of q and makes a gap of 0)."""
    import numpy as np

    x, w = _gauss()
    span = np.atleast_1d(np.asarray(span, dtype=float))
    width = span / panels
    total = np.zeros_like(span)
    for k in range(panels):
        middle = end - span + (k + 0.5) * width
        s = middle[:, None] + (width / 2)[:, None] * x[None, :]
        total += width / 2 * (numbers_.dW(s) @ w)
    return total


def _gap(numbers_: Numbers, n: int, lower: float, upper: float) -> Any:
    """E − W(q) at the n nodes q = c + h sin φ of :func:`period`, from the nearer turning point: the
    distance to it, h(1 ∓ sin φ) = 2h sin²(·), is taken from the node's index, never from q."""
    import numpy as np

    h = (upper - lower) / 2
    i = np.arange(n)
    to_lower = 2 * h * np.sin((i + 0.5) * math.pi / (2 * n)) ** 2  # q − lower
    to_upper = 2 * h * np.sin((n - i - 0.5) * math.pi / (2 * n)) ** 2  # upper − q
    gap = np.empty(n)
    high = i >= n // 2
    gap[high] = _rise(numbers_, upper, to_upper[high])
    gap[~high] = _rise(numbers_, lower, -to_lower[~high])
    return gap


def period(
    numbers_: Numbers, lower: float, upper: float, energy: float, source: Any = None
) -> tuple[float, int, float]:
    """T = 2∫ √(M/(2(E − W))) dq from ``lower`` to ``upper``, the points used and the last change on
    doubling them (the quadrature's error): q = c + h sin φ makes the integrand smooth and periodic in φ,
    the midpoint rule converges exponentially."""
    import numpy as np

    c, h = (upper + lower) / 2, (upper - lower) / 2
    previous = None
    last_change = math.inf
    n = 32
    while n <= MAX_NODES:
        phi = -math.pi / 2 + (np.arange(n) + 0.5) * math.pi / n
        q = c + h * np.sin(phi)
        gap = _gap(numbers_, n, lower, upper)
        with np.errstate(all="ignore"):
            f = h * np.cos(phi) * np.sqrt(numbers_.M(q) / (2 * gap))
        if not np.all(np.isfinite(f)):
            raise PhysicsError(
                "backbone: the energy integral has no value: the mass or the energy gap is not positive "
                "between the turning points",
                hint="check the kinetic energy is positive for every position of the motion",
                source=source,
                code=codes.PHYSICS,
            )
        value = 2 * math.pi / n * float(np.sum(f))
        if previous is not None:
            change = abs(value - previous)
            if change <= RTOL * value:
                return value, n, change
            # more points no longer help: the turning points' last digits (a float's spacing at q₀ + A)
            # limit the nodes nearest them; below NOISE that floor is the answer's accuracy
            if change >= last_change and change <= NOISE * value:
                return previous, n // 2, change
            last_change = change
        previous = value
        n *= 2
    raise PhysicsError(
        "backbone: too near the separatrix for the period integral to converge",
        hint="give a smaller amplitude",
        source=source,
        code=codes.PHYSICS,
    )


def exact_point(numbers_: Numbers, amplitude: float, source: Any = None) -> BackbonePoint:
    """The exact free oscillation released from rest at q₀ + ``amplitude`` (see :func:`turning_points`)."""
    lower, upper, energy = turning_points(numbers_, amplitude, source)
    T, nodes, change = period(numbers_, lower, upper, energy, source)
    omega = 2 * math.pi / T
    # round-off: ω again with the amplitude 8 ulps further out (every position's rounding, the amplitude's
    # own, moves ω by about this much; near a separatrix it is what limits the digits)
    nudged = amplitude + math.copysign(8 * math.ulp(amplitude), amplitude)
    try:
        low2, up2, energy2 = turning_points(numbers_, nudged, source)
        T2 = period(numbers_, low2, up2, energy2, source)[0]
    except PhysicsError:
        T2 = math.inf  # a refusal 8 ulps further out: no digit is supported
    error = 2 * (abs(2 * math.pi / T2 - omega) + omega * change / T) + 4 * math.ulp(omega)
    return BackbonePoint(amplitude, lower, upper, energy, T, omega, None, nodes, error)


def separatrix_amplitude(numbers_: Numbers) -> float | None:
    """The positive release amplitude at which the energy reaches the lowest of the first barriers on
    either side (None without one within 10⁶ of the equilibrium)."""
    import numpy as np

    first: dict = {}
    for direction in (1.0, -1.0):
        points, values = _side(numbers_, direction, _samples(1.0, far=True))
        finite = ~np.isnan(values)
        if not finite.all():
            cut = int(np.argmin(finite))
            points, values = points[:cut], values[:cut]
        found = _barriers(numbers_, points, values, first=True)
        first[direction] = found[0] if found else None
    heights = [b[1] for b in first.values() if b is not None]
    if not heights or min(heights) <= 0:
        return None
    lowest = min(heights)
    plus = first[1.0]
    if plus is not None and plus[1] <= lowest:
        return plus[0] - numbers_.q0
    points, values = _side(numbers_, 1.0, _samples(1.0, far=True))
    above = np.nonzero(values >= lowest)[0]
    if not len(above):
        return None
    i = int(above[0])
    return _root(numbers_, lowest, float(points[i - 1]), float(points[i])) - numbers_.q0
