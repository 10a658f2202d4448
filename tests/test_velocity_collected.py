"""lang/velocity's collection of a row by its velocities: a coefficient trigsimp returns as it is
(``left_by_trigsimp``) is returned without calling trigsimp, and a large row's coefficients by substitution are
built in one walk; each is what sympy's route (trigsimp, one ``xreplace`` per velocity) gives, to the letter."""

from __future__ import annotations

import operator

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.lang import left_as_is, velocity
from vibcalc.lang.substitution import each_velocity_alone

t = sp.Symbol("t")
psi, theta, phi = (sp.Function(name)(t) for name in ("psi", "theta", "phi"))
r, rR = sp.symbols("r rR", positive=True)
b = sp.Symbol("b")
_RESTS = (sp.Integer(1), sp.Integer(-1), -r, r, -rR, rR / 2, sp.Rational(-3, 2) * r * rR, b * r, r**2, -b / r)
_ANGLES = (psi, theta, phi, b, 2 * psi, -theta, b * t)


def _old_route(coefficient):
    """The coefficient's tidy before the shortcut: trigsimp of its common factors taken out."""
    return sp.trigsimp(sp.factor_terms(coefficient))


@settings(max_examples=150, deadline=None)  # sympy's trigsimp of the example: 3-60 ms
@given(
    st.sampled_from(_RESTS),
    st.lists(
        st.tuples(st.sampled_from((sp.sin, sp.cos)), st.sampled_from(_ANGLES), st.integers(1, 3)),
        min_size=1,
        max_size=3,
    ),
    st.sampled_from((sp.Integer(0), r, -rR * sp.cos(psi))),
)
def test_a_coefficient_the_shortcut_takes_is_trigsimps(rest, factors, beside):
    """Products of sines and cosines of coordinates and symbols (powers 1-3) times a plain monomial, alone or
    beside another term: where ``left_by_trigsimp`` takes the factored coefficient, sympy's trigsimp of it is
    the coefficient itself (srepr), and ``_tidied`` gives what trigsimp gives either way."""
    coefficient = sp.expand(rest * sp.Mul(*[f(angle) ** p for f, angle, p in factors]) + beside)
    if sp.count_ops(coefficient) > velocity._TRIGSIMP_OPERATIONS or velocity.pythagorean_zero(coefficient):
        return
    factored = sp.factor_terms(coefficient)
    if left_as_is.left_by_trigsimp(factored):
        assert sp.srepr(sp.trigsimp(factored)) == sp.srepr(factored)
    assert sp.srepr(velocity._tidied(coefficient)) == sp.srepr(_old_route(coefficient))


@pytest.mark.parametrize("name", ["rolling-disc", "whipple-bicycle", "chaplygin-sleigh"])
def test_every_coefficient_of_the_bundled_rows_is_tidied_as_before(name, monkeypatch):
    """Every coefficient the rolling, knife and velocity rows of the bundled file tidy is what the route before
    the shortcut gives (sympy's trigsimp afresh, srepr); the rolling files have coefficients the shortcut takes."""
    from conftest import PROBLEMS_DIR, load

    seen, taken = [], []

    def recording(expr):
        took = left_as_is.left_by_trigsimp(expr)
        (taken if took else seen).append(expr)
        return took

    tidied = []
    original = velocity._tidied

    def recorded(coefficient):
        found = original(coefficient)
        tidied.append((coefficient, found))
        return found

    monkeypatch.setattr(velocity, "left_by_trigsimp", recording)
    monkeypatch.setattr(velocity, "_tidied", recorded)
    monkeypatch.setattr(velocity, "_COLLECTED", {})
    load(PROBLEMS_DIR / f"{name}.txt")
    for coefficient, found in tidied:
        assert sp.srepr(found) == sp.srepr(_old_route(coefficient)) or (
            found == 0 and velocity.pythagorean_zero(coefficient)
        )
    if name != "chaplygin-sleigh":
        assert taken, f"{name}: no coefficient the shortcut takes"


_q = [sp.Function(name)(t) for name in ("x", "y", "psi")]
_RATES = [c.diff(t) for c in _q]
_LEAVES = [*_q, *_RATES, *_RATES, r, rR, b, t, sp.Integer(2), sp.Rational(-1, 3), sp.Float(0.25)]


_BUILDERS = (
    operator.add,
    operator.sub,
    operator.mul,
    lambda p, q: p / (q + 3),
    lambda p, _: p**2,
    lambda p, _: p ** sp.Rational(1, 2),
    lambda p, _: sp.sin(p),
    lambda p, _: sp.cos(p),
)


def _combine(children):
    return st.tuples(st.sampled_from(_BUILDERS), children, children).map(lambda f: f[0](f[1], f[2]))


@settings(max_examples=300, deadline=None)
@given(st.recursive(st.sampled_from(_LEAVES), _combine, max_leaves=14))
def test_each_velocity_alone_is_xreplace_to_the_letter(expr):
    """The row at rest and with each velocity 1 (the others 0), built in one walk, are what sympy's
    ``xreplace`` gives for each substitution (srepr), for any tree of sums, products, quotients, powers, sines
    and cosines of coordinates, their rates, symbols and numbers (a rate inside a sine or a square too)."""
    velocities = sorted(expr.atoms(sp.Derivative), key=str)
    at_rest = {v: sp.Integer(0) for v in velocities}
    rest, alone = each_velocity_alone(expr, velocities)
    assert sp.srepr(rest) == sp.srepr(expr.xreplace(at_rest))
    for v, found in zip(velocities, alone, strict=True):
        assert sp.srepr(found) == sp.srepr(expr.xreplace({**at_rest, v: sp.Integer(1)}))


def test_the_bicycles_large_rows_are_collected_as_by_xreplace(monkeypatch):
    """Every row of the bundled bicycle collected by substitution (over 400 operations) is what one
    ``xreplace`` per velocity makes of it (srepr), and the bicycle has such rows."""
    from conftest import PROBLEMS_DIR, load

    from vibcalc.lang.operations import count_operations

    large = []
    original = velocity._collected_now

    def recorded(row):
        found = original(row)
        if count_operations(row) > velocity._EXPANDED_OPERATIONS:
            large.append((row, found))
        return found

    monkeypatch.setattr(velocity, "_collected_now", recorded)
    monkeypatch.setattr(velocity, "_COLLECTED", {})
    load(PROBLEMS_DIR / "whipple-bicycle.txt")
    assert large, "the bicycle has no row collected by substitution"
    for row, found in large:
        velocities = sorted(row.atoms(sp.Derivative), key=str)
        at_rest = {v: sp.Integer(0) for v in velocities}
        rest = row.xreplace(at_rest)
        before = sum(((row.xreplace({**at_rest, v: sp.Integer(1)}) - rest) * v for v in velocities), sp.expand(rest))
        assert sp.srepr(found) == sp.srepr(before)
