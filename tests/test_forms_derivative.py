"""The structural derivative of mechanics.derivatives gives exactly sympy's ``diff`` (the same expression tree)."""

import pytest
import sympy as sp

from vibcalc.mechanics.derivatives import derivative as _derivative
from vibcalc.mechanics.derivatives import sparse_derivatives

x, y, z = sp.symbols("x y z", real=True)
k, l, m = sp.symbols("k l m", positive=True)

EXPRESSIONS = [
    k * (x - y) ** 2 / 2,
    sp.Rational(1, 2) * k * (x - y) ** 2,
    l * sp.sin(x) * sp.cos(y - x),
    m * (l * sp.cos(x) + l * sp.cos(y)) ** 2 / 2,
    sp.Float(9.81) * m * l * (1 - sp.cos(x)),
    sp.Float(0.5) * (x - sp.Float(2.5) * y) ** 2 * k,
    x * sp.sin(x) * y,
    (x**2 + y) ** sp.Rational(3, 2),
    sp.sqrt(x**2 + y**2),
    x / (1 + y**2),
    sp.exp(x) * y,
    sp.sin(2 * x) ** 2,
    sp.Float(1.3) * x + sp.Float(2.7) * x * y + sp.Float(0.1) * x**3,
    sp.cos(x - y) * sp.sin(x + y) * sp.Float(1.1),
    x**y,
    sp.zoo * x + y,
]


@pytest.mark.parametrize("expr", EXPRESSIONS, ids=str)
@pytest.mark.parametrize("finite", [False, True])
def test_derivative_is_sympys_diff(expr, finite):
    for s in (x, y, z):
        if finite and expr.has(sp.zoo):
            continue
        assert sp.srepr(_derivative(expr, s, {}, finite)) == sp.srepr(expr.diff(s))


def test_sparse_derivatives_are_the_gradient():
    expr = sp.Add(*EXPRESSIONS[:-1])
    index = {x: 0, y: 1, z: 2}
    parts = sparse_derivatives(expr, index)
    assert set(parts) == {0, 1}
    for s, i in index.items():
        assert sp.expand(parts.get(i, 0) - expr.diff(s)) == 0


def test_exact_mass_matrix_is_the_sum_of_rationals():
    import random

    from vibcalc.analysis.forms import exact_mass_matrix

    rng = random.Random(7)
    for _ in range(100):
        n = rng.randint(1, 5)
        rows = []
        for _ in range(rng.randint(0, 7)):
            w = sp.Rational(rng.randint(-3, 5), rng.choice([1, 1, 2, 3, 7]))
            picked = sorted(rng.sample(range(n), rng.randint(0, n)))
            rows.append(
                (w, [(i, sp.Rational(rng.randint(1, 5) * rng.choice([-1, 1]), rng.choice([1, 2, 9]))) for i in picked])
            )
        expected = sp.zeros(n, n)
        for w, nz in rows:
            for i, ri in nz:
                for j, rj in nz:
                    expected[i, j] += w * ri * rj
        got = exact_mass_matrix(n, rows)
        assert got == expected
        assert all(sp.srepr(a) == sp.srepr(b) for a, b in zip(got, expected))
