"""The document: a report as typed blocks, built once per command, drawn by every renderer.

:func:`document` decides *what* is shown — which tables, columns, equations,
notes and verdict — so that every format shows the same results; the
renderers in :mod:`vibcalc.render` decide only *how* each kind of block is
drawn, and never look at the command. Adding a result to every format is
one block (or one column) here.

Why it is over 400 lines: the block types and the builder of every command's
blocks are kept together on purpose, so that adding a command's results to
every format is one place; the new commands (response, sweep, simulate) add
their builders here in parallel branches, and the builders are to move into a
module per command once those have landed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from vibcalc.steps import Labelled, symbol_text

# ---- the blocks -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Summary:
    """The document's head: title, file, the DOF count in words and in fields."""

    title: str
    file: str
    dof: int
    coordinates: tuple[str, ...]
    generalized: tuple[str, ...]
    sentence: str


@dataclass(frozen=True)
class Heading:
    text: str


@dataclass(frozen=True)
class Statement:
    """``label: a = 1, b = 2 (words)`` on one line; ``key`` names it in plain output."""

    key: str
    label: str
    formulas: tuple  # sympy Eq
    words: str = ""
    muted: bool = False


@dataclass(frozen=True)
class Equations:
    """A titled group of equations (one step of the working): sympy objects,
    :class:`~vibcalc.steps.Labelled` or a list of them shown on one line."""

    title: str
    formulas: tuple
    explanation: str = ""
    numbered: bool = True


@dataclass(frozen=True)
class Matrix:
    symbol: str
    matrix: Any
    coordinates: tuple[str, ...] = ()


@dataclass(frozen=True)
class Column:
    """A table column: ``key`` for plain/TSV headers, ``label`` and ``unit`` for people.

    ``kind`` is "number" (float or None), "expr" (sympy or None), "text" or
    "code" (the user's own statement). A ``sparse`` column is left out of the
    human formats when it is empty in every row (the data formats keep it)."""

    key: str
    label: str
    unit: str = ""
    kind: str = "text"
    digits: int = 6
    sparse: bool = False

    @property
    def heading(self) -> str:
        return f"{self.label} [{self.unit}]" if self.unit else self.label


@dataclass(frozen=True)
class Table:
    key: str
    title: str
    columns: tuple[Column, ...]
    rows: tuple[tuple, ...]

    def shown_columns(self) -> list[int]:
        """The columns a person sees: the sparse ones only when they hold something."""
        return [
            i
            for i, column in enumerate(self.columns)
            if not column.sparse or any(row[i] is not None for row in self.rows)
        ]


@dataclass(frozen=True)
class Note:
    """A sentence under the results; ``kind`` is "sentence" (part of the answer) or "note"."""

    text: str
    kind: str = "sentence"


@dataclass(frozen=True)
class Verdict:
    passed: bool | None
    text: str


Block = Summary | Heading | Statement | Equations | Matrix | Table | Note | Verdict


@dataclass
class Document:
    command: str
    title: str
    file: str
    blocks: list = field(default_factory=list)

    def of(self, kind: type) -> list:
        return [b for b in self.blocks if isinstance(b, kind)]


# ---- building ---------------------------------------------------------------------------------

UNIT_COLUMNS = {  # unit → (plain key, label, unit)
    "rad/s": ("omega_rad_s", "ω", "rad/s"),
    "hz": ("f_hz", "f", "Hz"),
    "rpm": ("n_rpm", "n", "rpm"),
}

MODE_WORDS = {
    "rigid-body": "a rigid-body mode (ω = 0): nothing restores the motion, the system moves along it freely",
    "unstable": "unstable (ω² < 0): a small disturbance grows instead of oscillating",
    "overdamped": "overdamped (ζ > 1): it returns to the equilibrium without oscillating",
    "massless": "a direction without inertia, condensed statically: it has no vibration of its own",
    "critically-damped": "critically damped (ζ = 1): it returns to the equilibrium fastest without oscillating",
    "flutter": "flutter (complex s with Re s > 0): a small disturbance oscillates with a growing amplitude",
}


def _in_unit(omega: float | None, unit: str) -> float | None:
    import math

    if omega is None:
        return None
    return {"rad/s": omega, "hz": omega / (2 * math.pi), "rpm": omega * 60 / (2 * math.pi)}[unit]


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _names(names) -> str:
    return ", ".join(symbol_text(n) for n in names)


