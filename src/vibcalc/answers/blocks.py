"""The document blocks answers share: the summary, the equilibria, the modes table, the mode
shapes, the notes on the modes, the working. Each answer (:mod:`vibcalc.answers`) puts the
blocks it shows in reading order; the renderers draw them.

Why it is over 400 lines: every block that two or more answers draw lives here, so that no answer imports
another answer; each block is a short function, and the digits rule they share (a number to its bound) is
applied in one place.
"""

from __future__ import annotations

import math
from typing import Any

from vibcalc.document import Column, Equations, Matrix, Note, Statement, Summary, Table
from vibcalc.numeric.digits import number, rounded
from vibcalc.steps import supported_number, symbol_text

UNIT_COLUMNS = {  # unit → (plain key, label, unit)
    "rad/s": ("omega_rad_s", "ω", "rad/s"),
    "hz": ("f_hz", "f", "Hz"),
    "rpm": ("n_rpm", "n", "rpm"),
}

MODE_WORDS = {
    "rigid-body": "a rigid-body mode (ω = 0): nothing restores the motion, the system moves along it freely",
    "unstable": "unstable (a real eigenvalue s > 0, ω² < 0 undamped): a small disturbance grows as e^(s·t) "
    "instead of oscillating",
    "overdamped": "a real eigenvalue s < 0 (overdamped): it decays as e^(s·t) without oscillating, "
    "with the time constant τ = −1/s",
    "massless": "a direction without inertia, condensed statically: it has no vibration of its own",
    "critically-damped": "critically damped (ζ = 1): it returns to the equilibrium fastest without oscillating",
    "flutter": "flutter (complex s with Re s > 0): a small disturbance oscillates with a growing amplitude",
    "flutter-decaying": "the decaying member (s = −a ± ib) of a flutter pair: nothing dissipates here, its "
    "partner s = a ± ib grows, and the system is unstable (no damping ratio: neither member is damped)",
    "divergence-decaying": "the decaying member (s = −a) of a divergence pair: nothing dissipates here, its "
    "partner s = +a grows, and the system is unstable (it decays as e^(s·t) with τ = −1/s, but no damping "
    "does it)",
}


def in_unit(omega: float | None, unit: str) -> float | None:
    """ω [rad/s] in the chosen unit."""
    if omega is None:
        return None
    return {"rad/s": omega, "hz": omega / (2 * math.pi), "rpm": omega * 60 / (2 * math.pi)}[unit]


def quiet_value(value: float | None, error: float) -> str:
    """A number for ``-q``: the digits its error bound supports, up to 12, trailing zeros too (as the tables
    and ``freq -q``), "-" where not even the first digit is.

    >>> quiet_value(2.2119353170123, 1.4e-10), quiet_value(2.0, 0.0), quiet_value(3.0, 5.0)
    ('2.21193532', '2.00000000000', '-')
    """
    if value is None:
        return "-"
    shown = rounded(float(value), error, most=12)
    return "-" if shown is None else number(shown, 12)


def plural(n: int, word: str) -> str:
    """'1 mode', '2 modes'."""
    return f"{n} {word}" + ("" if n == 1 else "s")


def names(texts) -> str:
    """Names as people read them (θ₁, ω)."""
    return ", ".join(symbol_text(n) for n in texts)


_FIELD_WORDS = {"string": "displacement", "rod": "axial displacement", "shaft": "angle of twist", "beam": "deflection"}


