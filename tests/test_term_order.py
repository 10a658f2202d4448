"""render/term_order.ordered_terms is sympy's ``as_ordered_terms``: the same terms in the same order, each the
sum's own object, for random sums (numbers, floats, the special case of a number and a negative product,
sums found again as other objects); and the printers that use it write what sympy's printers write."""

from __future__ import annotations

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.render import text as tx
from vibcalc.render.term_order import ordered_terms

t = sp.Symbol("t")
x, y = sp.symbols("x y")
m = sp.Symbol("m", positive=True)
a, b = (sp.Function(n)(t) for n in ("a", "b"))
PARTS = [x, y, m, a, b, a.diff(t), sp.sin(a - b), sp.cos(a), sp.pi, sp.sqrt(2), x**2, y**-1, sp.Float(9.81)]
NUMBERS = [sp.Integer(3), sp.Rational(-1, 2), sp.Float(0.25), sp.Integer(-2), sp.pi]


@st.composite
def sums(draw):
    terms = []
    for _ in range(draw(st.integers(1, 6))):
        term = draw(st.sampled_from(NUMBERS))
        for part in draw(st.lists(st.sampled_from(PARTS), max_size=3)):
            term *= part
        terms.append(term)
    return sp.Add(*terms)


@given(sums())
def test_ordered_terms_are_sympys(expr):
    ours = ordered_terms(expr)
    assert [sp.srepr(term) for term in ours] == [sp.srepr(term) for term in expr.as_ordered_terms()]
    assert ours == expr.as_ordered_terms()
    again = ordered_terms(expr)  # remembered: the same answer
    assert again == ours


@given(sums())
def test_a_sum_found_again_gets_its_own_terms(expr):
    ordered_terms(expr)
    copy = sp.Add._from_args(expr.args, True) if expr.is_Add else expr
    terms = ordered_terms(copy)
    assert terms == copy.as_ordered_terms()
    if copy.is_Add:
        assert all(any(term is arg for arg in copy.args) for term in terms)


def test_the_special_case_of_a_number_and_a_negative_product():
    expr = sp.Add(2, -3 * x, evaluate=True)
    assert ordered_terms(expr) == expr.as_ordered_terms() == [2, -3 * x]


def _sympys_vector_string(expr) -> str:
    from sympy.physics.vector.printing import vsprint

    return vsprint(expr)


def _sympys_vector_latex(expr) -> str:
    from sympy.physics.vector.printing import vlatex

    return vlatex(expr)


@settings(deadline=None)
@given(sums())
def test_the_printers_write_sympys_order(expr):
    assert tx.plain(expr) == _sympys_vector_string(expr)
    assert tx.latex(expr) == _sympys_vector_latex(expr)
