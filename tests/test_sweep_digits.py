"""A lumped sweep prints only the digits its eigenvalue bounds support, and calls a mode's kind by freq's rule.

The truths are independent of vibcalc: the upright thin disc's closed form s² = (4/5)(g/r) − (12/5)Ω²
(Neimark & Fufaev, Dynamics of Nonholonomic Systems, ch. III), the eigenvalues of a damped 2-DOF state
matrix built here by hand and solved by mpmath at 30 digits, a critically damped oscillator's double root
s = −√(k/m) (c = 2√(km)), and freq --set at the same point.
"""

from __future__ import annotations

import json
import math

import mpmath
import pytest
from test_sweep_real_roots import COIN
from typer.testing import CliRunner

from vibcalc.cli import app

TWO = """\
coordinates: x1, x2
parameters: m1 = 1, m2 = 2, k1 = 100, k2 = 50, c1 = 0.4, c2 = 30
mass m1 at x1
mass m2 at x2
spring k1 stretch x1
spring k2 stretch x2 - x1
damper c1 rate x1'
damper c2 rate x2' - x1'
"""

CRITICAL = """\
coordinates: x
parameters: m = 1, k = 100, c = 20
mass m at x
spring k stretch x
damper c rate x'
"""


def _run(tmp_path, text: str, *args: str) -> tuple[dict, str]:
    path = tmp_path / "p.txt"
    path.write_text(text)
    runner = CliRunner()
    js = runner.invoke(app, ["sweep", str(path), *args, "--json"])
    assert js.exit_code == 0, js.stderr
    plain = runner.invoke(app, ["sweep", str(path), *args])
    assert plain.exit_code == 0, plain.stderr
    return json.loads(js.stdout)["sweep"], plain.stdout


def _rows(text: str) -> list[list[str]]:
    """The sweep table's rows (after its '# <column names>' line), as the printed words."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("# ") and " stable" in line)
    header = lines[start][2:].split()
    out = []
    for line in lines[start + 1 :]:
        if line.startswith("#"):
            break
        out.append(dict(zip(header, line.split(), strict=True)))
    return out


def _digits_right(printed: str, truth: float) -> None:
    """Every digit printed is the truth's: it lies within half a unit of the last printed digit."""
    mantissa = printed.split("e")[0].lstrip("-")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = int(printed.split("e")[1]) if "e" in printed else 0
    unit = 10.0 ** (exponent - decimals)
    assert abs(float(printed) - truth) <= 0.5 * unit * (1 + 1e-9), (printed, truth)


def _state_eigenvalues_30(M, C, K) -> list:
    """The state matrix [[0, I], [−M⁻¹K, −M⁻¹C]]'s eigenvalues at 30 digits (mpmath)."""
    mpmath.mp.dps = 30
    Mi = mpmath.inverse(mpmath.matrix(M))
    n = len(M)
    A = mpmath.zeros(2 * n, 2 * n)
    MK, MC = Mi * mpmath.matrix(K), Mi * mpmath.matrix(C)
    for i in range(n):
        A[i, n + i] = 1
        for j in range(n):
            A[n + i, j], A[n + i, n + j] = -MK[i, j], -MC[i, j]
    return list(mpmath.eig(A, left=False, right=False))


