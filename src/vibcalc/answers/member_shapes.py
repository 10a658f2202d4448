"""``vibcalc modes`` of a continuous member: :class:`MemberModeShapes`, φ(x) along the span in both
normalisations with its nodes and constants, and the figure of ``--plot``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.member import MemberFrequencies, member_modal, member_notes
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced
from vibcalc.answers.running import check_mode_count, one_run
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline


@dataclass(frozen=True)
class MemberModeShapes(MemberFrequencies):
    """``modes`` of a continuous member: :class:`MemberFrequencies` with ``shapes``, the
    :class:`~vibcalc.analysis.continuum.shapes.MemberShapes` (φ along the span, both normalisations,
    the nodes, and the analytic constants where the frequency equation gave the mode)."""

    COMMAND = "modes"

    shapes: Any = None

    def sections(self, unit: str) -> dict:
        out = super().sections(unit)
        out["continuum"] = {**out["continuum"], "shapes": shapes_section(self.shapes)}
        return out

    def blocks(self, unit: str) -> list:
        working = b.step_blocks(self.steps) if self.steps is not None else []
        return [*working, *super().blocks(unit), *shape_blocks(self.shapes)]


NORMALISATION = "largest |φ| over the span = 1, that value positive"
MASS_NORMALISATION = "∫ρA φ² dx + Σ Mᵢ φ(xᵢ)² = 1 (the whole mass: a string's ρ, a shaft's ρJ and discs)"
TIMOSHENKO_NORMALISATION = (
    "largest |w| over the span = 1, that value positive, ψ scaled with it (where w = 0 everywhere: largest |ψ| = 1)"
)
TIMOSHENKO_MASS_NORMALISATION = "∫(ρA w² + ρI ψ²) dx + Σ Mᵢ w(xᵢ)² = 1 (the whole mass, rotary inertia included)"


def _timoshenko(shapes) -> bool:
    return bool(shapes.shapes) and shapes.shapes[0].rotation is not None


COUPLED_NORMALISATION = (
    "largest |φ| over the span = 1, that value positive; the lumped coordinates' amplitudes in the same scale "
    "(in a mode the member takes no part in: the largest lumped amplitude = 1)"
)
COUPLED_MASS_NORMALISATION = (
    "∫ρA φ² dx + Σ Mᵢ φ(xᵢ)² + qᵀ M q = 1 (the member's mass, what it carries, and the lumped coordinates' mass)"
)


def shapes_section(shapes) -> dict:
    """The JSON ``continuum.shapes`` object: the stations, and per mode φ both ways, its nodes and constants
    (beside lumped elements: their coordinates and each mode's amplitudes of them, both ways)."""
    coupled = bool(shapes.coordinates)
    timoshenko = _timoshenko(shapes)
    normalisation, mass_normalisation = (
        (TIMOSHENKO_NORMALISATION, TIMOSHENKO_MASS_NORMALISATION)
        if timoshenko
        else (COUPLED_NORMALISATION, COUPLED_MASS_NORMALISATION)
        if coupled
        else (NORMALISATION, MASS_NORMALISATION)
    )
    out = {
        "formula": shapes.formula,
        "basis": list(shapes.basis),
        "normalisation": normalisation,
        "mass_normalisation": mass_normalisation,
        "stations": list(shapes.stations),
        "modes": [_mode_entry(s, timoshenko, shapes.coordinates) for s in shapes.shapes],
    }
    if coupled:
        out["coordinates"] = list(shapes.coordinates)
    return out


def _mode_entry(s, timoshenko: bool, coordinates: tuple[str, ...]) -> dict:
    """One mode's JSON entry; a Timoshenko beam's adds ψ both ways and the branch (``phi`` is then w);
    beside lumped elements, their coordinates' amplitudes both ways."""
    out = {
        "index": s.index,
        "method": s.method,
        "rigid_body": s.words or None,
        "phi": list(s.values),
        "phi_mass_normalised": list(s.mass_normalised),
        "mass_normalisation_factor": s.scale,
        "nodes": list(s.nodes),
        "coefficients": None if s.coefficients is None else list(s.coefficients),
    }
    out["error_bounds"] = None if s.bounds is None else _bounds_entry(s.bounds, coordinates)
    if timoshenko:
        out |= {
            "psi": list(s.rotation),
            "psi_mass_normalised": list(s.rotation_mass_normalised),
            "branch": s.label or None,
        }
    if coordinates:
        out |= {
            "coordinates": dict(zip(coordinates, s.lumped, strict=True)),
            "coordinates_mass_normalised": dict(zip(coordinates, s.lumped_mass_normalised, strict=True)),
        }
    return out


def _bounds_entry(bounds, coordinates: tuple[str, ...]) -> dict:
    """A finite-element mode's JSON ``error_bounds``: each number's bound, shaped as the numbers (null: none)."""
    finite = b.finite
    out: dict = {
        "phi": [finite(e) for e in bounds.values],
        "phi_mass_normalised": [finite(e) for e in bounds.mass_normalised],
        "mass_normalisation_factor": finite(bounds.scale),
        "nodes": [finite(e) for e in bounds.nodes],
    }
    if coordinates:
        out |= {
            "coordinates": {name: finite(e) for name, e in zip(coordinates, bounds.lumped, strict=True)},
            "coordinates_mass_normalised": {
                name: finite(e) for name, e in zip(coordinates, bounds.lumped_mass_normalised, strict=True)
            },
        }
    return out


def shape_blocks(shapes) -> list:
    """The tables of φ at the stations (largest |φ| = 1, then mass-normalised), and the nodes and constants."""
    from vibcalc.document import Column, Table
    from vibcalc.document import Note as Sentence

    length = shapes.stations[-1]
    out: list = []
    timoshenko = _timoshenko(shapes)
    tables = [
        ("member-shapes", "mode shapes along the member (largest |φ| = 1)", "values"),
        (
            "member-shapes-mass-normalised",
            "mass-normalised mode shapes (∫ρA φ² dx + Σ Mᵢφ(xᵢ)²" + (" + qᵀMq" if shapes.coordinates else "") + " = 1)",
            "mass_normalised",
        ),
    ]
    if timoshenko:
        tables = [
            ("member-shapes", "deflection w along the beam (largest |w| = 1)", "values"),
            ("member-rotations", "section rotation ψ along the beam (with w: largest |w| = 1)", "rotation"),
            (
                "member-shapes-mass-normalised",
                "mass-normalised deflection w (∫(ρA w² + ρI ψ²) dx + Σ Mᵢw(xᵢ)² = 1)",
                "mass_normalised",
            ),
            ("member-rotations-mass-normalised", "mass-normalised section rotation ψ", "rotation_mass_normalised"),
        ]
    for key, title, attribute in tables:
        columns = (
            Column("x", "x", kind="number", digits=6),
            Column("x_over_L", "x/L", kind="number", digits=4),
            *(Column(f"mode{s.index}", f"mode {s.index}", kind="number", digits=6) for s in shapes.shapes),
        )
        rows = tuple(
            (x, x / length, *(_supported(s, attribute, i) for s in shapes.shapes))
            for i, x in enumerate(shapes.stations)
        )
        out.append(Table(key, title, columns, rows))
    if shapes.coordinates:
        out.append(_lumped_table(shapes))
    constants: list[Column] = [
        Column("mode", "mode", kind="text"),
        Column("nodes", "nodes (x/L)", kind="text"),
        Column("factor", "mass-normalised / unit", kind="number", digits=8),
        Column("what", "rigid-body motion", kind="text", sparse=True),
    ]
    if timoshenko:
        constants.append(Column("branch", "branch", kind="text", sparse=True))
    constants += [
        Column(f"c{i + 1}", f"C{i + 1} ({name})", kind="number", digits=10, sparse=True)
        for i, name in enumerate(shapes.basis)
    ]
    lines = []
    for s in shapes.shapes:
        nodes = ", ".join(_node_text(s, j, length) for j in range(len(s.nodes))) or "none"
        values = list(s.coefficients) if s.coefficients is not None else [None] * len(shapes.basis)
        branch = (s.label or None,) if timoshenko else ()
        factor = s.scale if s.bounds is None else b.rounded(s.scale, s.bounds.scale)
        lines.append((str(s.index), nodes, factor, s.words or None, *branch, *values))
    out.append(
        Table("member-shape-constants", f"nodes and constants: {shapes.formula}", tuple(constants), tuple(lines))
    )
    out.append(
        Sentence(
            f"w and ψ at {len(shapes.stations)} stations; largest |w| = 1 means: that value positive, of equal ones "
            "the nearest x = 0 (ψ with the same factor; where w = 0 everywhere, largest |ψ| = 1); the nodes are the "
            "interior zeros of w"
            if timoshenko
            else f"φ at {len(shapes.stations)} stations; largest |φ| = 1 means: that value positive, of equal ones the "
            "nearest x = 0; the nodes are the interior zeros of φ"
        )
    )
    return out


def _supported(shape, attribute: str, i: int):
    """The shape's ``attribute`` at ``i`` (a station, or a lumped coordinate) to the digits its error bound
    supports (:func:`~vibcalc.answers.blocks.rounded`, freq's rule); as it is where it has none (a frequency
    equation's shape: to round-off)."""
    value = getattr(shape, attribute)[i]
    bounds = getattr(shape.bounds, attribute, None)
    return value if bounds is None else b.rounded(value, bounds[i])


def _node_text(shape, j: int, length: float) -> str:
    """A node's x/L to six digits, or fewer where its error bound supports fewer ("?" where none is)."""
    at = shape.nodes[j] / length
    if shape.bounds is None:
        return f"{at:.6g}"
    shown = b.rounded(at, shape.bounds.nodes[j] / length)
    return "?" if shown is None else f"{shown:.6g}"


def _lumped_table(shapes):
    """The lumped coordinates' amplitudes in each mode, in both of the member's normalisations."""
    from vibcalc.answers.blocks import names
    from vibcalc.document import Column, Table

    columns = (
        Column("coordinate", "coordinate", kind="text"),
        Column("scale", "scale", kind="text"),
        *(Column(f"mode{s.index}", f"mode {s.index}", kind="number", digits=6) for s in shapes.shapes),
    )
    rows = tuple(
        (names([name]), scale, *(_supported(s, attribute, i) for s in shapes.shapes))
        for i, name in enumerate(shapes.coordinates)
        for scale, attribute in (("largest |φ| = 1", "lumped"), ("mass-normalised", "lumped_mass_normalised"))
    )
    return Table("member-shapes-lumped", "the lumped coordinates in each mode", columns, rows)


@one_run
def member_mode_shapes(
    problem: m.Problem,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> MemberModeShapes:
    """The lowest modes of the problem's member with their shapes along the span.

    >>> from vibcalc.lang.build import load
    >>> answer = member_mode_shapes(load("string s length 1 T=1 rho=1 ends fixed fixed"), modes=1)
    >>> round(answer.shapes.shapes[0].values[10], 12)
    1.0
    """
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.working.continuum import member_steps, shape_steps

    result = analyse_problem(problem, check_mode_count(modes), show_steps)
    shapes = _shapes(result, problem)
    summary = ProblemSummary.of(problem)
    return MemberModeShapes(
        problem=summary,
        reduced=Reduced((), (), 0),
        notes=member_notes(summary, result),
        findings=Findings(None, modal=member_modal(result)),
        steps=(*member_steps(result), *shape_steps(shapes)) if show_steps else None,
        member=result,
        shapes=shapes,
    )


def _shapes(result, problem: m.Problem):
    """The shapes, or a refusal at the member's line where one is not a single shape."""
    from vibcalc.analysis.continuum.shapes import member_shapes
    from vibcalc.analysis.continuum.timoshenko_shapes import timoshenko_shapes
    from vibcalc.errors import PhysicsError, codes

    try:
        return timoshenko_shapes(result) if result.member.shear else member_shapes(result)
    except ArithmeticError as why:
        member = problem.members[0]
        raise PhysicsError(
            f"the mode shapes of the {member.kind} '{member.name}' cannot be given: {why}",
            member.span,
            hint="its frequencies ('vibcalc freq') do not depend on this",
            source=problem.source,
            code=codes.PHYSICS,
        ) from None


def member_modes_figure(shapes: Any, title: str):
    """A continuous member's modes (``vibcalc modes --plot``): φ(x) along the member, one panel a mode,
    largest |φ| = 1 (:class:`~vibcalc.analysis.continuum.shapes.MemberShapes`), over the member at rest
    (grey) with the nodes marked."""
    from vibcalc.figure import Figure, Panel, Series

    member = shapes.analysis.member
    length = shapes.stations[-1]
    panels = []
    for s in shapes.shapes:
        frequency = f"rigid body ({s.words}), ω = 0" if s.kind == "rigid-body" else f"ω = {s.omega:.6g} rad/s"
        series = [
            Series("at rest", (0.0, length), (0.0, 0.0), "dashed", "0.7"),
            Series(f"{'w' if s.rotation is not None else 'φ'}{s.index}(x)", shapes.curve_x, s.curve),
        ]
        if s.rotation_curve is not None:  # a Timoshenko beam: the section rotation beside the deflection
            series.append(Series(f"ψ{s.index}(x)", shapes.curve_x, s.rotation_curve))
        if s.nodes:
            series.append(Series("nodes", s.nodes, tuple(0.0 for _ in s.nodes), "points"))
        method = "" if s.kind == "rigid-body" else f" ({s.method}{', ' + s.label if s.label else ''})"
        lumped = "".join(f", {name} = {v:.4g}" for name, v in zip(shapes.coordinates, s.lumped, strict=True))
        flat = s.rotation is not None and not any(s.curve)  # w = 0 everywhere: ψ's largest is 1
        axis = "φ (largest |φ| = 1)" if s.rotation is None else f"w, ψ (largest |{'ψ' if flat else 'w'}| = 1)"
        panels.append(Panel(f"mode {s.index}: {frequency}{method}{lumped}", "x", axis, tuple(series)))
    return Figure(f"mode shapes of the {member.kind} '{member.name}': {title}", tuple(panels))
