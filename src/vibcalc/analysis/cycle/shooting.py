"""The limit cycle in numbers: shooting on the return map of the Poincaré section u' = 0 (the maxima
of u), the period as the return time, the Floquet multipliers from the variational equations.

Released from rest at u = A (on the section), the motion runs to its minimum (u' = 0 upward) and on
to its next maximum P(A). A cycle is a fixed point P(A) = A. Near an unstable focus P(A) > A (the
motion grows); A is doubled from a small start until P(A) < A, and Brent's method finds the root in
between: the innermost cycle that attracts from inside. The monodromy matrix Φ(T) of
Φ' = J(u(t), v(t)) Φ over one period gives the trivial multiplier (1: the motion along the cycle);
the other is det Φ(T) = exp(∮ div f dt) by Liouville's formula, taken from the integral itself: as an
eigenvalue of Φ it would carry an absolute round-off of about ε‖Φ‖ (1e-14 for van der Pol at μ = 3,
where the multiplier is 7e-16). The integral's error is bounded by the whole computation (fixed point,
period, integral) repeated at a looser tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.cycle.system import Autonomous
from vibcalc.analysis.support import lambdify_numeric
from vibcalc.errors import PhysicsError, codes

RTOL, ATOL = 1e-12, 1e-14  # the integration's tolerances (ATOL relative to the amplitude's scale)
SEARCH_RTOL = 1e-8  # the bracket's search (only the signs of P(A) − A matter there)
LOOSE_RTOL = 1e-10  # the cycle again at this tolerance: the difference bounds the error at RTOL
START = 1e-3  # the first amplitude tried, relative to the scale
MAX_DOUBLINGS = 40  # 0.001 × 2⁴⁰ ≈ 10⁹ times the scale
MAX_HALVINGS = 30
PERIODS_PER_LEG = 200  # a half-turn longer than this many linear periods: the motion does not return
ESCAPE = 1e8  # |u| beyond this many times the amplitude tried: the motion escapes
SAMPLES = 129  # points of the orbit kept for the plot and the JSON


@dataclass(frozen=True)
class Orbit:
    """One turn from the maximum u = A at rest: back to the maximum P(A) after T."""

    start: float  # A
    lower: float  # u at the minimum
    returned: float  # P(A)
    period: float  # the return time T


@dataclass(frozen=True)
class Shot:
    """The cycle found: the orbit through the fixed point, its monodromy, the search's trace."""

    orbit: Orbit
    monodromy: tuple[tuple[float, float], tuple[float, float]]
    multipliers: tuple[complex, complex]  # the trivial one (Φ's eigenvalue nearest 1), exp(∮ div f dt)
    divergence_integral: float  # ∮ div f dt = ln ρ, ρ the nontrivial multiplier (Liouville's formula)
    divergence_error: float  # a bound on its error: the difference to the cycle at LOOSE_RTOL
    period_error: float  # a bound on T's error, the same way
    amplitude_error: float  # a bound on the fixed point's (A's) error, the same way; and on the minimum's
    times: tuple[float, ...]
    positions: tuple[float, ...]  # u(t) over one period
    velocities: tuple[float, ...]
    bracket: tuple[float, float]
    evaluations: int  # turns integrated in the search


class _Flow:
    """u'' = F(u, v) as numbers: the right-hand side, its Jacobian, one turn of the return map."""

    def __init__(self, system: Autonomous, deadline: Any):
        u, v = system.u, system.v
        F = system.acceleration.xreplace(system.values)
        self.F = lambdify_numeric([u, v], F, modules="math")
        self.dFu = lambdify_numeric([u, v], sp.diff(F, u), modules="math")
        self.dFv = lambdify_numeric([u, v], sp.diff(F, v), modules="math")
        self.rtol = SEARCH_RTOL
        self.omega0 = math.sqrt(system.number(system.stiffness))
        self.deadline = deadline
        self.source = system.source
        self.turns = 0

    def rhs(self, _t: float, y: Any) -> list[float]:
        if self.deadline is not None:
            self.deadline.check()
        return [y[1], float(self.F(y[0], y[1]))]

    def variational(self, _t: float, y: Any) -> list[float]:
        if self.deadline is not None:
            self.deadline.check()
        u, v = y[0], y[1]
        a, b = float(self.dFu(u, v)), float(self.dFv(u, v))
        p11, p12, p21, p22 = y[2:6]
        return [v, float(self.F(u, v)), p21, p22, a * p11 + b * p21, a * p12 + b * p22, b]

    def _leg(self, y0: list[float], direction: int, scale: float) -> Any:
        """From y0 (at rest in u') to the next u' = 0 crossed in ``direction``; None if it does not come."""
        from scipy.integrate import solve_ivp

        def turning(_t, y):
            return y[1]

        turning.terminal = True  # type: ignore[attr-defined]
        turning.direction = direction  # type: ignore[attr-defined]

        def escape(_t, y):
            return ESCAPE * scale - abs(y[0])

        escape.terminal = True  # type: ignore[attr-defined]
        span = PERIODS_PER_LEG * 2 * math.pi / self.omega0
        out = solve_ivp(
            self.rhs, (0.0, span), y0, method="DOP853", rtol=self.rtol, atol=ATOL * scale,
            events=(turning, escape), dense_output=False,
        )  # fmt: skip
        if out.status != 1 or not len(out.t_events[0]):
            return None
        return float(out.t_events[0][0]), [float(x) for x in out.y_events[0][0]]

    def turn(self, amplitude: float) -> Orbit | None:
        """One turn of the return map from u = ``amplitude`` at rest; None: the motion escapes or stops."""
        self.turns += 1
        scale = abs(amplitude)
        first = self._leg([amplitude, 0.0], +1, scale)
        if first is None:
            return None
        second = self._leg([first[1][0], 0.0], -1, scale)
        if second is None:
            return None
        return Orbit(amplitude, first[1][0], second[1][0], first[0] + second[0])


