"""The orientation of 3-D frames: elementary rotations, body-fixed sequences, angular velocity.

A :class:`~vibcalc.model.Frame` turns from its parent (the ground, or another frame) by a sequence of
body-fixed rotations, each about an axis x, y or z of the frame as turned so far: R = R_parent R₁ R₂ … Rₙ,
whose columns are the frame's axes in ground components. Its angular velocity in its own axes is the sum
of the successive axis rates, each expressed in the frame: ω = Rₙᵀ…R₂ᵀ e₁ θ̇₁ + … + eₙ θ̇ₙ (plus the
parent's ω turned into the frame). Kinematics only: no masses, no energies (those are
:mod:`vibcalc.mechanics.energies`').

>>> import sympy as sp
>>> elementary("z", sp.Symbol("a"))
Matrix([
[cos(a), -sin(a), 0],
[sin(a),  cos(a), 0],
[     0,       0, 1]])
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import sympy as sp

from vibcalc import model as m

AXIS_INDEX = {"x": 0, "y": 1, "z": 2}


def elementary(axis: str, angle: Any) -> sp.Matrix:
    """The rotation by ``angle`` about the axis ``x``, ``y`` or ``z`` (right-handed)."""
    c, s = sp.cos(angle), sp.sin(angle)
    if axis == "x":
        return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def unit(axis: str) -> sp.Matrix:
    """The unit vector along ``axis``."""
    e = sp.zeros(3, 1)
    e[AXIS_INDEX[axis]] = 1
    return e


def local_rotation(frame: m.Frame) -> sp.Matrix:
    """R₁ R₂ … Rₙ: the frame's axes in its parent's components."""
    return _local_rotation(tuple(frame.rotations))


def orientation(frame: m.Frame) -> sp.Matrix:
    """R = R_parent R₁ … Rₙ: the columns are the frame's axes x, y, z in ground components.

    Remembered by the chain's rotations (a pure function of them), a fresh copy each call: every axis a
    file names (``F.x``, ``dot(F.y, ...)``) asks for its frame's R (a bicycle: 35 products for 5 frames).
    """
    return _orientation(rotation_chain(frame)).copy()


def rotation_chain(frame: m.Frame) -> tuple:
    """The rotations of the frame and its parents, the ground's child first: all that R and ω depend on."""
    return (() if frame.parent is None else rotation_chain(frame.parent)) + (tuple(frame.rotations),)


@lru_cache(maxsize=256)
def _orientation(chain: tuple) -> sp.Matrix:
    own = _local_rotation(chain[-1])
    return own if len(chain) == 1 else _orientation(chain[:-1]) * own


def _local_rotation(rotations: tuple) -> sp.Matrix:
    rotation = sp.eye(3)
    for axis, angle in rotations:
        rotation = rotation * elementary(axis, angle)
    return rotation


def rate_terms(frame: m.Frame, t: Any) -> list[tuple[Any, sp.Matrix, Any]]:
    """ω in the frame's own components as Σ θ̇ⱼ aⱼ: (θ̇ⱼ, aⱼ, θⱼ) for every rotation of the chain whose
    angle moves; aⱼ is the rotation's axis in the frame (a unit vector)."""
    return _rate_terms(rotation_chain(frame), t)


def _rate_terms(chain: tuple, t: Any) -> list[tuple[Any, sp.Matrix, Any]]:
    inherited = [] if len(chain) == 1 else _rate_terms(chain[:-1], t)
    own = _local_rotation(chain[-1])
    terms = [(rate, own.T * axis, angle) for rate, axis, angle in inherited]
    after = sp.eye(3)  # R_{j+1} … R_n
    own_terms = []
    for axis, angle in reversed(chain[-1]):
        rate = sp.diff(angle, t)
        if rate != 0:
            own_terms.append((rate, after.T * unit(axis), angle))
        after = elementary(axis, angle) * after
    return terms + own_terms[::-1]


def angular_velocity(frame: m.Frame, t: Any) -> sp.Matrix:
    """ω = Σ θ̇ⱼ aⱼ in the frame's own components (body components); remembered by the chain's rotations and
    t (a pure function of them), a fresh copy each call."""
    return _angular_velocity(rotation_chain(frame), t).copy()


@lru_cache(maxsize=256)
def _angular_velocity(chain: tuple, t: Any) -> sp.Matrix:
    omega = sp.zeros(3, 1)
    for rate, axis, _ in _rate_terms(chain, t):
        omega += rate * axis
    return omega.applyfunc(sp.expand)


def chain(frame: m.Frame) -> list[m.Frame]:
    """The frame and its parents, the ground's child first."""
    return ([] if frame.parent is None else chain(frame.parent)) + [frame]
