"""Equations of motion against independent routes: the lecture note's own
equations, and sympy.physics.mechanics (LagrangesMethod) built by hand here."""

from __future__ import annotations

import pytest
import sympy as sp
import sympy.physics.mechanics as me
from conftest import PROBLEMS_DIR, load


def P(*names):
    return sp.symbols(names, positive=True)


def equations(name: str, numbers: bool = False):
    """The problem's Lagrange's equations as the working shows them (tidied), or with ``numbers`` the
    untidied ones a simulation evaluates (``Mechanics.equations_for_numbers``): both must be right."""
    from vibcalc.mechanics import Mechanics

    mech = Mechanics(load(PROBLEMS_DIR / f"{name}.txt"))
    chosen = mech.equations_for_numbers if numbers else mech.equations_of_motion
    return mech, [eq.lhs - eq.rhs for eq in chosen]


both = pytest.mark.parametrize("numbers", [False, True], ids=["tidied", "for-numbers"])


def same(ours, theirs):
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert sp.simplify(sp.expand(a - b)) == 0, f"{a}  vs  {b}"


# ---- the lecture note -------------------------------------------------------------


def test_tutorial_2_2_equations_9_and_10():
    m, k, l0, g = P("m", "k", "l0", "g")
    r, theta = me.dynamicsymbols("r theta")
    t = me.dynamicsymbols._t
    mech, eqs = equations("spring-pendulum")
    note_9 = m * r.diff(t, 2) - m * r * theta.diff(t) ** 2 - m * g * sp.cos(theta) + k * (r - l0)
    note_10 = m * r**2 * theta.diff(t, 2) + 2 * m * r * r.diff(t) * theta.diff(t) + m * g * r * sp.sin(theta)
    same(eqs, [note_9, note_10])
    # the working includes d/dt(m r² θ') = m r² θ'' + 2 m r r' θ'
    from vibcalc.working import working

    ddt = [
        f.expr
        for st in working(mech, stages=["lagrange"])
        for f in (st.formula if isinstance(st.formula, list) else [])
        if getattr(f, "label", "").startswith("d/dt(∂L/∂θ")
    ]
    assert ddt and sp.expand(ddt[0] - (m * r**2 * theta.diff(t, 2) + 2 * m * r * r.diff(t) * theta.diff(t))) == 0


def test_tutorial_2_1_equation_of_motion():
    m, k, a, I_c, g = P("m", "k", "a", "I_c", "g")
    x = me.dynamicsymbols("x")
    t = me.dynamicsymbols._t
    mech, eqs = equations("pulley")
    # the note: (m + I_c/a²) x'' + k x = 0 about the equilibrium; here x is measured
    # from the unstretched spring, so the static term m g appears
    assert [c.name for c in mech.reduction.generalized] == ["x"]
    same(eqs, [(m + I_c / a**2) * x.diff(t, 2) + k * x - m * g])


@both
def test_example_1_keeps_the_circle_with_a_multiplier(numbers):
    m, R, g = P("m", "R", "g")
    x, y = me.dynamicsymbols("x y")
    t = me.dynamicsymbols._t
    mech, eqs = equations("point-on-circle", numbers)
    lam = mech.multipliers[0]
    same(eqs, [m * x.diff(t, 2) - 2 * lam * x, m * y.diff(t, 2) + m * g - 2 * lam * y])
    assert mech.reduction.degrees_of_freedom == 1


def test_example_2_eliminates_both_constraints():
    mech, eqs = equations("cylinder-on-wedge")
    assert [c.name for c in mech.reduction.generalized] == ["phi"]
    m, a = P("m", "a")
    phi = me.dynamicsymbols("phi")
    same(eqs, [sp.Rational(3, 2) * m * a**2 * phi.diff(me.dynamicsymbols._t, 2)])


# ---- sympy.physics.mechanics, built independently ------------------------------------


def _lagranges(particles, q, forces=None, frame=None):
    L = me.Lagrangian(frame, *particles)
    method = me.LagrangesMethod(L, q, forcelist=forces, frame=frame)
    return list(method.form_lagranges_equations())


def _frame():
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    return N, O


def _particle(name, point, mass, N, O, g=None, down=None):
    point.set_vel(N, point.pos_from(O).dt(N))
    particle = me.Particle(name, point, mass)
    if g is not None:
        particle.potential_energy = -mass * g * point.pos_from(O).dot(down)
    return particle


def test_simple_pendulum_against_lagranges_method():
    m, l, g = P("m", "l", "g")
    theta = me.dynamicsymbols("theta")
    N, O = _frame()
    bob = O.locatenew("B", l * sp.sin(theta) * N.x - l * sp.cos(theta) * N.y)
    theirs = _lagranges([_particle("b", bob, m, N, O, g, -N.y)], [theta], frame=N)
    same(equations("simple-pendulum")[1], theirs)