def _refuse(why: str, hint: str, source: Any) -> PhysicsError:
    return PhysicsError(f"cycle: {why}", hint=hint, source=source, code=codes.PHYSICS)


def shoot(system: Autonomous, scale: float = 1.0, deadline: Any = None) -> Shot:
    """The innermost attracting limit cycle about the unstable equilibrium of ``system``, by shooting on
    the return map of the section u' = 0 (maxima of u), from ``START × scale``."""
    from scipy.optimize import brentq

    flow = _Flow(system, deadline)
    source = system.source

    def gap(amplitude: float) -> float:
        orbit = flow.turn(amplitude)
        if orbit is None:
            return math.nan
        return orbit.returned - amplitude

    low = START * scale
    g_low = gap(low)
    if not math.isfinite(g_low):
        raise _refuse(
            f"the motion released at {low:g} from the equilibrium does not come back to a maximum",
            "the equilibrium must be surrounded by oscillations ('vibcalc simulate' shows the motion)",
            source,
        )
    if g_low > 0:  # growing: double until the return map stops growing
        high, g_high = low, g_low
        for _ in range(MAX_DOUBLINGS):
            low, g_low = high, g_high
            high = 2 * high
            g_high = gap(high)
            if not math.isfinite(g_high):
                raise _refuse(
                    f"no limit cycle: the motion grows without bound (released at {high:.6g} it does not come "
                    "back to a maximum)",
                    "a limit cycle needs a nonlinear term that stops the growth (such as the x² of van der Pol's "
                    "mu*(1 - x^2)*x')",
                    source,
                )
            if g_high <= 0:
                break
        else:
            raise _refuse(
                f"no limit cycle: the motion grows without bound (released at {high:.6g}, one turn still "
                f"multiplies the amplitude by {1 + g_high / high:.6g})",
                "a limit cycle needs a nonlinear term that stops the growth",
                source,
            )
    else:  # already outside: halve until the motion grows
        high, g_high = low, g_low
        for _ in range(MAX_HALVINGS):
            high, g_high = low, g_low
            low = low / 2
            g_low = gap(low)
            if g_low > 0:
                break
        else:
            raise _refuse(
                f"no growth found down to an amplitude of {low:.3g}: the return map does not grow near the equilibrium",
                "'vibcalc simulate' shows the motion",
                source,
            )
    bracket = (low, high)

    def fixed_point(rtol: float) -> Orbit:
        """The cycle P(A) = A by Brent's method, the turns integrated at ``rtol``."""
        flow.rtol = rtol
        if gap(low) <= 0 or gap(high) > 0:  # a sign that the tighter integration does not confirm
            raise _refuse(
                f"the return map's growth changes sign between {low:.6g} and {high:.6g} only within round-off",
                "'vibcalc simulate' shows the motion",
                source,
            )
        orbit = flow.turn(brentq(gap, low, high, xtol=1e-14 * high, rtol=4 * 2.0**-52, maxiter=200))
        assert orbit is not None
        return orbit

    orbit = fixed_point(RTOL)  # the bracket's signs at SEARCH_RTOL; the fixed point at RTOL
    loose = fixed_point(LOOSE_RTOL)  # the whole cycle again, looser: how far its integral and period move
    loose_integral = float(_variational(flow, loose, LOOSE_RTOL, None).y[6, -1])
    flow.rtol = RTOL
    return _monodromy(flow, orbit, bracket, loose, loose_integral)


def _variational(flow: _Flow, orbit: Orbit, rtol: float, times: Any) -> Any:
    """The motion, Φ and ∫div f dt over one period of ``orbit`` at ``rtol`` (at ``times`` if given)."""
    from scipy.integrate import solve_ivp

    y0 = [orbit.start, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]
    return solve_ivp(
        flow.variational, (0.0, orbit.period), y0, method="DOP853", rtol=rtol, atol=ATOL * abs(orbit.start),
        t_eval=times,
    )  # fmt: skip


def _monodromy(flow: _Flow, orbit: Orbit, bracket: tuple[float, float], loose: Orbit, loose_integral: float) -> Shot:
    """The Shot of ``orbit``: Φ(T)'s trivial multiplier, ρ = exp(∮ div f dt), and the bounds on the integral
    and the period from the cycle at the looser tolerance (``loose``, ``loose_integral``), at least RTOL of each."""
    import numpy as np

    out = _variational(flow, orbit, RTOL, np.linspace(0.0, orbit.period, SAMPLES))
    end = out.y[:, -1]
    phi = np.array([[end[2], end[3]], [end[4], end[5]]])
    trivial = min((complex(x) for x in np.linalg.eigvals(phi)), key=lambda z: abs(z - 1))
    integral = float(end[6])
    error = max(abs(integral - loose_integral), RTOL * abs(integral))
    period_error = max(abs(orbit.period - loose.period), RTOL * orbit.period)
    amplitude_error = max(abs(orbit.start - loose.start), abs(orbit.lower - loose.lower), RTOL * orbit.start)
    return Shot(
        orbit,
        ((float(phi[0, 0]), float(phi[0, 1])), (float(phi[1, 0]), float(phi[1, 1]))),
        (trivial, complex(math.exp(integral))),
        integral,
        error,
        period_error,
        amplitude_error,
        tuple(float(t) for t in out.t),
        tuple(float(x) for x in out.y[0]),
        tuple(float(x) for x in out.y[1]),
        bracket,
        flow.turns,
    )
