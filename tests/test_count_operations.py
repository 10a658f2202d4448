"""The operation count (lang/operations.count_operations) is sympy.count_ops' number: over random expressions of
every shape count_ops treats apart (signs, quotients, rationals, powers, e, functions, derivatives, Min/Max), and
over every coefficient tidy counts in the equations of random pendulums and spring chains."""

from __future__ import annotations

import sys

import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vibcalc.mechanics.tidy  # noqa: F401  (the module; the package exports its function under the same name)
from vibcalc.lang.build import load
from vibcalc.lang.operations import count_operations
from vibcalc.mechanics import Mechanics

tidy_module = sys.modules["vibcalc.mechanics.tidy"]

t, x = sp.symbols("t x")
m, k = sp.symbols("m k", positive=True)
q = sp.Function("q")(t)
LEAVES = [
    x,
    m,
    k,
    q,
    q.diff(t),
    q.diff(t, 2),
    sp.Integer(1),
    sp.Integer(-1),
    sp.Integer(3),
    sp.Rational(-2, 5),
    sp.Rational(1, 2),
    sp.E,
    sp.pi,
]


def _combine(children):
    pair = st.tuples(children, children)
    return st.one_of(
        pair.map(lambda p: p[0] + p[1]),
        pair.map(lambda p: p[0] - p[1]),
        pair.map(lambda p: p[0] * p[1]),
        pair.map(lambda p: p[0] / p[1]),
        children.map(lambda e: -e),
        st.tuples(children, st.sampled_from([-2, -1, sp.Rational(1, 2), 2, 3])).map(lambda p: p[0] ** p[1]),
        children.map(sp.sin),
        children.map(sp.cos),
        children.map(sp.exp),
        children.map(lambda e: sp.Function("f")(e)),
        pair.map(lambda p: sp.Max(p[0], p[1])),
        children.map(lambda e: sp.Derivative(e * sp.Function("u")(x, t), x)),
    )


EXPRESSIONS = st.recursive(st.sampled_from(LEAVES), _combine, max_leaves=10)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(EXPRESSIONS)
def test_the_count_is_sympys(expr):
    assert count_operations(expr) == sp.count_ops(expr)
    assert count_operations(sp.expand(expr)) == sp.count_ops(sp.expand(expr))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(EXPRESSIONS, st.integers(0, 30))
def test_a_count_stopped_above_a_bound_decides_as_sympys(expr, bound):
    """With ``above``, the count is sympy's where sympy's is at most the bound, and over the bound where
    sympy's is: the decision ``count_ops(expr) > bound`` is sympy's either way."""
    found, whole = count_operations(expr, above=bound), sp.count_ops(expr)
    assert (found > bound) == (whole > bound)
    if whole <= bound:
        assert found == whole


def test_a_relation_or_a_list_is_sympys_own_count():
    assert count_operations(sp.Eq(x + 1, m * k)) == sp.count_ops(sp.Eq(x + 1, m * k))
    assert count_operations(sp.Integer(0)) == 0


def _pendulum(lengths: list) -> str:
    """A chain of len(lengths) links of those lengths (symbols or numbers), point masses at the joints."""
    n = len(lengths)
    lines = [f"coordinates: {', '.join(f'theta{i}' for i in range(1, n + 1))}", "parameters: m, l, g"]
    for i, length in enumerate(lengths, start=1):
        above = "O" if i == 1 else f"P{i - 1}"
        lines += [f"point P{i} = {above} + ({length}*sin(theta{i}), -{length}*cos(theta{i}))", f"mass m at P{i}"]
    return "\n".join([*lines, "gravity g"]) + "\n"


def _chain(masses: int) -> str:
    names = [f"x{i}" for i in range(1, masses + 1)]
    lines = [f"coordinates: {', '.join(names)}", "parameters: m, k"] + [f"mass m at {n}" for n in names]
    lines += ["spring k stretch x1"] + [f"spring k stretch {b} - {a}" for a, b in zip(names, names[1:])]
    return "\n".join(lines) + "\n"


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(["l", "2*l", "1", "3"]), min_size=1, max_size=3), st.integers(1, 3))
def test_every_coefficient_tidy_counts_in_pendulums_and_chains_is_counted_as_sympy_does(lengths, masses):
    seen: list = []
    original = tidy_module._operations

    def recording(coefficient):
        seen.append(coefficient)
        return original(coefficient)

    tidy_module._operations = recording
    try:
        for text in (_pendulum(lengths), _chain(masses)):
            assert Mechanics(load(text)).equations_of_motion
    finally:
        tidy_module._operations = original
    assert seen  # a pendulum's coefficients hold trig: counted
    for coefficient in seen:
        assert count_operations(coefficient) == sp.count_ops(coefficient)
