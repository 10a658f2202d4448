"""The sums and products built in sympy's canonical order without its flattening (mechanics/polynomials.py
``product``, ``total``, ``times_motion``; mechanics/tidy.py ``_expanded_product``) are sympy's own: the same
srepr as ``sp.Mul``, ``sp.Add`` and ``sp.expand`` of the same operands, by hypothesis over random operands of
the shapes that occur (and near misses, which must go to sympy)."""

from __future__ import annotations

import random
import sys

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import vibcalc.mechanics.tidy  # noqa: F401  (the module; the package exports its function under the same name)
from vibcalc.mechanics import polynomials as poly

tidy_module = sys.modules["vibcalc.mechanics.tidy"]
t = sp.Symbol("t")
x, y = sp.symbols("x y")
m, k = sp.symbols("m k", positive=True)
a, b, c = (sp.Function(n)(t) for n in ("a", "b", "theta12"))
r = sp.Function("r", positive=True)(t)
RATES = [a.diff(t), b.diff(t), c.diff(t), a.diff(t, 2), b.diff(t, 2), r.diff(t)]
ATOMS = [x, y, m, k, t, sp.pi, a, b, c, r, *RATES, sp.sin(a), sp.cos(a - b), sp.sin(b - a), sp.cos(2 * a + x)]
ATOMS += [sp.sin(t), sp.cos(c - a), sp.sin(c - b)]
ATOMS = [atom for atom in ATOMS if not atom.is_Mul]  # sin(b - a) is -sin(a - b): not an atom
RATIONALS = st.builds(sp.Rational, st.integers(-7, 7).filter(bool), st.integers(1, 5))


@st.composite
def atom_products(draw):
    """(a nonzero rational, powers of different atoms): a term of a polynomial."""
    chosen = draw(st.lists(st.sampled_from(ATOMS), unique=True, max_size=5))
    factors = [atom ** draw(st.integers(1, 3)) for atom in chosen]
    return draw(RATIONALS), draw(st.permutations(factors))


@settings(deadline=None)
@given(atom_products())
def test_product_is_sympys_mul(operands):
    coefficient, factors = operands
    built, sympys = poly.product(coefficient, factors), sp.Mul(coefficient, *factors)
    assert sp.srepr(built) == sp.srepr(sympys)
    assert built == sympys


@st.composite
def polynomial_terms(draw):
    """The terms of a random polynomial in the atoms, as Atoms.term builds them, in a random order."""
    atoms = poly.Atoms()
    expr = sp.Add(*[sp.Mul(c, *f) for c, f in draw(st.lists(atom_products(), max_size=6))])
    if draw(st.booleans()):
        expr = sp.expand(expr * (draw(RATIONALS) + draw(st.sampled_from(ATOMS))))
    terms = [atoms.term(monomial, c) for monomial, c in atoms.polynomial(expr).items()]
    return draw(st.permutations(terms))


@settings(deadline=None)
@given(polynomial_terms())
def test_total_is_sympys_add(terms):
    built, sympys = poly.total(terms), sp.Add(*terms)
    assert sp.srepr(built) == sp.srepr(sympys)
    assert built == sympys


MOTIONS = [sp.Integer(1), *RATES, a.diff(t) ** 2, a.diff(t) * b.diff(t), a.diff(t, 2) * r.diff(t) ** 3]
OTHER = [x, m * k, sp.Float(9.81), sp.zoo, sp.oo, sp.nan, sp.sqrt(k), 1 / m, sp.sin(a), sp.cos(a - b) ** 2]
OTHER += [sp.exp(x), a, a.diff(t)]


@st.composite
def coefficients(draw):
    """A coefficient beside a motion: a number, a product, a sum, or one holding a rate (a near miss)."""
    terms = []
    for _ in range(draw(st.integers(1, 3))):
        term = draw(st.one_of(RATIONALS, st.sampled_from([sp.Float(2.5), sp.Float(-0.5), sp.S.One])))
        for factor in draw(st.lists(st.sampled_from(OTHER), max_size=3)):
            term *= factor
        terms.append(term)
    return sp.Add(*terms)


