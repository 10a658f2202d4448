"""Long sums built a term at a time (issue 26): with_term and SumMap build the very expression sympy
builds (the same tree), and a pendulum of unequal links read through them has the M, K and frequencies of
the hand-built matrices."""

import random

import numpy as np
import pytest
import sympy as sp

from vibcalc.lang.sums import SHORTEST, SumMap, with_term

x = sp.symbols("x1:40", real=True)
t = sp.Symbol("t")


def _term(rng: random.Random, i: int):
    """A term of the kinds a pendulum's points and energies hold, now and then one that merges."""
    base = rng.choice([sp.sin(x[i]), sp.cos(x[i]), x[i], x[i] ** 2, sp.sin(x[i] - x[i + 1]), sp.Symbol("l") * x[i]])
    coefficient = rng.choice([1, -1, 2, sp.Rational(3, 7), sp.Float(9.81), sp.Float(-0.7), sp.pi])
    return coefficient * base


@pytest.mark.parametrize("seed", range(40))
def test_with_term_is_sympys_sum(seed):
    rng = random.Random(seed)
    n = rng.randint(SHORTEST, 30)
    total = sp.Add(*[_term(rng, rng.randrange(35)) for _ in range(n)])
    if rng.random() < 0.3:
        total += rng.choice([sp.Integer(3), sp.Float(1.5), sp.Rational(-2, 3)])
    for _ in range(10):
        term = _term(rng, rng.randrange(38))
        if rng.random() < 0.1:  # the kinds left to sympy: a number, a sum, a power of a number
            term = rng.choice([sp.Integer(2), x[0] + x[1], sp.sqrt(2), sp.oo])
        expected = total + term
        got = with_term(total, term)
        assert sp.srepr(got) == sp.srepr(expected)
        total = expected


def test_with_term_leaves_the_unusual_to_sympy():
    total = sp.Add(*x[:12])
    A, B = sp.symbols("A B", commutative=False)
    for term in (A * B, sp.O(x[0]), sp.zoo, sp.nan, -x[3], 2 * x[3]):
        assert sp.srepr(with_term(total, term)) == sp.srepr(total + term)
    assert with_term(sp.Integer(0), x[0]) == x[0]


def _single(rng: random.Random):
    """A single term of the kinds a file's a ± b holds: coordinates (functions of time), parameters, numbers,
    products, powers and functions of them, now and then one that merges with the other or is left to sympy."""
    u = [sp.Function(f"u{i}")(t) for i in range(1, 5)]
    base = rng.choice([*u, *x[:4], sp.sin(u[0]), sp.cos(x[1]), u[1] ** 2, sp.Symbol("k") * u[2], u[0] * x[0]])
    coefficient = rng.choice([1, -1, 3, sp.Rational(-2, 5), sp.Float(0.25), sp.pi, sp.sqrt(2)])
    term = coefficient * base
    if rng.random() < 0.15:  # a number, a sum, a power of a number, an infinity, a non-commutative product
        term = rng.choice([sp.Integer(4), sp.Float(-1.5), u[0] + x[0], 2 ** x[1], sp.oo, sp.zoo, sp.nan, A * B])
    return term


A, B = sp.symbols("A B", commutative=False)


def _tree(e):
    """An expression's tree with its arguments in their stored order (srepr prints a sum's terms sorted)."""
    return (type(e), tuple(_tree(a) for a in e.args)) if e.args else sp.srepr(e)


@pytest.mark.parametrize("seed", range(30))
def test_two_single_terms_make_sympys_sum(seed):
    """a + b and a - b of two single terms (not sums): with_term's pair is sympy's Add(a, b), Add(a, -b)."""
    rng = random.Random(seed)
    for _ in range(40):
        a, b = _single(rng), _single(rng)
        assert _tree(with_term(a, b)) == _tree(a + b)
        assert _tree(with_term(a, -b)) == _tree(a - b)


def test_a_chains_stretches_are_sympys():
    """x[i+1] - x[i] of a chain's coordinates, and the same read from a file: sympy's own differences."""
    from vibcalc.lang.build import load

    text = "coordinates: x[1..7]\nparameters: m = 1, k = 4\nfor i in 1..7: mass m at x[i]\n"
    text += "spring k stretch x[1]\nfor i in 1..6: spring k stretch x[i+1] - x[i]\nspring k stretch x[5] + 2*x[3]\n"
    problem = load(text)
    coordinate = {c.name: c.symbol for c in problem.coordinates}
    springs = [e.stretch for e in problem.elements if getattr(e, "stretch", None) is not None]
    expected = [coordinate["x1"]]
    expected += [coordinate[f"x{i + 1}"] - coordinate[f"x{i}"] for i in range(1, 7)]
    expected.append(coordinate["x5"] + 2 * coordinate["x3"])
    assert [_tree(s) for s in springs] == [_tree(e) for e in expected]


