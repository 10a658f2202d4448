"""An overdamped mode keeps its ω_n and ζ > 1: for one degree of freedom, and for classical damping (C M⁻¹K =
K M⁻¹C) in several, the two real roots s = −ζω_n ± ω_n√(ζ² − 1) of one undamped mode are reported with the
ω_n and ζ they come from. Checked against the textbook's ω_n = √(k/m), ζ = c/(2√(km)), and against ζᵢ =
φᵢᵀCφᵢ/(2ωᵢ) from scipy's eigh on hand-built matrices; non-classical damping gets no ζ (the real roots belong to
no one undamped mode)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from conftest import load
from scipy.linalg import eigh

ONE_DOF = "coordinates: x\nparameters: m = 1, k = 4, c = 10\nmass m at (x, 0)\nspring k stretch x\ndamper c rate x'\n"


def test_one_dof_overdamped_has_the_textbook_omega_n_and_zeta():
    from vibcalc.answers import frequencies

    result = frequencies(load(ONE_DOF))
    roots = sorted(np.roots([1.0, 10.0, 4.0]).real)  # m s² + c s + k = 0
    modes = result.modes
    assert [md.kind for md in modes] == ["overdamped", "overdamped"]
    assert sorted(md.eigenvalues[0].real for md in modes) == pytest.approx(roots, rel=1e-12)
    for md in modes:
        assert md.omega_n == pytest.approx(math.sqrt(4 / 1), rel=1e-12)
        assert md.zeta == pytest.approx(10 / (2 * math.sqrt(4 * 1)), rel=1e-12)  # 2.5
        c, k, m = sp.symbols("c k m", positive=True)
        named = {x: {"c": 10, "k": 4, "m": 1}[x.name] for x in md.zeta_closed_form.free_symbols}
        assert float(md.zeta_closed_form.xreplace(named)) == pytest.approx(2.5, rel=1e-12)
        assert md.omega is None  # no oscillation: no frequency of its own


def test_one_dof_overdamped_working_shows_zeta_and_omega_n():
    from vibcalc.answers import derivation

    steps = {step.title: step for step in derivation(load(ONE_DOF), show_steps=True).steps}
    closed = steps["Damping ratio in closed form"]
    values = {"c": 10, "k": 4, "m": 1}
    shown = {f.lhs.name: f.rhs for f in closed.formula}
    assert float(shown["omega_n"].xreplace({x: values[x.name] for x in shown["omega_n"].free_symbols})) == 2.0
    assert float(shown["zeta"].xreplace({x: values[x.name] for x in shown["zeta"].free_symbols})) == 2.5
    ratio = steps["Damping ratio of the real roots"]
    numbers = [float(f.expr) for f in ratio.formula]
    assert numbers == pytest.approx([2.0, 2.5], rel=1e-9)


def test_one_dof_overdamped_json_and_notes():
    import json

    from vibcalc.answers import frequencies
    from vibcalc.render import RenderOptions, render

    result = frequencies(load(ONE_DOF))
    data = json.loads(render(result, "json", RenderOptions(unit="rad/s", quiet=False, color=False, width=100)))
    for mode in data["modes"]:
        assert mode["zeta"] == pytest.approx(2.5, rel=1e-12)
        assert mode["omega_n_rad_s"] == pytest.approx(2.0, rel=1e-12)
    text = render(result, "plain", RenderOptions(unit="rad/s", quiet=False, color=False, width=100))
    # the note's numbers to the digits the roots' bounds support, trailing zeros kept (as the table's ζ)
    assert "ω_n = 2.000000000 rad/s, ζ = 2.500000000 > 1" in text


def _chain(c_matrix):
    """m = 1, 2 on springs wall–k–m1–k–m2 with k = 100, 50 and the damping matrix given, as a file."""
    (c11, c12), (_, c22) = c_matrix
    lines = [
        "coordinates: x1, x2",
        "mass 1 at (x1, 0)",
        "mass 2 at (x2, 0)",
        "spring 100 stretch x1",
        "spring 50 stretch x2 - x1",
    ]
    # D = ½ q̇ᵀ C q̇ as dampers: c on x1, c on x2, c on x2 − x1 (C = [[a + b, −b], [−b, d + b]])
    b = -c12
    a, d = c11 - b, c22 - b
    for coefficient, rate in ((a, "x1'"), (d, "x2'"), (b, "x2' - x1'")):
        if coefficient:
            lines.append(f"damper {coefficient!r} rate {rate}")
    return "\n".join(lines) + "\n"


def _classical_zetas(M, K, C):
    w2, phi = eigh(K, M)  # mass-normalised φ
    return np.sqrt(w2), np.array([phi[:, i] @ C @ phi[:, i] / (2 * math.sqrt(w2[i])) for i in range(len(w2))])


def test_proportional_damping_with_an_overdamped_mode_gets_each_modes_zeta():
    from vibcalc.answers import frequencies

    M = np.diag([1.0, 2.0])
    K = np.array([[150.0, -50.0], [-50.0, 50.0]])
    C = 0.2 * K  # β = 0.2: ζᵢ = βωᵢ/2 = 0.396, 1.262: the upper mode overdamped, the lower one not
    omega, zeta = _classical_zetas(M, K, C)
    assert zeta[0] < 1 < zeta[1]
    result = frequencies(load(_chain(C.tolist())))
    over = [md for md in result.modes if md.kind == "overdamped"]
    assert len(over) == 2
    expected = sorted(omega[1] * (-zeta[1] + s * math.sqrt(zeta[1] ** 2 - 1)) for s in (1, -1))
    assert sorted(md.eigenvalues[0].real for md in over) == pytest.approx(expected, rel=1e-9)
    for md in over:
        assert md.omega_n == pytest.approx(omega[1], rel=1e-9)
        assert md.zeta == pytest.approx(zeta[1], rel=1e-9)
    [pair] = [md for md in result.modes if md.kind == "oscillatory"]
    assert pair.zeta == pytest.approx(zeta[0], rel=1e-9)


def test_non_classical_damping_names_no_zeta_for_real_roots():
    from vibcalc.answers import frequencies

    M = np.diag([1.0, 2.0])
    K = np.array([[150.0, -50.0], [-50.0, 50.0]])
    C = np.array([[300.0, 0.0], [0.0, 0.0]])  # one heavy damper on mass 1: C M⁻¹K ≠ K M⁻¹C
    assert not np.allclose(C @ np.linalg.solve(M, K), K @ np.linalg.solve(M, C))
    result = frequencies(load(_chain(C.tolist())))
    over = [md for md in result.modes if md.kind == "overdamped"]
    assert over, [md.kind for md in result.modes]
    assert all(md.zeta is None and md.omega_n is None for md in over)


def test_a_real_pair_of_a_gyroscopic_system_is_a_divergence_pair_not_overdamped():
    """M = I, G = [[0, 1], [−1, 0]], K = diag(−4, 1): det(s²I + sG + K) = s⁴ − 2s² − 4, so s² = 1 ± √5 (numpy's
    roots): a real pair ±1.7989 and an oscillation. Nothing dissipates (G is skew): the decaying root is the
    partner of the growing one, never "overdamped"; with a damper added it is overdamped again."""
    from vibcalc.analysis.modal.modes import modal_analysis

    M, G, K = np.eye(2), np.array([[0.0, 1.0], [-1.0, 0.0]]), np.diag([-4.0, 1.0])
    s2 = np.roots([1.0, -2.0, -4.0])
    a = math.sqrt(max(s2.real))
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-K, -G]])  # the state matrix, built by hand
    assert sorted(np.linalg.eigvals(A).real)[-1] == pytest.approx(a, rel=1e-12)
    modes = modal_analysis(M, K, G)
    by_kind = {md.kind: md for md in modes}
    assert sorted(by_kind) == ["divergence-decaying", "oscillatory", "unstable"]
    assert by_kind["unstable"].growth_rate == pytest.approx(a, rel=1e-12)
    assert by_kind["divergence-decaying"].eigenvalues[0].real == pytest.approx(-a, rel=1e-12)
    assert by_kind["divergence-decaying"].zeta is None
    damped = modal_analysis(M, K, G + np.diag([0.1, 0.0]))  # a damper: the decaying root is damped now
    assert "divergence-decaying" not in {md.kind for md in damped}
    assert "overdamped" in {md.kind for md in damped}


def test_a_damped_system_with_mirrored_real_roots_stays_overdamped():
    """Two separate coordinates, ẍ + 2ẋ − 3x = 0 (s = 1, −3) and ÿ − 2ẏ − 3y = 0 (s = 3, −1):
    the roots ±1 and ±3 mirror each other, but x and y are damped (one positively, one negatively), so the
    decaying roots are not a lossless system's partners: they stay "overdamped"."""
    from vibcalc.analysis.modal.modes import modal_analysis

    modes = modal_analysis(np.eye(2), np.diag([-3.0, -3.0]), np.diag([2.0, -2.0]))
    decaying = sorted(md.eigenvalues[0].real for md in modes if md.kind == "overdamped")
    assert decaying == pytest.approx(sorted(r for r in [*np.roots([1, 2, -3]), *np.roots([1, -2, -3])] if r < 0))
    assert "divergence-decaying" not in {md.kind for md in modes}


