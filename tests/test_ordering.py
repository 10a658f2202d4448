"""The order of symbolic roots ω² (analysis/modal/ordering.py): decided where it is provable, and never
wrongly. Truths: a pendulum on a cart held by a spring, its M = [[M + m, m l], [m l, m l²]] and
K = diag(k, m g l) built by hand and solved in numpy at positive values; and, for the positivity test
itself, the polynomial evaluated at random positive points."""

from __future__ import annotations

import numpy as np
import sympy as sp
from conftest import load
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc import answers as rp
from vibcalc.analysis.modal.ordering import positive_polynomial

CART = (
    "coordinates: x, theta\nparameters: M, m, l, g, k\npoint C = (x, 0)\n"
    "point P = C + (l*sin(theta), -l*cos(theta))\nmass M at C\nmass m at P\nspring k stretch x\ngravity g\n"
)


def test_a_symbolic_cart_pendulums_modes_are_ordered_by_the_discriminant():
    """ω² = (A ∓ √D)/(2Ml) with D = (g(M + m) + kl)² − 4Mgkl = (gM − kl)² + 2g²Mm + g²m² + 2gklm > 0:
    the order is proved (it was "not decided"), and it is the order of the numbers at any positive values."""
    problem = load(CART)
    report = rp.frequencies(problem)
    assert not any("order" in note.text for note in report.notes), report.notes
    symbols = {p.name: p.symbol for p in problem.parameters}
    rng = np.random.default_rng(7)
    for _ in range(20):
        Mv, mv, lv, gv, kv = rng.uniform(0.1, 10.0, 5)
        mass = np.array([[Mv + mv, mv * lv], [mv * lv, mv * lv**2]])
        stiffness = np.diag([kv, mv * gv * lv])
        by_hand = np.sort(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real)
        at = {symbols["M"]: Mv, symbols["m"]: mv, symbols["l"]: lv, symbols["g"]: gv, symbols["k"]: kv}
        listed = [float(md.omega_squared.xreplace(at)) for md in report.modes]
        assert np.allclose(listed, by_hand, rtol=1e-9), (listed, by_hand)


def test_an_order_that_depends_on_the_values_stays_undecided():
    x, y = sp.symbols("x y", positive=True)
    assert not positive_polynomial(x**2 - 3 * x * y + y**2)  # negative at x = y
    assert not positive_polynomial(x - y)


_X, _Y, _Z = sp.symbols("x y z", positive=True)
_MONOMIALS = [_X**2, _Y**2, _Z**2, _X * _Y, _X * _Z, _Y * _Z, _X, _Y, _X**2 * _Y**2, _X * _Y * _Z]


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.integers(-4, 4), min_size=len(_MONOMIALS), max_size=len(_MONOMIALS)),
    st.lists(st.floats(0.01, 100.0), min_size=3, max_size=3),
)
def test_a_polynomial_proved_positive_is_positive(coefficients, point):
    polynomial = sum(c * t for c, t in zip(coefficients, _MONOMIALS))
    if polynomial == 0 or not positive_polynomial(polynomial):
        return
    value = float(polynomial.xreplace(dict(zip((_X, _Y, _Z), point))))
    assert value > 0, (polynomial, point)
