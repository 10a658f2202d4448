"""The rich table at a terminal's width (a newcomer's finding 5): a table wider than the terminal is split
into parts that fit, the first column repeated in each and a mode's columns kept together, so that no number
is folded digit by digit into a column one character wide."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from vibcalc import document as d
from vibcalc.render import RenderOptions, render
from vibcalc.render.table import render_table

TIMOSHENKO = Path(__file__).resolve().parents[1] / "problems" / "timoshenko-beam.txt"
NUMBER = re.compile(r"^-?\d+(\.\d+)?(e-?\d+)?$")


def cells(text: str) -> list[str]:
    """The cells of the drawn tables' body rows (between the rules │), stripped."""
    out = []
    for line in text.splitlines():
        if line.startswith("│"):
            out += [c.strip() for c in line.strip("│").split("│")]
    return out


def wide_table() -> d.Table:
    columns = [d.Column("elements", "elements")]
    for n in range(1, 13):
        columns += [
            d.Column(f"omega{n}", f"ω{n}", "rad/s", kind="number", digits=10),
            d.Column(f"change{n}", "change", "rad/s", kind="number", digits=3),
        ]
    rows = [(str(e), *[v for n in range(1, 13) for v in (123.4567891 * n + e, -0.001234 * e)]) for e in (8, 16, 32)]
    return d.Table("convergence", "convergence", tuple(columns), tuple(rows))


@pytest.mark.parametrize("width", [60, 100, 160])
def test_a_wide_table_is_split_and_every_number_stays_whole(width):
    table = wide_table()
    out = render_table(d.Document("freq", "t", "t.txt", (table,)), RenderOptions(width=width))
    assert max(len(line) for line in out.splitlines()) <= width
    shown = cells(out)
    for row in table.rows:
        for value in row[1:]:
            assert f"{value:.10g}" in shown or f"{value:.3g}" in shown, value  # whole, in one cell
    assert shown.count("8") == out.count(" of ") > 1  # the elements repeated in every part, each part titled
    # a mode's ω and its change stay in one part: every header line that names ωn also has its change after it
    for line in out.splitlines():
        if "ω" in line:
            assert line.count("ω") == line.count("change")


def test_a_table_that_fits_is_drawn_whole():
    table = d.Table("t", "t", (d.Column("mode", "mode"), d.Column("omega", "ω", "rad/s", kind="number")), (("1", 2.5),))
    out = render_table(d.Document("freq", "t", "t.txt", (table,)), RenderOptions(width=60))
    assert " of " not in out and "2.5" in cells(out)


def test_the_timoshenko_convergence_table_is_readable_at_100_columns():
    """`vibcalc freq problems/timoshenko-beam.txt --format table --modes 10`: no digits run down a column."""
    import vibcalc

    answer = vibcalc.load(TIMOSHENKO).freq(modes=10).answer
    out = render(answer, "table", RenderOptions(width=100, color=False))
    assert max(len(line) for line in out.splitlines()) <= 100
    numbers = [c for c in cells(out) if NUMBER.match(c)]
    assert "8.387360447" in numbers and "113.9659949" in numbers  # ω1 and ω10 at 512 elements, whole
    # every body cell of the convergence parts is a whole number, a dash, or the elements
    convergence = out[out.index("convergence:") :]
    assert convergence.count(" of ") >= 2  # split, at 100 columns
    for line in convergence.splitlines():
        if line.startswith("│ ") and line[2:5].strip().isdigit():
            for c in line.strip("│").split("│"):
                assert NUMBER.match(c.strip()) or c.strip() == "-", line
