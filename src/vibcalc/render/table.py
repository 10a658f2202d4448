"""Rich tables and panels for a person at a terminal.

Every string goes in as :class:`rich.text.Text`, never as markup, so unit
brackets like ``[rad/s]`` and the user's own text are shown as written.
"""

from __future__ import annotations

import io
from typing import cast

from rich import box
from rich.console import Console, Group, JustifyMethod
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from vibcalc.render import RenderOptions
from vibcalc.render import text as tx
from vibcalc.steps import Labelled


def _console(options: RenderOptions) -> Console:
    return Console(
        file=io.StringIO(),
        width=options.width or 100,
        force_terminal=options.color,
        color_system="standard" if options.color else None,
        no_color=not options.color,
        highlight=False,
        emoji=False,
        markup=False,
    )


def _header(report) -> Text:
    out = Text()
    out.append(report.title, style="bold")
    out.append(f"  ({report.file})\n" if report.title != report.file else "\n", style="dim")
    out.append(tx.dof_sentence(report))
    if report.generalized:
        out.append(f"; generalized coordinates: {', '.join(report.generalized)}")
    if report.equilibrium is not None:
        out.append("\nequilibrium: ")
        out.append(tx.equilibrium_text(report))
        for eq in tx.other_equilibria(report):
            out.append("\nother equilibrium: ", style="dim")
            out.append(tx.equilibrium_text(report, eq=eq), style="dim")
    return out


def _modes_table(report, options: RenderOptions) -> Table:
    table = Table(box=box.ROUNDED, show_edge=True, header_style="bold")
    unit = options.unit
    table.add_column(Text("mode"), justify="right")
    table.add_column(Text("ω closed form"))
    table.add_column(Text(tx.UNIT_LABELS[unit]), justify="right")
    if unit == "rad/s":
        table.add_column(Text("f [Hz]"), justify="right")
    table.add_column(Text("period [s]"), justify="right")
    damped = report.damped
    if damped:
        table.add_column(Text("ζ"), justify="right")
        table.add_column(Text("ω_d [rad/s]"), justify="right")
        table.add_column(Text("ω_n undamped [rad/s]"), justify="right")
    table.add_column(Text("kind"))
    for mode in report.modes:
        closed = tx.compact(mode.closed_form) if mode.closed_form is not None else "-"
        if mode.kind == "unstable" and mode.closed_form is not None:
            closed = f"i·{closed}"
        row = [str(mode.index), closed, tx.number(tx.in_unit(mode.omega, unit))]
        if unit == "rad/s":
            row.append(tx.number(mode.frequency_hz))
        row.append(tx.number(mode.period))
        if damped:
            zeta = (
                tx.number(mode.zeta)
                if mode.zeta is not None
                else (tx.compact(mode.zeta_closed_form) if mode.zeta_closed_form is not None else "-")
            )
            row += [zeta, tx.number(mode.omega_d), tx.number(mode.omega_n)]
        row.append(tx.mode_kind_short(mode))
        table.add_row(*[Text(cell) for cell in row])
    return table


def _shapes_table(report, attribute: str, title: str) -> Table | None:
    """Mode shapes, one column a mode; ``attribute`` picks the normalisation."""
    modes = [md for md in report.modes if getattr(md, attribute) is not None]
    if not modes:
        return None
    cell = tx.compact if attribute == "shape_closed_form" else (lambda x: tx.number(x, 5))
    table = Table(box=box.ROUNDED, header_style="bold", title=Text(title))
    table.add_column(Text("coordinate"))
    for mode in modes:
        table.add_column(Text(f"mode {mode.index}"), justify="right")
    for i, name in enumerate(report.modal_coordinates):
        table.add_row(Text(name), *[Text(cell(getattr(md, attribute)[i])) for md in modes])
    return table


