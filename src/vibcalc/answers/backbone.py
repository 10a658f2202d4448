"""``vibcalc backbone``: the free frequency of a conservative system as a function of its amplitude (one degree of
freedom: Lindstedt–Poincaré and the period integral; several: the nonlinear normal modes by shooting)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.beside import BesideTheLinear, linear_part
from vibcalc.answers.parts import Findings, Reduced, findings
from vibcalc.answers.running import one_run, refuse_no_freedom, refuse_velocity_constraints, run_deadline
from vibcalc.document import Column, Equations, Note, Table
from vibcalc.errors import UsageError, codes
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.steps import Labelled, symbol_text

MIN_POINTS, MAX_POINTS = 2, 1000


@dataclass(frozen=True)
class BackboneCurve(BesideTheLinear, Answer):
    """The linear findings (the equilibrium, ω₀) and the backbone
    (:class:`vibcalc.analysis.backbone.Backbone`): the first correction by Lindstedt–Poincaré and the
    exact frequency at each amplitude from the period integral; with the working when asked."""

    COMMAND = "backbone"
    SECTION = "backbone"

    findings: Findings
    backbone: Any  # analysis.backbone.Backbone
    steps: tuple | None = None

    @property
    def several(self) -> bool:
        """Several degrees of freedom: ``backbone`` is :class:`vibcalc.analysis.backbone.NormalModes`."""
        return hasattr(self.backbone, "modes")

    def result_object(self, unit: str) -> dict:
        if self.several:
            return normal_modes_object(self.backbone, unit)
        return backbone_object(self.backbone, unit)

    def result_blocks(self, unit: str) -> list:
        if self.several:
            return normal_modes_blocks(self.backbone, unit)
        return backbone_blocks(self.backbone, unit)

    def quiet(self, unit: str) -> list[str]:
        from vibcalc.answers.parts import quiet_expression
        from vibcalc.render import text as tx

        found = self.backbone
        if self.several:
            return [
                b.quiet_value(tx.in_unit(p.omega, unit), tx.in_unit(p.omega_error, unit) or 0.0)
                for md in found.modes
                for p in md.points
            ]
        if not found.points:
            return [quiet_expression(found.first.omega0 * (1 + found.correction))]
        return [b.quiet_value(tx.in_unit(p.omega, unit), tx.in_unit(p.error, unit) or 0.0) for p in found.points]


def _amplitude_of(coordinate: str, amplitude: Any) -> float | None:
    """``--amplitude``: a number, or ``{coordinate: number}`` / ``"theta=1.2"``; the coordinate must be the one."""
    if amplitude is None:
        return None
    name, value = None, amplitude
    if isinstance(amplitude, dict):
        if len(amplitude) != 1:
            raise UsageError("amplitude: give one coordinate's amplitude", code=codes.BAD_VALUE)
        ((name, value),) = amplitude.items()
    elif isinstance(amplitude, str):
        name, _, value = amplitude.rpartition("=")
        name = name.strip() or None
        try:
            value = float(value)
        except ValueError:
            raise UsageError(
                f"--amplitude: expected COORD=NUMBER, like {coordinate}=0.5, got {amplitude!r}",
                code=codes.BAD_VALUE,
            ) from None
    if name is not None and name != coordinate:
        raise UsageError(
            f"--amplitude: {name!r} is not the coordinate of this problem",
            hint=f"the coordinate is {coordinate}: --amplitude {coordinate}=0.5",
            code=codes.NOT_A_COORDINATE,
        )
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value == 0:
        raise UsageError(
            f"--amplitude: must be a finite number other than 0 (the deviation at release), got {value!r}",
            code=codes.BAD_VALUE,
        )
    return float(value)


def _coordinate_amplitude(names: list[str], amplitude: Any) -> tuple[str, float] | None:
    """``--amplitude`` of several degrees of freedom: ``COORD=NUMBER`` or ``{coordinate: number}``."""
    if amplitude is None:
        return None
    name, value = None, amplitude
    if isinstance(amplitude, dict) and len(amplitude) == 1:
        ((name, value),) = amplitude.items()
    elif isinstance(amplitude, str):
        name, _, text = amplitude.rpartition("=")
        name = name.strip() or None
        try:
            value = float(text)
        except ValueError:
            name = None
    if name is None:
        raise UsageError(
            f"--amplitude: with {len(names)} coordinates, say whose deviation it is: COORD=NUMBER, like "
            f"{names[0]}=0.5; got {amplitude!r}",
            code=codes.BAD_VALUE,
        )
    if name not in names:
        raise UsageError(
            f"--amplitude: {name!r} is not a coordinate of this problem",
            hint="the coordinates are " + ", ".join(names),
            code=codes.NOT_A_COORDINATE,
        )
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value == 0:
        raise UsageError(
            f"--amplitude: must be a finite number other than 0 (the deviation at release), got {value!r}",
            code=codes.BAD_VALUE,
        )
    return name, float(value)


@one_run
def backbone_curve(
    problem: m.Problem,
    about: dict | None = None,
    amplitude: Any = None,
    up_to: float | None = None,
    points: int | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> BackboneCurve:
    """The backbone (``vibcalc backbone``): ``amplitude`` one deviation at release (a number, or
    ``{"theta": 1.0}``), else ``points`` amplitudes up to ``up_to``.

    >>> from vibcalc.lang.build import load
    >>> text = "coordinates: x\\nparameters: m = 1, k = 1, k3 = 1\\nmass m at x\\npotential k*x^2/2 + k3*x^4/4"
    >>> str(backbone_curve(load(text), amplitude=0.1).backbone.correction)
    '3*A**2*k3/(8*k)'
    """
    refuse_velocity_constraints(problem, "backbone")
    refuse_no_freedom(problem, "backbone")
    from vibcalc.analysis.backbone import DEFAULT_POINTS, backbone
    from vibcalc.working import notes
    from vibcalc.working.backbone import backbone_steps

    if up_to is not None and not (isinstance(up_to, int | float) and math.isfinite(up_to) and up_to > 0):
        raise UsageError(f"--up-to: must be a finite amplitude above 0, got {up_to!r}", code=codes.BAD_VALUE)
    count = DEFAULT_POINTS if points is None else points
    if isinstance(count, bool) or not isinstance(count, int) or not MIN_POINTS <= count <= MAX_POINTS:
        raise UsageError(
            f"--points: a whole number from {MIN_POINTS} to {MAX_POINTS}, got {count!r}", code=codes.BAD_VALUE
        )
    summary, analysis, found = linear_part(problem, about, run_deadline(timeout, deadline))
    names = analysis.coordinate_names
    result: Any
    if len(names) != 1:  # the nonlinear normal modes
        from vibcalc.analysis.backbone import normal_modes

        if show_steps:
            raise UsageError(
                "--show-steps: the working is written for one degree of freedom; "
                f"this problem has {len(names)} (the nonlinear normal modes are found in numbers, by shooting)",
                code=codes.BAD_VALUE,
            )
        from vibcalc.integrate import build_simulation

        result = normal_modes(analysis, build_simulation, _coordinate_amplitude(names, amplitude), up_to, count)
        steps = None
    else:
        result = backbone(analysis, _amplitude_of(names[0], amplitude), up_to, count)
        steps = tuple(backbone_steps(result)) if show_steps else None
    said = (*summary.unit_notes, *notes(analysis))
    return BackboneCurve(summary, Reduced.of(analysis.mech.reduction), said, findings(found), result, steps)


def backbone_object(found, unit: str) -> dict:
    """The ``backbone`` object: the expansion, the first correction, the exact curve."""
    from vibcalc.render import json as js
    from vibcalc.render import text as tx

    first = found.first
    return {
        "coordinate": found.coordinate,
        "method": "Lindstedt-Poincare",
        "equilibrium": js.finite(found.equilibrium),
        "omega0_rad_s": js.finite(found.omega0),
        "omega0": js.expression(first.omega0),
        "mass_expansion": [js.expression(c) for c in found.expansion.mass],
        "stiffness_expansion": [js.expression(c) for c in found.expansion.stiffness],
        "correction": js.expression(found.correction.xreplace({first.amplitude: 1})),
        "first_correction": js.expression(first.omega0 * (1 + found.correction)),
        "separatrix_amplitude": js.finite(found.limit),
        "points": [
            {
                "amplitude": p.amplitude,
                "turning_points": [p.lower, p.upper],
                "energy": js.finite(p.energy),
                "period_s": js.finite(p.period),
                "period_ratio": js.finite(p.period * found.omega0 / (2 * math.pi)),
                "omega_rad_s": js.finite(p.omega),
                "omega_error_rad_s": js.finite(p.error),
                "omega": js.finite(tx.in_unit(p.omega, unit)),
                "omega_first_rad_s": js.finite(p.omega_first),
                "quadrature_points": p.nodes,
            }
            for p in found.points
        ],
    }


def backbone_blocks(found, unit: str) -> list:
    """The first correction as an equation, the table of the exact curve, the notes on the method."""
    import sympy as sp

    from vibcalc.render import text as tx

    first = found.first
    omega = sp.Symbol("omega")
    blocks: list = [
        Equations(
            "First correction (Lindstedt–Poincaré)",
            (
                sp.Eq(omega, sp.Symbol("omega_0") * (1 + found.correction), evaluate=False),
                Labelled("ω₀", first.omega0, r"\omega_0"),
            ),
            f"A: the deviation of {symbol_text(found.coordinate)} from the equilibrium at release; "
            "to second order in A",
            numbered=False,
        )
    ]
    if not found.points:
        blocks.append(Note("the exact curve needs a value for every parameter (in the file or with --set)"))
        return blocks
    key, label, unit_text = b.UNIT_COLUMNS[unit]
    name = symbol_text(found.coordinate)
    columns = (
        Column("amplitude", "A", kind="number", digits=6),
        Column("lower", f"{name}₋", kind="number", digits=8),
        Column("upper", f"{name}₊", kind="number", digits=8),
        Column(key, label, unit_text, kind="number", digits=9),
        Column("ratio", f"{label}/{label}₀", kind="number", digits=9),
        Column("period_ratio", "T/T₀", kind="number", digits=9),
        Column(f"first_{key}", f"{label} first correction", unit_text, kind="number", digits=9),
        Column("first_error", "its rel. error", kind="number", digits=3),
    )
    rows = []
    for p in found.points:
        ratio = p.omega / found.omega0
        first_value = tx.in_unit(p.omega_first, unit)
        relative = p.error / p.omega  # the digits ω's error bound supports, in ω, ω/ω₀ and T/T₀ alike
        error = None  # |ω₁ − ω|/ω, known to (ω₁/ω)·δω/ω (ω₁ is a formula's value: exact to round-off)
        if p.omega_first is not None:
            error = b.rounded(abs(p.omega_first - p.omega) / p.omega, relative * p.omega_first / p.omega)
        omega = b.rounded(tx.in_unit(p.omega, unit), tx.in_unit(p.error, unit) or 0.0)
        shown = (b.rounded(ratio, relative * ratio), b.rounded(1 / ratio, relative / ratio))
        rows.append((p.amplitude, p.lower, p.upper, omega, *shown, first_value, error))
    title = "backbone at one amplitude" if found.single else "backbone: the free frequency against the amplitude"
    blocks.append(Table("backbone", title, columns, tuple(rows)))
    blocks.append(
        Note(
            f"exact: released from rest at {name} = {name}₀ + A, turning at {name}₋ and {name}₊ where W = E; "
            "T = 2∫√(M/(2(E − W))) d" + name + " between them, by the midpoint rule in φ after "
            f"{name} = c + h sin φ (converged to 1e-13)",
            "note",
        )
    )
    if found.limit is not None:
        blocks.append(Note(f"the motion stops being periodic at A = {found.limit:.9g} (a separatrix)", "note"))
    return blocks


def normal_modes_object(found, unit: str) -> dict:
    """The ``backbone`` object of several degrees of freedom: per mode its nonlinear normal mode's points."""
    from vibcalc.render import json as js
    from vibcalc.render import text as tx

    return {
        "method": "nonlinear normal modes (shooting)",
        "coordinates": list(found.coordinates),
        "equilibrium": dict(zip(found.coordinates, found.equilibrium)),
        "modes": [
            {
                "mode": md.index,
                "omega0_rad_s": md.omega0,
                "shape": list(md.shape),
                "reference": md.reference,
                "points": [
                    {
                        "amplitude": p.amplitude,
                        "omega_rad_s": p.omega,
                        "omega_error_rad_s": js.finite(p.omega_error),
                        "omega": tx.in_unit(p.omega, unit),
                        "period_s": p.period,
                        "release": dict(zip(found.coordinates, p.release)),
                        "release_error": {q: js.finite(e) for q, e in zip(found.coordinates, p.release_error)},
                        "returned": p.returned,
                    }
                    for p in md.points
                ],
            }
            for md in found.modes
        ],
    }


