"""``vibcalc simulate`` and ``vibcalc verify`` of a continuous member: :class:`MemberSimulatedMotion`, the
time response of its finite-element model at the stations of ``response``
(:mod:`~vibcalc.analysis.continuum.transient`), and the verification of its predicted frequencies against
a direct integration of that model (:mod:`~vibcalc.verify.member`)."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.member import (
    continuum_section,
    member_damping,
    member_modal,
    member_notes,
    method_notes,
    supported,
)
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced
from vibcalc.working.answer_notes import Note, NoteKind


@dataclass(frozen=True)
class MemberSimulatedMotion(Answer):
    """``simulate`` of a member: its modes (``findings``), its analysis (``member``), the
    :class:`~vibcalc.analysis.continuum.transient.MemberMotion` (``motion``; ``time_response`` its table)."""

    COMMAND = "simulate"

    findings: Findings
    member: Any
    motion: Any

    @property
    def time_response(self) -> Any:
        """The stations' displacements and velocities at the output times (a TimeResponse)."""
        return self.motion.response

    @property
    def modes(self) -> tuple[Any, ...]:
        """The natural modes (analysis.Mode), as ``freq`` lists them."""
        return self.findings.modes

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)

    def sections(self, unit: str) -> dict:
        from vibcalc.answers.motion import simulation_object

        motion = self.motion
        simulation = simulation_object(motion.response)
        simulation.update(rtol=None, atol=None, evaluations=None)
        simulation["member"] = {
            "stations": list(motion.stations),
            "method": EXPONENTIAL if motion.exponential else MODAL,
            "elements": motion.elements,
            "element": motion.element,
            "modes_superposed": motion.modes,
            "change_from_half_the_elements": motion.change,
            "damping": member_damping(motion.damping, motion.dampers),
            "forcing_rad_s": motion.forcing,
            "lumped": list(motion.lumped),
            "error_bounds": {
                "positions": [[b.finite(e) for e in row] for row in motion.bounds],
                "initial_positions": {
                    name: b.finite(e) for name, e in zip(motion.response.coordinates, motion.start_bounds, strict=True)
                },
            },
        }
        return {
            **self.findings.sections({}, unit),
            "continuum": continuum_section(self.member),
            "simulation": simulation,
        }

    def blocks(self, unit: str) -> list:
        from vibcalc.answers.motion import motion_tables
        from vibcalc.document import Note as Sentence

        r = self.motion.response
        modes = supported(b.modes_table(self.findings.modes, unit), self.member)  # the digits the mesh supports
        tables = [supported_motion(block, self.motion) for block in motion_tables(r)]
        out = [modes, *method_notes(self.member), *tables]
        out.append(Sentence(method_words(self.motion)))
        if r.conservative and r.energy_drift is not None:
            relative = f", {r.energy_relative_drift:.3g} of the motion's energy" if r.energy_relative_drift else ""
            out.append(
                Sentence(
                    f"energy drift: {r.energy_drift:.3g} at most over the run{relative} (½u̇ᵀMu̇ + ½uᵀKu: round-off)"
                )
            )
        return out


def supported_motion(block, motion):
    """The start's q(0) and the time response with each displacement rounded to the digits its error bound
    supports (:class:`~vibcalc.analysis.continuum.transient.MemberMotion`'s bounds, freq's rule: the output is
    the input's, never the BLAS thread count's); other blocks as they are."""
    from dataclasses import replace

    key = getattr(block, "key", None)
    if key == "time-response" and motion.bounds:
        rows = tuple(
            (t, *(b.rounded(v, e) for v, e in zip(row, errors, strict=True)))
            for (t, *row), errors in zip(block.rows, motion.bounds, strict=True)
        )
        return replace(block, rows=rows)
    if key == "start" and motion.start_bounds:
        rows = tuple(
            (name, b.rounded(q0, e), *rest)
            for (name, q0, *rest), e in zip(block.rows, motion.start_bounds, strict=True)
        )
        return replace(block, rows=rows)
    return block


