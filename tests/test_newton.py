"""The force method (issue 9, item 11): Newton's equation from the free-body forces, against
equations written here by hand from the lecture note, and its check against Lagrange's."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
import sympy as sp
from conftest import PROBLEMS, load

from vibcalc.mechanics import Mechanics
from vibcalc.mechanics.newton import force_method

t = sp.Symbol("t")


def _method(name: str):
    mech = Mechanics(load(next(p for p in PROBLEMS if p.stem == name)))
    return mech, force_method(mech)


def _same(equation: sp.Eq, hand: sp.Expr) -> bool:
    """Newton's equation (inertia = forces) is the hand-written ``hand = 0``."""
    return sp.simplify((equation.lhs - equation.rhs) - hand) == 0


def _symbols(mech, *names):
    values = {p.name: p.symbol for p in mech.problem.parameters}
    return [values[n] for n in names]


def test_the_hanging_mass():
    """Figure 3 of the note: m ẍ = m g − k x (x down from the unstretched spring)."""
    mech, fm = _method("hanging-mass")
    m, k, g = _symbols(mech, "m", "k", "g")
    x = sp.Function("x")(t)
    assert fm.available and fm.agrees is True
    assert _same(fm.equation, m * x.diff(t, 2) - (m * g - k * x))


def test_the_pulley_as_the_notes_solution_2():
    """Solution 2: m ẍ = m g − T₁, I_c θ̈ = T₁ a − T₂ a, T₂ = k y; with θ = x/a and y = x,
    T₁ = I_c ẍ/a² + k x and so (m + I_c/a²) ẍ = m g − k x."""
    mech, fm = _method("pulley")
    m, k, g, a, I_c = _symbols(mech, "m", "k", "g", "a", "I_c")
    x = sp.Function("x")(t)
    T1, T2 = sp.symbols("T1 T2")
    theta, y = x / a, x
    mass = sp.Eq(m * x.diff(t, 2), m * g - T1)
    pulley = sp.Eq(I_c * theta.diff(t, 2), T1 * a - T2 * a)
    tension = sp.solve(pulley.subs(T2, k * y), T1)[0]
    hand = (mass.lhs - mass.rhs).subs(T1, tension)
    assert fm.available and fm.agrees is True
    assert _same(fm.equation, hand)
    # the rope's tensions drop out: no term of Newton's equation mentions them
    assert {term.element for term in fm.terms} == {
        "mass m at x",
        "rotor I_c angle theta",
        "spring k stretch y",
        "gravity g along x",
    }


def test_a_damped_oscillator():
    mech, fm = _method("damped-oscillator")
    m, k, c = _symbols(mech, "m", "k", "c")
    x = sp.Function("x")(t)
    assert fm.agrees is True
    assert _same(fm.equation, m * x.diff(t, 2) + c * x.diff(t) + k * x)


def test_a_pendulum_with_a_horizontal_force_from_its_free_body():
    """The bob at (l sin θ, −l cos θ): the tangential components of m g and F give
    m l θ̈ = −m g sin θ + F cos θ, times l (the projection on ∂P/∂θ)."""
    mech, fm = _method("pendulum-horizontal-force-vector")
    m, g, l, F = _symbols(mech, "m", "g", "l", "F")
    th = sp.Function("theta")(t)
    assert fm.agrees is True
    assert _same(fm.equation, l * (m * l * th.diff(t, 2) + m * g * sp.sin(th) - F * sp.cos(th)))


@pytest.mark.parametrize(
    "name, reason",
    [
        ("spring-pendulum", "2 degrees of freedom"),
        ("rolling-cylinder-spring", "rigid body"),
        ("cylinder-on-wedge", "rigid body"),
        ("point-on-circle", "multiplier"),
        ("energy-method-pendulum", "energy term"),
    ],
)
def test_where_the_cross_check_is_not_available_it_says_why(name, reason):
    _, fm = _method(name)
    assert not fm.available and fm.equation is None
    assert reason in fm.reason


def test_a_wrong_lagrange_equation_is_caught():
    """The check can fail: a Lagrange equation with the wrong stiffness does not agree."""
    mech = Mechanics(load(next(p for p in PROBLEMS if p.stem == "hanging-mass")))
    right = mech.equations_of_motion[0]
    k = next(p.symbol for p in mech.problem.parameters if p.name == "k")
    mech.__dict__["lagrange"] = SimpleNamespace(equations=[right.subs(k, 2 * k)])
    fm = force_method(mech)
    assert fm.agrees is False and "not 0" in fm.how
