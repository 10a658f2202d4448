"""Issue 8: every reproducer against an answer computed independently of vibcalc.

The expected numbers come from tests/reference/systems.py (hand-built
matrices, sympy.physics.mechanics LagrangesMethod with forces and
``linearize``, textbook closed forms, a scipy Floquet integration), never from
vibcalc itself. vibcalc is run through its CLI with --json, so the tests do not
depend on its internals. Tests that fail today are strict xfails naming the
item of issue 8: the fixer removes the mark when the item is fixed.

Problem files live in problems/ (already right today) or in
tests/reference/problems/ (wrong today, or using syntax the issue proposes).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from reference import systems as ref

ROOT = Path(__file__).resolve().parents[1]
REF_PROBLEMS = Path(__file__).resolve().parent / "reference" / "problems"
LIBRARY = ROOT / "problems"


def problem(name: str) -> Path:
    """A problem file by name: the library first, then the reference problems."""
    for folder in (LIBRARY, REF_PROBLEMS):
        path = folder / f"{name}.txt"
        if path.exists():
            return path
    raise FileNotFoundError(name)


def run(command: str, name_or_path, *extra: str):
    """Run vibcalc in-process; return (exit code, parsed JSON or None, stdout, stderr)."""
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = name_or_path if isinstance(name_or_path, Path) else problem(name_or_path)
    result = CliRunner().invoke(app, [command, str(path), *extra])
    doc = None
    if "--json" in extra and result.exit_code == 0:
        doc = json.loads(result.stdout.strip().splitlines()[0])
    return result.exit_code, doc, result.stdout, result.stderr


def freq(name_or_path, *extra: str) -> dict:
    code, doc, _, err = run("freq", name_or_path, "--json", *extra)
    assert code == 0, err
    return doc


def line_of(name: str, start: str) -> int:
    """The 1-based line of a problem file that starts with `start`."""
    lines = problem(name).read_text(encoding="utf-8").splitlines()
    return next(i for i, text in enumerate(lines, 1) if text.startswith(start))


def numbers_in(node) -> list[float]:
    """Every number anywhere in a JSON document (to find a value whatever its field name)."""
    if isinstance(node, bool):
        return []
    if isinstance(node, (int, float)):
        return [float(node)]
    if isinstance(node, dict):
        return [x for v in node.values() for x in numbers_in(v)]
    if isinstance(node, list):
        return [x for v in node for x in numbers_in(v)]
    return []


def has_number(node, target: float, rel: float = 1e-5) -> bool:
    return any(math.isclose(x, target, rel_tol=rel, abs_tol=1e-12) for x in numbers_in(node))


def omegas(doc) -> list[float]:
    return sorted(md["omega_rad_s"] for md in doc["modes"])


def reported_eigenvalues(doc) -> list[complex]:
    """The upper-half-plane eigenvalue of each oscillating mode, from zeta and omega_d.

    zeta = -Re s/|s| and omega_d = Im s define s whatever the convention for
    "omega" (|s| or the undamped omega_n), so this stays valid after item 8.
    """
    out = []
    for md in doc["modes"]:
        wd = md.get("omega_d_rad_s")
        if md.get("kind") in ("flutter", "flutter-decaying") and md.get("zeta") is None:
            # an undamped flutter pair has no ζ (it would read as damping): its eigenvalue s as reported
            out.append(next(complex(e["re"], e["im"]) for e in md["eigenvalues_per_s"] if e["im"] > 0))
            continue
        zeta = md.get("zeta") or 0.0
        if wd is None:
            if md.get("kind") != "oscillatory" or md.get("zeta") not in (None, 0):
                continue
            wd = md["omega_rad_s"]
        out.append(complex(-zeta * wd / math.sqrt(1 - zeta * zeta), wd))
    return sorted(out, key=abs)


def upper(s) -> list[complex]:
    return sorted((complex(x) for x in s if x.imag > 1e-9 * max(1.0, abs(x))), key=abs)


def assert_eigenvalues(doc, s, rel=1e-6):
    got, want = reported_eigenvalues(doc), upper(s)
    assert len(got) == len(want), f"modes {got} vs state space {want}"
    # match each eigenvalue with its nearest (equal moduli, as at flutter, leave the order to round-off)
    for b in want:
        a = min(got, key=lambda x: abs(x - b))
        got.remove(a)
        assert abs(a - b) <= rel * abs(b), f"vibcalc s = {a}, state space s = {b}"


def equilibrium_value(doc, name) -> float:
    return doc["equilibrium"]["values"][name]["value"]


def xfail(item: str, why: str):
    return pytest.mark.xfail(strict=True, reason=f"issue 8 item {item}: {why}")


# --------------------------------------------------------------------------
# the reference module reproduces the numbers stated in the issue
# --------------------------------------------------------------------------


def test_reference_numbers_match_the_issue():
    assert ref.pendulum_horizontal_force()[1] == pytest.approx(3.318241, abs=1e-6)
    s10 = upper(ref.ziegler_pendulum(10))
    assert [x.imag for x in s10] == pytest.approx([1.480620, 4.775747], abs=1e-6)
    assert all(abs(x.real) < 1e-9 for x in s10)
    s25 = ref.ziegler_pendulum(25)
    assert sorted(abs(s25.real)) == pytest.approx([1.017612] * 4, abs=1e-6)
    assert sorted(abs(s25.imag)) == pytest.approx([2.456732] * 4, abs=1e-6)
    import sympy as sp

    assert sp.simplify(ref.ziegler_flutter_onset() - (sp.Rational(7, 2) - sp.sqrt(2))) == 0
    wn, s = ref.quarter_car()
    assert wn == pytest.approx([7.622595, 66.37692], abs=1e-5)
    assert sorted(abs(upper(s)[i]) for i in range(2)) == pytest.approx([7.699, 65.717], abs=1e-3)
    assert ref.rolling_cylinder_spring_at_top(m=3.0, k=2.0) == pytest.approx(math.sqrt(8 * 2 / 9))
    assert ref.massless_slider_pendulum() == pytest.approx(3.305005, abs=1e-6)
    assert ref.spherical_pendulum_steady() == pytest.approx(6.014624, abs=1e-6)
    _, _, _, s_shaft = ref.shaft_stationary_dampers()
    zetas = [z for _, z, _ in ref.modal_summary(s_shaft)]
    assert zetas == pytest.approx([0.1321, 0.04505], abs=5e-5)
    y0, w = ref.cartesian_spring_pendulum()
    assert y0 == pytest.approx(-1.0981)
    assert w == pytest.approx([2.989, 10.0], abs=1e-3)
    assert ref.pendulum_constant_moment()[1] == pytest.approx(math.sqrt(math.sqrt(9.81**2 - 9)))


def test_reference_floquet_reproduces_kapitza():
    """Floquet says what Kapitza's criterion a^2 W^2 > 2 g l says, away from its edge."""
    l, g, a = 1.0, 9.81, 0.1
    for W in (30.0, 40.0, 60.0, 80.0):
        _, _, stable = ref.shaken_pendulum_floquet(l=l, g=g, a=a, W=W, upright=True)
        assert stable == (a * a * W * W > 2 * g * l), W
    _, exponents, stable = ref.shaken_pendulum_floquet(a=a, W=2 * math.sqrt(g / l), upright=False)
    assert not stable and max(exponents) > 0.1  # principal parametric resonance
    _, _, stable = ref.shaken_pendulum_floquet(a=0.0, W=10.0, upright=False)
    assert stable