def summary(problem, reduced) -> Summary:
    """The head: title, file, the DOF count in words (and the coordinates kept)."""
    generalized, implicit = reduced.generalized, reduced.implicit
    if problem.dof is None:  # a continuous member: its field b(x), and the lumped coordinates beside it
        kind = problem.elements[-1][0]
        sentence = f"a continuous {kind}, its {_FIELD_WORDS.get(kind, 'displacement')} {names(problem.fields)}"
        if len(problem.fields) > 1:  # several members: each one's field
            kinds = [k for k, _ in problem.elements[-len(problem.fields) :]]
            sentence = f"{len(problem.fields)} continuous members: " + ", ".join(
                f"a {k}'s {_FIELD_WORDS.get(k, 'displacement')} {field}"
                for k, field in zip(kinds, problem.fields, strict=True)
            )
        if problem.coordinates:
            sentence += (
                f", beside {plural(len(problem.coordinates), 'lumped coordinate')} ({names(problem.coordinates)})"
            )
        return Summary(
            problem.title,
            problem.file,
            None,
            (*problem.fields, *problem.coordinates),
            (),
            sentence + ": infinitely many degrees of freedom",
        )
    sentence = (
        f"{plural(len(problem.coordinates), 'coordinate')} ({names(problem.coordinates)}), "
        f"{plural(len(problem.constraints), 'constraint')}: {plural(problem.dof, 'degree')} of freedom"
    )
    if problem.motion_dof is not None:  # velocity constraints: fewer independent speeds than coordinates
        rows = problem.dof - problem.motion_dof
        sentence += (
            f"; {plural(len(problem.velocity_constraints), 'velocity constraint')} ({plural(rows, 'row')}): "
            f"{plural(problem.motion_dof, 'motion degree')} of freedom"
        )
    if generalized and implicit:  # x, y on a circle: kept, with the constraint and a multiplier
        sentence += (
            f"; coordinates kept: {names(generalized)}, tied by {plural(implicit, 'constraint')} "
            f"kept with {'a multiplier' if implicit == 1 else 'multipliers'}"
        )
    elif generalized and not reduced.independent:
        sentence += f"; generalized coordinates: {names(generalized)}"
    if reduced.independent:  # velocity constraints: which speeds are the motion's, which follow
        by_rates = [c for c in reduced.dependent if c not in reduced.by_position]
        parts = [f"{names(by_rates)} (their rates fixed by the velocity constraints)"] if by_rates else []
        if reduced.by_position:
            fixing = "constraint" if len(reduced.by_position) == implicit == 1 else "constraints"
            parts.insert(0, f"{names(reduced.by_position)} (fixed by the position {fixing})")
        sentence += (
            f"; independent coordinates (their speeds the motion's degrees of freedom): {names(reduced.independent)}"
            f"; dependent: {', '.join(parts)}"
        )
    return Summary(
        problem.title,
        problem.file,
        problem.dof,
        problem.coordinates,
        generalized,
        sentence,
        independent=reduced.independent,
        dependent=reduced.dependent,
    )


def equilibria(statics, values: dict | None = None) -> list[Statement]:
    """The chosen equilibrium first, then the others (muted); each closed form that is not a number itself
    with its number at the parameters' ``values`` beside it (what JSON's ``value`` is)."""
    import sympy as sp

    from vibcalc.render import json as js

    if statics is None:
        return []
    out = []
    ordered = [e for e in statics.equilibria if e.chosen] + [e for e in statics.equilibria if not e.chosen]
    for eq in ordered:
        # a statement, not a question: Eq's check whether a name equals its value (≈ 0.2 ms each, 320 of them for a
        # 10-link pendulum's 32 equilibria) could only ever turn one into True or False
        formulas = tuple(
            sp.Eq(sp.Symbol(str(q)), supported_number(value, eq.errors.get(q)), evaluate=False)
            for q, value in eq.values.items()
        )
        numbers = tuple(
            None if values is None or getattr(f.rhs, "is_Number", True) else js.number(f.rhs, values) for f in formulas
        )
        words = eq.stability
        if eq.stability == "conditional" and eq.condition is not None:  # the condition, where it is known
            from vibcalc.working.statics import condition_words

            words = f"conditional: stable if {condition_words(eq.condition)}"
        if eq.chosen:
            out.append(Statement("equilibrium", "equilibrium", formulas, words, numbers=numbers))
        else:
            out.append(
                Statement("other-equilibrium", "other equilibrium", formulas, words, muted=True, numbers=numbers)
            )
    return out


def no_motion(reduced) -> list[Statement]:
    """Where the constraints fix every coordinate (a :class:`~vibcalc.answers.parts.Reduced` with 0 degrees of
    freedom): their values and that there is no motion to analyse, in place of an empty equilibrium and
    modes table; nothing otherwise."""
    from vibcalc.working.model import no_motion_reason

    if not reduced.fixed:
        return []
    return [Statement("no-motion", "no motion", reduced.fixed, no_motion_reason(reduced.fixed))]


