"""Lagrange's equations by polynomial arithmetic in the atoms (mechanics/polynomials.py) against
sympy.physics.mechanics' LagrangesMethod built here (numerically at random states), and against the
route they replace (sympy's expand and derivatives in plain symbols: the same expressions)."""

from __future__ import annotations

import random
import sys

import pytest
import sympy as sp
import sympy.physics.mechanics as me
from hypothesis import given, settings
from hypothesis import strategies as st

import vibcalc.mechanics.tidy  # noqa: F401  (the module; the package exports its function under the same name)
from vibcalc.lang.build import load
from vibcalc.mechanics import Mechanics
from vibcalc.mechanics import polynomials as poly
from vibcalc.mechanics.lagrange import undecided

t = me.dynamicsymbols._t


def _pendulum_text(n: int) -> str:
    names = ", ".join(f"theta{i}" for i in range(1, n + 1))
    params = ", ".join([f"m{i}, l{i}" for i in range(1, n + 1)] + ["g"])
    lines = [f"coordinates: {names}", f"parameters: {params}"]
    for i in range(1, n + 1):
        above = "O" if i == 1 else f"P{i - 1}"
        lines += [f"point P{i} = {above} + (l{i}*sin(theta{i}), -l{i}*cos(theta{i}))", f"mass m{i} at P{i}"]
    return "\n".join([*lines, "gravity g"]) + "\n"


def _pendulum_by_lagranges_method(n: int):
    q = me.dynamicsymbols(" ".join(f"theta{i}" for i in range(1, n + 1)), seq=True)
    g = sp.Symbol("g", positive=True)
    N = me.ReferenceFrame("N")
    previous = me.Point("O")
    previous.set_vel(N, 0)
    origin = previous
    particles = []
    for i, qi in enumerate(q, start=1):
        m_i, l_i = sp.symbols(f"m{i} l{i}", positive=True)
        point = previous.locatenew(f"P{i}", l_i * sp.sin(qi) * N.x - l_i * sp.cos(qi) * N.y)
        point.set_vel(N, point.pos_from(origin).dt(N))
        particle = me.Particle(f"p{i}", point, m_i)
        particle.potential_energy = m_i * g * point.pos_from(origin).dot(N.y)
        particles.append(particle)
        previous = point
    method = me.LagrangesMethod(me.Lagrangian(N, *particles), list(q), frame=N)
    return list(q), list(method.form_lagranges_equations())


_CHAIN = """coordinates: x1, x2, x3
parameters: m1, m2, m3, k1, k2, k3, k4
mass m1 at x1
mass m2 at x2
mass m3 at x3
spring k1 stretch x1
spring k2 stretch x2 - x1
spring k3 stretch x3 - x2
spring k4 stretch -x3
"""


def _chain_by_lagranges_method():
    q = me.dynamicsymbols("x1 x2 x3", seq=True)
    m1, m2, m3, k1, k2, k3, k4 = sp.symbols("m1 m2 m3 k1 k2 k3 k4", positive=True)
    T = (m1 * q[0].diff(t) ** 2 + m2 * q[1].diff(t) ** 2 + m3 * q[2].diff(t) ** 2) / 2
    V = (k1 * q[0] ** 2 + k2 * (q[1] - q[0]) ** 2 + k3 * (q[2] - q[1]) ** 2 + k4 * q[2] ** 2) / 2
    return list(q), list(me.LagrangesMethod(T - V, list(q)).form_lagranges_equations())


_SPRING_PENDULUM = """coordinates: r, theta
parameters: m, k, l0, g
point P = (r*sin(theta), -r*cos(theta))
mass m at P
spring k stretch r - l0
gravity g
"""


def _spring_pendulum_by_lagranges_method():
    r, theta = me.dynamicsymbols("r theta")
    m, k, l0, g = sp.symbols("m k l0 g", positive=True)
    x, y = r * sp.sin(theta), -r * sp.cos(theta)
    T = m * (x.diff(t) ** 2 + y.diff(t) ** 2) / 2
    V = k * (r - l0) ** 2 / 2 + m * g * y
    return [r, theta], list(me.LagrangesMethod(T - V, [r, theta]).form_lagranges_equations())


def _at(expr, q, state, values):
    """``expr`` of q(t), q̇(t), q̈(t) and the parameters at one state, in floats."""
    swap = {}
    for qi, (x, u, a) in zip(q, state):
        swap[qi.diff(t, 2)] = a
        swap[qi.diff(t)] = u
        swap[qi] = x
    out = expr.xreplace(swap).xreplace({s: values[s.name] for s in expr.free_symbols if s.name in values})
    return complex(out.evalf())