# --------------------------------------------------------------------------
# item 1: a position-dependent force is counted once in K
# --------------------------------------------------------------------------


def test_item1_spring_written_as_force():
    doc = freq("force-spring-as-force")
    assert omegas(doc) == pytest.approx([math.sqrt(100 / 1)], rel=1e-9)


def test_item1_pendulum_horizontal_force():
    theta0, omega = ref.pendulum_horizontal_force(m=1, l=1, g=9.81, F=5)
    doc = freq("pendulum-horizontal-force")
    assert equilibrium_value(doc, "theta") == pytest.approx(theta0, rel=1e-9)
    assert omegas(doc) == pytest.approx([omega], rel=1e-9)


def test_item1_same_force_as_potential_is_right():
    theta0, omega = ref.pendulum_horizontal_force(m=1, l=1, g=9.81, F=5)
    doc = freq("pendulum-horizontal-force-potential")
    assert equilibrium_value(doc, "theta") == pytest.approx(theta0, rel=1e-9)
    assert omegas(doc) == pytest.approx([omega], rel=1e-9)


# --------------------------------------------------------------------------
# item 2: circulatory stiffness, flutter
# --------------------------------------------------------------------------


def test_item2_ziegler_stable():
    doc = freq("ziegler-P10")
    assert_eigenvalues(doc, ref.ziegler_pendulum(10, m=1, l=1, k=10))
    assert doc["equilibrium"]["stability"] == "stable"


