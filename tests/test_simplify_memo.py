"""The simplifications remembered by ``analysis.limits.attempt_simplify`` (shared with ``support.simplified``) are
what sympy's own call gives afresh, to the letter (srepr); a step over the limit is still not tried, a step that
did not finish is not remembered, and the bundled Mathieu file's repeated simplification runs once."""

from __future__ import annotations

import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vibcalc.analysis import limits
from vibcalc.analysis import support as su
from vibcalc.runtime.deadline import BEYOND_LIMITS, Deadline, Limits

x, y = sp.symbols("x y")
k, m, eps, W, t = sp.symbols("k m eps W t", positive=True)
ATOMS = (x, y, k, m, sp.sin(x), sp.cos(x), sp.cos(W * t), sp.sin(x + y), sp.sqrt(k * m), sp.Integer(2))


@st.composite
def expressions(draw):
    """Sums of products and quotients of symbols, sines and cosines and a root: the shapes the stages simplify
    (a stiffness k(1 + ε cos Ωt), a residual, a minor, a root's discriminant)."""
    terms = []
    for _ in range(draw(st.integers(1, 4))):
        factors = draw(st.lists(st.sampled_from(ATOMS), min_size=1, max_size=3))
        power = draw(st.sampled_from((1, 1, 2, -1)))
        terms.append(draw(st.sampled_from((1, -1, sp.Rational(1, 2), 3))) * sp.Mul(*factors) ** power)
    return sp.Add(*terms)


def _forget() -> None:
    limits.SIMPLIFIED.clear()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(expressions())
def test_a_remembered_simplification_is_sympys_afresh(expr):
    _forget()
    first = limits.attempt_simplify(Deadline(), expr)
    again = limits.attempt_simplify(Deadline(), expr)
    shared = su.simplified(expr, Deadline())
    assert first.ok and again.ok
    fresh = sp.simplify(expr)
    assert sp.srepr(first.value) == sp.srepr(fresh)
    assert sp.srepr(again.value) == sp.srepr(fresh)
    assert sp.srepr(shared) == sp.srepr(fresh)


def _counted_simplify(expr):
    _counted_simplify.calls += 1  # type: ignore[attr-defined]
    return sp.simplify(expr)


def test_the_second_ask_is_not_computed_and_the_limit_still_holds():
    _forget()
    _counted_simplify.calls = 0  # type: ignore[attr-defined]
    stiffness = eps * k * sp.cos(W * t) + k  # mathieu.txt's, asked for three times by the equilibrium tests
    for _ in range(3):
        value, ok = limits.attempt_simplify(Deadline(), stiffness, _counted_simplify)
        assert ok and value == sp.simplify(stiffness)
    assert _counted_simplify.calls == 1  # type: ignore[attr-defined]
    tight = Deadline(limits=Limits(simplify_ops=1))  # remembered, but now over the limit: not tried
    outcome = limits.attempt_simplify(tight, stiffness, _counted_simplify)
    assert not outcome.ok and outcome.reason == BEYOND_LIMITS
    assert _counted_simplify.calls == 1  # type: ignore[attr-defined]


def _failing(expr):
    _failing.calls += 1  # type: ignore[attr-defined]
    raise ValueError("sympy gave up")


def test_a_failed_simplification_is_not_remembered():
    _forget()
    _failing.calls = 0  # type: ignore[attr-defined]
    for _ in range(2):
        assert not limits.attempt_simplify(Deadline(), x + y, _failing).ok
    assert _failing.calls == 2  # type: ignore[attr-defined]
    assert su.simplified(x + y, Deadline(), _failing) == x + y


def test_a_lambda_with_values_is_not_remembered():
    _forget()
    scale = 2
    assert limits.attempt_simplify(Deadline(), x + x, lambda e: sp.simplify(e * scale)) == (4 * x, True)
    assert limits.SIMPLIFIED == {}
