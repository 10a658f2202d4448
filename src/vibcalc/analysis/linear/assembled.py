"""Big linear systems of point masses and springs, assembled numerically: M and K without the symbolic path.

A chain written with a family and loops (``for i in 1..N-1: spring k stretch x[i+1] - x[i]``) is N copies
of one cell, each a mass m ẋᵢ²/2 or a spring k (Σ aⱼ xⱼ)²/2 whose stretch is linear in the coordinates.
Such a cell's contribution to M or K is its coefficients' outer product, m a aᵀ or k a aᵀ: it is read
from each element's expression (its linear coefficients, numbers once the parameters have their values)
and added into sparse triplets, instead of building T and V of N cells symbolically and differentiating
them. :func:`assembled_system` is the rule, a function of the system alone: every element a point mass
on one line or a spring given by its stretch, every position and stretch linear in the coordinates with
numeric coefficients (a stretch without a constant part: no preload moves the equilibrium off q = 0),
positive masses, no constraint, damper, force, gravity or time, :data:`ASSEMBLED_FROM` coordinates or
more, K banded within the banded solver's limit and positive definite (q = 0 is then the one
equilibrium, and stable). Anything else returns None and takes the general path.

The springs are kept too (each one's k and its stretch's coefficients, K = Sᵀ diag(k) S): the energy of a
shape summed spring by spring, k (x_{i+1} − x_i)², keeps its relative accuracy where K φ, a difference of
numbers of ‖K‖'s size, does not (:func:`~vibcalc.numeric.eigen.rayleigh_refined` uses it).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc import model as m
from vibcalc.numeric.eigen import BANDED_FROM
from vibcalc.records import frozen_record

if TYPE_CHECKING:
    from vibcalc.mechanics import Mechanics

ASSEMBLED_FROM = BANDED_FROM  # below, the general path is as quick and gives the closed forms it can
# the lowest ω² of K φ = ω² M φ, against the largest |Kᵢⱼ/Mᵢᵢ|, must be clear of the zero tolerance
# (1e-11) by a factor of 100: a nearly free system goes to the general path, whose classification decides it
# (a fixed-fixed chain of N equal cells has the ratio ≈ (π/(N+1))²/2: 5e-8 for N = 10,000)
DEFINITE_MARGIN = 1e-9


@frozen_record
class AssembledSystem:
    """M (its diagonal) and K (sparse, symmetric, banded) of a linear system of masses and springs, in
    floats, over the generalized coordinates in their order."""

    names: tuple[str, ...]
    mass_diagonal: Any  # numpy array, n
    stiffness: Any  # scipy.sparse CSR matrix, n × n
    band: int  # the largest |i − j| of K's nonzero entries
    # one row a spring: its stretch's coefficients (scipy.sparse CSR, springs × n), and its k (numpy array)
    springs: Any = None
    spring_stiffness: Any = None

    @property
    def size(self) -> int:
        """The number of coordinates."""
        return len(self.names)


def _linear_coefficients(expr: Any, index: dict, values: dict, constant: bool = False) -> dict[int, float] | None:
    """{coordinate index: coefficient} of an expression linear and homogeneous in the coordinates, with
    numeric coefficients; None for anything else (a product, a function, a symbol, a constant part unless
    ``constant`` allows one)."""
    if isinstance(expr, int | float):  # a number the model kept as Python's (the model's values are sympy's)
        expr = sp.Integer(expr) if isinstance(expr, int) else sp.Float(expr)
    if not isinstance(expr, sp.Expr):
        return None
    expr = expr.xreplace(values) if values else expr
    out: dict[int, float] = {}
    for term, coefficient in expr.as_coefficients_dict().items():
        if constant and term is sp.S.One and coefficient.is_Number:
            continue
        j = index.get(term)
        if j is None or not coefficient.is_Number:
            return None
        out[j] = out.get(j, 0.0) + float(coefficient)
    return out


def _number(expr: Any, values: dict) -> float | None:
    value = expr.xreplace(values) if values and hasattr(expr, "xreplace") else expr
    return float(value) if getattr(value, "is_Number", False) and value.is_finite else None


def _contributions(mech: Mechanics, index: dict, values: dict):
    """(mass triplets, stiffness triplets, springs: (k, {coordinate index: coefficient}) each), or None
    when an element is not a linear mass or spring."""
    mass: dict[int, float] = {}
    stiffness: list[tuple[int, int, float]] = []
    springs: list[tuple[float, dict[int, float]]] = []
    for element in mech.problem.elements:
        if isinstance(element, m.Mass) and not isinstance(element.position, m.Vec):
            weight = _number(element.mass, values)
            # the position's constant part (where the line starts) does not move: only its velocity counts
            a = _linear_coefficients(mech.substitute(element.position), index, values, constant=True)
            if weight is None or weight <= 0 or a is None or len(a) != 1:
                return None  # several coordinates in one mass's position couple M: the general path
            ((j, aj),) = a.items()
            mass[j] = mass.get(j, 0.0) + weight * aj * aj
        elif isinstance(element, m.Spring) and element.stretch is not None:
            k = _number(element.stiffness, values)
            a = _linear_coefficients(mech.substitute(element.stretch), index, values)
            if k is None or a is None:
                return None
            springs.append((k, a))
            items = sorted(a.items())
            for p, (i, ai) in enumerate(items):
                stiffness.append((i, i, k * ai * ai))
                for j, aj in items[p + 1 :]:
                    kij = k * ai * aj  # once, for both (i, j) and (j, i): K stays exactly symmetric
                    stiffness.append((i, j, kij))
                    stiffness.append((j, i, kij))
        else:
            return None
    return mass, stiffness, springs


def assembled_system(mech: Mechanics, smallest: int = ASSEMBLED_FROM) -> AssembledSystem | None:
    """The system's M and K assembled numerically, when :mod:`this module's rule <vibcalc.analysis.linear.assembled>`
    allows (``smallest``: the fewest coordinates it takes); None sends it to the general path."""
    problem = mech.problem
    reduction = mech.reduction
    n = reduction.degrees_of_freedom
    if (
        n < smallest
        or not problem.fully_numeric
        or problem.constraints
        or problem.velocity_constraints
        or problem.steady
        or problem.members
        or reduction.eliminated
        or reduction.implicit
    ):
        return None
    generalized = reduction.generalized
    index = {c.symbol: j for j, c in enumerate(generalized)}
    if len(index) != n:
        return None
    found = _contributions(mech, index, problem.values)
    if found is None:
        return None
    mass, triplets, springs = found
    if len(mass) != n:
        return None  # a coordinate without inertia: the general path condenses it or refuses
    import numpy as np
    from scipy import sparse

    diagonal = np.array([mass[j] for j in range(n)])
    if np.min(diagonal) <= 1e-12 * np.max(diagonal):
        return None  # the general path's mass check calls this singular: let it say so
    if triplets:
        rows, cols, entries = (np.array(column) for column in zip(*triplets))
    else:
        rows = cols = np.zeros(0, dtype=int)
        entries = np.zeros(0)
    K = sparse.coo_array((entries, (rows, cols)), shape=(n, n)).tocsr()
    K.sum_duplicates()
    K.eliminate_zeros()
    coo = K.tocoo()
    band = int(np.max(np.abs(coo.row - coo.col))) if coo.nnz else 0
    if band > max(1, n // 8) or not np.all(np.isfinite(coo.data)):
        return None  # the dense path's banded solver would not take it either (a chain is tridiagonal at any n)
    stretches = [(row, j, coefficient) for row, (_, a) in enumerate(springs) for j, coefficient in a.items()]
    coefficients = np.array([c for _, _, c in stretches], dtype=float)
    at = (np.array([r for r, _, _ in stretches], dtype=int), np.array([j for _, j, _ in stretches], dtype=int))
    S = sparse.csr_array((coefficients, at), shape=(len(springs), n))
    k = np.array([k for k, _ in springs], dtype=float)
    system = AssembledSystem(tuple(c.name for c in generalized), diagonal, K, band, S, k)
    if not _definite(system):
        return None
    return system


def _definite(system: AssembledSystem) -> bool:
    """Whether K is positive definite with a clear margin (q = 0 the one equilibrium, stable)."""
    import numpy as np

    from vibcalc.numeric.eigen import banded_lowest

    coo = system.stiffness.tocoo()
    if not coo.nnz:
        return False
    scale = float(np.max(np.abs(coo.data / system.mass_diagonal[coo.row])))
    lowest = banded_lowest(system.mass_diagonal, system.stiffness, system.band)
    return lowest > DEFINITE_MARGIN * scale


def sympy_matrix(system: AssembledSystem, which: str) -> sp.SparseMatrix:
    """M or K (``which``: mass, stiffness, zero) as the sparse sympy matrix of Floats the report reads."""
    n = system.size
    made: dict[float, sp.Float] = {}  # a chain's few distinct numbers, each made once (11 µs a Float)

    def number(value: float) -> sp.Float:
        if value == 0.0:  # 0.0 and -0.0 are one key: made as given
            return sp.Float(value)
        known = made.get(value)
        if known is None:
            known = made[value] = sp.Float(value)
        return known

    if which == "mass":
        entries = {(j, j): number(float(value)) for j, value in enumerate(system.mass_diagonal)}
    elif which == "stiffness":
        coo = system.stiffness.tocoo()
        entries = {(int(i), int(j)): number(float(v)) for i, j, v in zip(coo.row, coo.col, coo.data)}
    else:
        entries = {}
    return sp.SparseMatrix(n, n, entries)  # the immutable class sympifies every entry again: 20× slower


__all__ = ["ASSEMBLED_FROM", "AssembledSystem", "assembled_system", "sympy_matrix"]
