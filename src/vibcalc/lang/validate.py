"""Checks of the whole model once every statement is built."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import ProblemWarning

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc.lang.draft import Draft


def check_coordinates_used(builder: Draft) -> None:
    """Every coordinate must appear in some element or constraint."""
    used = set()

    def collect(value):
        if isinstance(value, m.Vec):
            for c in value.components:
                collect(c)
        elif value is not None and hasattr(value, "atoms"):
            used.update(value.atoms(sp.core.function.AppliedUndef))

    for element in builder.elements:
        for attr in vars(element).values():
            if isinstance(attr, m.Coordinate):
                continue
            collect(attr)
    for constraint in builder.constraints:
        collect(constraint.lhs)
        collect(constraint.rhs)
    for coordinate in builder.coordinates:
        if coordinate.symbol not in used:
            raise builder.error(
                f"nothing depends on the coordinate '{coordinate.name}'",
                coordinate.span,
                hint="use it in a position, an element or a constraint, or remove it",
                code="E207",
            )


def check_gravity(builder: Draft) -> None:
    """Warn where gravity cannot act as written."""
    gravity = builder.elements_of_kind(m.Gravity)
    if not gravity:
        return
    g = gravity[0]
    acts = False
    for element in builder.elements:
        if not isinstance(element, (m.Mass, m.Body)):
            continue
        scalar = not isinstance(element.position, m.Vec)
        if scalar and g.line_axis is None:
            builder.warn(
                "gravity cannot act on a mass at a scalar position: its line has no stated direction",
                element.span,
                "say which way is down, e.g. 'gravity g along x', or give the mass a 2-D point",
            )
        elif not scalar and g.line_axis is not None and g.direction is None and element.position.components:
            builder.warn(
                "gravity along a coordinate acts only on scalar positions, not on this point",
                element.span,
                "give a direction vector instead, e.g. 'gravity g along (0, -1)'",
            )
        elif not scalar and not element.position.components:
            continue
        elif not scalar and not g.reaches(len(element.position.components)):
            builder.warn(
                "gravity along z cannot act on a point in the plane",
                element.span,
                "give the point three coordinates, or gravity a direction in the plane, e.g. 'gravity g along -y'",
            )
        else:
            acts = True
    if not acts:
        raise builder.error(
            "gravity acts on nothing: no mass or body it can pull",
            g.span,
            hint="give the masses positions gravity acts on (a 2-D point, or a line with 'gravity g along x'), "
            "or remove the line",
            code="E207",
        )


def _angle_coordinates(builder: Draft) -> set:
    """Coordinates used as angles: inside sin/cos/tan, or as the angle of a body, rotor or torsion."""
    symbols = {c.symbol: c for c in builder.coordinates}
    angles = set()

    def collect(value):
        if isinstance(value, m.Vec):
            for c in value.components:
                collect(c)
        elif value is not None and hasattr(value, "atoms"):
            for call in value.atoms(sp.sin, sp.cos, sp.tan):
                angles.update(s for s in call.atoms(sp.core.function.AppliedUndef) if s in symbols)

    for element in builder.elements:
        for attr in vars(element).values():
            collect(attr)
        angle = getattr(element, "angle", None)
        if angle is not None and hasattr(angle, "atoms"):
            angles.update(s for s in angle.atoms(sp.core.function.AppliedUndef) if s in symbols)
    for constraint in builder.constraints:
        collect(constraint.lhs)
        collect(constraint.rhs)
    return {symbols[s].name for s in angles}


def check_degrees(builder: Draft) -> None:
    """``about theta = 180``: a starting angle beyond a turn is most likely meant in degrees."""
    angles = _angle_coordinates(builder) if builder.about else set()
    for name, value in builder.about.items():
        if name not in angles or value.free_symbols or abs(value) <= 2 * sp.pi or "about " + name in builder.quantities:
            continue
        span, source = builder.about_places[name]
        shown = sp.sstr(value)
        builder.warnings.append(
            ProblemWarning(
                f"about {name} = {shown}: angles are in radians ({shown} rad is"
                f" {float(abs(value) / (2 * sp.pi)):.1f} turns)",
                span,
                hint=f"for {shown}° write {sp.sstr(value * sp.pi / 180)}, or {shown} deg",
                source=source,
                code="W202",
            )
        )


def check_inertias(builder: Draft) -> None:
    """A mass or moment of inertia must be positive: one that is certainly negative or not real is
    refused with its line (M would not be positive definite, and every frequency wrong); one whose
    sign cannot be decided from the parameters (taken positive) is warned about."""
    values = {p.symbol: p.value for p in builder.parameters if p.value is not None}
    for element in builder.elements:
        for attr, what in (("mass", "mass"), ("inertia", "moment of inertia")):
            value = getattr(element, attr, None) if isinstance(element, (m.Mass, m.Body, m.Rotor)) else None
            if not isinstance(value, sp.Basic) or value.atoms(sp.core.function.AppliedUndef):
                continue
            value = value.xreplace(values)
            if value.is_extended_real is False or value.is_negative:
                why = "is not a real number" if value.is_extended_real is False else "is negative"
                raise builder.error(
                    f"a {what} must be positive, and {sp.sstr(value)} {why}",
                    element.span,
                    hint="parameters without values are taken as positive; check the signs and square roots",
                    code="E204",
                )
            if value.is_positive is None and not value.is_zero:
                builder.warnings.append(
                    ProblemWarning(
                        f"the sign of the {what} {sp.sstr(value)} cannot be decided: it is taken as positive",
                        element.span,
                        hint="give the parameters values to check it",
                        source=builder.source,
                        code="W203",
                    )
                )
