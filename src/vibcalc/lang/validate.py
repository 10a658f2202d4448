"""Checks of the whole model once every statement is built."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc import model as m

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc.lang.build import Builder


def check_coordinates_used(builder: Builder) -> None:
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


def check_gravity(builder: Builder) -> None:
    """Warn where gravity cannot act as written."""
    gravity = builder.elements_of_kind(m.Gravity)
    if not gravity:
        return
    g = gravity[0]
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
        elif not scalar and g.line_axis is not None and element.position.components:
            builder.warn(
                "gravity along a coordinate acts only on scalar positions, not on this point",
                element.span,
                "give a direction vector instead, e.g. 'gravity g along (0, -1)'",
            )