def test_the_coins_lean_roots_carry_a_bound_that_holds_and_print_only_its_digits(tmp_path):
    """The newcomer's coin (g/r = 817.5): the lean's roots ±√((4/5)(g/r) − (12/5)Ω²) at every grid point lie
    within the bound the JSON gives, and every digit the table prints is the closed form's."""
    sweep, text = _run(tmp_path, COIN, "Omega=16.40:16.44:5n")
    points = sweep["points"]
    errors = points["eigenvalue_error_per_s"]
    rows = _rows(text)
    checked = 0
    for k, omega in enumerate(points["parameters"]["Omega"]):
        lean = mpmath.mpf(9.81) / mpmath.mpf(0.012) * mpmath.mpf("0.8") - mpmath.mpf("2.4") * mpmath.mpf(omega) ** 2
        for i, pair in enumerate(points["real_roots_per_s"][k]):
            if pair is None or pair == [0.0, 0.0]:
                continue
            truth = float(mpmath.sqrt(lean))
            assert errors[k][i] is not None and errors[k][i] < 1e-6 * truth, errors[k][i]
            for s, exact, name in zip(pair, (truth, -truth), ("s_a", "s_b"), strict=True):
                assert abs(s - exact) <= errors[k][i], (omega, s, exact, errors[k][i])
                _digits_right(rows[k][f"{name}{i + 1}"], exact)
            checked += 1
    assert checked == 5
    path = tmp_path / "coin.txt"
    path.write_text(COIN)
    quiet = CliRunner().invoke(app, ["freq", str(path), "--set", "Omega=16.42", "-q"])
    assert quiet.exit_code == 0, quiet.stderr
    lean = next(line for line in quiet.stdout.split() if line.startswith("+"))  # the growing root, s = +a
    assert rows[points["parameters"]["Omega"].index(16.42)]["s_a3"] == lean[1:]  # freq's digits, no more


def test_a_damped_two_dof_systems_numbers_hold_to_their_bounds_against_30_digit_eigenvalues(tmp_path):
    """Non-proportional damping (c2 = 30, a real pair at some stiffnesses): ω = |s|, ζ = −Re s/|s| and the
    real roots against mpmath's eigenvalues of the hand-built state matrix; ω within e, ζ within 2e/|s|, and
    the printed digits the 30-digit truth's."""
    sweep, text = _run(tmp_path, TWO, "k2=10:400:7n")
    points = sweep["points"]
    rows = _rows(text)
    for k, k2 in enumerate(points["parameters"]["k2"]):
        M, C, K = [[1, 0], [0, 2]], [[30.4, -30], [-30, 30]], [[100 + k2, -k2], [-k2, k2]]
        truth = _state_eigenvalues_30(M, C, K)
        for i, omega in enumerate(points["omega_rad_s"][k]):
            e = points["eigenvalue_error_per_s"][k][i]
            assert e is not None and math.isfinite(e)
            if omega is not None:
                pair = min((s for s in truth if mpmath.im(s) > 0), key=lambda s: abs(abs(s) - omega))
                assert abs(omega - float(abs(pair))) <= e, (k2, omega, pair, e)
                zeta = float(-mpmath.re(pair) / abs(pair))
                assert abs(points["zeta"][k][i] - zeta) <= 2 * e / omega
                _digits_right(rows[k][f"omega{i + 1}"], float(abs(pair)))
                _digits_right(rows[k][f"zeta{i + 1}"], zeta)
            else:
                for s, name in zip(points["real_roots_per_s"][k][i], ("s_a", "s_b"), strict=True):
                    exact = min(
                        (float(mpmath.re(r)) for r in truth if abs(mpmath.im(r)) < 1e-20), key=lambda r: abs(r - s)
                    )
                    assert abs(s - exact) <= e
                    _digits_right(rows[k][f"{name}{i + 1}"], exact)


def test_a_critically_damped_point_prints_only_the_double_roots_digits(tmp_path):
    """c = 2√(km) at k = 100: the double root s = −10 splits by ~√ε in floating point; the sweep's bound is
    freq's double-root bound (never the ~1e-15 of a simple root), it holds, and the printed digits are −10's."""
    sweep, text = _run(tmp_path, CRITICAL, "k=99:101:3n")
    points = sweep["points"]
    at = points["parameters"]["k"].index(100.0)
    e = points["eigenvalue_error_per_s"][at][0]
    roots = points["real_roots_per_s"][at][0]
    assert 1e-10 < e < 1e-3
    assert all(abs(s + 10.0) <= e for s in roots), (roots, e)
    row = _rows(text)[at]
    for name in ("s_a1", "s_b1"):
        _digits_right(row[name], -10.0)


