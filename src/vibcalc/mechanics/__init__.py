"""Mechanics: constraints, generalized coordinates, T, V, D, Q and Lagrange's equations.

Reads a :class:`~vibcalc.model.Problem`; knows nothing of rendering and
writes no working. Stages, each a module with one job:

* :mod:`~vibcalc.mechanics.constraints` — which coordinates the constraints
  eliminate (:class:`Reduction`);
* :mod:`~vibcalc.mechanics.energies` — the problem in its generalized
  coordinates (:class:`Mechanics`) and its totals T, V, D, Q, L
  (:class:`Energies`);
* :mod:`~vibcalc.mechanics.lagrange` — Lagrange's equations
  (:class:`LagrangesEquations`);
* :mod:`~vibcalc.mechanics.nonholonomic` — velocity constraints A(q) q̇ = 0 and the equations with their
  multipliers (:class:`VelocityRows`);
* :mod:`~vibcalc.mechanics.tidy` — expressions written as a person writes them.
"""

from vibcalc.mechanics.constraints import Reduction, applied_functions, reduce_constraints
from vibcalc.mechanics.energies import Energies, InertialPart, Mechanics, ScalarTerm, energies
from vibcalc.mechanics.lagrange import LagrangeEquation, LagrangesEquations, lagranges_equations
from vibcalc.mechanics.tidy import tidy

__all__ = [
    "Energies",
    "InertialPart",
    "LagrangeEquation",
    "LagrangesEquations",
    "Mechanics",
    "Reduction",
    "ScalarTerm",
    "applied_functions",
    "energies",
    "lagranges_equations",
    "reduce_constraints",
    "tidy",
]
