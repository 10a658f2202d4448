"""The time response of a continuous member (``vibcalc simulate``): the finite-element model of
:mod:`~vibcalc.analysis.continuum.fe` (the mesh of ``response``: 128 Hermite cubics for a beam, 512 linear
elements otherwise, a node at every station, force and given point) from a start, under the member's
harmonic forces, at the stations of ``response`` (a Timoshenko beam's section rotations ψ there too, after
the deflections w, where an end leaves ψ free).

The motion is the model's exact solution by modal superposition over *all* its modes (no modal
truncation, no time step): with mass-normalised modes φₙ (ΦᵀMΦ = I) and the modal damping
cₙ = 2ζωₙ + α + βωₙ² of the member's ``zeta=``, ``alpha=``, ``beta=`` (C = αM + βK), each modal coordinate
obeys q̈ₙ + cₙq̇ₙ + ωₙ²qₙ = φₙᵀF̂ e^{iΩt} (its real part) and is, with h = cₙ/2 and d² = ωₙ² − h²,

    qₙ(t) = e^{−ht} [aₙ C + (bₙ + h aₙ) S] + Re(Pₙ e^{iΩt}),   C = cos dt, S = sin(dt)/d

(cosh and sinh past critical damping, t at it), Pₙ = φₙᵀF̂/(ωₙ² − Ω² + iΩcₙ) the steady state (t e^{iΩt}
at an undamped resonance), aₙ, bₙ the start's modal displacement and velocity less the steady state's.
The convergence is the largest change of the stations' displacements over the run against the model
with half the elements, relative to the largest displacement: a change between two meshes, not a bound
on the error (a plucked string's kink converges slowly: its error at 512 elements is larger than that change).

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.continuum import analyse
>>> p = load("string s length 1 T=1 rho=1 ends fixed fixed")
>>> r = member_motion(analyse(p.members[0], p.values), p.values, [0.0, 0.5, 1.0], initial=("mode1=0.01",))
>>> [round(row[1], 6) + 0.0 for row in r.response["positions"]]  # w(L/2) = 0.01 cos(πt): 0.01, 0, −0.01
[0.01, 0.0, -0.01]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.analysis.continuum import MemberAnalysis, element_name, error_bound, member_mesh, member_number
from vibcalc.analysis.continuum.discrete import Discretised, discretised
from vibcalc.analysis.continuum.exact import holds_displacement
from vibcalc.analysis.continuum.fe import element_order
from vibcalc.errors import PhysicsError, Source, codes

BEAM_ELEMENTS = 128  # as response: the convergence table's finest mesh, and half of it to compare
WAVE_ELEMENTS = 512
CHUNK = 2000  # output times evaluated at once (times × modes floats)


@dataclass(frozen=True)
class MemberMotion:
    """``simulate`` of a member: the :class:`~vibcalc.time_response.TimeResponse` over the stations
    (``response``), the model that gave it and its change against half the elements."""

    response: Any  # the TimeResponse's fields (a dict) here; the answer's TimeResponse there
    elements: int
    element: str  # "Hermite cubic" or "linear"
    modes: int  # the model's modes superposed (all of them)
    stations: tuple[float, ...]
    change: float  # largest |w_N − w_{N/2}| over the run and stations, relative to the largest |w_N|
    damping: tuple[tuple[str, float], ...]
    forcing: float | None  # Ω of the member's forces (rad/s), None without forces
    point_start: bool = False  # started at a point (a pluck): a kink, slow to converge
    lumped: tuple[str, ...] = ()  # the lumped coordinates beside the member (after the stations)
    exponential: bool = False  # non-proportional damping: the state's exact exponential, not modal superposition
    dampers: tuple[str, ...] = ()  # the lumped dampers beside the member (they act), as written
    # each printed number's error bound: [time][coordinate] as response["positions"], and the start's q(0)
    bounds: tuple[tuple[float, ...], ...] = ()
    start_bounds: tuple[float, ...] = ()


def _free(a, b, omega, h, t):
    """e^{−ht}[a C + (b + h a) S] and its rate, for every mode (columns) at the times ``t`` (rows)."""
    import numpy as np

    t = t[:, None]
    d2 = omega**2 - h**2
    under = d2 > 0
    d = np.sqrt(np.where(under, d2, 0.0))
    e = np.sqrt(np.where(under, 0.0, -d2))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        decay = np.exp(-h * t)
        C = np.where(under, decay * np.cos(d * t), 0.0)
        S = np.where(under, decay * np.sin(d * t) / np.where(under, d, 1.0), 0.0)
        # past critical damping: s₁ = −ω²/(h + e) (= e − h without cancellation), s₂ = −(h + e)
        s1 = np.where(under, 0.0, -(omega**2) / np.where(h + e > 0, h + e, 1.0))
        E1, E2 = np.exp(s1 * t), np.exp(-(h + e) * t)
        x = 2 * e * t
        near = x < 1e-8
        ratio = np.where(
            near, t * (1 + x / 2) * E2, np.where(x < 30, E2 * np.expm1(x), E1 - E2) / np.where(near, 1.0, 2 * e)
        )
        C = np.where(under, C, (E1 + E2) / 2)
        S = np.where(under, S, ratio)
    q = a * C + (b + h * a) * S
    rate = b * C - (a * omega**2 + h * b) * S
    return q, rate


def _motion(model: Discretised, start: Any, damping: dict, force: Any, Omega: float | None, rows, times, deadline):
    """The dofs ``rows``' displacement and velocity (rows: times), and the energy ½q̇ᵀq̇ + ½Σωₙ²qₙ²."""
    import numpy as np

    Phi, omega = model.vectors, model.omegas
    M = model.model.mass
    a0 = Phi.T @ (M @ start.displacement)
    b0 = Phi.T @ (M @ start.velocity)
    c = 2 * damping.get("zeta", 0.0) * omega + damping.get("alpha", 0.0) + damping.get("beta", 0.0) * omega**2
    h = c / 2
    P = np.zeros(len(omega), dtype=complex)
    resonant = np.zeros(len(omega), dtype=bool)
    g = Phi.T @ force if force is not None else np.zeros(len(omega), dtype=complex)
    if Omega is not None:
        denominator = omega**2 - Omega**2 + 1j * Omega * c
        resonant = np.abs(denominator) <= 1e-12 * max(Omega**2, float(np.max(omega)) ** 2)
        P = np.where(resonant, g / (2j * Omega), g / np.where(resonant, 1.0, denominator))
    # the start less the steady state's (at t = 0: P; at resonance t·P e^{iΩt}: 0, and its rate P)
    a = a0 - np.where(resonant, 0.0, P.real)
    b = b0 - np.where(resonant, P.real, (1j * (Omega or 0.0) * P).real)
    shapes = Phi[np.asarray(rows, dtype=int), :]
    out_w, out_v, energy = [], [], []
    for lo in range(0, len(times), CHUNK):
        deadline.check()
        t = np.asarray(times[lo : lo + CHUNK], dtype=float)
        q, rate = _free(a, b, omega, h, t)
        if Omega is not None:
            phase = np.exp(1j * Omega * t)[:, None]
            steady = np.where(resonant, t[:, None] * P * phase, P * phase)
            steady_rate = np.where(resonant, P * phase + t[:, None] * 1j * Omega * P * phase, 1j * Omega * P * phase)
            q, rate = q + steady.real, rate + steady_rate.real
        out_w.append(q @ shapes.T)
        out_v.append(rate @ shapes.T)
        energy.append(0.5 * np.sum(rate**2 + (omega * q) ** 2, axis=1))
    return np.vstack(out_w), np.vstack(out_v), np.concatenate(energy)