def test_item2_ziegler_flutter():
    s = ref.ziegler_pendulum(25, m=1, l=1, k=10)
    growing = max(s, key=lambda x: (x.real, x.imag))
    doc = freq("ziegler-P25")
    assert doc["equilibrium"]["stability"] == "unstable"
    flutter = [md for md in doc["modes"] if md["kind"] == "flutter"]
    assert flutter, [md["kind"] for md in doc["modes"]]
    assert any(
        md["growth_rate_per_s"] == pytest.approx(growing.real, rel=1e-6) and has_number(md, abs(growing.imag), rel=1e-6)
        for md in flutter
    )


@pytest.mark.parametrize("fmt", ["table", "plain", "tsv", "json", "markdown", "latex"])
def test_item2_flutter_named_in_every_format(fmt):
    code, _, out, err = run("freq", "ziegler-P25", "-f", fmt)
    assert code == 0, err
    assert "flutter" in out.lower()


def test_item2_flutter_onset():
    onset = float(ref.ziegler_flutter_onset())  # P l/k = 7/2 - sqrt(2) = 2.0858
    text = problem("ziegler-P10")
    below = freq(text, "--set", f"P={10 * (onset - 0.02)}")
    above = freq(text, "--set", f"P={10 * (onset + 0.02)}")
    assert below["equilibrium"]["stability"] == "stable"
    assert [md["kind"] for md in above["modes"]].count("flutter") >= 1
    for P, doc in ((10 * (onset - 0.02), below), (10 * (onset + 0.02), above)):
        assert_eigenvalues(doc, ref.ziegler_pendulum(P, m=1, l=1, k=10))


# --------------------------------------------------------------------------
# item 3: damping under prescribed motion
# --------------------------------------------------------------------------


def test_item3_shaft_with_stationary_dampers():
    M, C, K, s = ref.shaft_stationary_dampers(m=1, kx=4, ky=1, c=0.2, Omega=0.5)
    doc = freq("shaft-stationary-dampers")
    assert_eigenvalues(doc, s)
    assert [md["zeta"] for md in doc["modes"]] == pytest.approx([0.13212381, 0.04505074], rel=1e-6)


# --------------------------------------------------------------------------
# item 4: time-periodic linearizations (Floquet)
# --------------------------------------------------------------------------


def test_item4_kapitza_upright_is_stable():
    _, _, stable = ref.shaken_pendulum_floquet(l=1, g=9.81, a=0.1, W=60, upright=True)
    assert stable
    doc = freq("kapitza-stable")
    assert doc["equilibrium"]["stability"] == "stable"
    assert "floquet" in json.dumps(doc).lower()


def test_item4_kapitza_below_threshold_floquet_exponent():
    _, exponents, stable = ref.shaken_pendulum_floquet(l=1, g=9.81, a=0.1, W=30, upright=True)
    assert not stable
    doc = freq("kapitza-unstable")
    assert doc["equilibrium"]["stability"] == "unstable"
    assert has_number(doc, max(exponents), rel=1e-4)
    assert "floquet" in json.dumps(doc).lower()


def test_item4_parametric_resonance_is_unstable():
    _, exponents, stable = ref.shaken_pendulum_floquet(l=1, g=9.81, a=0.1, W=6.26418391, upright=False)
    assert not stable
    doc = freq("shaken-pendulum-resonance")
    assert doc["equilibrium"]["stability"] == "unstable"
    assert has_number(doc, max(exponents), rel=1e-4)


# --------------------------------------------------------------------------
# item 5: 'about' reaches an equilibrium the symbolic solve missed
# --------------------------------------------------------------------------


def test_item5_swinging_atwood_about_r1():
    want = ref.swinging_atwood(M=1, m=1, g=9.81, r=1)
    doc = freq("swinging-atwood")
    assert equilibrium_value(doc, "r") == pytest.approx(1.0)
    assert equilibrium_value(doc, "theta") == pytest.approx(0.0, abs=1e-12)
    assert omegas(doc) == pytest.approx(sorted(want), rel=1e-9, abs=1e-9)