def _summary(report) -> Summary:
    sentence = (
        f"{_plural(len(report.coordinates), 'coordinate')} ({_names(report.coordinates)}), "
        f"{_plural(len(report.constraints), 'constraint')}: {_plural(report.dof, 'degree')} of freedom"
    )
    if report.generalized and report.implicit:  # x, y on a circle: kept, with the constraint and a multiplier
        sentence += (
            f"; coordinates kept: {_names(report.generalized)}, tied by {_plural(report.implicit, 'constraint')} "
            f"kept with {'a multiplier' if report.implicit == 1 else 'multipliers'}"
        )
    elif report.generalized:
        sentence += f"; generalized coordinates: {_names(report.generalized)}"
    return Summary(
        report.title, report.file, report.dof, tuple(report.coordinates), tuple(report.generalized), sentence
    )


def _equilibria(report) -> list[Statement]:
    import sympy as sp

    out = []
    ordered = [e for e in report.equilibria if e.chosen] + [e for e in report.equilibria if not e.chosen]
    for eq in ordered:
        # a statement, not a question: Eq's check whether a name equals its value (≈ 0.2 ms each, 320 of them for a
        # 10-link pendulum's 32 equilibria) could only ever turn one into True or False
        formulas = tuple(sp.Eq(sp.Symbol(name), value, evaluate=False) for name, value in eq.named().items())
        if eq.chosen:
            out.append(Statement("equilibrium", "equilibrium", formulas, eq.stability))
        else:
            out.append(Statement("other-equilibrium", "other equilibrium", formulas, eq.stability, muted=True))
    return out


def unstable_closed_form(mode) -> Any:
    """ω of an unstable mode is imaginary: i·√(…), the same in every format."""
    import sympy as sp

    if mode.closed_form is None:
        return None
    if mode.kind == "unstable":
        return sp.Mul(sp.I, mode.closed_form, evaluate=False) if not mode.closed_form.has(sp.I) else mode.closed_form
    return mode.closed_form


def kind_text(mode) -> str:
    """'oscillatory', or 'unstable (grows as e^(3.13·t))' with the growth rate."""
    if mode.kind == "unstable" and mode.growth_rate is not None:
        return f"unstable (grows as e^({mode.growth_rate:.6g}·t))"
    return mode.kind


def modes_table(report, unit: str) -> Table:
    """One row a mode: closed form, the frequency in the chosen unit, f, period, damping, growth, kind."""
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
        Column("closed_form", "ω closed form", kind="expr", sparse=True),
        Column("zeta_closed_form", "ζ closed form", kind="expr", sparse=True),
        # damped modes: the undamped natural frequency of det(K − ω²M) = 0 and the eigenvalue's modulus |s|
        Column("omega_n_rad_s", "ω_n undamped", "rad/s", kind="number", sparse=True),
        Column("eigenvalue_modulus_rad_s", "|s|", "rad/s", kind="number", sparse=True),
    ]
    rows = []
    for mode in report.modes:
        row: list[Any] = [str(mode.index), mode.kind, _in_unit(mode.omega, unit)]
        if unit == "rad/s":
            row.append(mode.frequency_hz)
        zeta_closed = mode.zeta_closed_form if mode.zeta is None else None
        row += [mode.period, mode.zeta, mode.omega_d, mode.growth_rate, unstable_closed_form(mode), zeta_closed]
        row += [mode.omega_n, mode.modulus]
        rows.append(tuple(row))
    return Table("modes", "natural frequencies", tuple(columns), tuple(rows))


def _shape_tables(report) -> list[Table]:
    import sympy as sp

    out = []
    for attribute, key, title, kind in (
        ("shape_closed_form", "closed-form-shapes", "closed-form shapes", "expr"),
        ("shape", "shapes", "mode shapes (largest component 1)", "number"),
        ("shape_mass_normalised", "mass-normalised-shapes", "mass-normalised shapes (φᵀMφ = 1)", "number"),
    ):
        shaped = [md for md in report.modes if getattr(md, attribute) is not None]
        if not shaped:
            continue
        columns = (Column("coordinate", "coordinate", kind="expr"),) + tuple(
            Column(f"mode{md.index}", f"mode {md.index}", kind=kind, digits=6) for md in shaped
        )
        rows = tuple(
            (sp.Symbol(name), *[getattr(md, attribute)[i] for md in shaped])
            for i, name in enumerate(report.modal_coordinates)
        )
        out.append(Table(key, title, columns, rows))
    return out


