"""What each property of a continuous member is measured in (:data:`MEMBER_UNITS`) and what it carries is
(:func:`carried_units`), for the dimension check of :mod:`vibcalc.lang.dimensions` and its hints.

>>> MEMBER_UNITS["EI"][1], carried_units("shaft", "spring")[1]
('N*m^2', 'N*m/rad')
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from vibcalc import model as m
from vibcalc.lang import nodes as syn
from vibcalc.model import DURATION, ENERGY, LENGTH, MASS, NONE, Dimension

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc.lang.draft import Draft

FORCE = ENERGY / LENGTH
MEMBER_UNITS: dict[str, tuple[Dimension, str]] = {
    "T": (FORCE, "N"),
    "rho": (MASS / LENGTH, "kg/m"),
    "EA": (FORCE, "N"),
    "rhoA": (MASS / LENGTH, "kg/m"),
    "GJ": (FORCE * LENGTH**2, "N*m^2/rad"),
    "rhoJ": (MASS * LENGTH, "kg*m"),
    "EI": (FORCE * LENGTH**2, "N*m^2"),
    "kGA": (FORCE, "N"),
    "rhoI": (MASS * LENGTH, "kg*m"),
    "zeta": (NONE, "1 (dimensionless)"),
    "alpha": (DURATION**-1, "1/s"),
    "beta": (DURATION, "s"),
}
"""The dimension of each property of a continuous member, and its SI unit as people write it."""
TWISTED = ("shaft",)  # a shaft's displacement is its twist, an angle: its springs are torsional


def member_values(member: m.Member) -> list:
    """Every expression of a member: its properties, then what it carries, where, and a force's frequency."""
    out = [value for _, value in (*member.properties, *member.shear, *member.damping)]
    for attachment in member.attachments:
        out += [attachment.value, attachment.position]
        if attachment.frequency is not None:
            out.append(attachment.frequency)
    return out


def member_statement(builder: Draft, member: m.Member) -> syn.Member | None:
    return next(
        (st for st in builder.program.statements if isinstance(st, syn.Member) and st.span == member.span), None
    )


def carried_units(kind: str, what: str) -> tuple[Dimension, str]:
    """The dimension and SI unit of the value of what a ``kind`` of member carries (``with mass M at L``)."""
    twisted = kind in TWISTED
    return {
        "mass": (MASS, "kg"),
        "disc": (MASS * LENGTH**2, "kg*m^2"),
        "spring": (ENERGY, "N*m/rad") if twisted else (FORCE / LENGTH, "N/m"),
        "force": (FORCE, "N"),
        "torque": (ENERGY, "N*m"),
    }[what]


def member_hint(kind: str) -> str:
    """What a ``kind`` of member's values are in: 'a beam's EI is in N*m^2, rhoA in kg/m, ...'."""
    names = [*m.MEMBER_PROPERTIES[kind], *(m.TIMOSHENKO if kind == "beam" else ())]
    said = ", ".join(f"{name} in {MEMBER_UNITS[name][1]}" for name in names)
    carried = ", ".join(f"a {what} in {carried_units(kind, what)[1]}" for what in m.ATTACHMENTS[kind])
    return (
        f"a {kind}'s {said}; it carries {carried}; its length and positions are in m; "
        f"write these units in 'parameters:' (e.g. {names[1]} = 3.9 {MEMBER_UNITS[names[1]][1]})"
    )
