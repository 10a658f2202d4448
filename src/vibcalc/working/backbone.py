"""The working of the backbone: the expansion about the equilibrium and the Lindstedt–Poincaré steps."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Labelled, Step, symbol_text

if TYPE_CHECKING:
    from vibcalc.analysis.backbone import Backbone

STAGE = "backbone"


def backbone_steps(found: Backbone) -> list[Step]:
    """From the equation of motion to ω ≈ ω₀(1 + cA²), as a teacher writes it on the board."""
    e, first = found.expansion, found.first
    u = sp.Symbol("u")
    tau, eps, A = sp.Symbol("tau"), sp.Symbol("epsilon"), first.amplitude
    w, w0, w1, w2 = sp.Symbol("omega"), sp.Symbol("omega_0"), first.omega1_symbol, first.omega2_symbol
    x = [sp.Symbol(f"u_{n}") for n in (1, 2, 3)]
    m0, m1, m2 = e.mass
    k1, k2, k3 = e.stiffness
    name = symbol_text(e.coordinate)
    q0 = e.equilibrium
    deviation = f"u = {name}" if q0 == 0 else f"u = {name} − {sp.sstr(q0)}"
    steps = [
        Step(
            "Expansion about the equilibrium",
            [Labelled("M(u)", m0 + m1 * u + m2 * u**2), Labelled("W′(u)", k1 * u + k2 * u**2 + k3 * u**3)],
            f"{deviation}, the deviation; the mass M and the restoring force W′ = ∂V/∂{name} (less the loads' "
            "work) by Taylor's series to third order",
            STAGE,
        ),
        Step(
            "Equation of motion to third order",
            sp.Eq(e.equation(u), 0),
            "M(u)u″ + ½M′(u)u′² + W′(u) = 0, Lagrange's equation for L = ½M(u)u̇² − W(u)",
            STAGE,
        ),
        Step(
            "Lindstedt–Poincaré expansion",
            [
                sp.Eq(tau, w * sp.Symbol("t")),
                sp.Eq(u, eps * x[0] + eps**2 * x[1] + eps**3 * x[2]),
                sp.Eq(w, w0 + eps * w1 + eps**2 * w2),
            ],
            "time stretched by the unknown frequency, so that every order is 2π-periodic in τ; "
            "u(0) = A, u′(0) = 0; ε counts the orders (ε = 1 at the end)",
            STAGE,
        ),
        Step(
            "Order ε",
            [sp.Eq(sp.Symbol("u_1''") + x[0], 0), sp.Eq(x[0], A * sp.cos(tau)), sp.Eq(w0, first.omega0)],
            "the linear oscillation: ω₀² = k₁/m₀",
            STAGE,
        ),
        Step(
            "Order ε²",
            [sp.Eq(sp.Symbol("u_2''") + x[1], first.second.expression(tau))],
            "the term in cos τ is secular (it would grow as τ sin τ): it must vanish",
            STAGE,
        ),
        Step(
            "Secular term removed (order ε²)",
            [sp.Eq(w1, first.omega1), sp.Eq(x[1], first.x2.expression(tau))],
            "u₂ solves the equation without the secular term, with u₂(0) = 0, u₂′(0) = 0",
            STAGE,
        ),
        Step(
            "Order ε³",
            [sp.Eq(sp.Symbol("u_3''") + x[2], first.third.expression(tau))],
            "again the term in cos τ must vanish",
            STAGE,
        ),
        Step(
            "Secular term removed (order ε³)",
            [sp.Eq(w2, first.omega2)],
            "the first correction to the frequency comes at second order in the amplitude",
            STAGE,
        ),
        Step(
            "First correction to the frequency",
            [
                sp.Eq(w, w0 * (1 + first.correction), evaluate=False),
                sp.Eq(sp.Symbol("T"), sp.Symbol("T_0") * (1 - first.correction), evaluate=False),
            ],
            "Lindstedt–Poincaré to second order in A, the deviation at release (T₀ = 2π/ω₀)",
            STAGE,
        ),
    ]
    return steps
