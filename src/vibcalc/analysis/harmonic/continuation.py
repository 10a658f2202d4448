"""Pseudo-arc-length continuation of the harmonic balance in the forcing frequency, and the folds.

The unknowns y = (z/X, Ω/W) are scaled (X an amplitude, W a frequency) so that the arc length weighs both
alike. From a solved point the predictor steps ds along the tangent (the null vector of [∂r/∂z, ∂r/∂Ω],
oriented as the last one); Newton then solves r = 0 with tᵀ(y − y_predicted) = 0. A step that does not
converge is halved, and so is one whose tangent turns more than 10° (the tip of an overhang); the step
then grows back towards the nominal one. A fold (turning point) is where the tangent's Ω component
changes sign; it is refined by fixing the coefficient that moves most there and taking the extreme Ω
over it (bounded Brent), each value a Newton solve.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.harmonic.balance import Balance
from vibcalc.errors import PhysicsError

TOLERANCE = 1e-10  # Newton's, on the scaled residual and step
MAX_ITERATIONS = 12
TURN = math.cos(math.radians(10))  # a step whose tangent turns more is taken again, halved
TAIL = math.cos(math.radians(45))  # a tail moves more in Ω than in amplitude (a fold's approach, less)


@dataclass(frozen=True)
class Branch:
    """The traced curve: the coefficients and Ω of each point, the tangents' Ω components."""

    z: tuple[Any, ...]
    omega: tuple[float, ...]
    slope: tuple[float, ...]  # dΩ/ds of the tangent at each point (its sign changes at a fold)
    closed: bool = False  # the curve came back to its start (an isola) instead of leaving the range
    leaves: int = 0  # the end of the range it leaves through: +1 the high one, -1 the low one (0: neither)


class _Scaled:
    """r, its Jacobian and Newton in the scaled unknowns y = (z/X, Ω/W)."""

    def __init__(self, hb: Balance, amplitude: float, frequency: float, force: float):
        self.hb, self.X, self.W, self.F = hb, amplitude, frequency, force

    def unpack(self, y: Any) -> tuple[Any, float]:
        return y[:-1] * self.X, float(y[-1] * self.W)

    def pack(self, z: Any, omega: float) -> Any:
        import numpy as np

        return np.append(np.asarray(z) / self.X, omega / self.W)

    def system(self, y: Any) -> tuple[Any, Any]:
        """(r/F, ∂(r/F)/∂y) with the Ω column by a central difference."""
        import numpy as np

        z, omega = self.unpack(y)
        r, Jz = self.hb.jacobian(z, omega)
        h = 1e-6 * omega
        dr = (self.hb.residual(z, omega + h) - self.hb.residual(z, omega - h)) / (2 * h)
        J = np.hstack([Jz * self.X, (dr * self.W)[:, None]]) / self.F
        return r / self.F, J

    def tangent(self, y: Any, previous: Any) -> Any:
        """The unit tangent at y, oriented along ``previous``."""
        import numpy as np

        _, J = self.system(y)
        A = np.vstack([J, previous])
        b = np.zeros(len(y))
        b[-1] = 1.0
        t = np.linalg.solve(A, b)
        return t / np.linalg.norm(t)

    def correct(self, guess: Any, constraint: Callable[[Any], tuple[float, Any]]) -> Any | None:
        """Newton on r = 0 with one more equation (``constraint`` gives its value and gradient); None when it
        does not converge."""
        import numpy as np

        y = np.array(guess, dtype=float)
        for _ in range(MAX_ITERATIONS):
            r, J = self.system(y)
            g, dg = constraint(y)
            try:
                step = np.linalg.solve(np.vstack([J, dg]), -np.append(r, g))
            except np.linalg.LinAlgError:
                return None
            y = y + step
            if not np.all(np.isfinite(y)):
                return None
            if float(np.linalg.norm(step)) < TOLERANCE * max(1.0, float(np.linalg.norm(y))):
                r, _ = self.system(y)
                return y if float(np.linalg.norm(r)) < 1e-8 else None
        return None


def _at_frequency(scaled: _Scaled, omega: float) -> Callable[[Any], tuple[float, Any]]:
    import numpy as np

    def constraint(y: Any) -> tuple[float, Any]:
        dg = np.zeros(len(y))
        dg[-1] = 1.0
        return float(y[-1] - omega / scaled.W), dg

    return constraint


