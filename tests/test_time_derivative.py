"""lang/derivative.time_derivative: sympy's ``diff`` in t, the same tree (srepr), by hypothesis over the shapes a
position takes and on every position of the bundled problems with velocity constraints."""

from __future__ import annotations

from pathlib import Path

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc import model as m
from vibcalc.lang import velocity
from vibcalc.lang.build import load
from vibcalc.lang.derivative import time_derivative
from vibcalc.lang.evaluate import TIME
from vibcalc.mechanics import Mechanics

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
r, lam, omega = sp.symbols("r lam Omega")
coordinates = [sp.Function(name)(TIME) for name in ("psi", "theta", "phi", "x")]

leaves = st.sampled_from(
    [r, lam, omega, TIME, *coordinates, sp.Integer(2), sp.Integer(-1), sp.Rational(1, 3), sp.Float(0.35), sp.pi]
)


def _angle(e):
    return st.sampled_from([sp.sin, sp.cos]).map(lambda f: f(e))


expressions = st.recursive(
    leaves,
    lambda inner: st.one_of(
        st.lists(inner, min_size=2, max_size=4).map(lambda a: sp.Add(*a)),
        st.lists(inner, min_size=2, max_size=4).map(lambda a: sp.Mul(*a)),
        st.tuples(inner, st.sampled_from([2, 3, -1, -2, sp.Rational(1, 2), sp.Rational(-1, 2)])).map(
            lambda p: sp.Pow(*p)
        ),
        inner.flatmap(_angle),
        inner.map(lambda e: -e),
        inner.map(lambda e: sp.sqrt(1 - e**2)),
        inner.map(sp.exp),  # not one of its rules: given to sympy's diff
    ),
    max_leaves=12,
)


@settings(max_examples=300, deadline=None)
@given(expressions)
def test_the_same_tree_as_sympys_diff(expr):
    assert sp.srepr(time_derivative(expr)) == sp.srepr(sp.diff(expr, TIME))


def test_another_time_symbol():
    s = sp.Symbol("s")
    q = sp.Function("q")(s)
    expr = r * sp.sin(q) ** 2 * sp.cos(lam * s) + q / (1 + sp.cos(q))
    assert sp.srepr(time_derivative(expr, s)) == sp.srepr(sp.diff(expr, s))
    assert time_derivative(expr) == 0  # free of t


def _rolling_files() -> list[Path]:
    return [p for p in sorted(PROBLEMS.glob("*.txt")) if any(w in p.read_text() for w in ("rolling ", "knife "))]


def test_every_position_of_the_bundled_rolling_and_knife_problems():
    files = _rolling_files()
    assert len(files) >= 5
    count = 0
    for path in files:
        problem = load(path.read_text(), str(path))
        exprs = [c for e in problem.elements if isinstance(e, m.RigidBody | m.Mass) for c in e.position.components]
        exprs += [c for part in Mechanics(problem).inertial_parts for c in part.components]
        for c in exprs:
            assert sp.srepr(time_derivative(c)) == sp.srepr(sp.diff(c, TIME)), (path.name, c)
            count += 1
    assert count >= 40


def test_a_wheel_placed_by_a_position_constraint_keeps_its_rows(monkeypatch):
    """The bicycle's front wheel: its vertical row is no longer collected (it checks only a placed centre); its
    two rows are those of sympy's diff of the centre collected as before."""
    collected: list = []
    original = velocity._collected
    monkeypatch.setattr(velocity, "_collected", lambda row: collected.append(row) or original(row))
    path = PROBLEMS / "whipple-bicycle.txt"
    problem = load(path.read_text(), str(path))
    front = [c for c in problem.velocity_constraints if c.kind == "rolling"][1]
    frame, axis, radius, centre = front.wheel
    R = velocity.rotations.orientation(frame)
    a = R[:, velocity.rotations.AXIS_INDEX[axis]]
    omega_f = R * velocity.rotations.angular_velocity(frame, TIME)
    up = sp.Matrix([0, 0, 1]) - a[2] * a
    s = sp.sqrt(1 - a[2] ** 2)
    rows = (s * sp.Matrix(centre).diff(TIME) - radius * omega_f.cross(up)).applyfunc(original)
    assert [sp.srepr(x) for x in front.rows] == [sp.srepr(rows[0]), sp.srepr(rows[1])]
    assert len(collected) == 3 + 2  # the rear wheel's three rows, the front wheel's two
