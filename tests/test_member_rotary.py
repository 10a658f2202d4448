"""A beam carrying a rotary inertia (``disc J at x``: J on the slope w', a Timoshenko beam's ψ; issue 22
item 1).

The truths are independent of vibcalc's code: the cantilever's end conditions w(0) = w'(0) = 0,
EI w'''(L) = −Mω² w(L), EI w''(L) = Jω² w'(L) written here as a 4 × 4 determinant in cosh, cos, sinh,
sin and as its expanded form (Laura, Pombo & Susemihl, J. Sound Vib. 37:161, 1974), solved by a scan
and brentq; Blevins' published tip-mass roots (table 8-8, J = 0) and clamped–sliding roots (table 8-1,
tan x + tanh x = 0: the limit J → ∞, where the tip cannot turn); and dense numpy finite-element
models (tests/reference/beams.py) with J added to the slope's (ψ's) diagonal of M.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from reference.beams import hermite_beam, lowest, timoshenko_beam
from scipy.linalg import eigh
from scipy.optimize import brentq

from vibcalc.errors import VibcalcError

BLEVINS_TIP_MASS = [1.55729786, 16.2500852, 50.8958428]  # M = ρAL, EI = ρA = L = 1 (table 8-8)
BLEVINS_CLAMPED_SLIDING = [2.36502037, 5.49780392, 8.63937983]  # βL, table 8-1


def cantilever(M: float, J: float) -> str:
    """A cantilever (EI = ρA = L = 1) carrying the tip mass M and the tip inertia J (a zero one left out)."""
    carried = ", ".join(f"{kind} {v} at 1" for kind, v in (("mass", M), ("disc", J)) if v)
    return "beam b length 1 EI=1 rhoA=1 ends clamped free" + (f" with {carried}" if carried else "")


def omegas(text: str, count: int = 6) -> list[float]:
    from vibcalc import answers

    return [md.omega for md in answers.frequencies(load(text), modes=count).modes]


def determinant(x: float, mu: float, j: float) -> float:
    """det of the four end conditions of the cantilever with a tip mass μ = M/ρAL and inertia ȷ = J/ρAL³
    (EI = L = 1, φ = a cosh xξ + b cos xξ + c sinh xξ + d sin xξ)."""

    def at(xi: float, k: int) -> np.ndarray:
        z = x * xi
        hyper = [math.cosh(z), math.sinh(z)]
        return x**k * np.array(
            [hyper[k % 2], math.cos(z + k * math.pi / 2), hyper[(k + 1) % 2], math.sin(z + k * math.pi / 2)]
        )

    rows = [at(0, 0), at(0, 1), at(1, 3) + mu * x**4 * at(1, 0), at(1, 2) - j * x**4 * at(1, 1)]
    return float(np.linalg.det(np.array(rows)))


def closed_form(x: float, mu: float, j: float) -> float:
    c, ch, s, sh = math.cos(x), math.cosh(x), math.sin(x), math.sinh(x)
    return 1 + c * ch + mu * x * (c * sh - s * ch) - j * x**3 * (s * ch + c * sh) + mu * j * x**4 * (1 - c * ch)


def roots(mu: float, j: float, count: int) -> list[float]:
    def f(x):
        return closed_form(x, mu, j) / math.cosh(x)

    grid = np.linspace(1e-3, 20.0, 200_001)
    values = [f(x) for x in grid]
    found = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return found[:count]


def test_the_expanded_equation_is_the_determinant():
    rng = np.random.default_rng(7)
    for x, mu, j in zip(rng.uniform(0.3, 6, 20), rng.uniform(0, 3, 20), rng.uniform(0, 1, 20), strict=True):
        assert determinant(x, mu, j) == pytest.approx(2 * x**6 * closed_form(x, mu, j), rel=1e-9, abs=1e-9 * x**6)


@pytest.mark.parametrize(("M", "J"), [(1, 0.01), (1, 0.1), (0, 0.1), (0.5, 0.02)])
def test_cantilever_tip_inertia_roots(M, J):
    text = cantilever(M, J)
    truth = [x * x for x in roots(M, J, 5)]
    assert omegas(text, 5) == pytest.approx(truth, rel=1e-9)


def test_without_inertia_blevins_and_huge_inertia_clamped_sliding():
    assert omegas(cantilever(M=1, J=0), 3) == pytest.approx(BLEVINS_TIP_MASS, rel=1e-8)
    # J → ∞, M = 0: the tip cannot turn; one slow mode of the disc on the beam's rotational stiffness EI/L,
    # then the clamped–sliding beam's modes
    found = omegas(cantilever(M=0, J=1e4), 4)
    assert found[0] == pytest.approx(math.sqrt(1 / 1e4), rel=0.02)
    assert found[1:] == pytest.approx([b * b for b in BLEVINS_CLAMPED_SLIDING], rel=1e-3)


def dense_euler(n: int, ends: tuple[str, str], carried: list[tuple[str, float, float]], count: int):
    K, M = hermite_beam(n)
    for kind, value, at in carried:
        node = round(at * n)
        M[2 * node + (1 if kind == "disc" else 0), 2 * node + (1 if kind == "disc" else 0)] += value
    held = {"clamped": (0, 1), "pinned": (0,), "free": (), "sliding": (1,)}
    drop = [d for d in held[ends[0]]] + [2 * n + d for d in held[ends[1]]]
    keep = [i for i in range(K.shape[0]) if i not in drop]
    return lowest(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], count)


@pytest.mark.parametrize(
    ("ends", "carried", "text"),
    [
        (("pinned", "pinned"), [("disc", 0.01, 0.0)], "disc 0.01 at 0"),  # an elastic end: the equation
        (("pinned", "pinned"), [("disc", 0.02, 1 / 3)], "disc 0.02 at 1/3"),  # in the span: finite elements
        (("free", "free"), [("disc", 0.01, 1.0), ("mass", 0.5, 1.0)], "disc 0.01 at 1, mass 0.5 at 1"),
        (("clamped", "free"), [("disc", 0.05, 0.5), ("mass", 0.3, 1.0)], "disc 0.05 at 1/2, mass 0.3 at 1"),
    ],
)
def test_against_a_dense_model(ends, carried, text):
    problem = f"beam b length 1 EI=1 rhoA=1 ends {ends[0]} {ends[1]} with {text}"
    found = omegas(problem, 6)
    rigid = sum(w == 0 for w in found)
    truth = dense_euler(300, ends, carried, 6)
    assert found[rigid:] == pytest.approx(list(truth[rigid:]), rel=2e-6)


def test_a_disc_at_a_clamped_end_does_no_work():
    plain = omegas("beam b length 1 EI=1 rhoA=1 ends clamped free", 4)
    assert omegas("beam b length 1 EI=1 rhoA=1 ends clamped free with disc 5 at 0", 4) == pytest.approx(
        plain, rel=1e-12
    )


def test_the_mass_normalised_shape_holds_the_inertia():
    from vibcalc import answers

    text = cantilever(M=1, J=0.1)
    found = answers.mode_shapes(load(text), modes=3).shapes
    n = 60  # nodes every 1/60: the stations (every 1/20) are nodes
    K, M = hermite_beam(n)
    M[2 * n, 2 * n] += 1.0
    M[2 * n + 1, 2 * n + 1] += 0.1
    lam, vec = eigh(K[2:, 2:], M[2:, 2:])
    w = np.vstack([np.zeros((1, vec.shape[1])), vec[0::2, :]])  # the deflections at the nodes, the root's 0
    for i, shape in enumerate(found.shapes):
        assert shape.method == "frequency equation"
        column = w[::3, i]
        sign = np.sign(column @ np.array(shape.values))
        assert shape.mass_normalised == pytest.approx(sign * column, abs=1e-5)
        assert shape.omega**2 == pytest.approx(lam[i], rel=1e-5)


def test_timoshenko_beam_disc_on_the_rotation():
    EI, rhoA, rhoI = 1.0, 1.0, 0.01
    kGA = 5 / 6 * (EI / rhoI) / (2 * 1.3)
    properties = f"EI={EI} rhoA={rhoA} kGA={kGA!r} rhoI={rhoI}"
    text = f"beam b length 1 {properties} ends clamped free with mass 1 at 1, disc 0.01 at 1"
    found = omegas(text, 4)
    n = 200
    K, M = timoshenko_beam(n, 1.0, EI, rhoA, kGA, rhoI)
    last = 2 * (2 * n)  # node 2n (x = L): w, then ψ
    M[last, last] += 1.0
    M[last + 1, last + 1] += 0.01
    truth = np.sqrt(eigh(K[2:, 2:], M[2:, 2:], eigvals_only=True)[:4])
    assert found == pytest.approx(list(truth), rel=1e-4)


def test_bundled_problem_and_the_working(runner):
    import json

    from vibcalc.cli import app

    path = str(PROBLEMS_DIR / "cantilever-tip-inertia.txt")
    data = json.loads(runner.invoke(app, ["freq", "--json", path]).stdout)
    got = [md["omega_rad_s"] for md in data["modes"][:3]]
    assert got == pytest.approx([x * x for x in roots(1, 0.01, 3)], rel=1e-9)
    steps = runner.invoke(app, ["derive", "--show-steps", path]).stdout
    assert "EI·w''(L) = J·ω²·θ(L)" in steps and "EI·w" + "'" * 3 + "(L) = -M·ω²·w(L)" in steps
    assert "0.01·x³(sin x cosh x + cos x sinh x)" in steps and "Wittrick–Williams" in steps


def test_a_disc_on_a_string_is_refused():
    with pytest.raises(VibcalcError, match="cannot carry a 'disc'"):
        load("string s length 1 T=1 rho=1 ends fixed fixed with disc 1 at 0.5")


def test_a_disc_on_a_beam_beside_lumped_elements():
    text = (
        "coordinates: z\nparameters: m = 1, k = 10\n"
        "beam b length 1 EI=1 rhoA=1 ends clamped free with disc 0.05 at 1\nmass m at z\nspring k stretch z - b(1)\n"
    )
    n = 200
    K, M = hermite_beam(n)
    size = K.shape[0]
    Kc, Mc = np.zeros((size + 1, size + 1)), np.zeros((size + 1, size + 1))
    Kc[:size, :size], Mc[:size, :size] = K, M
    Mc[2 * n + 1, 2 * n + 1] += 0.05  # the disc on the tip's slope
    Mc[size, size] = 1.0
    tip = 2 * n
    Kc[np.ix_([tip, size], [tip, size])] += 10.0 * np.array([[1.0, -1.0], [-1.0, 1.0]])
    keep = list(range(2, size + 1))
    truth = lowest(Kc[np.ix_(keep, keep)], Mc[np.ix_(keep, keep)], 5)
    assert omegas(text, 5) == pytest.approx(list(truth), rel=1e-6)