@both
def test_double_pendulum_against_lagranges_method(numbers):
    m, l, g = P("m", "l", "g")
    q1, q2 = me.dynamicsymbols("theta1 theta2")
    N, O = _frame()
    P1 = O.locatenew("P1", l * sp.sin(q1) * N.x - l * sp.cos(q1) * N.y)
    P2 = P1.locatenew("P2", l * sp.sin(q2) * N.x - l * sp.cos(q2) * N.y)
    parts = [_particle("a", P1, m, N, O, g, -N.y), _particle("b", P2, m, N, O, g, -N.y)]
    same(equations("double-pendulum", numbers)[1], _lagranges(parts, [q1, q2], frame=N))


@both
def test_spring_pendulum_against_lagranges_method(numbers):
    m, k, l0, g = P("m", "k", "l0", "g")
    r, theta = me.dynamicsymbols("r theta")
    N, O = _frame()
    bob = O.locatenew("B", r * sp.sin(theta) * N.x - r * sp.cos(theta) * N.y)
    particle = _particle("b", bob, m, N, O, g, -N.y)
    particle.potential_energy += k * (r - l0) ** 2 / 2
    same(equations("spring-pendulum", numbers)[1], _lagranges([particle], [r, theta], frame=N))


def test_pendulum_on_cart_against_lagranges_method():
    M, m, l, g = P("M", "m", "l", "g")
    x, theta = me.dynamicsymbols("x theta")
    N, O = _frame()
    C = O.locatenew("C", x * N.x)
    B = C.locatenew("B", l * sp.sin(theta) * N.x - l * sp.cos(theta) * N.y)
    parts = [_particle("c", C, M, N, O, g, -N.y), _particle("b", B, m, N, O, g, -N.y)]
    same(equations("pendulum-on-cart")[1], _lagranges(parts, [x, theta], frame=N))


def test_compound_pendulum_against_lagranges_method():
    m, L, g = P("m", "L", "g")
    theta = me.dynamicsymbols("theta")
    N, O = _frame()
    A = N.orientnew("A", "Axis", [theta, N.z])
    G = O.locatenew("G", L / 2 * sp.sin(theta) * N.x - L / 2 * sp.cos(theta) * N.y)
    G.set_vel(N, G.pos_from(O).dt(N))
    rod = me.RigidBody("rod", G, A, m, (me.inertia(A, 0, 0, m * L**2 / 12), G))
    rod.potential_energy = m * g * G.pos_from(O).dot(N.y)
    same(equations("compound-pendulum")[1], _lagranges([rod], [theta], frame=N))


def test_coupled_pendulums_against_lagranges_method():
    m, l, g, k, d = P("m", "l", "g", "k", "d")
    q1, q2 = me.dynamicsymbols("theta1 theta2")
    N, O = _frame()
    P1 = O.locatenew("P1", l * sp.sin(q1) * N.x - l * sp.cos(q1) * N.y)
    P2 = O.locatenew("P2", (d + l * sp.sin(q2)) * N.x - l * sp.cos(q2) * N.y)
    a, b = _particle("a", P1, m, N, O, g, -N.y), _particle("b", P2, m, N, O, g, -N.y)
    a.potential_energy += k * (P2.pos_from(P1).magnitude() - d) ** 2 / 2
    same(equations("coupled-pendulums")[1], _lagranges([a, b], [q1, q2], frame=N))


@both
def test_damped_oscillator_against_lagranges_method(numbers):
    m, k, c = P("m", "k", "c")
    x = me.dynamicsymbols("x")
    N, O = _frame()
    B = O.locatenew("B", x * N.x)
    particle = _particle("b", B, m, N, O)
    particle.potential_energy = k * x**2 / 2
    damping = [(B, -c * x.diff(me.dynamicsymbols._t) * N.x)]
    same(equations("damped-oscillator", numbers)[1], _lagranges([particle], [x], damping, frame=N))


@both
def test_rotating_hoop_against_lagranges_method(numbers):
    m, R, g, W = P("m", "R", "g", "Omega")
    theta = me.dynamicsymbols("theta")
    t = me.dynamicsymbols._t
    N, O = _frame()
    hoop = N.orientnew("H", "Axis", [W * t, N.z])  # the hoop's plane turns about the vertical z
    bead = O.locatenew("B", R * sp.sin(theta) * hoop.x - R * sp.cos(theta) * N.z)
    particle = _particle("b", bead, m, N, O, g, -N.z)
    same(equations("rotating-hoop", numbers)[1], _lagranges([particle], [theta], frame=N))


def test_two_masses_three_springs_against_lagranges_method():
    m, k = P("m", "k")
    x1, x2 = me.dynamicsymbols("x1 x2")
    N, O = _frame()
    a = _particle("a", O.locatenew("A", x1 * N.x), m, N, O)
    b = _particle("b", O.locatenew("B", x2 * N.x), m, N, O)
    a.potential_energy = k * x1**2 / 2 + k * (x2 - x1) ** 2 / 2
    b.potential_energy = k * x2**2 / 2
    same(equations("two-mass-three-springs")[1], _lagranges([a, b], [x1, x2], frame=N))


def _equations_of(text: str, numbers: bool = False):
    from vibcalc.lang.build import load as load_text
    from vibcalc.mechanics import Mechanics

    mech = Mechanics(load_text(text))
    return [eq.lhs - eq.rhs for eq in (mech.equations_for_numbers if numbers else mech.equations_of_motion)]


