"""The curve over the range (:func:`traced`: the scales, the step, the pieces) and, where it leaves the
range on an overhang, whether it turns back past the end. A resonance's overhang (a hardening spring bends
it towards higher Ω, a softening one towards lower Ω) reaches past the range when a fold lies beyond the
range's end, and between the folds there are three steady states. The curve is continued past the end
(up to ``REACH`` times the high end, down to a ``REACH``-th of the low one) until it comes back into the
range (it turned: its farthest fold is the overhang's end) or comes out on the tail, where Ω moves on
away from the range and the amplitude falls, the curve moving more in Ω than in amplitude (between an
overhang's peak and its fold the amplitude falls too, but steeply). The default range is widened to hold
the whole overhang (``MARGIN`` past that fold, or below it); a range the user gave is kept, and the
answer says that the curve turns back beyond it. A continuation sees only the curve connected to its start: a detached
branch (an isola) it cannot see. Only the primary resonance is followed past the range (a
superharmonic's range ends short of the primary resonance on purpose).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from vibcalc.analysis.harmonic.balance import Balance
from vibcalc.analysis.harmonic.continuation import Branch, fold, trace
from vibcalc.analysis.harmonic.refusals import zero_forcing
from vibcalc.analysis.harmonic.subharmonic import find_subharmonic, subharmonic_branch
from vibcalc.errors import PhysicsError

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

REACH = 8.0  # how far past the range's end the curve is followed, a factor of that end
MARGIN = 1.1  # the default range ends this factor past (or below) the overhang's farthest fold
WIDENINGS = 3  # the default range is widened at most this many times (one overhang each)


def turns_back_at(
    hb: Balance,
    branch: Branch,
    end: float,
    step: float,
    scales: tuple[float, float, float],
    max_points: int,
    side: int = 1,
) -> float | None:
    """The farthest fold past ``end`` of the curve ``branch`` leaves the range through (at Ω = ``end``; ``side``
    +1 the high end, −1 the low one), rad/s; None when the curve falls off on its tail there without turning
    back. ``inf`` when it was not seen to settle within ``REACH`` times the end (a ``REACH``-th of it below
    the low end), or the continuation failed: it may turn back farther."""
    reach = (end, end * REACH) if side > 0 else (end / REACH, end)
    try:
        past = trace(hb, branch.z[-1], end, reach, step, scales, max_points, direction=float(side), settle=end)
    except PhysicsError:
        return float("inf")
    if past.leaves == side:
        return float("inf")
    folds = [  # the overhang's tip: Ω largest there past the high end, smallest past the low one
        fold(hb, past, k, scales)[0]
        for k in range(len(past.omega) - 1)
        if side * past.slope[k] > 0 > side * past.slope[k + 1]
    ]
    return (max if side > 0 else min)(folds, default=None)


def traced(
    hb: Balance,
    system: Any,
    analysis: Analysis,
    q0: Any,
    ends: tuple[float, float],
    points: int,
    resonance: str,
    order: int,
) -> tuple[list[Branch], tuple[float, float, float], tuple[float | None, float | None]]:
    """The traced pieces of the curve over ``ends``, the scales, and where the curve turns back past the
    low end and past the high end (:func:`~vibcalc.analysis.harmonic.overhang.turns_back_at`; None when it
    does not leave the range there on an overhang)."""
    import numpy as np

    lo, hi = ends
    n, harmonics, source = hb.motion.n, hb.harmonics, analysis.problem.source
    # the scales and the nominal step from the linear response over the range
    grid = np.linspace(lo, hi, 400)
    X = system.amplitudes(grid)  # (400, n) complex
    force = float(np.max(np.abs(system.forcing(grid))))
    amplitude_scale = float(np.max(np.abs(X)))
    if not (force > 0 and math.isfinite(amplitude_scale) and amplitude_scale > 0):
        raise zero_forcing(analysis, source)
    path = np.hstack([np.abs(X) / amplitude_scale, (grid / hi)[:, None]])
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    scales = (amplitude_scale, hi, force)

    def linear_guess(w: float) -> Any:
        Xw = system.amplitudes([w])[0]
        z = np.zeros((n, 2 * harmonics + 1))
        z[:, 0] = q0
        z[:, 1], z[:, 2] = Xw.real, -Xw.imag
        return z.ravel()

    # a superharmonic's peak is not in the linear path: about one amplitude scale up and down more
    step = (length + (2.0 if resonance == "superharmonic" else 0.0)) / points
    below = None
    if order == 1:
        pieces = [trace(hb, linear_guess(lo), lo, (lo, hi), step, scales, 40 * points, source)]
        if pieces[0].leaves < 0:  # the curve left the range at its start again: trace the rest from the end
            if resonance == "primary":  # a softening overhang past the low end, or a climb to a separatrix
                below = turns_back_at(hb, pieces[0], lo, step, scales, 40 * points, side=-1)
            pieces.append(trace(hb, linear_guess(hi), hi, (lo, hi), step, scales, 40 * points, source))
    else:
        z_start, w_start = find_subharmonic(hb, system, q0, (lo, hi), scales, source)
        # the subharmonic's own scale (its amplitude is not the forced response's); both arms, about 2 a range
        scales = (max(amplitude_scale, float(np.max(np.abs(np.reshape(z_start, (n, -1))[:, 1:])))), hi, force)
        step = 4.0 / points
        pieces = [subharmonic_branch(hb, z_start, w_start, (lo, hi), step, scales, 40 * points, source)]
    beyond = None
    if resonance == "primary" and pieces[0].leaves > 0:  # a superharmonic's range ends short of ωₙ on purpose
        beyond = turns_back_at(hb, pieces[0], hi, step, scales, 40 * points)
    return pieces, scales, (below, beyond)