# --------------------------------------------------------------------------
# item 6: crashes
# --------------------------------------------------------------------------


def test_item6_cylinder_spring_at_top_of_rim():
    doc = freq("cylinder-spring-at-top")
    assert omegas(doc) == pytest.approx([ref.rolling_cylinder_spring_at_top(m=1, k=100)], rel=1e-9)


def test_item6_cylinder_spring_at_top_symbolic_never_crashes(tmp_path):
    """Without values the same file must give the closed form or a note, never an internal error."""
    text = problem("cylinder-spring-at-top").read_text(encoding="utf-8")
    path = tmp_path / "cyl.txt"
    path.write_text(text.replace("parameters: m = 1, R = 0.2, k = 100", "parameters: m, R, k"), encoding="utf-8")
    code, doc, _, err = run("freq", path, "--json")
    assert "internal error" not in err
    assert code == 0, err
    import sympy as sp

    m, k = sp.symbols("m k", positive=True)
    closed = doc["modes"][0]["closed_form"]
    assert closed is not None
    value = sp.sympify(closed["expr"], locals={"m": m, "k": k})  # our own JSON output, not user text
    assert sp.simplify(value**2 - 8 * k / (3 * m)) == 0


def test_item6_spring_between_origin_and_scalar():
    doc = freq("spring-between-origin-scalar")
    assert omegas(doc) == pytest.approx([10.0], rel=1e-12)


# --------------------------------------------------------------------------
# item 7: silently wrong physics from the language
# --------------------------------------------------------------------------


def test_item7_gravity_along_x():
    doc = freq("gravity-along-x")
    assert equilibrium_value(doc, "x1") == pytest.approx(2 * 9.81 / 800, rel=1e-12)
    assert omegas(doc) == pytest.approx([20.0], rel=1e-12)


def test_item7_gravity_along_the_coordinate_name():
    doc = freq("gravity-along-x1")
    assert equilibrium_value(doc, "x1") == pytest.approx(2 * 9.81 / 800, rel=1e-12)
    assert omegas(doc) == pytest.approx([20.0], rel=1e-12)


def test_item7_gravity_on_nothing_is_an_error():
    code, _, out, err = run("freq", "gravity-on-nothing")
    assert code == 1
    assert out == ""
    assert f"gravity-on-nothing.txt:{line_of('gravity-on-nothing', 'gravity g')}:" in err


@pytest.mark.parametrize("fmt", ["table", "plain", "json", "markdown", "latex"])
def test_item7_wedge_characteristic_equation_is_not_false(fmt):
    code, _, out, err = run("derive", LIBRARY / "cylinder-on-wedge.txt", "--show-steps", "-f", fmt)
    assert code == 0, err
    # JSON's exact expressions keep equations unevaluated with `evaluate=False`: that is not the answer False
    assert "False" not in out.replace("evaluate=False", "")
    assert "haracteristic" in out


# --------------------------------------------------------------------------
# item 8: undamped natural frequencies beside the damped quantities
# --------------------------------------------------------------------------


def test_item8_quarter_car_damped_quantities():
    _, s = ref.quarter_car()
    doc = freq("quarter-car")
    assert_eigenvalues(doc, s)


def test_item8_quarter_car_undamped_natural_frequencies():
    wn, _ = ref.quarter_car()
    doc = freq("quarter-car")
    for mode, w in zip(sorted(doc["modes"], key=lambda md: md["omega_d_rad_s"]), sorted(wn)):
        assert has_number(mode, w, rel=1e-6), f"omega_n = {w} not in mode {mode['index']}"


# --------------------------------------------------------------------------
# item 9a: more confident wrong answers
# --------------------------------------------------------------------------


def test_item9a_cartesian_spring_pendulum_hangs():
    y0, w = ref.cartesian_spring_pendulum(m=1, k=100, L=1, g=9.81)
    doc = freq("cartesian-spring-pendulum")
    assert equilibrium_value(doc, "y") == pytest.approx(y0, rel=1e-9)
    assert equilibrium_value(doc, "x") == pytest.approx(0.0, abs=1e-12)
    assert doc["equilibrium"]["stability"] == "stable"
    assert omegas(doc) == pytest.approx(sorted(w), rel=1e-9)