def _vibcalc(text: str):
    mech = Mechanics(load(text))
    return mech, [eq.lhs - eq.rhs for eq in mech.equations_of_motion]


def _agree_numerically(text, reference, seed):
    mech, ours = _vibcalc(text)
    q_ref, theirs = reference
    rng = random.Random(seed)
    names = {s.name for e in theirs for s in e.free_symbols} - {"t"}
    for _ in range(3):
        values = {name: rng.uniform(0.5, 2.0) for name in names}
        state = [(rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(-2, 2)) for _ in q_ref]
        for a, b in zip(ours, theirs):
            x, y = _at(a, mech.q, state, values), _at(b, q_ref, state, values)
            assert abs(x - y) <= 1e-9 * max(1.0, abs(y)), (a, b)
    assert len(ours) == len(theirs)


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_pendulum_chain_against_lagranges_method(n):
    _agree_numerically(_pendulum_text(n), _pendulum_by_lagranges_method(n), seed=n)


def test_spring_mass_chain_against_lagranges_method():
    _agree_numerically(_CHAIN, _chain_by_lagranges_method(), seed=7)


def test_spring_pendulum_against_lagranges_method():
    _agree_numerically(_SPRING_PENDULUM, _spring_pendulum_by_lagranges_method(), seed=11)


def _old_route(monkeypatch):
    """Every expression refused by the polynomial route: the expand and plain-symbol derivatives it replaces."""

    def refuse(self, expr):
        raise poly.NotPolynomial(expr)

    monkeypatch.setattr(poly.Atoms, "polynomial", refuse)


_SYSTEMS = [_pendulum_text(2), _pendulum_text(4), _CHAIN, _SPRING_PENDULUM]


@pytest.mark.parametrize("text", _SYSTEMS, ids=["2-link", "4-link", "chain", "spring"])
def test_same_expressions_as_the_route_it_replaces(text, monkeypatch):
    new = Mechanics(load(text))
    new_equations, new_T = new.equations_of_motion, new.energies.kinetic_energy
    lagrange = [(e.dL_dqdot, e.ddt_dL_dqdot, e.dL_dq) for e in new.lagrange.per_coordinate]
    _old_route(monkeypatch)
    old = Mechanics(load(text))
    assert sp.srepr(old.energies.kinetic_energy) == sp.srepr(new_T)
    assert [sp.srepr(e) for e in old.equations_of_motion] == [sp.srepr(e) for e in new_equations]
    assert [(e.dL_dqdot, e.ddt_dL_dqdot, e.dL_dq) for e in old.lagrange.per_coordinate] == lagrange


# ---- the polynomials themselves, against sympy -----------------------------------------

x, y, z = sp.symbols("x y z")
f = sp.Function("f")(t)
_ATOMS = [x, y, z, f, f.diff(t), sp.sin(f), sp.cos(f - x), sp.sin(2 * f + y), sp.pi, t, sp.cos(t)]


@st.composite
def _polynomial_expressions(draw, depth=3):
    if depth == 0 or draw(st.booleans()):
        if draw(st.booleans()):
            return sp.Rational(draw(st.integers(-5, 5)), draw(st.integers(1, 4)))
        return draw(st.sampled_from(_ATOMS))
    a = draw(_polynomial_expressions(depth=depth - 1))
    b = draw(_polynomial_expressions(depth=depth - 1))
    kind = draw(st.sampled_from(["add", "mul", "pow"]))
    if kind == "add":
        return a + b
    if kind == "mul":
        return a * b
    return a ** draw(st.integers(1, 3))


@given(_polynomial_expressions())
def test_expanded_terms_are_expands(expr):
    atoms = poly.Atoms((f,), t)
    assert atoms.expression(atoms.polynomial(expr)) == sp.expand(expr)


@given(_polynomial_expressions())
def test_derivatives_are_sympys(expr):
    atoms = poly.Atoms((f,), t)
    p = atoms.polynomial(expr)
    assert atoms.expression(atoms.rate(p)) == sp.expand(expr.diff(t))
    assert atoms.expression(atoms.partial(p, f.diff(t))) == sp.expand(expr.diff(f.diff(t)))
    by_f = expr.xreplace({f.diff(t): sp.Symbol("u")}).diff(f).xreplace({sp.Symbol("u"): f.diff(t)})
    assert atoms.expression(atoms.partial(p, f)) == sp.expand(by_f)


