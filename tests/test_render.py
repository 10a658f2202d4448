"""Each format carries the same results: TSV, units, Markdown and LaTeX for every command."""

from __future__ import annotations

import csv
import io
import json
import math

import pytest
from conftest import PROBLEMS_DIR

from vibcalc.cli import app

TWO = str(PROBLEMS_DIR / "two-mass-three-springs.txt")


def test_tsv_has_one_header_row_and_tab_separated_fields(runner):
    result = runner.invoke(app, ["freq", TWO, "--format", "tsv"])
    rows = list(csv.reader(io.StringIO(result.stdout), delimiter="\t"))
    assert rows[0][:4] == ["mode", "kind", "omega_rad_s", "f_hz"]
    assert all(len(row) == len(rows[0]) for row in rows)
    assert [float(row[2]) for row in rows[1:]] == pytest.approx([10.0, math.sqrt(300)])
    assert not any(line.startswith("#") for line in result.stdout.splitlines())


@pytest.mark.parametrize("fmt", ["table", "plain", "markdown", "latex", "json"])
def test_rpm_everywhere(runner, fmt):
    result = runner.invoke(app, ["freq", TWO, "--unit", "rpm", "--format", fmt])
    assert result.exit_code == 0
    rpm = 10 * 60 / (2 * math.pi)  # 95.4930 rpm
    if fmt == "json":
        frequency = json.loads(result.stdout)["modes"][0]["frequency"]
        assert frequency["unit"] == "rpm" and frequency["value"] == pytest.approx(rpm)
    else:
        assert "95.49" in result.stdout
        assert "rpm" in result.stdout


@pytest.mark.parametrize("command", ["check", "freq", "modes", "verify", "derive"])
def test_markdown_and_latex_for_every_command(runner, command):
    for fmt in ("markdown", "latex"):
        result = runner.invoke(app, [command, TWO, "--format", fmt])
        assert result.exit_code == 0, result.stderr
        first = result.stdout.splitlines()[0]
        assert first.startswith("# Two masses") if fmt == "markdown" else first.startswith("% vibcalc")


def test_latex_escapes_user_text(runner):
    text = "title: 50% of a $5 & #1 {x}\ncoordinates: x\nparameters: m = 1, k = 1\nmass m at x\nspring k stretch x\n"
    result = runner.invoke(app, ["freq", "-", "--format", "latex"], input=text)
    assert r"\section*{50\% of a \$5 \& \#1 \{x\}}" in result.stdout


def test_markdown_shapes_table(runner):
    result = runner.invoke(app, ["modes", TWO, "--format", "markdown"])
    assert "**Mode shapes (largest component 1)**" in result.stdout
    assert "| $x_{1}$ | 1 | 1 |" in result.stdout
