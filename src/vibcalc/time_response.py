"""The time response: the full nonlinear equations of motion integrated from a start (``vibcalc simulate``).

The equations are the ones ``verify`` integrates (:func:`build_simulation`),
with the file's time-dependent forces kept (``force F0*cos(w*t) on x``). The
start is the analysed equilibrium, displaced a little along the first mode
unless the caller gives coordinates (``--initial theta=0.1``) or velocities
(``--initial theta'=0``). Where no damper, force or explicit time acts, the
Jacobi integral h = Σ q̇ ∂L/∂q̇ − L (T + V when T is quadratic in the
velocities) is conserved by the exact motion, and its drift along the
computed one is reported: a measure of the integration's error.

Each number is bounded (:mod:`vibcalc.bounded_integration`): the motion is integrated a second time with
tolerances 100 times looser, and the difference of the two runs bounds the first's error; the tables print the
digits that bound supports.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.support import floats_for_numpy, lambdify_numeric, numeric_modules
from vibcalc.bounded_integration import ATOL, RTOL, error_bounds, integrate_twice, out_of_time
from vibcalc.errors import PhysicsError, UsageError, codes
from vibcalc.figure import Figure, Panel, Series
from vibcalc.runtime.deadline import Deadline, DeadlineExpired

MAX_ROWS = 100_000  # rows of output at most: --every too small for --until is a usage error
DEFAULT_ROWS = 200  # without --every: about this many steps, rounded to a step of 1, 2 or 5 × 10ⁿ
DEFAULT_AMPLITUDE = 0.01  # the first mode's displacement by default (shape with largest component 1)
DEFAULT_UNTIL = 10.0  # seconds, without --until and without an oscillating mode
PERIODS = 20  # without --until: this many periods of the slowest oscillation
MAX_CYCLES = 5000.0  # of the fastest mode: beyond, an explicit integrator takes too long


@dataclass(frozen=True)
class TimeResponse:
    """q(t) and q̇(t) at the output times, from the start, and the energy's drift when it is conserved."""

    coordinates: tuple[str, ...]  # the generalized coordinates, in the order of the rows
    times: tuple[float, ...]
    positions: tuple[tuple[float, ...], ...]  # one row per time: q at that time
    velocities: tuple[tuple[float, ...], ...]
    start: str  # how the start was chosen, in words
    initial_positions: tuple[float, ...]
    initial_velocities: tuple[float, ...]
    equilibrium: tuple[float, ...]
    until: float
    every: float
    forced: bool  # time-dependent forces act
    conservative: bool  # no damper, force or explicit time: h is conserved
    energy: tuple[float, ...] | None  # h at the output times (None when not conserved)
    energy_drift: float | None  # max |h − h(0)|
    energy_relative_drift: float | None  # that, over the motion's energy h(0) − h(equilibrium at rest)
    method: str = "DOP853"
    rtol: float = RTOL
    atol: float = ATOL
    steps: int = 0  # right-hand side evaluations
    constraint_drift: float | None = None  # max |A(q) q̇| over the run, with velocity constraints (else None)
    position_errors: tuple[tuple[float, ...], ...] | None = None  # a bound on each number of positions (None: none)
    velocity_errors: tuple[tuple[float, ...], ...] | None = None  # and of velocities


def nice_step(until: float, rows: int = DEFAULT_ROWS) -> float:
    """The output step for about ``rows`` steps up to ``until``: 1, 2 or 5 × 10ⁿ."""
    raw = until / rows
    power = 10.0 ** math.floor(math.log10(raw))
    for factor in (1.0, 2.0, 5.0, 10.0):
        if factor * power >= raw * (1 - 1e-12):
            return factor * power
    return 10.0 * power  # pragma: no cover


def output_times(until: float, every: float) -> list[float]:
    """0, every, 2·every, …, and ``until`` itself (at most :data:`MAX_ROWS` rows)."""
    if not (math.isfinite(until) and until > 0):
        raise UsageError(f"--until must be a positive number of seconds, got {until:g}", code=codes.BAD_VALUE)
    if not (math.isfinite(every) and every > 0):
        raise UsageError(f"--every must be a positive number of seconds, got {every:g}", code=codes.BAD_VALUE)
    count = math.floor(until / every * (1 + 1e-12))
    if count + 1 > MAX_ROWS:
        raise UsageError(
            f"--every {every:g} up to --until {until:g} would print {count + 1} rows, more than {MAX_ROWS}",
            hint=f"give a larger --every (at least {until / (MAX_ROWS - 1):.3g})",
            code=codes.BAD_VALUE,
        )
    times = [every * i for i in range(count + 1)]
    if until - times[-1] > 1e-9 * until:
        times.append(until)
    else:
        times[-1] = until
    return times


