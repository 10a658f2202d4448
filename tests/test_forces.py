"""Forces at points, follower forces and moments (issue 8, capability 9).

The generalized forces are compared with the virtual work derived by hand
(F · ∂P/∂q written out, Ziegler's classical Q for a follower force), never
with another vibcalc route.
"""

from __future__ import annotations

import pytest
import sympy as sp
from conftest import load

from vibcalc.errors import VibcalcError

PENDULUM = """coordinates: theta
parameters: m, l, g, F
point P = (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""


def forces(text: str) -> list:
    from vibcalc.mechanics import Mechanics

    return Mechanics(load(text)).generalized_forces


def symbols(*names):
    return sp.symbols(names, positive=True)


def same(a, b):
    assert sp.simplify(sp.expand_trig(a - b)) == 0, f"{a} vs {b}"


def test_force_vector_at_a_point_is_its_virtual_work():
    m, l, g, F = symbols("m", "l", "g", "F")
    theta = sp.Function("theta")(sp.Symbol("t"))
    (Q,) = forces(PENDULUM + "force (F, 0) at P")
    # P = (l sin θ, −l cos θ): ∂P/∂θ = (l cos θ, l sin θ), so Q = F l cos θ
    same(Q, F * l * sp.cos(theta))
    (Q,) = forces(PENDULUM + "force (F, -2*F) at P")
    same(Q, F * l * sp.cos(theta) - 2 * F * l * sp.sin(theta))


def test_force_along_a_fixed_direction_is_normalised():
    l, F = symbols("l", "F")
    theta = sp.Function("theta")(sp.Symbol("t"))
    (Q,) = forces(PENDULUM + "force F at P along (3, 4)")
    same(Q, F * l * (sp.Rational(3, 5) * sp.cos(theta) + sp.Rational(4, 5) * sp.sin(theta)))


def test_follower_force_is_zieglers():
    text = """coordinates: theta1, theta2
parameters: m, l, k, P0
point A = (l*sin(theta1), l*cos(theta1))
point B = A + (l*sin(theta2), l*cos(theta2))
mass 2*m at A
mass m at B
torsion k angle theta1
torsion k angle theta2 - theta1
force P0 at B along (A - B)
"""
    l, P0 = symbols("l", "P0")
    t = sp.Symbol("t")
    th1, th2 = sp.Function("theta1")(t), sp.Function("theta2")(t)
    Q1, Q2 = forces(text)
    # Ziegler (1968): a tip load along the upper link does work P l sin(θ1 − θ2) δθ1 only
    same(Q1, P0 * l * sp.sin(th1 - th2))
    same(Q2, sp.Integer(0))
    from vibcalc import model as m

    (element,) = load(text).elements_of(m.PointForce)
    assert element.follower


def test_force_at_a_scalar_position():
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    text = "coordinates: x\nparameters: m = 1, k = 4, F = 2\nmass m at x\nspring k stretch x\nforce F at 2*x"
    analysis = Analysis(Mechanics(load(text)))
    assert float(analysis.equilibrium.numeric["x"]) == pytest.approx(1.0, rel=1e-12)  # k x = 2 F


def test_moment_on_an_angle_and_on_a_difference():
    M0 = symbols("M0")[0]
    (Q,) = forces(PENDULUM + "parameters: M0\nmoment M0 on theta")
    assert Q == M0
    text = "coordinates: a, b\nparameters: I, M0\nrotor I angle a\nrotor I angle b\nmoment M0 on b - a"
    assert forces(text) == [-M0, M0]


def test_moment_against_the_static_balance():
    """m g l sin θ0 = M0 and ω² = g cos θ0 / l (statics and small oscillations by hand)."""
    import math

    from vibcalc import answers

    text = (
        PENDULUM.replace("parameters: m, l, g, F", "parameters: m = 1, l = 2, g = 9.81, M0 = 4") + "moment M0 on theta"
    )
    result = answers.frequencies(load(text))
    theta0 = math.asin(4 / (9.81 * 2))
    assert float(result.findings.equilibrium.numeric["theta"]) == pytest.approx(theta0, rel=1e-12)
    assert result.modes[0].omega == pytest.approx(math.sqrt(9.81 * math.cos(theta0) / 2), rel=1e-12)


def test_generalized_force_is_a_step_of_the_working():
    from vibcalc import answers

    result = answers.derivation(load(PENDULUM + "force (F, 0) at P"), show_steps=True)
    step = next(s for s in result.steps if s.title == "Generalized forces")
    assert "F" in str(step.formula) and "cos" in str(step.formula)


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ("force (F, 0, 0) at P", "3-D"),
        ("force F at P along (0, 0)", "zero vector"),
        ("force F at P along (1, 0, 0)", "3-D"),
        ("force (F, 0) at theta", "number"),
        ("force F at theta along (1, 0)", "'along' needs the force to act at a point"),
        ("moment F on l", "involves a coordinate"),
        ("force (F*theta', 0) at P", "velocities"),
    ],
)
def test_bad_force_statements_are_refused_on_their_line(line, message):
    with pytest.raises(VibcalcError) as info:
        load(PENDULUM + line)
    assert message in info.value.message
    assert info.value.span is not None and info.value.span.line == 6
