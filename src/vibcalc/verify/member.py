"""Verification of a continuous member's predicted frequencies (``vibcalc verify``): its finite-element
model (the mesh of ``response`` and ``simulate``) released from rest along each mode's shape, integrated
directly in time — the trapezoidal rule (Newmark's average acceleration, unconditionally stable, energy
conserving), M ü + K u = 0 with one sparse LU of K + (4/Δt²)M — and the frequency timed between the upward
zero crossings of the most-moving displacement. The integration uses K and M only, never the eigenvalues,
so a predicted frequency that is not the model's fails. A rigid-body mode is checked to stay put.

The trapezoidal rule lengthens a period by (ωΔt)²/12 + O(Δt⁴): each mode is integrated with :data:`STEPS`
and with twice as many steps a predicted period, and Richardson's extrapolation (4ω_{Δt/2} − ω_{Δt})/3
removes the Δt² term (what is left, about (ωΔt)⁴/80 ≈ 2·10⁻⁷, is stated in the answer's note).
"""

from __future__ import annotations

import math

from vibcalc.verify.growth import ModeCheck, stays_put, unsimulated
from vibcalc.working.answer_notes import Note, NoteKind

STEPS = 100  # time steps a predicted period (and twice as many: Richardson)


def _integrate(model, u0, dt: float, steps: int, k: int, deadline, drifts: bool = False) -> tuple[list[float], float]:
    """The trapezoidal rule from (u0, 0): the upward zero crossings of dof ``k`` (linear interpolation
    between steps) and the largest |u − u0| over the run, relative to max |u0|."""
    import numpy as np
    from scipy.sparse.linalg import splu

    K, M = model.stiffness.tocsc(), model.mass.tocsc()
    c = 4.0 / (dt * dt)
    lu = splu((K + c * M).tocsc())
    u = np.array(u0, dtype=float)
    v = np.zeros_like(u)
    a = splu(M).solve(-(K @ u))
    crossings: list[float] = []
    scale = float(np.max(np.abs(u0))) or 1.0
    drift = 0.0
    for step in range(steps):
        if step % 500 == 0:
            deadline.check()
        new = lu.solve(M @ (c * u + (4.0 / dt) * v + a))
        a_new = c * (new - u) - (4.0 / dt) * v - a
        v = v + 0.5 * dt * (a + a_new)
        if u[k] < 0.0 <= new[k]:
            crossings.append((step + u[k] / (u[k] - new[k])) * dt)
        u, a = new, a_new
        if drifts:
            drift = max(drift, float(np.max(np.abs(u - u0))) / scale)
    return crossings, drift


def member_checks(result, amplitude: float, periods: float, tolerance: float, deadline) -> tuple[list, tuple]:
    """Each listed mode of the analysed member against the direct integration of its model, and the note
    on how it was simulated."""
    import numpy as np

    from vibcalc.analysis.continuum import element_name, member_mesh
    from vibcalc.analysis.continuum.discrete import discretised
    from vibcalc.analysis.continuum.transient import BEAM_ELEMENTS, WAVE_ELEMENTS

    member = result.member
    elements = member_mesh(result, BEAM_ELEMENTS, WAVE_ELEMENTS)
    model = discretised(result, [], elements)
    shown = model.displacements()
    weight = np.ones(len(shown))
    if member.shear:  # a Timoshenko mode may move ψ alone (the cut-off mode, w = 0): watch ψ·L too
        shown = np.arange(model.model.stiffness.shape[0])
        length = dict(result.values)["L"]
        weight = np.where(np.isin(shown, model.displacements()), 1.0, length)
    checks: list[ModeCheck] = []
    for mode in result.modes:
        phi = model.vectors[:, mode.index - 1]
        u0 = amplitude * phi / float(np.max(np.abs(phi[shown] * weight)))
        k = int(shown[int(np.argmax(np.abs(u0[shown] * weight)))])
        if mode.kind == "rigid-body":
            dt = 2 * math.pi / max((md.omega for md in result.modes if md.omega), default=1.0) / 20
            _, drift = _integrate(model.model, u0, dt, 200, k, deadline, drifts=True)
            checks.append(stays_put(mode, drift, tolerance, "released at rest along the mode, it should stay put"))
            continue
        omega = float(mode.omega)
        start = u0 if u0[k] < 0 else -u0
        timed = []
        for steps in (STEPS, 2 * STEPS):  # Richardson: the trapezoidal rule's Δt² error removed
            crossings, _ = _integrate(
                model.model, start, 2 * math.pi / omega / steps, int(periods * steps) + 1, k, deadline
            )
            if len(crossings) < 3:
                break
            timed.append(2 * math.pi * (len(crossings) - 1) / (crossings[-1] - crossings[0]))
        if len(timed) < 2:
            checks.append(
                unsimulated(
                    mode, "omega_n", omega, passed=False, detail="the simulated motion does not oscillate about rest"
                )
            )
            continue
        simulated = (4 * timed[1] - timed[0]) / 3
        error = abs(simulated - omega) / omega
        checks.append(
            ModeCheck(
                mode.index, mode.kind, "omega_n", omega, float(simulated), float(error), passed=bool(error <= tolerance)
            )
        )
    element = element_name(member.kind, bool(member.shear))
    coupled = result.coupling.coordinates if result.coupling is not None else ()
    beside = f" coupled to the lumped coordinates {', '.join(coupled)}" if coupled else ""
    note = Note(
        NoteKind.SIMULATION,
        f"simulated: the {elements}-element ({element}) model of the {member.kind} '{member.name}'{beside} released "
        f"from rest along each mode's shape, integrated directly by the trapezoidal rule with {STEPS} and {2 * STEPS} "
        "steps a predicted period, its frequency timed between zero crossings and extrapolated (Richardson: "
        f"what is left of the step's error is about {(2 * math.pi / STEPS) ** 4 / 80 / 4:.1g}); undamped and "
        "unforced (the free vibration the frequencies are of)" + _other_model(result, model.omegas, elements),
    )
    return checks, (note,)


def _other_model(result, omegas, elements: int) -> str:
    """Where the predictions are not the simulated model's own (the frequency equation's roots, or a finer
    mesh's ω: a string's, rod's or shaft's 4096 elements against 512 simulated), what gave them and how far the
    simulated model's own ω lie from them, measured: that much of each rel. error is the model's, not the
    integration's."""
    table = result.convergence
    if result.equation is None and (table is None or table.elements[-1] == elements):
        return ""
    apart = max(
        (abs(float(omegas[md.index - 1]) - md.omega) / md.omega for md in result.modes if md.omega), default=0.0
    )
    source = (
        "the roots of the frequency equation"
        if result.equation is not None
        else f"the {table.elements[-1]}-element model's, the finest of freq's convergence table"
    )
    return (
        f"; the predicted frequencies are {source}: the simulated model's own lie up to {apart:.2g} (relative) from "
        "them, and that much of each rel. error is the model's, not the integration's"
    )
