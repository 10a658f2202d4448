"""Capability 10: coordinates without inertia are condensed out statically.

Every expected number comes from outside vibcalc: a textbook closed form
(springs in series, k1 k2/(k1 + k2)), the force balance on a massless slider
(k x = m g θ), hand-built matrices solved with numpy, or scipy's generalized
eigenproblem with a singular M (its infinite eigenvalue dropped).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR


def run(text: str, *extra: str, tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "problem.txt"
    path.write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["freq", str(path), "--json", *extra])
    doc = json.loads(result.stdout) if result.exit_code == 0 else None
    return result.exit_code, doc, result.stderr


def cli(path, *extra, command="freq"):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    result = CliRunner().invoke(app, [command, str(path), "--json", *extra])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


def finite(doc):
    return sorted(md["omega_rad_s"] for md in doc["modes"] if md["kind"] != "massless")


@pytest.mark.parametrize(("m", "k1", "k2"), [(1.5, 200.0, 50.0), (2.0, 1.0, 1e4), (1e-3, 3.0, 7.0)])
def test_springs_in_series(m, k1, k2):
    doc = cli(PROBLEMS_DIR / "springs-in-series.txt", "--set", f"m={m}", "--set", f"k1={k1}", "--set", f"k2={k2}")
    assert finite(doc) == pytest.approx([math.sqrt(k1 * k2 / (k1 + k2) / m)], rel=1e-10)
    assert doc["condensed"]["coordinates"] == ["x1"]
    assert doc["condensed"]["everywhere"] is True
    assert [md["kind"] for md in doc["modes"]] == ["oscillatory", "massless"]
    # the joint moves k2/(k1 + k2) as far as the mass (force balance on the massless joint)
    shape = doc["modes"][0]["shape"]
    assert shape[0] / shape[1] == pytest.approx(k2 / (k1 + k2), rel=1e-10)


def test_springs_in_series_closed_form():
    import sympy as sp

    from vibcalc.answers import frequencies
    from vibcalc.lang.build import load

    problem = load(
        "coordinates: x1, x2\nparameters: m, k1, k2\nmass m at x2\nspring k1 stretch x1\nspring k2 stretch x2 - x1"
    )
    report = frequencies(problem)
    m, k1, k2 = sp.symbols("m k1 k2", positive=True)
    got = report.modes[0].closed_form.subs({sp.Symbol(s.name): s for s in (m, k1, k2)})
    assert sp.simplify(got**2 - k1 * k2 / ((k1 + k2) * m)) == 0
    assert report.modes[1].kind == "massless"


def test_massless_slider_shape_and_working():
    m, l, k, g = 0.5, 0.8, 50.0, 9.81
    doc = cli(PROBLEMS_DIR / "massless-slider-pendulum.txt", "--show-steps", command="derive")
    assert finite(doc) == pytest.approx([math.sqrt(k * g / (m * g + k * l))], rel=1e-10)
    assert doc["condensed"]["coordinates"] == ["x"]
    assert doc["condensed"]["everywhere"] is False  # M = m[[1, l cos θ], [l cos θ, l²]] is singular only at θ = 0
    x, theta = doc["modes"][0]["shape"]
    assert x / theta == pytest.approx(m * g / k, rel=1e-10)  # the slider's force balance k x = m g θ
    # the direction without inertia leaves the bob where it is: x + l θ = 0
    x, theta = doc["modes"][1]["shape"]
    assert x + l * theta == pytest.approx(0, abs=1e-12)
    titles = [st["title"] for st in doc["steps"]]
    assert "Static condensation" in titles
    assert any("condensed out statically" in note for note in doc["notes"])


@pytest.mark.parametrize("about", [None, "theta=pi"])
def test_massless_slider_stability_is_the_small_mass_limits(about, tmp_path):
    """Every equilibrium of a pendulum on a massless slider, analysed or only listed, is as stable as the
    same system with a small mass ε on the slider, built here by hand: M_ε = [[m + ε, m l cos θ],
    [m l cos θ, m l²]] and K = diag(k, m g l cos θ) (V = k x²/2 − m g l cos θ), ω² the eigenvalues of
    M_ε⁻¹K. Hanging, every ω² > 0 (stable: before, 'singular' and a note calling it unstable); upright, one
    ω² < 0 (unstable). The one not analysed used to be listed as 'singular'."""
    m, l, k, g = 0.5, 0.8, 50.0, 9.81

    def small_mass_limit(theta: float) -> str:
        M_eps = np.array([[m + 1e-6, m * l * math.cos(theta)], [m * l * math.cos(theta), m * l * l]])
        K = np.diag([k, m * g * l * math.cos(theta)])
        omega2 = np.linalg.eigvals(np.linalg.solve(M_eps, K)).real
        return "stable" if np.all(omega2 > 0) else "unstable"

    assert [small_mass_limit(0.0), small_mass_limit(math.pi)] == ["stable", "unstable"]
    text = (PROBLEMS_DIR / "massless-slider-pendulum.txt").read_text(encoding="utf-8")
    code, doc, _ = run(text, *(["--about", about] if about else []), tmp_path=tmp_path)
    assert code == 0 and doc is not None
    listed = {round(eq["values"]["theta"]["value"], 9): eq for eq in doc["equilibria"]}
    assert sorted(listed) == [0.0, round(math.pi, 9)]
    for theta, eq in listed.items():
        assert eq["stability"] == small_mass_limit(theta), theta
    analysed = math.pi if about else 0.0
    assert doc["equilibrium"]["values"]["theta"]["value"] == pytest.approx(analysed)
    assert doc["equilibrium"]["stability"] == small_mass_limit(analysed)
    assert not any("no stable equilibrium" in note for note in doc["notes"])  # the hanging one is stable


def test_massless_node_between_two_masses():
    """A massless joint between two masses: hand-built 2x2 matrices with the series stiffness, solved by numpy."""
    m1, m2, k0, ka, kb = 2.0, 3.0, 40.0, 30.0, 60.0
    text = (
        "coordinates: x1, x2, x3\n"
        f"parameters: m1 = {m1}, m2 = {m2}, k0 = {k0}, ka = {ka}, kb = {kb}\n"
        "mass m1 at x1\nmass m2 at x3\n"
        "spring k0 stretch x1\nspring ka stretch x2 - x1\nspring kb stretch x3 - x2\n"
    )
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        code, doc, err = run(text, tmp_path=Path(tmp))
    assert code == 0, err
    ks = ka * kb / (ka + kb)
    M = np.diag([m1, m2])
    K = np.array([[k0 + ks, -ks], [-ks, ks]])
    want = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert finite(doc) == pytest.approx(list(want), rel=1e-10)
    assert doc["condensed"]["coordinates"] == ["x2"]


def test_singular_mass_matrix_against_scipy():
    """The finite eigenvalues of det(K − ω²M) = 0 with singular M (scipy.linalg.eig) for a random massless coupling."""
    from scipy.linalg import eig

    rng = np.random.default_rng(8)
    m1, m2 = rng.uniform(0.5, 2, 2)
    k = rng.uniform(1, 10, 4)
    text = (
        "coordinates: a, b, c\n"
        f"parameters: m1 = {m1}, m2 = {m2}, k1 = {k[0]}, k2 = {k[1]}, k3 = {k[2]}, k4 = {k[3]}\n"
        "mass m1 at a\nmass m2 at b\n"
        "spring k1 stretch a\nspring k2 stretch c - a\nspring k3 stretch c - b\nspring k4 stretch c\n"
    )
    M = np.diag([m1, m2, 0.0])
    K = np.array([[k[0] + k[1], 0, -k[1]], [0, k[2], -k[2]], [-k[1], -k[2], k[1] + k[2] + k[3]]])
    w2 = eig(K, M, right=False)
    want = sorted(math.sqrt(v.real) for v in w2 if np.isfinite(v))
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        code, doc, err = run(text, tmp_path=Path(tmp))
    assert code == 0, err
    assert finite(doc) == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            "coordinates: x, y\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\npotential k*y^4\n",
            "no inertia and no stiffness along y",
        ),
        (
            "coordinates: theta, phi\nparameters: m = 1, l = 1, g = 9.81\n"
            "point P = (l*sin(theta)*cos(phi), l*sin(theta)*sin(phi), -l*cos(theta))\nmass m at P\ngravity g\n",
            "coordinate singularity",
        ),
        (
            "coordinates: x, y\nparameters: m = 1, k = 4, c = 1\nmass m at x\n"
            "spring k stretch x - y\ndamper c rate y'\n",
            "a damper acts along the direction without inertia",
        ),
    ],
    ids=["no-stiffness", "pole-of-spherical-coordinates", "damper-on-massless"],
)
def test_refusals(text, words, tmp_path):
    code, doc, err = run(text, tmp_path=tmp_path)
    assert code == 1
    assert words in err
    assert "Traceback" not in err


POLAR_AT_THE_POLE = (
    "coordinates: r, theta\nparameters: m = 1, k = 4, kt = 2\n"
    "point P = (r*cos(theta), r*sin(theta))\nmass m at P\n"
    "spring k stretch r\ntorsion kt angle theta\n"
)


def test_the_pole_of_polar_coordinates_is_refused_even_when_a_torsion_spring_holds_the_angle(tmp_path):
    # Independent truth: at r = 0 the map (r, θ) -> (x, y) = (r cos θ, r sin θ) has rank 1, so the
    # linearization in (r, θ) sees the mass move along x only and loses its motion along y; the torsion
    # spring's ½ kt θ² is no spring on a massless coordinate (θ carries m r² θ̇²/2 at any r > 0) but a
    # potential that is not even continuous at the origin in x, y. No small-vibration answer exists in
    # these coordinates: condensing θ out (one mode, ω = √(k/m)) would be a wrong answer.
    import sympy as sp

    r, theta = sp.symbols("r theta", real=True)
    jacobian = sp.Matrix([r * sp.cos(theta), r * sp.sin(theta)]).jacobian([r, theta])
    assert jacobian.subs({r: 0, theta: 0}).rank() == 1
    assert jacobian.subs({r: sp.Rational(3, 10), theta: 0}).rank() == 2
    code, doc, err = run(POLAR_AT_THE_POLE, tmp_path=tmp_path)
    assert code == 1, doc
    assert "coordinate singularity" in err
    assert "theta" in err
    assert "Traceback" not in err


def test_polar_coordinates_away_from_the_pole_are_analysed(tmp_path):
    # the same mass at r0 = 1 on a spring of natural length 1 (held there): M = diag(m, m r0²),
    # K = diag(k, kt), so ω = √(k/m) and √(kt/(m r0²)) — numpy's eigenvalues of M⁻¹K built by hand
    text = POLAR_AT_THE_POLE.replace("spring k stretch r", "spring k stretch r - 1")
    code, doc, err = run(text, tmp_path=tmp_path)
    assert code == 0, err
    M, K = np.diag([1.0, 1.0]), np.diag([4.0, 2.0])
    want = sorted(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert finite(doc) == pytest.approx(want, rel=1e-9)


def test_the_pole_of_polar_coordinates_is_listed_singular_not_judged_from_k(tmp_path):
    """At r = 0 a spring pendulum in (r, θ) has M = diag(m, 0): the θ direction moves nothing, a coordinate
    singularity, not a massless part. K there is diag(k, 0), which would read 'neutral'. In Cartesian terms
    the origin is a cusp of V = k(|P| − l0)²/2 + m g y: along the direction (sin φ, −cos φ), dV/dρ at ρ = 0⁺
    is −k l0 − m g cos φ, negative straight down, so V falls away from it and neither 'neutral' nor
    'stable' is right: it stays 'singular'."""
    m, k, l0, g = 1.0, 100.0, 0.05, 9.81
    assert -k * l0 - m * g * math.cos(0.0) < 0  # V decreases leaving the origin downwards: not a minimum
    text = (
        f"coordinates: r, theta\nparameters: m = {m}, k = {k}, l0 = {l0}, g = {g}\n"
        "point P = (r*sin(theta), -r*cos(theta))\nmass m at P\nspring k stretch r - l0\ngravity g\n"
    )
    code, doc, _ = run(text, tmp_path=tmp_path)
    assert code == 0 and doc is not None
    poles = [eq for eq in doc["equilibria"] if eq["values"]["r"]["value"] == 0.0]
    assert poles and all(eq["stability"] == "singular" for eq in poles)
    hanging = [eq for eq in doc["equilibria"] if eq["values"]["r"]["value"] > 0]
    assert [eq["stability"] for eq in hanging] == ["stable"]