def parse_initial(texts: list[str] | tuple[str, ...], names: list[str]) -> tuple[dict, dict]:
    """``--initial name=value`` (a coordinate) and ``name'=value`` (its velocity): numbers only, never evaluated."""
    positions: dict[str, float] = {}
    velocities: dict[str, float] = {}
    for text in texts:
        name, sep, value = text.partition("=")
        name = name.strip()
        target = positions
        if name.endswith("'"):
            name, target = name[:-1].strip(), velocities
        if not sep or not name:
            raise UsageError(
                f"--initial {text}: expected name=value (or name'=value for a velocity)", code=codes.BAD_VALUE
            )
        if name not in names:
            raise UsageError(
                f"--initial {text}: '{name}' is not a generalized coordinate",
                hint="the coordinates are: " + ", ".join(names),
                code=codes.NOT_A_COORDINATE,
            )
        try:
            number = float(value.strip().replace("−", "-"))
        except ValueError:
            number = math.nan
        if not math.isfinite(number) or not value.strip():
            raise UsageError(f"--initial {text}: the value must be a finite number", code=codes.BAD_VALUE)
        target[name] = number
    return positions, velocities


def _numeric(mech: Any) -> tuple[list, list, Callable]:
    """Plain symbols q, v for q(t), q̇(t) and a function replacing them (and the parameters' values)."""
    t = mech.t
    n = len(mech.q)
    q = list(sp.symbols(f"q0:{n}", real=True))
    v = list(sp.symbols(f"v0:{n}", real=True))
    velocity = {qt.diff(t): vs for qt, vs in zip(mech.q, v)}
    positions = dict(zip(mech.q, q))
    values = mech.problem.values

    def numeric(expr):
        expr = expr.xreplace(velocity).xreplace(positions).xreplace(values)
        return floats_for_numpy(expr.doit() if expr.has(sp.Derivative) else expr)

    return q, v, numeric


def jacobi_integral(mech: Any) -> tuple[Callable | None, bool]:
    """h(q, v) as a numeric function, and whether it is conserved (no damper, force or explicit time)."""
    energies = mech.energies
    t = mech.t
    q, v, numeric = _numeric(mech)
    T = numeric(mech.substitute(energies.kinetic_energy))
    V = numeric(mech.substitute(energies.potential_energy))
    L = T - V
    h = sp.expand(sum(vi * L.diff(vi) for vi in v) - L)
    damped = numeric(mech.dissipation) != 0
    forced = any(sp.simplify(numeric(Q)) != 0 for Q in mech.generalized_forces)
    timed = h.has(t) or any(numeric(g).has(t) for g, _ in mech.reduction.implicit)
    timed = timed or any(e.has(t) for e in mech.reduction.eliminated.values())
    conservative = not (damped or forced or timed)
    if not conservative:
        return None, False
    return lambdify_numeric([q, v], h, modules=numeric_modules()), True


def has_time_forcing(mech: Any) -> bool:
    """Whether a generalized force of ``mech`` depends on t (with the parameters' values)."""
    t = mech.t
    _, _, numeric = _numeric(mech)
    return any(numeric(Q).has(t) for Q in mech.generalized_forces)


