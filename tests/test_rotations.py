"""vibcalc.rotations: R and ω remembered by the chain of rotations, checked against matrices built by hand in
numpy and against the same computation without the memo."""

import math

import numpy as np
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.errors import Span

t = sp.Symbol("t")
ANGLES = [sp.Function(name)(t) for name in ("psi", "phi", "theta", "delta")]


def _frame(name, turns, parent=None, line=1):
    return m.Frame(name, tuple(turns), parent, Span(line, 1, 2))


def _turn(axis, a):
    c, s = math.cos(a), math.sin(a)
    return {
        "x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


def _numbers(matrix, values):
    return np.array(matrix.subs(values).evalf(), dtype=float)


chains = st.lists(
    st.lists(st.tuples(st.sampled_from("xyz"), st.integers(0, 3), st.sampled_from([1, -1, 2])), min_size=1, max_size=3),
    min_size=1,
    max_size=3,
)


def _build(spec, line=1):
    frame = None
    for k, turns in enumerate(spec):
        frame = _frame(f"F{k}", [(axis, sign * ANGLES[i]) for axis, i, sign in turns], frame, line)
    return frame


@settings(max_examples=25, deadline=None)
@given(chains)
def test_orientation_is_the_product_of_the_turns_built_by_hand(spec):
    frame = _build(spec)
    values = {a: 0.3 + 0.41 * i for i, a in enumerate(ANGLES)}
    expected = np.eye(3)
    for turns in spec:
        for axis, i, sign in turns:
            expected = expected @ _turn(axis, sign * values[ANGLES[i]])
    assert np.allclose(_numbers(rotations.orientation(frame), values), expected, atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(chains)
def test_remembered_forms_are_those_computed_afresh(spec):
    """The memo gives, expression for expression, what the computation without it gives, whatever the names and
    lines of the frames (only the rotations are its key)."""
    frame, twin = _build(spec, line=1), _build(spec, line=7)
    for f in (frame, twin):
        chain = rotations.rotation_chain(f)
        assert sp.srepr(rotations.orientation(f)) == sp.srepr(rotations._orientation.__wrapped__(chain))
        assert sp.srepr(rotations.angular_velocity(f, t)) == sp.srepr(rotations._angular_velocity.__wrapped__(chain, t))


def test_a_returned_matrix_is_a_copy():
    """Changing the R or ω a caller got does not change what the next caller gets."""
    frame = _frame("B", [("z", ANGLES[0])], _frame("A", [("x", ANGLES[1])]))
    first, omega = rotations.orientation(frame), rotations.angular_velocity(frame, t)
    first[0, 0] = sp.Symbol("changed")
    omega[0] = sp.Symbol("changed")
    assert not rotations.orientation(frame).has(sp.Symbol("changed"))
    assert not rotations.angular_velocity(frame, t).has(sp.Symbol("changed"))


def test_angular_velocity_of_a_leaning_spinning_disc_by_hand():
    """ψ about z, then θ about x, then φ about y: ω in the disc's axes (Greenwood, Principles of Dynamics:
    the body components of ψ̇ e_z + θ̇ e_x' + φ̇ e_y'')."""
    psi, theta, phi = ANGLES[:3]
    frame = _frame("D", [("y", phi)], _frame("L", [("z", psi), ("x", theta)]))
    values = {psi: 0.4, theta: 0.3, phi: 1.1}
    rates = {sp.Derivative(psi, t): 0.7, sp.Derivative(theta, t): -0.2, sp.Derivative(phi, t): 1.9}
    R_L = _turn("z", 0.4) @ _turn("x", 0.3)
    R_D = R_L @ _turn("y", 1.1)
    omega_ground = 0.7 * np.array([0, 0, 1]) + (-0.2) * R_L[:, 0] + 1.9 * R_L[:, 1]
    got = np.array(rotations.angular_velocity(frame, t).subs(rates).subs(values).evalf(), dtype=float).ravel()
    assert np.allclose(got, R_D.T @ omega_ground, atol=1e-12)
