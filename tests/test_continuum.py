"""Continuous members (issue 22): strings, rods, shafts and beams.

The truths are independent of vibcalc's code: the published tables (Blevins, Rao), the closed forms
nπc/L and (nπ)²√(EI/ρA)/L², the tip-mass frequency equation solved here by scanning and brentq, and
a dense numpy/scipy finite-element model written in this file.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from scipy.linalg import eigh
from scipy.optimize import brentq

import vibcalc
from vibcalc.cli import app
from vibcalc.errors import ModelError, PhysicsError, VibcalcError


def freq(text: str, **kw):
    from vibcalc import answers

    return answers.frequencies(load(text), **kw)


def omegas(text: str, **kw) -> list[float]:
    return [md.omega for md in freq(text, **kw).modes]


# ---- an independent finite-element model (dense: small meshes only) ---------------------------


def dense_beam(n: int, ends: tuple[str, str], tip_mass: float = 0.0, EI=1.0, rhoA=1.0, L=1.0) -> np.ndarray:
    """ω of an Euler–Bernoulli beam by n Hermite elements (Przemieniecki's matrices), dense."""
    h = L / n
    k = EI / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])  # fmt: skip
    m = rhoA * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                   [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])  # fmt: skip
    size = 2 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        K[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += k
        M[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += m
    M[2 * n, 2 * n] += tip_mass
    fixed = {"clamped": (0, 1), "pinned": (0,), "sliding": (1,), "free": ()}
    held = [d for d in fixed[ends[0]]] + [2 * n + d for d in fixed[ends[1]]]
    keep = [i for i in range(size) if i not in held]
    lam = eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)
    return np.sqrt(np.clip(lam, 0, None))


def dense_string(n: int, ends: tuple[str, str], mass_at_middle: float = 0.0) -> np.ndarray:
    """ω of a string (T = ρ = L = 1) by n linear elements, dense."""
    h = 1.0 / n
    K, M = np.zeros((n + 1, n + 1)), np.zeros((n + 1, n + 1))
    for e in range(n):
        K[e : e + 2, e : e + 2] += np.array([[1, -1], [-1, 1]]) / h
        M[e : e + 2, e : e + 2] += h / 6 * np.array([[2, 1], [1, 2]])
    M[n // 2, n // 2] += mass_at_middle
    held = [0] if ends[0] == "fixed" else []
    held += [n] if ends[1] == "fixed" else []
    keep = [i for i in range(n + 1) if i not in held]
    return np.sqrt(np.clip(eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True), 0, None))


def tip_mass_roots(ratio: float, count: int) -> list[float]:
    """βL of a cantilever with a tip mass ratio·ρAL: 1 + cos cosh + ratio·x(cos sinh − sin cosh) = 0."""

    def f(x):
        return 1 + math.cos(x) * math.cosh(x) + ratio * x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))

    grid = np.linspace(1e-3, 4 * count + 4, 200_000)
    values = [f(x) for x in grid]
    roots = [brentq(f, a, b, xtol=1e-14) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return roots[:count]


# ---- the published values ----------------------------------------------------------------------

BEAM = "parameters: EI = 1, rhoA = 1, L = 1\nbeam b length L EI=EI rhoA=rhoA ends {} {}\n"
# Blevins table 8-1, (βL)² with EI = ρA = L = 1
PUBLISHED = {
    ("clamped", "free"): [3.51601527, 22.0344916, 61.6972144],
    ("free", "clamped"): [3.51601527, 22.0344916, 61.6972144],
    ("clamped", "clamped"): [22.3732854, 61.6728228, 120.903392],
    ("free", "free"): [0.0, 0.0, 22.3732854, 61.6728228],
    ("pinned", "pinned"): [math.pi**2, 4 * math.pi**2, 9 * math.pi**2],
    ("clamped", "pinned"): [15.4182057, 49.9648620, 104.247696],
    ("pinned", "free"): [0.0, 15.4182057, 49.9648620],
    ("clamped", "sliding"): [5.59332145, 30.2258480, 74.6388835],
    ("sliding", "free"): [0.0, 5.59332145, 30.2258480],
    ("pinned", "sliding"): [(math.pi / 2) ** 2, (3 * math.pi / 2) ** 2, (5 * math.pi / 2) ** 2],
    ("sliding", "sliding"): [0.0, math.pi**2, 4 * math.pi**2],
}


@pytest.mark.parametrize("ends", list(PUBLISHED), ids=["-".join(e) for e in PUBLISHED])
def test_beam_frequencies_are_the_published_ones(ends):
    expected = PUBLISHED[ends]
    got = omegas(BEAM.format(*ends))[: len(expected)]
    assert got == pytest.approx(expected, rel=2e-8, abs=1e-12)


@pytest.mark.parametrize("ends", list(PUBLISHED), ids=["-".join(e) for e in PUBLISHED])
def test_beam_agrees_with_an_independent_dense_fe_model(ends):
    exact = omegas(BEAM.format(*ends))[:5]
    dense = dense_beam(100, ends)[:5]
    # Hermite cubics with 100 elements: ω² within 2e-6 relative for the five lowest modes (a rigid-body
    # mode's λ is the dense solver's round-off, far below the lowest flexible λ ≥ 2.4)
    assert list(dense**2) == pytest.approx([w * w for w in exact], rel=2e-6, abs=1e-3)


def test_roots_are_in_order_bracketed_and_none_skipped():
    # 40 roots of cos x cosh x = −1: each in its interval ((n − 1)π, nπ), and the dense FE model's count
    # of eigenvalues below the 12th agrees (no root between two of ours)
    from vibcalc.analysis.continuum import exact

    eq = exact.equation("beam", ("clamped", "free"))
    roots = eq.roots(40)
    assert all((n - 1) * math.pi < x < n * math.pi for n, x in enumerate(roots, start=1))
    assert all(abs(math.cos(x) * math.cosh(x) + 1) < 1e-9 * math.cosh(x) for x in roots)
    dense = dense_beam(200, ("clamped", "free"))
    assert sum(1 for w in dense if w < roots[11] ** 2 * (1 + 1e-6)) == 12
    # the tan x = tanh x family: one root in each (nπ, nπ + π/4], tending to (n + ¼)π
    pinned = exact.equation("beam", ("clamped", "pinned")).roots(30)
    assert all(n * math.pi < x <= n * math.pi + math.pi / 4 + 1e-12 for n, x in enumerate(pinned, start=1))
    assert all(abs(math.tan(x) - math.tanh(x)) < 1e-9 for x in pinned)


def test_string_closed_form_is_n_pi_c_over_l():
    import sympy as sp

    text = "parameters: T = 4, rho = 1, L = 2\nstring s length L T=T rho=rho ends fixed fixed\n"
    result = freq(text)
    assert [md.omega for md in result.modes[:3]] == pytest.approx([math.pi, 2 * math.pi, 3 * math.pi], rel=1e-14)
    T, rho, L = (sp.Symbol(n, positive=True) for n in ("T", "rho", "L"))
    closed = result.modes[1].closed_form
    assert closed is not None
    values = {str(s): s for s in closed.free_symbols}
    assert sp.simplify(closed.subs({values[k]: v for k, v in (("T", T), ("rho", rho), ("L", L)) if k in values})
                       - 2 * sp.pi * sp.sqrt(T / rho) / L) == 0  # fmt: skip


@pytest.mark.parametrize(
    ("kind", "props", "ends", "first"),
    [
        ("rod", "EA=4 rhoA=1", ("fixed", "free"), [math.pi, 3 * math.pi]),  # (2n − 1)πc/(2L), c = 2, L = 1
        ("shaft", "GJ=1 rhoJ=1", ("free", "free"), [0.0, math.pi, 2 * math.pi]),  # one rigid-body mode
        ("string", "T=1 rho=1", ("fixed", "sliding"), [math.pi / 2, 3 * math.pi / 2]),
    ],
)
def test_rods_shafts_and_strings(kind, props, ends, first):
    got = omegas(f"{kind} a length 1 {props} ends {ends[0]} {ends[1]}\n")[: len(first)]
    assert got == pytest.approx(first, rel=1e-14, abs=1e-14)


# ---- finite elements where no frequency equation applies ---------------------------------------


@pytest.mark.parametrize("ratio", [0.2, 1.0, 5.0])
def test_cantilever_with_a_tip_mass_solves_its_frequency_equation(ratio):
    text = f"parameters: M = {ratio}\nbeam b length 1 EI=1 rhoA=1 ends clamped free with mass M at 1\n"
    result = freq(text)
    expected = [x * x for x in tip_mass_roots(ratio, 3)]
    # the elastic end's frequency equation (continuum.elastic): its roots to the last digits
    assert [md.omega for md in result.modes[:3]] == pytest.approx(expected, rel=1e-12)
    assert result.member.methods[:3] == ("frequency equation",) * 3
    # the dense model of this file, with the tip mass, agrees to its own coarser mesh's accuracy
    assert dense_beam(60, ("clamped", "free"), tip_mass=ratio)[:3] == pytest.approx(expected, rel=1e-6)


def test_convergence_table_converges_at_the_hermite_rate():
    # with the working the finite elements' table comes beside the tip mass's frequency equation
    result = freq("beam b length 1 EI=1 rhoA=1 ends clamped free with mass 1 at 1\n", show_steps=True)
    table = result.member.convergence
    assert table.order == 4 and table.elements == tuple(sorted(table.elements))
    changes = [abs(row[1]) for row in table.changes[1:]]  # mode 2, per refinement
    # each halving of h divides the change by about 2⁴ = 16 until round-off (the last meshes)
    assert changes[1] / changes[2] > 10 and changes[2] / changes[3] > 10
    exact = tip_mass_roots(1.0, 2)[1] ** 2
    assert abs(table.omegas[-1][1] - exact) < 10 * table.error_estimates[1] + 1e-9


def test_string_with_a_bead_against_the_dense_model():
    result = freq("string s length 1 T=1 rho=1 ends fixed fixed with mass 0.5 at 0.5\n")
    got = [md.omega for md in result.modes[:3]]
    assert dense_string(400, ("fixed", "fixed"), 0.5)[:3] == pytest.approx(got, rel=2e-5)
    # the antisymmetric modes do not move the bead: exactly 2π c/L
    assert got[1] == pytest.approx(2 * math.pi, rel=1e-6)


def test_sturm_count_proves_the_lowest_modes():
    from vibcalc.analysis.continuum import fe

    model = fe.assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), 50)
    eigen = fe.lowest(model, 8)
    dense = dense_beam(50, ("clamped", "free"))
    assert eigen.omegas == pytest.approx(list(dense[:8]), rel=1e-7)  # two solvers' round-off
    for sigma in (1.0, 500.0, 3e4, 1e6):  # the negative pivots count the dense model's eigenvalues below σ
        assert fe.negative_pivots(model, sigma) == int(np.sum(dense**2 < sigma))