def trace(
    hb: Balance,
    start: Any,
    begin: float,
    ends: tuple[float, float],
    step: float,
    scales: tuple[float, float, float],
    max_points: int,
    source: Any = None,
    direction: float | None = None,
    loop: bool = False,
    settle: float | None = None,
) -> Branch:
    """The curve from the solution near ``start`` (coefficients at Ω = ``begin``, one end of the range
    ``ends``) into the range, by arc length, until it leaves the range at either end (``step`` the nominal
    ds in the scaled unknowns; ``scales`` X, W, F). From inside the range, ``direction`` (+1: Ω rising
    first, −1: falling); with ``loop``, a curve that comes back to its start ends there, closed; with
    ``settle`` (a frequency), the curve ends at its first point at or past ``settle`` (in the ``direction``)
    where Ω moves on in that direction and the amplitude falls, the tangent nearer the Ω axis than 45° in
    the scaled unknowns (a tail past a resonance and its overhang, :mod:`~vibcalc.analysis.harmonic.overhang`)."""
    import numpy as np

    scaled = _Scaled(hb, *scales)
    lo, hi = ends
    y = scaled.correct(scaled.pack(start, begin), _at_frequency(scaled, begin))
    if y is None:
        raise PhysicsError(
            f"the harmonic balance found no periodic response at {begin:g} rad/s, an end of the range",
            hint="move that end of the range further from the resonance with --from/--to",
            source=source,
        )
    heading = np.zeros(len(y))
    heading[-1] = (1.0 if begin == lo else -1.0) if direction is None else direction
    t = scaled.tangent(y, heading)
    ys, slopes = [y], [float(t[-1])]
    closed = False
    leaves = 0

    sense = heading[-1]  # with ``settle``: +1 a high-frequency tail (Ω rising), −1 a low one (Ω falling)

    def settled(y: Any, t: Any) -> bool:
        if settle is None or sense * (y[-1] * scaled.W - settle) < 0:
            return False
        return bool(sense * t[-1] > TAIL and float(t[:-1] @ y[:-1]) < 0)

    if settled(y, t):
        return Branch((scaled.unpack(y)[0],), (begin,), (float(t[-1]),))
    ds = step
    bounds = (lo / scaled.W, hi / scaled.W)
    runaway = 1e4 * (1 + float(np.max(np.abs(y[:-1]))))
    while True:
        if len(ys) > max_points:
            raise PhysicsError(
                f"the continuation did not leave the range {lo:g} to {hi:g} rad/s in {max_points} points "
                f"(it is at {y[-1] * scaled.W:g} rad/s)",
                hint="narrow the range with --from/--to, or give more --points",
                source=source,
            )
        predicted = y + ds * t
        edge = bounds[1] if predicted[-1] > bounds[1] else (bounds[0] if predicted[-1] < bounds[0] else None)
        if edge is not None and len(ys) > 1 and t[-1] != 0:  # the last point at the end of the range
            found = _land(scaled, y + (edge - y[-1]) / t[-1] * t, edge)
            if found is not None:
                ys.append(found)
                slopes.append(float(scaled.tangent(found, t)[-1]))
                leaves = 1 if edge == bounds[1] else -1
                break

        def along(x: Any, p: Any = predicted, d: Any = t) -> tuple[float, Any]:
            return float(d @ (x - p)), d

        found = scaled.correct(predicted, along)
        if found is None or float(t @ (found - y)) <= 0:
            ds /= 2
            if ds < step * 1e-4:
                raise PhysicsError(
                    f"the continuation stalled at {y[-1] * scaled.W:.6g} rad/s (no convergence with a step "
                    f"{ds / step:.2g} of the nominal)",
                    hint="try more --harmonics, a narrower range, or more --points",
                    source=source,
                )
            continue
        if float(np.max(np.abs(found[:-1]))) > runaway:
            raise PhysicsError(
                f"the response grows without bound near {found[-1] * scaled.W:.6g} rad/s",
                hint="a stronger damper or a weaker force keeps it bounded",
                source=source,
            )
        if not bounds[0] <= found[-1] <= bounds[1]:  # out of the range: the last point on its end, exactly
            edge = bounds[1] if found[-1] > bounds[1] else bounds[0]
            leaves = 1 if edge == bounds[1] else -1
            landed = _land(scaled, y + (edge - y[-1]) / (found[-1] - y[-1]) * (found - y), edge)
            if landed is not None:  # else the curve stops at its last point inside, less than a step before
                ys.append(landed)
                slopes.append(float(scaled.tangent(landed, t)[-1]))
            break
        turned = scaled.tangent(found, t)
        if float(turned @ t) < TURN and ds > step / 64:  # a sharp bend (a fold's tip): a shorter step
            ds /= 2
            continue
        t = turned
        y = found
        ys.append(y)
        slopes.append(float(t[-1]))
        ds = min(step, ds * 1.5)
        if settled(y, t):
            break
        if loop and len(ys) > 8 and float(np.linalg.norm(y - ys[0])) < step:
            ys.append(ys[0])
            slopes.append(slopes[0])
            closed = True
            break
    zs = tuple(scaled.unpack(p)[0] for p in ys)
    omegas = [scaled.unpack(p)[1] for p in ys]
    if leaves:  # solved at the end's Ω/W: the end itself, not a rounding of it past the range
        omegas[-1] = hi if leaves > 0 else lo
    omegas[0] = begin  # solved at Ω = begin
    if closed:
        omegas[-1] = begin
    return Branch(zs, tuple(omegas), tuple(float(s) for s in slopes), closed, leaves)


