"""The working of several members coupled by lumped elements: each member's elements and ends, the lumped
T and V in the coordinates and the members' points, their constant M and K, the assembly and the count."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Labelled, Step
from vibcalc.working.coupled import STAGE, matrix_of

if TYPE_CHECKING:
    from vibcalc.analysis.continuum.structure import StructureAnalysis


def structure_steps(result: StructureAnalysis) -> list[Step]:
    """The members, the lumped part's energies and matrices, the assembly, and the finite elements' count."""
    coupling = result.coupling
    table = result.convergence
    steps = []
    for i, (part, elements) in enumerate(zip(result.parts, result.elements, strict=True)):
        member = part.member
        points = [
            f"{name} at x = {at:.12g}"
            for (name, at), owner in zip(coupling.points, result.owners, strict=True)
            if owner == i
        ]
        element = "Hermite cubic" if member.kind == "beam" else "linear"
        steps.append(
            Step(
                f"The {member.kind} {member.name}",
                [member_equation(member), *(Labelled(name, _number(value)) for name, value in part.values)],
                f"its equation of motion and values; ends {member.ends[0]}, {member.ends[1]}; {elements} {element} "
                "elements, consistent mass"
                + (f", a node at each of its points ({', '.join(points)})" if points else "")
                + ("; each element's K and M by 6-point Gauss–Legendre quadrature" if part.tapered else ""),
                STAGE,
            )
        )
    names = [*coupling.coordinates, *(name for name, _ in coupling.points)]
    steps.append(
        Step(
            "Lumped elements between the members",
            [Labelled("T", coupling.kinetic), Labelled("V", coupling.potential)],
            "T and V of the lumped elements in their coordinates and the members' points (each point the "
            "member's displacement there); quadratic with constant coefficients (checked)",
            STAGE,
        )
    )
    matrices = [Labelled(f"K ({', '.join(names)})", matrix_of(coupling.stiffness))]
    if coupling.coordinates:
        matrices.insert(0, Labelled(f"M ({', '.join(coupling.coordinates)})", matrix_of(coupling.mass)))
    steps.append(
        Step(
            "Coupling",
            matrices,
            "K = diag(K₁, K₂, …, 0) + Eᵀ K_l E, M = diag(M₁, M₂, …, M_q): each member's element matrices on "
            "the block diagonal, the lumped K added at the points' degrees of freedom (E picks them), the "
            "coordinates' rows border them (one Lagrangian for the whole structure)",
            STAGE,
        )
    )
    sigma, below = result.sturm
    mesh = "/".join(str(n) for n in result.elements)  # each member's, in the file's order
    steps.append(
        Step(
            "Finite elements",
            [Labelled(f"ω_{md.index} ({mesh} elements)", sp.Float(md.omega, 12)) for md in result.modes],
            "the finest mesh's values (the answer shows the digits its convergence table supports); "
            f"{below} eigenvalues below σ = {sigma:.6g} (with the points and coordinates last: the negative "
            "pivots of each member's banded block of K − σM plus the negative eigenvalues of the Schur "
            f"complement on the points and coordinates: none skipped); the error falls as h^{table.order}",
            STAGE,
        )
    )
    return steps


def _number(value: float) -> sp.Expr:
    """A value as it reads: a whole one as an integer, the rest to 12 digits."""
    return sp.Integer(int(value)) if float(value).is_integer() else sp.Float(value, 12)


def member_equation(member) -> sp.Eq:
    """A member's equation of motion in its own field (``a(x, t)`` for the member a) and its properties as
    written (a tapered one's functions of x inside the derivatives)."""
    from vibcalc.lang.members import POSITION

    x, t = POSITION, sp.Symbol("t")
    field = sp.Function(member.name)(x, t)
    (_, k), (_, rho) = member.properties
    order = 4 if member.kind == "beam" else 2
    if x in k.free_symbols:  # tapered: (EI(x) w'')'' + ρA(x) ẅ = 0, (k(x) u')' = m(x) ü
        inner = k * sp.Derivative(field, x, order // 2)
        strain = sp.Derivative(inner, x, order // 2)
    else:
        strain = k * sp.Derivative(field, x, order)
    if member.kind == "beam":
        return sp.Eq(strain + rho * sp.Derivative(field, t, 2), 0)
    return sp.Eq(rho * sp.Derivative(field, t, 2), strain)