def test_a_sum_map_maps_term_by_term_as_sympy_does():
    theta = [sp.Function(f"theta{i}")(t) for i in range(1, 30)]
    l, g = sp.symbols("l g")
    points = [sp.Add(*[l * sp.sin(th) for th in theta[: i + 1]]) for i in range(29)]
    plain = {th: sp.Symbol(str(th.func), real=True) for th in theta}
    rename = SumMap(lambda term: term.xreplace(plain))
    negate = SumMap(lambda term: -term)
    value = SumMap(lambda term: term.xreplace({l: sp.Float(0.7), g: sp.Float(9.81)}))
    for point in points:
        assert sp.srepr(rename(point)) == sp.srepr(point.xreplace(plain))
        assert sp.srepr(negate(point)) == sp.srepr(-point)
        assert sp.srepr(value(point)) == sp.srepr(point.xreplace({l: sp.Float(0.7)}))
    assert negate(x[0]) == -x[0]


def _unequal_pendulum(masses, lengths, g=9.81):
    """An N-link pendulum written link by link, each link its own mass and length (numbers in place)."""
    n = len(masses)
    lines = [
        "title: unequal links",
        "coordinates: " + ", ".join(f"theta{i}" for i in range(1, n + 1)),
        f"gravity {g}",
    ]
    above = "O"
    for i, (mi, li) in enumerate(zip(masses, lengths), start=1):
        lines.append(f"point P{i} = {above} + ({li}*sin(theta{i}), -{li}*cos(theta{i}))")
        lines.append(f"mass {mi} at P{i}")
        above = f"P{i}"
    return "\n".join(lines) + "\n"


def test_an_unequal_pendulum_has_the_hand_built_matrices():
    """M_ij = Σ_{k ≥ max(i,j)} m_k l_i l_j and K = diag(g l_i Σ_{k ≥ i} m_k), built with numpy: an
    independent truth, at a size where the points are long sums (every shortcut of sums.py is on the way)."""
    from scipy.linalg import eigh

    from vibcalc.analysis import Analysis
    from vibcalc.analysis.support import to_numpy
    from vibcalc.lang.build import load
    from vibcalc.mechanics import Mechanics

    rng = random.Random(7)
    n = 3 * SHORTEST
    masses = [round(rng.uniform(0.5, 2.0), 3) for _ in range(n)]
    lengths = [round(rng.uniform(0.3, 1.5), 3) for _ in range(n)]
    analysis = Analysis(Mechanics(load(_unequal_pendulum(masses, lengths), "unequal")))
    m, l = np.array(masses), np.array(lengths)
    below = np.cumsum(m[::-1])[::-1]  # Σ_{k ≥ i} m_k
    M = np.array([[below[max(i, j)] * l[i] * l[j] for j in range(n)] for i in range(n)])
    K = np.diag(9.81 * l * below)
    got_M = to_numpy(analysis.mass_matrix, analysis.values)
    got_K = to_numpy(analysis.stiffness_matrix, analysis.values)
    assert np.allclose(got_M, M, rtol=1e-12, atol=1e-12)
    assert np.allclose(got_K, K, rtol=1e-12, atol=1e-12)
    omega = sorted(md.omega for md in analysis.modes)
    assert np.allclose(omega, np.sqrt(eigh(K, M, eigvals_only=True)), rtol=1e-9)


@pytest.mark.parametrize(
    "values",
    [
        {"m": sp.Float(1.5), "g": sp.Float(9.81), "l": sp.Float(0.7)},  # a float times a sum: sympy distributes
        {"m": sp.Rational(3, 2), "g": sp.Integer(2), "l": sp.Integer(1)},  # a rational: its 2-argument rule
        {"m": sp.Integer(1), "g": sp.Integer(1), "l": sp.Integer(1)},  # a coefficient of 1: the sum itself
    ],
)
def test_a_number_times_a_long_sum_is_rewritten_as_xreplace_does(values):
    """m g y of each mass, its values given (analysis.rewrite's scaled sums): the same tree as xreplace's."""
    from vibcalc.analysis.rewrite import shared_xreplace

    theta = [sp.Function(f"theta{i}")(t) for i in range(1, 26)]
    m, g, l = sp.symbols("m g l")
    heights = [sp.Add(*[-l * sp.cos(th) for th in theta[: i + 1]]) for i in range(25)]
    rule = {sp.Symbol(k): v for k, v in values.items()}
    plain = {th: sp.Symbol(str(th.func), real=True) for th in theta}
    by_position, by_value = {}, {}
    for y in heights:
        energy = -m * g * y
        first = shared_xreplace(energy, plain, by_position)
        assert sp.srepr(first) == sp.srepr(energy.xreplace(plain))
        second = shared_xreplace(first, rule, by_value)
        assert sp.srepr(second) == sp.srepr(first.xreplace(rule))


def test_a_function_of_time_is_an_ordinary_term():
    """An undefined function's class is made at run time and has no module (``u9(t)``, a chain's coordinate):
    test_modes_subset's dense chain stopped with an AttributeError in _ordinary."""
    u = [sp.Function(f"u{i}")(t) for i in range(1, 20)]
    total = sp.Add(*u[:15])
    for term in (u[15], 3 * u[16], sp.cos(u[17]) * u[18]):
        assert sp.srepr(with_term(total, term)) == sp.srepr(total + term)
        total = total + term