@both
def test_four_link_pendulum_against_lagranges_method(numbers):
    # Lagrange's equations are differentiated in plain symbols and tidied without trigsimp where the
    # coefficients are already combined: the result must still be LagrangesMethod's
    m, l, g = P("m", "l", "g")
    q = me.dynamicsymbols("theta1:5")
    N, O = _frame()
    parts, previous = [], O
    lines = ["coordinates: theta1, theta2, theta3, theta4", "parameters: m, l, g"]
    for i, qi in enumerate(q, start=1):
        point = previous.locatenew(f"P{i}", l * sp.sin(qi) * N.x - l * sp.cos(qi) * N.y)
        parts.append(_particle(f"p{i}", point, m, N, O, g, -N.y))
        lines += [
            f"point P{i} = {'O' if i == 1 else f'P{i - 1}'} + (l*sin(theta{i}), -l*cos(theta{i}))",
            f"mass m at P{i}",
        ]
        previous = point
    lines.append("gravity g")
    same(_equations_of("\n".join(lines) + "\n", numbers), _lagranges(parts, list(q), frame=N))


@both
def test_shaken_pivot_against_lagranges_method(numbers):
    # the time in the position (∂/∂t in d/dt ∂L/∂q̇) and a kinetic term written out
    m, l, g, a, W, c = P("m", "l", "g", "a", "W", "c")
    theta = me.dynamicsymbols("theta")
    t = me.dynamicsymbols._t
    N, O = _frame()
    pivot = O.locatenew("S", a * sp.cos(W * t) * N.y)
    bob = pivot.locatenew("B", l * sp.sin(theta) * N.x - l * sp.cos(theta) * N.y)
    particle = _particle("b", bob, m, N, O, g, -N.y)
    ours = _equations_of(
        "coordinates: theta\nparameters: m, l, g, a, W, c\npoint S = (0, a*cos(W*t))\n"
        "point P = S + (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\n"
        "kinetic c*sin(theta)**2*theta'**2/2\n",
        numbers,
    )
    L = me.Lagrangian(N, particle) + c * sp.sin(theta) ** 2 * theta.diff(t) ** 2 / 2
    theirs = list(me.LagrangesMethod(L, [theta], frame=N).form_lagranges_equations())
    same(ours, theirs)


def test_tidy_still_combines_sum_formulas():
    from vibcalc.mechanics import tidy

    t = sp.Symbol("t")
    a, b = (sp.Function(n)(t) for n in "ab")
    v = a.diff(t)
    # cos(a+b) + cos(a-b) = 2 cos a cos b: terms with one cosine each, that trigsimp still combines
    out = tidy((sp.cos(a + b) + sp.cos(a - b)) * v)
    assert sp.simplify(out - (sp.cos(a + b) + sp.cos(a - b)) * v) == 0
    assert out == 2 * sp.cos(a) * sp.cos(b) * v
    # sin a sin b + cos a cos b is combined to cos(a - b)
    assert tidy((sp.sin(a) * sp.sin(b) + sp.cos(a) * sp.cos(b)) * v) == sp.cos(a - b) * v
    # k sin²a + k cos²a = k (a link's own |v|², without trigsimp), and what is left of unequal weights
    k = sp.Symbol("k", positive=True)
    assert tidy((k * sp.sin(a) ** 2 + k * sp.cos(a) ** 2 + sp.cos(b)) * v**2) == (k + sp.cos(b)) * v**2
    unequal = tidy((3 * sp.sin(a) ** 2 + sp.cos(a) ** 2) * v**2)
    assert sp.simplify(unequal - (1 + 2 * sp.sin(a) ** 2) * v**2) == 0


@both
def test_forces_map_through_eliminated_coordinates(numbers):
    from vibcalc.mechanics import Mechanics

    text = """coordinates: x, theta
parameters: m, a, F
mass m at x
constraint theta = x/a
force F on theta
"""
    mech = Mechanics(load(text))
    m, a, F = P("m", "a", "F")
    x = me.dynamicsymbols("x")
    # virtual work F δθ = (F/a) δx
    chosen = mech.equations_for_numbers if numbers else mech.equations_of_motion
    same([eq.lhs - eq.rhs for eq in chosen], [m * x.diff(me.dynamicsymbols._t, 2) - F / a])


@pytest.mark.parametrize(
    "text, line",
    [
        ("coordinates: x, y\nparameters: m\nmass m at x\nmass m at y\nconstraint y = x\nconstraint y = x\n", 6),
        ("coordinates: x, y\nparameters: m\nmass m at x\nmass m at y\nconstraint y = x\nconstraint y = x + 1\n", 6),
    ],
    ids=["redundant", "inconsistent"],
)
def test_bad_constraints_name_their_line(text, line):
    from vibcalc.errors import VibcalcError
    from vibcalc.mechanics import reduce_constraints

    with pytest.raises(VibcalcError) as info:
        reduce_constraints(load(text))
    assert info.value.span.line == line
