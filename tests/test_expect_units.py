"""``--expect`` with a unit (issue 27, point 4): '10 rad/s' and '1 J' were internal errors
(AttributeError _expr_WithUnit). A unit of what the option checks is converted to SI; any other unit is a
located error. The oscillator's ω = √(k/m) = 10 rad/s by hand."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

SPRING = "coordinates: x\nparameters: m = 1, k = 100\nmass m at x\nspring k stretch x\n"
RPM = 10 * 60 / (2 * math.pi)  # 10 rad/s in revolutions per minute


def _expect(tmp_path, *args: str):
    path = tmp_path / "spring.txt"
    path.write_text(SPRING, encoding="utf-8")
    return CliRunner().invoke(app, ["freq", str(path), "--json", *args])


@pytest.mark.parametrize(
    ("answer", "verdict"),
    [("10 rad/s", "right"), (f"{RPM:.8f} rpm", "right"), ("11 rad/s", "wrong"), (f"{RPM * 1.01:.8f} rpm", "wrong")],
)
def test_a_frequency_with_its_unit_is_checked_in_si(tmp_path, answer, verdict):
    done = _expect(tmp_path, "--expect", answer)
    assert "internal error" not in done.output
    check = json.loads(done.stdout)["expectation"]
    assert [c["verdict"] for c in check["frequencies"]] == [verdict]


@pytest.mark.parametrize(
    ("option", "answer", "words"),
    [
        ("--expect", "10 J", "an angular rate"),
        ("--expect-T", "1 rad/s", "an energy"),
        ("--expect-V", "2 m", "an energy"),
    ],
)
def test_a_unit_of_something_else_is_refused_where_it_stands(tmp_path, option, answer, words):
    done = _expect(tmp_path, option, answer)
    assert done.exit_code in (1, 2)
    assert f"{option} takes {words}" in done.output and "E110" in done.output
    assert "internal error" not in done.output and "Traceback" not in done.output


def test_an_energy_in_kilojoules_is_read_in_joules(tmp_path):
    done = _expect(tmp_path, "--expect-V", "0.05 kJ")  # V = k x²/2 is not a number: wrong, but read
    assert "internal error" not in done.output
    assert json.loads(done.stdout)["expectation"] is not None
