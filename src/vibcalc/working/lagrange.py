"""The working of Lagrange's equations, one per generalized coordinate."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import sympy as sp

from vibcalc.mechanics import LagrangesEquations
from vibcalc.steps import Labelled, Step, ordered_sum, partial, symbol_text


def labelled(label: tuple[str, str], expr: Any) -> Labelled:
    """A :class:`~vibcalc.steps.Labelled` expression from a (text, LaTeX) label."""
    text, latex = label
    return Labelled(text, expr, latex)


def lagrange_steps(lagrange: LagrangesEquations, q: Iterable[Any] = (), constraint: str = "g") -> list[Step]:
    """∂L/∂q̇, d/dt(∂L/∂q̇), ∂L/∂q for each coordinate, then the equations (``constraint``: the constraint
    function's letter, :func:`~vibcalc.working.model.constraint_name`)."""
    steps = []
    for e in lagrange.per_coordinate:
        name = e.coordinate
        steps.append(
            Step(
                f"Lagrange's equation for {symbol_text(name)}",
                [
                    labelled(partial("L", name, velocity=True), e.dL_dqdot),
                    labelled(partial("L", name, velocity=True, time_derivative=True), e.ddt_dL_dqdot),
                    labelled(partial("L", name), e.dL_dq),
                    *([] if e.dD_dqdot is None else [labelled(partial("D", name, velocity=True), e.dD_dqdot)]),
                ],
                f"for the generalized coordinate {symbol_text(name)}"
                + ("" if e.dD_dqdot is None else ", with ∂D/∂q̇ of the Rayleigh dissipation function D"),
                "lagrange",
            )
        )
    steps.append(
        Step(
            "Lagrange's equations",
            [textbook_order(eq, q) for eq in lagrange.equations],
            "d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q"
            + (
                f" + {_multiplier_text(lagrange.multipliers)} ∂{symbol_text(constraint)}/∂q"
                if lagrange.multipliers
                else ""
            )
            + ", in full nonlinear form",
            "lagrange",
        )
    )
    return steps


def _multiplier_text(multipliers: Iterable[Any]) -> str:
    """The multiplier by its name (μ when a coordinate is called lambda); several as Σλ."""
    names = [symbol_text(lam.func.__name__) for lam in multipliers]
    return names[0] if len(names) == 1 else "Σλ"


def textbook_order(expr: Any, q: Iterable[Any]) -> Any:
    """The terms of an equation's left side as a textbook orders them: inertia (q̈),
    then velocity terms (q̇), stiffness (q), loads — ``m·r̈ − m·r·θ̇² + k·r − k·l₀ − m·g·cos θ``."""
    if isinstance(expr, sp.Equality):
        return sp.Eq(textbook_order(expr.lhs, q), expr.rhs, evaluate=False)
    t = sp.Symbol("t")
    q = list(q)
    accelerations = {c.diff(t, 2) for c in q}
    velocities = {c.diff(t) for c in q}

    def rank(term: Any) -> int:
        derivatives = term.atoms(sp.Derivative)
        if derivatives & accelerations:
            return 0
        if derivatives & velocities:
            return 1
        if any(term.has(c) for c in q):
            return 2
        return 3

    terms = sp.Add.make_args(expr)
    if len(terms) < 2:
        return expr
    ordered = sorted(sp.Add(*terms).as_ordered_terms(), key=rank)  # stable: within a group, sympy's order
    return ordered_sum(ordered)
