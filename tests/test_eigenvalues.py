"""Every eigenvalue of the linearized state matrix is on the page, once, and a mode's row holds the numbers
of one eigenvalue (issue 24, points 4 and 5).

The truth is numpy's eigenvalues of the state matrix A = [[0, I], [−M⁻¹K, −M⁻¹C]] built by hand here from
the matrices a textbook (or the paper) writes down, never vibcalc's own matrices.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import vibcalc

ROOT = Path(__file__).resolve().parents[1]
WHIPPLE = ROOT / "problems" / "whipple-linear.txt"

# Meijaard, Papadopoulos, Ruina & Schwab (2007), Proc. R. Soc. A 463, the benchmark bicycle
M_BIKE = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
C1_BIKE = np.array([[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
K0_BIKE = np.array([[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]])
K2_BIKE = np.array([[0.0, 76.59734589573222], [0.0, 2.65431523794604]])


def state_matrix(M, C, K) -> np.ndarray:
    n = M.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])


def assert_same_eigenvalues(got, expected, rel: float) -> None:
    """The two lists hold the same numbers, each once (a greedy match to the nearest)."""
    got, expected = list(np.asarray(got, dtype=complex)), list(np.asarray(expected, dtype=complex))
    assert len(got) == len(expected), (got, expected)
    for s in expected:
        k = int(np.argmin([abs(g - s) for g in got]))
        assert abs(got[k] - s) <= rel * abs(s) + 1e-14, (s, got)
        got.pop(k)


def mode_eigenvalues(document: dict) -> list[complex]:
    return [complex(s["re"], s["im"]) for mode in document["modes"] for s in mode["eigenvalues_per_s"]]


def run(*args: str) -> str:
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", *args], capture_output=True, text=True, cwd=ROOT, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


NON_PROPORTIONAL = """
coordinates: x1, x2
parameters: m = 1, k = 100, c = 1
mass m at x1
mass m at x2
spring k stretch x1
spring k stretch x2 - x1
damper c rate x1'
"""


def test_non_proportional_damping_rows_are_one_eigenvalue_each():
    M, K, C = np.eye(2), np.array([[200.0, -100.0], [-100.0, 100.0]]), np.diag([1.0, 0.0])
    truth = np.linalg.eigvals(state_matrix(M, C, K))
    result = vibcalc.parse(NON_PROPORTIONAL).freq()
    assert_same_eigenvalues(result.eigenvalues, truth, 1e-10)
    for mode in result.modes:
        (s, conjugate) = mode.eigenvalues
        assert conjugate == np.conj(s)
        assert mode.omega_rad_s == pytest.approx(abs(s), rel=1e-12)  # the row's ω is |s|, not the undamped ω
        assert mode.zeta == pytest.approx(-s.real / abs(s), rel=1e-12)
        assert mode.omega_d_rad_s == pytest.approx(abs(s.imag), rel=1e-12)
        # consistent, as a student checks it: ω_d = ω_n √(1 − ζ²)
        assert mode.omega_d_rad_s == pytest.approx(mode.omega_rad_s * np.sqrt(1 - mode.zeta**2), rel=1e-12)
    # the undamped system's frequencies, apart: det(K − ω²M) = 0
    undamped = np.sqrt(np.linalg.eigvalsh(K))
    np.testing.assert_allclose([md.omega_n_rad_s for md in result.modes], undamped, rtol=1e-12)
    assert abs(result.modes[0].omega_rad_s - undamped[0]) > 1e-4  # they are another problem's numbers


def test_non_proportional_damping_renderings_keep_the_undamped_apart():
    text = run("freq", "problems/damped-two-dof.txt", "--format", "markdown")
    modes, _, undamped = text.partition("Undamped natural frequencies")
    assert "6.18311" in modes and "6.18034" not in modes  # |s| in the row, the undamped ω apart
    assert "6.18034" in undamped and "16.1803" in undamped
    plain = run("freq", "problems/damped-two-dof.txt", "--format", "plain")
    header = next(line for line in plain.splitlines() if line.startswith("# mode kind"))
    assert "omega_n_rad_s" not in header and "eigenvalue_modulus_rad_s" not in header  # no column repeats ω


def test_overdamped_oscillator_shows_both_real_roots():
    m, k, c = 1.0, 100.0, 25.0
    disc = np.sqrt(c * c - 4 * m * k)
    roots = sorted([(-c + disc) / (2 * m), (-c - disc) / (2 * m)], key=abs)  # −5 and −20
    result = vibcalc.parse(
        f"coordinates: x\nparameters: m = {m}, k = {k}, c = {c}\nmass m at x\nspring k stretch x\ndamper c rate x'"
    ).freq()
    assert [md.kind for md in result.modes] == ["overdamped", "overdamped"]
    assert [md.eigenvalues[0].real for md in result.modes] == pytest.approx(roots, rel=1e-12)
    assert [md.time_constant_s for md in result.modes] == pytest.approx([-1 / s for s in roots], rel=1e-12)
    assert all(md.omega_rad_s is None for md in result.modes)  # no merged ω = √(s₁s₂): two modes
    # each root carries the one degree of freedom's ζ = c/(2√(km)) and ω_n = √(k/m)
    assert [md.zeta for md in result.modes] == pytest.approx([c / (2 * np.sqrt(k * m))] * 2, rel=1e-12)
    assert [md.omega_n_rad_s for md in result.modes] == pytest.approx([np.sqrt(k / m)] * 2, rel=1e-12)
    assert result.to_dict()["equilibrium"]["stability"] == "stable"


def test_growing_and_decaying_real_roots_are_both_shown():
    # m x'' + c x' − a x = 0 with m = 1, c = 1, a = 6: s² + s − 6 = 0, s = 2 and s = −3
    problem = vibcalc.parse(
        "coordinates: x\nparameters: m = 1, a = 6, c = 1\nmass m at x\npotential -a*x^2/2\ndamper c rate x'"
    )
    result = problem.freq()
    assert_same_eigenvalues(result.eigenvalues, np.roots([1.0, 1.0, -6.0]), 1e-12)
    kinds = {md.kind: md for md in result.modes}
    assert kinds["unstable"].growth_rate_per_s == pytest.approx(2.0, rel=1e-12)
    assert kinds["overdamped"].time_constant_s == pytest.approx(1 / 3, rel=1e-12)
    document = result.to_dict()
    assert_same_eigenvalues(mode_eigenvalues(document), [2.0, -3.0], 1e-12)
    assert document["equilibrium"]["stability"] == "unstable"


def test_free_direction_with_a_damper_keeps_its_real_root():
    # problems/damper-only-coupling.txt: s = 0, −2.083..., −0.958 ± 9.75i; the −2.083 was dropped
    M, K = np.eye(2), np.diag([100.0, 0.0])
    C = np.array([[2.0, -2.0], [-2.0, 2.0]])
    truth = np.linalg.eigvals(state_matrix(M, C, K))
    result = vibcalc.load(ROOT / "problems" / "damper-only-coupling.txt").freq()
    assert_same_eigenvalues(result.eigenvalues, truth, 1e-9)
    rigid = next(md for md in result.modes if md.kind == "rigid-body")
    np.testing.assert_allclose(rigid.shape, [0.0, 1.0], atol=1e-12)


@pytest.mark.parametrize("v", range(11))
def test_whipple_bicycle_every_eigenvalue(v):
    truth = np.linalg.eigvals(state_matrix(M_BIKE, v * C1_BIKE, 9.81 * K0_BIKE + v * v * K2_BIKE))
    document = json.loads(run("freq", "--json", str(WHIPPLE), "--set", f"v={v}"))
    assert_same_eigenvalues(mode_eigenvalues(document), truth, 1e-8)


def test_whipple_bicycle_table_2_at_5_m_s():
    """The paper's Table 2 at v = 5 m/s: weave, capsize and castering."""
    result = vibcalc.load(WHIPPLE).freq(set={"v": 5})
    paper = [
        complex(-0.77534188219585, 4.46486771378823),
        complex(-0.77534188219585, -4.46486771378823),
        -0.32286642900409,
        -14.07838969279820,
    ]
    assert_same_eigenvalues(result.eigenvalues, paper, 1e-10)


