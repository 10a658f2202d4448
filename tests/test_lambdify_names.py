"""The code :func:`~vibcalc.analysis.support.lambdify_numeric` writes for Dummy arguments is sympy's own
lambdify code, and it does not depend on sympy's process-wide Dummy counter.

sympy's lambdify renames Dummy arguments to new Dummies named by the counter (``_Dummy_99``), and it
prints a sum's terms and a product's factors in the order of those names: where the counter crosses a
power of ten inside one call (``Dummy_100`` sorts before ``Dummy_99``), the same expression is printed in
another order, so its roundings follow what ran before in the process. vibcalc names the arguments itself,
in the order lambdify gives them; the truth for "the same code" is sympy's own lambdify at a counter that
crosses no power of ten.
"""

from __future__ import annotations

import inspect
import re

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.analysis.support import lambdify_numeric, numeric_modules


def _counter_before_a_power_of_ten(ahead: int) -> None:
    """Move sympy's Dummy counter (only ever forward: a Dummy made twice with one index would equal
    another) to ``ahead`` short of the next power of ten."""
    count = sp.Dummy._count + 1000
    sp.Dummy._count = 10 ** len(str(count)) - ahead


def _counter_far_from_a_power_of_ten() -> int:
    """Move the counter forward to where the next 100 Dummies keep the number of digits; its value."""
    count = sp.Dummy._count + 10
    if len(str(count + 100)) != len(str(count)):
        count = 10 ** len(str(count + 100))
    sp.Dummy._count = count
    return count


def _normalized(function, first: int, count: int, later: int | None = None) -> str:
    """The function's source with its Dummy names written by their place: ``_Dummy_<first + k>`` as
    ``_arg<k>`` for the ``count`` arguments, ``_Dummy_<later + k>`` as ``_made<k>`` after them (the outer
    argument of a nested list, which lambdify names from the counter either way)."""
    source = inspect.getsource(function)
    later = first if later is None else later

    def name(match: re.Match) -> str:
        k = int(match.group(2)) - first
        return match.group(1) + (f"arg{k}" if 0 <= k < count else f"made{int(match.group(2)) - later}")

    return re.sub(r"\b(_?)Dummy_(\d+)", name, source)


def _same_code(args: list, expressions, nested: bool = True) -> None:
    """lambdify_numeric writes sympy's lambdify's code (its Dummy names mapped), and both move the counter
    by as much."""
    given_args = [args] if nested else args
    first = _counter_far_from_a_power_of_ten()
    theirs = sp.lambdify(given_args, expressions, modules=numeric_modules(), docstring_limit=0)
    made = sp.Dummy._count - first
    start = _counter_far_from_a_power_of_ten()
    ours = lambdify_numeric(given_args, expressions, modules=numeric_modules(), docstring_limit=0)
    assert sp.Dummy._count - start == made
    assert _normalized(ours, 0, len(args), start) == _normalized(theirs, first, len(args))


UNKNOWNS = [sp.Dummy(f"u{i}") for i in range(12)]

coefficients = st.one_of(
    st.integers(-5, 5).map(sp.Integer),
    st.fractions(min_value=-10, max_value=10, max_denominator=7).map(lambda f: sp.Rational(f.numerator, f.denominator)),
    st.floats(-10, 10, allow_nan=False).map(sp.Float),
)


@st.composite
def static_equations(draw):
    """Sums of products of the shapes the static equations hold: powers, sin, cos, sqrt of unknowns."""
    n = draw(st.integers(1, 12))
    u = UNKNOWNS[:n]
    atom = st.sampled_from(u)
    factor = st.one_of(
        atom,
        st.builds(lambda x, p: x**p, atom, st.integers(2, 3)),
        st.builds(sp.sin, atom),
        st.builds(sp.cos, atom),
        st.builds(lambda x, y: sp.sin(x - y), atom, atom),
        st.builds(lambda x: sp.sqrt(1 + x**2), atom),
    )
    term = st.builds(lambda c, fs: c * sp.Mul(*fs), coefficients, st.lists(factor, min_size=1, max_size=3))
    equation = st.builds(lambda ts: sp.Add(*ts), st.lists(term, min_size=1, max_size=6))
    return u, draw(st.lists(equation, min_size=1, max_size=4))


@settings(max_examples=150, deadline=None)
@given(static_equations())
def test_the_code_is_lambdifys_own_for_a_list(case):
    u, equations = case
    _same_code(u, equations)


@settings(max_examples=60, deadline=None)
@given(static_equations())
def test_the_code_is_lambdifys_own_for_one_expression_and_flat_arguments(case):
    u, equations = case
    _same_code(u, equations[0], nested=False)


def test_an_atom_that_sorts_between_a_dummy_and_a_symbol_keeps_lambdifys_renaming():
    """pi, E and I sort after a Dummy and before a Symbol: lambdify renames as before, the same code."""
    u = UNKNOWNS[:3]
    _same_code(u, [u[0] * sp.pi + u[1] * sp.E + u[2] ** 2, sp.sin(u[2] + sp.pi / 4) - u[0]])


def test_the_code_does_not_follow_the_counter():
    """At a counter whose next Dummies cross a power of ten, sympy's lambdify prints u0 - 2*u1 as
    -2*u1 + u0 elsewhere; lambdify_numeric writes the same code at both counters, the same bits."""
    import numpy as np

    u = UNKNOWNS[:3]
    equations = [u[0] - 2 * u[1], sp.Rational(1, 3) * u[0] + u[1] * u[2] + sp.Float(0.1) * u[2]]
    sources, theirs, values = set(), set(), set()
    for ahead in (1, 2, 3, None):
        if ahead is None:
            first = _counter_far_from_a_power_of_ten()
        else:
            _counter_before_a_power_of_ten(ahead)
            first = sp.Dummy._count
        theirs.add(_normalized(sp.lambdify([u], equations, docstring_limit=0), first, len(u)))
        start = sp.Dummy._count
        ours = lambdify_numeric([u], equations, docstring_limit=0)
        sources.add(_normalized(ours, 0, len(u), start))
        values.add(np.asarray(ours([0.7, 1.3, 2.9])).tobytes())
    assert len(theirs) > 1  # the premise: sympy's code follows the counter
    assert len(sources) == 1
    assert len(values) == 1
