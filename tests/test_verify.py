"""`verify`: every bundled problem's predicted modes agree with a simulation
of its full nonlinear equations of motion — and a wrong prediction fails."""

from __future__ import annotations

import math
import re

import pytest
from conftest import LUMPED, PROBLEMS_DIR, load

# every run's time budget: a safety net, not what is tested (bench/ measures speed). The default 60 s of wall
# time failed right answers on a loaded machine, so each run gets an hour: the outcome is the input's alone
HOUR = 3600


def overrides(path):
    match = re.search(r"^# verify with: (.+)$", path.read_text(encoding="utf-8"), re.MULTILINE)
    if not match:
        return {}
    pairs = [item.split("=") for item in match.group(1).split(",")]
    return {name.strip(): value.strip() for name, value in pairs}


# velocity constraints (a rolling disc, a knife edge) are simulated with Maggi's equations about their steady
# motion (vibcalc.verify.constrained; tests/test_rolling_simulate.py); the bicycle, linearized in numbers beside
# its front contact, with Maggi's equations evaluated in numbers (tests/test_bicycle_simulate.py)
SIMULATED = list(LUMPED)


# a continuous member is not simulated yet: verify refuses it (tests/test_continuum.py)
@pytest.mark.parametrize("path", SIMULATED, ids=[p.stem for p in SIMULATED])
def test_every_problem_verifies(path):
    from vibcalc.answers import verification

    # with values the equilibria come from numbers first
    report = verification(load(path, overrides=overrides(path)), timeout=HOUR)
    assert report.checks, "no mode was checked"
    measured = [c for c in report.checks if c.passed is not None]
    assert measured, "nothing could be measured"
    for check in measured:
        assert check.passed, f"mode {check.index}: {check}"
    assert report.passed


def test_a_wrong_prediction_fails(monkeypatch):
    """The simulation is independent of the prediction: perturb the prediction by 1%."""
    from dataclasses import replace

    from vibcalc import answers
    from vibcalc.analysis.modal import modes as modal

    original = modal.numeric_modes

    def off_by_one_percent(*args):
        return [replace(mode, omega=mode.omega * 1.01) for mode in original(*args)]

    monkeypatch.setattr(modal, "numeric_modes", off_by_one_percent)
    report = answers.verification(load(PROBLEMS_DIR / "two-mass-three-springs.txt"), timeout=HOUR)
    assert report.passed is False
    assert all(c.passed is False for c in report.checks)
    assert all(c.error == pytest.approx(0.01 / 1.01, rel=1e-3) for c in report.checks)


def test_damping_ratio_is_measured():
    from vibcalc.answers import verification

    report = verification(load(PROBLEMS_DIR / "damped-oscillator.txt"), timeout=HOUR)
    (check,) = report.checks
    assert check.zeta_simulated == pytest.approx(0.1, rel=1e-5)


def test_verify_needs_values():
    from vibcalc.answers import verification
    from vibcalc.errors import VibcalcError

    with pytest.raises(VibcalcError, match="missing: m, k, l0, g"):
        verification(load(PROBLEMS_DIR / "spring-pendulum.txt"))


def test_verify_cli_exit_codes(runner, monkeypatch):
    from vibcalc.cli import app

    good = runner.invoke(app, ["verify", str(PROBLEMS_DIR / "pulley.txt"), "--json", "--timeout", str(HOUR)])
    assert good.exit_code == 0
    import json

    data = json.loads(good.stdout)
    assert data["verification"]["passed"] is True
    missing = runner.invoke(app, ["verify", str(PROBLEMS_DIR / "spring-pendulum.txt")])
    assert missing.exit_code == 1
    assert "--set m=..." in missing.stderr


def _perturbed(monkeypatch, which: int, factor: float, field: str = "omega"):
    """Every later analysis predicts mode ``which`` (1-based) ``factor`` times too fast, the others as they are."""
    from dataclasses import replace

    from vibcalc.analysis.modal import modes as modal

    original = modal.numeric_modes

    def off(*args):
        return [
            replace(mode, **{field: getattr(mode, field) * factor}) if i == which - 1 else mode
            for i, mode in enumerate(original(*args))
        ]

    monkeypatch.setattr(modal, "numeric_modes", off)


def test_one_wrong_mode_among_several_is_the_one_that_fails(monkeypatch):
    """The modes are simulated together (one stacked integration, each mode on its own time scale):
    a 1% error in one mode's frequency must show in that mode's check, and only there."""
    from vibcalc.answers import verification

    _perturbed(monkeypatch, 2, 1.01)
    report = verification(load(PROBLEMS_DIR / "three-mass-chain.txt"), timeout=HOUR)
    assert report.passed is False
    assert [c.passed for c in report.checks] == [True, False, True]
    assert report.checks[1].error == pytest.approx(0.01 / 1.01, rel=1e-3)
    # the simulated frequency is the true one, whatever was predicted: k/m = 100 in the file
    truth = [10 * (2 * math.sin(j * math.pi / 8)) for j in (1, 2, 3)]
    assert [c.simulated for c in report.checks] == pytest.approx(truth, rel=1e-9)


