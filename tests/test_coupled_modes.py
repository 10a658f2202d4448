"""``vibcalc modes`` of a member beside lumped elements (issue 22, points 1 and 4): the member's φ(x) and the
lumped coordinates' amplitudes in the same mode.

The truths are independent of vibcalc's code: the exact shapes of the coupled systems (a cantilever with a
spring-mass at its tip, a fixed–free rod with a mass on a spring at its end: the end conditions' null vector
at the root of the frequency equation, with the spring-mass acting on the end as m k/(k − m ω²)); a dense
numpy finite-element model (tests/reference/beams.py's Hermite beam with the lumped mass and spring added
here) with its eigenvectors interpolated here; and the rigid-body motions worked by hand.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from reference.beams import hermite_beam
from scipy.linalg import eigh
from scipy.optimize import brentq

import vibcalc
from vibcalc.cli import app

BEAM = """coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = {m}, k = {k}
beam b length L EI=EI rhoA=rhoA ends {ends}
mass m at z
spring k stretch z - b({at})
"""
ROD = """coordinates: z
parameters: EA = 1, rhoA = 1, L = 1, m = 0.5, k = 3
rod r length L EA=EA rhoA=rhoA ends fixed free
mass m at z
spring k stretch z - r(L)
"""
STATIONS = np.linspace(0.0, 1.0, 21)


def shapes(text: str, count: int) -> dict:
    return vibcalc.parse(text).modes(modes=count).to_dict()["continuum"]["shapes"]


def roots(f, top: float, count: int) -> list[float]:
    grid = np.linspace(1e-6, top, 100_001)
    v = [f(x) for x in grid]
    return [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], v, v[1:]) if fa * fb < 0][:count]


def cantilever_shape(m: float, k: float, beta: float):
    """φ(x) = C₁(cosh βx − cos βx) + C₃(sinh βx − sin βx) (clamped at 0) with φ''(1) = 0 and
    φ'''(1) = −k m ω²/(k − m ω²) φ(1) (EI = ρA = L = 1, ω = β²), and z = k φ(1)/(k − m ω²)."""
    w2 = beta**4
    tip = -k * m * w2 / (k - m * w2)
    ch, c, sh, s = math.cosh(beta), math.cos(beta), math.sinh(beta), math.sin(beta)
    row_moment = [beta**2 * (ch + c), beta**2 * (sh + s)]
    row_shear = [beta**3 * (sh - s) - tip * (ch - c), beta**3 * (ch + c) - tip * (sh - s)]
    _, sv, vt = np.linalg.svd(np.array([row_moment, row_shear]))
    assert sv[1] < 1e-9 * sv[0]  # singular at the root: one shape
    c1, c3 = vt[-1]

    def phi(x):
        x = np.asarray(x)
        return c1 * (np.cosh(beta * x) - np.cos(beta * x)) + c3 * (np.sinh(beta * x) - np.sin(beta * x))

    return phi, k * float(phi(1.0)) / (k - m * w2)


def largest_one(phi, z):
    """φ and z scaled so that the largest |φ| over the span is 1 and positive; of peaks equally large (to
    1e-6, as the docs say; a fine grid), the one nearest x = 0."""
    grid = np.linspace(0.0, 1.0, 200_001)
    v = phi(grid)
    top = float(np.max(np.abs(v)))
    peak = math.copysign(top, v[int(np.argmax(np.abs(v) >= top * (1 - 1e-6)))])
    return (lambda x: phi(x) / peak), z / peak


def test_cantilever_with_a_tip_spring_mass_has_the_exact_shapes():
    m, k = 1.0, 10.0

    def f(b):  # the frequency equation (tests/test_coupled_member.py's), in β
        w2 = b**4
        return (k - m * w2) * (1 / math.cosh(b) + math.cos(b)) + m * k * b * (math.cos(b) * math.tanh(b) - math.sin(b))

    got = shapes(BEAM.format(m=m, k=k, ends="clamped free", at="L"), 4)
    assert got["coordinates"] == ["z"]
    for beta, mode in zip(roots(f, 12.0, 4), got["modes"], strict=True):
        phi, z = largest_one(*cantilever_shape(m, k, beta))
        assert mode["phi"] == pytest.approx(list(phi(STATIONS)), abs=2e-7), mode["index"]
        assert mode["coordinates"]["z"] == pytest.approx(z, rel=1e-6, abs=1e-8), mode["index"]
        assert mode["method"] == "finite elements"
    # mode 1: z/φ(L) = k/(k − mω²) = 1.25229... (the spring-mass above its own frequency √10 is in phase)
    assert got["modes"][0]["coordinates"]["z"] == pytest.approx(1.2522931, rel=1e-6)


def test_rod_with_a_mass_on_a_spring_at_its_end_has_the_exact_shapes():
    # u = sin βx (fixed at 0, c = 1); EA u'(L) = −k(u(L) − z), z = k u(L)/(k − mω²): β cos β = k m β²/(k − m β²) sin β
    m, k = 0.5, 3.0

    def f(b):
        return b * math.cos(b) * (k - m * b * b) - k * m * b * b * math.sin(b)

    got = shapes(ROD, 4)
    for beta, mode in zip(roots(f, 14.0, 4), got["modes"], strict=True):
        phi, z = largest_one(lambda x, b=beta: np.sin(b * np.asarray(x)), k * math.sin(beta) / (k - m * beta**2))
        # 4096 linear elements: the shape is good to about (βh)² ≈ 1e-6
        assert mode["phi"] == pytest.approx(list(phi(STATIONS)), abs=3e-6), mode["index"]
        assert mode["coordinates"]["z"] == pytest.approx(z, rel=3e-6, abs=3e-7), mode["index"]


def hermite_field(vector, n: int, x):
    """The Hermite-cubic field of the nodal (w, w') ``vector`` of n equal elements over [0, 1] at x."""
    h = 1.0 / n
    e = np.minimum((np.asarray(x) / h).astype(int), n - 1)
    t = (np.asarray(x) - e * h) / h
    w0, r0, w1, r1 = (vector[2 * e + i] for i in range(4))
    return (
        w0 * (1 - 3 * t**2 + 2 * t**3)
        + r0 * h * (t - 2 * t**2 + t**3)
        + w1 * (3 * t**2 - 2 * t**3)
        + r1 * h * (t**3 - t**2)
    )


def test_pinned_beam_with_a_spring_mass_at_a_span_point_agrees_with_a_dense_model():
    # the spring at x = 0.4 (a node of 128 equal elements only approximately: vibcalc puts a node there; the
    # dense model uses 125 elements, a node at 0.4 exactly, and both converge as h⁴ in λ: the shapes agree
    # to the discretisation's error, about 1e-8)
    m, k, n = 0.3, 400.0, 125
    K, M = hermite_beam(n)
    size = K.shape[0] + 1
    K = np.pad(K, ((0, 1), (0, 1)))
    M = np.pad(M, ((0, 1), (0, 1)))
    w, z = 2 * round(0.4 * n), size - 1
    K[np.ix_([w, z], [w, z])] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    M[z, z] += m
    keep = [i for i in range(size) if i not in (0, 2 * n)]  # pinned: w = 0 at both ends
    lam, vecs = eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)])
    got = vibcalc.parse(BEAM.format(m=m, k=k, ends="pinned pinned", at="0.4")).modes(modes=5).to_dict()
    for j, mode in enumerate(got["continuum"]["shapes"]["modes"]):
        full = np.zeros(size)
        full[keep] = vecs[:, j]  # mass-normalised: vᵀMv = 1 with the lumped mass
        phi = hermite_field(full, n, STATIONS)
        sign = np.sign(phi[np.argmax(np.abs(phi))])
        assert got["modes"][j]["omega_rad_s"] == pytest.approx(math.sqrt(lam[j]), rel=1e-7)
        assert mode["phi_mass_normalised"] == pytest.approx(list(sign * phi), abs=1e-6), j
        assert mode["coordinates_mass_normalised"]["z"] == pytest.approx(sign * full[z], abs=1e-6), j


def test_rigid_body_modes_beside_a_spring_mass():
    # a free–free beam (mass 1, centre at 0.5) with m = 0.5 on a spring at x = 0.3: the translation carries
    # z with it (z = 1), the rotation is about the whole system's centre of mass, (0.5 + 0.5·0.3)/1.5 = 0.4333,
    # with z = w(0.3); mass-normalised the translation is 1/√1.5 everywhere
    got = shapes(BEAM.format(m=0.5, k=20, ends="free free", at="0.3"), 3)
    translation, rotation = got["modes"][:2]
    assert translation["rigid_body"] == "translation"
    assert translation["phi"] == pytest.approx([1.0] * 21, abs=1e-12)
    assert translation["coordinates"]["z"] == pytest.approx(1.0, abs=1e-12)
    assert translation["mass_normalisation_factor"] == pytest.approx(1 / math.sqrt(1.5), rel=1e-12)
    centre = 0.65 / 1.5
    assert rotation["rigid_body"] == f"rotation about x = {centre:.6g}"
    line = (STATIONS - centre) / (1 - centre)  # w ∝ x − x̄, largest at x = 1
    assert rotation["phi"] == pytest.approx(list(line), abs=1e-9)
    assert rotation["coordinates"]["z"] == pytest.approx((0.3 - centre) / (1 - centre), abs=1e-9)


def test_a_mode_the_member_takes_no_part_in():
    # the spring-mass on the clamped end b(0): the point does not move, the mass vibrates alone at √(k/m)
    got = vibcalc.parse(BEAM.format(m=1, k=4, ends="clamped free", at="0")).modes(modes=2).to_dict()
    assert got["modes"][0]["omega_rad_s"] == pytest.approx(2.0, rel=1e-9)
    alone = got["continuum"]["shapes"]["modes"][0]
    assert alone["phi"] == [0.0] * 21 and alone["nodes"] == []
    assert alone["coordinates"] == {"z": 1.0} and alone["coordinates_mass_normalised"]["z"] == pytest.approx(1.0)
    assert got["continuum"]["shapes"]["modes"][1]["coordinates"]["z"] == 0.0  # the beam's mode leaves z still


def test_every_layer_shows_the_coupled_shapes(runner, tmp_path):
    path = tmp_path / "absorber.txt"
    path.write_text(BEAM.format(m=1, k=10, ends="clamped free", at="L"), encoding="utf-8")
    out = runner.invoke(app, ["modes", "--json", str(path), "--modes", "3"])
    assert out.exit_code == 0, out.stderr
    data = json.loads(out.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    assert data["continuum"]["shapes"]["mass_normalisation"].endswith("the lumped coordinates' mass)")
    plain = runner.invoke(app, ["modes", str(path), "--modes", "3"]).stdout
    assert "# member-shapes-lumped coordinate scale mode1 mode2 mode3" in plain
    assert "z mass-normalised 0.93181" in plain
    for form in ("table", "markdown", "latex", "html"):
        shown = runner.invoke(app, ["modes", "--format", form, str(path), "--modes", "2"])
        assert shown.exit_code == 0 and "lumped coordinates in each mode" in shown.stdout, form
    steps = runner.invoke(app, ["modes", "--show-steps", str(path), "--modes", "2"]).stdout
    assert "q̂ᵀ M q̂ = 1 (q: the lumped coordinates z" in steps and "Lumped elements beside the member" in steps
    picture = tmp_path / "modes.svg"
    drawn = runner.invoke(app, ["modes", str(path), "--modes", "2", "--plot", str(picture)])
    assert drawn.exit_code == 0 and "z = 1.252" in picture.read_text(encoding="utf-8")
    api = vibcalc.load(path).modes(modes=3).to_dict()["continuum"]["shapes"]  # the API: the same numbers
    assert api == data["continuum"]["shapes"]


def test_the_head_names_the_members_field_and_the_lumped_coordinates(runner, tmp_path):
    # before, a member problem's plain head was "dof inf coordinates " with nothing after it
    path = tmp_path / "absorber.txt"
    path.write_text(BEAM.format(m=1, k=10, ends="clamped free", at="L"), encoding="utf-8")
    plain = runner.invoke(app, ["freq", str(path)]).stdout.splitlines()
    assert plain[1] == "# dof inf coordinates b(x),z"
    table = runner.invoke(app, ["freq", "--format", "markdown", str(path)]).stdout
    assert "a continuous beam, its deflection b(x), beside 1 lumped coordinate (z): infinitely many" in table
    path.write_text("string s length 1 T=1 rho=1 ends fixed fixed\n", encoding="utf-8")
    assert runner.invoke(app, ["freq", str(path)]).stdout.splitlines()[1] == "# dof inf coordinates s(x)"
