"""``simulate`` and ``verify`` of the benchmark bicycle (problems/whipple-bicycle.txt): Maggi's (Kane's)
equations evaluated in numbers, the pitch kept on the front contact by Newton (analysis/numeric_rates.py).

Truths independent of vibcalc (tests/reference/bicycle.py): the paper's own linear model M q̈ + v C1 q̇ +
(g K0 + v² K2) q = 0 with its published matrices (Meijaard, Papadopoulos, Ruina & Schwab 2007), integrated
with scipy; T + V and the front contact of the same four bodies built with sympy; Table 2's eigenvalues.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from reference.bicycle import (
    benchmark_bicycle_contact,
    benchmark_bicycle_energy,
    paper_lean_and_steer,
    paper_state_matrix,
)

import vibcalc

BICYCLE = PROBLEMS_DIR / "whipple-bicycle.txt"
TABLE_2 = [
    -14.07838969279820,
    -0.77534188219585 - 4.46486771378823j,
    -0.77534188219585 + 4.46486771378823j,
    -0.32286642900409,
]
START = {"phi": 0.01, "delta'": 0.05}  # lean 0.01 rad, steer rate 0.05 rad/s: (φ, δ, φ', δ') = (0.01, 0, 0, 0.05)


@pytest.fixture(scope="module")
def run():
    return vibcalc.load(BICYCLE).simulate(until=3.0, every=0.05, initial=START, timeout=3600)


def _column(run, name):
    motion = run.time_response
    return np.asarray(motion.positions)[:, list(motion.coordinates).index(name)]


def test_the_papers_matrices_give_table_2():
    """The reference's linear model is the paper's: its eigenvalues at v = 5 are Table 2's."""
    roots = sorted(np.linalg.eigvals(paper_state_matrix(5.0)), key=lambda s: (s.real, s.imag))
    assert np.allclose(roots, TABLE_2, rtol=1e-9, atol=0)


def test_lean_and_steer_follow_the_papers_linear_model(run):
    times = np.asarray(run.time_response.times_s)
    linear = paper_lean_and_steer(5.0, [0.01, 0.0, 0.0, 0.05], times)
    simulated = np.column_stack([_column(run, "phi"), _column(run, "delta")])
    peak = float(np.max(np.abs(linear)))
    assert peak > 0.015  # the steer swings out to twice the start's lean: a motion worth comparing
    # the difference is the nonlinear part, O(amplitude) relative (0.02 rad; 1.4e-3 measured, cubic terms)
    assert float(np.max(np.abs(simulated - linear))) <= 0.01 * peak


def test_energy_of_the_papers_bodies_is_kept(run):
    """T + V of the four bodies (built independently) along the simulated motion: the benchmark has no
    dissipation, so it stays at its start; and vibcalc's own T + V is the same number."""
    energy = benchmark_bicycle_energy()
    motion = run.time_response
    values = np.array([energy(q, v) for q, v in zip(motion.positions, motion.velocities)])
    steady = energy(np.zeros(8), [5.0, 0, 0, 0, 0, 0, 5.0 / 0.3, 5.0 / 0.35])  # the upright run at 5 m/s
    disturbance = abs(values[0] - steady)
    assert disturbance > 1e-3  # J: the lean's and the steer's share
    assert float(np.max(np.abs(values - values[0]))) <= 1e-6 * disturbance
    assert np.allclose(motion.energy, values, rtol=1e-10, atol=0)


def test_the_front_wheel_stays_on_the_ground(run):
    contact = benchmark_bicycle_contact()
    motion = run.time_response
    assert max(abs(contact(q)) for q in motion.positions) <= 1e-12
    assert motion.constraint_drift <= 1e-10
    assert float(np.max(np.abs(_column(run, "theta")))) > 0  # the steer pitches the rear frame: Newton moved it


@pytest.mark.slow
def test_the_difference_from_the_linear_model_is_nonlinear():
    """Half the start, a quarter of the relative difference: the bicycle is its own mirror image (φ, δ → −φ, −δ),
    so the first terms the linear model leaves out are cubic. The linear parts agree, not just to a tolerance."""
    errors = []
    for scale in (1.0, 0.5):
        result = vibcalc.load(BICYCLE).simulate(
            until=3.0, every=0.05, initial={"phi": 0.01 * scale, "delta'": 0.05 * scale}, timeout=3600
        )
        times = np.asarray(result.time_response.times_s)
        linear = paper_lean_and_steer(5.0, [0.01 * scale, 0.0, 0.0, 0.05 * scale], times)
        simulated = np.column_stack([_column(result, "phi"), _column(result, "delta")])
        errors.append(float(np.max(np.abs(simulated - linear))) / float(np.max(np.abs(linear))))
    assert errors[1] == pytest.approx(errors[0] / 4, rel=0.05)