def _start(modes: tuple, analysis: Any, sim: Any, q_eq, given: tuple[dict, dict], amplitude: float):
    import numpy as np

    from vibcalc.integrate import held_on_constraints, project_onto_constraints, velocities_along_constraints

    names = list(analysis.forms.names)
    n = len(names)
    positions, velocities = given
    q0 = np.array(q_eq, dtype=float)
    v0 = np.zeros(n)
    if positions or velocities:
        for name, value in positions.items():
            q0[names.index(name)] = value
        for name, value in velocities.items():
            v0[names.index(name)] = value
        words = "given: " + ", ".join(f"{k} = {x:g}" for k, x in positions.items())
        if velocities:
            words += (", " if positions else "") + ", ".join(f"{k}' = {x:g}" for k, x in velocities.items())
        rest = [name for name in names if name not in positions]
        if rest and sim.constraints is None:
            words += "; " + ", ".join(rest) + " at the equilibrium"
    else:
        first = next((md for md in modes if md.initial_state is not None and md.kind != "massless"), None)
        if first is None:
            q0 = q0 + amplitude * np.ones(n) / math.sqrt(n)
            words = f"the equilibrium displaced by {amplitude:g}/√{n} in every coordinate"
        else:
            state = np.real(np.asarray(first.initial_state, dtype=complex))
            q0 = q0 + amplitude * state[:n]
            v0 = amplitude * state[n:]
            words = f"the equilibrium displaced by {amplitude:g} × mode {first.index} (largest component {amplitude:g})"
    if analysis.steady is not None:
        c = names.index(analysis.steady.cyclic)
        if analysis.steady.cyclic not in velocities:
            rate = lambdify_numeric(
                [analysis.forms.q, analysis.forms.v], analysis.steady.rate_law.xreplace(analysis.problem.values)
            )
            v0[c] = float(rate(q0, v0))
            words += f"; {analysis.steady.cyclic}' = {v0[c]:.6g} from the steady motion's momentum"
    if sim.constraints is not None and (positions or velocities):
        q0, v0 = held_on_constraints(analysis, sim, q0, v0, given)
        rest = [name for name in names if name not in positions]
        if rest:
            solved = ", ".join(f"{name} = {q0[names.index(name)]:.10g}" for name in rest)
            words += f"; {solved} from the constraints (Newton from the equilibrium's values)"
    elif sim.constraints is not None:
        placed = project_onto_constraints(sim, q0)
        if placed is None:
            raise PhysicsError(
                "simulate finds no start on the constraints near the equilibrium displaced along the mode",
                hint="give the start with --initial name=value",
                source=analysis.problem.source,
            )
        q0 = placed
        v0 = velocities_along_constraints(sim, q0, v0)
        words += " (moved onto the constraints)"
    return q0, v0, words


def _nice_above(x: float) -> float:
    """The smallest 1, 2 or 5 × 10ⁿ at or above ``x``."""
    power = 10.0 ** math.floor(math.log10(x))
    return next(f * power for f in (1.0, 2.0, 5.0, 10.0) if f * power >= x * (1 - 1e-12))


def default_until(modes) -> float:
    """Without ``--until``: 20 periods of the slowest oscillation (rounded up to 1, 2 or 5 × 10ⁿ s), else 10 s."""
    rates = [md.omega_d or md.omega for md in modes if md.kind in ("oscillatory", "flutter")]
    rates = [w for w in rates if w and w > 0 and math.isfinite(w)]
    if not rates:
        return DEFAULT_UNTIL
    return _nice_above(PERIODS * 2 * math.pi / min(rates))


def check_cycles(modes, until: float, source) -> None:
    """An explicit integrator follows the fastest mode: refuse at once what would take it too many cycles."""
    rates = [md.omega_d or md.omega or md.growth_rate or md.modulus or 0.0 for md in modes]  # |s| of a real root
    fastest = max([w for w in rates if math.isfinite(w)], default=0.0)
    cycles = until * fastest / (2 * math.pi)
    if cycles > MAX_CYCLES:
        raise PhysicsError(
            f"the fastest mode ({fastest:.6g} rad/s) makes {cycles:.3g} cycles up to --until {until:g} s: "
            f"more than {MAX_CYCLES:g}, too many steps for the explicit integrator",
            hint=f"simulate a shorter time: --until {MAX_CYCLES * 2 * math.pi / fastest:.3g} or less",
            source=source,
        )


def check_options(problem: m.Problem, until: float | None, every: float | None, amplitude: float) -> None:
    """What simulate needs before any work: values for every parameter, a positive amplitude, rows that fit."""
    from vibcalc.integrate import require_values

    require_values(problem, "simulate integrates")
    if not (math.isfinite(amplitude) and amplitude > 0):
        raise UsageError(f"--amplitude must be a positive number, got {amplitude:g}", code=codes.BAD_VALUE)
    if until is not None:
        output_times(until, every if every is not None else until)  # wrong usage fails before any work