def test_item9a_power_given_by_a_parameter():
    # V = k x^2/2 + a x^3: V' = 0 at x = 0 (V'' = k) and x = -k/(3a) (V'' = -k)
    doc = freq("potential-power-parameter")
    assert equilibrium_value(doc, "x") == pytest.approx(0.0, abs=1e-12)
    assert doc["equilibrium"]["stability"] == "stable"
    assert omegas(doc) == pytest.approx([10.0], rel=1e-12)
    found = sorted(e["values"]["x"]["value"] for e in doc["equilibria"])
    assert found == pytest.approx([-10 / 3, 0.0], abs=1e-12)


def test_item9a_negative_damper_is_unstable():
    s = ref.state_space_eigenvalues([[1.0]], [[-2.0]], [[100.0]])
    assert max(s.real) == pytest.approx(1.0)
    doc = freq("negative-damper")
    assert doc["equilibrium"]["stability"] == "unstable"
    assert doc["modes"][0]["growth_rate_per_s"] == pytest.approx(1.0, rel=1e-12)
    assert doc["modes"][0]["omega_d_rad_s"] == pytest.approx(math.sqrt(99), rel=1e-12)


def test_item9a_gyroscopic_stabilisation():
    s = ref.rotating_frame_oscillator(m=1, kx=1, ky=2, Omega=3)
    assert np.all(np.abs(s.real) < 1e-9)
    doc = freq("gyroscopic-stabilised")
    assert doc["equilibrium"]["stability"] in ("stable", "neutral")
    assert_eigenvalues(doc, s)


def test_item9a_gyroscopic_frequencies_are_right_already():
    doc = freq("gyroscopic-stabilised")
    assert omegas(doc) == pytest.approx([abs(x) for x in upper(ref.rotating_frame_oscillator())], rel=1e-9)


