"""verify of a system with velocity constraints: ``freq``'s modes about the steady motion against Maggi's
equations integrated (:func:`vibcalc.analysis.nonholonomic.maggi_rates`).

The simulation runs in the deviation from the steady motion, y = (q − q̇ₛ t, q̇ − q̇ₛ) with q̇ₛ the steady
rates (the disc's spin and forward speed): the steady motion is then the rest point y = (q_eq, 0), and each
mode is checked as :func:`vibcalc.verify.check_mode` checks an equilibrium's (the frequency by the crossings,
a decay by its slope). The coefficients are the same all along the steady motion (``freq`` checked it), so
the shift does not change the question. A rigid-body mode (a heading, a spin angle) must follow its linear
motion, δq + δq̇ t, in the independent coordinates; the dependent ones (the contact point) are not part of
the linearized system.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.analysis.numeric_motion import motion_rates
from vibcalc.integrate import Simulation, within
from vibcalc.runtime.deadline import Deadline
from vibcalc.verify import check_mode
from vibcalc.verify.extrapolate import at_zero_amplitude
from vibcalc.verify.growth import ModeCheck, stays_put, unsimulated
from vibcalc.working.answer_notes import Note, NoteKind

REST_TIME = 1.0  # s: how long a rigid-body mode is followed


def constrained_checks(
    analysis: Any, modes: tuple, amplitude: float, periods: float, tolerance: float, deadline: Deadline
) -> tuple[list[ModeCheck], tuple[Note, ...]]:
    """Each mode of the linearized steady motion against the simulation of Maggi's equations, and the note
    on how it was simulated."""
    import numpy as np
    from scipy.integrate import solve_ivp

    problem = analysis.problem
    motion = analysis.constrained
    values = problem.values
    numbers = motion_rates(motion, analysis.mech)
    names = list(numbers.names)
    n = len(names)
    about = dict(problem.about)
    q_eq = numbers.placed(
        np.array([float(sp.N(sp.Add(about.get(name, sp.Integer(0))).xreplace(values))) for name in names])
    )
    steady = np.array([float(sp.N(sp.Add(rate).xreplace(values))) for _, rate in motion.rates])

    def rhs(time, y):
        full = numbers.second_order(time, np.concatenate([y[:n] + steady * time, y[n:] + steady]))
        return np.concatenate([full[:n] - steady, full[n:]])

    sim = within(Simulation(n, rhs, None, None), deadline)
    growing = max([md.growth_rate for md in modes if md.growth_rate is not None], default=0.0)
    fastest = max([md.omega_d or md.omega or md.growth_rate or md.modulus or 0.0 for md in modes], default=0.0)
    independent = list(numbers.independent)
    checks: list[ModeCheck] = []
    for mode in modes:
        if mode.initial_state is None or mode.kind == "massless":
            checks.append(unsimulated(mode, "rest", None, detail="no start along this mode"))
            continue
        if mode.kind != "rigid-body":
            checks.append(check_mode(sim, mode, q_eq, amplitude, periods, tolerance, growing, fastest))
            continue
        state = np.asarray(mode.initial_state, dtype=float)
        y0 = np.concatenate([q_eq + amplitude * state[:n], amplitude * state[n:]])
        times = np.linspace(0.0, REST_TIME, 21)
        solution = solve_ivp(sim.rhs, (0, REST_TIME), y0, method="DOP853", t_eval=times, rtol=1e-11, atol=1e-14)
        linear = y0[:n, None] + amplitude * state[n:, None] * times[None, :]
        if solution.status != 0:
            checks.append(unsimulated(mode, "rest", 0.0, passed=False, detail=solution.message))
            continue
        drift = float(np.max(np.abs(solution.y[independent] - linear[independent]))) / amplitude
        detail = "shifted along the mode, the steady motion follows it (the independent coordinates)"
        checks.append(stays_put(mode, drift, tolerance, detail))

    def again(i: int, a: float) -> ModeCheck:
        return check_mode(sim, modes[i], q_eq, a, periods, tolerance, growing, fastest)

    checks, extrapolated = at_zero_amplitude(checks, again, amplitude, tolerance)
    rates = ", ".join(f"{name}' = {rate:g}" for name, rate in zip(names, steady) if rate)
    note = Note(
        NoteKind.SIMULATION,
        f"simulated with {numbers.how} in the deviation from the steady motion ({rates or 'at rest'})",
    )
    return checks, tuple(n for n in (note, extrapolated) if n is not None)
