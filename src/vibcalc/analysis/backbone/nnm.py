"""The nonlinear normal modes of a conservative system of several degrees of freedom, by shooting.

A nonlinear normal mode (Rosenberg; Kerschen et al., "Nonlinear normal modes, Part I", MSSP 23 (2009)) is a
family of periodic free motions that continues a linear mode to large amplitude. The equations of motion are
reversible (time-free, conservative), so a motion released from rest at q(0) that comes to rest again at T/2
(every velocity zero) is periodic with period T. For each linear mode r the deviation of its largest coordinate
k at the release is the amplitude A; the other coordinates' deviations and the half period are the unknowns of
q̇(T/2) = 0 (n equations, n unknowns), solved by Newton's method (scipy's hybrid Powell) on the integrated motion
(DOP853, rtol 1e-12), continued in A from the linear mode shape and period at small amplitude. Each point is then
certified: the whole period integrated from it returns to the start, to :data:`RETURN`, or it is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.errors import PhysicsError, codes

#: |y(T) − y(0)| over max(|q(0) − q₀|, ω|·|) below this: the motion is periodic (the certificate of a point).
RETURN = 1e-7

#: The amplitude steps of the continuation between two points of the table (more where Newton struggles).
SUBSTEPS = 1


@dataclass(frozen=True)
class NormalModePoint:
    """One periodic motion of a nonlinear normal mode: released from rest at ``release`` (deviations)."""

    amplitude: float  # the deviation of the mode's reference coordinate at the release
    omega: float  # 2π/T [rad/s]
    period: float  # T [s]
    release: tuple[float, ...]  # q(0) − q₀ per coordinate (the velocities are zero)
    returned: float  # |y(T) − y(0)|, relative: the periodicity certificate


@dataclass(frozen=True)
class NormalMode:
    """The backbone of one nonlinear normal mode: its linear ω and shape, the reference coordinate, the points."""

    index: int  # the linear mode (1-based)
    omega0: float
    shape: tuple[float, ...]  # the linear shape, the reference coordinate's entry 1
    reference: str  # the coordinate whose deviation is the amplitude
    points: tuple[NormalModePoint, ...]


def _half_period_residual(sim: Any, q0: Any, k: int, amplitude: float, z: Any, deadline: Any) -> Any:
    """q̇(T/2) of the motion released from rest at q₀ + (deviations with the k-th = amplitude), T/2 = z[-1]."""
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
    solution = solve_ivp(sim.rhs, (0.0, half), y0, method="DOP853", rtol=1e-12, atol=1e-14)
    if not solution.success:
        return np.full(n, 1e3)
    return solution.y[n:, -1]


def _returned(sim: Any, q0: Any, deviation: Any, period: float, omega: float) -> float:
    import numpy as np
    from scipy.integrate import solve_ivp

    n = len(q0)
    y0 = np.concatenate([q0 + deviation, np.zeros(n)])
    solution = solve_ivp(sim.rhs, (0.0, period), y0, method="DOP853", rtol=1e-12, atol=1e-14)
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
) -> NormalMode:
    """The nonlinear normal mode continuing the linear mode ``index`` (ω₀, ``shape``) at the ``amplitudes``
    (deviations of the ``reference`` coordinate, default the shape's largest, increasing in size, one sign);
    refused where the continuation is lost (an internal resonance, a bifurcation, a separatrix) or a point
    is not periodic."""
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
    for target in amplitudes:
        steps = np.linspace(a_prev, target, SUBSTEPS + 1)[1:]
        for a in steps:
            if z_prev is None:  # from the linear mode
                guess = np.concatenate([phi[others] * a, [math.pi / omega0]])
            else:  # secant predictor in the amplitude
                guess = z + (z - z_prev) * (a - a_prev) / (a_prev - a_before) if a_prev != a_before else z
            a_before = a_prev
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
                    hint="an internal resonance or a bifurcation of the mode may lie there; "
                    "ask for smaller amplitudes ('--up-to'), or 'vibcalc simulate' the motion",
                    source=source,
                    code=codes.PHYSICS,
                )
            z_prev, z, a_prev = z, w, a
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
        found.append(NormalModePoint(float(target), omega, period, tuple(float(x) for x in deviation), returned))
    return NormalMode(index, float(omega0), tuple(float(x) for x in phi), coordinates[k], tuple(found))