def normal_modes_blocks(found, unit: str) -> list:
    """One table of every mode's points (ω, T/T₀, the release), and the note on the method."""
    from vibcalc.render import text as tx

    key, label, unit_text = b.UNIT_COLUMNS[unit]
    columns = (
        Column("mode", "mode"),
        Column("amplitude", "A", kind="number", digits=6),
        Column(key, label, unit_text, kind="number", digits=10),
        Column("ratio", f"{label}/{label}₀", kind="number", digits=10),
        *(
            Column(f"release_{q}", f"{symbol_text(q)}(0) − {symbol_text(q)}₀", kind="number", digits=9)
            for q in found.coordinates
        ),  # fmt: skip
    )
    rows = tuple(
        (
            str(md.index),
            p.amplitude,
            b.rounded(tx.in_unit(p.omega, unit), tx.in_unit(p.omega_error, unit) or 0.0),
            b.rounded(p.omega / md.omega0, p.omega_error / md.omega0),  # ω₀, the linear mode's: to round-off
            *(x if e == 0 else b.rounded(x, e) for x, e in zip(p.release, p.release_error, strict=True)),
        )
        for md in found.modes
        for p in md.points
    )
    references = ", ".join(f"mode {md.index}: {symbol_text(md.reference)}" for md in found.modes)
    title = (
        "nonlinear normal modes at one amplitude" if found.single else "nonlinear normal modes: ω against the amplitude"
    )
    return [
        Table("backbone", title, columns, rows),
        Note(
            f"A: the deviation at release of each mode's reference coordinate ({references}), every velocity "
            "zero; the motion is found by shooting (q̇(T/2) = 0 by Newton's method on the integrated motion, "
            "DOP853 rtol 1e-12, continued in A from the linear mode) and checked to return to its start after "
            "one period; each number to the digits its bound supports (the Newton step left and the change "
            "with 100× looser tolerances)",
            "note",
        ),
    ]


def backbone_figure(answer: BackboneCurve) -> Any:
    """ω/ω₀ against A: the exact curve and the first correction (several DOF: one curve per mode)."""
    from vibcalc.figure import Figure, Panel, Series

    found = answer.backbone
    if answer.several:
        series = tuple(
            Series(
                f"mode {md.index} ({symbol_text(md.reference)})",
                tuple(p.amplitude for p in md.points),
                tuple(p.omega / md.omega0 for p in md.points),
            )  # fmt: skip
            for md in found.modes
        )
        panel = Panel("nonlinear normal modes", "A (the reference coordinate's deviation)", "ω/ω₀", series)
        return Figure(f"backbone: {answer.title}", (panel,))
    if not found.points:
        return None
    x = tuple(p.amplitude for p in found.points)
    exact = tuple(p.omega / found.omega0 for p in found.points)
    first = tuple((p.omega_first or math.nan) / found.omega0 for p in found.points)
    panel = Panel(
        "backbone",
        f"A ({symbol_text(found.coordinate)} − {symbol_text(found.coordinate)}₀)",
        "ω/ω₀",
        (Series("exact (period integral)", x, exact), Series("first correction", x, first, style="dashed")),
    )
    return Figure(f"backbone: {answer.title}", (panel,))
