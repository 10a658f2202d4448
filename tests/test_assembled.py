"""Issue 26: big linear chains of masses and springs assembled numerically (analysis/linear/assembled.py).

The assembled path must give what the general (symbolic) path gives — the same ω to 1e-12, the same
shapes, equilibrium and stretches — and the truth it is checked against is independent: a chain matrix
built by hand in numpy and the fixed-fixed chain's closed form ω_j = 2√(k/m) sin(jπ/(2(N+1))). Anything
that is not a linear system of masses and springs takes the general path; a system too big for the
general path is refused, and the families' cap still refuses a hostile expansion before building it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from conftest import PROBLEMS_DIR

import vibcalc.analysis as analysis_module
from vibcalc.analysis import Analysis
from vibcalc.analysis.linear import assembled as asm
from vibcalc.analysis.modal.modes import assembled_modes
from vibcalc.answers.freq import frequencies
from vibcalc.errors import VibcalcError, codes
from vibcalc.lang.build import load
from vibcalc.mechanics import Mechanics

CHAIN = (PROBLEMS_DIR / "spring-chain-loop.txt").read_text(encoding="utf-8")  # m = 1, k = 100, fixed-fixed


def _chain(n: int):
    return load(CHAIN, "spring-chain-loop.txt", overrides={"N": str(n)})


def _general(problem, monkeypatch, count=None):
    """The modes by the general path (the assembled one switched off for this analysis)."""
    with monkeypatch.context() as patch:
        patch.setattr(analysis_module, "assembled_system", lambda mech: None)
        a = Analysis(Mechanics(problem), mode_count=count)
        return a, a.modes


def _hand_built(n: int, k: float = 100.0, m: float = 1.0) -> np.ndarray:
    """M⁻¹K of the fixed-fixed chain, written out: 2k/m on the diagonal, −k/m beside it."""
    return np.diag(np.full(n, 2 * k / m)) + np.diag(np.full(n - 1, -k / m), 1) + np.diag(np.full(n - 1, -k / m), -1)


def _closed_form(n: int, j: np.ndarray, k: float = 100.0, m: float = 1.0) -> np.ndarray:
    return 2 * math.sqrt(k / m) * np.sin(j * math.pi / (2 * (n + 1)))


@pytest.mark.parametrize("n", [5, 20, 100])
def test_the_assembled_path_gives_the_general_paths_modes(n, monkeypatch):
    problem = _chain(n)
    general, expected = _general(problem, monkeypatch)
    system = asm.assembled_system(Mechanics(problem), smallest=1)
    assert system is not None and system.band == 1
    found = assembled_modes(system)
    assert len(found) == len(expected) == n
    for ours, theirs in zip(found, expected):
        assert ours.kind == theirs.kind == "oscillatory"
        assert ours.omega == pytest.approx(theirs.omega, rel=1e-12)
        assert ours.shape == pytest.approx(theirs.shape, abs=1e-9)
        assert ours.shape_mass_normalised == pytest.approx(theirs.shape_mass_normalised, abs=1e-9)
    # M and K themselves: the numbers the general path differentiated
    K = np.array(general.stiffness_matrix.evalf(), dtype=float)
    assert np.array_equal(system.stiffness.toarray(), K)
    assert np.array_equal(np.diag(system.mass_diagonal), np.array(general.mass_matrix.evalf(), dtype=float))


def test_a_big_chain_takes_the_assembled_path_with_the_general_paths_answer(monkeypatch):
    problem = _chain(100)
    a = Analysis(Mechanics(problem))
    assert a.assembled is not None  # 100 ≥ ASSEMBLED_FROM coordinates, linear: assembled
    general, expected = _general(problem, monkeypatch)
    assert general.assembled is None
    assert [md.omega for md in a.modes] == pytest.approx([md.omega for md in expected], rel=1e-12)
    assert a.equilibrium == general.equilibrium
    assert a.search.deflections == general.search.deflections
    assert a.linearization.stiffness_matrix == general.linearization.stiffness_matrix
    assert a.linearization.mass_matrix == general.linearization.mass_matrix
    assert a.mode_total == general.mode_total


MIXED = """title: a chain whose stretches hold parameters, and some that do not
parameters: N = 70, m = 1, k = 100, a = 1/2
coordinates: x[1..N]
for i in 1..N: mass m at x[i]
spring k stretch 2*x[1]
for i in 1..N-1: spring k stretch x[i+1] - x[i] - a*x[i+1] + a*x[i]
for i in 1..N-2: spring k stretch x[i+2] - x[i]
spring k stretch x[N] - a*x[N]
spring k stretch -x[N]
"""


def test_the_assembled_stretches_at_rest_are_the_general_paths_expressions(monkeypatch):
    # each stretch is 0 at q = 0 (linear, no constant part); as an expression it is what the general path
    # gives, Float 0.0 or Integer 0 alike: x − a·x at a = 1/2 is x/2 before it is 0 (Integer), where putting
    # q = 0.0 in at once would give 0.0 − 0 (Float); the JSON shows which (srepr)
    problem = load(MIXED, "mixed.txt")
    a = Analysis(Mechanics(problem))
    assert a.assembled is not None and a.assembled.band == 2
    general, _ = _general(problem, monkeypatch)
    assert general.assembled is None
    ours, theirs = a.search.deflections, general.search.deflections
    assert len(ours) == 1 + 69 + 68 + 2
    assert [(text, sp.srepr(v)) for text, v in ours] == [(text, sp.srepr(v)) for text, v in theirs]
    assert all(float(v) == 0.0 for _, v in ours)
    assert {type(v).__name__ for _, v in ours} == {"Float", "Zero"}  # both kinds occur here


def test_a_1000_mass_chain_matches_a_hand_built_matrix_and_the_closed_form():
    n = 1000
    answer = frequencies(_chain(n), timeout=600)
    omega = np.array([md.omega for md in answer.modes])
    assert len(omega) == n
    reference = np.sqrt(np.linalg.eigvalsh(_hand_built(n)))  # an independent solver on an independent matrix
    # an eigenvalue λ = ω² is accurate to about n ε ‖M⁻¹K‖ absolute (400 here): ω² to 1e-11 of 400
    assert np.max(np.abs(omega**2 - reference**2)) < 1e-11 * 400
    assert np.max(np.abs(omega**2 - _closed_form(n, np.arange(1, n + 1)) ** 2)) < 1e-11 * 400
    assert omega[-1] == pytest.approx(_closed_form(n, np.array([n]))[0], rel=1e-12)
    # each ω² refined from the springs: every ω to 1e-13 relative, the lowest too (the solver's alone: 1.3e-11)
    _assert_every_digit(omega, answer.quiet("rad/s"), _closed_form(n, np.arange(1, n + 1)))


def _assert_every_digit(omega, printed: list[str], exact) -> None:
    """ω within 1e-13 relative of the closed form, and each -q line (the digits its bound supports, up to 12) the
    closed form rounded: within half a unit of its last digit (and a hair, 1e-14, for a value on the boundary)."""
    assert np.max(np.abs(omega - exact) / exact) <= 1e-13
    decimals = [
        (len(p.split("e")[0].split(".")[1]) if "." in p else 0) - int(p.split("e")[1] if "e" in p else 0)
        for p in printed
    ]
    units = 10.0 ** -np.array(decimals, dtype=float)
    assert all(len(p.split("e")[0].replace(".", "").lstrip("0")) >= 6 for p in printed)  # the 10,000-chain: 6 to 8
    assert len(printed) == len(exact)
    assert np.all(np.abs(np.array([float(p) for p in printed]) - exact) <= units / 2 + 1e-14 * exact)


def test_the_lowest_10_modes_of_a_10000_mass_chain():
    from scipy.linalg import eigvalsh_tridiagonal

    n = 10_000
    answer = frequencies(_chain(n), timeout=600, modes=10)
    omega = np.array([md.omega for md in answer.modes])
    assert len(omega) == 10
    assert answer.findings.modal.selection == (10, n)
    w2 = eigvalsh_tridiagonal(np.full(n, 200.0), np.full(n - 1, -100.0), select="i", select_range=(0, 9))
    assert np.max(np.abs(omega**2 - w2)) < 1e-11 * 400
    closed = _closed_form(n, np.arange(1, 11))
    assert np.max(np.abs(omega**2 - closed**2)) < 1e-11 * 400
    assert omega == pytest.approx(closed, rel=1e-6)
    _assert_every_digit(omega, answer.quiet("rad/s"), closed)  # the solver's ω₁ alone was 8e-10 off


@pytest.mark.parametrize(
    "line, why",
    [
        ("damper 1 rate x[1]'", "a damper"),
        ("gravity 9.81 along x", "gravity"),
        ("spring k stretch x[1]^2", "a nonlinear stretch"),
        ("spring k stretch x[2] - 0.1", "a preload (a constant stretch)"),
        ("spring k stretch x[2]*x[3]", "a product of coordinates"),
        ("mass m at x[1] + x[2]", "a mass on two coordinates"),
    ],
)
def test_anything_else_takes_the_general_path(line, why):
    text = CHAIN.replace("spring k stretch -x[N]", "spring k stretch -x[N]\n" + line)
    problem = load(text, "p.txt", overrides={"N": "70"})
    assert asm.assembled_system(Mechanics(problem)) is None, why


def test_a_free_chain_takes_the_general_path():
    text = CHAIN.replace("spring k stretch x[1]\n", "").replace("spring k stretch -x[N]\n", "")
    problem = load(text, "p.txt", overrides={"N": "70"})
    assert asm.assembled_system(Mechanics(problem)) is None  # K singular: a rigid-body mode, no one equilibrium


def test_a_small_chain_keeps_the_general_path():
    assert asm.assembled_system(Mechanics(_chain(asm.ASSEMBLED_FROM - 1))) is None
    assert asm.assembled_system(Mechanics(_chain(asm.ASSEMBLED_FROM))) is not None


def test_a_system_too_big_for_the_general_path_is_refused_at_once():
    n = analysis_module.GENERAL_DOF_LIMIT + 1
    text = f"parameters: m = 1, g = 9.81\ncoordinates: y[1..{n}]\nfor i in 1..{n}: mass m at y[i]\ngravity g along x\n"
    with pytest.raises(VibcalcError) as refused:
        Analysis(Mechanics(load(text, "p.txt")))
    assert refused.value.code == codes.TOO_LARGE
    assert f"at most {analysis_module.GENERAL_DOF_LIMIT}" in str(refused.value)


def test_a_hostile_expansion_is_refused_before_it_is_built():
    text = "coordinates: x[1..3]\nfor i in 1..60000: mass 1 at x[1]\n"
    with pytest.raises(VibcalcError) as refused:
        load(text, "p.txt")
    assert refused.value.code == codes.TOO_LARGE
    assert "expand to more than 50000" in str(refused.value)


def test_a_big_chains_shapes_are_kept_as_arrays_read_as_the_same_lists():
    """The 1000 modes of a 1000-mass chain held 80 MB of float objects as lists; they are numpy arrays read as
    lists (Floats), and read as the very floats the lists held (tolist's), in JSON, pickles and numpy."""
    import json
    import pickle

    from vibcalc.numeric.mode_numbers import Floats
    from vibcalc.render.json import mode as mode_json

    system = asm.assembled_system(Mechanics(_chain(100)))
    mode = assembled_modes(system)[3]
    vector = system.stiffness @ np.asarray(mode.shape) - mode.omega**2 * system.mass_diagonal * np.asarray(mode.shape)
    assert np.max(np.abs(vector)) < 1e-9 * 400  # K φ = ω² M φ, checked on the numbers themselves
    for values in (mode.shape, mode.shape_mass_normalised, mode.initial_state):
        assert isinstance(values, Floats)
        as_list = list(values)
        assert all(type(x) is float for x in as_list) and values == as_list and as_list == values
        assert values[5] == as_list[5] and values[2:4] == as_list[2:4] and len(values) == len(as_list)
        assert pickle.loads(pickle.dumps(values)) == as_list
        assert np.array_equal(np.asarray(values), np.array(as_list)) and values + [1.0] == [*as_list, 1.0]
        assert json.dumps(as_list) == json.dumps([float(x) for x in np.asarray(values)])
    assert mode.initial_state == [*mode.shape, *([0.0] * 100)]
    assert json.loads(json.dumps(mode_json(mode, "rad/s")))["shape"] == list(mode.shape)


def test_the_sympy_matrices_of_an_uneven_chain_are_the_hand_built_numbers():
    """M and K as the report reads them (sympy Floats, each distinct number made once and shared) are the
    entries of the chain's matrices written out by hand: kᵢ + kᵢ₊₁ on the diagonal, −kᵢ₊₁ beside it."""
    n = 80
    text = (
        f"parameters: N = {n}, m = 2, k = 100\ncoordinates: x[1..N]\nfor i in 1..N: mass m*(1 + i/8) at x[i]\n"
        "spring k stretch x[1]\nfor i in 1..N-1: spring k*(1 + i/5) stretch x[i+1] - x[i]\nspring k/2 stretch -x[N]\n"
    )
    system = asm.assembled_system(Mechanics(load(text, "uneven.txt")))
    assert system is not None
    k = [100.0] + [20.0 * (5 + i) for i in range(1, n)] + [50.0]  # k (1 + i/5) exactly; spring i joins x[i], x[i+1]
    K = np.zeros((n, n))
    for j in range(n):
        K[j, j] = k[j] + k[j + 1]
        if j + 1 < n:
            K[j, j + 1] = K[j + 1, j] = -k[j + 1]
    masses = [2.0 * (1 + i / 8) for i in range(1, n + 1)]
    stiffness, mass = asm.sympy_matrix(system, "stiffness"), asm.sympy_matrix(system, "mass")
    assert stiffness.todok() == {(i, j): sp.Float(K[i, j]) for i, j in zip(*np.nonzero(K))}
    assert all(sp.srepr(v) == sp.srepr(sp.Float(K[i, j])) for (i, j), v in stiffness.todok().items())
    assert mass.todok() == {(j, j): sp.Float(masses[j]) for j in range(n)}
    assert asm.sympy_matrix(system, "zero").todok() == {}