def _land(scaled: _Scaled, guess: Any, edge: float) -> Any | None:
    """The point at the scaled frequency ``edge`` (an end of the range) nearest ``guess``; None if Newton fails."""
    return scaled.correct(guess, _at_frequency(scaled, edge * scaled.W))


def fold(hb: Balance, branch: Branch, k: int, scales: tuple[float, float, float]) -> tuple[float, Any]:
    """The fold between points k and k + 1 of ``branch`` (where dΩ/ds changes sign): (Ω, z) there."""
    import numpy as np
    from scipy.optimize import brentq, minimize_scalar

    scaled = _Scaled(hb, *scales)
    y0, y1 = scaled.pack(branch.z[k], branch.omega[k]), scaled.pack(branch.z[k + 1], branch.omega[k + 1])
    j = int(np.argmax(np.abs(y1[:-1] - y0[:-1])))
    highest = branch.slope[k] > 0  # Ω rises to the fold, then falls: a maximum
    solved: dict = {}

    def at(c: float) -> Any:
        def pinned(y: Any) -> tuple[float, Any]:
            dg = np.zeros(len(y))
            dg[j] = 1.0
            return float(y[j] - c), dg

        s = (c - y0[j]) / (y1[j] - y0[j])
        found = scaled.correct(y0 + s * (y1 - y0), pinned)
        solved[c] = found
        return found

    def objective(c: float) -> float:
        found = at(c)
        if found is None:
            return np.inf
        return -found[-1] if highest else found[-1]

    def slope(c: float) -> float:
        """dΩ/dc along the branch at the pinned solution (the tangent's Ω over its j-th entry)."""
        found = solved.get(c)
        found = at(c) if found is None else found
        if found is None:
            raise ArithmeticError
        t = scaled.tangent(found, y1 - y0)
        return float(t[-1] / t[j])

    lo, hi = sorted((float(y0[j]), float(y1[j])))
    # the fold is where dΩ/dc = 0: a simple root, found to round-off by Brent's method; the maximum of Ω(c)
    # is flat there (Ω − Ω* ∝ (c − c*)²), so maximising Ω found c, and the fold's amplitude, only to ~1e-8
    y = None
    try:
        s_lo, s_hi = slope(lo), slope(hi)
        if s_lo == 0.0:
            y = solved[lo]
        elif s_hi == 0.0:
            y = solved[hi]
        elif (s_lo > 0) != (s_hi > 0):
            c = float(brentq(slope, lo, hi, xtol=1e-14 * max(1.0, abs(hi)), rtol=1e-15, maxiter=100))
            y = solved.get(c)
    except (ArithmeticError, ValueError, np.linalg.LinAlgError):
        y = None
    if y is None:
        best = minimize_scalar(objective, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12 * max(1, abs(hi))})
        y = solved.get(best.x)
        if y is None:
            y = at(float(best.x))
    if y is None:  # keep the better of the two points
        y = y0 if (y0[-1] > y1[-1]) == highest else y1
    z, omega = scaled.unpack(y)
    return omega, z


def solve_at(hb: Balance, guess: Any, omega: float, scales: tuple[float, float, float]) -> Any | None:
    """The coefficients of the periodic response at the frequency ``omega`` nearest ``guess`` (Newton);
    None when it does not converge."""
    scaled = _Scaled(hb, *scales)
    found = scaled.correct(scaled.pack(guess, omega), _at_frequency(scaled, omega))
    return None if found is None else scaled.unpack(found)[0]