def time_response(
    analysis: Any,
    modes: tuple,
    deadline: Deadline,
    until: float | None = None,
    every: float | None = None,
    initial: tuple[str, ...] | list[str] = (),
    amplitude: float = DEFAULT_AMPLITUDE,
    progress: Callable[[float], None] | None = None,
) -> TimeResponse:
    """Integrate the full equations of the analysed problem from the start (``modes``: the
    linearized ones, for the default start and duration); :func:`check_options` first.

    ``until`` None: :func:`default_until`. ``progress``, when given, is called with the
    fraction of ``until`` done (the CLI draws a bar from it; the core prints nothing)."""
    import numpy as np

    from vibcalc.integrate import build_simulation

    problem = analysis.problem
    names = list(analysis.forms.names)
    given = parse_initial(list(initial), names)
    until = until if until is not None else default_until(modes)
    every = every if every is not None else nice_step(until)
    times = output_times(until, every)
    check_cycles(modes, until, problem.source)
    if analysis.floquet is None and analysis.condensation is not None:
        raise PhysicsError(
            "simulate cannot integrate a system with directions without inertia: "
            + ", ".join(analysis.condensation.condensed)
            + " carry no mass, so their accelerations are not defined",
            hint="give them a small mass, or use 'vibcalc verify', which simulates the limit of a vanishing one",
            source=problem.source,
        )
    if not names:
        raise PhysicsError("nothing to simulate: no degree of freedom is left", source=problem.source)
    try:
        with deadline.step("the simulation's set-up (its equations of motion and its start)"):
            mech = analysis.mech
            sim = build_simulation(mech, forced=True)
            eq = analysis.search.chosen
            q_eq = np.array([float(sp.N(eq.values[q].xreplace(problem.values))) for q in analysis.forms.q])
            q0, v0, words = _start(modes, analysis, sim, q_eq, given, amplitude)
            energy, conservative = jacobi_integral(mech)
    except DeadlineExpired as exc:
        raise out_of_time(deadline, problem.source, exc) from None
    solution, coarse, calls = integrate_twice(
        sim.rhs, np.concatenate([q0, v0]), until, times, deadline, progress, problem.source
    )
    n = len(names)
    ys = solution.y
    position_errors = error_bounds(ys[:n].T, coarse[:n].T)
    velocity_errors = error_bounds(ys[n:].T, coarse[n:].T)
    h = h_drift = h_relative = None
    if energy is not None:
        h_values = np.array([float(energy(ys[:n, i], ys[n:, i])) for i in range(ys.shape[1])])
        h = tuple(float(x) for x in h_values)
        h_drift = float(np.max(np.abs(h_values - h_values[0])))
        motion = abs(h_values[0] - float(energy(q_eq, np.zeros(n))))
        h_relative = h_drift / motion if motion > 0 else None
    return TimeResponse(
        coordinates=tuple(names),
        times=tuple(float(t) for t in solution.t),
        positions=tuple(tuple(float(x) for x in ys[:n, i]) for i in range(ys.shape[1])),
        velocities=tuple(tuple(float(x) for x in ys[n:, i]) for i in range(ys.shape[1])),
        start=words,
        initial_positions=tuple(float(x) for x in q0),
        initial_velocities=tuple(float(x) for x in v0),
        equilibrium=tuple(float(x) for x in q_eq),
        until=float(until),
        every=float(every),
        forced=has_time_forcing(mech),
        conservative=conservative,
        energy=h,
        energy_drift=h_drift,
        energy_relative_drift=h_relative,
        steps=calls,
        position_errors=position_errors,
        velocity_errors=velocity_errors,
    )


def time_response_figure(result: TimeResponse, title: str = "") -> Figure:
    """t against each coordinate, one panel a coordinate (their units differ)."""
    from vibcalc.steps import symbol_text

    panels = tuple(
        Panel(
            symbol_text(name),
            "t [s]",
            symbol_text(name),
            (Series(symbol_text(name), result.times, tuple(row[i] for row in result.positions)),),
        )
        for i, name in enumerate(result.coordinates)
    )
    return Figure(title or "time response", panels)
