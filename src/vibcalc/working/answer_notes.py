"""The notes under the answers: how they were found, from the stages that have run, in stage order.

Each note carries a :class:`NoteKind`, so that an answer keeps, leaves out or replaces a note by
what it says about the analysis, never by its wording.
"""

from __future__ import annotations

import enum
from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.records import frozen_record
from vibcalc.steps import eigenvalue_text, eigenvalue_texts

if TYPE_CHECKING:
    from vibcalc.analysis import (
        Analysis,
    )
    from vibcalc.analysis.equilibria.problem import ExcludedEquilibrium


class NoteKind(enum.Enum):
    """What a note is about (an answer selects notes by kind, never by their words)."""

    UNITS = "units"  # values written with a unit, used in SI units
    EXCITATION = "excitation"  # time-dependent forces left out of the free vibration
    FORCES_ACT = "forces-act"  # the simulation integrates them (simulate's own word for EXCITATION)
    EQUILIBRIA = "equilibria"  # how the equilibria were found
    TIME = "time"  # the time dependence of the linearization (forced, Floquet)
    STEADY = "steady"  # a cyclic coordinate eliminated (Routh)
    CONDENSATION = "condensation"  # a direction without inertia condensed out
    CLOSED_FORMS = "closed-forms"  # the characteristic polynomial and its roots
    STOPPED = "stopped"  # derive --show-steps: the small-oscillation analysis refused
    SIMULATION = "simulation"  # how verify simulates (a small mass for a massless direction)
    SWEEP = "sweep"  # how a sweep computed its grid
    RIGID = "rigid"  # a continuous member that nothing holds: its rigid-body modes
    WHIRL = "whirl"  # which gyroscopic modes whirl forward (with the spin), which backward
    OWN_FREQUENCY = "own-frequency"  # response --nonlinear: why the file's own forcing frequency has no steady state


@frozen_record
class Note:
    """One note under the answers: its kind and its sentence.

    >>> Note(NoteKind.UNITS, "values in SI units: m = 2 kg").text
    'values in SI units: m = 2 kg'
    """

    kind: NoteKind
    text: str


NUMERIC_TEXT = (
    "velocity constraints beside an implicit position constraint: the steady motion is linearized in numbers "
    "(the parameters' values put in first, second-order jets of each body's velocity and angular velocity, of V "
    "and of the constraints, the dependent coordinates solved by Newton); no symbolic T or Lagrange's equations"
)

EXCITATION_TEXT = (
    "time-dependent forces are excitation: they do not change the natural "
    "frequencies and are left out of the free-vibration analysis"
)


def notes(analysis: Analysis) -> list[Note]:
    """What the reader should know about how the answers were found, from the stages that have run, in order."""
    return [Note(kind, text) for kind, text in _notes(analysis)]


def _whirl(analysis: Analysis) -> str | None:
    """ "mode 1 whirls backward, mode 2 forward …" for a spinning frame's two tilts (None elsewhere)."""
    import cmath
    import math

    from vibcalc.analysis.whirl import spin_tilts, whirl_sense
    from vibcalc.steps import symbol_text

    found = spin_tilts(analysis.problem, analysis.problem.values)
    if found is None:
        return None
    a, b, omega = found
    names = list(analysis.coordinate_names)
    if a not in names or b not in names:
        return None
    said = []
    for md in analysis.modes:
        if md.shape is None or md.shape_phase_deg is None:
            continue
        phi = [float(x) * cmath.exp(1j * math.radians(float(p))) for x, p in zip(md.shape, md.shape_phase_deg)]
        sense = whirl_sense(phi[names.index(a)], phi[names.index(b)], omega)
        if sense is not None:
            said.append(f"mode {md.index} whirls {sense}")
    if not said:
        return None
    return (
        "; ".join(said) + f" (the spin axis' tilt {symbol_text(a)}, {symbol_text(b)} turns with the spin "
        "Ω: forward, or against it: backward)"
    )