def test_item9a_about_two_pi():
    doc = freq("pendulum-about-2pi")
    theta = equilibrium_value(doc, "theta")
    assert math.remainder(theta, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert doc["equilibrium"]["stability"] == "stable"
    assert omegas(doc) == pytest.approx([math.sqrt(9.81)], rel=1e-12)


def test_item9a_stiff_link():
    want = ref.undamped_frequencies(np.eye(2), [[100 + 1e11, -1e11], [-1e11, 1e11]])
    doc = freq("stiff-link")
    assert [md["kind"] for md in doc["modes"]] == ["oscillatory", "oscillatory"]
    assert omegas(doc) == pytest.approx(sorted(want), rel=1e-6)
    # the JSON's bound holds against the closed form ω² = K + k/2 ∓ √(K² + k²/4) (m = 1): ω₁ is eigh's √50,
    # 8.8e-10 from the exact 7.0710678110, which only the bound says
    import mpmath

    with mpmath.workdps(40):
        K, k = mpmath.mpf(10) ** 11, mpmath.mpf(100)
        exact = [
            mpmath.sqrt(K + k / 2 - mpmath.sqrt(K**2 + k**2 / 4)),
            mpmath.sqrt(K + k / 2 + mpmath.sqrt(K**2 + k**2 / 4)),
        ]
        for md, w in zip(doc["modes"], exact, strict=True):
            assert abs(mpmath.mpf(md["omega_rad_s"]) - w) <= md["omega_error_rad_s"] < 1e-6


def test_item9a_mems_resonator():
    doc = freq("mems-resonator")
    assert omegas(doc) == pytest.approx([1e6], rel=1e-9)


def test_item9a_huge_mass_tiny_spring():
    doc = freq("huge-mass-tiny-spring")
    assert doc["modes"][0]["kind"] == "oscillatory"
    assert omegas(doc) == pytest.approx([1e-30], rel=1e-9)


def test_item9a_rigid_body_shape_with_damper():
    # K v = 0 and C v = 0 with v = (0, 1)?  C v = c(-1, 1) != 0, but s = 0 solves
    # (s^2 M + s C + K) v = K v = 0, so the s = 0 eigenvector is the null vector of K.
    K = np.array([[100.0, 0.0], [0.0, 0.0]])
    s = ref.state_space_eigenvalues(np.eye(2), [[2.0, -2.0], [-2.0, 2.0]], K)
    assert min(abs(s)) < 1e-12
    code, doc, _, err = run("modes", "damper-only-coupling", "--json")
    assert code == 0, err
    rigid = [md for md in doc["modes"] if md["kind"] == "rigid-body"]
    assert len(rigid) == 1
    assert rigid[0]["shape"] == pytest.approx([0.0, 1.0], abs=1e-12)


def test_item9a_time_dependent_constraint():
    code, doc, out, err = run("freq", "time-dependent-constraint", "--json")
    if code == 1:  # a refusal is acceptable if it names the constraint's line
        line = line_of("time-dependent-constraint", "constraint y")
        [error] = [json.loads(text)["error"] for text in err.splitlines() if text.startswith("{")]  # --json
        assert error["file"].endswith("time-dependent-constraint.txt") and error["line"] == line and out == ""
        return
    assert code == 0, err
    values = doc["equilibrium"]["values"]
    assert all("t" not in v["expr"].replace("sqrt", "") for v in values.values()), values
    assert omegas(doc) == pytest.approx([10.0], rel=1e-12)  # 2m x'' + 2k x = forcing


def test_item9a_coordinate_named_lambda():
    # Lagrange with a multiplier mu: m lambda'' = 2 mu lambda and m y'' + m g = 2 mu y: the
    # coordinate enters its own equation linearly (it is not the multiplier).
    code, doc, _, err = run("derive", "coordinate-named-lambda", "--json")
    assert code == 0, err
    first, second = (eq["expr"] for eq in doc["equations"])
    # JSON writes each name under its key in the symbol table (lambda is a Python keyword: docs/json.md)
    lam = next(key for key, entry in doc["symbols"].items() if entry["name"] == "lambda")
    assert f"Derivative({lam}(t), (t, 2))" in first
    assert f"{lam}(t)**2" not in first
    assert f"{lam}(t)*y(t)" not in second  # the multiplier times y is not the coordinate times y


def test_item9a_coordinate_named_lambda_verifies():
    code, vdoc, _, err = run("verify", "coordinate-named-lambda", "--json")
    assert code == 0, err
    assert vdoc["verification"]["passed"] is True
    assert vdoc["verification"]["modes"][0]["simulated"] == pytest.approx(math.sqrt(9.81), rel=1e-3)


def test_item9a_coordinate_named_lambda_frequency():
    doc = freq("coordinate-named-lambda")
    assert omegas(doc) == pytest.approx([math.sqrt(9.81)], rel=1e-12)


def test_item9a_coordinate_named_like_a_velocity():
    s = ref.state_space_eigenvalues(np.eye(2), np.diag([1.0, 0.0]), np.diag([100.0, 400.0]))
    doc = freq("coordinate-named-velocity")
    assert_eigenvalues(doc, s)


def test_item9a_coordinate_named_arctan():
    doc = freq("coordinate-named-arctan")
    assert omegas(doc) == pytest.approx([10.0, 10.0], rel=1e-12)
    code, vdoc, _, err = run("verify", "coordinate-named-arctan", "--json")
    assert code == 0, err
    assert vdoc["verification"]["passed"] is True


# --------------------------------------------------------------------------
# new capabilities 9-11
# --------------------------------------------------------------------------


def test_cap9_force_vector_at_point():
    theta0, omega = ref.pendulum_horizontal_force(m=1, l=1, g=9.81, F=5)
    doc = freq("pendulum-horizontal-force-vector")
    assert equilibrium_value(doc, "theta") == pytest.approx(theta0, rel=1e-9)
    assert omegas(doc) == pytest.approx([omega], rel=1e-9)


def test_cap9_follower_force():
    doc = freq("ziegler-follower")
    assert_eigenvalues(doc, ref.ziegler_pendulum(10, m=1, l=1, k=10))


def test_cap9_moment():
    theta0, omega = ref.pendulum_constant_moment(m=1, l=1, g=9.81, M0=3)
    doc = freq("pendulum-constant-moment")
    assert equilibrium_value(doc, "theta") == pytest.approx(theta0, rel=1e-9)
    assert omegas(doc) == pytest.approx([omega], rel=1e-9)


def test_cap10_massless_slider():
    doc = freq("massless-slider-pendulum")
    finite = [md["omega_rad_s"] for md in doc["modes"] if md["omega_rad_s"]]
    assert finite == pytest.approx([ref.massless_slider_pendulum(m=0.5, l=0.8, k=50, g=9.81)], rel=1e-9)
    assert "condens" in json.dumps(doc).lower()


def test_cap11_spherical_pendulum_steady_motion():
    doc = freq("spherical-pendulum-steady")
    want = ref.spherical_pendulum_steady(l=1, g=9.81, theta0=0.6)
    assert any(md["omega_rad_s"] == pytest.approx(want, rel=1e-9) for md in doc["modes"])


# --------------------------------------------------------------------------
# "Also": verify agrees on flutter and Floquet cases (simulate, measure)
# --------------------------------------------------------------------------


def verify_doc(name):
    code, doc, _, err = run("verify", name, "--json")
    assert code == 0, err
    return doc


def test_verify_measures_flutter_growth():
    growth = max(x.real for x in ref.ziegler_pendulum(25, m=1, l=1, k=10))
    doc = verify_doc("ziegler-P25")
    assert doc["verification"]["passed"] is True
    assert any(m["predicted"] == pytest.approx(growth, rel=1e-6) for m in doc["verification"]["modes"])


def test_verify_kapitza_stable():
    doc = verify_doc("kapitza-stable")
    assert doc["verification"]["passed"] is True


def test_verify_parametric_resonance():
    _, exponents, _ = ref.shaken_pendulum_floquet(l=1, g=9.81, a=0.1, W=6.26418391, upright=False)
    doc = verify_doc("shaken-pendulum-resonance")
    assert doc["verification"]["passed"] is True
    assert has_number(doc["verification"], max(exponents), rel=1e-4)


# --------------------------------------------------------------------------
# "Done when": random linear systems against numpy's state-space eigenvalues
# --------------------------------------------------------------------------


def _matrix_problem(M, C, K, N) -> str:
    """A problem file whose linearization is M q'' + C q' + (K + N) q = 0.

    M as kinetic terms, the symmetric K as a potential, C (any matrix) and the
    circulatory N as generalized forces -(C q' + N q).
    """
    n = len(M)
    q = [f"x{i + 1}" for i in range(n)]

    def num(v):
        from fractions import Fraction

        f = Fraction(float(v)).limit_denominator(1000)
        assert abs(float(f) - float(v)) < 1e-12
        return f"({f})"

    lines = ["title: random linear system", f"coordinates: {', '.join(q)}"]
    for i in range(n):
        for j in range(i, n):
            f = 0.5 if i == j else 1.0
            if M[i][j]:
                lines.append(f"kinetic {num(f * M[i][j])}*{q[i]}'*{q[j]}'")
            if K[i][j]:
                lines.append(f"potential {num(f * K[i][j])}*{q[i]}*{q[j]}")
    for i in range(n):
        terms = [f"{num(C[i][j])}*{q[j]}'" for j in range(n) if C[i][j]]
        terms += [f"{num(N[i][j])}*{q[j]}" for j in range(n) if N[i][j]]
        if terms:
            lines.append(f"force -({' + '.join(terms)}) on {q[i]}")
    return "\n".join(lines) + "\n"


def _random_system(data, n, circulatory: bool, damped: bool):
    from hypothesis import assume
    from hypothesis import strategies as st

    ints = st.integers(min_value=-3, max_value=3)
    A = np.array([[data.draw(ints) for _ in range(n)] for _ in range(n)], float)
    M = A @ A.T + n * np.eye(n)
    B = np.array([[data.draw(ints) for _ in range(n)] for _ in range(n)], float)
    K = B @ B.T + 2 * np.eye(n) + 10 * np.eye(n)
    C = np.zeros((n, n))
    if damped:
        D = np.array([[data.draw(ints) for _ in range(n)] for _ in range(n)], float)
        C = 0.05 * (D @ D.T)
    N = np.zeros((n, n))
    if circulatory:
        E = np.array([[data.draw(ints) for _ in range(n)] for _ in range(n)], float)
        N = 0.5 * (E - E.T) + 0.25 * np.triu(E, 1)
        assume(np.abs(N).max() > 0)
    s = ref.state_space_eigenvalues(M, C, K + N)
    # keep the comparison well defined: every mode an oscillating pair
    assume(all(abs(x.imag) > 1e-3 * max(1.0, abs(x)) for x in s))
    return M, C, K, N, s


def _check_random(data, circulatory: bool, damped: bool, tmp_path_factory, max_dof=2):
    from hypothesis import strategies as st

    n = data.draw(st.integers(min_value=1, max_value=max_dof))
    M, C, K, N, s = _random_system(data, n, circulatory, damped)
    path = tmp_path_factory.mktemp("random") / "system.txt"
    path.write_text(_matrix_problem(M, C, K, N), encoding="utf-8")
    doc = freq(path)
    assert_eigenvalues(doc, s, rel=1e-6)


def _property(examples: int, circulatory: bool, damped: bool):
    from hypothesis import HealthCheck, Phase, given, settings
    from hypothesis import strategies as st

    # no shrinking: each example runs vibcalc, and the xfail ones would shrink for minutes
    phases = (Phase.explicit, Phase.generate)

    def decorate(fn):
        return settings(
            max_examples=examples,
            deadline=None,
            derandomize=examples < 50,
            phases=phases,
            database=None,
            suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.filter_too_much],
        )(given(data=st.data())(fn))

    return decorate