@pytest.mark.parametrize("fmt", ["plain", "markdown", "latex", "table"])
def test_whipple_capsize_and_castering_in_every_format(fmt):
    """At v = 6 the capsize root −0.00407 and the castering root −16.085 were nowhere."""
    if fmt == "table":  # a wide terminal, so that no number wraps (a narrow one folds it, whole)
        from vibcalc.render import RenderOptions, render

        text = render(vibcalc.load(WHIPPLE).freq(set={"v": 6}).answer, "table", RenderOptions(width=200))
    else:
        text = run("freq", str(WHIPPLE), "--set", "v=6", "--format", fmt)
    text = text.replace("−", "-")
    assert "-0.0040669" in text and "-16.085" in text
    assert "6.0717" in text and "0.2514" in text and "5.87673" in text  # weave: |s|, ζ and ω_d of one pair
    assert "245.887" in text  # capsize's time constant τ = −1/s


def test_whipple_quiet_lists_every_mode():
    lines = run("freq", str(WHIPPLE), "--set", "v=6", "-q").split()
    values = sorted(float(x) for x in lines)
    assert values[0] == pytest.approx(-16.0853712, rel=1e-7)
    assert values[1] == pytest.approx(-0.00406690077, rel=1e-7)
    assert values[2] == pytest.approx(abs(complex(-1.52644487, 5.87673061)), rel=1e-7)


def test_the_working_lists_every_eigenvalue():
    document = json.loads(run("derive", "--json", "--show-steps", str(WHIPPLE), "--set", "v=6"))
    step = next(st for st in document["steps"] if st["title"] == "Eigenvalues of the state matrix")
    # the weave's pair s, s̄ on one line (s₃,₄ = a ± bi, read back as the set of both), each real root on its own
    counted = [len(sp.sympify(f["expr"])) if f.get("label", "").count(",") else 1 for f in step["formula"]]
    assert sum(counted) == 4 and len(step["formula"]) == 3


def test_verify_simulates_each_real_root():
    """Each real root, started on its eigenvector, decays as e^(s·t) in a simulation of the full equations
    (s from the quadratic formula: −5 and −20)."""
    result = vibcalc.parse(
        "coordinates: x\nparameters: m = 1, k = 100, c = 25\nmass m at x\nspring k stretch x\ndamper c rate x'"
    ).verify()
    checks = result.to_dict()["verification"]["modes"]
    assert [c["quantity"] for c in checks] == ["decay rate", "decay rate"]
    assert [c["predicted"] for c in checks] == pytest.approx([-5.0, -20.0], rel=1e-12)
    assert [c["simulated"] for c in checks] == pytest.approx([-5.0, -20.0], rel=1e-6)
    assert result.passed
