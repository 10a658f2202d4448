"""The backbone of a one-degree-of-freedom system: its free frequency as a function of the amplitude.

Two answers, independent of each other:

* the **first correction** by the Lindstedt–Poincaré method (:class:`Lindstedt`): the equation of motion
  ``M(x) x'' + ½ M'(x) x'² + W'(x) = 0`` expanded about the equilibrium to third order in the deviation x
  (``M ≈ m₀ + m₁x + m₂x²``, ``W' ≈ k₁x + k₂x² + k₃x³``), time stretched as τ = ωt, and
  ``x = εx₁ + ε²x₂ + ε³x₃``, ``ω = ω₀ + εω₁ + ε²ω₂`` with x(0) = A, x'(0) = 0; at each order the term in
  cos τ (secular: it would grow as τ sin τ) is set to zero, which fixes ω₁ and ω₂. With a constant mass
  the result is Nayfeh & Mook's (Nonlinear Oscillations, ch. 2) ω ≈ ω₀[1 + (3a₃/(8ω₀²) − 5a₂²/(12ω₀⁴))A²]
  for x'' + ω₀²x + a₂x² + a₃x³ = 0. The series arithmetic is exact (sympy coefficients of cos nτ, sin nτ).
* the **exact curve** in numbers (:func:`exact_point`): the energy ½M(q)q̇² + W(q) = E with E = W(q₀ + A)
  (released from rest at the deviation A), both turning points found from the energy, and the period
  T = 2∫ √(M(q)/(2(E − W(q)))) dq between them, computed with q = c + h sin φ: the integrand is then
  smooth and periodic in φ and the midpoint rule converges exponentially (doubled until two agree).

W is the potential whose slope is the static equation: V − T₀ minus the work of the position-dependent
loads. Refused, with the reason: more than one degree of freedom, damping, velocity- or time-dependent
forces, implicit constraints, no restoring force, an amplitude past a separatrix, or an energy above a
barrier on the other side (the motion then escapes and does not return).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import sympy as sp

from vibcalc.analysis.backbone.exact import BackbonePoint, exact_point, numbers, separatrix_amplitude
from vibcalc.analysis.backbone.lindstedt import Expansion, Harmonics, Lindstedt, lindstedt
from vibcalc.analysis.backbone.system import Conservative, conservative_system
from vibcalc.errors import PhysicsError, UsageError, codes

DEFAULT_POINTS = 10  # the table's rows by default

__all__ = [
    "DEFAULT_POINTS",
    "Backbone",
    "BackbonePoint",
    "Conservative",
    "Expansion",
    "Harmonics",
    "Lindstedt",
    "backbone",
    "backbone_frequency",
    "conservative_system",
    "default_range",
    "exact_point",
    "lindstedt",
    "numbers",
]


# ---- the whole backbone ---------------------------------------------------------------------


@dataclass(frozen=True)
class Backbone:
    """The backbone of a one-degree-of-freedom system: the expansion, the first correction, the exact
    curve at the amplitudes asked for, and where the motion stops being periodic (None: no barrier)."""

    coordinate: str
    equilibrium: float | None
    omega0: float | None  # the linear frequency [rad/s]
    expansion: Expansion
    first: Lindstedt
    points: tuple[BackbonePoint, ...]
    limit: float | None  # the amplitude at the separatrix (released on the positive side)
    single: bool  # one amplitude asked for (else a table over a range)

    @property
    def correction(self) -> Any:
        """c in ω ≈ ω₀(1 + cA²) (sympy)."""
        return self.first.correction


def _nice_below(value: float) -> float:
    """The largest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10ⁿ at most ``value``."""
    exponent = math.floor(math.log10(value))
    for mantissa in (8, 6, 5, 4, 3, 2.5, 2, 1.5, 1):
        if mantissa * 10.0**exponent <= value * (1 + 1e-12):
            return mantissa * 10.0**exponent
    return 10.0**exponent


def default_range(limit: float | None, correction: float | None) -> float:
    """The table's largest amplitude: nine tenths of the separatrix's, else where the first correction
    reaches 30 %, else 1 (rounded down to a round number)."""
    if limit is not None and limit > 0:
        return _nice_below(0.9 * limit)
    if correction:
        return _nice_below(math.sqrt(0.3 / abs(correction)))
    return 1.0


def backbone(
    analysis: Any,
    amplitude: float | None = None,
    up_to: float | None = None,
    points: int = DEFAULT_POINTS,
) -> Backbone:
    """The backbone of the analysed problem: one ``amplitude`` (a deviation from the equilibrium, signed),
    or a table of ``points`` amplitudes up to ``up_to`` (default: :func:`default_range`)."""
    system = conservative_system(analysis)
    source = system.source
    modes = analysis.modes
    mode = modes[0] if modes else None
    if mode is None or mode.kind != "oscillatory" or (mode.omega is not None and mode.omega <= 0):
        what = "no restoring force" if mode is None or mode.kind in ("rigid-body", "massless") else "no oscillation"
        raise PhysicsError(
            f"backbone: {what} about the equilibrium (its linear mode is {mode.kind if mode else 'missing'}): "
            "the backbone starts from the linear frequency ω₀ > 0",
            hint="the backbone is of an oscillation about a stable equilibrium (a spring, gravity, ...)",
            source=source,
            code=codes.PHYSICS,
        )
    expansion = system.expansion()
    first = lindstedt(expansion)
    if mode.closed_form is not None:  # ω₀ as the modes write it (√(g/l), not √g/√l)
        first = replace(first, omega0=mode.closed_form)
    fully = analysis.problem.fully_numeric
    if not fully:
        return Backbone(system.q.name, None, mode.omega, expansion, first, (), None, amplitude is not None)
    numbers_ = numbers(system)
    limit = separatrix_amplitude(numbers_)
    c = float(sp.N(first.correction.xreplace(system.values).xreplace({first.amplitude: 1})))
    if first.correction.atoms(sp.Float):  # an equilibrium known in numbers: c is a number, not a formula
        first = replace(first, correction=sp.Float(c, 15) * first.amplitude**2)
    if amplitude is not None:
        amplitudes: Sequence[float] = (float(amplitude),)
    else:
        top = up_to if up_to is not None else default_range(limit, c)
        amplitudes = tuple(top * (k + 1) / points for k in range(points))
    omega0 = float(mode.omega)
    found = tuple(replace(exact_point(numbers_, a, source), omega_first=omega0 * (1 + c * a * a)) for a in amplitudes)
    return Backbone(system.q.name, numbers_.q0, mode.omega, expansion, first, found, limit, amplitude is not None)


def backbone_frequency(analysis: Any, amplitude: float) -> float | None:
    """ω of the free oscillation released from rest at the deviation ``amplitude`` (None where the
    backbone does not apply: several degrees of freedom, damping, forcing, ...; a refusal at this
    amplitude, past a separatrix, propagates)."""
    try:
        system = conservative_system(analysis)
        numbers_ = numbers(system)
    except (PhysicsError, UsageError):
        return None
    return exact_point(numbers_, amplitude, system.source).omega
