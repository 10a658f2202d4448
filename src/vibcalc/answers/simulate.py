"""``vibcalc simulate``: the full nonlinear equations integrated from a start, with the file's forces."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.freq import analysed
from vibcalc.answers.motion import motion_tables, simulation_object
from vibcalc.answers.parts import Findings
from vibcalc.answers.running import one_run, refuse_no_freedom, refuse_several_members
from vibcalc.document import Note
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.working.answer_notes import Note as AnswerNote
from vibcalc.working.answer_notes import NoteKind

if TYPE_CHECKING:
    from vibcalc.time_response import TimeResponse

FORCES_ACT = "the time-dependent forces act in the simulation; the modes shown are the free vibration's"


@dataclass(frozen=True)
class SimulatedMotion(Answer):
    """The linearized findings (what to expect) and the integrated motion
    (:class:`vibcalc.time_response.TimeResponse`). The note that the excitation is left out of the
    free vibration says instead that the forces act in the simulation."""

    COMMAND = "simulate"

    findings: Findings
    time_response: TimeResponse

    @property
    def modes(self) -> tuple[Any, ...]:
        """The linearized modes (analysis.Mode)."""
        return self.findings.modes

    def sections(self, unit: str) -> dict:
        return {
            **self.findings.sections(self.problem.values, unit),
            "simulation": simulation_object(self.time_response),
        }

    def blocks(self, unit: str) -> list:
        out: list = b.equilibria(self.findings.statics, self.problem.values)
        if self.modes:  # the linearized modes: what to expect, and what a default start displaces along
            out += [b.modes_table(self.modes, unit), *b.mode_notes(self.modes)]
        return out + simulation_blocks(self.time_response)

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)


@one_run
def simulation(
    problem: m.Problem,
    until: float | None = None,
    every: float | None = None,
    initial: tuple[str, ...] | list[str] = (),
    amplitude: float = 0.01,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    progress: Callable[[float], None] | None = None,
) -> SimulatedMotion:
    """Integrate the full equations from the start; ``.time_response`` holds the table.

    ``until`` None: :func:`vibcalc.time_response.default_until`. ``progress``, when given, is called
    with the fraction of ``until`` done (the CLI draws a bar from it; the core prints nothing)."""
    from vibcalc.constrained_response import constrained_time_response
    from vibcalc.time_response import check_options, time_response

    check_options(problem, until, every, amplitude)
    refuse_no_freedom(problem, "simulate")
    deadline = deadline if deadline is not None else Deadline(timeout)
    if problem.members:  # a continuous member: its finite-element model's motion
        refuse_several_members(problem, "simulate")
        from vibcalc.answers.member_motion import member_simulation

        return member_simulation(problem, until, every, initial, amplitude, deadline, progress)  # type: ignore[return-value]
    frequencies, analysis = analysed(problem, deadline=deadline)
    integrate = constrained_time_response if problem.velocity_constraints else time_response
    motion = integrate(analysis, frequencies.modes, deadline, until, every, initial, amplitude, progress)
    # the analysis's note says the forcing is left out of the free vibration; here it acts
    notes = tuple(
        AnswerNote(NoteKind.FORCES_ACT, FORCES_ACT) if note.kind is NoteKind.EXCITATION else note
        for note in frequencies.notes
    )
    return SimulatedMotion(frequencies.problem, frequencies.reduced, notes, frequencies.findings, motion)


def simulation_blocks(r) -> list:
    """simulate: where it starts, the table of t and every coordinate, and the energy's drift."""
    from vibcalc.bounded_integration import LOOSER

    blocks = motion_tables(r)
    if r.conservative and r.energy_drift is not None:
        relative = (
            f", {r.energy_relative_drift:.3g} of the motion's energy" if r.energy_relative_drift is not None else ""
        )
        blocks.append(
            Note(
                f"energy drift: {r.energy_drift:.3g} at most over the run{relative} "
                "(h = Σ q̇ ∂L/∂q̇ − L, T + V when T is quadratic in the velocities; the exact motion keeps it)"
            )
        )
    else:
        why = "a time-dependent force acts" if r.forced else "a damper, a force or an explicit time acts"
        blocks.append(Note(f"energy drift not reported: the energy is not conserved ({why})"))
    if r.constraint_drift is not None:
        blocks.append(
            Note(
                f"constraint drift: |A(q) q̇| ≤ {r.constraint_drift:.3g} over the run (the velocity constraints; "
                "Maggi's equations in the independent speeds, the dependent ones solved from the constraints "
                "at every step)"
            )
        )
    blocks.append(
        Note(
            f"integrated with {r.method} (scipy's solve_ivp), rtol {r.rtol:g}, atol {r.atol:g}, "
            f"{r.steps} evaluations of the equations"
            + (
                "; each number's bound: its largest difference so far from a second run at tolerances "
                f"{LOOSER:g} times looser, and the table prints the digits it supports"
                if r.position_errors is not None
                else ""
            ),
            "note",
        )
    )
    return blocks