def test_the_disc_below_its_threshold_is_never_called_overdamped_and_agrees_with_freq(tmp_path):
    """Nothing dissipates on the rolling disc: freq calls the lean's s = −a divergence-decaying, and the
    sweep's note says so too (never "overdamped"); both print the same roots within their bounds."""
    path = tmp_path / "coin.txt"
    path.write_text(COIN)
    runner = CliRunner()
    swept = runner.invoke(app, ["sweep", str(path), "Omega=10:16:4n"])
    assert swept.exit_code == 0, swept.stderr
    assert "overdamped" not in swept.stdout + swept.stderr
    assert "divergence pair" in swept.stderr
    js = json.loads(runner.invoke(app, ["sweep", str(path), "Omega=10:16:4n", "--json"]).stdout)["sweep"]["points"]
    freq = json.loads(runner.invoke(app, ["freq", str(path), "--set", "Omega=12", "--json"]).stdout)
    kinds = {md["kind"] for md in freq["modes"]}
    assert "divergence-decaying" in kinds and "overdamped" not in kinds
    k = js["parameters"]["Omega"].index(12.0)
    real = [md for md in freq["modes"] if md["kind"] in ("unstable", "divergence-decaying")]
    swept_roots = sorted(s for pair in js["real_roots_per_s"][k] if pair for s in pair if s != 0.0)
    freq_roots = sorted(md["eigenvalues_per_s"][0]["re"] for md in real)
    e = max(x for x in js["eigenvalue_error_per_s"][k] if x is not None and math.isfinite(x))
    assert len(swept_roots) == len(freq_roots) == 2
    for a, b in zip(swept_roots, freq_roots, strict=True):
        assert abs(a - b) <= 2 * e
    g_over_r = 9.81 / 0.012
    assert abs(freq_roots[1] - math.sqrt(0.8 * g_over_r - 2.4 * 144)) <= 1e-9 * freq_roots[1]


@pytest.mark.parametrize("problem", [COIN])
def test_a_lossless_sweep_says_nothing_dissipates_in_its_crossings(problem, tmp_path):
    """The coin regains stability at Ω² = g/(3r) (the closed form): a divergence, never a Hopf onset,
    since nothing dissipates (freq's rule)."""
    path = tmp_path / "coin.txt"
    path.write_text(problem)
    out = json.loads(CliRunner().invoke(app, ["sweep", str(path), "Omega=16:17:3n", "--json"]).stdout)
    crossings = out["sweep"]["crossings"]
    stable = [c for c in crossings if c["kind"] == "stable"]
    assert len(stable) == 1 and not stable[0]["hopf"]
    assert abs(stable[0]["value"] - math.sqrt(9.81 / 0.012 / 3)) <= 1e-8 * stable[0]["value"]


def test_a_flutter_pair_where_nothing_dissipates_has_no_zeta_as_in_freq():
    """Ziegler's follower-force pendulum (K ≠ Kᵀ, no damper) beyond P_cr = (7/2 − √2) k/l = 20.86: a flutter
    pair s = ±a ± ib. freq gives neither member a ζ (it would read as damping that is not there); the sweep's
    ζ is null there too, and its ω is |s| of the pair freq lists."""
    from conftest import PROBLEMS_DIR

    path = str(PROBLEMS_DIR / "ziegler-follower.txt")
    runner = CliRunner()
    swept = runner.invoke(app, ["sweep", path, "P0=25:26:2n", "--json"])
    assert swept.exit_code == 0, swept.stderr
    points = json.loads(swept.stdout)["sweep"]["points"]
    freq = json.loads(runner.invoke(app, ["freq", path, "--set", "P0=25", "--json"]).stdout)
    flutter = [md for md in freq["modes"] if md["kind"] in ("flutter", "flutter-decaying")]
    assert flutter and all(md["zeta"] is None for md in flutter)
    k = points["parameters"]["P0"].index(25.0)
    growing = [i for i, g in enumerate(points["growth_rate_per_s"][k]) if g is not None and g > 0]
    assert growing
    for i in growing:
        assert points["zeta"][k][i] is None
        assert (
            abs(points["omega_rad_s"][k][i] - flutter[0]["eigenvalue_modulus_rad_s"])
            <= 1e-9 * points["omega_rad_s"][k][i]
        )
