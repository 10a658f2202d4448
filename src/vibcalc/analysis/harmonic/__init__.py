"""The steady forced response of a nonlinear system (``vibcalc response --nonlinear``): harmonic balance
with pseudo-arc-length continuation in the forcing frequency, the folds where the response jumps, and the
stability of every point by its Floquet multipliers.

- :mod:`~vibcalc.analysis.harmonic.equations`: Lagrange's equations with the forcing in numbers (``motion``);
- :mod:`~vibcalc.analysis.harmonic.balance`: the harmonic balance, alternating frequency–time (``balance``);
- :mod:`~vibcalc.analysis.harmonic.continuation`: the arc-length continuation and the folds;
- :mod:`~vibcalc.analysis.harmonic.floquet`: the Floquet multipliers of each periodic motion;
- :mod:`~vibcalc.analysis.harmonic.bounds`: every number's error bound, from the balance with 2H harmonics;
- :mod:`~vibcalc.analysis.harmonic.orders`: the primary, sub- and superharmonic resonances of order ν;
- :mod:`~vibcalc.analysis.harmonic.subharmonic`: the search for the subharmonic branch and its tracing;
- :mod:`~vibcalc.analysis.harmonic.figure`: the plot, the unstable parts dashed.

The motion q(t) = c₀ + Σₕ₌₁..H (cₕ cos hΩt + sₕ sin hΩt) is solved at every point; the residual reported is
the largest |R(t)| of the equations over a period (on four times the balance's samples) over the largest
forcing amplitude: what the truncation to H harmonics leaves. A subharmonic of order ν balances the
harmonics hΩ/ν instead (period ν·2π/Ω), its branch found from trial motions (it is not connected to the
primary response); a superharmonic of order ν is the primary balance about Ω ≈ ωₙ/ν with H ≥ ν, the
harmonic ν the one reported. Refused, with the reason: no harmonic forcing,
no damping (the branches then run to infinite amplitude along the backbone), no restoring force about the
equilibrium, implicit constraints, a steady motion, periodic coefficients, an unstable equilibrium, and a
residual above the one asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from vibcalc.analysis.harmonic.balance import Balance, balance, samples_for
from vibcalc.analysis.harmonic.bounds import FLOOR, PointBounds, doubled, fold_again, point_bounds, solved_again
from vibcalc.analysis.harmonic.continuation import Branch, fold, solve_at
from vibcalc.analysis.harmonic.equations import Motion, motion
from vibcalc.analysis.harmonic.figure import nonlinear_figure
from vibcalc.analysis.harmonic.floquet import STEPS, multipliers
from vibcalc.analysis.harmonic.orders import (
    DEFAULT_HARMONICS,
    MAX_HARMONICS,
    MAX_ORDER,
    MIN_HARMONICS,
    MIN_ORDER,
    NEAR,
    WIDE,
    WIDEN,
    default_harmonics,
    resonance_of,
)
from vibcalc.analysis.harmonic.overhang import MARGIN, WIDENINGS, traced
from vibcalc.analysis.harmonic.refusals import check_system
from vibcalc.analysis.harmonic.subharmonic import (
    PRESENT,
    subharmonic_part,
    without_subharmonic,
)
from vibcalc.errors import PhysicsError, UsageError, codes

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

DEFAULT_POINTS = 200
MIN_POINTS, MAX_POINTS = 10, 20_000

__all__ = [
    "DEFAULT_HARMONICS",
    "DEFAULT_POINTS",
    "MAX_HARMONICS",
    "MAX_ORDER",
    "MAX_POINTS",
    "MIN_HARMONICS",
    "MIN_ORDER",
    "MIN_POINTS",
    "Balance",
    "Branch",
    "Fold",
    "Motion",
    "NonlinearResponse",
    "balance",
    "default_harmonics",
    "motion",
    "nonlinear_figure",
    "nonlinear_response",
    "samples_for",
]


@dataclass(frozen=True)
class Fold:
    """A turning point of the curve: the response jumps here when the frequency is swept ``sweep``
    (``up``: Ω is largest here on its branch; ``down``: smallest), to the amplitudes ``lands`` of the other
    stable branch at that frequency (None where the curve has none in the range)."""

    omega: float  # rad/s
    amplitude: tuple[float, ...]  # the resonating harmonic's amplitude per coordinate at the fold (Ω, Ω/ν, νΩ)
    sweep: str  # up, down
    lands: tuple[float, ...] | None
    # the bounds (:mod:`~vibcalc.analysis.harmonic.bounds`): of Ω, of the amplitudes, of the landing ones
    omega_error: float = math.inf
    amplitude_error: tuple[float, ...] = ()
    lands_error: tuple[float, ...] | None = None


@dataclass(frozen=True)
class NonlinearResponse:
    """The steady periodic response over the forcing frequency, point by point along the curve (in the
    continuation's order, so Ω goes back over an overhang)."""

    coordinates: tuple[str, ...]
    frequency: str  # the file's frequency symbol
    lines: tuple[str, ...]  # the file's lines that bring the excitation in
    harmonics: int
    samples: int  # the balance's time samples a period
    natural: tuple[float, ...]  # the linear natural frequencies, rad/s
    equilibrium: tuple[float, ...]
    omega: tuple[float, ...]  # rad/s, along the curve
    amplitude: tuple[tuple[float, ...], ...]  # [coordinate][point]: √(c₁² + s₁²)
    phase: tuple[tuple[float, ...], ...]  # [coordinate][point]: the first harmonic's lag behind cos Ωt, deg
    peak: tuple[tuple[float, ...], ...]  # [coordinate][point]: max |q(t) − q₀| over a period
    stable: tuple[bool, ...]
    multiplier: tuple[float, ...]  # the largest |μ| of the Floquet multipliers
    residual: tuple[float, ...]  # max |R(t)| / max |F| per point
    coefficients: tuple[tuple[tuple[float, ...], ...], ...]  # [point][coordinate]: c₀, c₁, s₁, …
    piece: tuple[int, ...]  # which traced piece of the curve each point is on (0; 1 when traced from the end)
    folds: tuple[Fold, ...]
    residual_asked: float | None = None
    system: Any = field(default=None, compare=False, repr=False)
    resonance: str = "primary"  # primary, subharmonic (the response at Ω/ν), superharmonic (at νΩ)
    order: int = 1  # ν of a sub- or superharmonic
    resonant: tuple[tuple[float, ...], ...] = ()  # [coordinate][point]: the amplitude at Ω/ν or νΩ (primary: Ω)
    # where the curve, leaving the range at its high end, turns back past it (rad/s; inf: it was still
    # climbing as far as it was followed); None when it leaves on the falling tail or not at the high end
    beyond: float | None = None
    # the same past the low end, when the curve leaves the range there again (a softening overhang)
    below: float | None = None
    bounds: PointBounds | None = None  # every point's numbers' error bounds (None: not computed)

    @property
    def existence(self) -> tuple[float, float]:
        """The frequencies over which the curve has points: for a subharmonic, where it exists in the range."""
        return min(self.omega), max(self.omega)

    @property
    def largest_residual(self) -> float:
        """The largest residual over the curve."""
        return max(self.residual, default=0.0)


def _range(
    natural: tuple, own: float | None, start: float | None, stop: float | None, widen: float = WIDEN
) -> tuple[float, float]:
    around = [w for w in natural if w > 0] + ([own] if own else [])
    lo = start if start is not None else min(around) / widen
    hi = stop if stop is not None else max(around) * widen
    if start is not None and stop is None and hi <= lo:
        hi = lo * widen**2
    if stop is not None and start is None and lo >= hi:
        lo = hi / widen**2
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise UsageError(f"the range must satisfy 0 < --from < --to (got {lo:g} to {hi:g} rad/s)")
    return lo, hi


def _first_harmonic(z: Any, n: int) -> tuple[Any, Any]:
    import numpy as np

    Z = np.reshape(z, (n, -1))
    c, s = Z[:, 1], Z[:, 2]
    lag = np.degrees(np.arctan2(s, c))  # q ≈ A cos(Ωt − φ): c = A cos φ, s = A sin φ
    return np.hypot(c, s), lag


def _lands(fold_omega: float, k: int, omega: Any, zs: Any, stable: Any, piece: tuple) -> Any | None:
    """A guess of the coefficients of the stable part of the curve at ``fold_omega``, away from point k: the
    interpolation between two stable points on either side of it, the farthest from the fold's."""
    best = None
    for j in range(len(omega) - 1):
        if abs(j - k) <= 1 or piece[j] != piece[j + 1] or not (stable[j] and stable[j + 1]):
            continue
        w0, w1 = omega[j], omega[j + 1]
        if min(w0, w1) <= fold_omega <= max(w0, w1) and w0 != w1:
            s = (fold_omega - w0) / (w1 - w0)
            there = zs[j] + s * (zs[j + 1] - zs[j])
            gap = float(((there - zs[k]) ** 2).sum())
            if best is None or gap > best[0]:
                best = (gap, there)
    return None if best is None else best[1]


def nonlinear_response(
    analysis: Analysis,
    start: float | None = None,
    stop: float | None = None,
    points: int = DEFAULT_POINTS,
    harmonics: int | None = None,
    residual: float | None = None,
    subharmonic: int | None = None,
    superharmonic: int | None = None,
) -> NonlinearResponse:
    """The nonlinear steady response over [start, stop] rad/s (default: half the lowest natural frequency to
    twice the highest, or, where a resonance's overhang reaches past that, 10 % past its farthest fold),
    ``points`` the continuation's nominal number of points, ``harmonics`` H (default
    :func:`default_harmonics`); with ``residual``, a refusal when the truncation leaves more. With
    ``subharmonic`` ν the branch of the response at Ω/ν (forced near ν times a natural frequency), with
    ``superharmonic`` ν the resonance of the harmonic νΩ (forced near a natural frequency over ν)."""
    import numpy as np

    from vibcalc.analysis.response import forced_system
    from vibcalc.analysis.response.excitation import as_sympy
    from vibcalc.analysis.response.frequency import natural_frequencies

    resonance, order, resonant = resonance_of(subharmonic, superharmonic)
    if harmonics is None:
        harmonics = default_harmonics(subharmonic, superharmonic)
    if isinstance(harmonics, bool) or not isinstance(harmonics, int) or not MIN_HARMONICS <= harmonics <= MAX_HARMONICS:
        raise UsageError(
            f"--harmonics must be a whole number from {MIN_HARMONICS} to {MAX_HARMONICS} (got {harmonics!r})",
            code=codes.BAD_VALUE,
        )
    if isinstance(points, bool) or not isinstance(points, int) or not MIN_POINTS <= points <= MAX_POINTS:
        raise UsageError(
            f"--points must be a whole number from {MIN_POINTS} to {MAX_POINTS} (got {points!r})",
            code=codes.BAD_VALUE,
        )
    if residual is not None and not (math.isfinite(residual) and 0 < residual < 1):
        raise UsageError(f"--residual must be a number between 0 and 1 (got {residual!r})", code=codes.BAD_VALUE)
    needed = max(order, resonant)  # the forcing's harmonic Ω = ν·(Ω/ν), or the resonating νΩ
    if needed > harmonics:
        raise UsageError(
            f"--harmonics {harmonics} leaves out the harmonic {needed} "
            + (f"(the forcing's frequency Ω, the harmonic {order} of Ω/{order})" if order > 1 else "")
            + (f"({needed}Ω, which resonates)" if order == 1 else "")
            + f": give at least --harmonics {needed}",
            code=codes.BAD_VALUE,
        )
    source = analysis.problem.source
    system, found, analysis = forced_system(analysis)
    check_system(analysis, system, source)
    natural = natural_frequencies(analysis)
    own = analysis.values.get(found.symbol)
    own_omega = float(own * found.scale) if own is not None and not as_sympy(own).free_symbols else None
    near = NEAR[resonance](max(order, resonant))
    lo, hi = _range(tuple(w * near for w in natural), own_omega, start, stop, WIDE[resonance])
    equations = motion(analysis.mech, found.symbol, found.scale)
    hb = balance(equations, harmonics, order)
    n = equations.n
    point = analysis.search.chosen.values
    q0 = np.array([float(point[q]) for q in analysis.forms.q])

    for widening in range(WIDENINGS + 1):
        pieces, scales, (below, beyond) = traced(hb, system, analysis, q0, (lo, hi), points, resonance, order)
        wider = (
            below / MARGIN if below is not None and start is None and math.isfinite(below) else lo,
            beyond * MARGIN if beyond is not None and stop is None and math.isfinite(beyond) else hi,
        )
        if wider == (lo, hi) or widening == WIDENINGS:
            break
        lo, hi = wider  # the default range: widened to hold the whole overhang

    # the points in the curve's order, each fold refined and put in between the two points around it
    omegas: list = []
    zlist: list = []
    pieced: list = []
    turning: list = []  # (index, sweep)
    for i, p in enumerate(pieces):
        for k in range(len(p.omega)):
            omegas.append(p.omega[k])
            zlist.append(p.z[k])
            pieced.append(i)
            if k + 1 < len(p.omega) and p.slope[k] * p.slope[k + 1] < 0:
                w, z = fold(hb, p, k, scales)
                turning.append((len(omegas), "up" if p.slope[k] > 0 else "down"))
                omegas.append(w)
                zlist.append(z)
                pieced.append(i)
    omega = np.array(omegas)
    zs = np.array(zlist)
    piece = tuple(pieced)
    first = [_first_harmonic(z, n) for z in zs]
    amp = np.array([f[0] for f in first]).T  # (n, P)
    lag = np.array([f[1] for f in first]).T
    resonant_amp = np.array([_harmonic(z, n, resonant)[0] for z in zs]).T if resonant != 1 else amp
    fine = 4 * hb.samples
    fine_basis = _basis(harmonics, fine)
    peaks, errors = [], []
    for z, w in zip(zs, omega):
        R, _ = hb.time_residual(z, w, fine)
        F = np.abs(system.forcing(np.array([w]))[0])
        errors.append(float(np.max(np.abs(R)) / max(float(np.max(F)), 1e-300)))
        _, q, _, _ = hb.motion_at(z, w, fine_basis)
        peaks.append(np.max(np.abs(q - q0[:, None]), axis=1))
    lin = [hb.linearized(z, w, 2 * STEPS) for z, w in zip(zs, omega)]
    mass, damping, stiffness = (np.array([x[i] for x in lin]) for i in range(3))
    mu = multipliers(mass, damping, stiffness, omega / order)
    largest = np.abs(mu[:, 0])
    stable = largest < 1.0
    # the bounds: every point solved again with 2H harmonics, every fold refined again
    hb2 = doubled(hb)
    again2 = {
        index: fold_again(hb2, zs[index - 1], zs[index + 1], (omega[index - 1], omega[index + 1]), up == "up", scales)
        for index, up in turning
    }
    again = [
        again2[k][1] if k in again2 else solved_again(hb2, z, float(w), scales)
        for k, (z, w) in enumerate(zip(zs, omega))
    ]
    bounds = point_bounds(hb, hb2, zs, again, omega, q0, largest, resonant)
    folds = []
    for index, sweep in turning:
        w = float(omega[index])
        guess = _lands(w, index, omega, zs, stable, piece)
        other = solve_at(hb, guess, w, scales) if guess is not None else None
        if other is None and order > 1:  # off the subharmonic: the response without it, if that is stable
            other = _stable_without(hb, zs[index], w, scales)
        lands = tuple(float(x) for x in _harmonic(other, n, resonant)[0]) if other is not None else None
        w2 = float(again2[index][0])
        lands_error = None
        if other is not None:
            there = solved_again(hb2, other, w2, scales)
            lands_error = (
                tuple(
                    float(2 * abs(a - b) + FLOOR * float(np.max(np.abs(other))))
                    for a, b in zip(lands or (), _harmonic(there, n, resonant)[0])
                )
                if there is not None
                else (math.inf,) * n
            )
        folds.append(
            Fold(
                w,
                tuple(float(x) for x in resonant_amp[:, index]),
                sweep,
                lands,
                2 * abs(w - w2) + FLOOR * w,
                tuple(bounds.resonant[j][index] for j in range(n)),
                lands_error,
            )
        )
    worst = max(errors, default=0.0)
    if residual is not None and worst > residual:
        where = float(omega[int(np.argmax(errors))])
        raise PhysicsError(
            f"the truncation to {harmonics} harmonic{'' if harmonics == 1 else 's'} leaves a residual of {worst:.3g} "
            f"(at {where:.6g} rad/s), above the {residual:g} asked for: the harmonic count is too small",
            hint=f"give more harmonics, like --harmonics {min(MAX_HARMONICS, 2 * harmonics + 1)}, "
            "or a larger --residual",
            source=source,
            code=codes.PHYSICS,
        )
    return NonlinearResponse(
        coordinates=system.coordinates,
        frequency=str(found.symbol),
        lines=found.lines,
        harmonics=harmonics,
        samples=hb.samples,
        natural=natural,
        equilibrium=tuple(float(x) for x in q0),
        omega=tuple(float(w) for w in omega),
        amplitude=tuple(tuple(float(x) for x in row) for row in amp),
        phase=tuple(tuple(float(x) for x in row) for row in lag),
        peak=tuple(tuple(float(p[j]) for p in peaks) for j in range(n)),
        stable=tuple(bool(s) for s in stable),
        multiplier=tuple(float(x) for x in largest),
        residual=tuple(errors),
        coefficients=tuple(tuple(tuple(float(c) for c in row) for row in np.reshape(z, (n, -1))) for z in zs),
        piece=piece,
        folds=tuple(folds),
        residual_asked=residual,
        system=hb,
        resonance=resonance,
        order=order if order > 1 else resonant,
        resonant=tuple(tuple(float(x) for x in row) for row in resonant_amp),
        beyond=beyond,
        below=below,
        bounds=bounds,
    )


def _harmonic(z: Any, n: int, h: int) -> tuple[Any, Any]:
    """The amplitude √(cₕ² + sₕ²) and lag of the harmonic h per coordinate."""
    import numpy as np

    Z = np.reshape(z, (n, -1))
    c, s = Z[:, 2 * h - 1], Z[:, 2 * h]
    return np.hypot(c, s), np.degrees(np.arctan2(s, c))


def _stable_without(hb: Balance, z: Any, omega: float, scales: tuple[float, float, float]) -> Any | None:
    """The response without the subharmonic at ``omega`` (from ``z`` with those harmonics zeroed: the
    balance keeps them zero), when its Floquet multipliers say it is stable; else None."""
    import numpy as np

    n, order = hb.motion.n, hb.order
    other = solve_at(hb, without_subharmonic(z, n, order), omega, scales)
    if other is None or subharmonic_part(other, n, order) > PRESENT * float(np.max(np.abs(other))):
        return None
    other = without_subharmonic(other, n, order)  # the round-off left in the harmonics the balance keeps zero
    mass, damping, stiffness = (x[None] for x in hb.linearized(other, omega, 2 * STEPS))
    mu = multipliers(mass, damping, stiffness, np.array([omega / order]))
    return other if float(np.abs(mu[0, 0])) < 1.0 else None


def _basis(harmonics: int, samples: int) -> Any:
    from vibcalc.analysis.harmonic.balance import basis

    return basis(harmonics, samples)
