"""The error bounds of a finite-element member's mode shapes (:class:`ShapeBounds`): each number's change
against the same shape on the mesh with half the elements (:func:`half_mesh`), by ``freq``'s rule
(:func:`~vibcalc.analysis.continuum.error_bound`), so that ``modes`` prints only the digits it supports.

>>> from vibcalc.analysis.continuum import error_bound
>>> error_bound(7e-9, 4, 128, 1.0)  # a change of 7e-9 against 64 Hermite elements: within 1e-9
1e-09
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum import MemberAnalysis


@dataclass(frozen=True)
class ShapeBounds:
    """The error bound of each number of a finite-element :class:`~vibcalc.analysis.continuum.shapes.Shape`,
    shaped as those numbers: its change against the same shape on the mesh with half the elements by ``freq``'s rule
    (:func:`~vibcalc.analysis.continuum.error_bound`), at least the round-off; ``inf`` where the two meshes'
    shapes do not pair (another count of nodes)."""

    values: tuple[float, ...]
    mass_normalised: tuple[float, ...]
    scale: float
    nodes: tuple[float, ...]
    lumped: tuple[float, ...] = ()
    lumped_mass_normalised: tuple[float, ...] = ()


def half_mesh(analysis: MemberAnalysis) -> MemberAnalysis:
    """``analysis`` as its convergence table's mesh with half the finest's elements gave it: that mesh last,
    each flexible mode's ω that mesh's."""
    from dataclasses import replace

    table = analysis.convergence
    assert table is not None and len(table.elements) >= 2
    coarse = iter(table.omegas[-2])
    modes = tuple(md if md.kind == "rigid-body" else replace(md, omega=next(coarse)) for md in analysis.modes)
    return replace(
        analysis, modes=modes, convergence=replace(table, elements=table.elements[:-1], omegas=table.omegas[:-1])
    )


def shape_bounds(fine: Any, coarse: Any, order: int, elements: int, length: float) -> ShapeBounds:
    """Each number's bound from its change between the :class:`~vibcalc.analysis.continuum.shapes.Shape`
    ``coarse`` (half the elements) and ``fine``, by freq's rule:
    |change|/(2ᵖ⁻¹ − 1), at least the round-off 10 ε N² of the mode's largest value in that normalisation
    (of the ``length`` for the nodes); φ's from its largest change along the plotted curve, one bound for
    every station."""
    from vibcalc.analysis.continuum import error_bound

    def each(a: tuple[float, ...], b: tuple[float, ...], scale: float) -> tuple[float, ...]:
        if len(a) != len(b):
            return tuple(math.inf for _ in a)
        return tuple(error_bound(x - y, order, elements, scale) for x, y in zip(a, b, strict=True))

    # φ's bound is its largest change along the whole curve: a station's own change can be too small for its
    # error (mode 6 of the spring-mass cantilever at x = 0.95: 1.06e-7 off, changed 5.5e-7, not the 7× or more
    # the rule assumes; the largest change along it, 4.5e-6, covers it)
    change = max((abs(x - y) for x, y in zip(fine.curve, coarse.curve, strict=True)), default=0.0)
    along = error_bound(change, order, elements, 1.0)
    return ShapeBounds(
        tuple(along for _ in fine.values),
        tuple(along * fine.scale for _ in fine.values),
        error_bound(fine.scale - coarse.scale, order, elements, fine.scale),
        each(fine.nodes, coarse.nodes, length),
        each(fine.lumped, coarse.lumped, 1.0),
        each(fine.lumped_mass_normalised, coarse.lumped_mass_normalised, fine.scale),
    )
