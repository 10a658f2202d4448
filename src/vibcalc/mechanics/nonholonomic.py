"""Velocity (nonholonomic) constraints in the generalized coordinates: A(q) q̇ = 0 and Lagrange's
equations with their multipliers,

    d/dt(∂L/∂q̇ᵢ) − ∂L/∂qᵢ + ∂D/∂q̇ᵢ = Qᵢ + Σᵣ λᵣ Aᵣᵢ,   Σᵢ Aᵣᵢ q̇ᵢ = 0,

n + r equations for the n coordinates and the r multipliers (the constraint forces). The analysis
eliminates the multipliers (:mod:`vibcalc.analysis.nonholonomic`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import sympy as sp

from vibcalc import model as m
from vibcalc.mechanics.constraints import Reduction, multiplier_functions


class ConstrainedSystem(Protocol):
    """What the rows and the equations are built from (a :class:`~vibcalc.mechanics.Mechanics`)."""

    problem: m.Problem

    @property
    def t(self) -> Any: ...

    @property
    def q(self) -> list: ...

    @property
    def qd(self) -> list: ...

    @property
    def reduction(self) -> Reduction: ...

    @property
    def equations_of_motion(self) -> list: ...

    def substitute(self, expr: Any) -> Any: ...


@dataclass(frozen=True)
class VelocityRows:
    """The velocity constraints' rows in the generalized coordinates, A, λ and the equations with λ."""

    rows: tuple  # Σ Aᵣᵢ q̇ᵢ, one per row (= 0)
    sources: tuple[m.VelocityConstraint, ...]  # the statement of each row
    labels: tuple[str, ...]  # what each row says
    matrix: sp.Matrix  # A(q(t)), r × n
    multipliers: tuple  # λᵣ(t)
    equations: tuple  # Lagrange's equations with Σ λᵣ Aᵣᵢ on the right, then the rows = 0


def velocity_rows(mech: ConstrainedSystem) -> VelocityRows:
    """The rows of ``mech``'s velocity constraints (eliminated coordinates substituted), A and the equations.

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.mechanics import Mechanics
    >>> mech = Mechanics(load("coordinates: x, y\\nparameters: m\\nmass m at (x, y)\\nconstraint x' = y'"))
    >>> velocity_rows(mech).matrix
    Matrix([[1, -1]])
    """
    problem = mech.problem
    rows, sources, labels = [], [], []
    for constraint in problem.velocity_constraints:
        for row, label in zip(constraint.rows, constraint.labels):
            rows.append(sp.expand(mech.substitute(row)))
            sources.append(constraint)
            labels.append(label)
    A = sp.Matrix(len(rows), len(mech.qd), lambda r, i: rows[r].coeff(mech.qd[i]))
    taken = len(mech.reduction.implicit)
    lam = multiplier_functions(problem, mech.t, taken + len(rows))[taken:]
    equations = []
    for i, eq in enumerate(mech.equations_of_motion):
        forces = sp.Add(*(lam[r] * A[r, i] for r in range(len(rows)) if A[r, i] != 0))
        equations.append(sp.Eq(eq.lhs, eq.rhs + forces) if forces != 0 else eq)
    equations += [sp.Eq(row, 0) for row in rows]
    return VelocityRows(tuple(rows), tuple(sources), tuple(labels), A, tuple(lam), tuple(equations))
