"""The numeric equations of motion of masses (analysis/point_masses.py): M(q) = Σ m JᵀJ and f(q, q̇) at each
state, against an N-link pendulum's equations derived by hand here (unequal masses and links, a damper and a
velocity-dependent force); the rule that chooses the route; and verify on that route still failing a wrong
prediction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load

MASSES = (1.0, 0.7, 1.3, 0.5, 0.9)
LENGTHS = (1.0, 0.8, 1.2, 0.6, 0.9)
G, C, F = 9.81, 0.3, 0.2


def _pendulum() -> str:
    n = len(MASSES)
    values = ", ".join(
        [f"m{i} = {m}" for i, m in enumerate(MASSES, 1)] + [f"l{i} = {x}" for i, x in enumerate(LENGTHS, 1)]
    )
    lines = [
        "coordinates: " + ", ".join(f"theta{i}" for i in range(1, n + 1)),
        f"parameters: {values}, g = {G}, c = {C}, F = {F}",
    ]
    previous = "O"
    for i in range(1, n + 1):
        lines.append(f"point P{i} = {previous} + (l{i}*sin(theta{i}), -l{i}*cos(theta{i}))")
        lines.append(f"mass m{i} at P{i}")
        previous = f"P{i}"
    lines += ["gravity g", "damper c rate theta2' - theta1'", "force -F*theta3'*cos(theta1) on theta3"]
    return "\n".join(lines) + "\n"


def _by_hand(theta, omega):
    """M(θ) and f(θ, θ̇) of the pendulum above: the i-th mass at Σ_{k≤i} l_k (sin θ_k, −cos θ_k), so
    M_jk = (Σ_{i≥max(j,k)} m_i) l_j l_k cos(θ_j − θ_k) and
    f_j = −Σ_k (Σ_{i≥max(j,k)} m_i) l_j l_k sin(θ_j − θ_k) θ̇_k² − (Σ_{i≥j} m_i) g l_j sin θ_j − ∂D/∂θ̇_j + Q_j."""
    n = len(MASSES)
    below = [sum(MASSES[max(j, k) :]) for j in range(n) for k in range(n)]
    M, f = np.zeros((n, n)), np.zeros(n)
    for j in range(n):
        for k in range(n):
            mass = below[j * n + k]
            M[j, k] = mass * LENGTHS[j] * LENGTHS[k] * math.cos(theta[j] - theta[k])
            f[j] -= mass * LENGTHS[j] * LENGTHS[k] * math.sin(theta[j] - theta[k]) * omega[k] ** 2
        f[j] -= sum(MASSES[j:]) * G * LENGTHS[j] * math.sin(theta[j])
    relative = omega[1] - omega[0]  # D = c/2 (θ̇₂ − θ̇₁)²
    f[0] += C * relative
    f[1] -= C * relative
    f[2] += -F * omega[2] * math.cos(theta[0])
    return M, f


def _forms(text: str):
    from vibcalc.answers import analysed

    _, analysis = analysed(load(text, "pendulum"))
    return analysis


def test_the_numeric_equations_are_the_pendulums_derived_by_hand():
    from vibcalc.analysis.point_masses import point_masses

    masses = point_masses(_forms(_pendulum()).forms)
    assert masses is not None
    n = len(MASSES)
    states = np.random.default_rng(26).uniform(-2.5, 2.5, size=(9, 2 * n))
    M, f = masses.mass_matrices(states)
    rates = masses.rates(0.0, states)
    for state, M_i, f_i, rate in zip(states, M, f, rates):
        M_hand, f_hand = _by_hand(state[:n], state[n:])
        assert M_i == pytest.approx(M_hand, rel=1e-12, abs=1e-12)
        assert f_i == pytest.approx(f_hand, rel=1e-12, abs=1e-12)
        assert rate == pytest.approx([*state[n:], *np.linalg.solve(M_hand, f_hand)], rel=1e-10, abs=1e-10)
    one = masses.rates(0.0, states[4:5])[0]
    assert one == pytest.approx(rates[4], rel=1e-14, abs=1e-14)


def test_the_route_is_chosen_by_the_system():
    """Small systems (the double pendulum), a constant M (a chain) and anything that moves with t keep the
    symbolic route; a big pendulum takes the numeric one."""
    from vibcalc.analysis.point_masses import point_masses

    for name, expected in (("double-pendulum", False), ("n-link-pendulum", True), ("three-mass-chain", False)):
        analysis = _forms(PROBLEMS_DIR / f"{name}.txt")
        assert (point_masses(analysis.forms) is not None) is expected, name
    forced = _pendulum().replace("on theta3", "on theta3\nforce F*cos(3*t) on theta1")
    assert point_masses(_forms(forced).forms) is None


def test_verify_on_the_numeric_route_passes_and_fails_a_wrong_prediction(monkeypatch):
    from dataclasses import replace

    from vibcalc import answers
    from vibcalc.analysis import point_masses as route
    from vibcalc.analysis.modal import modes as modal

    taken = []
    original_route = route.point_masses

    def spy(forms):
        taken.append(original_route(forms))
        return taken[-1]

    monkeypatch.setattr(route, "point_masses", spy)
    report = answers.verification(load(PROBLEMS_DIR / "n-link-pendulum.txt"))
    assert taken and taken[-1] is not None, "the numeric route was not taken"
    assert report.passed and all(c.passed for c in report.checks)
    # the bundled file's Laguerre zeros: ω² = λ g/l
    truth = [math.sqrt(x * 9.81) for x in (0.322548, 1.745761, 4.536620, 9.395071)]
    assert [c.simulated for c in report.checks] == pytest.approx(truth, rel=1e-5)

    original = modal.numeric_modes

    def off(*args):
        return [replace(mode, omega=mode.omega * 1.01) if i == 2 else mode for i, mode in enumerate(original(*args))]

    monkeypatch.setattr(modal, "numeric_modes", off)
    wrong = answers.verification(load(PROBLEMS_DIR / "n-link-pendulum.txt"))
    assert taken[-1] is not None
    assert wrong.passed is False
    assert [c.passed for c in wrong.checks] == [True, True, False, True]
