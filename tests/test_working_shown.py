"""The working's displayed forms (a student's report, 2026-12-25): M, K, V, T and the linear equations as
short as their rewriting allows, each equal to the form it replaces; checked against hand-written
Lagrangians (sympy, by hand in the test) and at random points, never against vibcalc."""

from __future__ import annotations

import random

import pytest
import sympy as sp
from conftest import load
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.working.shown import shown_energy, shown_form

SPRING_PENDULUM = """title: spring pendulum
coordinates: r, theta
parameters: m = 1, k = 100, l0 = 0.5, g = 9.81
point P = (r*sin(theta), -r*cos(theta))
mass m at P
spring k between O and P length l0
gravity g
"""

WEDGE = """title: cylinder rolling on a wedge
coordinates: s, phi
parameters: m = 1, a = 0.1, g = 9.81, alpha = 0.3, k = 50
point C = (s*cos(alpha), -s*sin(alpha))
body m, cylinder(m, a) at C angle phi
spring k stretch s
gravity g
constraint s = a*phi
"""

DISC_IN_TRACK = """title: disc rolling inside a circular track
coordinates: theta, phi
parameters: m = 1, r = 0.1, R = 1, g = 9.81
point C = ((R - r)*sin(theta), -(R - r)*cos(theta))
body m, disc(m, r) at C angle phi
gravity g
constraint r*phi = -(R - r)*theta
"""

PRELOAD = """title: pendulum with a preloaded horizontal spring
coordinates: theta
parameters: m = 1, l = 1, k = 40, d = 0.5, l0 = 0.3, g = 9.81
point P = (l*sin(theta), -l*cos(theta))
point A = (d, -l)
mass m at P
spring k between P and A length l0
gravity g
"""

DOUBLE_PENDULUM = """title: double pendulum
coordinates: th1, th2
parameters: m1 = 1, m2 = 2, l1 = 1, l2 = 0.5, g = 9.81
point A = (l1*sin(th1), -l1*cos(th1))
point B = A + (l2*sin(th2), -l2*cos(th2))
mass m1 at A
mass m2 at B
gravity g
"""


def _steps(text):
    from vibcalc.answers import derivation

    return {step.title: step for step in derivation(load(text), show_steps=True).steps}


def _formulas(step):
    return step.formula if isinstance(step.formula, list) else [step.formula]


def _symbolic(step, name):
    """The first ``name = …`` of a step (the symbolic one; the numbers follow it)."""
    return next(f.rhs for f in _formulas(step) if getattr(f, "lhs", None) == sp.Symbol(name))


def _names(expr):
    """Plain symbols for the functions of t, and t's derivatives as symbols ``<name>_dot``."""
    t = sp.Symbol("t")
    derivatives = {d: sp.Symbol(f"{d.expr.func.__name__}_dot{d.derivative_count}") for d in expr.atoms(sp.Derivative)}
    expr = expr.xreplace(derivatives)
    expr = expr.xreplace({f: sp.Symbol(f.func.__name__) for f in expr.atoms(sp.Function) if f.args == (t,)})
    return expr.xreplace({s: sp.Symbol(s.name) for s in expr.free_symbols})  # without the file's assumptions


def _same(a, b):
    """a and b agree at random points, each symbol drawn of either sign."""
    a, b = _names(a), _names(b)
    rng = random.Random(7)
    for _ in range(5):
        point = {s: rng.uniform(-2.0, 2.0) for s in a.free_symbols | b.free_symbols}
        left, right = complex(a.xreplace(point).evalf()), complex(b.xreplace(point).evalf())
        assert left == pytest.approx(right, rel=1e-12, abs=1e-12)
    return True


def test_spring_pendulum_K_is_k_and_V_holds_the_length_r():
    # by hand: T = m(ṙ² + r²θ̇²)/2, V = −m g r cos θ + k(|r| − l₀)²/2, equilibrium r₀ = l₀ + mg/k, θ = 0:
    # K = diag(k, m g r₀), M = diag(m, m r₀²)
    m, k, l0, g, r, th = sp.symbols("m k l0 g r theta")
    r0 = l0 + m * g / k
    V = -m * g * r * sp.cos(th) + k * (sp.Abs(r) - l0) ** 2 / 2
    steps = _steps(SPRING_PENDULUM)
    K = _names(_symbolic(steps["Stiffness matrix"], "K"))
    assert K[0, 0] == k  # shown as k, not the Hessian's three terms
    rp = sp.Symbol("r", positive=True)
    hand = sp.hessian(V.subs(r, rp), (rp, th)).subs({rp: r0, th: 0})
    assert sp.simplify(K - hand.subs(rp, r)) == sp.zeros(2, 2)
    shown_V = _names(_symbolic(steps["Potential energy"], "V"))
    assert "sin" not in str(shown_V) and sp.simplify(shown_V - V) == 0
    assert _same(shown_V, V)  # r of either sign: √(r²) = |r|
    # the linear equation of r reads m·δ̈ᵣ + k·δᵣ = 0
    first = _formulas(steps["Linearized equations of motion"])[0].lhs.doit()
    delta, acceleration = sp.Symbol("delta_r"), sp.Symbol("delta_r_dot2")
    assert _names(first).coeff(delta) == k and sp.expand(_names(first) - (m * acceleration + k * delta)) == 0