FORCES_ACT = "the forces on the member act in the simulation; the modes shown are the free vibration's"
MODAL = "modal superposition over all modes of the finite-element model (closed form in t, no time step)"
EXPONENTIAL = "the exact exponential of the finite-element model's state (non-proportional damping: no time-step error)"


def method_words(motion) -> str:
    """Which model gave the numbers, in words."""
    beside = f" coupled to the lumped coordinates {', '.join(motion.lumped)}" if motion.lumped else ""
    words = f"simulated: the {motion.elements}-element ({motion.element}) model{beside}, a node at each station, force "
    if motion.exponential:
        words += (
            "and given point; its damping does not keep the modes apart, so its motion is the exact exponential of "
            f"the state of all {motion.modes} modal coordinates, e^(At) from output time to output time (no time "
            "step: exact for the model up to round-off)"
        )
    else:
        words += (
            f"and given point; its motion in closed form by modal superposition over all {motion.modes} modes (no "
            "modal truncation, no time step: exact for the model up to round-off)"
        )
    given = [f"{name} = {value:g}" for name, value in motion.damping]
    if motion.exponential:
        parts = [", ".join(given) + " on the member's elements (C = αM + βK of them alone)"] if given else []
        words += "; damping " + ", ".join(parts + [f"'{line}'" for line in motion.dampers])
    elif motion.damping:
        words += "; damping " + ", ".join(given)
        words += " (cₙ = 2ζωₙ + α + βωₙ² of each mode" + (": each mode of the coupled model)" if motion.lumped else ")")
    if motion.forcing is not None:
        words += f"; the forces at Ω = {motion.forcing:.6g} rad/s act"
    half = motion.elements // 2
    if motion.change < ROUND_OFF:
        return words + f"; against {half} elements the displacements do not change (to round-off)"
    words += (
        f"; against {half} elements the displacements change by at most {motion.change:.2g} of the largest "
        "(a change between the two meshes, not a bound on the error)"
    )
    if motion.point_start:
        words += (
            "; a start at a point has a kink there (a plucked string's corner, a beam's jump in shear) that the "
            "finest modes carry and the mesh gets least right: the error can exceed this change"
        )
    return words


ROUND_OFF = 1e-12  # a change between the meshes below this (of the largest displacement) is round-off


def member_simulation(
    problem: m.Problem,
    until: float | None,
    every: float | None,
    initial: tuple[str, ...] | list[str],
    amplitude: float,
    deadline: Any,
    progress: Callable[[float], None] | None = None,
) -> MemberSimulatedMotion:
    """``simulate`` of the problem's member (the caller's deadline runs it).

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.runtime.deadline import Deadline
    >>> p = load("beam b length 1 EI=1 rhoA=1 ends pinned pinned")
    >>> a = member_simulation(p, 0.2, 0.1, ("mode1=0.01",), 0.01, Deadline(60))
    >>> round(a.time_response.positions[1][1], 8)  # w(L/2) = 0.01 cos(π² · 0.1)
    0.00551228
    """
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.analysis.continuum.transient import member_motion

    result = analyse_problem(problem)  # beside lumped elements: the coupled model
    from vibcalc.time_response import TimeResponse, default_until, nice_step, output_times

    until = until if until is not None else default_until(result.modes)
    every = every if every is not None else nice_step(until)
    times = output_times(until, every)
    motion = member_motion(result, problem.values, times, initial, amplitude, problem.source, deadline, progress)
    motion = dataclasses.replace(
        motion, response=TimeResponse(**motion.response, until=float(until), every=float(every))
    )
    summary = ProblemSummary.of(problem)
    notes = member_notes(summary, result, forced=True)  # the forces and damping act here: no note leaves them out
    if motion.forcing is not None:
        words = FORCES_ACT.replace("on the member ", "") if motion.lumped else FORCES_ACT
        notes += (Note(NoteKind.FORCES_ACT, words),)
    return MemberSimulatedMotion(
        problem=summary,
        reduced=Reduced((), (), 0),
        notes=notes,
        findings=Findings(None, modal=member_modal(result)),
        member=result,
        motion=motion,
    )