def test_rigid_body_modes_are_counted_and_noted():
    result = freq(BEAM.format("free", "free"))
    assert [md.kind for md in result.modes[:3]] == ["rigid-body", "rigid-body", "oscillatory"]
    assert any("rigid-body modes: nothing holds the beam" in n.text for n in result.notes)
    # a spring at each end holds it: no rigid-body mode, and FE gives the numbers
    held = freq("beam b length 1 EI=1 rhoA=1 ends free free with spring 10 at 0, spring 10 at 1\n")
    assert held.member.rigid == 0 and held.modes[0].omega > 0


# ---- errors -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "words", "col"),
    [
        ("beam b length 1 EI=-2 rhoA=1 ends clamped free", "must be positive", 20),
        ("beam b length 1 EI=1 rhoA=0 ends clamped free", "must be positive", 27),
        ("beam b length 0 EI=1 rhoA=1 ends clamped free", "must be positive", 15),
        ("beam b length 1 EI=1 rhoA=1 ends clamped hinged", "unknown boundary condition 'hinged'", 42),
        ("beam b length 1 EI=1 ends clamped free", "has no rhoA", 1),
        ("beam b length 1 EI=1 rhoA=1 GJ=1 ends clamped free", "a beam has no property 'GJ'", 29),
        ("string s length 1 T=1 rho=1 ends fixed fixed with disc 1 at 0.5", "cannot carry a 'disc'", 51),
        ("string s length 1 T=1 rho=1 ends fixed fixed with mass 1 at 2", "off the member", 61),
    ],
)
def test_located_errors(text, words, col):
    with pytest.raises(ModelError) as caught:
        load(text)
    assert words in caught.value.message and caught.value.span.col == col


