"""``vibcalc cycle``: the limit cycle of a self-excited system with one degree of freedom."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.beside import BesideTheLinear, linear_part
from vibcalc.answers.parts import Findings, Reduced, findings
from vibcalc.answers.running import one_run, refuse_no_freedom, run_deadline
from vibcalc.document import Column, Equations, Note, Table
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.steps import symbol_text


@dataclass(frozen=True)
class SelfExcitedOscillation(BesideTheLinear, Answer):
    """The linear findings (the unstable equilibrium, its mode) and the limit cycle
    (:class:`vibcalc.analysis.cycle.LimitCycle`): amplitude, period, Floquet multipliers by shooting, and
    the averaging's first approximation; with the working when asked."""

    COMMAND = "cycle"
    SECTION = "cycle"

    findings: Findings
    cycle: Any  # analysis.cycle.LimitCycle
    steps: tuple | None = None

    def result_object(self, unit: str) -> dict:
        return cycle_object(self.cycle, unit)

    def result_blocks(self, unit: str) -> list:
        return cycle_blocks(self.cycle, unit)

    def quiet(self, unit: str) -> list[str]:
        """A, T and ω (in the unit), one a line, each to the digits its bound supports (as the table)."""
        from vibcalc.render import text as tx

        found = self.cycle
        omega = float(tx.in_unit(found.omega, unit) or 0.0)
        return [  # each to the digits its bound supports, as the table
            b.quiet_value(found.amplitude, found.shot.amplitude_error),
            b.quiet_value(found.period, found.shot.period_error),
            b.quiet_value(omega, omega * found.shot.period_error / found.period),  # δω = ω δT/T
        ]


