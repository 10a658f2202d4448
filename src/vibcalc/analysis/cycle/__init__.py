"""Limit cycles of a self-excited system with one degree of freedom: amplitude, period, stability.

Two answers, independent of each other:

* the **first approximation by averaging** (:func:`averaging`, Krylov–Bogoliubov): for
  u'' + ω₀²u = h(u, u') with h small, the amplitude a* where the averaged a' = G(a) vanishes and
  ω ≈ ω₀ + H(a*) (van der Pol: a* = 2, ω = 1 as μ → 0);
* the **cycle in numbers** (:func:`shoot`): shooting on the return map of the Poincaré section u' = 0,
  the period as the return time, the Floquet multipliers (one is 1, the monodromy matrix's; the other,
  exp∮div f dt by Liouville's formula with a bound on its error, says whether nearby motions are drawn
  onto the cycle).

The system must be autonomous and its equilibrium must repel (an unstable focus or node: a negative
linear damping); refused with the reason otherwise (a stable focus, a centre, time, several degrees of
freedom, a motion that grows without bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.cycle.averaging import Averaging, Root, averaging
from vibcalc.analysis.cycle.shooting import Orbit, Shot, shoot
from vibcalc.analysis.cycle.system import Autonomous, autonomous_system

MULTIPLIER_TOLERANCE = 1e-6  # |μ| within this of 1: neither drawn in nor pushed away (not decided)

__all__ = [
    "Autonomous",
    "Averaging",
    "LimitCycle",
    "Orbit",
    "Root",
    "Shot",
    "autonomous_system",
    "averaging",
    "limit_cycle",
    "shoot",
]


@dataclass(frozen=True)
class LimitCycle:
    """The limit cycle about the equilibrium: the system, the cycle found by shooting, the averaging's
    first approximation (None where h is not a polynomial)."""

    system: Autonomous
    shot: Shot
    first: Averaging | None

    @property
    def coordinate(self) -> str:
        return self.system.coordinate

    @property
    def equilibrium(self) -> float:
        """q₀, the coordinate at the equilibrium."""
        return self.system.number(self.system.equilibrium)

    @property
    def amplitude(self) -> float:
        """The largest deviation from the equilibrium on the cycle (u at its maximum)."""
        return self.shot.orbit.start

    @property
    def lower(self) -> float:
        """The deviation at the cycle's minimum (negative)."""
        return self.shot.orbit.lower

    @property
    def period(self) -> float:
        """T, s."""
        return self.shot.orbit.period

    @property
    def omega(self) -> float:
        """2π/T, rad/s."""
        return 2 * math.pi / self.period

    @property
    def multipliers(self) -> tuple[complex, complex]:
        """The Floquet multipliers, the trivial one (1: along the cycle) first."""
        return self.shot.multipliers

    @property
    def multiplier(self) -> float:
        """The nontrivial multiplier ρ = exp(∮ div f dt) (Liouville): positive, 0.0 only where it underflows."""
        return self.shot.multipliers[1].real

    @property
    def multiplier_error(self) -> float:
        """A bound on |ρ − the exact ρ|: ρ(e^δ − 1), δ the integral's bound."""
        return self.multiplier * math.expm1(self.shot.divergence_error)

    @property
    def exponent(self) -> float:
        """ln ρ / T = ∮ div f dt / T, 1/s: negative when nearby motions are drawn onto the cycle."""
        return self.shot.divergence_integral / self.period

    @property
    def exponent_error(self) -> float:
        """A bound on the exponent's error: the integral's and the period's bounds carried through I/T."""
        shot = self.shot
        return shot.divergence_error / self.period + abs(shot.divergence_integral) * shot.period_error / self.period**2

    @property
    def stability(self) -> str:
        """``stable`` (ρ < 1: the cycle attracts), ``unstable`` (ρ > 1) or ``neutral`` (ln ρ within its bound,
        or within MULTIPLIER_TOLERANCE, of 0)."""
        integral = self.shot.divergence_integral
        if abs(integral) <= max(MULTIPLIER_TOLERANCE, self.shot.divergence_error):
            return "neutral"
        return "stable" if integral < 0 else "unstable"

    @property
    def omega0(self) -> float:
        """The linear (undamped) ω₀ = √(∂(−F)/∂u), rad/s."""
        return math.sqrt(self.system.number(self.system.stiffness))

    @property
    def eigenvalues(self) -> tuple[complex, complex]:
        """The linearization's s at the equilibrium (Re s > 0)."""
        return self.system.eigenvalues


def limit_cycle(analysis: Any, deadline: Any = None) -> LimitCycle:
    """The limit cycle grown from the unstable equilibrium of the analysed one-DOF problem (refusals:
    :func:`autonomous_system`, :func:`shoot`)."""
    system = autonomous_system(analysis)
    scale = max(1.0, abs(system.number(system.equilibrium)))
    found = shoot(system, scale, deadline)
    return LimitCycle(system, found, averaging(system))