def kind_text(mode) -> str:
    """'oscillatory', or 'unstable (grows as e^(3.13·t))' with the growth rate."""
    if mode.kind == "unstable" and mode.growth_rate is not None:
        return f"unstable (grows as e^({mode.growth_rate:.6g}·t))"
    return mode.kind


def shown_eigenvalues(mode) -> tuple | None:
    """The real eigenvalues s a mode's row shows (a real root, a divergence s = ±σ); None where the row's
    other columns say it already: a pair s = −ζω ± iω_d (ω = |s|, ζ, ω_d), ±iω undamped, s = 0 of a free
    direction."""
    values = tuple(mode.eigenvalues)
    if not values or all(s == 0 for s in values) or any(s.imag != 0 for s in values):
        return None
    return values


def _rates(mode) -> list:
    """ζ, ω_d, the growth rate, the real eigenvalues and τ of a mode's row, each rounded to the digits its
    eigenvalue's bound e supports where one is known: |δω_d|, |δσ|, |δs| ≤ e, |δζ| ≤ 2e/|s| (an overdamped
    mode's ζ its own bound, from both roots), |δτ| ≤ e/(s² − e·|s|)."""
    values = [mode.zeta, mode.omega_d, mode.growth_rate, shown_eigenvalues(mode), mode.time_constant]
    error = getattr(mode, "eigenvalue_error", None)  # member modes have none
    if error is None:
        return values
    zeta, omega_d, growth, eigenvalues, tau = values
    size = mode.modulus or (abs(mode.eigenvalues[0]) if mode.eigenvalues else 0.0)
    zeta_error = getattr(mode, "zeta_error", None)  # an overdamped mode's own, from both its roots
    zeta_error = 2 * error / size if zeta_error is None and size else zeta_error
    zeta = rounded(zeta, zeta_error) if zeta and zeta_error is not None else zeta
    eigenvalues = None if eigenvalues is None else tuple(_rounded_real(s, error) for s in eigenvalues)
    if tau is not None:
        s = abs(mode.eigenvalues[0].real)
        tau = rounded(tau, error / (s * (s - error))) if s > error else None
    return [zeta, rounded(omega_d, error), rounded(growth, error), eigenvalues, tau]


def _rounded_real(s: complex, error: float):
    """A real eigenvalue s rounded to its bound (:class:`~vibcalc.document.Shown`); a complex one, or one
    whose first digit is not known, as it is."""
    value = rounded(s.real, error) if s.imag == 0 else None
    return s if value is None else value


def modes_table(modes, unit: str) -> Table:
    """One row a mode: the kind, its frequency (|s| of a damped pair) in the chosen unit, f, period,
    ζ and ω_d of the same eigenvalue, the growth rate, a real eigenvalue s and its time constant, the
    closed forms: ω's, ζ's, an unstable mode's growth rate σ's (in a column of its own, never as an ω).
    The undamped system's frequencies are not here (:func:`undamped_table`)."""
    key, label, unit_text = UNIT_COLUMNS[unit]
    columns = [
        Column("mode", "mode", kind="text"),
        Column("kind", "kind", kind="text"),
        Column(key, label, unit_text, kind="number"),
    ]
    if unit == "rad/s":
        columns.append(Column("f_hz", "f", "Hz", kind="number"))
    columns += [
        Column("period_s", "period", "s", kind="number"),
        Column("zeta", "ζ", kind="number", sparse=True),
        Column("omega_d_rad_s", "ω_d", "rad/s", kind="number", sparse=True),
        Column("growth_per_s", "growth rate σ", "1/s", kind="number", sparse=True),
        Column("eigenvalues_per_s", "s", "1/s", kind="number", sparse=True),
        Column("time_constant_s", "τ", "s", kind="number", sparse=True),
        Column("closed_form", "ω closed form", kind="expr", sparse=True),
        Column("zeta_closed_form", "ζ closed form", kind="expr", sparse=True),
        # last, so that the columns before it keep their places in plain and tsv
        Column("growth_rate_closed_form", "σ closed form", kind="expr", sparse=True),
    ]
    rows = []
    for mode in modes:
        error = getattr(mode, "omega_error", None)  # a numeric ω's bound: only the digits ω ± it share
        bound = (lambda v, e: rounded(v, e)) if error is not None and mode.omega else (lambda v, e: v)
        row: list[Any] = [str(mode.index), mode.kind, bound(in_unit(mode.omega, unit), in_unit(error, unit))]
        if unit == "rad/s":
            row.append(bound(mode.frequency_hz, in_unit(error, "hz")))
        # T = 2π/w (w = ω_d, or ω undamped) is known to 2π e/(w(w − e)) when |δw| ≤ e (the eigenvalue's bound)
        w = None if mode.period is None else 2 * math.pi / mode.period
        period = None if error is None or w is None or error >= w else 2 * math.pi * error / (w * (w - error))
        row += [bound(mode.period, period), *_rates(mode)]
        row += [mode.closed_form, mode.zeta_closed_form, mode.growth_rate_closed_form]
        rows.append(tuple(row))
    return Table("modes", "natural frequencies", tuple(columns), tuple(rows))