@one_run
def self_excited_oscillation(
    problem: m.Problem,
    about: dict | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> SelfExcitedOscillation:
    """The limit cycle (``vibcalc cycle``) grown from the unstable equilibrium of a one-DOF problem.

    >>> from vibcalc.lang.build import load
    >>> text = "coordinates: x\\nparameters: mu = 1\\nmass 1 at x\\nspring 1 stretch x\\nforce mu*(1 - x^2)*x' on x"
    >>> round(self_excited_oscillation(load(text)).cycle.period, 6)
    6.663287
    """
    from vibcalc.analysis.cycle import limit_cycle
    from vibcalc.working import notes
    from vibcalc.working.cycle import cycle_steps

    refuse_no_freedom(problem, "cycle")
    run = run_deadline(timeout, deadline)
    summary, analysis, found = linear_part(problem, about, run)
    result = limit_cycle(analysis, run)
    steps = tuple(cycle_steps(result)) if show_steps else None
    said = (*summary.unit_notes, *notes(analysis))
    return SelfExcitedOscillation(summary, Reduced.of(analysis.mech.reduction), said, findings(found), result, steps)


def _complex(z: complex) -> dict:
    return {"re": z.real, "im": z.imag, "modulus": abs(z)}


def _second(rho: float) -> dict:
    """ρ = exp∮div f dt as ``{re, im, modulus}``; null where it underflows (below 2.2e-308 a float is no longer
    ρ to its digits, and 0 is not ρ: log_multiplier holds ln ρ then)."""
    value = rho if rho >= sys.float_info.min else None
    return {"re": value, "im": 0.0, "modulus": value}


def cycle_object(found, unit: str) -> dict:
    """The ``cycle`` object: the cycle by shooting, its multipliers, the averaging's first approximation."""
    from vibcalc.render import json as js
    from vibcalc.render import text as tx

    shot, first = found.shot, found.first
    return {
        "coordinate": found.coordinate,
        "method": "shooting on the Poincare section u' = 0 (maxima), Brent's method on P(A) = A",
        "equilibrium": js.finite(found.equilibrium),
        "omega0_rad_s": js.finite(found.omega0),
        "linear_eigenvalues": [_complex(z) for z in found.eigenvalues],
        "amplitude": js.finite(found.amplitude),
        "amplitude_error": js.finite(shot.amplitude_error),
        "lower": js.finite(found.lower),
        "turning_points": [js.finite(found.equilibrium + found.lower), js.finite(found.equilibrium + found.amplitude)],
        "period_s": js.finite(found.period),
        "omega_rad_s": js.finite(found.omega),
        "omega": js.finite(tx.in_unit(found.omega, unit)),
        "multipliers": [_complex(found.multipliers[0]), _second(found.multiplier)],
        "multiplier_error": _second(found.multiplier_error)["re"],
        "log_multiplier": js.finite(shot.divergence_integral),
        "log_multiplier_error": js.finite(shot.divergence_error),
        "liouville_multiplier": _second(found.multiplier)["re"],
        "exponent_per_s": js.finite(found.exponent),
        "exponent_error_per_s": js.finite(found.exponent_error),
        "stability": found.stability,
        "bracket": list(shot.bracket),
        "turns_integrated": shot.evaluations,
        "orbit": {"times_s": list(shot.times), "positions": list(shot.positions), "velocities": list(shot.velocities)},
        "averaging": None
        if first is None
        else {
            "omega0": js.expression(first.omega0),
            "remainder": js.expression(first.remainder),
            "amplitude_rate": js.expression(first.rate),
            "phase_rate": js.expression(first.phase_rate),
            "cycles": [
                {
                    "amplitude": js.expression(r.amplitude),
                    "amplitude_value": js.finite(r.amplitude_value),
                    "omega": js.expression(r.omega),
                    "omega_rad_s": js.finite(r.omega_value),
                    "stability": "stable" if r.stable else "unstable",
                }
                for r in first.roots
            ],
        },
    }


def cycle_blocks(found, unit: str) -> list:
    """The averaging's result as equations, the cycle's table, the multipliers, the notes on the method."""
    import sympy as sp

    from vibcalc.render import text as tx

    blocks: list = []
    name = symbol_text(found.coordinate)
    first = found.first
    if first is not None and first.roots:
        a, omega = sp.Symbol("a"), sp.Symbol("omega")
        formulas: list = [sp.Eq(sp.Symbol("a'"), first.rate)]
        for r in first.roots:
            formulas += [sp.Eq(a, r.amplitude), sp.Eq(omega, r.omega)]
        blocks.append(
            Equations(
                "First approximation (averaging, Krylov–Bogoliubov)",
                tuple(formulas),
                f"{name} − {name}₀ ≈ a cos(ωt + θ); good while the damping and nonlinear terms are small",
                numbered=False,
            )
        )
    key, label, unit_text = b.UNIT_COLUMNS[unit]
    columns = (
        Column("amplitude", "A", kind="number", digits=9),
        Column("lower", f"{name}₋", kind="number", digits=9),
        Column("upper", f"{name}₊", kind="number", digits=9),
        Column("period_s", "T", "s", kind="number", digits=10),
        Column(key, label, unit_text, kind="number", digits=10),
        Column("multiplier", "Floquet ρ", kind="number", digits=6),
        Column("exponent", "ln ρ/T", "1/s", kind="number", digits=6),
        Column("stability", "stability"),
    )
    q0 = found.equilibrium
    omega = float(tx.in_unit(found.omega, unit) or 0.0)
    spread = found.shot.amplitude_error  # the fixed point's bound: a weakly attracting cycle's A is known loosely
    row = (
        _shown(found.amplitude, spread),
        _shown(q0 + found.lower, spread),
        _shown(q0 + found.amplitude, spread),
        _shown(found.period, found.shot.period_error),
        _shown(omega, omega * found.shot.period_error / found.period),  # δω = ω δT/T
        _shown(found.multiplier, found.multiplier_error),
        _shown(found.exponent, found.exponent_error),
        found.stability,
    )
    blocks.append(Table("cycle", "limit cycle (shooting)", columns, (row,)))
    words = {
        "stable": "nearby motions are drawn onto it (|ρ| < 1): the self-excited vibration settles on this cycle",
        "unstable": "nearby motions leave it (|ρ| > 1)",
        "neutral": "|ρ| = 1 within round-off: the multiplier does not decide",
    }
    trivial = found.multipliers[0]
    blocks.append(
        Note(
            f"the limit cycle: A = {tx.number(_shown(found.amplitude, spread), 10)} (the largest deviation from "
            f"{name}₀), "
            f"T = {tx.number(_shown(found.period, found.shot.period_error), 10)} s; "
            f"{found.stability}: {words[found.stability]}",
        )
    )
    blocks.append(
        Note(
            f"shooting: released from rest at {name}₀ + A (on the Poincaré section {name}′ = 0, the maxima), one turn "
            "gives the next maximum P(A); A doubled from 0.001 until P(A) < A, then P(A) = A by Brent's method "
            f"(integration DOP853, rtol 1e-12). Floquet multipliers: {trivial.real:.9f}, the monodromy matrix's "
            "(along the cycle, 1 in exact arithmetic), and ρ = exp∮div f dt by Liouville's formula, "
            f"∮div f dt = {tx.number(_shown(found.shot.divergence_integral, found.shot.divergence_error), 10)} "
            "(its bound: the whole cycle again at rtol 1e-10; ρ and ln ρ/T are printed to the digits it supports; "
            "an eigenvalue of the monodromy matrix would carry a round-off of about 1e-14 times its norm)",
            "note",
        )
    )
    return blocks


def _shown(value: float, error: float) -> Any:
    """``value`` to the digits ``error`` supports (None, "-", where not one digit is, or ρ underflows)."""
    from vibcalc.numeric.digits import rounded

    if value == 0.0 or (0 < abs(value) < sys.float_info.min):
        return None
    return rounded(value, error, most=10)


def cycle_figure(answer: SelfExcitedOscillation) -> Any:
    """The cycle in the phase plane and against time over one period."""
    from vibcalc.figure import Figure, Panel, Series

    shot = answer.cycle.shot
    name = symbol_text(answer.cycle.coordinate)
    q0 = answer.cycle.equilibrium
    x = tuple(q0 + p for p in shot.positions)
    phase = Panel("phase plane", name, f"{name}′", (Series("limit cycle", x, shot.velocities),))
    history = Panel("one period", "t (s)", name, (Series(name, shot.times, x),))
    return Figure(f"limit cycle: {answer.title}", (phase, history))
