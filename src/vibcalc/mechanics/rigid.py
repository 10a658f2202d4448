"""The rotational kinetic energy of a 3-D rigid body: T_rot = ½ ω·I_G·ω in the body's axes.

ω comes from the frame's rotation sequence (:func:`vibcalc.rotations.angular_velocity`); I_G is the
inertia about the centre, already shifted from the point it was written about (the language does that,
and the working shows it). The translational part ½ m v_G·v_G is the mass's, as for any mass at a point.
"""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.mechanics.tidy import tidy
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline


@frozen_record
class BodyRotation:
    """One body's orientation, angular velocity and rotational kinetic energy, in the file's coordinates."""

    element: m.RigidBody
    orientation: sp.ImmutableMatrix  # R: the body's axes (columns) in ground components
    angular_velocity: sp.ImmutableMatrix  # ω in the body's axes
    inertia: sp.ImmutableMatrix  # I_G in the body's axes
    energy: sp.Expr  # ½ ωᵀ I_G ω, tidied


def body_rotation(body: m.RigidBody, t, deadline: Deadline) -> BodyRotation:
    """R, ω and T_rot = ½ ωᵀ I_G ω of ``body``.

    >>> from vibcalc.lang.build import load
    >>> problem = load("coordinates: a\\nparameters: J\\nframe F rotations z a\\nbody 1 at O frame F inertia (J, J, J)")
    >>> body_rotation(problem.elements[0], problem.time, Deadline()).energy
    J*Derivative(a(t), t)**2/2
    """
    R = rotations.orientation(body.frame)
    omega = rotations.angular_velocity(body.frame, t)
    inertia = sp.Matrix(body.inertia)
    energy = tidy(sp.expand((omega.T * inertia * omega)[0, 0] / 2), deadline)
    return BodyRotation(body, sp.ImmutableMatrix(R), sp.ImmutableMatrix(omega), sp.ImmutableMatrix(inertia), energy)
