"""Lagrange's equations d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q + Σλ ∂g/∂q, in full nonlinear form."""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from vibcalc.deadline import TIMED_OUT, DeadlineExpired
from vibcalc.mechanics.energies import Energies, Mechanics
from vibcalc.mechanics.tidy import tidy


@dataclass(frozen=True)
class LagrangeEquation:
    """The equation of one generalized coordinate and the derivatives it is made of."""

    coordinate: str
    dL_dqdot: sp.Expr  # ∂L/∂q̇
    ddt_dL_dqdot: sp.Expr  # d/dt(∂L/∂q̇)
    dL_dq: sp.Expr  # ∂L/∂q
    equation: sp.Eq


@dataclass(frozen=True)
class LagrangesEquations:
    """Lagrange's equations of a system, one per generalized coordinate."""

    per_coordinate: tuple[LagrangeEquation, ...]
    multipliers: tuple  # λ(t), one per implicit constraint

    @property
    def equations(self) -> list[sp.Eq]:
        """The equations, one per generalized coordinate."""
        return [e.equation for e in self.per_coordinate]


def lagranges_equations(mech: Mechanics, energies: Energies) -> LagrangesEquations:
    """d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q + Σλ ∂g/∂q for each generalized coordinate, tidied.

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.mechanics import Mechanics
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x"))
    >>> mech.equations_of_motion
    [Eq(k*x(t) + m*Derivative(x(t), (t, 2)), 0)]
    """
    L = energies.lagrangian
    D = energies.dissipation
    t = mech.t
    per_coordinate = []
    deadline = mech.deadline

    def bounded(fn, done: int):
        """A derivative within what is left of the run (one of a 15-link chain takes seconds)."""
        outcome = deadline.attempt(fn, share=max(deadline.remaining(), 0.0))
        if outcome.ok:
            return outcome.value
        if outcome.reason == TIMED_OUT:
            raise DeadlineExpired(
                f"the analysis took longer than its time budget of {deadline.seconds:g} s: Lagrange's "
                f"equations did not finish in time ({done} of {len(mech.q)} coordinates done)"
            )
        return fn()  # sympy's own failure: let it show as it did before

    for i, (q, qd) in enumerate(zip(mech.q, mech.qd)):
        dL_dqd = tidy(bounded(lambda qd=qd: L.diff(qd), i), deadline)
        ddt = tidy(bounded(lambda d=dL_dqd: d.diff(t), i), deadline)
        dL_dq = tidy(bounded(lambda q=q: L.diff(q), i), deadline)
        lhs = ddt - dL_dq
        if D != 0:
            dD = tidy(D.diff(qd), mech.deadline)
            if dD != 0:
                lhs += dD
        rhs_terms = []
        for lam, (g, _) in zip(mech.multipliers, mech.reduction.implicit):
            coefficient = tidy(g.diff(q), mech.deadline)
            if coefficient != 0:
                rhs_terms.append(lam * coefficient)
        rhs = energies.generalized_forces[i] + sp.Add(*rhs_terms)
        equation = sp.Eq(tidy(lhs, mech.deadline), tidy(rhs, mech.deadline))
        per_coordinate.append(LagrangeEquation(q.func.__name__, dL_dqd, ddt, dL_dq, equation))
    return LagrangesEquations(tuple(per_coordinate), tuple(mech.multipliers))
