"""The backbone of a conservative system: its free frequency as a function of the amplitude.

Several degrees of freedom: per linear mode its nonlinear normal mode by shooting with continuation
(:mod:`~vibcalc.analysis.backbone.nnm`, :class:`NormalModes`). One degree of freedom, two answers, independent
of each other:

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
loads. Refused, with the reason: damping, velocity- or time-dependent forces, implicit constraints, no
restoring force, an amplitude past a separatrix, or an energy above a barrier on the other side (the motion
then escapes and does not return); with several degrees of freedom also gyroscopic terms and a mode whose
continuation is lost.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import sympy as sp

from vibcalc.analysis import lines
from vibcalc.analysis.backbone.exact import BackbonePoint, exact_point, numbers, separatrix_amplitude
from vibcalc.analysis.backbone.lindstedt import Expansion, Harmonics, Lindstedt, lindstedt
from vibcalc.analysis.backbone.nnm import NormalMode, NormalModePoint, normal_mode
from vibcalc.analysis.backbone.system import Conservative, check_conservative, conservative_system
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
    "NormalMode",
    "NormalModePoint",
    "NormalModes",
    "backbone",
    "backbone_frequency",
    "conservative_system",
    "default_range",
    "exact_point",
    "lindstedt",
    "normal_mode",
    "normal_modes",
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
    reaches 30 %, else 1, rounded down to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 × 10ⁿ (the pendulum: 0.9π → 2.5).

    >>> default_range(math.pi, None)
    2.5
    """
    if limit is not None and limit > 0:
        return _nice_below(0.9 * limit)
    if correction:
        return _nice_below(math.sqrt(0.3 / abs(correction)))
    return 1.0


@dataclass(frozen=True)
class NormalModes:
    """The backbones of a system of several degrees of freedom: one nonlinear normal mode per linear mode."""

    coordinates: tuple[str, ...]
    equilibrium: tuple[float, ...]
    modes: tuple[NormalMode, ...]
    single: bool  # one amplitude asked for (else a table over a range)


def normal_modes(
    analysis: Any,
    equations: Any,
    amplitude: tuple[str, float] | None = None,
    up_to: float | None = None,
    points: int = DEFAULT_POINTS,
) -> NormalModes:
    """The nonlinear normal mode of each oscillatory linear mode: at ``amplitude`` (a coordinate and its
    deviation at release, the velocities zero), else at ``points`` deviations up to ``up_to`` (default 1) of
    each mode's largest coordinate. ``equations``: a function of ``analysis.mech`` giving the free equations
    of motion with ``rhs(t, y)``, y = (q, q̇) (``vibcalc.integrate.build_simulation``), called once the
    system is known to be conservative."""
    import numpy as np

    check_conservative(analysis)
    problem = analysis.problem
    source = problem.source
    missing = [p.name for p in problem.parameters if p.value is None]
    if missing:
        raise PhysicsError(
            f"backbone: the nonlinear normal modes integrate the motion: '{missing[0]}' needs a value",
            lines.parameter_line(problem, missing[0]),
            hint=f"give it one in the file or with --set {missing[0]}=...",
            source=source,
            code=codes.PHYSICS,
        )
    names = tuple(analysis.coordinate_names)
    chosen = analysis.search.chosen
    q0 = tuple(float(sp.N(chosen.values[q].xreplace(problem.values))) for q in analysis.forms.q)
    modes = analysis.modes
    if not modes or any(md.kind != "oscillatory" or not md.omega or md.shape is None for md in modes):
        raise PhysicsError(
            "backbone: every linear mode must be an oscillation about a stable equilibrium "
            f"(found: {', '.join(md.kind for md in modes) or 'none'})",
            _not_oscillating(problem, names, modes),
            hint="the nonlinear normal modes continue the linear modes of a stable equilibrium",
            source=source,
            code=codes.PHYSICS,
        )
    sim = equations(analysis.mech)
    out = []
    for md in modes:
        shape = np.array([float(x) for x in md.shape])
        if amplitude is not None:
            name, value = amplitude
            k = names.index(name)
            if abs(shape[k]) <= 1e-9 * float(np.max(np.abs(shape))):
                raise PhysicsError(
                    f"backbone: {name} does not move in mode {md.index} (its linear shape is zero there), "
                    f"so {name} = {value:g} names no motion of that mode",
                    hint="give the amplitude of a coordinate that moves in every mode, or a table (no --amplitude)",
                    source=source,
                    code=codes.PHYSICS,
                )
            amplitudes: tuple[float, ...] = (float(value),)
            reference: int | None = k
        else:
            top = up_to if up_to is not None else 1.0
            amplitudes = tuple(top * (j + 1) / points for j in range(points))
            reference = None
        out.append(
            normal_mode(
                sim,
                q0,
                names,
                md.index,
                float(md.omega),
                shape,
                amplitudes,
                reference,
                source,
                analysis.deadline,
                tuple(float(other.omega) for other in modes if other is not md),
            )  # fmt: skip
        )
    return NormalModes(names, q0, tuple(out), amplitude is not None)


def _not_oscillating(problem: Any, names: tuple, modes: Sequence) -> Any:
    """The line of the coordinate that moves most in the first mode that does not oscillate (None without one)."""
    bad = next((md for md in modes if md.kind != "oscillatory" or not md.omega), None)
    if bad is None or bad.shape is None:
        return None
    sizes = [abs(complex(x)) for x in bad.shape]
    return lines.coordinate_line(problem, names[sizes.index(max(sizes))])


def backbone(
    analysis: Any,
    amplitude: float | None = None,
    up_to: float | None = None,
    points: int = DEFAULT_POINTS,
) -> Backbone:
    """The backbone of the analysed problem: one ``amplitude`` (a deviation from the equilibrium, signed),
    or a table of ``points`` amplitudes up to ``up_to`` (default: :func:`default_range`). One degree of
    freedom; :func:`normal_modes` for several."""
    system = conservative_system(analysis)
    source = system.source
    modes = analysis.modes
    mode = modes[0] if modes else None
    if mode is None or mode.kind != "oscillatory" or (mode.omega is not None and mode.omega <= 0):
        what = "no restoring force" if mode is None or mode.kind in ("rigid-body", "massless") else "no oscillation"
        raise PhysicsError(
            f"backbone: {what} about the equilibrium (its linear mode is {mode.kind if mode else 'missing'}): "
            "the backbone starts from the linear frequency ω₀ > 0",
            lines.coordinate_line(analysis.problem, str(system.q)),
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