@pytest.mark.parametrize("expr", [sp.sqrt(x), 1 / x, sp.Float(0.5) * x, sp.exp(x), sp.sin(x * (y + z)), sp.I * x])
def test_what_is_not_a_polynomial_is_refused(expr):
    with pytest.raises(poly.NotPolynomial):
        poly.Atoms().polynomial(expr)


# ---- the equations' Eq without sympy's check of the sides, against sympy's evaluating Eq ----------------


_q1, _q2 = sp.Function("q1")(t), sp.Function("q2")(t)
_ACCELERATIONS = [_q1.diff(t, 2), _q2.diff(t, 2)]
_m, _k = sp.symbols("m k", positive=True)
_PIECES = [_m, _k, x, _q1, _q2, _q1.diff(t), sp.sin(_q1), sp.cos(_q1 - _q2), sp.Rational(3, 2), sp.Integer(-2), x**2]


@st.composite
def _sides(draw):
    """Sides as a derivation makes them: sums of products of parameters, coordinates, rates, sines and
    cosines and (sometimes, sometimes squared or inside a sine) a second derivative."""
    terms = []
    for _ in range(draw(st.integers(1, 5))):
        term = sp.Integer(1)
        for _ in range(draw(st.integers(0, 3))):
            term *= draw(st.sampled_from(_PIECES))
        kind = draw(st.sampled_from(["none", "linear", "linear", "square", "inside"]))
        acceleration = draw(st.sampled_from(_ACCELERATIONS))
        if kind == "linear":
            term *= acceleration
        elif kind == "square":
            term *= acceleration**2
        elif kind == "inside":
            term *= sp.sin(acceleration)
        terms.append(term)
    rhs = draw(st.sampled_from([sp.Integer(0), _k * _q1, sp.Integer(3), _m * _ACCELERATIONS[1], sp.sin(_q2)]))
    return sp.Add(*terms), rhs


@given(_sides())
def test_an_undecided_equation_is_sympys_evaluated_eq(sides):
    lhs, rhs = sides
    if undecided(lhs, rhs, _ACCELERATIONS):
        evaluated = sp.Eq(lhs, rhs)
        assert isinstance(evaluated, sp.Eq)
        assert sp.srepr(evaluated) == sp.srepr(sp.Eq(lhs, rhs, evaluate=False))


def test_what_sympys_eq_decides_is_not_undecided():
    a1, a2 = _ACCELERATIONS
    # each of these an evaluating Eq turns into True or False: undecided must not say otherwise
    decided = [
        (_m * a1 + _k, _m * a1 + _k),  # the same sides
        (_m * a1 + _k, _m * a1 + _k + 1),  # sides that differ by a number
        (_m * a1 - _m * a1 + _k, sp.Integer(0)),  # q̈ cancels: k ≠ 0
        (_m * a1 + _k, _m * a1),  # q̈ on both sides
    ]
    for lhs, rhs in decided:
        assert not isinstance(sp.Eq(lhs, rhs), sp.Eq)
        assert not undecided(lhs, rhs, _ACCELERATIONS)
    # q̈ with a coefficient that is not a polynomial in free symbols (a sine, zero by assumption): asked
    z = sp.Symbol("z", zero=True)
    assert not undecided(sp.sin(_q1) * a1 + _k, sp.Integer(0), _ACCELERATIONS)
    assert not undecided(z * a1 + _k * a2, sp.Integer(0), [a1])
    # a derivation's equations: undecided, as sympy's Eq finds them
    mech = Mechanics(load(_pendulum_text(3)))
    accelerations = [q.diff(mech.t, 2) for q in mech.q]
    for equation in mech.equations_of_motion:
        assert undecided(equation.lhs, equation.rhs, accelerations)
        assert sp.srepr(sp.Eq(equation.lhs, equation.rhs)) == sp.srepr(equation)


# ---- the terms built from the dictionaries, against the formula they replace ------------------------


def _term_as_before(atoms, monomial, coefficient):
    """Atoms.term before the first power was taken as the atom itself: every factor atom ** p."""
    return sp.Mul(poly._rational(coefficient), *[atoms.atoms[a] ** p for a, p in monomial])