def undamped_table(modes, unit: str) -> list[Table]:
    """The undamped system's natural frequencies (C = 0: det(K − ω²M) = 0) beside the damped modes whose
    |s| they differ from — another problem's numbers, so apart from the modes table and labelled so."""
    # (the two real roots of an overdamped mode carry its ω_n too: the notes name it once, for the pair)
    paired = [md for md in modes if md.omega_n is not None and md.modulus is not None and md.kind != "overdamped"]
    if not any(abs(md.omega_n - md.modulus) > 1e-9 * md.modulus for md in paired):
        return []
    key, label, unit_text = UNIT_COLUMNS[unit]
    columns = (
        Column("mode", "mode", kind="text"),
        Column(f"undamped_{key}", f"undamped {label}", unit_text, kind="number"),
    )
    rows = tuple((str(md.index), in_unit(md.omega_n, unit)) for md in paired)
    return [Table("undamped", "undamped natural frequencies (C = 0, det(K − ω²M) = 0)", columns, rows)]


def shape_tables(modal) -> list[Table]:
    """The mode shapes: closed forms, largest component 1, mass-normalised (one column a mode)."""
    import sympy as sp

    out = []
    for attribute, key, title, kind in (
        ("shape_closed_form", "closed-form-shapes", "closed-form shapes", "expr"),
        ("shape", "shapes", "mode shapes (largest component 1)", "number"),
        (
            "shape_phase_deg",
            "shape-phases",
            "phases of the shapes, in degrees (entries not in phase: φₖ = shapeₖ·e^(i·phaseₖ))",
            "number",
        ),
        ("shape_mass_normalised", "mass-normalised-shapes", "mass-normalised shapes (φᵀMφ = 1)", "number"),
    ):
        shaped = [md for md in modal.modes if getattr(md, attribute) is not None]
        if not shaped:
            continue
        columns = (Column("coordinate", "coordinate", kind="expr"),) + tuple(
            Column(f"mode{md.index}", f"mode {md.index}", kind=kind, digits=6) for md in shaped
        )
        rows = tuple(
            (sp.Symbol(name), *[_known(getattr(md, attribute)[i]) for md in shaped])
            for i, name in enumerate(modal.coordinates)
        )
        out.append(Table(key, title, columns, rows))
    return out


def _known(value):
    """A shape's entry, or None (drawn '-') for NaN: an amplitude the linearization does not fix (a
    velocity-constrained system's dependent coordinate in a mode with s = 0)."""
    return None if isinstance(value, float) and value != value else value


def selection_notes(modal) -> list[Note]:
    """--modes N: which modes the table holds (growing modes first, then the lowest frequencies)."""
    selection = modal.selection
    if selection is None:
        return []
    requested, total = selection
    if requested >= total:
        return [Note(f"all {plural(total, 'mode')} (--modes {requested} asks for at least as many as there are)")]
    which = "the lowest" if requested == 1 else f"the {requested} lowest"
    return [Note(f"{which} of {total} modes (--modes {requested}): growing modes first, then by frequency")]


