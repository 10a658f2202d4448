"""The working of velocity (nonholonomic) constraints: the rows A(q) q̇ = 0, Lagrange's equations with
their multipliers, the dependent speeds and B, the multipliers eliminated (Maggi's form, Kane's
equations), the steady motion and its linearization M δü + D δu̇ + K δq = 0."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.mechanics import Mechanics
from vibcalc.steps import Labelled, Step, symbol_text
from vibcalc.working.lagrange import textbook_order

if TYPE_CHECKING:
    from vibcalc.analysis.nonholonomic import ConstrainedMotion

WHY = (
    "Lagrange's equations with multipliers, the multipliers then eliminated by multiplying with Bᵀ "
    "(BᵀAᵀ = 0): Maggi's form, the same equations as Kane's method with the dependent speeds eliminated. "
    "Chosen because it reuses Lagrange's equations of T, V, D and Q as the rest of the working derives them, "
    "and leaves k = n − r first-order equations in the independent speeds, with no multiplier to linearize"
)


def constraint_rows_steps(mech: Mechanics) -> list[Step]:
    """Each statement's rows (= 0) and A(q), with the count s − r of the motion's degrees of freedom."""
    if not mech.problem.velocity_constraints:
        return []
    rows = mech.velocity_rows
    lines = [
        Labelled(f"{source.text}: {label}", sp.Eq(row, 0))
        for row, source, label in zip(rows.rows, rows.sources, rows.labels)
    ]
    lines.append(Labelled("A(q), with A q̇ = 0", rows.matrix))
    problem = mech.problem
    return [
        Step(
            "Velocity constraints",
            lines,
            f"rows linear in the velocities (a rolling disc: the contact point's horizontal velocity, times the "
            f"cosine of the lean; a knife edge: the velocity across the blade); configuration "
            f"{problem.degrees_of_freedom} DOF, motion {problem.degrees_of_freedom} − {len(rows.rows)} = "
            f"{problem.motion_degrees_of_freedom} DOF (independent speeds)",
            "constraints",
        )
    ]


def multiplier_steps(mech: Mechanics, motion: ConstrainedMotion | None) -> list[Step]:
    """Lagrange's equations with Σλᵣ Aᵣᵢ, then the dependent speeds, B and the multipliers eliminated."""
    if not mech.problem.velocity_constraints:
        return []
    rows = mech.velocity_rows
    n = len(mech.q)
    steps = [
        Step(
            "Lagrange's equations with the constraint forces",
            [textbook_order(eq, mech.q) for eq in rows.equations[:n]] + list(rows.equations[n:]),
            "d/dt(∂L/∂q̇ᵢ) − ∂L/∂qᵢ + ∂D/∂q̇ᵢ = Qᵢ + Σᵣ λᵣ Aᵣᵢ, with the velocity constraints: n + r equations "
            "for the coordinates and the multipliers (the constraint forces)",
            "lagrange",
        )
    ]
    if motion is None:
        return steps
    u = sp.Matrix([sp.Symbol(f"{name}'") for name in motion.independent])
    dependent = ", ".join(symbol_text(name) + "'" for name in motion.dependent)
    independent = ", ".join(symbol_text(name) + "'" for name in motion.independent)
    steps.append(
        Step(
            "Independent and dependent speeds",
            [
                Labelled("q̇ = B(q) u, u = (" + independent + ")", motion.speeds),
                *(
                    Labelled(f"{name}'", sp.expand((motion.speeds[i, :] * u)[0, 0]))
                    for i, (name, _) in enumerate(motion.rates)
                    if name in motion.dependent
                ),
            ],
            f"the constraints solved for the dependent speeds {dependent} (A_D regular at the motion studied): "
            "B's rows: the coordinates in order, an independent one's row a unit row, a dependent one's −A_D⁻¹A_I",
            "lagrange",
        )
    )
    names = [name for name, _ in motion.rates]
    order = range(len(names))
    E = [sp.Symbol(f"E_{name}") for name in names]
    combinations = [
        Labelled(
            f"equation of {symbol_text(name)}'",
            sp.Eq(sp.Add(*(motion.speeds[i, j] * E[i] for i in order if motion.speeds[i, j] != 0)), 0),
        )
        for j, name in enumerate(motion.independent)
    ]
    steps.append(
        Step(
            "Multipliers eliminated: F = Bᵀ E(q, B u, B u̇ + Ḃ u) = 0",
            combinations,
            WHY + "; Eᵢ is the left side less the right of coordinate i's equation above, without its λ terms",
            "lagrange",
        )
    )
    return steps


def constrained_steady_steps(motion: ConstrainedMotion) -> list[Step]:
    """The steady motion: every coordinate's rate; F = 0 there."""
    return [
        Step(
            "Steady motion",
            [sp.Eq(sp.Symbol(f"{name}'"), rate) for name, rate in motion.rates]
            + [sp.Eq(sp.Symbol(str(q)), v) for q, v in motion.search.chosen.values.items()],
            "the given rate, the other independent speeds at rest, the dependent ones from the constraints; "
            "F(q₀, u₀, 0) = 0 checked there and all along the motion (the coefficients below do not change along it)",
            "equilibrium",
        )
    ]


def constrained_linear_steps(motion: ConstrainedMotion) -> list[Step]:
    """M = ∂F/∂u̇, D = ∂F/∂u, K = ∂F/∂q at the steady motion, and D's split."""
    lin = motion.linearization
    return [
        Step(
            "Linearized equations in the independent coordinates",
            [
                Labelled("M = ∂F/∂u̇", lin.mass_matrix),
                Labelled("D = ∂F/∂u", motion.velocity_matrix),
                Labelled("K = ∂F/∂q", lin.stiffness_matrix),
                Labelled("C = (D + Dᵀ)/2", lin.damping_matrix),
                Labelled("G = (D − Dᵀ)/2", lin.gyroscopic_matrix),
            ],
            "M δq̈ + D δq̇ + K δq = 0 in " + ", ".join(symbol_text(n) for n in lin.coordinates) + "; D = C + G "
            "with G = (D − Dᵀ)/2 gyroscopic and C = (D + Dᵀ)/2 symmetric: the dampers', if any, and the "
            "nonholonomic velocity terms' (which dissipate nothing: the constraint forces do no work); "
            "K = K_V + K_Q likewise",
            "linearization",
        )
    ]