def _notes(analysis: Analysis) -> list[tuple[NoteKind, str]]:
    from vibcalc.analysis.equilibria.closed import NOT_SOUGHT
    from vibcalc.runtime.deadline import BEYOND_LIMITS

    out: list[tuple[NoteKind, str]] = []

    def add(kind: NoteKind, text: str) -> None:
        out.append((kind, text))

    if analysis.has("forms") and analysis.forms.excitation:
        add(NoteKind.EXCITATION, EXCITATION_TEXT)
    if analysis.has("search"):
        search = analysis.search
        if search.symbolic_failure and search.numbers_first and search.symbolic_failure.startswith(NOT_SOUGHT):
            detail = search.symbolic_failure.removeprefix(NOT_SOUGHT).lstrip(": ")
            add(
                NoteKind.EQUILIBRIA,
                f"the equilibria's closed forms were not sought for {detail}: sympy's solve takes seconds on "
                "such equations or finds none (decided by their form, not by a clock); they are given in numbers",
            )
        elif search.symbolic_failure and search.numbers_first:
            failure = search.symbolic_failure
            why = f"was {BEYOND_LIMITS}" if failure == BEYOND_LIMITS else f"failed ({failure})"
            add(
                NoteKind.EQUILIBRIA,
                f"the symbolic solve for the equilibria's closed forms {why}; they are given in numbers",
            )
        elif search.symbolic_failure:
            how = "at the starting point" if search.equilibria[0].how == "start" else "numerically"
            if search.symbolic_failure == BEYOND_LIMITS:
                add(
                    NoteKind.EQUILIBRIA,
                    f"the symbolic search for every equilibrium was {BEYOND_LIMITS}; one was found {how}",
                )
            else:
                add(
                    NoteKind.EQUILIBRIA,
                    f"the symbolic search for every equilibrium failed ({search.symbolic_failure}); "
                    f"one was found {how}",
                )
        for excluded in search.excluded:
            add(NoteKind.EQUILIBRIA, excluded_text(excluded, analysis.forms.values))
        for name in search.undeclared:
            add(
                NoteKind.EQUILIBRIA,
                f"the coordinate {name} is negative at an equilibrium listed, and enters the potential as |{name}| "
                f"(a length's √({name}²)): if {name} cannot be negative, declare it, 'coordinates: {name} > 0', and "
                f"the roots at {name} < 0 are left out",
            )
        if search.kinks:
            points = "a point" if search.kinks == 1 else f"{search.kinks} points"
            add(
                NoteKind.EQUILIBRIA,
                f"{points} where the potential energy has a kink (|x| at 0, a spring whose two ends meet) "
                "left out: it is not differentiable there, so no equilibrium to linearize about",
            )
        if search.search_limit:
            add(
                NoteKind.EQUILIBRIA,
                f"the numeric search for equilibria stops at {search.search_limit} of them: others may exist",
            )
        if search.none_stable and analysis.equilibrium.stability != "stable":
            if search.complete:
                add(NoteKind.EQUILIBRIA, "no stable equilibrium exists; the one analysed is unstable")
            else:
                found = len(search.equilibria)
                add(
                    NoteKind.EQUILIBRIA,
                    (
                        "the one equilibrium found is not stable"
                        if found == 1
                        else f"none of the {found} equilibria found is stable"
                    )
                    + "; the search, from a spread of starting points, cannot prove that no "
                    "stable one exists (--about starts it elsewhere)",
                )
        out.extend((NoteKind.TIME, text) for text in time_notes(analysis))
    if analysis.has("constrained") and (motion := analysis.constrained) is not None and motion.numeric is not None:
        add(NoteKind.STEADY, NUMERIC_TEXT)
    if analysis.has("constrained") and analysis.constrained is not None and analysis.has("modes"):
        add(NoteKind.STEADY, dependent_text(analysis))
    if analysis.problem.steady and analysis.has("steady") and (steady := analysis.steady) is not None:
        add(
            NoteKind.STEADY,
            f"{steady.cyclic} is cyclic: it is eliminated through its conserved momentum (Routh's procedure) "
            f"and the steady motion turns at {steady.cyclic}' = {sp.sstr(steady.rate)}; mode shapes show "
            f"{', '.join(steady.kept)} ({steady.cyclic} follows from p_{steady.cyclic}), and {steady.cyclic} "
            "itself is a rigid-body mode",
        )
        for rate in steady.other_rates:
            value = rate.xreplace(analysis.forms.values)
            shown = f"{float(value):.6g}" if not value.free_symbols else sp.sstr(rate)
            add(
                NoteKind.STEADY,
                f"another steady motion passes through the same values, turning at {steady.cyclic}' = {shown} "
                "(a top's fast precession beside its slow one); the slower is the one analysed",
            )
    if analysis.has("condensation") and (condensation := analysis.condensation) is not None:
        add(
            NoteKind.CONDENSATION,
            "the mass matrix is singular"
            + (" (at every configuration)" if condensation.everywhere else " at this configuration")
            + f": a direction moves no mass, so {', '.join(condensation.condensed)} is condensed out statically "
            "(springs in series); that direction has no vibration of its own (an infinite frequency in the "
            "limit of a vanishing mass)",
        )
    if analysis.has("closed_forms"):
        closed = analysis.closed_forms
        if closed.polynomial_failure == BEYOND_LIMITS:
            add(NoteKind.CLOSED_FORMS, f"the characteristic polynomial was {BEYOND_LIMITS}; frequencies are numeric")
        elif closed.polynomial_failure:
            add(
                NoteKind.CLOSED_FORMS,
                f"the characteristic polynomial could not be formed ({closed.polynomial_failure}); "
                "frequencies are numeric",
            )
        numbers = analysis.has("modes") and any(md.omega is not None for md in analysis.modes)
        if closed.no_closed_roots and numbers:
            add(NoteKind.CLOSED_FORMS, "the characteristic equation has no closed-form roots; frequencies are numeric")
        if closed.roots is not None and not closed.ordered and analysis.has("modes") and not numbers:
            add(
                NoteKind.CLOSED_FORMS,
                "the order of the modes is not decided: sympy cannot prove which frequency is lower for every "
                "value of the parameters; the modes are listed as found",
            )
    if analysis.has("modes") and (whirl := _whirl(analysis)) is not None:
        add(NoteKind.WHIRL, whirl)
    return out


