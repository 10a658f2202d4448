"""`verify`: every bundled problem's predicted modes agree with a simulation
of its full nonlinear equations of motion — and a wrong prediction fails."""

from __future__ import annotations

import re

import pytest
from conftest import PROBLEMS, PROBLEMS_DIR, load


def overrides(path):
    match = re.search(r"^# verify with: (.+)$", path.read_text(encoding="utf-8"), re.MULTILINE)
    if not match:
        return {}
    pairs = [item.split("=") for item in match.group(1).split(",")]
    return {name.strip(): value.strip() for name, value in pairs}


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.stem for p in PROBLEMS])
def test_every_problem_verifies(path):
    from vibcalc.verify import verification

    # with values the equilibria come from numbers first: no problem waits out a symbolic budget
    report = verification(load(path, overrides=overrides(path)))
    assert report.checks, "no mode was checked"
    measured = [c for c in report.checks if c.passed is not None]
    assert measured, "nothing could be measured"
    for check in measured:
        assert check.passed, f"mode {check.index}: {check}"
    assert report.passed


def test_a_wrong_prediction_fails(monkeypatch):
    """The simulation is independent of the prediction: perturb the prediction by 1%."""
    from dataclasses import replace

    from vibcalc import verify
    from vibcalc.analysis import modal

    original = modal.numeric_modes

    def off_by_one_percent(*args):
        return [replace(mode, omega=mode.omega * 1.01) for mode in original(*args)]

    monkeypatch.setattr(modal, "numeric_modes", off_by_one_percent)
    report = verify.verification(load(PROBLEMS_DIR / "two-mass-three-springs.txt"))
    assert report.passed is False
    assert all(c.passed is False for c in report.checks)
    assert all(c.error == pytest.approx(0.01 / 1.01, rel=1e-3) for c in report.checks)


def test_damping_ratio_is_measured():
    from vibcalc.verify import verification

    report = verification(load(PROBLEMS_DIR / "damped-oscillator.txt"))
    (check,) = report.checks
    assert check.zeta_simulated == pytest.approx(0.1, rel=1e-5)


def test_verify_needs_values():
    from vibcalc.errors import VibcalcError
    from vibcalc.verify import verification

    with pytest.raises(VibcalcError, match="missing: m, k, l0, g"):
        verification(load(PROBLEMS_DIR / "spring-pendulum.txt"))


def test_verify_cli_exit_codes(runner, monkeypatch):
    from vibcalc.cli import app

    good = runner.invoke(app, ["verify", str(PROBLEMS_DIR / "pulley.txt"), "--json"])
    assert good.exit_code == 0
    import json

    data = json.loads(good.stdout)
    assert data["verification"]["passed"] is True
    missing = runner.invoke(app, ["verify", str(PROBLEMS_DIR / "spring-pendulum.txt")])
    assert missing.exit_code == 1
    assert "--set m=..." in missing.stderr
