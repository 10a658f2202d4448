"""The numbers ``--export`` writes: M, C, G, K at the equilibrium, the state-space A and B (LinearSystem)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.response.excitation import OMEGA, as_sympy, excitation
from vibcalc.analysis.support import to_numpy
from vibcalc.errors import PhysicsError, VibcalcError

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis


@dataclass(frozen=True)
class LinearSystem:
    """M, C, G, K at the equilibrium, the state-space A (and B for harmonic forces) as numbers."""

    coordinates: tuple[str, ...]  # the rows of M, C, G, K (u1, u2... on a constraint's tangent space)
    equilibrium: tuple[tuple[str, float], ...]  # the generalized coordinates' values there
    mass: Any
    damping: Any
    gyroscopic: Any
    stiffness: Any
    state: Any | None  # A of x' = A x + B u, x = (q, q'); None when M is singular
    inputs: Any | None = None  # B, u = (cos Ωt, sin Ωt) at the file's frequency
    frequency: float | None = None  # Ω of B, rad/s


def linear_system(analysis: Analysis) -> LinearSystem:
    """The numbers of the linearization for export; refuses a matrix with symbols and no values."""
    import numpy as np

    lin = analysis.linearization
    source = analysis.problem.source
    values = analysis.values

    def numbers(matrix: sp.Matrix, name: str) -> Any:
        try:
            return to_numpy(matrix, values)
        except VibcalcError as exc:
            raise PhysicsError(
                f"cannot export {name}: it is symbolic ({exc.message.removeprefix('numbers need ')})",
                hint="give the parameters values (in the file or with --set) to export numbers",
                source=source,
            ) from None

    M = numbers(lin.mass_matrix, "M")
    C = numbers(lin.damping_matrix, "C")
    G = numbers(lin.gyroscopic_matrix, "G")
    K = numbers(lin.stiffness_matrix, "K")
    eq = []
    for q, value in analysis.search.chosen.values.items():
        try:
            eq.append((str(q), float(as_sympy(value).xreplace(values))))
        except TypeError:
            raise PhysicsError(
                f"cannot export the equilibrium: {q} = {sp.sstr(value)} is symbolic",
                hint="give the parameters values (in the file or with --set) to export numbers",
                source=source,
            ) from None
    n = M.shape[0]
    A = B = None
    frequency = None
    if n and np.linalg.matrix_rank(M) == n:
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ (C + G)]])
        found = None
        if analysis.time_variation.kind == "forced":
            try:
                found = excitation(analysis)
            except VibcalcError:  # not one harmonic: no B
                found = None
        own = values.get(found.symbol) if found is not None else None
        if found is not None and own is not None:
            frequency = float(own * found.scale)
            F = np.array([complex(e) for e in found.amplitude.xreplace({OMEGA: frequency})])
            if lin.tangent_basis is not None:
                F = numbers(lin.tangent_basis, "the tangent basis").T @ F
            lower = np.stack([Minv @ F.real, -(Minv @ F.imag)], axis=1)
            B = np.vstack([np.zeros((n, 2)), lower])
    return LinearSystem(tuple(lin.coordinates), tuple(eq), M, C, G, K, A, B, frequency)