QUANTITIES = {"omega_d": "ω_d", "omega_n": "ω_n"}


def _verdict_word(check) -> str:
    if check.passed is None:
        return "not measured"
    return "pass" if check.passed else "FAIL"


def _verify_table(report) -> Table:
    columns = (
        Column("mode", "mode"),
        Column("quantity", "quantity"),
        Column("predicted", "predicted", kind="number", digits=8),
        Column("simulated", "simulated", kind="number", digits=8),
        Column("rel_error", "rel. error", kind="number", digits=3),
        Column("zeta_predicted", "ζ predicted", kind="number", digits=8, sparse=True),
        Column("zeta_simulated", "ζ simulated", kind="number", digits=8, sparse=True),
        Column("verdict", "verdict"),
    )
    rows = []
    for c in report.checks:
        verdict = _verdict_word(c)
        if c.detail and not c.passed:
            verdict += f": {c.detail}"
        rows.append(
            (
                str(c.index),
                QUANTITIES.get(c.quantity, c.quantity),
                c.predicted,
                c.simulated,
                c.error,
                c.zeta_predicted,
                c.zeta_simulated,
                verdict,
            )
        )
    title = "predicted vs simulated" + (f" (tolerance {report.tolerance:g})" if report.tolerance is not None else "")
    return Table("verification", title, columns, tuple(rows))


def _parameter_value(value):
    if value is None:
        return None
    if value.is_Rational and not value.is_Integer:
        return float(value)
    return value


def _approximate(value) -> float | None:
    """The number of an exact form that is not already a number as written (π/6 ≈ 0.5236)."""
    if value is None or value.is_Rational or value.is_Float or not value.is_number:
        return None
    return float(value)


def _check_blocks(report) -> list:
    import sympy as sp

    blocks: list = [
        Table(
            "parameters",
            "parameters",
            (
                Column("name", "name", kind="expr"),
                Column("value", "value", kind="expr"),
                Column("number", "≈", kind="number", sparse=True),
            ),
            tuple((sp.Symbol(name), _parameter_value(value), _approximate(value)) for name, value in report.parameters),
        ),
        Table(
            "elements",
            "elements",
            (Column("kind", "kind"), Column("statement", "statement", kind="code")),
            tuple(report.elements),
        ),
    ]
    if report.constraints:
        blocks.append(
            Table(
                "constraints",
                "constraints",
                (Column("constraint", "constraint", kind="code"),),
                tuple((c,) for c in report.constraints),
            )
        )
    n, mm = len(report.coordinates), len(report.constraints)
    blocks.append(Note(f"n − m = {n} − {mm} = {_plural(report.dof, 'degree')} of freedom"))
    return blocks


def _selection_notes(report) -> list[Note]:
    """--modes N: which modes the table holds (growing modes first, then the lowest frequencies)."""
    selection = getattr(report, "mode_selection", None)
    if selection is None:
        return []
    requested, total = selection
    if requested >= total:
        return [Note(f"all {_plural(total, 'mode')} (--modes {requested} asks for at least as many as there are)")]
    which = "the lowest" if requested == 1 else f"the {requested} lowest"
    return [Note(f"{which} of {total} modes (--modes {requested}): growing modes first, then by frequency")]


def _mode_notes(report) -> list[Note]:
    return [Note(f"mode {md.index} is {MODE_WORDS[md.kind]}") for md in report.modes if md.kind in MODE_WORDS]


def _step_blocks(steps) -> list[Equations]:
    out = []
    for step in steps:
        formulas = step.formula if isinstance(step.formula, list) else [step.formula]
        out.append(Equations(step.title, tuple(formulas), step.explanation))
    return out