def excluded_text(excluded: ExcludedEquilibrium, values: dict) -> str:
    """A root of the static equations outside a declared range, named with the reason it is left out."""
    from vibcalc.analysis.equilibria.ranges import outside_text, value_text

    point = ", ".join(f"{q} = {value_text(v, values)}" for q, v in excluded.equilibrium.values.items())
    return f"the root {point} of the static equations is not listed as an equilibrium: {outside_text(excluded, values)}"


def dependent_text(analysis: Analysis) -> str:
    """What a velocity-constrained system's shapes say of its dependent coordinates, and where they say
    nothing (a mode with s = 0)."""
    names = list(analysis.coordinate_names)
    motion = analysis.constrained
    assert motion is not None
    dependent = [i for i, name in enumerate(names) if name not in motion.independent]
    text = (
        f"the shapes' entries of the dependent coordinates {', '.join(names[i] for i in dependent)} follow from "
        "the linearized constraints: in a mode δq = φ e^(s·t) they solve P φ + s R φ = 0 (the position "
        "constraints' rows Φ_q, and A(q) q̇ = 0 linearized about the steady rates: P = ∂(A q̇*)/∂q, R = A)"
    )
    unknown = [
        md.index for md in analysis.modes if md.shape is not None and any(md.shape[i] != md.shape[i] for i in dependent)
    ]
    if unknown:
        which = "mode" if len(unknown) == 1 else "modes"
        text += (
            f"; in {which} {', '.join(map(str, unknown))} (s = 0) the velocity constraints fix their rates, not "
            "their positions (the steady motion shifted along them is one too): no entry there (null)"
        )
    return text


def time_notes(analysis: Analysis) -> list[str]:
    """What the time dependence of the linearization means for the answers."""
    variation = analysis.time_variation
    if variation.kind == "forced" and not analysis.forms.excitation:
        return [
            "the prescribed motion forces the system without changing its coefficients: forced vibration; "
            "the natural frequencies are those of the free part"
        ]
    result = analysis.floquet
    if result is None:
        return []
    multipliers = ", ".join(eigenvalue_texts(result.multipliers, result.multiplier_errors))
    exponents = ", ".join(
        _complex(e, d) if upper is None else f"≤ {_upward(upper)}"  # δμ ≥ |μ|: Re ln(μ)/T known from above only
        for e, d, upper in zip(result.exponents, result.exponent_errors, result.exponent_upper_bounds, strict=True)
    )
    upper = result.growth_rate_upper_bound
    growth = eigenvalue_text(result.growth_rate, result.growth_rate_error) if upper is None else f"≤ {_upward(upper)}"
    verdict = (
        f"unstable: small motions grow like exp({growth} t)"
        if result.stability == "unstable"
        else "stable: every |μ| ≤ 1"
    )
    period = eigenvalue_text(result.period, None)  # T from the parameters: exact but for round-off
    return [
        f"Floquet analysis: the linearized coefficients are periodic in t (period T = {period} s), "
        "so there are no natural frequencies; "
        f"multipliers μ = {multipliers}; characteristic exponents ln(μ)/T = {exponents} 1/s; {verdict}"
    ]


def _upward(x: float) -> str:
    """``x`` to 3 significant figures, rounded toward +∞ (an upper bound stays one).

    >>> _upward(-9.5331), _upward(2.0001)
    ('-9.53', '2.01')
    """
    from decimal import ROUND_CEILING, Decimal

    exponent = Decimal(repr(x)).adjusted() - 2
    return str(Decimal(repr(x)).quantize(Decimal(1).scaleb(exponent), rounding=ROUND_CEILING).normalize())


def _complex(z: complex, error: float) -> str:
    """A characteristic exponent a + bi, each part to the digits its bound supports; a real part within the
    bound of 0 is 0 (an undamped system's |μ| = 1)."""
    real = "0" if abs(z.real) <= error or abs(z.real) <= 1e-9 * max(1.0, abs(z)) else eigenvalue_text(z.real, error)
    if abs(z.imag) <= 1e-12 * max(1.0, abs(z)):
        return real
    sign = "+" if z.imag >= 0 else "−"
    return f"{real} {sign} {eigenvalue_text(abs(z.imag), error)}i"