@settings(max_examples=300, deadline=None)
@given(coefficients(), st.sampled_from(MOTIONS + [x, a * a.diff(t), sp.oo * a.diff(t)]))
def test_times_motion_is_sympys_mul(coefficient, motion):
    built, sympys = poly.times_motion(coefficient, motion), coefficient * motion
    assert sp.srepr(built) == sp.srepr(sympys)
    assert built == sympys


def test_times_motion_leaves_a_shared_base_and_infinities_to_sympy():
    assert poly.times_motion(3 * a.diff(t), a.diff(t)) == 3 * a.diff(t) ** 2
    assert poly.times_motion(sp.zoo * x, a.diff(t)) == sp.zoo * x * a.diff(t)
    assert poly.times_motion(sp.Integer(0), a.diff(t)) == 0


@settings(deadline=None)
@given(st.sampled_from(ATOMS + OTHER), st.sampled_from(ATOMS + OTHER))
def test_same_is_sympys_equality(first, second):
    assert poly._same(first, second) == (first == second)


PLAIN = [sp.S.One, sp.Integer(11), sp.Rational(-3, 2), m, m * k**2, x * y**3, sp.Float(2.0), sp.sqrt(k), a, 1 / m]
ARGUMENTS = [a - b, b - a, c - a, a + b, 2 * a - b, a - x, a, x - y, a - r]


@settings(deadline=None)
@given(st.sampled_from(PLAIN), st.sampled_from([sp.sin, sp.cos]), st.sampled_from(ARGUMENTS), st.booleans())
def test_expanded_product_is_sympys_expand(coefficient, function, argument, negated):
    trig = poly.trig_of(function, argument)
    trig = -trig if negated else trig
    assert sp.srepr(tidy_module._expanded_product(coefficient, trig)) == sp.srepr(sp.expand(coefficient * trig))


def test_the_shortcuts_run_in_a_chain_of_links(monkeypatch):
    """A pendulum's T and equations take the shortcuts (a test that they agree with sympy would pass
    vacuously if they were never taken)."""
    from vibcalc.lang.build import load
    from vibcalc.mechanics import Mechanics

    calls = {"times_motion": 0, "total": 0, "_expanded_product": 0}

    def counted(name, function):
        def wrapper(*args):
            calls[name] += 1
            return function(*args)

        return wrapper

    for name in calls:
        monkeypatch.setattr(tidy_module, name, counted(name, getattr(tidy_module, name)))
    lines = ["coordinates: p1, p2, p3", "parameters: m, l, g"]
    for i, above in zip((1, 2, 3), ("O", "P1", "P2"), strict=True):
        lines += [f"point P{i} = {above} + (l*sin(p{i}), -l*cos(p{i}))", f"mass m at P{i}"]
    assert len(Mechanics(load("\n".join([*lines, "gravity g"]) + "\n")).equations_of_motion) == 3
    assert all(calls.values()), calls


def test_random_sums_of_products_of_distinct_monomials():
    """A fixed-seed spot check beside the hypothesis ones: 200 sums of 2-12 random polynomial terms."""
    rng = random.Random(26)
    atoms = poly.Atoms()
    for _ in range(200):
        expr = sp.Add(
            *[
                sp.Mul(sp.Rational(rng.randint(-9, 9) or 1, rng.randint(1, 4)), *rng.sample(ATOMS, rng.randint(0, 4)))
                for _ in range(rng.randint(2, 12))
            ]
        )
        terms = [atoms.term(monomial, c) for monomial, c in atoms.polynomial(expr).items()]
        rng.shuffle(terms)
        assert sp.srepr(poly.total(terms)) == sp.srepr(sp.Add(*terms))