def test_unknown_end_lists_the_accepted_names():
    with pytest.raises(ModelError) as caught:
        load("beam b length 1 EI=1 rhoA=1 ends clamped hinged")
    assert all(name in caught.value.hint for name in ("clamped", "fixed", "pinned", "sliding", "free"))


def test_missing_length_is_a_syntax_error_at_the_line():
    with pytest.raises(VibcalcError) as caught:
        load("beam b EI=1 rhoA=1 ends clamped free")
    assert "expected 'length'" in str(caught.value) and caught.value.span.col == 8


def test_what_cannot_stand_beside_a_member_is_refused():
    # masses, springs, and dampers and forces on the coordinates beside a member are coupled, and so is a
    # damper across a coordinate and a member point (tests/test_coupled_member.py, tests/test_coupled_damping.py);
    # a damper between two points of the member is not yet
    base = "coordinates: x\nparameters: m = 1\nbeam b length 1 EI=1 rhoA=1 ends clamped free\nmass m at x\n"
    assert load(base + "spring m stretch x - b(1)\ndamper m rate x' - b(1)'").members
    with pytest.raises(PhysicsError) as caught:
        freq(base + "spring m stretch x - b(1)\ndamper m rate b(0.5)' - b(1)'")
    assert "a damper between two points of the beam 'b' is not supported yet" in caught.value.message
    assert caught.value.span.line == 6


