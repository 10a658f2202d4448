"""The error bound of each number of a continuous member's ``response`` (:class:`ResponseBounds`): its
change against the model with half the elements by ``freq``'s rule
(:func:`~vibcalc.analysis.continuum.error_bound`), at least the round-off, so that each is printed to the
digits it supports (:func:`~vibcalc.answers.blocks.rounded`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum import EXACT, MemberAnalysis

MINIMA = ("minimum", "anti-resonance")  # a peak's kinds that are a minimum of the amplitude


def signed(matrix: Any, signs: Any) -> Any:
    """``matrix`` (sparse) with each entry's magnitude and a sign drawn from ``signs``: the pattern of an
    entry-wise round-off."""
    import numpy as np

    out = matrix.copy()
    out.data = np.abs(out.data) * signs.choice([-1.0, 1.0], out.data.size)
    return out


@dataclass(frozen=True)
class ResponseBounds:
    """The error bound of each number of a member's response: its change against the model with half the
    elements by ``freq``'s rule (:func:`~vibcalc.analysis.continuum.error_bound`, |change|/(2ᵖ⁻¹ − 1)), so that
    each is printed to the digits it supports. ``inf`` where the half mesh has no peak to compare with."""

    amplitude: tuple[tuple[float, ...], ...]  # [coordinate][point], as Response.amplitude
    phase: tuple[tuple[float, ...], ...]  # degrees
    peaks: tuple[tuple[float, float, float], ...]  # (ω, amplitude, phase) of each peak, as Response.peaks
    steady_state: tuple[tuple[float, float], ...] | None  # (amplitude, phase) per coordinate at the file's w


@dataclass(frozen=True)
class Half:
    """The model with half the elements: its system, its amplitudes on the grid, its ωₙ, the undamped ones."""

    system: Any
    amplitudes: Any
    omegas: Any
    poles: tuple[float, ...] = ()  # its undamped modes' ωₙ in the range (their resonances are unbounded)


def _turn(degrees: Any) -> Any:
    """A difference of phase lags wrapped to (−180°, 180°]."""
    return (degrees + 180.0) % 360.0 - 180.0


def response_bounds(
    result: MemberAnalysis,
    order: int,
    elements: int,
    X,
    omega,
    peaks,
    forcing,
    half: Half,
    damped: bool,
    rounding,
    roundoff=None,
    system=None,
) -> ResponseBounds:
    """Each number's error bound by freq's rule from its change against ``half`` (the same numbers computed on
    the model with half the elements: the grid, the peaks found there alike, the steady state), at least
    ``rounding`` of its station's largest amplitude, plus the model's own round-off bound: ``roundoff`` on
    the grid (as X), ``system.solved`` elsewhere (the model of X: the direct solution or the modal sum). A
    peak's ω adds how far its amplitude's error can move a maximum as flat as it is there: √(2δ/κ), δ the
    relative error, κ = −|X|''/|X| (the search for it is no sharper: ≈ √ε)."""
    import numpy as np

    from vibcalc.analysis.continuum import error_bound
    from vibcalc.analysis.response.frequency import Peak, damped_peaks, extremum_near

    def bound(change: float, scale: float) -> float:
        if not math.isfinite(change):
            return math.inf
        return max(error_bound(change, order, elements, scale), rounding * abs(scale))

    amplitude, coarse = np.abs(X), np.abs(half.amplitudes)
    largest = np.max(np.where(np.isfinite(amplitude), amplitude, 0.0), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        phase_change = np.abs(_turn(np.degrees(np.angle(half.amplitudes) - np.angle(X))))
        floor = np.degrees(max(10 * 2.2e-16 * elements**2, rounding) * largest / amplitude)  # a small X's angle

    def angle(j: int, size: float) -> float:  # the round-off of the phase of an amplitude ``size``
        return math.degrees(max(10 * 2.2e-16 * elements**2, rounding) * float(largest[j]) / size) if size else math.inf

    own = np.zeros(amplitude.shape) if roundoff is None else np.asarray(roundoff)
    with np.errstate(invalid="ignore", divide="ignore"):
        own_angle = np.where(own < amplitude, np.degrees(own / amplitude), np.inf)  # the lag's share of it

    wanted = [p.omega for p in peaks if math.isfinite(p.amplitude)] + ([forcing.omega] if forcing is not None else [])
    solved = {} if system is None or not wanted else dict(zip(wanted, system.solved(wanted)[1].tolist()))

    def at(w: float) -> tuple[float, ...]:  # the model's own round-off bound at one frequency (all at once)
        return tuple(solved.get(w, (0.0,) * len(largest)))

    def flat(p, error: float) -> tuple[float, float, float, float]:  # how far an amplitude ``error`` can
        # move the extremum ``p``, the lag's slope there (degrees per rad/s), |dX̂/dω| and κ|X̂|
        if system is None:
            return 0.0, 0.0, 0.0, 0.0
        j, step = names.index(p.coordinate), 1e-4 * p.omega
        x0, lo, hi = system.amplitudes([p.omega, p.omega - step, p.omega + step])[:, j]
        a0 = max(abs(x0), 1e-300)
        curvature = abs(2 * a0 - abs(lo) - abs(hi)) / (a0 * step**2)  # κ, relative
        delta = (error + 1e-13 * float(largest[j])) / a0  # the search's own noise too
        slope = abs(float(_turn(np.degrees(np.angle(hi) - np.angle(lo))))) / (2 * step)
        moved = math.sqrt(2 * delta / curvature) if curvature > 0 else math.inf
        return moved, slope, float(abs(hi - lo)) / (2 * step), curvature * a0

    def turn_of(error: float, size: float) -> float:
        return math.degrees(error / size) if error < size else math.inf

    grid_a = tuple(
        tuple(bound(d, s) + e for d, e in zip(np.abs(amplitude[:, j] - coarse[:, j]).tolist(), own[:, j].tolist()))
        for j, s in enumerate(largest.tolist())
    )
    grid_p = tuple(
        tuple(
            max(bound(d, 0.0), f) + float(e) if math.isfinite(f) else math.inf
            for d, f, e in zip(phase_change[:, j], floor[:, j], own_angle[:, j])
        )
        for j in range(amplitude.shape[1])
    )
    theirs = damped_peaks(half.system, omega, coarse, damped, half.poles, tuple(half.omegas))
    names = list(half.system.coordinates)
    listed = {md.omega: (md.index, how) for md, how in zip(result.modes, result.methods, strict=True)}
    table = result.convergence
    estimates = dict(enumerate(table.error_estimates, start=result.rigid + 1)) if table is not None else {}
    out = []
    for p in peaks:
        j = names.index(p.coordinate)
        if not math.isfinite(p.amplitude):  # an undamped resonance at a natural frequency
            index, how = listed.get(p.omega, (None, None))
            if how == EXACT:  # the frequency equation's root, as freq prints it
                out.append((0.0, math.inf, math.inf))
            elif index in estimates:
                out.append((estimates[index], math.inf, math.inf))
            else:
                nearest = min(half.omegas, key=lambda w: abs(w - p.omega))
                out.append((bound(abs(nearest - p.omega), p.omega), math.inf, math.inf))
            continue
        same = [q for q in theirs if q.coordinate == p.coordinate and q.kind == p.kind]
        match = min(same, key=lambda q: abs(q.omega - p.omega), default=None)
        if match is None or abs(match.omega - p.omega) > 0.01 * p.omega:  # not on the half mesh's grid (a
            # shallow minimum its grid's test passes by): the half mesh's own extremum within 1 %
            found = extremum_near(half.system, j, p.omega, 1.0 if p.kind in MINIMA else -1.0)
            if found is None:
                out.append((math.inf, math.inf, math.inf))  # the half mesh has no such peak: nothing is supported
                continue
            s = half.system.steady_state(found)
            match = Peak(p.coordinate, p.kind, found, s.amplitude[j], s.phase[j])
        there = np.abs(half.system.amplitudes([p.omega])[0][j])  # the amplitude there: the peak's round-off
        e = at(p.omega)[j]
        moved, slope, speed, bend = flat(p, e)
        where = bound(match.omega - p.omega, p.omega) + moved
        # the amplitude at the true extremum's ω: a maximum is flat there, a near-zero minimum is a V
        shift = speed * where if p.kind in MINIMA else 0.5 * bend * where**2
        out.append(
            (
                where,
                bound(match.amplitude - p.amplitude, max(p.amplitude, float(there))) + e + shift,
                max(bound(float(_turn((match.phase or 0.0) - (p.phase or 0.0))), 0.0), angle(j, p.amplitude))
                + turn_of(e, p.amplitude)
                + slope * where,  # the lag at the true peak's ω
            )
        )
    steady = None
    if forcing is not None:
        theirs_now = half.system.steady_state(forcing.omega)
        now = at(forcing.omega)
        steady = tuple(
            (
                bound(a - b, float(largest[j])) + now[j],
                math.inf
                if ph is None or qh is None
                else max(bound(float(_turn(qh - ph)), 0.0), angle(j, a)) + turn_of(now[j], a),
            )
            for j, (a, b, ph, qh) in enumerate(
                zip(forcing.amplitude, theirs_now.amplitude, forcing.phase, theirs_now.phase, strict=True)
            )
        )
    return ResponseBounds(grid_a, grid_p, tuple(out), steady)
