"""The working of a limit cycle: the equation about the equilibrium, the unstable focus, the averaging
(Krylov–Bogoliubov) first approximation, and how the cycle is found in numbers."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Step, symbol_text

if TYPE_CHECKING:
    from vibcalc.analysis.cycle import LimitCycle

STAGE = "cycle"


def cycle_steps(found: LimitCycle) -> list[Step]:
    """From the equation of motion to the cycle's amplitude and frequency, as a teacher writes it."""
    system, first = found.system, found.first
    u, v = system.u, system.v
    t, s = sp.Symbol("t"), sp.Symbol("s")
    w0 = sp.Symbol("omega_0")
    name = symbol_text(system.coordinate)
    q0 = system.equilibrium
    deviation = f"u = {name}" if q0 == 0 else f"u = {name} − {sp.sstr(q0)}"
    upp = sp.Symbol("u''")
    root = sp.sqrt(sp.simplify(system.damping**2 / 4 - system.stiffness))
    steps = [
        Step(
            "Equation of motion about the equilibrium",
            sp.Eq(upp, system.acceleration.xreplace({v: sp.Symbol("u'")})),
            f"{deviation}, the deviation; Lagrange's equation solved for the acceleration",
            STAGE,
        ),
        Step(
            "Linearization: an unstable focus",
            [
                sp.Eq(s**2 + system.damping * s + system.stiffness, 0),
                sp.Eq(sp.Symbol("s_1"), -system.damping / 2 + root),
                sp.Eq(sp.Symbol("s_2"), -system.damping / 2 - root),
            ],
            "the linear damping is negative, so Re s > 0: a small motion grows (self-excitation) until the "
            "nonlinear terms stop it on a limit cycle",
            STAGE,
        ),
    ]
    if first is None:
        steps.append(
            Step(
                "First approximation",
                sp.Eq(upp + system.stiffness * u, sp.Symbol("h")),
                "h(u, u′) is not a polynomial in u and u′: the averaging is not worked out here; the cycle is "
                "found in numbers below",
                STAGE,
            )
        )
        return steps
    a, phi, theta = first.a, first.phi, sp.Symbol("theta")
    h = first.remainder.xreplace({v: sp.Symbol("u'")})
    steps += [
        Step(
            "Written as a weakly disturbed oscillator",
            [sp.Eq(upp + w0**2 * u, h), sp.Eq(w0, first.omega0)],
            "h(u, u′) collects the damping and the nonlinear terms; the averaging below treats it as small "
            "(for van der Pol: small μ)",
            STAGE,
        ),
        Step(
            "Averaging (Krylov–Bogoliubov)",
            [
                sp.Eq(u, a * sp.cos(phi)),
                sp.Eq(sp.Symbol("u'"), -a * w0 * sp.sin(phi)),
                sp.Eq(phi, w0 * t + theta),
            ],
            "variation of constants: the amplitude a and phase θ change slowly, so their rates are averaged "
            "over one turn of φ: a′ = −⟨h sin φ⟩/ω₀, θ′ = −⟨h cos φ⟩/(ω₀a)",
            STAGE,
        ),
        Step(
            "The averaged equations",
            [sp.Eq(sp.Symbol("a'"), first.rate), sp.Eq(sp.Symbol("theta'"), first.phase_rate)],
            "the means of cosᵐφ sinⁿφ over a turn: (m−1)!!(n−1)!!/(m+n)!! for m, n even, 0 otherwise",
            STAGE,
        ),
    ]
    if first.roots:
        formulas = []
        for root in first.roots:
            formulas += [sp.Eq(a, root.amplitude), sp.Eq(sp.Symbol("omega"), root.omega)]
        words = "; ".join(
            f"a = {r.amplitude_value:.6g}: {'stable' if r.stable else 'unstable'} (dG/da = {r.slope:.3g})"
            for r in first.roots
        )
        steps.append(
            Step(
                "Limit cycle, first approximation",
                formulas,
                f"a′ = 0 with a > 0, ω ≈ ω₀ + θ′: {words}; a cycle attracts where dG/da < 0",
                STAGE,
            )
        )
    else:
        steps.append(
            Step(
                "Limit cycle, first approximation",
                sp.Eq(first.rate, 0),
                "the averaged amplitude equation has no root a > 0: no cycle to this order",
                STAGE,
            )
        )
    return steps