@_property(3, circulatory=False, damped=True)
def test_random_symmetric_systems_match_state_space(data, tmp_path_factory):
    _check_random(data, False, True, tmp_path_factory)


@_property(3, circulatory=True, damped=True)
def test_random_circulatory_systems_match_state_space(data, tmp_path_factory):
    _check_random(data, True, True, tmp_path_factory)


@pytest.mark.slow
@_property(100, circulatory=False, damped=True)
def test_random_symmetric_systems_match_state_space_slow(data, tmp_path_factory):
    _check_random(data, False, True, tmp_path_factory, max_dof=4)


@pytest.mark.slow
@_property(100, circulatory=True, damped=True)
def test_random_circulatory_systems_match_state_space_slow(data, tmp_path_factory):
    _check_random(data, True, True, tmp_path_factory, max_dof=4)


@pytest.mark.parametrize("path", sorted(REF_PROBLEMS.glob("*.txt")), ids=lambda p: p.stem)
def test_reference_problem_headers(path):
    """Each waiting problem has the library's header, so a fixer can move it to problems/."""
    from conftest import expected_answers

    assert path.read_text(encoding="utf-8").startswith("# Source:")
    assert expected_answers(path).dof is not None
    assert not (LIBRARY / path.name).exists(), "a problem lives in one place"


