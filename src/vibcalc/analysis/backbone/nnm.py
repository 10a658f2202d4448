"""The nonlinear normal modes of a conservative system of several degrees of freedom, by shooting.

A nonlinear normal mode (Rosenberg; Kerschen et al., "Nonlinear normal modes, Part I", MSSP 23 (2009)) is a
family of periodic free motions that continues a linear mode to large amplitude. The equations of motion are
reversible (time-free, conservative), so a motion released from rest at q(0) that comes to rest again at T/2
(every velocity zero) is periodic with period T. For each linear mode r the deviation of its largest coordinate
k at the release is the amplitude A; the other coordinates' deviations and the half period are the unknowns of
q̇(T/2) = 0 (n equations, n unknowns), solved by Newton's method (scipy's hybrid Powell) on the integrated motion
(DOP853, rtol 1e-12), continued in A from the linear mode shape and period at small amplitude. Each point is then
certified: the whole period integrated from it returns to the start, to :data:`RETURN`, or it is refused.

Each point carries a bound on its period and on the other coordinates' release (:func:`_bounds`): the step
Newton's method would still take, J⁻¹r (J the Jacobian of q̇(T/2) by finite differences and q̈(T/2), r the
residual left), plus the step to the solution of the same equations integrated with tolerances :data:`LOOSER`
times looser, J⁻¹(r' − r) — that one's integration error is the larger by about that factor, so it bounds this
one's (as the Floquet multipliers' bound, :mod:`vibcalc.analysis.multipliers`). The certificate itself
(:data:`RETURN`) supports far fewer digits than the point has; the tables and ``-q`` print the ones the bound
supports.

Near an internal resonance (3ω₁ ≈ ω₂, say) the amplitude has several periodic motions of nearly the same
period, and a step of the continuation can land on another family (a tongue) without Newton noticing. So a
step whose solution moves the shape (the other coordinates over the amplitude) by more than :data:`JUMP`, or
the period by more than :data:`PERIOD_JUMP`, from the predicted one is taken again in halves, down to
1/2^:data:`HALVINGS`; a jump that does not shrink with the step is a change of family, and refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.multipliers import LOOSER
from vibcalc.errors import PhysicsError, codes

#: |y(T) − y(0)| over max(|q(0) − q₀|, ω|·|) below this: the motion is periodic (the certificate of a point).
RETURN = 1e-7

#: The integration of the shooting (DOP853); the bound's second one is :data:`LOOSER` times looser.
RTOL, ATOL = 1e-12, 1e-14

#: The amplitude steps of the continuation between two points of the table (more where Newton struggles).
SUBSTEPS = 1

#: The largest change of the shape (deviations over the reference's) from the predicted one in one step,
#: relative to the shape's largest other entry (or :data:`SHAPE_FLOOR`, if smaller).
JUMP = 0.05
SHAPE_FLOOR = 0.05
#: The largest relative change of the half period from the predicted one in one step.
PERIOD_JUMP = 0.02
#: How often a step that jumps is halved before the jump is taken for a change of family.
HALVINGS = 5


@dataclass(frozen=True)
class NormalModePoint:
    """One periodic motion of a nonlinear normal mode: released from rest at ``release`` (deviations)."""

    amplitude: float  # the deviation of the mode's reference coordinate at the release
    omega: float  # 2π/T [rad/s]
    period: float  # T [s]
    release: tuple[float, ...]  # q(0) − q₀ per coordinate (the velocities are zero)
    returned: float  # |y(T) − y(0)|, relative: the periodicity certificate
    omega_error: float = math.inf  # a bound on |ω − the exact ω of the amplitude| [rad/s] (:func:`_bounds`)
    release_error: tuple[float, ...] = ()  # a bound on each release's error (the reference's is 0: it is given)


@dataclass(frozen=True)
class NormalMode:
    """The backbone of one nonlinear normal mode: its linear ω and shape, the reference coordinate, the points."""

    index: int  # the linear mode (1-based)
    omega0: float
    shape: tuple[float, ...]  # the linear shape, the reference coordinate's entry 1
    reference: str  # the coordinate whose deviation is the amplitude
    points: tuple[NormalModePoint, ...]


def _half_period_residual(
    sim: Any, q0: Any, k: int, amplitude: float, z: Any, deadline: Any, looser: float = 1.0, end: bool = False
) -> Any:
    """q̇(T/2) of the motion released from rest at q₀ + (deviations with the k-th = amplitude), T/2 = z[-1]
    (integrated with tolerances ``looser`` times :data:`RTOL`, :data:`ATOL`); ``end``: the state y(T/2) too."""
    import numpy as np
    from scipy.integrate import solve_ivp

    n = len(q0)
    deviation = np.insert(np.asarray(z[:-1], dtype=float), k, amplitude)
    half = float(z[-1])
    if not half > 0:
        return np.full(n, 1e3)
    if deadline is not None:
        deadline.check()
    y0 = np.concatenate([q0 + deviation, np.zeros(n)])
    solution = solve_ivp(sim.rhs, (0.0, half), y0, method="DOP853", rtol=RTOL * looser, atol=ATOL * looser)
    if not solution.success:
        return (np.full(n, 1e3), None) if end else np.full(n, 1e3)
    return (solution.y[n:, -1], solution.y[:, -1]) if end else solution.y[n:, -1]


def _bounds(sim: Any, q0: Any, k: int, amplitude: float, z: Any, deadline: Any) -> Any:
    """A bound on each unknown's error (the other coordinates' deviations, then T/2): |J⁻¹r| + |J⁻¹(r' − r)|,
    r the residual q̇(T/2) left at z, r' that of tolerances :data:`LOOSER` times looser, J = ∂q̇(T/2)/∂z by
    forward differences in the deviations and exactly in T/2 (q̈(T/2)); inf where J is singular."""
    import numpy as np

    n = len(q0)
    residual, state = _half_period_residual(sim, q0, k, amplitude, z, deadline, end=True)
    if state is None:
        return np.full(n, math.inf)
    loose = _half_period_residual(sim, q0, k, amplitude, z, deadline, looser=LOOSER)
    jacobian = np.empty((n, n))
    for j in range(n - 1):
        step = 1e-7 * max(abs(amplitude), abs(float(z[j])))
        moved = np.array(z, dtype=float)
        moved[j] += step
        jacobian[:, j] = (_half_period_residual(sim, q0, k, amplitude, moved, deadline) - residual) / step
    jacobian[:, -1] = np.asarray(sim.rhs(float(z[-1]), state), dtype=float)[n:]
    try:
        newton = np.linalg.solve(jacobian, residual)
        integration = np.linalg.solve(jacobian, loose - residual)
    except np.linalg.LinAlgError:
        return np.full(n, math.inf)
    bound = np.abs(newton) + np.abs(integration)
    return np.where(np.isfinite(bound), bound, math.inf)


def _returned(sim: Any, q0: Any, deviation: Any, period: float, omega: float) -> float:
    import numpy as np
    from scipy.integrate import solve_ivp

    n = len(q0)
    y0 = np.concatenate([q0 + deviation, np.zeros(n)])
    solution = solve_ivp(sim.rhs, (0.0, period), y0, method="DOP853", rtol=RTOL, atol=ATOL)
    gap = solution.y[:, -1] - y0
    scale = max(float(np.max(np.abs(deviation))), 1e-300)
    return float(max(np.max(np.abs(gap[:n])), np.max(np.abs(gap[n:])) / omega) / scale)


def normal_mode(
    sim: Any,
    q0: Any,
    coordinates: tuple[str, ...],
    index: int,
    omega0: float,
    shape: Any,
    amplitudes: tuple[float, ...],
    reference: int | None = None,
    source: Any = None,
    deadline: Any = None,
    others_omega: tuple[float, ...] = (),
) -> NormalMode:
    """The nonlinear normal mode continuing the linear mode ``index`` (ω₀, ``shape``) at the ``amplitudes``
    (deviations of the ``reference`` coordinate, default the shape's largest, increasing in size, one sign);
    refused where the continuation is lost (an internal resonance, a bifurcation, a separatrix), where it
    would change family (``others_omega``: the other modes' linear ω, named in the refusal when one is near a
    whole multiple of this mode's) or where a point is not periodic."""
    import numpy as np
    from scipy.optimize import root

    q0 = np.asarray(q0, dtype=float)
    phi = np.asarray(shape, dtype=float)
    k = int(np.argmax(np.abs(phi))) if reference is None else reference
    phi = phi / phi[k]
    n = len(q0)
    others = [i for i in range(n) if i != k]
    found: list[NormalModePoint] = []
    z = np.concatenate([phi[others] * 0.0, [math.pi / omega0]])
    a_prev, a_before, z_prev = 0.0, 0.0, None

    def solve(a: float, guess: Any) -> Any:
        scale = np.concatenate([np.full(n - 1, max(abs(a), 1e-12)), [math.pi / omega0]])
        solved = root(
            lambda w, a=a, s=scale: _half_period_residual(sim, q0, k, a, w * s, deadline) * (s[-1] / s[0]),
            guess / scale,
            method="hybr",
            options={"xtol": 1e-13},
        )
        w = solved.x * scale
        residual = _half_period_residual(sim, q0, k, a, w, deadline)
        # the residual decides (hybr may report no progress once it is at the integration's round-off)
        if not float(np.max(np.abs(residual))) <= 1e-8 * omega0 * abs(a):
            raise PhysicsError(
                f"backbone: the nonlinear normal mode {index} could not be continued to "
                f"{coordinates[k]} = {a:g} (Newton's method on the half period did not converge)",
                hint="an internal resonance or a bifurcation of the mode may lie there"
                + _resonance_text(others_omega, 2 * math.pi / (2 * float(z[-1])))
                + "; ask for smaller amplitudes ('--up-to'), or 'vibcalc simulate' the motion",
                source=source,
                code=codes.PHYSICS,
            )
        return w

    def predict(a: float) -> Any:
        if z_prev is None:  # from the linear mode
            return np.concatenate([phi[others] * a, [math.pi / omega0]])
        if a_prev == a_before:
            return z
        return z + (z - z_prev) * (a - a_prev) / (a_prev - a_before)  # secant in the amplitude

    def jump(a: float, w: Any, guess: Any) -> float:
        """How far the solution is from the prediction, over the thresholds (above 1: too far)."""
        size = max(float(np.max(np.abs(guess[:-1]), initial=0.0)) / abs(a), SHAPE_FLOOR)
        shape = float(np.max(np.abs(w[:-1] - guess[:-1]), initial=0.0)) / abs(a) / size
        return max(shape / JUMP, abs(float(w[-1] - guess[-1])) / float(guess[-1]) / PERIOD_JUMP)

    for target in amplitudes:
        for end in np.linspace(a_prev, target, SUBSTEPS + 1)[1:]:
            h, halvings = end - a_prev, 0
            while a_prev != end:
                a = end if abs(end - a_prev) <= abs(h) * (1 + 1e-12) else a_prev + h
                guess = predict(a)
                w = solve(a, guess)
                if jump(a, w, guess) > 1:
                    if halvings == HALVINGS:
                        raise PhysicsError(
                            f"backbone: the nonlinear normal mode {index} changes family near {coordinates[k]} = "
                            f"{a:g}: a step of {abs(h):.3g} in the amplitude still moves the shape or the period "
                            f"far from the mode's (by {jump(a, w, guess):.3g}× the tolerance), where a smooth "
                            "family moves less and less with the step",
                            hint="an internal resonance lies there"
                            + _resonance_text(others_omega, 2 * math.pi / (2 * float(guess[-1])))
                            + f": the mode is continued only below it (--up-to less than {abs(a_prev):g})",
                            source=source,
                            code=codes.PHYSICS,
                        )
                    h, halvings = h / 2, halvings + 1
                    continue
                z_prev, z, a_before, a_prev = z, w, a_prev, a
        deviation = np.insert(z[:-1], k, target)
        period = 2 * float(z[-1])
        omega = 2 * math.pi / period
        returned = _returned(sim, q0, deviation, period, omega)
        if not returned <= RETURN:
            raise PhysicsError(
                f"backbone: the motion found for mode {index} at {coordinates[k]} = {target:g} does not return to "
                f"its start after one period (off by {returned:.1e} of the amplitude): it is not periodic",
                hint="ask for smaller amplitudes, or 'vibcalc simulate' the motion",
                source=source,
                code=codes.PHYSICS,
            )
        bound = _bounds(sim, q0, k, float(target), z, deadline)
        # ω = π/(T/2): its error (T/2)'s relative one, and the rounding of 2π/T
        omega_error = omega * float(bound[-1]) / float(z[-1]) + 4 * math.ulp(omega)
        release_error = tuple(float(x) for x in np.insert(bound[:-1], k, 0.0))
        release = tuple(float(x) for x in deviation)
        found.append(NormalModePoint(float(target), omega, period, release, returned, omega_error, release_error))
    return NormalMode(index, float(omega0), tuple(float(x) for x in phi), coordinates[k], tuple(found))


def _resonance_text(others: tuple[float, ...], omega: float) -> str:
    """The other linear frequency nearest a whole multiple (or fraction) of ``omega``, in words.

    >>> print(_resonance_text((3.06,), 1.02))
     (a linear frequency 3.06 ≈ 3.00 × this mode's 1.02)
    """
    best: tuple[float, float, float] | None = None
    for other in others:
        ratio = other / omega if other >= omega else omega / other
        whole = round(ratio)
        if whole >= 1 and abs(ratio - whole) < 0.1 * whole and (best is None or abs(ratio - whole) < best[0]):
            best = (abs(ratio - whole), other, other / omega)
    if best is None:
        return ""
    return f" (a linear frequency {best[1]:.3g} ≈ {best[2]:.2f} × this mode's {omega:.3g})"