def test_a_wrong_damped_frequency_fails(monkeypatch):
    from vibcalc.answers import verification

    _perturbed(monkeypatch, 1, 1.003, field="omega_d")
    report = verification(load(PROBLEMS_DIR / "damped-two-dof.txt"), timeout=HOUR)
    assert [c.passed for c in report.checks] == [False, True]
    assert report.checks[0].error == pytest.approx(0.003 / 1.003, rel=1e-3)


@pytest.mark.parametrize("name", ["double-pendulum", "damped-two-dof", "bead-on-ellipse", "triple-pendulum"])
def test_modes_simulated_together_measure_what_each_alone_measures(monkeypatch, name):
    """The stacked integration against the modes integrated one by one (the way verify did it before):
    the same simulated frequencies and damping ratios, far inside the tolerance."""
    from vibcalc import answers, verify

    path = PROBLEMS_DIR / f"{name}.txt"
    stacked = []
    original = verify._check_together

    def spy(*args):
        stacked.append(original(*args))
        return stacked[-1]

    monkeypatch.setattr(verify, "_check_together", spy)
    together = answers.verification(load(path, overrides=overrides(path)), timeout=HOUR)
    assert stacked and stacked[0] is not None, "the modes were not integrated together"
    monkeypatch.setattr(verify, "_check_together", lambda *args: None)
    alone = answers.verification(load(path, overrides=overrides(path)), timeout=HOUR)
    assert len(together.checks) == len(alone.checks) > 0
    for a, b in zip(together.checks, alone.checks):
        assert a.simulated == pytest.approx(b.simulated, rel=1e-8)
        assert a.passed == b.passed
        if b.zeta_simulated is not None:
            assert a.zeta_simulated == pytest.approx(b.zeta_simulated, rel=1e-6)


def test_stacked_rates_are_the_double_pendulums_textbook_equations():
    """The right-hand side, evaluated for a stack of states at once, against the double pendulum's
    equations written by hand (m = l = 1): M(θ) θ'' = b(θ, θ')."""
    import numpy as np

    from vibcalc.answers import analysed
    from vibcalc.integrate import build_simulation

    _, analysis = analysed(load(PROBLEMS_DIR / "double-pendulum.txt"))
    sim = build_simulation(analysis.mech)
    g = 9.81
    states = np.random.default_rng(13).uniform(-2.0, 2.0, size=(7, 4))
    stacked = sim.rates(np.linspace(0.0, 3.0, 7), states)
    for row, (t1, t2, w1, w2) in zip(stacked, states):
        d = t1 - t2
        M = np.array([[2.0, math.cos(d)], [math.cos(d), 1.0]])
        b = np.array([-math.sin(d) * w2**2 - 2 * g * math.sin(t1), math.sin(d) * w1**2 - g * math.sin(t2)])
        assert row == pytest.approx([w1, w2, *np.linalg.solve(M, b)], rel=1e-12, abs=1e-12)
    assert sim.rhs(0.0, states[3]) == pytest.approx(stacked[3], rel=1e-14, abs=1e-14)


def test_verify_of_several_coordinates_loads_neither_the_backbone_nor_maggis_equations():
    """The backbone (one degree of freedom) and Maggi's equations (velocity constraints) are imported only by
    the problems that need them: start-up a run of the double pendulum does not pay for."""
    import subprocess
    import sys

    code = (
        "import sys, vibcalc\n"
        f"report = vibcalc.load({str(PROBLEMS_DIR / 'double-pendulum.txt')!r}).verify(timeout={HOUR})\n"
        "print(report.answer.passed, [m for m in ('vibcalc.analysis.backbone', 'vibcalc.verify.constrained',\n"
        "    'vibcalc.analysis.numeric_motion', 'vibcalc.analysis.nonholonomic') if m in sys.modules])\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=HOUR)
    assert done.stdout.strip() == "True []", done.stderr


@pytest.mark.parametrize("c", ["18", "19"])
def test_a_heavily_damped_oscillation_is_not_measured_rather_than_failed(c):
    """m = 1, k = 100, ζ = c/20 = 0.9 or 0.95: ω_d = 10√(1 − ζ²) is right (the closed form), but the motion
    decays e^(−13) and more a period, below the integrator's tolerance before three crossings: verify timed
    4.56 for 4.36 and said FAIL. It must say it could not measure, and not decide."""
    import json

    from typer.testing import CliRunner

    from vibcalc.cli import app

    text = f"coordinates: x\nparameters: m = 1, k = 100, c = {c}\nmass m at x\nspring k stretch x\ndamper c rate x'\n"
    result = CliRunner().invoke(app, ["verify", "-", "--json"], input=text)
    assert result.exit_code == 0, result.output
    verification = json.loads(result.stdout)["verification"]
    (check,) = verification["modes"]
    assert check["passed"] is None and "decays it" in check["detail"]
    assert check["predicted"] == pytest.approx(10 * math.sqrt(1 - (float(c) / 20) ** 2), rel=1e-12)
    assert verification["passed"] is None


def test_a_moderately_damped_oscillation_is_still_measured():
    from typer.testing import CliRunner

    from vibcalc.cli import app

    text = "coordinates: x\nparameters: m = 1, k = 100, c = 10\nmass m at x\nspring k stretch x\ndamper c rate x'\n"
    result = CliRunner().invoke(app, ["verify", "-"], input=text)
    assert result.exit_code == 0 and "# passed: all modes agree with the simulation" in result.stdout
