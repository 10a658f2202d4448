"""The time response of a system with velocity (nonholonomic) constraints: Maggi's equations integrated
(``vibcalc simulate``), as :mod:`vibcalc.time_response` integrates Lagrange's for the others.

The state is every coordinate and the independent speeds; q̇ = B(q) u and u̇ from F = M_F u̇ + f = 0
(:func:`vibcalc.analysis.nonholonomic.maggi_rates`). The start is the steady motion that ``freq``
linearizes about, displaced along its first mode that is not a rigid-body one (or ``--initial``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.bounded_integration import error_bounds, integrate_twice
from vibcalc.errors import UsageError, codes
from vibcalc.runtime.deadline import Deadline
from vibcalc.time_response import (
    DEFAULT_AMPLITUDE,
    TimeResponse,
    check_cycles,
    default_until,
    has_time_forcing,
    jacobi_integral,
    nice_step,
    output_times,
    parse_initial,
)


def _constrained_start(modes: tuple, maggi: Any, problem: m.Problem, given: tuple[dict, dict], amplitude: float):
    """The steady motion (the ``about`` values, the steady rate) displaced along its first oscillating or
    growing mode, or as ``--initial`` says: q0 of every coordinate and u0 of the independent speeds (the
    implicit position constraints solved by ``maggi.placed``, the displacement given to the others)."""
    import numpy as np

    names = list(maggi.names)
    independent = list(maggi.independent)
    values = problem.values
    about = {**problem.about}
    q0 = maggi.placed(
        np.array([float(sp.N(sp.Add(about.get(name, sp.Integer(0))).xreplace(values))) for name in names])
    )
    u0 = np.array([float(sp.N(maggi.rate.xreplace(values))) if i == maggi.cyclic else 0.0 for i in independent])
    base = q0.copy()
    positions, velocities = given
    words = f"the steady motion ({names[maggi.cyclic]}' = {float(sp.N(maggi.rate.xreplace(values))):g})"
    if positions or velocities:
        for name, value in velocities.items():
            if names.index(name) not in independent:
                raise UsageError(
                    f"--initial {name}'={value:g}: {name}' follows from the velocity constraints",
                    hint="give the rates of the independent speeds: " + ", ".join(f"{names[i]}'" for i in independent),
                    code=codes.BAD_VALUE,
                )
            u0[independent.index(names.index(name))] = value
        for name, value in positions.items():
            if names.index(name) in maggi.fixed:
                raise UsageError(
                    f"--initial {name}={value:g}: {name} follows from the position constraint",
                    hint="give the other coordinates: "
                    + ", ".join(x for i, x in enumerate(names) if i not in maggi.fixed),
                    code=codes.BAD_VALUE,
                )
            q0[names.index(name)] = value
        words += " with " + ", ".join(
            [f"{k} = {x:g}" for k, x in positions.items()] + [f"{k}' = {x:g}" for k, x in velocities.items()]
        )
        return maggi.placed(q0), u0, base, words
    candidates = [md for md in modes if md.initial_state is not None and md.kind not in ("massless", "rigid-body")]
    first = next(iter(candidates), None)
    if first is not None:
        state = np.real(np.asarray(first.initial_state, dtype=complex))  # (δq, δq̇) of every coordinate
        n = len(names)
        q0 += amplitude * state[:n]
        u0 += amplitude * state[n:][independent]
        words += f" displaced by {amplitude:g} × mode {first.index} (largest component {amplitude:g})"
    return maggi.placed(q0), u0, base, words


def constrained_time_response(
    analysis: Any,
    modes: tuple,
    deadline: Deadline,
    until: float | None = None,
    every: float | None = None,
    initial: tuple[str, ...] | list[str] = (),
    amplitude: float = DEFAULT_AMPLITUDE,
    progress: Callable[[float], None] | None = None,
) -> TimeResponse:
    """Integrate Maggi's equations of a system with velocity constraints from its steady motion, displaced
    (:func:`vibcalc.analysis.nonholonomic.maggi_rates`): the state is every coordinate and the independent
    speeds, the dependent speeds follow from the constraints at every step, so A(q) q̇ = 0 holds to rounding
    (reported as the constraint drift). ``analysis.constrained`` must be the linearized steady motion."""
    import numpy as np

    from vibcalc.analysis.numeric_motion import motion_rates

    problem = analysis.problem
    mech = analysis.mech
    numbers = motion_rates(analysis.constrained, mech)
    names = list(numbers.names)
    given = parse_initial(list(initial), names)
    until = until if until is not None else default_until(modes)
    every = every if every is not None else nice_step(until)
    times = output_times(until, every)
    check_cycles(modes, until, problem.source)
    q0, u0, base, words = _constrained_start(modes, numbers, problem, given, amplitude)
    n = len(names)
    energy, conservative = (numbers.energy, True) if numbers.energy is not None else jacobi_integral(mech)
    y0 = np.concatenate([q0, u0])
    solution, coarse, calls = integrate_twice(numbers.rates, y0, until, times, deadline, progress, problem.source)
    ys = solution.y
    qs = [numbers.placed(ys[:n, i]) for i in range(ys.shape[1])]
    qdots = [numbers.velocities(ys[:n, i], ys[n:, i]) for i in range(ys.shape[1])]
    coarse_qs = [numbers.placed(coarse[:n, i]) for i in range(coarse.shape[1])]
    coarse_qdots = [numbers.velocities(coarse[:n, i], coarse[n:, i]) for i in range(coarse.shape[1])]
    drift = max(float(np.max(np.abs(numbers.residual(q, v)), initial=0.0)) for q, v in zip(qs, qdots))
    h = h_drift = h_relative = None
    if energy is not None:
        h_values = np.array([float(energy(q, v)) for q, v in zip(qs, qdots)])
        h = tuple(float(x) for x in h_values)
        h_drift = float(np.max(np.abs(h_values - h_values[0])))
        motion_energy = abs(h_values[0] - float(energy(base, np.zeros(n))))
        h_relative = h_drift / motion_energy if motion_energy > 0 else None
    return TimeResponse(
        coordinates=tuple(names),
        times=tuple(float(t) for t in solution.t),
        positions=tuple(tuple(float(x) for x in q) for q in qs),
        velocities=tuple(tuple(float(x) for x in v) for v in qdots),
        start=words,
        initial_positions=tuple(float(x) for x in q0),
        initial_velocities=tuple(float(x) for x in numbers.velocities(q0, u0)),
        equilibrium=tuple(float(x) for x in base),
        until=float(until),
        every=float(every),
        forced=has_time_forcing(mech),
        conservative=conservative,
        energy=h,
        energy_drift=h_drift,
        energy_relative_drift=h_relative,
        steps=calls,
        constraint_drift=drift,
        position_errors=error_bounds(qs, coarse_qs),
        velocity_errors=error_bounds(qdots, coarse_qdots),
    )