def _time_response_blocks(report) -> list:
    """simulate: where it starts, the table of t and every coordinate, and the energy's drift."""
    import sympy as sp

    r = report.time_response
    start = Table(
        "start",
        "start (t = 0)",
        (
            Column("coordinate", "coordinate", kind="expr"),
            Column("q0", "q(0)", kind="number", digits=8),
            Column("v0", "q̇(0)", kind="number", digits=8),
            Column("equilibrium", "equilibrium", kind="number", digits=8),
        ),
        tuple(
            (sp.Symbol(name), q0, v0, eq)
            for name, q0, v0, eq in zip(r.coordinates, r.initial_positions, r.initial_velocities, r.equilibrium)
        ),
    )
    columns = (Column("t", "t", "s", kind="number", digits=6),) + tuple(
        Column(name, symbol_text(name), kind="number", digits=6) for name in r.coordinates
    )
    rows = tuple((t, *row) for t, row in zip(r.times, r.positions))
    table = Table("time-response", f"time response (every {r.every:g} s up to {r.until:g} s)", columns, rows)
    blocks: list = [Note(f"start: {r.start}"), start, table]
    if r.conservative and r.energy_drift is not None:
        relative = (
            f", {r.energy_relative_drift:.3g} of the motion's energy" if r.energy_relative_drift is not None else ""
        )
        blocks.append(
            Note(
                f"energy drift: {r.energy_drift:.3g} at most over the run{relative} "
                "(h = Σ q̇ ∂L/∂q̇ − L, T + V when T is quadratic in the velocities; the exact motion keeps it)"
            )
        )
    else:
        why = "a time-dependent force acts" if r.forced else "a damper, a force or an explicit time acts"
        blocks.append(Note(f"energy drift not reported: the energy is not conserved ({why})"))
    blocks.append(
        Note(
            f"integrated with {r.method} (scipy's solve_ivp), rtol {r.rtol:g}, atol {r.atol:g}, "
            f"{r.steps} evaluations of the equations",
            "note",
        )
    )
    return blocks


def _deflections(report) -> list[Statement]:
    import sympy as sp

    return [
        Statement("static-stretch", f"static stretch of {text}", (sp.Eq(sp.Symbol("delta_st"), value, evaluate=False),))
        for text, value in report.deflections
    ]


