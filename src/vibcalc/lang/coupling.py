"""What may stand beside a continuous member in one file: lumped coordinates with masses, rotors,
springs and torsion springs (and gravity), dampers and forces on the coordinates, joined to the member
only through springs and dampers at its points ``b(a)``. Everything else is refused at its line
(:func:`check_coupling`)."""

from __future__ import annotations

import dataclasses
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import codes
from vibcalc.lang.draft import Draft

BESIDE = (m.Mass, m.Rotor, m.Spring, m.Torsion, m.Gravity, m.Damper, m.Force)
"""The lumped elements a member may have beside it (their T and V join the member's; a damper's D and a
harmonic force on a lumped coordinate act in ``response`` and ``simulate``)."""
JOINING = (m.Spring, m.Torsion, m.Damper)
"""The elements that may name a point of the member, ``b(a)`` (a damper its rate ``b(a)'``)."""


def _functions(value: Any) -> set:
    """The applied functions of time in a value (a sympy expression, a vector, a tuple of them)."""
    if isinstance(value, sp.Basic):
        return set(value.atoms(sp.core.function.AppliedUndef))
    if isinstance(value, m.Vec):
        return _functions(value.components)
    if isinstance(value, tuple | list):
        return set().union(*(_functions(v) for v in value)) if value else set()
    return set()


def points_in(item: Any, points: set) -> set:
    """The member points (``b(a)`` symbols of ``points``) that an element or constraint uses."""
    found: set = set()
    for f in dataclasses.fields(item):
        if f.name not in ("span", "text"):
            found |= _functions(getattr(item, f.name)) & points
    return found


def check_coupling(draft: Draft) -> None:
    """Refuse, at its line, a lumped element a member cannot stand beside yet, a member point anywhere but
    in a spring, and a file whose lumped part has no coordinates."""
    member = draft.members[0]
    points = {p.symbol for p in draft.member_points}
    if member.shear and draft.elements:  # the coupled model is Euler–Bernoulli's Hermite elements
        raise draft.error(
            f"a lumped element beside the Timoshenko beam '{member.name}' is not supported yet",
            draft.elements[0].span,
            hint="without kGA and rhoI the beam is Euler–Bernoulli, which lumped elements can stand beside",
            code=codes.INCOMPLETE,
        )
    for element in draft.elements:
        used = points_in(element, points)
        if not isinstance(element, BESIDE):
            kind = type(element).__name__.lower()
            raise draft.error(
                f"a {kind} beside the {member.kind} '{member.name}' is not supported yet",
                element.span,
                hint="beside a member vibcalc takes coordinates with masses, rotors, springs and torsion springs "
                "(and gravity), dampers and forces on the coordinates; put what the member carries on its line "
                "('with mass M at a')",
                code=codes.INCOMPLETE,
            )
        if used and not isinstance(element, JOINING):
            name = sorted(str(p.func) for p in used)[0]
            member = _member_of(draft, name)
            raise draft.error(
                f"the point {name} of the {member.kind} '{member.name}' is used in a "
                f"{type(element).__name__.lower()}: only a spring or a damper may join the member yet",
                element.span,
                hint=f"a mass on the member goes on its line: '{member.kind} {member.name} ... with "
                f"{m.ATTACHMENTS[member.kind][0]} M at a'; a spring joins it to a coordinate: "
                f"'spring k stretch z - {name}'",
                code=codes.INCOMPLETE,
            )
    for constraint in draft.constraints:
        used = points_in(constraint, points)
        if used:
            name = sorted(str(p.func) for p in used)[0]
            member = _member_of(draft, name)
            raise draft.error(
                f"a constraint on the point {name} of the {member.kind} '{member.name}' is not supported yet",
                constraint.span,
                hint="join a coordinate to the member with a stiff spring instead ('spring k stretch z - ...')",
                code=codes.INCOMPLETE,
            )
    if not draft.coordinates and len(draft.members) == 1:  # several members may be joined by springs alone
        first = (draft.elements or draft.constraints)[0]
        raise draft.error(
            f"lumped elements beside the {member.kind} '{member.name}' need coordinates of their own",
            first.span,
            hint=f"declare them ('coordinates: z'), or put what the member carries on its line "
            f"('{member.kind} {member.name} ... with {m.ATTACHMENTS[member.kind][0]} M at L')",
            code=codes.INCOMPLETE,
        )


def _member_of(draft: Draft, point: str) -> m.Member:
    """The member whose point ``point`` (``b(a)``) is."""
    owner = next(p.member for p in draft.member_points if str(p.symbol.func) == point)
    return next(mb for mb in draft.members if mb.name == owner)