def _damped_motion(model: Discretised, start: Any, C: Any, force: Any, Omega: float | None, rows, times, deadline):
    """The dofs ``rows``' displacement and velocity (rows: times) under a viscous C that does not keep the
    undamped modes apart (None: the forcing drives an undamped mode at its frequency, which C does not
    reach). In the modal coordinates η (u = Φη) and the energy state z = [dη; η̇] (d = ωₙ, 1 for a rigid-body
    mode) the motion is ż = Az + [0; ΦᵀF̂ e^{iΩt}], A = [[0, diag d], [−diag(ωₙ²/d), −ΦᵀCΦ]]: the steady
    state Re(P e^{iΩt}), (diag ωₙ² − Ω² + iΩΦᵀCΦ) P = ΦᵀF̂, plus the exact exponential z(t) = e^{At} z(0) of
    the rest, stepped from output time to output time by e^{AΔt} (scaling and squaring: no time-step error).
    A is bounded by ωₙ and near-skew, so its exponential is well conditioned, defective (critical damping,
    a rigid-body mode) or not."""
    import numpy as np
    from scipy.linalg import expm

    Phi, omega = model.vectors, model.omegas
    M = model.model.mass
    n = len(omega)
    modal = Phi.T @ (C @ Phi)
    modal = (modal + modal.T) / 2
    d = np.where(omega > 0, omega, 1.0)
    A = np.block([[np.zeros((n, n)), np.diag(d)], [-np.diag(omega**2 / d), -modal]])
    eta, rate = Phi.T @ (M @ start.displacement), Phi.T @ (M @ start.velocity)
    P = np.zeros(n, dtype=complex)
    if Omega is not None:
        dynamic = np.diag(omega**2 - Omega**2).astype(complex) + 1j * Omega * modal
        if np.linalg.cond(dynamic) > 1e12:
            return None
        P = np.linalg.solve(dynamic, Phi.T @ force)
    z = np.concatenate([d * (eta - P.real), rate - (1j * (Omega or 0.0) * P).real])
    shapes = Phi[np.asarray(rows, dtype=int), :]
    out_w, out_v = [], []
    step, propagator, now = None, None, 0.0
    for k, t in enumerate(times):
        if k % 500 == 0:
            deadline.check()
        gap = float(t) - now
        if gap != 0.0:
            if step is None or abs(gap - step) > 1e-12 * abs(step):
                step, propagator = gap, expm(A * gap)
            z = propagator @ z
            now = float(t)
        q, v = z[:n] / d, z[n:]
        if Omega is not None:
            phase = P * np.exp(1j * Omega * now)
            q, v = q + phase.real, v + (1j * Omega * phase).real
        out_w.append(shapes @ q)
        out_v.append(shapes @ v)
    return np.array(out_w), np.array(out_v), np.zeros(len(times))


