"""vibcalc.brent against scipy's own ``brentq`` (the C routine): the same root to the bit, on random
brackets of random functions and on the continuous members' frequency equations, and the same errors."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq as scipy_brentq

from vibcalc.analysis.continuum import elastic, exact, timoshenko
from vibcalc.brent import brent, brentq

EPS4 = 4 * 2.220446049250313e-16


def _same(f, a, b, xtol, rtol, maxiter=100):
    """Both routines on the same call: the same float, or the same error and message."""
    try:
        theirs = scipy_brentq(f, a, b, xtol=xtol, rtol=rtol, maxiter=maxiter)
    except (ValueError, RuntimeError) as error:
        with pytest.raises(type(error)) as ours:
            brentq(f, a, b, xtol, rtol, maxiter)
        assert str(ours.value) == str(error)
        return
    mine = brentq(f, a, b, xtol, rtol, maxiter)
    assert mine.hex() == float(theirs).hex()


finite = st.floats(-50, 50, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(
    roots=st.lists(finite, min_size=1, max_size=5),
    wiggle=st.floats(0, 3),
    a=finite,
    width=st.floats(1e-6, 100),
    tolerance=st.sampled_from([(1e-15, 1e-15), (EPS4, EPS4), (1e-12, 1e-10), (2e-12, 8.9e-16), (1e-3, 1e-6)]),
    maxiter=st.sampled_from([3, 10, 100, 200]),
)
def test_random_brackets_give_scipys_root_to_the_bit(roots, wiggle, a, width, tolerance, maxiter):
    """A polynomial with the drawn roots plus a sine wiggle: every bracket, with or without a sign change,
    and every iteration cap (scipy's RuntimeError after too few steps, its ValueError without a change)."""

    def f(x: float) -> float:
        p = 1.0
        for r in roots:
            p *= x - r
        return p + wiggle * math.sin(3 * x)

    _same(f, a, a + width, *tolerance, maxiter=maxiter)


def test_the_errors_are_scipys():
    _same(lambda x: x * x + 1, -1.0, 2.0, 1e-12, 1e-12)  # no sign change
    _same(lambda x: math.nan if x > 0.5 else x - 0.7, 0.0, 1.0, 1e-12, 1e-12)  # NaN on the way
    _same(math.cos, 0.0, 3.0, 1e-12, 1e-16)  # rtol below 4 ε
    _same(math.cos, 0.0, 3.0, 0.0, 1e-12)  # xtol not positive
    _same(math.cos, 0.0, 3.0, 1e-15, 1e-15, maxiter=2)  # not converged
    assert brentq(lambda x: x - 1.0, 1.0, 2.0, 1e-15, 1e-15) == 1.0  # a root at an end


def test_brent_keeps_the_nearer_end_where_scipy_refuses():
    """The integrator's crossings: round-off leaving one sign at both ends gives the end nearer 0."""
    assert brent(lambda x: x * x + 1e-3, 0.0, 1.0, EPS4, EPS4) == 0.0
    assert brent(math.cos, 0.0, 3.0, EPS4, EPS4) == scipy_brentq(math.cos, 0.0, 3.0, xtol=EPS4, rtol=EPS4)


MEMBERS = [
    (kind, (left, right))
    for kind, all_ends in (
        ("beam", ("clamped", "pinned", "sliding", "free")),
        ("string", ("fixed", "free")),
        ("rod", ("fixed", "free")),
        ("shaft", ("fixed", "free")),
    )
    for i, left in enumerate(all_ends)
    for right in all_ends[i:]
]


@pytest.mark.parametrize(("kind", "ends"), MEMBERS)
def test_classical_ends_roots_are_scipys(kind, ends):
    """Each bracketed root of the classical frequency equations, as scipy's brentq gives it on the same
    function and bracket (the calls the bundled members' answers make)."""
    equation = exact.equation(kind, ends)
    if equation.closed:
        return
    for n in range(1, 7):
        lo, hi = equation.bracket(n)
        if equation.form == "tantanh":
            sign = equation.sign

            def f(x: float, n: int = n, sign: int = sign) -> float:
                return x - sign * math.atan(math.tanh(x)) - n * math.pi
        else:
            f = equation.residual
        assert equation.root(n).hex() == float(scipy_brentq(f, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200)).hex()


@pytest.mark.parametrize(
    ("kind", "ends", "carried"),
    [
        ("beam", ("clamped", "free"), (("mass", 0.37, 1.0),)),
        ("beam", ("clamped", "free"), (("mass", 0.2, 1.0), ("disc", 0.01, 1.0))),
        ("beam", ("pinned", "free"), (("spring", 40.0, 1.0),)),
        ("rod", ("fixed", "free"), (("mass", 2.0, 1.0),)),
        ("string", ("fixed", "free"), (("spring", 3.0, 1.0), ("mass", 0.5, 0.0))),
    ],
)
def test_elastic_end_roots_are_scipys(kind, ends, carried):
    """Masses, discs and springs at the ends (carried as (what, value, where)): each Wittrick–Williams
    bracket's root as scipy finds it."""
    equation = elastic.equation(kind, ends, carried, 1.0, 1.0, 1.0)
    brackets = [equation.bracket(n) for n in range(1, 6)]
    theirs = [
        float(scipy_brentq(equation.residual, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200)) for lo, hi in brackets
    ]
    assert [x.hex() for x in equation.roots(5)] == [x.hex() for x in theirs]


def test_timoshenko_roots_are_scipys():
    """A clamped–free Timoshenko beam's frequency equation: every root in the scan, as scipy finds it."""
    args = (1.0, 210e9 * 1e-6, 7850 * 1e-3, 0.85 * 81e9 * 1e-3, 7850 * 1e-6)
    upper = 4000.0
    pairs = timoshenko.roots(("clamped", "free"), 4, upper, *args, [100.0, 600.0, 1600.0, 3000.0])
    assert pairs
    for w, (a, b) in pairs:
        if a == b:
            continue

        def f(x: float) -> float:
            return float(timoshenko.determinant(x, ("clamped", "free"), *args)[0])

        assert w.hex() == float(scipy_brentq(f, a, b, xtol=1e-15 * b, rtol=1e-15, maxiter=200)).hex()