def mode_notes(modes) -> list[Note]:
    """What a rigid-body, unstable, overdamped... mode means, in words; the two real roots of one overdamped
    mode with its ω_n and ζ."""
    notes = [Note(f"mode {md.index} is {MODE_WORDS[md.kind]}") for md in modes if md.kind in MODE_WORDS]
    pairs: dict[tuple[float, float], list] = {}
    for md in modes:
        if md.kind == "overdamped" and md.zeta is not None and md.omega_n is not None:
            pairs.setdefault((md.omega_n, md.zeta), []).append(md)
    for (omega_n, zeta), found in pairs.items():
        if len(found) != 2:
            continue
        omega_text, zeta_text = _overdamped_numbers(omega_n, zeta, found)
        notes.append(
            Note(
                f"modes {found[0].index} and {found[1].index} are the two real roots s = −ζω_n ± ω_n√(ζ² − 1) of "
                f"one mode: ω_n = {omega_text} rad/s, ζ = {zeta_text} > 1 (overdamped)"
            )
        )
    return notes


def _overdamped_numbers(omega_n: float, zeta: float, pair: list) -> tuple[str, str]:
    """ω_n = √(s₁s₂) and ζ of an overdamped mode's two roots, each to the digits its bound supports where the
    roots have one (|δω_n| ≤ ω_n/2·(e₁/|s₁| + e₂/|s₂|); ζ's own bound), else to 10."""
    errors = [getattr(md, "eigenvalue_error", None) for md in pair]
    sizes = [abs(md.eigenvalues[0]) for md in pair]
    if None in errors or 0 in sizes:
        return number(omega_n, 10), number(zeta, 10)
    omega_error = omega_n / 2 * sum(e / s for e, s in zip(errors, sizes, strict=True))
    zeta_error = getattr(pair[0], "zeta_error", None)
    shown_zeta = rounded(zeta, zeta_error) if zeta_error is not None else zeta
    return number(rounded(omega_n, omega_error), 10), number(shown_zeta, 10)


# the steps whose equations a reader cites, numbered in LaTeX: the equations of motion, the characteristic
# equation and the frequencies (a list of coordinates or the energies of the elements is not numbered)
CITED_STEPS = (
    "Lagrange's equations",
    "Linearized equations",
    "Equation of motion",
    "Equations of motion",
    "Characteristic equation",
    "Frequency equation",
    "Natural frequencies",
    "Undamped natural frequencies",
)


def step_blocks(steps) -> list[Equations]:
    """The working, one block a step; only the cited steps (:data:`CITED_STEPS`) numbered."""
    out = []
    for step in steps:
        formulas = step.formula if isinstance(step.formula, list) else [step.formula]
        cited = step.title.startswith(CITED_STEPS)
        out.append(Equations(step.title, tuple(formulas), step.explanation, numbered=cited))
    return out


def deflections(statics) -> list[Statement]:
    """The static stretch of each element at the equilibrium."""
    import sympy as sp

    if statics is None:
        return []
    return [
        Statement(
            "static-stretch",
            f"static stretch of {text}",
            (sp.Eq(sp.Symbol("delta_st"), supported_number(value, error), evaluate=False),),
            subject=text,
        )
        for (text, value), error in zip(statics.deflections, statics.deflection_errors(), strict=True)
    ]


def finite(x) -> float | None:
    """A number for a numeric column: None for a missing or non-finite one."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


NO_CLOSED_ROOTS = (
    "the roots ω² of the characteristic equation have no closed form (it has a factor of degree 3 or more "
    "that does not split into factors and quadratics): give the parameters values to get the frequencies"
)


def characteristic_blocks(matrices, characteristic) -> list:
    """A symbolic system whose roots have no closed form: what is known — M, K, det(K − ω²M) = 0 factored."""
    coordinates = matrices.coordinates
    return [
        Matrix("M", matrices.mass, coordinates),
        Matrix("K", matrices.stiffness, coordinates),
        Equations("Characteristic equation", (characteristic,), "det(K − ω²M) = 0, factored"),
        Note(NO_CLOSED_ROOTS),
    ]


def modal_blocks(findings, unit: str) -> list:
    """freq's body: the modes table, which modes it holds, the characteristic equation when there
    are no modes, and what the special modes mean."""
    modal = findings.modal
    out: list = [modes_table(modal.modes, unit), *undamped_table(modal.modes, unit), *selection_notes(modal)]
    if not modal.modes and modal.characteristic is not None:
        out += characteristic_blocks(findings.linear.matrices, modal.characteristic)
    return out + mode_notes(modal.modes)


def note_blocks(notes) -> list[Note]:
    """The notes under the results (kind "note": stderr beside the plain formats)."""
    return [Note(note.text, "note") for note in notes]
