"""Rich tables and panels for a person at a terminal.

Every string goes in as :class:`rich.text.Text`, never as markup, so unit
brackets like ``[rad/s]`` and the user's own text are shown as written.
"""

from __future__ import annotations

import io
import re
from typing import cast

from rich import box
from rich.cells import cell_len
from rich.console import Console, Group, JustifyMethod, OverflowMethod
from rich.panel import Panel
from rich.table import Table
from rich.text import Text

from vibcalc import document as d
from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions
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


def _summary(block: d.Summary) -> Text:
    out = Text()
    out.append(block.title, style="bold")
    out.append(f"  ({block.file})" if block.title != block.file else "", style="dim")
    out.append("\n" + block.sentence)
    return out


def _parts(block: d.Table, width: int) -> list[list[int]]:
    """The shown columns in parts that each fit ``width`` at their natural width, the first column (the row's
    name: elements, mode, t) repeated in every part; one part when the whole table fits. A table squeezed
    into narrow columns folds its numbers digit by digit, unreadable (the Timoshenko beam's convergence table)."""
    shown = block.shown_columns()

    def natural(i: int) -> int:  # the text, a space either side and one rule
        cells = [cell_len(tx.cell_text(block.columns[i], row[i])) for row in block.rows]
        return max([cell_len(block.columns[i].heading), *cells]) + 3

    if len(shown) < 2 or 1 + sum(natural(i) for i in shown) <= width:
        return [shown]
    key = shown[0]
    units: list[list[int]] = []  # columns of one mode stay together (omega3 and its change3)
    for i in shown[1:]:
        mode = _SUFFIX.findall(block.columns[i].key)
        if units and mode and _SUFFIX.findall(block.columns[units[-1][-1]].key) == mode:
            units[-1].append(i)
        else:
            units.append([i])
    parts: list[list[int]] = [[key]]
    used = 1 + natural(key)
    for unit in units:
        size = sum(natural(i) for i in unit)
        if len(parts[-1]) > 1 and used + size > width:
            parts.append([key])
            used = 1 + natural(key)
        parts[-1].extend(unit)
        used += size
    return parts


_SUFFIX = re.compile(r"\d+$")


def _tables(block: d.Table, width: int) -> list[Table]:
    """The block as one rich table, or as several side by side in reading order when it is too wide."""
    parts = _parts(block, width)
    if len(parts) == 1:
        return [_table(block, parts[0], block.title)]
    count = len(parts)
    return [_table(block, part, f"{block.title} ({n} of {count})") for n, part in enumerate(parts, start=1)]


def _table(block: d.Table, shown: list[int], title: str) -> Table:
    table = Table(box=box.ROUNDED, header_style="bold", title=Text(title))
    for i in shown:
        column = block.columns[i]
        justify = "right" if column.kind == "number" or column.key.startswith("mode") else "left"
        # a number that does not fit wraps, never cut to an ellipsis: no digit of an answer is hidden
        overflow: OverflowMethod = "fold" if column.kind == "number" else "ellipsis"
        table.add_column(Text(column.heading), justify=cast(JustifyMethod, justify), overflow=overflow)
    for row in block.rows:
        table.add_row(*[Text(tx.cell_text(block.columns[i], row[i])) for i in shown])
    return table


def _formula(formula) -> Text:
    if isinstance(formula, Labelled):
        return Text(f"{formula.label} = {tx.compact(formula.expr)}")
    if isinstance(formula, list):
        return Text(",  ".join(tx.compact(f) for f in formula))
    return Text(tx.pretty(formula))


def _equations(block: d.Equations) -> Panel:
    body = [_formula(f) for f in block.formulas]
    if block.explanation:
        body.append(Text(block.explanation, style="dim italic"))
    return Panel(Group(*body), title=Text(block.title), title_align="left", box=box.ROUNDED)


def render_table(doc: d.Document, options: RenderOptions) -> str:
    """Rich tables and panels, one per block."""
    console = _console(options)
    for block in doc.blocks:
        if isinstance(block, d.Summary):
            console.print(_summary(block))
        elif isinstance(block, d.Statement):
            style = "dim" if block.muted else ""
            line = Text(f"{block.label}: ", style=style)
            line.append(
                ", ".join(tx.compact(f) + tx.beside(block.number_of(i)) for i, f in enumerate(block.formulas)),
                style=style,
            )
            if block.words:
                line.append(f" ({block.words})", style=style)
            console.print(line)
        elif isinstance(block, d.Table):
            for table in _tables(block, console.width):
                console.print(table)
        elif isinstance(block, d.Heading):
            console.print(Text(block.text, style="bold"))
        elif isinstance(block, d.Equations):
            console.print(_equations(block))
        elif isinstance(block, d.Matrix):
            console.print(Text(tx.pretty(block.matrix)))
        elif isinstance(block, d.Note):
            console.print(Text(block.text, style="dim" if block.kind == "note" else ""))
        elif isinstance(block, d.Verdict):
            console.print(Text(block.text, style="bold"))
    return cast(io.StringIO, console.file).getvalue()