def _measured(report):
    return {c.index: c for c in report.checks if c.passed is not None}


@pytest.mark.slow
def test_verify_at_3_m_s_where_the_weave_grows():
    """The weave grows (e^(1.71 t)) while the capsize mode is timed: its cubic coupling into the weave, amplified
    85-fold over the capsize's window, reaches 1.8e-3 of the decay rate at verify's default amplitude 1e-3, a
    quarter of that at 5e-4 (it goes as the amplitude squared): verify judges the capsize on the decay rate
    extrapolated to zero amplitude (vibcalc.verify.extrapolate), and the other modes as measured."""
    report = vibcalc.load(BICYCLE).verify(set={"v": 3}, timeout=3600)
    roots = [complex(s) for s in report.eigenvalues]
    assert any(s.real > 0 and s.imag > 0 for s in roots)  # the weave grows below 4.29 m/s
    measured = _measured(report.answer)
    assert len(measured) >= 3 and all(c.passed for c in measured.values())
    assert report.passed
    capsize = [c for c in measured.values() if "extrapolated to zero amplitude" in c.detail]
    assert [c.quantity for c in capsize] == ["decay rate"]
    assert capsize[0].error < 1e-4  # 1.8e-3 at the amplitude: the extrapolation removes the a² part
    assert [n.text for n in report.answer.notes if n.text.startswith(f"mode {capsize[0].index} missed")]


@pytest.mark.slow
def test_a_wrong_prediction_of_the_bicycle_fails(monkeypatch):
    """The simulation does not read the linearization: D and K made 1.02 and 1.02² times larger move every
    predicted root s to 1.02 s (the same eigenvectors, so the same starts), and verify finds each one wrong."""
    from dataclasses import replace

    from vibcalc.analysis import numeric_motion

    original = numeric_motion.numeric_steady

    def faster(*args, **kwargs):
        found = original(*args, **kwargs)
        M, *D, K0, K1, K2 = found.coefficients
        return replace(found, coefficients=(M, *(1.02 * X for X in D), *(1.02**2 * X for X in (K0, K1, K2))))

    monkeypatch.setattr(numeric_motion, "numeric_steady", faster)
    report = vibcalc.load(BICYCLE).verify(timeout=3600)
    assert report.passed is False
    moving = [c for c in report.answer.checks if c.kind != "rigid-body"]
    assert len(moving) == 3 and all(c.passed is False for c in moving)
    assert all(c.error is not None and c.error > 0.015 for c in moving)  # each about 2% off


def test_the_disc_with_an_implicit_contact_verifies_its_closed_form():
    """A disc whose height the contact ties implicitly (z + z³ = r cos θ, tests/test_numeric_steady.py) goes the
    same numeric route: its simulated lean oscillation is the closed form's (A + m r²) s² = m g r − Ω² C(C + m r²)/A
    at Ω = 1, ω² = 1.6 (m = r = g = 1)."""
    from test_numeric_steady import DISC

    report = vibcalc.parse(DISC).verify(set={"Omega": 1}, timeout=3600)
    (lean,) = [c for c in report.answer.checks if c.kind == "oscillatory"]
    assert lean.simulated == pytest.approx(1.6**0.5, rel=1e-5)
    assert report.passed


def test_what_cannot_be_simulated_is_refused_at_its_line(runner, tmp_path):
    from test_numeric_steady import DISC

    from vibcalc.cli import app

    path = tmp_path / "disc.txt"
    path.write_text(DISC, encoding="utf-8")
    fixed = runner.invoke(app, ["simulate", str(path), "--timeout", "3600", "--until", "1", "--initial", "z=0.3"])
    assert fixed.exit_code == 2 and "z follows from the position constraint" in fixed.stderr  # a usage error
    flat = runner.invoke(
        app, ["simulate", str(path), "--timeout", "3600", "--until", "1", "--initial", "theta=1.5707963267948966"]
    )
    line = DISC.splitlines().index("rolling D axis y radius r on ground") + 1
    assert flat.exit_code == 1 and f"disc.txt:{line}:1: error" in flat.stderr and "no value" in flat.stderr
    assert "Traceback" not in flat.stderr