# --------------------------------------------------------------------------
# "Also": verify must not cry wolf
# --------------------------------------------------------------------------

STRONGLY_DAMPED_CHAIN = """title: strongly damped 3-DOF chain
coordinates: x1, x2, x3
parameters: m = 1, k = 10, c = 2
mass m at x1
mass m at x2
mass m at x3
spring k stretch x1
spring k stretch x2 - x1
spring k stretch x3 - x2
damper c rate x1'
damper c rate x2' - x1'
damper c rate x3' - x2'
"""


def test_verify_strongly_damped_modes_pass_at_default_settings(tmp_path):
    """zeta = 0.14, 0.39, 0.57: at the default 20 periods the motion would decay into round-off."""
    K = 10 * np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 1]])
    s = ref.state_space_eigenvalues(np.eye(3), K / 5, K)  # C = (c/k) K, c = 2
    zetas = sorted(-x.real / abs(x) for x in upper(s))
    assert zetas[1] > 0.34 and zetas[2] > 0.41
    path = tmp_path / "chain.txt"
    path.write_text(STRONGLY_DAMPED_CHAIN, encoding="utf-8")
    doc = freq(path)
    assert_eigenvalues(doc, s)
    code, vdoc, _, err = run("verify", path, "--json")
    assert code == 0, err
    checks = vdoc["verification"]["modes"]
    assert vdoc["verification"]["passed"] is True, checks
    assert sorted(c["zeta_simulated"] for c in checks) == pytest.approx(zetas, rel=1e-3)


def test_verify_round_off_zeta_is_zero_and_said_so():
    """An undamped gyroscopic system: Re s is round-off, so zeta is 0 and verify says so."""
    doc = freq("turntable-oscillator")
    assert all(md["zeta"] in (None, 0) for md in doc["modes"])
    vdoc = verify_doc("turntable-oscillator")
    assert vdoc["verification"]["passed"] is True
    assert any("round-off" in c["detail"] for c in vdoc["verification"]["modes"])