def test_sweep_refuses_a_second_member():
    from vibcalc import answers
    from vibcalc.analysis.sweep import parse_axis

    # a member alone and beside lumped elements sweep: tests/test_member_sweep.py
    problem = load(PROBLEMS_DIR / "two-cantilevers-spring.txt")
    with pytest.raises(PhysicsError, match="the beam 'b' is a second one"):
        answers.parameter_sweep(problem, [parse_axis("k=10:20:2n")])


def test_a_property_without_a_value_is_refused():
    with pytest.raises(PhysicsError, match="needs a value for EI"):
        freq("parameters: EI\nbeam b length 1 EI=EI rhoA=1 ends clamped free")


def test_parameters_may_be_named_like_the_member_keywords():
    assert load("coordinates: x\nparameters: beam = 1, string = 2\nmass beam at x\nspring string stretch x").parameters


# ---- every layer: CLI formats, JSON, --modes, derive --show-steps, the API ---------------------


def test_cli_formats_carry_the_modes(runner):
    path = str(PROBLEMS_DIR / "cantilever-beam.txt")
    quiet = runner.invoke(app, ["freq", "-q", path])
    assert quiet.exit_code == 0 and [float(v) for v in quiet.stdout.split()[:3]] == pytest.approx(
        [3.51601527, 22.0344916, 61.6972144], rel=1e-8
    )
    data = json.loads(runner.invoke(app, ["freq", "--json", path]).stdout)
    assert data["dof"] is None and data["continuum"]["frequency_equation"] == "cos βL·cosh βL = −1"
    assert data["continuum"]["mode_methods"][0] == "frequency equation"
    for fmt, shown in (("markdown", "| 1 | oscillatory | 3.51602"), ("latex", "3.51602"), ("plain", "3.516015")):
        out = runner.invoke(app, ["freq", "--format", fmt, path])
        assert out.exit_code == 0 and shown in out.stdout, fmt
    steps = runner.invoke(app, ["derive", "--show-steps", path])
    assert steps.exit_code == 0 and "cos(x)·cosh(x) = -1" in steps.stdout and "bracketed" in steps.stdout
    three = runner.invoke(app, ["freq", "-q", "--modes", "3", path])
    assert len(three.stdout.split()) == 3


def test_cli_refuses_sweep_with_the_line(runner):
    result = runner.invoke(app, ["sweep", str(PROBLEMS_DIR / "two-cantilevers-spring.txt"), "k=10:20"])
    assert result.exit_code == 1 and "second one" in result.stderr and ":14:1:" in result.stderr
    assert result.stdout == ""


def test_api_carries_the_modes_and_the_method():
    problem = vibcalc.load(PROBLEMS_DIR / "cantilever-tip-mass.txt")
    result = problem.freq(modes=3)
    assert result.dof is None
    assert list(result.frequencies) == pytest.approx([x * x for x in tip_mass_roots(1.0, 3)], rel=1e-12)
    assert result.to_dict()["continuum"]["method"] == "frequency equation"
    assert problem.freq(set={"M": 0.2}).frequencies[0] == pytest.approx(tip_mass_roots(0.2, 1)[0] ** 2, rel=1e-12)


def test_a_member_alone_sweeps(runner):  # verify and simulate answer a member (tests/test_member_simulate.py)
    result = runner.invoke(app, ["sweep", "--format", "tsv", str(PROBLEMS_DIR / "cantilever-beam.txt"), "EI=1:4:2n"])
    assert result.exit_code == 0, result.output
    rows = [line.split("\t") for line in result.stdout.splitlines()[1:3]]  # EI = 1 and 4: ω₁ ∝ √EI
    assert [float(v) for r in rows for v in r[:2]] == pytest.approx([1.0, 3.51601527, 4.0, 7.03203054], rel=1e-8)


def test_export_is_refused(runner, tmp_path):
    result = runner.invoke(app, ["freq", "--export", str(tmp_path / "m.npz"), str(PROBLEMS_DIR / "taut-string.txt")])
    assert result.exit_code != 0 and "no lumped M, K to export" in result.stderr


def test_the_lowest_modes_are_the_same_numbers_every_time():
    """The output is a function of the input only: ARPACK's start vector was random (a new one each call),
    and the tip-mass beam's frequencies and error estimates changed in their last digits run to run."""
    from vibcalc.analysis.continuum import fe

    model = fe.assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), 200)
    first, second = fe.lowest(model, 6), fe.lowest(model, 6)
    assert first.eigenvalues == second.eigenvalues  # bit for bit
    assert vibcalc.load(PROBLEMS_DIR / "cantilever-tip-mass.txt").freq().to_dict() == (
        vibcalc.load(PROBLEMS_DIR / "cantilever-tip-mass.txt").freq().to_dict()
    )