def member_motion(
    result: MemberAnalysis,
    values: dict,
    times: Any,
    initial: tuple[str, ...] | list[str] = (),
    amplitude: float = 0.01,
    source: Source | None = None,
    deadline: Any = None,
    progress: Callable[[float], None] | None = None,
) -> MemberMotion:
    """The member's motion from the start (``initial`` as :func:`parse_start` reads it, else the first mode
    that vibrates × ``amplitude``) under its harmonic forces, at the stations of ``response``."""
    import numpy as np

    from vibcalc.analysis.continuum.forced import SYMBOL, coupled_damping, response_stations
    from vibcalc.runtime.deadline import Deadline

    deadline = deadline if deadline is not None else Deadline(60.0)
    member = result.member
    length = result.values[0][1]
    from vibcalc.analysis.continuum.starts import parse_start, start_of

    lumped = result.coupling.coordinates if result.coupling is not None else ()
    entries = parse_start(initial, member, length, lumped)
    forces, Omega = _forces(member, values, length, source, result.coupling)
    pushed = result.coupling.forces if result.coupling is not None and result.coupling.forces else ()
    points = [a for a, _ in forces] + [e.at for e in entries if e.kind == "point"]
    stations = response_stations(member.kind, member.ends, length, points)
    xs = [x for x, _ in stations]
    names = tuple(f"{SYMBOL[member.kind]}({name})" for _, name in stations)
    rotations = [(x, name) for x, name in stations] if member.shear else []  # ψ too, where an end leaves it free
    damping = tuple((name, member_number(v, values, name, member, source)) for name, v in member.damping)
    given = dict(damping)
    dampers = bool(lumped) and bool(result.coupling.damping)  # type: ignore[union-attr]
    lines = result.coupling.damper_lines if dampers else ()  # type: ignore[union-attr]
    if lumped:
        coupled_damping(member, given, source, result.coupling)
    # beside lumped elements Rayleigh's damping of the member's elements and the lumped dampers do not keep
    # the coupled modes apart: the exact exponential of the state (a member alone, or zeta=: modal)
    state = bool(lumped) and (dampers or any(given.get(name, 0.0) != 0.0 for name in ("alpha", "beta")))
    fine = member_mesh(result, BEAM_ELEMENTS, WAVE_ELEMENTS)
    runs = []
    for elements in (fine, fine // 2):
        model = discretised(result, xs + points, elements)
        turning = [(x, name) for x, name in rotations if model.rotation(x) >= 0]
        # the read-out: the stations' w, then ψ where it is free, then the lumped coordinates
        rows = [model.dof(x) for x in xs] + [model.rotation(x) for x, _ in turning] + model.rows([])
        start = start_of(entries, model, member, amplitude)
        force = np.zeros(model.model.stiffness.shape[0], dtype=complex)
        for a, f in forces:
            force[model.dof(a)] += f
        if pushed:  # the lumped coordinates' own forces
            force[model.size - model.lumped :] += np.array(pushed)
        acting = force if Omega is not None else None
        if state:
            C = model.damping(given.get("alpha", 0.0), given.get("beta", 0.0))
            motion = _damped_motion(model, start, C, acting, Omega, rows, times, deadline)
            if motion is None:
                raise PhysicsError(
                    f"the forces at Ω = {Omega:g} rad/s drive a mode of the {member.kind} '{member.name}' and the "
                    "lumped elements at its natural frequency, and the damping does not reach that mode: the "
                    "motion grows without bound (the steady state does not exist)",
                    member.forces[0].span if member.forces else result.coupling.force_span,  # type: ignore[union-attr]
                    hint="move the forcing frequency off the natural one ('vibcalc freq'), or damp the member "
                    "itself (alpha=, beta=)",
                    source=source,
                    code=codes.PHYSICS,
                )
        else:
            motion = _motion(model, start, given, acting, Omega, rows, times, deadline)
        runs.append((model, start, rows, turning, motion))
        if progress is not None:
            progress(0.5 * len(runs))
    (model, start, rows, turning, (w, v, energy)), (_, start_half, rows_half, _, (w_half, _, _)) = runs
    names += (*(f"ψ({name})" for _, name in turning), *lumped)
    # the change against half the elements: of the displacements (the stations' w and the lumped coordinates)
    shown = [i for i in range(len(rows)) if not len(xs) <= i < len(xs) + len(turning)]
    deflections, half = w[:, shown], w_half[:, shown]
    scale = float(np.max(np.abs(deflections))) if deflections.size else 0.0
    change = float(np.max(np.abs(deflections - half))) / scale if scale > 0 else 0.0
    conservative = Omega is None and not dampers and not any(value > 0 for value in given.values())
    drift = float(np.max(np.abs(energy - energy[0]))) if conservative else None
    response = dict(  # the fields of vibcalc.time_response.TimeResponse, less until and every
        coordinates=names,
        times=tuple(float(t) for t in times),
        positions=tuple(tuple(float(x) for x in row) for row in w),
        velocities=tuple(tuple(float(x) for x in row) for row in v),
        start=start.words,
        initial_positions=tuple(float(start.displacement[i]) for i in rows),
        initial_velocities=tuple(float(start.velocity[i]) for i in rows),
        equilibrium=tuple(0.0 for _ in names),
        forced=Omega is not None,
        conservative=conservative,
        energy=tuple(float(x) for x in energy) if conservative else None,
        energy_drift=drift,
        energy_relative_drift=drift / float(energy[0])
        if conservative and drift is not None and energy[0] > 0
        else None,
        method="state-space exponential" if state else "modal superposition",
        rtol=math.nan,
        atol=math.nan,
        steps=0,
    )
    element = element_name(member.kind, bool(member.shear))
    pluck = any(e.kind == "point" for e in entries)
    # a start at a point has a kink that converges slower than hᵖ: its bound takes the rate h^½ (a string
    # plucked at 0.3 was 1.10 × its hᵖ bound off d'Alembert's solution once, 0.46 × this one)
    order = 1.5 if pluck else element_order(member.kind, bool(member.shear))
    periods = [2 * math.pi / float(x) for x in model.omegas if x > 0][:1] + ([2 * math.pi / Omega] if Omega else [])
    bounds = motion_bounds(np.asarray(times, dtype=float), w, w_half, order, fine, max(periods, default=0.0))
    first = np.asarray(start.displacement)[np.asarray(rows, dtype=int)]  # q(0) as the start table reads it
    again = np.asarray(start_half.displacement)[np.asarray(rows_half, dtype=int)]
    largest = float(np.max(np.abs(first))) if first.size else 0.0
    start_bounds = tuple(error_bound(float(d), order, fine, largest) for d in np.abs(first - again))
    return MemberMotion(
        response,
        fine,
        element,
        len(model.omegas),
        tuple(xs),
        change,
        damping,
        Omega,
        pluck,
        lumped,
        state,
        lines,
        bounds,
        start_bounds,
    )


def motion_bounds(times, w, w_half, order: float, elements: int, period: float) -> tuple[tuple[float, ...], ...]:
    """Each displacement's error bound ([time][coordinate]) by freq's rule on its change against half the
    elements (:func:`~vibcalc.analysis.continuum.error_bound`): the largest change of that coordinate up to one
    ``period`` (the longest: the lowest mode's, the forcing's) past that time, since the change passes through
    zero where the error need not; at least the round-off 10 ε N² of the largest displacement. There is no
    time step: the motion is the model's in closed form (or its exact exponential)."""
    import numpy as np

    if not w.size:
        return ()
    change = np.abs(w - w_half)
    largest = float(np.max(np.abs(w)))
    ahead = np.searchsorted(times, times + period, side="right")  # the first time past t + period
    running = np.maximum.accumulate(change, axis=0)  # the largest change up to each time
    reach = running[np.clip(ahead - 1, 0, len(times) - 1)]
    return tuple(tuple(error_bound(float(d), order, elements, largest) for d in row) for row in reach)


def _forces(
    member: m.Member, values: dict, length: float, source: Source | None, coupling: Any = None
) -> tuple[list, float | None]:
    """The member's harmonic forces as (position, F̂) in numbers and their one frequency Ω (None without:
    neither on the member nor, beside lumped elements, on a lumped coordinate)."""
    lumped = coupling is not None and bool(coupling.forces)
    if not member.forces and not lumped:
        return [], None
    symbol = member.forces[0].frequency if member.forces else coupling.frequency
    span = member.forces[0].span if member.forces else coupling.force_span
    if lumped and coupling.frequency != symbol:
        raise PhysicsError(
            f"the lumped forces beside the {member.kind} '{member.name}' have the frequency {coupling.frequency}, "
            f"the member's {symbol}",
            coupling.force_span,
            hint="give every force the same w (the linear motion under each is their sum: simulate one file each)",
            source=source,
            code=codes.PHYSICS,
        )
    for f in member.forces[1:]:
        if f.frequency != symbol:
            raise PhysicsError(
                f"the forces on the {member.kind} '{member.name}' have two frequencies, {symbol} and {f.frequency}",
                f.span,
                hint="give every force the same w (the linear motion under each is their sum: simulate one file each)",
                source=source,
                code=codes.PHYSICS,
            )
    value = values.get(symbol, symbol)
    if getattr(value, "free_symbols", None):
        raise PhysicsError(
            f"the forces' frequency {symbol} needs a value to simulate the {member.kind} '{member.name}'",
            span,
            hint=f"give it one in 'parameters:' or with --set {symbol}=...",
            source=source,
            code=codes.PHYSICS,
        )
    Omega = float(value)  # type: ignore[arg-type]
    if not (math.isfinite(Omega) and Omega > 0):
        raise PhysicsError(
            f"the forcing frequency {symbol} = {Omega:g} must be positive to simulate",
            span,
            hint="a constant load is not a harmonic force",
            source=source,
            code=codes.PHYSICS,
        )
    out = []
    for f in member.forces:
        a = member_number(f.position, values, "a force's position", member, source)
        for end, x in zip(member.ends, (0.0, length), strict=True):
            if abs(a - x) <= 1e-12 * length and holds_displacement(member.kind, end):
                raise PhysicsError(
                    f"the {f.kind} at x = {a:g} acts on the {end} end of the {member.kind} '{member.name}', which "
                    "holds the displacement: the support takes it, and nothing moves",
                    f.span,
                    hint="put the force inside the span (0 < a < L) or at an end that is free to move",
                    source=source,
                    code=codes.PHYSICS,
                )
        out.append((a, (-1j if f.sine else 1.0) * member_number(f.value, values, f"the {f.kind}", member, source)))
    return out, Omega
