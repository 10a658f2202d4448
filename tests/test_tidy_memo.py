"""tidy's remembered trig simplification gives what simplifying afresh gives, and tidy's result is the one the
former tidy (count_ops of every coefficient, every simplification run) gave, equal in value to its input."""

from __future__ import annotations

import random
import sys

import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vibcalc.mechanics.tidy  # noqa: F401  (the module; the package exports its function under the same name)
from vibcalc.runtime.deadline import unlimited

tidy_module = sys.modules["vibcalc.mechanics.tidy"]
t = sp.Symbol("t")
m, k = sp.symbols("m k", positive=True)
a, b, c = (sp.Function(n)(t) for n in ("a", "b", "c"))
ANGLES = (a, b, c, a - b, b - c, a + b)
FACTORS = (sp.Integer(1), sp.Integer(2), sp.Rational(1, 2), m, k, m * k)


@st.composite
def coefficients(draw):
    """A sum of a few products of sines and cosines of the coordinates (what |v|² of linked bodies holds)."""
    terms = []
    for _ in range(draw(st.integers(1, 4))):
        term = draw(st.sampled_from(FACTORS)) * draw(st.sampled_from((1, -1)))
        for _ in range(draw(st.integers(0, 2))):
            trig = draw(st.sampled_from((sp.sin, sp.cos)))
            term *= trig(draw(st.sampled_from(ANGLES))) ** draw(st.integers(1, 2))
        terms.append(term)
    return sp.Add(*terms)


@st.composite
def expressions(draw):
    """Coefficients times velocity and acceleration monomials."""
    motion = (a.diff(t), b.diff(t), a.diff(t) ** 2, a.diff(t) * b.diff(t), a.diff(t, 2), sp.Integer(1))
    return sp.Add(*[draw(coefficients()) * draw(st.sampled_from(motion)) for _ in range(draw(st.integers(1, 3)))])


SLOW = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SLOW
@given(coefficients())
def test_remembered_simplification_is_the_fresh_one(coefficient):
    fresh = tidy_module._simplify_trig.__wrapped__(coefficient)
    assert tidy_module._simplify_trig(coefficient) == fresh
    assert tidy_module._simplify_trig(coefficient) == fresh  # asked again: from the memo


def _former_tidy(expr):
    """vibcalc 727b99e's tidy: count_ops of every coefficient, the simplification run each time."""
    deadline = unlimited()
    groups: dict = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        motion, rest = [], []
        for factor in sp.Mul.make_args(term):
            base = factor.base if factor.is_Pow else factor
            (motion if isinstance(base, sp.Derivative) else rest).append(factor)
        groups.setdefault(sp.Mul(*motion), []).append(sp.Mul(*rest))
    left = deadline.limits.tidy_total_ops
    pieces = []
    for monomial in sorted(groups, key=tidy_module._motion_order):
        coefficient = sp.Add(*groups[monomial])
        size = coefficient.count_ops()
        if coefficient.has(sp.sin, sp.cos) and size <= min(deadline.limits.tidy_ops, left):
            left -= size
            simplified = tidy_module._simplify_trig.__wrapped__(coefficient)
            if simplified.count_ops() <= size:
                coefficient = simplified
        pieces.append(coefficient * monomial)
    return sp.Add(*pieces)


@SLOW
@given(expressions(), st.randoms(use_true_random=False))
def test_tidy_is_the_former_tidy_and_keeps_the_value(expr, rng: random.Random):
    tidied = tidy_module.tidy(expr)
    assert tidied == _former_tidy(expr)
    symbols = {x: sp.Dummy() for x in (a.diff(t, 2), a.diff(t), b.diff(t))}
    plain = {f: sp.Dummy() for f in (a, b, c)}
    difference = (tidied - expr).xreplace(symbols).xreplace(plain)
    point = {s: rng.uniform(-2, 2) for s in difference.free_symbols}
    assert abs(complex(difference.evalf(subs=point))) < 1e-9