def test_wedge_M_is_three_halves_a_squared_m():
    # by hand: s = aφ, T = ½ m ṡ² + ½ (m a²/2) φ̇² = ¾ m a² φ̇²: M = 3 m a²/2
    m, a = sp.symbols("m a")
    steps = _steps(WEDGE)
    shown = _formulas(steps["Mass matrix"])
    assert sp.expand(_names(shown[0].rhs[0, 0]) - sp.Rational(3, 2) * a**2 * m) == 0
    assert "sin" not in str(shown[0].rhs) and str(shown[1].rhs) == "Matrix([[0.015]])"


def test_disc_in_track_M_and_T():
    # by hand: v_C = (R − r)θ̇, φ̇ = −(R − r)θ̇/r: T = ½ m v_C² + ½ (m r²/2) φ̇² = ¾ m (R − r)² θ̇²
    m, r, R, g = sp.symbols("m r R g")
    steps = _steps(DISC_IN_TRACK)
    M = _names(_symbolic(steps["Mass matrix"], "M"))
    assert sp.expand(M[0, 0] - sp.Rational(3, 2) * m * (R - r) ** 2) == 0
    assert sp.count_ops(M[0, 0]) <= sp.count_ops(sp.Rational(3, 2) * m * (R - r) ** 2)  # one term, factored
    T = _names(_symbolic(steps["Kinetic energy"], "T"))
    assert sp.expand(T - sp.Rational(3, 4) * m * (R - r) ** 2 * sp.Symbol("theta_dot1") ** 2) == 0
    assert sp.count_ops(T) <= sp.count_ops(sp.Rational(3, 4) * m * (R - r) ** 2 * sp.Symbol("theta_dot1") ** 2)


def test_double_pendulum_rows_say_what_divides_them():
    # by hand: M = [[(m₁+m₂)l₁², m₂l₁l₂], [m₂l₁l₂, m₂l₂²]], K = diag((m₁+m₂)g l₁, m₂ g l₂) at rest
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g")
    steps = _steps(DOUBLE_PENDULUM)
    M = _names(_symbolic(steps["Mass matrix"], "M"))
    K = _names(_symbolic(steps["Stiffness matrix"], "K"))
    assert sp.expand(M - sp.Matrix([[(m1 + m2) * l1**2, m2 * l1 * l2], [m2 * l1 * l2, m2 * l2**2]])) == sp.zeros(2, 2)
    assert sp.expand(K - sp.diag((m1 + m2) * g * l1, m2 * g * l2)) == sp.zeros(2, 2)
    assert "rows 1, 2: M's and K's row divided by" in steps["Linearized equations of motion"].explanation


def test_preload_matrices_in_numbers_are_rounded_for_the_eye():
    # by hand: V(θ) = −m g l cos θ + k(|P − A| − l₀)²/2; θ₀ from V'(θ₀) = 0 near 0.16; K = V''(θ₀), M = m l²
    th = sp.Symbol("theta")
    P, A = sp.Matrix([sp.sin(th), -sp.cos(th)]), sp.Matrix([sp.Rational(1, 2), -1])
    V = -9.81 * sp.cos(th) + 40 * (sp.sqrt(((P - A).T * (P - A))[0]) - 0.3) ** 2 / 2
    th0 = sp.nsolve(V.diff(th), th, 0.16)
    K = float(V.diff(th, 2).subs(th, th0))
    steps = _steps(PRELOAD)
    shown_K = _formulas(steps["Stiffness matrix"])[0].rhs[0, 0]
    assert str(shown_K) == f"{K:.9g}" and abs(float(sp.sstr(shown_K)) - K) < 1e-7
    assert str(_formulas(steps["Mass matrix"])[0].rhs[0, 0]) == "1"


# the shapes rewritten: c·(sin²a + cos²a) + b, a rational function that cancels, a square under a root
_symbols = sp.symbols("a b c x")


@st.composite
def _shapes(draw):
    a, b, c, x = _symbols
    p = draw(st.integers(1, 3)) * a ** draw(st.integers(1, 2)) * draw(st.sampled_from([b, c, b * c]))
    q = draw(st.integers(-3, 3)) * b + draw(st.integers(1, 3)) * c
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return p * sp.sin(x) ** 2 + p * sp.cos(x) ** 2 + q
    if kind == 1:
        return p * (q + c) / (q + c) ** 2 + p / (c + q) + b
    if kind == 2:
        return p * (q - a) ** 2 / 2 + p * (a - q) ** 2
    return c * (sp.sqrt(p**2 * sp.sin(x) ** 2 + p**2 * sp.cos(x) ** 2) - b) ** 2


@settings(max_examples=25, deadline=None)
@given(_shapes())
def test_a_shown_form_equals_the_form_it_replaces_and_is_no_longer(expr):
    shown = shown_form(expr)
    assert sp.simplify(shown - expr) == 0
    assert _same(shown, expr)
    assert sp.count_ops(shown) <= sp.count_ops(expr)
    assert shown_form(shown) == shown  # the rule depends on the expression alone: shown twice, the same


def test_an_energy_keeps_its_terms_and_velocities():
    t, m, R, r, g = sp.symbols("t m R r g")
    th = sp.Function("theta")(t)
    T = (3 * R**2 * m / 4 - 3 * R * m * r / 2 + 3 * m * r**2 / 4) * th.diff(t) ** 2 + g * m * (r - R) * sp.cos(th)
    shown = shown_energy(T)
    assert sp.expand(shown - T) == 0 and len(sp.Add.make_args(shown)) == 2
