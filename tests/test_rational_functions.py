"""Rational functions of symbols (``analysis/rational``): a nonzero one is shown nonzero at one point, and an
exact test that only asks whether ``sympy.simplify`` makes it 0 (whether M is singular at an equilibrium) is
answered without the simplification, as sympy's own simplification answers it."""

from __future__ import annotations

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.analysis.equilibria.classify import simplifies_to_zero
from vibcalc.analysis.rational import is_rational_function, nonzero_rational_function

_SYMBOLS = (
    sp.Symbol("m", positive=True),
    sp.Symbol("k", positive=True),
    sp.Symbol("l0", positive=True),
    sp.Symbol("g", positive=True),
    sp.Symbol("x", real=True),
    sp.Symbol("n", integer=True),
    sp.Symbol("c"),
)
_LEAVES = st.one_of(
    st.sampled_from(_SYMBOLS),
    st.fractions(min_value=-3, max_value=3, max_denominator=4).map(sp.Rational),
)


def _combined(children: st.SearchStrategy) -> st.SearchStrategy:
    pairs = st.tuples(children, children)
    return st.one_of(
        pairs.map(lambda p: p[0] + p[1]),
        pairs.map(lambda p: p[0] * p[1]),
        pairs.map(lambda p: p[0] - p[1]),
        st.tuples(children, st.integers(-2, 3)).map(lambda p: p[0] ** p[1] if p[0] != 0 or p[1] > 0 else p[0]),
    )


_RATIONAL_FUNCTIONS = st.recursive(_LEAVES, _combined, max_leaves=8)


def _simplify(expr: sp.Expr) -> tuple[sp.Expr, bool]:
    return sp.simplify(expr), True


@settings(max_examples=200, deadline=None)  # sympy's simplify of a rational function: 5-100 ms
@given(_RATIONAL_FUNCTIONS, _RATIONAL_FUNCTIONS, st.booleans())
def test_a_rational_function_shown_nonzero_is_never_simplified_to_zero(p, q, cancelled):
    """Shown nonzero at the fixed point means ``sympy.simplify`` does not give 0; ``simplifies_to_zero``
    answers as ``sympy.simplify(e) == 0`` does, also for the zeros written the long way (p·q − expand(p·q))
    and for det of a 2 × 2 matrix of them (the mass matrix at an equilibrium)."""
    for expr in (p, p * q - sp.expand(p * q) if cancelled else p - q, sp.Matrix([[p, q], [q, p]]).det()):
        if expr.has(sp.zoo, sp.nan):
            continue
        assert is_rational_function(expr)
        zero = sp.simplify(expr) == 0
        if nonzero_rational_function(expr):
            assert not zero
        assert simplifies_to_zero(expr, _simplify) == zero


def test_what_is_not_a_rational_function_is_simplified():
    """√2, sin and a float are no rational functions over Q: simplify decides (sin²x + cos²x − 1 is 0)."""
    x = sp.Symbol("x", real=True)
    assert not is_rational_function(x + sp.sqrt(2))
    assert not is_rational_function(sp.sin(x))
    assert not is_rational_function(sp.Float(0.5) * x)
    assert not nonzero_rational_function(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1)
    assert simplifies_to_zero(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1, _simplify)
    assert not simplifies_to_zero(sp.sin(x) ** 2 + sp.cos(x) ** 2, _simplify)


def test_a_zero_at_the_point_or_a_pole_there_shows_nothing():
    """The point is fixed (3/2 for the first symbol, 5/3 for the second, ...): a function that vanishes or
    has a pole there is not shown nonzero, and simplify decides instead."""
    a, b = sp.symbols("a b")
    assert not nonzero_rational_function(2 * a - 3)  # a = 3/2
    assert not nonzero_rational_function(1 / (3 * b - 5) + a)  # a pole at b = 5/3
    assert nonzero_rational_function(2 * a - 3 + b)
    assert not simplifies_to_zero(2 * a - 3, _simplify)