@given(_polynomial_expressions())
def test_terms_are_the_products_they_replace(expr):
    atoms = poly.Atoms((f,), t)
    for monomial, c in atoms.polynomial(expr).items():
        assert sp.srepr(atoms.term(monomial, c)) == sp.srepr(_term_as_before(atoms, monomial, c))


@st.composite
def _random_systems(draw):
    """A pendulum of 1-3 links (masses and lengths symbols or integers) or a chain of 1-3 masses on springs."""
    n = draw(st.integers(1, 3))
    value = st.one_of(st.none(), st.integers(1, 9))
    if draw(st.booleans()):
        names = ", ".join(f"theta{i}" for i in range(1, n + 1))
        lines = [f"coordinates: {names}"]
        params = []
        for i in range(1, n + 1):
            for p in (f"m{i}", f"l{i}"):
                v = draw(value)
                params.append(p if v is None else f"{p} = {v}")
            above = "O" if i == 1 else f"P{i - 1}"
            lines += [f"point P{i} = {above} + (l{i}*sin(theta{i}), -l{i}*cos(theta{i}))", f"mass m{i} at P{i}"]
        lines.insert(1, "parameters: " + ", ".join([*params, "g"]))
        return "\n".join([*lines, "gravity g"]) + "\n"
    names = [f"x{i}" for i in range(1, n + 1)]
    lines = [f"coordinates: {', '.join(names)}", "parameters: " + ", ".join(f"m{i}, k{i}" for i in range(n + 1))]
    lines += [f"mass m{i} at x{i}" for i in range(1, n + 1)]
    lines += ["spring k0 stretch x1", *[f"spring k{i} stretch x{i + 1} - x{i}" for i in range(1, n)]]
    return "\n".join([*lines, f"spring k{n} stretch -x{n}"]) + "\n"


@settings(max_examples=15, deadline=None)
@given(_random_systems())
def test_equations_are_those_of_the_term_and_order_they_replace(text):
    tidy_module = sys.modules["vibcalc.mechanics.tidy"]
    new = Mechanics(load(text))
    new_T, new_equations = new.energies.kinetic_energy, new.equations_of_motion
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(poly.Atoms, "term", _term_as_before)
        patch.setattr(poly, "trig_of", _trig_as_before)
        patch.setattr(tidy_module, "trig_of", _trig_as_before)
        patch.setattr(tidy_module, "_motion_order", tidy_module._motion_order.__wrapped__)
        patch.setattr(tidy_module, "_simplify_trig", tidy_module._simplify_trig.__wrapped__)
        patch.setattr(tidy_module, "_operations", tidy_module._operations.__wrapped__)
        # the sums and products in sympy's order without its flattening, as sympy builds them
        patch.setattr(tidy_module, "total", lambda terms: sp.Add(*terms))
        patch.setattr(tidy_module, "times_motion", lambda coefficient, motion: coefficient * motion)
        patch.setattr(tidy_module, "_expanded_product", lambda c, trig: sp.expand(c * trig))
        patch.setattr(poly, "_same", lambda first, second: first == second)
        old = Mechanics(load(text))
        old_T, old_equations = old.energies.kinetic_energy, old.equations_of_motion
    assert sp.srepr(old_T) == sp.srepr(new_T)
    assert [sp.srepr(e) for e in old_equations] == [sp.srepr(e) for e in new_equations]
    if "theta2" in text:  # the shortcuts ran (a failure inside one would leave both routes unsimplified)
        assert "cos(theta1(t) - theta2(t))" in str(new_T)
        assert "sin(theta1(t) - theta2(t))" in str(new_equations[0])


def _trig_as_before(function, argument):
    return function(argument)


_FUNCTIONS = [sp.Function(name)(t) for name in ("a", "b", "theta1", "theta12", "x")]
_FUNCTIONS += [sp.Function("r", positive=True)(t), sp.Function("h")(t, x), sp.Function("k")(x)]
_TERMS = [*_FUNCTIONS, x, t, sp.pi, sp.Integer(2), sp.Rational(1, 3), sp.I * x]


@given(
    st.sampled_from([sp.sin, sp.cos]),
    st.sampled_from(_TERMS),
    st.sampled_from(_TERMS),
    st.sampled_from([1, -1, 2, -2]),
    st.sampled_from([1, -1, sp.Rational(1, 2)]),
)
def test_trig_is_sympys_evaluated_call(function, first, second, p, q):
    argument = p * first + q * second
    assert sp.srepr(poly.trig_of(function, argument)) == sp.srepr(function(argument))
