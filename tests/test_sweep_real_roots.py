"""A sweep never pairs two real eigenvalues of different modes into an ω and a ζ (issue 24, point 4).

The truth is numpy's eigenvalues of the state matrix built in the test from the benchmark bicycle's
M, C1, K0, K2 (Meijaard et al. 2007, problems/whipple-linear.txt): every ω a sweep prints at a point is
the modulus of a complex eigenvalue there, and ζ with it; where two real roots are left, no ω.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from test_gyroscopic_closed_forms import DISC  # the upright thin disc, its parameters symbols
from typer.testing import CliRunner

from vibcalc.cli import app

M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
C1 = np.array([[0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
K0 = np.array([[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]])
K2 = np.array([[0, 76.59734589573222], [0, 2.65431523794604]])


def _eigenvalues(v: float) -> np.ndarray:
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -np.linalg.solve(M, 9.81 * K0 + v**2 * K2)
    A[2:, 2:] = -np.linalg.solve(M, v * C1)
    return np.linalg.eigvals(A)


@pytest.fixture(scope="module")
def swept():
    result = CliRunner().invoke(app, ["sweep", str(PROBLEMS_DIR / "whipple-linear.txt"), "v=0:10:0.5", "--json"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


def test_every_printed_frequency_is_a_complex_eigenvalue_of_that_speed(swept):
    sweep = swept["sweep"]["points"]
    speeds = sweep["parameters"]["v"]
    checked = 0
    for k, v in enumerate(speeds):
        s = _eigenvalues(v)
        pairs = s[np.abs(s.imag) > 1e-9 * np.max(np.abs(s))]
        for mode, omega in enumerate(sweep["omega_rad_s"][k]):
            if omega is None:
                continue
            checked += 1
            assert np.min(np.abs(np.abs(pairs) - omega)) <= 1e-8 * omega, (v, omega, s)
            zeta = sweep["zeta"][k][mode]
            assert zeta == pytest.approx(-pairs[np.argmin(np.abs(np.abs(pairs) - omega))].real / omega, abs=1e-8)
    assert checked >= len(speeds) // 2  # the weave is a complex pair at most speeds


def test_two_real_roots_of_a_two_dof_system_leave_a_mode_without_frequency(swept):
    sweep = swept["sweep"]["points"]
    at_six = sweep["parameters"]["v"].index(6.0)
    s = _eigenvalues(6.0)
    assert np.sum(np.abs(s.imag) < 1e-9) == 2  # capsize and castering: real
    assert sum(w is None for w in sweep["omega_rad_s"][at_six]) == 1
    # and the stability is still the largest real part's: stable at 6 m/s (capsize -0.00407)
    assert max(s.real) < 0


OVERDAMPED = "coordinates: x\nparameters: m = 1, c = 3, k = 4\nmass m at x\nspring k stretch x\ndamper c rate x'\n"


def test_an_overdamped_oscillator_is_swept_as_its_two_real_roots():
    """One degree of freedom, m = 1, k = 4 (ω = 2), c from 3 to 6: below c = 4 an oscillation with ω and
    ζ = c/(2√(km)); above, no ω and no ζ but s = −ζω ± ω√(ζ² − 1), as freq lists them."""
    result = CliRunner().invoke(app, ["sweep", "-", "c=3:6:0.5", "--json"], input=OVERDAMPED)
    assert result.exit_code == 0, result.stderr
    points = json.loads(result.stdout)["sweep"]["points"]
    omega_n = 2.0
    for c, (w,), (z,), (roots,) in zip(
        points["parameters"]["c"], points["omega_rad_s"], points["zeta"], points["real_roots_per_s"]
    ):
        zeta = c / (2 * np.sqrt(4.0))
        if zeta < 1:
            assert w == pytest.approx(omega_n, rel=1e-12) and z == pytest.approx(zeta, rel=1e-12)
            assert roots is None
        elif zeta > 1:
            assert w is None and z is None
            root = omega_n * np.sqrt(zeta**2 - 1)
            assert roots == pytest.approx([-zeta * omega_n + root, -zeta * omega_n - root], rel=1e-12)


def test_the_table_shows_the_real_roots_not_an_omega():
    result = CliRunner().invoke(app, ["sweep", "-", "c=4.5:5:0.5", "--format", "plain"], input=OVERDAMPED)
    header = next(line for line in result.stdout.splitlines() if line.startswith("# c "))
    row = next(line for line in result.stdout.splitlines() if line.startswith("5 "))
    fields = dict(zip(header[2:].split(), row.split()))
    assert fields["omega1"] == "-" and fields["zeta1"] == "-"  # ζ = 1.25: no oscillation
    assert float(fields["s_a1"]) == pytest.approx(-1.0, rel=1e-12)  # −ζω ± ω√(ζ² − 1) = −2.5 ± 1.5
    assert float(fields["s_b1"]) == pytest.approx(-4.0, rel=1e-12)


COIN = DISC.replace("parameters: m, r, g, Omega", "parameters: m = 0.01, r = 0.012, g = 9.81, Omega = 20")
assert COIN != DISC  # the newcomer's coin: r = 12 mm


@pytest.mark.parametrize(
    ("text", "axis", "g_over_r"),
    [
        (COIN, "Omega=16.4:16.6:0.02", 9.81 / 0.012),  # a newcomer's coin: 2.43e-21, 1.05e-15 printed as roots
        ((PROBLEMS_DIR / "rolling-disc.txt").read_text(), "Omega=0.5:0.7:0.02", 1.0),
    ],
)
def test_a_rolling_discs_free_directions_are_swept_as_zero(text, axis, g_over_r, tmp_path):
    """The upright thin disc (Neimark & Fufaev ch. III): the heading, the spin angle and the spin rate are free,
    four eigenvalues exactly 0; the lean's two are s² = (4/5)(g/r) − (12/5)Ω². Every real root the sweep prints
    is one of these (0 printed as 0, as freq prints the rigid-body modes), and its ω the lean's when s² < 0."""
    path = tmp_path / "disc.txt"
    path.write_text(text)
    result = CliRunner().invoke(app, ["sweep", str(path), axis, "--json"])
    assert result.exit_code == 0, result.stderr
    points = json.loads(result.stdout)["sweep"]["points"]
    for omega, roots, rows in zip(
        points["parameters"]["Omega"], points["real_roots_per_s"], points["omega_rad_s"], strict=True
    ):
        lean = 0.8 * g_over_r - 2.4 * omega**2
        expected = sorted([0.0] * 4 + ([np.sqrt(lean), -np.sqrt(lean)] if lean > 0 else []))
        real = sorted(s for pair in roots if pair is not None for s in pair)
        assert len(real) == len(expected), (omega, roots)
        for s, truth in zip(real, expected, strict=True):
            if truth == 0.0:
                assert s == 0.0, (omega, roots)  # exactly: a free direction, not round-off printed as a rate
            else:
                assert abs(s - truth) <= 1e-8 * abs(truth), (omega, s, truth)
        frequencies = [w for w in rows if w is not None]
        assert len(frequencies) == (0 if lean > 0 else 1), (omega, rows)
        if lean < 0:
            assert abs(frequencies[0] - np.sqrt(-lean)) <= 1e-8 * np.sqrt(-lean), (omega, frequencies)
