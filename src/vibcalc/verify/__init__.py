"""Verification: predicted modes against a simulation of the full nonlinear
equations of motion (DOP853: :mod:`vibcalc.dop853` for the modes integrated
together, scipy's solve_ivp elsewhere).

For each mode the system starts at the equilibrium displaced a little along
that mode (with the matching velocities for complex, damped or gyroscopic
modes, so that one mode is excited alone). The simulated frequency comes from
the times of the zero crossings of the most-moving coordinate, found on the
dense solution with a root finder; the damping ratio from the logarithmic
decrement of successive peaks; an unstable mode's growth rate from the slope
of log|x(t)|. The integrator (the right-hand side of the full equations, implicit
constraints enforced with their second derivative and Baumgarte stabilisation,
the crossings and peaks) is :mod:`vibcalc.integrate` (for masses and rotors, by a rule on the system,
M(q) and f in numbers at each state: :mod:`vibcalc.analysis.point_masses`); the checks of flutter and of a Floquet
system's growth, and :class:`ModeCheck`, are :mod:`vibcalc.verify.growth`. The oscillating modes are
integrated in one call, each as an independent block of a stacked system on its
own time scale (:func:`_check_together`): one right-hand side evaluation serves
every mode, and the crossings and peaks are the integration's events.

Why it is over 400 lines: it is one job, checking each predicted mode against
the simulation; the checks for an oscillating mode, a steady motion, flutter
and a Floquet multiplier share the start along the mode, the window and the
tolerances, and the integrator they run on is already apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.support import lambdify_numeric, numpy_modules
from vibcalc.errors import PhysicsError, UsageError, VibcalcError, codes
from vibcalc.integrate import BAUMGARTE, Simulation, build_simulation, require_values, within
from vibcalc.integrate import crossings as _crossings
from vibcalc.integrate import peaks as _peaks
from vibcalc.integrate import project_onto_constraints as _project_onto_constraints
from vibcalc.runtime.deadline import Deadline, DeadlineExpired
from vibcalc.verify.extrapolate import at_zero_amplitude
from vibcalc.verify.growth import ModeCheck, check_floquet, check_flutter, stays_put, unsimulated
from vibcalc.working.answer_notes import Note, NoteKind

MAX_FAST_CYCLES = 2e4  # an explicit integrator must follow the fastest mode: beyond this many of its cycles, skip


@dataclass
class _Plan:
    """An oscillating mode ready to integrate: its start, the coordinate timed and the window."""

    mode: Any
    y0: Any
    k: int  # the most-moving coordinate, whose crossings are timed
    offset: float  # its equilibrium value
    omega_d: float  # predicted
    t_end: float
    atol: float


def check_mode(sim, mode, q_eq, amplitude, periods, tolerance, growing: float = 0.0, fastest: float = 0.0) -> ModeCheck:
    """One mode (not rigid-body, not massless), integrated on its own from ``q_eq`` displaced along it: the
    oscillation timed by its crossings, a decay or growth by its slope; ``sim`` any :class:`Simulation`."""
    plan = _plan(sim, mode, q_eq, amplitude, periods, tolerance, growing, fastest)
    if isinstance(plan, ModeCheck):
        return plan
    from scipy.integrate import solve_ivp

    solution = solve_ivp(
        sim.rhs, (0, plan.t_end), plan.y0, method="DOP853", rtol=RTOL, atol=plan.atol, dense_output=True
    )
    if solution.status != 0:
        return unsimulated(
            mode, "omega_d", plan.omega_d, passed=False, detail=f"the integration failed: {solution.message}"
        )
    samples = int(periods * 64) + 1
    crossings = _crossings(solution, plan.k, plan.offset, plan.t_end, samples)
    peaks = _peaks(solution, plan.k, sim.n, plan.offset, plan.t_end, samples) if mode.zeta else []
    return _judged(plan, crossings, peaks, periods, tolerance)


RTOL = 1e-11  # the integration's relative tolerance for a mode's oscillation


def _plan(sim, mode, q_eq, amplitude, periods, tolerance, growing: float = 0.0, fastest: float = 0.0):
    """The start and window of an oscillating mode (a :class:`_Plan`), or the check itself when the
    mode is not timed by its crossings (overdamped, rigid-body, unstable, flutter, skipped)."""
    import numpy as np

    n = sim.n
    state = np.asarray(mode.initial_state, dtype=float)
    q0 = q_eq + amplitude * state[:n]
    v0 = amplitude * state[n:]
    if sim.constraints is not None:
        placed = _project_onto_constraints(sim, q0)
        if placed is None:
            return unsimulated(mode, "omega_d", mode.omega_d, passed=False, detail="no start on the constraints")
        q0 = placed
    y0 = np.concatenate([q0, v0])
    k = int(np.argmax(np.abs(state[:n])))

    if mode.kind in ("overdamped", "divergence-decaying") and len(mode.eigenvalues) == 1:
        return _check_decay(sim, mode, q_eq, amplitude, state, k, tolerance)
    if mode.kind == "flutter-decaying":  # its partner grows from the same start and swamps it
        return ModeCheck(
            mode.index,
            mode.kind,
            "omega_d",
            mode.omega_d,
            None,
            None,
            detail="the decaying member of a flutter pair: its growing partner swamps it in the simulation",
        )
    if mode.kind in ("overdamped", "critically-damped"):
        return ModeCheck(
            mode.index, mode.kind, "omega_n", mode.omega, None, None, detail=f"{mode.kind}: no oscillation to time"
        )
    if mode.kind == "rigid-body":
        from scipy.integrate import solve_ivp

        t_end = 1.0
        solution = solve_ivp(sim.rhs, (0, t_end), y0, method="DOP853", rtol=1e-10, atol=1e-13)
        drift = float(np.max(np.abs(solution.y[:n] - q0[:, None]))) / amplitude
        return stays_put(mode, drift, tolerance, "released at rest along the mode, it should stay put")
    if mode.kind == "unstable":
        from scipy.integrate import solve_ivp

        sigma = mode.growth_rate
        t_end = math.log(1e3) / sigma  # grow by a thousand, still small
        small = amplitude * 1e-3
        y0 = np.concatenate([q_eq + small * state[:n], small * state[n:]])
        solution = solve_ivp(sim.rhs, (0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-15, dense_output=True)
        times = np.linspace(0.5 * t_end, t_end, 50)
        displacement = np.abs(solution.sol(times)[k] - q_eq[k])
        slope = float(np.polyfit(times, np.log(displacement), 1)[0])
        error = abs(slope - sigma) / sigma
        return ModeCheck(mode.index, mode.kind, "growth rate", sigma, slope, error, passed=error <= tolerance)

    rate = mode.omega_d or mode.omega or mode.growth_rate or 0.0
    if rate > 0 and fastest / rate * periods > MAX_FAST_CYCLES:
        return ModeCheck(
            mode.index,
            mode.kind,
            "omega_d" if mode.omega_d else "omega_n",
            rate,
            None,
            None,
            detail=f"not simulated: another mode is {fastest / rate:.3g} times faster (a stiff system), "
            "too many steps for an explicit integrator",
        )
    if mode.kind == "flutter":
        return check_flutter(sim, mode, state, q_eq, k, amplitude, periods, tolerance)

    omega_d = mode.omega_d if mode.omega_d is not None else mode.omega
    period = 2 * math.pi / omega_d
    if (fading := _too_damped_to_time(mode.zeta, amplitude)) is not None:
        return unsimulated(mode, "omega_d", omega_d, zeta_predicted=mode.zeta, detail=fading)
    t_end = _window(mode.zeta, periods) * period
    if growing > 0 and mode.zeta and mode.zeta > 0:
        # beside a growing mode, whatever the nonlinear terms put into it (~1e-6) outgrows this decaying one
        outgrown = 1e-6 * math.exp((growing + mode.zeta * (mode.omega or omega_d)) * 3 * period)
        if outgrown > 1e-3:
            return unsimulated(
                mode,
                "omega_d",
                omega_d,
                zeta_predicted=mode.zeta,
                detail="decays while another mode grows: the growing one swamps it in the simulation",
            )
    return _Plan(mode, y0, k, float(q_eq[k]), omega_d, t_end, 1e-14 * max(1.0, amplitude))


def _judged(plan: _Plan, crossings: list, peaks: list, periods: float, tolerance: float) -> ModeCheck:
    """The check of a mode from the simulated upward crossings of its coordinate and its peaks
    (displacements from the equilibrium at the maxima, in time order)."""
    mode, omega_d = plan.mode, plan.omega_d
    period = 2 * math.pi / omega_d
    crossings, peaks = [float(c) for c in crossings], [float(p) for p in peaks]  # plain floats and bools out
    if len(crossings) < 3:
        return unsimulated(
            mode,
            "omega_d",
            omega_d,
            passed=False,
            detail="the simulated motion does not oscillate about the equilibrium",
        )
    simulated_period = (crossings[-1] - crossings[0]) / (len(crossings) - 1)
    simulated = 2 * math.pi / simulated_period
    error = abs(simulated - omega_d) / omega_d
    passed = error <= tolerance
    detail = ""
    if mode.zeta == 0.0 and mode.omega_d is not None:
        detail = "zeta is zero to round-off: the mode neither decays nor grows"
    elif plan.t_end < periods * period * (1 - 1e-12):
        detail = f"measured over {plan.t_end / period:.3g} periods: by then the motion has decayed a millionfold"
    damping: dict = {}
    if mode.zeta:
        peaks = [p for p in peaks if p > 0]
        if len(peaks) >= 2:
            cycles = len(peaks) - 1
            delta = math.log(peaks[0] / peaks[-1]) / cycles
            zeta = delta / math.sqrt(4 * math.pi**2 + delta**2)
            zeta_error = abs(zeta - mode.zeta) / mode.zeta
            damping = {"zeta_predicted": mode.zeta, "zeta_simulated": zeta, "zeta_error": zeta_error}
            passed = passed and zeta_error <= max(tolerance, 1e-2)
    return ModeCheck(
        mode.index,
        mode.kind,
        "omega_d" if mode.zeta else "omega_n",
        omega_d,
        simulated,
        error,
        passed=passed,
        detail=detail,
        **damping,
    )


def _check_together(sim, plans: list[_Plan], periods: float, tolerance: float) -> list[ModeCheck] | None:
    """The oscillating modes integrated in one call: each mode's motion is a block of one stacked
    system, in its own time scale τ = t / t_end (so every window is τ in [0, 1] and the step
    follows each mode's own period), its crossings and peaks found as events. The blocks do not
    interact; the tolerances are divided by √(blocks), so that one block's error cannot hide in the
    stack's root-mean-square error norm (the step control sees each block at least as strictly as
    alone, up to DOP853's mix of its two error estimates). The integrator is :mod:`vibcalc.dop853`
    (scipy's DOP853 and event location without importing ``scipy.integrate``). None when the
    integration fails (then each mode is integrated alone and its own failure is reported)."""
    import numpy as np

    from vibcalc.dop853 import Crossing, integrate

    rates = sim.rates
    width = 2 * sim.n
    count = len(plans)
    scale = np.array([plan.t_end for plan in plans])

    def stacked(tau, y):
        return (rates(tau * scale, y.reshape(count, width)) * scale[:, None]).ravel()

    events: list[Crossing] = []
    for b, plan in enumerate(plans):
        events.append(Crossing(b * width + plan.k, plan.offset, 1.0))  # upward through the equilibrium
        if plan.mode.zeta:
            events.append(Crossing(b * width + sim.n + plan.k, 0.0, -1.0))  # a peak: the velocity falls through 0
    shrink = math.sqrt(count)
    atol = np.repeat([plan.atol / shrink for plan in plans], width)
    y0 = np.concatenate([plan.y0 for plan in plans])
    solution = integrate(stacked, 1.0, y0, RTOL / shrink, atol, events)
    if solution.status != 0:
        return None
    checks = []
    e = 0
    for b, plan in enumerate(plans):
        crossings = list(solution.t_events[e] * plan.t_end)
        e += 1
        peaks: list = []
        if plan.mode.zeta:
            peaks = list(solution.y_events[e][:, b * width + plan.k] - plan.offset)
            e += 1
        checks.append(_judged(plan, crossings, peaks, periods, tolerance))
    return checks


def _check_steady(sim, analysis, modes, q_eq, amplitude, periods, tolerance) -> list[ModeCheck]:
    """Modes about a steady motion: the cyclic coordinate starts at the rate its conserved momentum gives
    at the displaced position (so the momentum is that of the steady motion), and the rigid-body mode of
    the cyclic coordinate checks that the steady motion stays steady in the full equations."""
    from dataclasses import replace

    import numpy as np
    from scipy.integrate import solve_ivp

    steady = analysis.steady
    forms = analysis.forms
    values = analysis.problem.values
    n = sim.n
    c = forms.names.index(steady.cyclic)
    rate = lambdify_numeric([forms.q, forms.v], steady.rate_law.xreplace(values), modules=numpy_modules())
    checks = []
    for mode in modes:
        state = np.array(mode.initial_state, dtype=float)
        q0 = q_eq + amplitude * state[:n]
        v0 = amplitude * state[n:]
        v0[c] = float(rate(q0, v0))
        if mode.kind == "rigid-body" and state[c] != 0:
            period = 2 * math.pi / abs(v0[c]) if v0[c] else 1.0
            solution = solve_ivp(
                sim.rhs, (0, period), np.concatenate([q0, v0]), method="DOP853", rtol=1e-11, atol=1e-14
            )
            others = [i for i in range(n) if i != c]
            drift = float(np.max(np.abs(solution.y[others] - q0[others, None]))) / amplitude
            detail = f"the steady motion, shifted in {steady.cyclic}, stays steady for one turn"
            checks.append(stays_put(mode, drift, tolerance, detail))
            continue
        state[n:] = v0 / amplitude
        checks.append(check_mode(sim, replace(mode, initial_state=list(state)), q_eq, amplitude, periods, tolerance))
    return checks


FAST = 100.0  # the regularised massless direction vibrates this many times faster than the fastest mode


def _massless_inertia(analysis: Any, modes: tuple) -> tuple[Any, Note | None]:
    """A small mass along each direction without inertia (None without any): ε Z Zᵀ with ε chosen so
    that the direction's own mode is FAST times the fastest mode. The condensed modes are the limit
    ε → 0; their frequencies move by about (1/FAST)² = 1e-4, inside the tolerance."""
    condensation = analysis.condensation
    if condensation is None:
        return None, None
    import numpy as np

    from vibcalc.analysis.support import to_numpy

    values = analysis.problem.values
    K = to_numpy(analysis.linearization.stiffness_matrix, values)
    if analysis.linearization.tangent_basis is not None:
        raise VibcalcError(
            "verify cannot simulate a condensed system with implicit constraints yet",
            hint="the frequencies from 'vibcalc freq' stand; only the simulation is missing",
            source=analysis.problem.source,
        )
    fastest = max((md.omega or md.growth_rate or md.modulus or 0.0) for md in modes if md.kind != "massless") or 1.0
    extra = np.zeros_like(K)
    for direction in condensation.massless_directions:
        z = np.array([float(sp.N(x.xreplace(values))) for x in direction])
        z = z / np.linalg.norm(z)
        epsilon = float(z @ K @ z) / (FAST * fastest) ** 2
        extra += epsilon * np.outer(z, z)
    note = Note(
        NoteKind.SIMULATION,
        "the simulation gives each direction without inertia a small mass (its own mode "
        f"{FAST:g} times faster than the fastest mode): the condensed answer is the limit of a vanishing mass",
    )
    return extra, note


DECAY = 1e-6  # a damped mode is measured until it has decayed this far (then round-off would dominate)


def _too_damped_to_time(zeta: float | None, amplitude: float) -> str | None:
    """Why a damped oscillation cannot be timed, or None: its three crossings span about three periods, by
    which it has decayed by e^(−3δ) (δ = 2πζ/√(1 − ζ²) a period); below 100 times the integration's absolute
    tolerance (1e-14·max(1, a)) against the amplitude a, the crossings are the integrator's error, not the
    mode's (m = 1, k = 100, c = 18, ζ = 0.9: e^(−39), 4.56 was timed for ω_d = 4.36)."""
    if not zeta or not 0 < zeta < 1:
        return None
    decrement = 2 * math.pi * zeta / math.sqrt(1 - zeta * zeta)
    if 3 * decrement <= math.log(amplitude / (100 * 1e-14 * max(1.0, amplitude))):
        return None
    return (
        f"ζ = {zeta:.3g} decays it e^(−{decrement:.3g}) a period, below the integration's "
        "tolerance before three crossings can be timed"
    )


def _window(zeta: float | None, periods: float) -> float:
    """How many periods to measure: ``periods``, but no longer than the motion takes to decay by
    :data:`DECAY` (at least 3 periods, so that there are crossings to time)."""
    if not zeta or zeta <= 0 or zeta >= 1:
        return periods
    decrement = 2 * math.pi * zeta / math.sqrt(1 - zeta * zeta)  # log decay per period
    return min(periods, max(3.0, math.log(1 / DECAY) / decrement))


def check_options(problem: m.Problem, amplitude: float, periods: float, tolerance: float) -> None:
    """What verify needs before any work: positive options, and values for every parameter of a continuous
    member (a lumped problem's once its mechanics are known: its excitation may have none)."""
    if problem.members:
        require_values(problem, "verify simulates")
    if amplitude <= 0 or periods <= 0 or tolerance <= 0:
        raise UsageError("--amplitude, --periods and --tolerance must be positive", code=codes.BAD_VALUE)


def simulated_checks(
    analysis: Any, modes: tuple, amplitude: float, periods: float, tolerance: float, deadline: Deadline
) -> tuple[list[ModeCheck], tuple[Note, ...]]:
    """Each predicted mode (or the Floquet growth) against a simulation of the full equations, and
    the note on how it was simulated. ``deadline`` bounds the simulation; the analysis is done."""
    import numpy as np

    problem = analysis.problem
    try:
        with deadline.step("the simulations that check the modes"):
            extra, note = (None, None) if analysis.floquet is not None else _massless_inertia(analysis, modes)
            eq = analysis.search.chosen
            q_eq = np.array([float(sp.N(eq.values[q].xreplace(problem.values))) for q in analysis.forms.q])
            mech, held = free_system(analysis, q_eq)
            # the same mechanics (or its copy with the supports held): reduction and energies are not redone
            sim = within(_simulation(analysis, mech, extra), deadline)
            growing = max([md.growth_rate for md in modes if md.growth_rate is not None], default=0.0)
            fastest = max([md.omega_d or md.omega or md.growth_rate or md.modulus or 0.0 for md in modes], default=0.0)
            linear = True  # the prediction is the zero-amplitude limit (not the backbone's at the amplitude)
            if analysis.floquet is not None:  # periodic coefficients: no modes, one check of the growth
                checks = [check_floquet(sim, analysis.floquet, q_eq, amplitude, periods, tolerance)]

                def again(i: int, a: float) -> ModeCheck:
                    return check_floquet(sim, analysis.floquet, q_eq, a, periods, tolerance)

            elif analysis.steady is not None:
                checks = _check_steady(sim, analysis, modes, q_eq, amplitude, periods, tolerance)

                def again(i: int, a: float) -> ModeCheck:
                    return _check_steady(sim, analysis, (modes[i],), q_eq, a, periods, tolerance)[0]

            else:
                backbone, said = _on_the_backbone(analysis, modes, amplitude)
                note, linear, modes = note or said, backbone is modes, backbone
                checks = _check_modes(sim, modes, q_eq, amplitude, periods, tolerance, growing, fastest)

                def again(i: int, a: float) -> ModeCheck:
                    return check_mode(sim, modes[i], q_eq, a, periods, tolerance, growing, fastest)

            extrapolated = None
            if linear:
                checks, extrapolated = at_zero_amplitude(checks, again, amplitude, tolerance)
    except DeadlineExpired as exc:
        raise PhysicsError(
            str(exc),
            hint=f"simulate fewer periods (--periods), {deadline.more_time()}, or verify a smaller system",
            source=problem.source,
            code=codes.OUT_OF_TIME,
        ) from None
    return checks, tuple(n for n in (held, note, extrapolated) if n is not None)


def _simulation(analysis: Any, mech: Any, extra: Any) -> Simulation:
    """The free system's equations as a :class:`Simulation`: M(q) and f(q, q̇) in numbers at each state for
    masses and rotors (:func:`~vibcalc.analysis.point_masses.point_masses`, a rule on the system alone),
    else Lagrange's equations derived symbolically (:func:`build_simulation`)."""
    from vibcalc.analysis.point_masses import numeric_rates, point_masses

    masses = point_masses(analysis.forms) if mech is analysis.mech else None
    if masses is None:
        return build_simulation(mech, extra)
    rates = numeric_rates(masses, extra)

    def rhs(time, y):
        return rates(time, y[None, :])[0]

    return Simulation(masses.n, rhs, None, None, rates)


SAMPLE_TIMES = (0.0, 0.377, 1.0, 2.718, 7.389)  # where the free system's equations at rest are compared


def free_system(analysis: Any, q_eq: Any) -> tuple[Any, Note | None]:
    """The mechanics whose free vibration the predicted modes are of, and the note that says how it was
    made. When the prescribed motion only forces the system (time variation "forced"), each moving
    support is held still at its mean position, as the equilibrium analysis holds it
    (:func:`~vibcalc.analysis.moving_supports.held_still`); a turning frame (steady) and the shaking of
    a Floquet problem (periodic) are the system itself and stay. Refuses when the system so simulated
    is not the one the prediction is of: the equilibrium does not rest in it at every t, or holding the
    supports changes the linearized M, C, K."""
    from vibcalc.analysis.moving_supports import support_points
    from vibcalc.integrate import free_linearization

    problem = analysis.problem
    kind = analysis.time_variation.kind
    note = None
    if kind not in ("forced", "periodic", "steady"):
        return analysis.mech, None
    mech, arguments = held_mechanics(analysis)
    if arguments:
        names = ", ".join(point.name for point, _ in support_points(problem, problem.time))
        what = f"the moving support {names}" if names else "the prescribed motion"
        note = Note(
            NoteKind.SIMULATION,
            f"the simulation holds {what} still at its mean position, where the equilibrium is found: "
            "the free vibration the frequencies are of, without the excitation",
        )
    multipliers = [float(sp.N(x.xreplace(problem.values))) for x in analysis.search.chosen.multipliers.values()]
    held = free_linearization(mech, q_eq, multipliers, SAMPLE_TIMES)
    # the moving system's M, C, K alone: its residual holds the support's motion (its w and Y need no value)
    moving = free_linearization(analysis.mech, q_eq, multipliers, SAMPLE_TIMES, False) if arguments else held
    reason = _not_the_same(held, moving, q_eq)
    if reason:
        points = support_points(problem, problem.time)
        raise PhysicsError(
            f"verify cannot simulate the free vibration the answer is of: {reason}",
            points[0][0].span if points else None,
            hint="the answer of 'vibcalc freq' stands unchecked by a simulation; a support that moves on its "
            "own (not with a turning frame, not as excitation through a force) can be held still",
            source=problem.source,
        )
    return mech, note


def held_mechanics(analysis: Any) -> tuple[Any, frozenset]:
    """The mechanics ``verify`` simulates and the arguments Ωt of the supports it holds still: under a
    prescribed motion that only forces the system, each moving support at its mean position (its sin and
    cos at 0, :func:`~vibcalc.analysis.moving_supports.held_still`); else the file's own."""
    from vibcalc.analysis.moving_supports import held_still, support_arguments

    if analysis.time_variation.kind != "forced":
        return analysis.mech, frozenset()
    arguments = support_arguments(analysis.problem)
    if not arguments:
        return analysis.mech, arguments
    return analysis.mech.held(lambda expr: held_still(expr, arguments)), arguments


def _not_the_same(held: list, moving: list, q_eq: Any) -> str:
    """Why the simulated free system (``held``: (r, M, C, K) at each sample time) is not the free part of
    the file's (``moving``), or "" when it is: the equilibrium rests in it, and M, C, K agree."""
    import numpy as np

    for (r, *held_matrices), (_, *matrices) in zip(held, moving):
        stiffness = float(np.max(np.abs(matrices[2]), initial=0.0))
        inertia = max(float(np.max(np.abs(x), initial=0.0)) for x in matrices[:2])  # when K is 0
        size = max(stiffness * max(1.0, float(np.max(np.abs(q_eq), initial=0.0))), inertia, 1e-300)
        if float(np.max(np.abs(r), initial=0.0)) > 1e-8 * size:
            return "the equilibrium does not rest in the simulated system (t still drives it there)"
        for name, ours, theirs in zip("MCK", held_matrices, matrices):
            scale = max(float(np.max(np.abs(theirs), initial=0.0)), float(np.max(np.abs(ours), initial=0.0)))
            if float(np.max(np.abs(ours - theirs), initial=0.0)) > 1e-8 * max(scale, 1e-300):
                return f"holding the moving support still changes the linearized {name}"
    return ""


def _check_decay(sim, mode, q_eq, amplitude: float, state, k: int, tolerance: float) -> ModeCheck:
    """A real root s < 0: started on its eigenvector (q, s q), the motion decays as e^(s·t) alone; the slope
    of ln|q_k − q_eq| while it decays a thousandfold is the simulated s."""
    import numpy as np
    from scipy.integrate import solve_ivp

    s = mode.eigenvalues[0].real
    n = sim.n
    t_end = math.log(1e3) / -s
    y0 = np.concatenate([q_eq + amplitude * state[:n], amplitude * state[n:]])
    solution = solve_ivp(sim.rhs, (0, t_end), y0, method="DOP853", rtol=1e-11, atol=1e-16, dense_output=True)
    if not solution.success:
        return ModeCheck(mode.index, mode.kind, "decay rate", s, None, None, passed=False, detail=solution.message)
    times = np.linspace(0.0, t_end, 50)
    displacement = np.abs(solution.sol(times)[k] - q_eq[k])
    slope = float(np.polyfit(times, np.log(displacement), 1)[0])
    error = abs(slope - s) / abs(s)
    return ModeCheck(
        mode.index,
        mode.kind,
        "decay rate",
        s,
        slope,
        error,
        passed=error <= tolerance,
        detail="started on its eigenvector: the slope of ln|q| is the eigenvalue s",
    )


def _on_the_backbone(analysis: Any, modes: tuple, amplitude: float) -> tuple[tuple, Note | None]:
    """One conservative degree of freedom: the prediction at the amplitude is the backbone's ω
    (:mod:`vibcalc.analysis.backbone`, the period integral), not the linear ω, which holds only as the
    amplitude goes to zero. Elsewhere (or past a separatrix, said in the note) the modes as they are."""
    from dataclasses import replace

    if len(modes) != 1 or modes[0].kind != "oscillatory" or modes[0].initial_state is None:
        return modes, None
    from vibcalc.analysis.backbone import backbone_frequency  # one degree of freedom only: not imported beyond

    mode = modes[0]
    displacement = amplitude * float(mode.initial_state[0])
    try:
        omega = backbone_frequency(analysis, displacement)
    except PhysicsError as refusal:
        return modes, Note(NoteKind.SIMULATION, f"the linear ω is the prediction: {refusal.message}")
    if omega is None:
        return modes, None
    note = Note(
        NoteKind.SIMULATION,
        f"the predicted ω is the backbone's at the amplitude {displacement:g} (the period integral, "
        f"vibcalc backbone); the linear ω is {mode.omega:.10g}",
    )
    return (replace(mode, omega=omega),), note


def _check_modes(sim, modes, q_eq, amplitude, periods, tolerance, growing, fastest) -> list[ModeCheck]:
    """Every mode's check, in order: the oscillating ones integrated together (:func:`_check_together`)."""
    checks: list = []
    for mode in modes:
        if mode.kind == "massless":
            checks.append(unsimulated(mode, "rest", None, detail="no inertia: condensed statically, no vibration"))
        else:
            checks.append(_plan(sim, mode, q_eq, amplitude, periods, tolerance, growing, fastest))
    plans = [c for c in checks if isinstance(c, _Plan)]
    together = _check_together(sim, plans, periods, tolerance) if plans else []
    if together is None:  # each on its own, so that the failing one says so
        together = [check_mode(sim, p.mode, q_eq, amplitude, periods, tolerance, growing, fastest) for p in plans]
    done = iter(together)
    return [next(done) if isinstance(c, _Plan) else c for c in checks]


__all__ = [
    "BAUMGARTE",
    "ModeCheck",
    "Simulation",
    "build_simulation",
    "check_options",
    "free_system",
    "held_mechanics",
    "simulated_checks",
]
