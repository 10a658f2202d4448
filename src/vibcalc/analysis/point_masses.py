"""The full equations of motion of masses and rotors, in numbers at each state: no symbolic d/dt.

For inertial parts whose positions r(q) do not move with t (T = Σ w/2 |ṙ|², ṙ = J q̇), Lagrange's
equations are M(q) q̈ = f(q, q̇) with M = Σ w JᵀJ and f = −Σ w Jᵀ (J̇ q̇) − ∂V/∂q − ∂D/∂q̇ + Q(q, q̇).
The entries of the sparse Jacobians J = ∂r/∂q (a pendulum's l cos θⱼ, each distinct one once), of
J̇ = Σₖ ∂J/∂qₖ q̇ₖ and of ∂V/∂q + ∂D/∂q̇ − Q are evaluated for a stack of states by one
:func:`~vibcalc.analysis.stacked.stacked_program`; M and f are assembled from them with numpy. Deriving
Lagrange's equations symbolically and generating M(q)'s N² entries cost a 10-link pendulum's ``verify``
about a second; this costs the derivatives of its points' positions. :func:`point_masses` says by a rule
on the system alone whether it applies (no explicit t, no written-out or 3-D rotational kinetic energy,
no implicit constraints, enough work for the route to pay), else None and the caller derives the
equations symbolically.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.forms import StaticForms
from vibcalc.analysis.periodic import depends_on_time
from vibcalc.analysis.stacked import StackedProgram, stacked_program
from vibcalc.analysis.support import floats_for_numpy
from vibcalc.mechanics.derivatives import sparse_derivatives

# the route pays when the Jacobians have this many nonzero entries (rows × coordinates, repeats counted) and
# M depends on q: below it the symbolic equations are small and their right-hand side is cheaper per call (the
# double pendulum's 6 entries: 0.51 s against 0.61 s of verify; the triple pendulum's 12: even; the 4-link
# pendulum's 20: 0.67 s against 0.80 s), and with a constant M (a chain) the symbolic route factorises M once
MIN_JACOBIAN_ENTRIES = 16


@dataclass(frozen=True)
class PointMasses:
    """M(q) = Σ w JᵀJ and f(q, q̇) of a system of inertial parts, for a stack of states (one a row)."""

    n: int
    weights: Any  # (rows,): each component's weight w
    program: StackedProgram  # the distinct entries of J, J̇ and g = ∂V/∂q + ∂D/∂q̇ − Q, of (q, q̇)
    jacobian: tuple  # (rows, columns, outputs) of J's nonzero entries: J[row, column] = output's value
    rate: tuple  # the same for J̇
    forces: Any  # (n,): the outputs of g

    def mass_matrices(self, Y: Any) -> tuple[Any, Any]:
        """M(q) and f(q, q̇) for each state of ``Y`` (shape (count, 2n)): arrays (count, n, n), (count, n)."""
        import numpy as np

        count = Y.shape[0]
        values = self.program(np.ascontiguousarray(Y.T), count)
        rows = len(self.weights)
        J = np.zeros((count, rows, self.n))
        J[:, self.jacobian[0], self.jacobian[1]] = values[self.jacobian[2]].T
        Jdot = np.zeros((count, rows, self.n))
        Jdot[:, self.rate[0], self.rate[1]] = values[self.rate[2]].T
        WJt = (J * self.weights[None, :, None]).transpose(0, 2, 1)
        M = WJt @ J  # batched products: numpy's einsum of these shapes is several times slower
        h = Jdot @ Y[:, self.n :, None]  # J̇ q̇: each component's acceleration at q̈ = 0
        f = -(WJt @ h)[:, :, 0] - values[self.forces].T
        return M, f

    def rates(self, time: Any, Y: Any, extra_inertia: Any = None) -> Any:
        """Y' = (q̇, q̈) for each state (a row) of ``Y``; ``time`` is not read (nothing moves with t)."""
        import numpy as np

        Y = np.asarray(Y, dtype=float)
        M, f = self.mass_matrices(Y)
        if extra_inertia is not None:
            M = M + extra_inertia[None, :, :]
        accelerations = np.linalg.solve(M, f[:, :, None])[:, :, 0]
        return np.concatenate([Y[:, self.n :], accelerations], axis=1)


def point_masses(forms: StaticForms) -> PointMasses | None:
    """The numeric equations of ``forms``'s system (:class:`PointMasses`), or None where they do not apply
    (a rule on the system alone): something moves with t, a kinetic energy that is not Σ w/2 |ṙ|², an
    implicit constraint, a weight without a number, fewer than :data:`MIN_JACOBIAN_ENTRIES` Jacobian
    entries or a constant M, or a node the stacked program cannot write."""
    import numpy as np

    if depends_on_time(forms) or forms.kinetic_user != 0 or forms.constraint_functions or not forms.jacobians:
        return None
    entries = [entry for rows in forms.jacobians for row in rows for entry in row.values()]
    if len(entries) < MIN_JACOBIAN_ENTRIES or not any(
        getattr(e, "free_symbols", set()) & set(forms.q) for e in entries
    ):
        return None
    values = forms.values

    def numbers(expr: Any) -> Any:
        return floats_for_numpy(sp.Add(expr).xreplace(values))  # sp.Add makes a Python number a sympy one

    q, v = forms.q, forms.v
    index = {qi: i for i, qi in enumerate(q)}
    outputs: dict = {}  # each distinct entry once: its place among the program's outputs

    def output(expr: Any) -> int:
        return outputs.setdefault(expr, len(outputs))

    weights: list[float] = []
    jacobian: tuple[list, list, list] = ([], [], [])
    rate: tuple[list, list, list] = ([], [], [])
    known: dict = {}  # each distinct Jacobian entry differentiated once
    for (weight, _), rows in zip(forms.inertial, forms.jacobians):
        w = numbers(weight)
        if w.free_symbols:
            return None
        for row in rows:
            r = len(weights)
            weights.append(float(w))
            for j, entry in row.items():
                entry = numbers(entry)
                if entry.free_symbols - set(q):
                    return None
                for place, value in zip(jacobian, (r, j, output(entry))):
                    place.append(value)
                moving = sp.Add(*[d * v[k] for k, d in sorted(sparse_derivatives(entry, index, known).items())])
                if moving != 0:
                    for place, value in zip(rate, (r, j, output(moving))):
                        place.append(value)
    potential = sparse_derivatives(numbers(forms.potential), index)
    dissipation = sparse_derivatives(numbers(forms.dissipation), {vi: i for i, vi in enumerate(v)})
    forces = []
    for i, Q in enumerate(forms.forces):
        g = potential.get(i, sp.Integer(0)) + dissipation.get(i, sp.Integer(0)) - numbers(Q)
        if g.free_symbols - set(q) - set(v):
            return None
        forces.append(output(g))
    program = stacked_program([*q, *v], list(outputs))
    if program is None:
        return None
    return PointMasses(
        len(q),
        np.array(weights),
        program,
        tuple(np.array(x, dtype=int) for x in jacobian),
        tuple(np.array(x, dtype=int) for x in rate),
        np.array(forces, dtype=int),
    )


def numeric_rates(masses: PointMasses, extra_inertia: Any = None) -> Callable[..., Any]:
    """F(t, Y) -> Y' of ``masses`` (with ``extra_inertia``, an n×n array or None, added to M)."""
    import numpy as np

    extra = None if extra_inertia is None else np.asarray(extra_inertia, dtype=float)

    def rates(time: Any, Y: Any) -> Any:
        return masses.rates(time, Y, extra)

    return rates
