"""The working of a member coupled to lumped elements: the lumped T and V in the coordinates and the
member's points, their constant M and K, and how they join the member's finite elements."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Labelled, Step

if TYPE_CHECKING:
    from vibcalc.analysis.continuum import MemberAnalysis

STAGE = "continuum"


def coupling_steps(result: MemberAnalysis) -> list[Step]:
    """The lumped part's energies and matrices, and the assembly with the elements."""
    coupling = result.coupling
    names = [*coupling.coordinates, *(name for name, _ in coupling.points)]
    energies = [Labelled("T", coupling.kinetic), Labelled("V", coupling.potential)]
    if coupling.damping:
        energies.append(Labelled("D", coupling.dissipation))
    if coupling.generalized:
        energies += [Labelled(f"Q_{z}", Q) for z, Q in zip(coupling.coordinates, coupling.generalized, strict=True)]
    points = ", ".join(f"{name} = the member's displacement at x = {at:.12g}" for name, at in coupling.points)
    matrices = [
        Labelled(f"M ({', '.join(coupling.coordinates)})", matrix_of(coupling.mass)),
        Labelled(f"K ({', '.join(names)})", matrix_of(coupling.stiffness)),
    ]
    if coupling.damping:
        matrices.append(Labelled(f"C ({', '.join(names)})", matrix_of(coupling.damping)))
    return [
        Step(
            "Lumped elements beside the member",
            energies,
            f"T and V of the lumped elements in their coordinates and the member's points ({points}); "
            "quadratic with constant coefficients (checked), so their M and K hold at every equilibrium"
            + ("; Rayleigh's dissipation D gives C (Q_D = −∂D/∂q̇)" if coupling.damping else "")
            + ("; Q the generalized forces of the lumped forces" if coupling.generalized else ""),
            STAGE,
        ),
        Step(
            "Coupling",
            matrices,
            "T = ½ q̇ᵀ M q̇, V = ½ [q; p]ᵀ K [q; p]; the finite elements have a node at each point, whose "
            "displacement is p: K's p rows and columns add to the elements' K at those degrees of freedom, the "
            "coordinates' rows border them (one Lagrangian for the whole system)"
            + ("; D = ½ [q̇; ṗ]ᵀ C [q̇; ṗ] joins them the same way" if coupling.damping else ""),
            STAGE,
        ),
    ]


def matrix_of(rows) -> sp.Matrix:
    """Numbers as they read: whole ones as integers, the rest to 12 digits."""
    return sp.Matrix([[sp.Integer(int(v)) if float(v).is_integer() else sp.Float(v, 12) for v in row] for row in rows])