def test_period_is_the_period_of_the_motion_two_pi_over_omega_d():
    """A damped oscillator m ẍ + c ẋ + k x = 0 oscillates at ω_d = ω_n√(1 − ζ²) (ω_n = √(k/m), ζ = c/(2√(km))):
    period_s is 2π/ω_d (it was 2π/|s| = 2π/ω_n); an undamped mode keeps 2π/ω, an overdamped one has none."""
    import json

    from vibcalc.answers import frequencies
    from vibcalc.render import RenderOptions, render

    m, k, c = 2.0, 50.0, 4.0
    text = (
        f"coordinates: x\nparameters: m = {m}, k = {k}, c = {c}\nmass m at (x, 0)\nspring k stretch x\n"
        "damper c rate x'\n"
    )
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - zeta**2)
    result = frequencies(load(text))
    (mode,) = result.modes
    assert mode.period == pytest.approx(2 * math.pi / wd, rel=1e-12)
    assert abs(mode.period - 2 * math.pi / wn) > 1e-3  # the two differ at ζ = 0.2
    doc = json.loads(render(result, "json", RenderOptions()))
    assert doc["modes"][0]["period_s"] == pytest.approx(2 * math.pi / wd, rel=1e-12)
    table = render(result, "table", RenderOptions())
    assert f"{2 * math.pi / wd:.5f}" in table and f"{2 * math.pi / wn:.5f}" not in table
    undamped = frequencies(load(text.replace("damper c rate x'\n", ""))).modes[0]
    assert undamped.period == pytest.approx(2 * math.pi / wn, rel=1e-12)
    assert all(md.period is None for md in frequencies(load(ONE_DOF)).modes)


def test_a_rolling_systems_decaying_weave_is_no_flutter_pair():
    """The Whipple bicycle at 5 m/s (problems/whipple-bicycle.txt): no damper, but its weave decays with nothing
    growing beside it, s = −0.77534188 ± 4.46486771i (Meijaard et al. 2007, Table 2): a rolling system's lossless
    velocity terms promise no mirror of the roots, so the weave is oscillatory with ζ = −Re s/|s|, not the decaying
    member of a flutter pair (which said the system is unstable)."""
    import json

    from typer.testing import CliRunner

    from vibcalc.cli import app

    bicycle = Path(__file__).resolve().parent.parent / "problems" / "whipple-bicycle.txt"
    out = CliRunner().invoke(app, ["freq", str(bicycle), "--set", "v=5", "--json"])
    assert out.exit_code == 0, out.output
    weave = next(md for md in json.loads(out.stdout)["modes"] if md.get("omega_d_rad_s"))
    s = complex(-0.77534188219585, 4.46486771378823)
    assert weave["kind"] == "oscillatory"
    assert abs(weave["zeta"] - (-s.real / abs(s))) < 1e-6 and abs(weave["omega_d_rad_s"] - s.imag) < 1e-6