def _verify_table(report) -> Table:
    table = Table(
        box=box.ROUNDED,
        header_style="bold",
        title=Text(f"predicted vs simulated (tolerance {tx.number(report.tolerance)})"),
    )
    for name, justify in (
        ("mode", "right"),
        ("quantity", "left"),
        ("predicted", "right"),
        ("simulated", "right"),
        ("rel. error", "right"),
        ("ζ predicted", "right"),
        ("ζ simulated", "right"),
        ("verdict", "left"),
    ):
        table.add_column(Text(name), justify=cast(JustifyMethod, justify))
    for c in report.checks:
        verdict = "pass" if c.passed else ("not measured" if c.passed is None else "FAIL")
        if c.detail and not c.passed:
            verdict += f": {c.detail}"
        table.add_row(
            *[
                Text(x)
                for x in (
                    str(c.index),
                    c.quantity,
                    tx.number(c.predicted, 8),
                    tx.number(c.simulated, 8),
                    tx.number(c.error, 2),
                    tx.number(c.zeta_predicted, 6),
                    tx.number(c.zeta_simulated, 6),
                    verdict,
                )
            ]
        )
    return table


def _check_tables(report):
    params = Table(box=box.SIMPLE, header_style="bold", title=Text("parameters"))
    params.add_column(Text("name"))
    params.add_column(Text("value"), justify="right")
    for name, value in report.parameters:
        params.add_row(Text(name), Text(tx.value_text(value)))
    elements = Table(box=box.SIMPLE, header_style="bold", title=Text("elements"))
    elements.add_column(Text("kind"))
    elements.add_column(Text("statement"))
    for kind, text in report.elements:
        elements.add_row(Text(kind), Text(text))
    parts = [params, elements]
    if report.constraints:
        constraints = Table(box=box.SIMPLE, header_style="bold", title=Text("constraints"))
        constraints.add_column(Text("constraint"))
        for c in report.constraints:
            constraints.add_row(Text(c))
        parts.append(constraints)
    n, mm = len(report.coordinates), len(report.constraints)
    parts.append(Text(f"n − m = {n} − {mm} = {tx.plural(report.dof, 'degree')} of freedom"))
    return parts


def _step_panel(step) -> Panel:
    formulas = step.formula if isinstance(step.formula, list) else [step.formula]
    body = []
    for formula in formulas:
        if isinstance(formula, Labelled):
            body.append(Text(f"{formula.label} = {tx.compact(formula.expr)}"))
        elif isinstance(formula, list):
            body.append(Text(",  ".join(tx.compact(f) for f in formula)))
        else:
            body.append(Text(tx.pretty(formula)))
    if step.explanation:
        body.append(Text(step.explanation, style="dim italic"))
    return Panel(Group(*body), title=Text(step.title), title_align="left", box=box.ROUNDED)


def render_table(report, options: RenderOptions) -> str:
    console = _console(options)
    console.print(_header(report))
    if report.command == "check":
        for part in _check_tables(report):
            console.print(part)
    elif report.command in ("freq", "modes"):
        console.print(_modes_table(report, options))
        for sentence in tx.mode_sentences(report):
            console.print(Text(sentence))
        if report.command == "modes":
            for table in (
                _shapes_table(report, "shape_closed_form", "closed-form shapes"),
                _shapes_table(report, "shape", "mode shapes (largest component 1)"),
                _shapes_table(report, "shape_mass_normalised", "mass-normalised shapes (φᵀMφ = 1)"),
            ):
                if table is not None:
                    console.print(table)
        for text, value in report.deflections:
            console.print(Text(f"static stretch of '{text}': {tx.compact(value)}"))
    elif report.command == "verify":
        console.print(_modes_table(report, options))
        console.print(_verify_table(report))
        console.print(
            Text(
                "all modes agree with the simulation" if report.passed else "some modes disagree with the simulation",
                style="bold",
            )
        )
    elif report.command == "derive":
        if report.show_steps:
            for step in report.steps:
                console.print(_step_panel(step))
            if report.modes:
                console.print(_modes_table(report, options))
        else:
            console.print(Text("Equations of motion", style="bold"))
            for eq in report.equations:
                console.print(Panel(Text(tx.pretty(eq)), box=box.ROUNDED))
    return cast(io.StringIO, console.file).getvalue()