def _finite(x) -> float | None:
    """A number for a numeric column: None for a missing or non-finite one."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _unbounded(amplitude: float) -> str | None:
    return "unbounded (undamped)" if amplitude == math.inf else None


def _response_blocks(result) -> list:
    """The forced response: the excitation, closed form, peaks, the steady state at the file's
    frequency, and the response over the range, one row a frequency."""
    names = result.coordinates
    two_pi = 2 * math.pi
    blocks: list = [
        Note(
            f"excitation ({result.kind}, {result.frequency} swept): " + "; ".join(result.lines)
            if result.lines
            else f"excitation ({result.kind}, {result.frequency} swept)"
        ),
        Note(
            "steady state q_i(t) = X_i cos(Ωt − φ_i): X_i the amplitude, φ_i the phase lag behind cos(Ωt) "
            "of the excitation; X solves (K − Ω²M + iΩ(C + G)) X = F"
        ),
    ]
    if result.closed_form is not None:
        magnitude, phase = result.closed_form
        formulas = [Labelled(f"amplitude |{names[0]}|", magnitude)]
        if phase is not None:
            formulas.append(Labelled("φ", phase, r"\varphi"))
        blocks.append(Equations(f"Closed form (ω = {result.frequency})", tuple(formulas), numbered=False))
    peak_rows = tuple(
        (p.coordinate, p.kind, p.omega, p.omega / two_pi, _finite(p.amplitude), p.phase, _unbounded(p.amplitude))
        for p in result.peaks
    )
    blocks.append(
        Table(
            "peaks",
            "resonances and anti-resonances (refined)",
            (
                Column("coordinate", "coordinate"),
                Column("kind", "kind"),
                Column("omega_rad_s", "ω", "rad/s", kind="number", digits=9),
                Column("f_hz", "f", "Hz", kind="number", digits=9),
                Column("amplitude", "amplitude", kind="number"),
                Column("phase_deg", "phase lag", "deg", kind="number"),
                Column("note", "note", sparse=True),
            ),
            peak_rows,
        )
    )
    if result.forcing is not None:
        at = result.forcing
        columns = [
            Column("coordinate", "coordinate"),
            Column("omega_rad_s", "ω", "rad/s", kind="number"),
            Column("amplitude", "amplitude", kind="number"),
            Column("phase_deg", "phase lag", "deg", kind="number"),
        ]
        steady: list[list] = [[name, at.omega, _finite(a), ph] for name, a, ph in zip(names, at.amplitude, at.phase)]
        if at.transmissibility is not None:
            columns.append(Column("transmissibility", "transmissibility X/Y", kind="number"))
            for line, tr in zip(steady, at.transmissibility):
                line.append(_finite(tr))
        title = f"steady state at the file's frequency {result.frequency} = {at.omega:g} rad/s"
        blocks.append(Table("steady_state", title, tuple(columns), tuple(tuple(r) for r in steady)))
    if result.support_amplitude is not None:
        blocks.append(Note(f"support amplitude Y = {result.support_amplitude:.6g}; transmissibility = X/Y"))
    columns = [Column("omega_rad_s", "ω", "rad/s", kind="number"), Column("f_hz", "f", "Hz", kind="number")]
    for name in names:
        columns += [
            Column(f"amplitude_{name}", f"|{name}|", kind="number"),
            Column(f"phase_{name}_deg", f"φ {name}", "deg", kind="number"),
        ]
        if result.transmissibility is not None:
            columns.append(Column(f"transmissibility_{name}", f"T {name}", kind="number"))
    rows: list[tuple] = []
    for k, w in enumerate(result.omega):
        row: list = [w, w / two_pi]
        for j in range(len(names)):
            row += [_finite(result.amplitude[j][k]), result.phase[j][k]]
            if result.transmissibility is not None:
                row.append(_finite(result.transmissibility[j][k]))
        rows.append(tuple(row))
    blocks.append(Table("response", "frequency response", tuple(columns), tuple(rows)))
    return blocks


def sweep_tables(result, unit: str = "rad/s") -> list:
    """A sweep's blocks: one row a grid point (parameters, then ω, ζ, σ of each mode, stable or not),
    and the refined points where the stability changes or a mode meets nΩ."""
    _, label, unit_text = UNIT_COLUMNS[unit]
    columns = [Column(name, name, kind="number", digits=8) for name in result.parameters]
    for i in range(result.modes):
        columns.append(Column(f"omega{i + 1}", f"{label}{i + 1}", unit_text, kind="number"))
        if not result.undamped:
            columns.append(Column(f"zeta{i + 1}", f"ζ{i + 1}", kind="number", sparse=True))
        columns.append(Column(f"growth{i + 1}", f"σ{i + 1}", "1/s", kind="number", sparse=True))
    columns.append(Column("stable", "stable"))
    rows = []
    for k in range(result.grid.shape[0]):
        row: list[Any] = [float(v) for v in result.grid[k]]
        for i in range(result.modes):
            row.append(_in_unit(_finite(result.omega[k, i]), unit))
            if not result.undamped:
                row.append(_finite(result.zeta[k, i]))
            growth = float(result.growth[k, i])
            row.append(growth if growth > 0 else None)
        row.append("yes" if result.stable[k] else "no")
        rows.append(tuple(row))
    axes = "; ".join(
        f"{a.name} from {a.values[0]:g} to {a.values[-1]:g}, {len(a.values)} points{' (log)' if a.log else ''}"
        for a in result.axes
    )
    blocks: list = [
        Note(f"swept: {axes}; {_plural(result.grid.shape[0], 'grid point')}"),
        Table("sweep", "modes over the grid", tuple(columns), tuple(rows)),
    ]
    cross_columns = (
        Column("kind", "kind"),
        Column("parameter", "parameter"),
        Column("value", "value", kind="number", digits=12),
        Column("how", "how"),
        Column("at", "at", sparse=True),
        Column("mode", "mode", sparse=True),
        Column("omega", label, unit_text, kind="number", digits=10, sparse=True),
    )
    cross_rows = tuple(
        (
            c.kind,
            c.parameter,
            c.value,
            c.how,
            ", ".join(f"{n} = {v:g}" for n, v in c.fixed) or None,
            str(c.mode) if c.mode is not None else None,
            _in_unit(c.omega, unit),
        )
        for c in result.crossings
    )
    if cross_rows:
        blocks.append(Table("crossings", "stability changes and critical speeds (refined)", cross_columns, cross_rows))
    else:
        blocks.append(
            Note("no change of stability" + (" and no critical speed" if result.campbell else "") + " in the range")
        )
    if result.campbell:
        orders = ", ".join(str(n) for n in result.orders)
        blocks.append(
            Note(
                f"Campbell diagram: {result.campbell} is a rotation rate; "
                f"critical speeds where ω = n·{result.campbell}, n = {orders}"
            )
        )
    return blocks


NO_CLOSED_ROOTS = (
    "the roots ω² of the characteristic equation have no closed form (it has a factor of degree 3 or more "
    "that does not split into factors and quadratics): give the parameters values to get the frequencies"
)


def _characteristic_blocks(report) -> list:
    """A symbolic system whose roots have no closed form: what is known — M, K, det(K − ω²M) = 0 factored."""
    coordinates = tuple(report.matrix_coordinates)
    return [
        Matrix("M", report.mass_matrix, coordinates),
        Matrix("K", report.stiffness_matrix, coordinates),
        Equations("Characteristic equation", (report.characteristic,), "det(K − ω²M) = 0, factored"),
        Note(NO_CLOSED_ROOTS),
    ]


def _expectation_blocks(report) -> list:
    """``--expect``: each answer, what it was compared with, how it was decided, and the verdict."""
    expectation = report.expectation
    blocks: list = []
    if expectation.energies:
        blocks.append(
            Table(
                "expected-energies",
                "your energies",
                (
                    Column("quantity", "quantity"),
                    Column("answer", "your answer", kind="code"),
                    Column("vibcalc", "vibcalc's", kind="expr"),
                    Column("verdict", "verdict"),
                    Column("how", "how it was decided"),
                ),
                tuple((c.quantity, c.answer.text, c.vibcalc, c.verdict, c.how) for c in expectation.energies),
            )
        )
    if expectation.frequencies:
        blocks.append(
            Table(
                "expected-frequencies",
                "your natural frequencies",
                (
                    Column("answer", "your answer", kind="code"),
                    Column("mode", "mode"),
                    Column("closed_form", "vibcalc's closed form", kind="expr", sparse=True),
                    Column("omega_rad_s", "vibcalc's ω", "rad/s", kind="number", sparse=True),
                    Column("value_rad_s", "your ω", "rad/s", kind="number", sparse=True),
                    Column("verdict", "verdict"),
                    Column("how", "how it was decided"),
                ),
                tuple(
                    (
                        c.answer.text,
                        "-" if c.mode is None else str(c.mode),
                        c.closed_form,
                        c.omega,
                        c.value,
                        c.verdict,
                        c.how,
                    )
                    for c in expectation.frequencies
                ),
            )
        )
    if expectation.unanswered:
        blocks.append(Note("no answer was given for mode " + ", ".join(str(i) for i in expectation.unanswered)))
    blocks.append(Verdict(expectation.passed, expectation.summary))
    return blocks


def document(report, unit: str = "rad/s") -> Document:
    """The blocks of a report, in reading order, for the chosen frequency unit."""
    doc = Document(report.command, report.title, report.file, [_summary(report)])
    add = doc.blocks.extend
    command = report.command
    if command != "derive":
        add(_equilibria(report))
    if command == "check":
        add(_check_blocks(report))
    elif command in ("freq", "modes", "verify"):
        add([modes_table(report, unit)])
        add(_selection_notes(report))
        if not report.modes and getattr(report, "characteristic", None) is not None:
            add(_characteristic_blocks(report))
        add(_mode_notes(report))
        if command == "modes":
            add(_shape_tables(report))
        if command in ("freq", "modes"):
            add(_deflections(report))
        if getattr(report, "expectation", None) is not None:
            add(_expectation_blocks(report))
        if command == "verify":
            add([_verify_table(report)])
            text = "all modes agree with the simulation" if report.passed else "some modes disagree with the simulation"
            add([Verdict(report.passed, text)])
    elif command == "response":
        add([modes_table(report, unit)])
        add(_response_blocks(report.response))
    elif command == "sweep":
        add(sweep_tables(report.sweep, unit))
    elif command == "simulate":
        if report.modes:  # the linearized modes: what to expect, and what a default start displaces along
            add([modes_table(report, unit)])
            add(_mode_notes(report))
        add(_time_response_blocks(report))
    elif command == "derive":
        if report.show_steps:
            add(_step_blocks(report.steps))
            if report.modes:
                add([modes_table(report, unit)])
                add(_mode_notes(report))
        else:
            add([Equations("Equations of motion", tuple(report.equations))])
    add(Note(note, "note") for note in report.notes)
    return doc


__all__ = [
    "Block",
    "Column",
    "Document",
    "Equations",
    "Heading",
    "Labelled",
    "Matrix",
    "Note",
    "Statement",
    "Summary",
    "Table",
    "Verdict",
    "document",
]
