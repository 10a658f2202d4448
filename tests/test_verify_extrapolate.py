"""verify's zero-amplitude extrapolation (vibcalc.verify.extrapolate): a right prediction that misses at a large
amplitude only because of the nonlinearity passes on the extrapolated value; a wrong one still fails.

The truth is the textbook pendulum: ω₀ = √(g/l), and at the amplitude θ₀ the period's first correction,
ω ≈ ω₀(1 − θ₀²/16) (e.g. Landau & Lifshitz, Mechanics, §28). Two pendulums side by side, not coupled, so that
verify does not predict on the one-degree-of-freedom backbone: each mode is one pendulum swinging alone."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

import vibcalc

TWO = """title: Two pendulums side by side, not coupled
coordinates: theta1, theta2
parameters: m = 1, l1 = 1, l2 = 2, g = 9.81
point P1 = (l1*sin(theta1), -l1*cos(theta1))
point P2 = (1 + l2*sin(theta2), -l2*cos(theta2))
mass m at P1
mass m at P2
gravity g
"""
OMEGAS = [math.sqrt(9.81 / 2), math.sqrt(9.81 / 1)]  # the modes in order: the longer pendulum first


def _verify(amplitude, tolerance=1e-3):
    # an hour's budget: a safety net, not a speed test (the default 60 s of wall time failed under load)
    return vibcalc.parse(TWO).verify(amplitude=amplitude, periods=20, tolerance=tolerance, timeout=3600).answer


def test_the_textbook_shift_misses_the_tolerance_at_a_large_amplitude():
    """With a loose tolerance nothing is extrapolated: the simulated ω at θ₀ = 0.2 is ω₀(1 − θ₀²/16), 2.5e-3 low."""
    report = _verify(0.2, tolerance=1e-2)
    for check, omega in zip(report.checks, OMEGAS):
        assert check.simulated == pytest.approx(omega * (1 - 0.2**2 / 16), rel=2e-5)  # next term 11θ₀⁴/3072
        assert check.error > 2e-3
    assert not [n for n in report.notes if "extrapolated" in n.text]


def test_a_right_prediction_passes_on_its_zero_amplitude_extrapolation():
    report = _verify(0.2)
    assert report.passed
    for check, omega in zip(report.checks, OMEGAS):
        assert check.passed
        assert check.simulated == pytest.approx(omega, rel=1e-5)  # well inside the tolerance 1e-3 of √(g/l)
        assert "extrapolated to zero amplitude from 0.2 and 0.1" in check.detail
    (note,) = [n for n in report.notes if "extrapolated" in n.text]
    assert note.text.startswith("modes 1, 2 missed the tolerance at the amplitude 0.2")


@pytest.mark.parametrize(
    "high, amplitude, extrapolated",
    [(1.01, 0.2, False), (1.0015, 0.6, True)],
    ids=["1% high: the miss does not shrink as a²", "0.15% high: extrapolated and still off"],
)
def test_a_wrong_prediction_still_fails(monkeypatch, high, amplitude, extrapolated):
    """The prediction made too high through the public answer: at 1 % the discrepancy barely falls at half the
    amplitude (the miss stands); at 0.15 % beside a nonlinear shift of 2.3 % it falls 3.4-fold, the value is
    extrapolated, and the extrapolation is √(g/l), 0.15 % from the prediction: still a miss."""
    from vibcalc.analysis.modal import modes as modal

    original = modal.numeric_modes

    def too_high(*args):
        return [replace(mode, omega=mode.omega * high) for mode in original(*args)]

    monkeypatch.setattr(modal, "numeric_modes", too_high)
    report = _verify(amplitude)
    assert report.passed is False
    for check, omega in zip(report.checks, OMEGAS):
        assert check.passed is False
        assert ("extrapolated to zero amplitude" in check.detail) is extrapolated
        assert [run[0] for run in check.measured] == [amplitude, amplitude / 2]  # both runs kept, miss or not
        if extrapolated:
            assert check.simulated == pytest.approx(omega, rel=2e-4)
            assert check.error == pytest.approx(0.0015 / 1.0015, rel=0.15)
        else:
            assert "the miss stands" in check.detail
    assert not [n for n in report.notes if "extrapolated" in n.text]


def test_the_measured_values_are_fields_of_the_json_and_shown_in_text(tmp_path):
    """Both runs' values stand in the JSON's ``measured`` (valid by the schema) and in the text table: each is the
    textbook ω₀(1 − θ₀²/16) at its amplitude, and ``simulated`` is their Richardson extrapolation."""
    import json
    from importlib import resources

    import jsonschema
    from typer.testing import CliRunner

    from vibcalc.cli import app

    problem = tmp_path / "two.txt"
    problem.write_text(TWO, encoding="utf-8")
    out = CliRunner().invoke(app, ["verify", str(problem), "--timeout", "600", "--amplitude", "0.2", "--json"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    for mode, omega in zip(data["verification"]["modes"], OMEGAS):
        runs = mode["measured"]
        assert [run["amplitude"] for run in runs] == [0.2, 0.1]
        for run in runs:
            assert run["simulated"] == pytest.approx(omega * (1 - run["amplitude"] ** 2 / 16), rel=2e-5)
            assert run["zeta_simulated"] is None
        assert mode["simulated"] == pytest.approx((4 * runs[1]["simulated"] - runs[0]["simulated"]) / 3, rel=1e-15)
    text = (
        CliRunner()
        .invoke(app, ["verify", str(problem), "--timeout", "600", "--amplitude", "0.2", "--format", "markdown"])
        .stdout
    )
    assert "measured at amplitude a" in text
    for mode in data["verification"]["modes"]:
        assert all(f"{run['amplitude']:g}: {run['simulated']:.10g}" in text for run in mode["measured"])
    # a check run once has none, and the human text has no such column
    args = ["verify", str(problem), "--timeout", "600", "--amplitude", "0.2", "--tolerance", "1e-2"]
    once = CliRunner().invoke(app, [*args, "--json"])
    assert all(mode["measured"] is None for mode in json.loads(once.stdout)["verification"]["modes"])
    assert "measured at amplitude" not in CliRunner().invoke(app, [*args, "--format", "markdown"]).stdout


def test_the_rule_on_the_numbers():
    from vibcalc.verify.extrapolate import discrepancy_ratio, richardson

    # v(a) = 2 + 0.3a² − 0.05a⁴ at a = 0.5: Richardson leaves the a⁴ term's quarter
    v = [2 + 0.3 * a**2 - 0.05 * a**4 for a in (0.5, 0.25)]
    assert discrepancy_ratio(2.0, *v) == pytest.approx(4 * (1 - 0.05 * 0.25 / 0.3) / (1 - 0.05 * 0.25 / 1.2))
    assert richardson(*v) - 2 == pytest.approx(0.05 * 0.5**4 / 4)
