"""The working of 3-D rigid bodies: each frame's rotation matrices, each body's angular velocity, its
inertia about the centre (the parallel-axis shift when written about another point) and T per body."""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.mechanics import Mechanics, tidy
from vibcalc.steps import Labelled, Step, symbol_text


def _angle_text(angle) -> str:
    """An angle as written: a coordinate by its letter (α), an expression in plain text (Omega*t)."""
    if isinstance(angle, sp.core.function.AppliedUndef):
        return symbol_text(angle.func.__name__)
    return sp.sstr(angle).replace("(t)", "")


def frame_steps(problem: m.Problem) -> list[Step]:
    """R = R_parent R₁ R₂ … Rₙ of each frame a body uses, with the elementary rotations."""
    used = {id(e.frame): e.frame for e in problem.elements_of(m.RigidBody)}
    wanted: dict[int, m.Frame] = {}
    for frame in used.values():
        for link in rotations.chain(frame):
            wanted[id(link)] = link
    steps = []
    for frame in problem.frames:
        if id(frame) not in wanted:
            continue
        lines = [
            Labelled(f"R_{axis}({_angle_text(angle)})", rotations.elementary(axis, angle))
            for axis, angle in frame.rotations
        ]
        product = " ".join(f"R_{axis}({_angle_text(angle)})" for axis, angle in frame.rotations)
        parent = f"R_{frame.parent.name} " if frame.parent else ""
        lines.append(Labelled(f"R_{frame.name} = {parent}{product}", rotations.orientation(frame)))
        steps.append(
            Step(
                f"Rotation matrix of frame {frame.name}",
                lines,
                "body-fixed rotations, each about an axis of the frame as turned so far: R = R₁ R₂ ... Rₙ"
                + (f" after {frame.parent.name}'s" if frame.parent else "")
                + "; its columns are the frame's axes x, y, z in ground components",
                "energies",
            )
        )
    return steps


def body_steps(mech: Mechanics) -> list[Step]:
    """ω in the body's axes, I_G (with the parallel-axis shift) and T = ½ m v_G·v_G + ½ ω·I_G·ω per body."""
    steps = []
    t = mech.t
    for rotation in mech.body_rotations:
        body = rotation.element
        name = body.frame.name
        rates = " + ".join(
            f"{_angle_text(angle)}' a{j + 1}" for j, (_, _, angle) in enumerate(rotations.rate_terms(body.frame, t))
        )
        steps.append(
            Step(
                f"Angular velocity of the body in frame {name}",
                Labelled(f"ω = {rates} (body axes)", rotation.angular_velocity),
                "the successive axis rates, each axis aⱼ expressed in the body's axes: "
                "ω = Rₙᵀ ... R₂ᵀ e₁ θ̇₁ + ... + eₙ θ̇ₙ",
                "energies",
            )
        )
        if body.about is not None and body.written is not None and body.offset is not None:
            d = sp.Matrix(body.offset)
            lines = [
                Labelled(f"I_{body.about} (as written, about {body.about})", sp.Matrix(body.written)),
                Labelled(f"d = G − {body.about} (body axes)", d),
                Labelled(f"I_G = I_{body.about} − m(|d|²E − d dᵀ)", rotation.inertia),
            ]
            explanation = "the parallel-axis shift (Steiner) to the centre G"
        else:
            lines = [Labelled("I_G (body axes)", rotation.inertia)]
            explanation = "about the centre G, in the body's axes"
        steps.append(Step(f"Inertia of the body in frame {name}", lines, explanation, "energies"))
        translation = tidy(
            mech.substitute(body.mass * sum(c.diff(t) ** 2 for c in body.position.components) / 2), mech.deadline
        )
        steps.append(
            Step(
                f"Kinetic energy of the body in frame {name}",
                [
                    Labelled("½ m v_G·v_G", translation),
                    Labelled("½ ω·I_G·ω", mech.substitute(rotation.energy)),
                ],
                "T = ½ m v_G·v_G + ½ ω·I_G·ω",
                "energies",
            )
        )
    return steps


def rigid_body_steps(mech: Mechanics) -> list[Step]:
    """The frames' rotation matrices, then each body's ω, I_G and T (nothing without 3-D bodies)."""
    if not mech.problem.elements_of(m.RigidBody):
        return []
    return frame_steps(mech.problem) + body_steps(mech)
