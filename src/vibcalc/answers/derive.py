"""``vibcalc derive``: Lagrange's equations, and with ``--show-steps`` the whole working to the frequencies."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced, findings, gather, quiet_expression, step_section
from vibcalc.answers.running import analysis_of, one_run, run_deadline
from vibcalc.errors import VibcalcError
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.working.answer_notes import Note, NoteKind


@dataclass(frozen=True)
class Derivation(Answer):
    """The equations of motion in q(t); with the working (``steps``), what the small-oscillation
    analysis found as far as it got."""

    COMMAND = "derive"

    equations: tuple  # sympy Eq in q(t)
    findings: Findings = Findings()
    steps: tuple | None = None  # the working (show_steps), else None
    member: Any = None  # a member's or a structure's analysis: its finite-element ω shown to supported digits

    @property
    def modes(self) -> tuple:
        """The modes the working reached (analysis.Mode); none without it."""
        return self.findings.modes

    def sections(self, unit: str) -> dict:
        from vibcalc.render import json as js

        out = self.findings.sections(self.problem.values, unit)
        if self.equations:
            out["equations"] = [js.expression(eq) for eq in self.equations]
        return {**out, **step_section(self.steps)}

    def blocks(self, unit: str) -> list:
        from vibcalc.document import Equations

        if self.steps is None:
            return b.no_motion(self.reduced) or [Equations("Equations of motion", tuple(self.equations))]
        out: list = b.step_blocks(self.steps)
        if self.modes:
            table = b.modes_table(self.modes, unit)
            if self.member is not None:  # a finite-element ω to the digits its convergence table supports
                from vibcalc.answers.member import supported

                table = supported(table, self.member)
            out += [table, *b.mode_notes(self.modes)]
        return out

    def quiet(self, unit: str) -> list[str]:
        if self.modes:
            return self.findings.modal.quiet(unit)
        return [quiet_expression(eq) for eq in self.equations]


@one_run
def derivation(
    problem: m.Problem,
    about: dict | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> Derivation:
    """Lagrange's equations (with velocity constraints: with their multipliers, and the constraints); with
    ``show_steps`` the whole working to the frequencies.

    >>> from vibcalc.lang.build import load
    >>> derivation(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x")).equations
    (Eq(k*x(t) + m*Derivative(x(t), (t, 2)), 0),)
    """
    from vibcalc.analysis.numeric_steady import numeric_route
    from vibcalc.working import notes, working
    from vibcalc.working.answer_notes import NUMERIC_TEXT

    if len(problem.members) > 1:  # several members: each one's equation of motion, and their working
        return _structure_derivation(problem, show_steps)
    if problem.members:  # a continuous member: its equation of motion, and its own working
        return _member_derivation(problem, show_steps)
    summary = ProblemSummary.of(problem)
    analysis = analysis_of(problem, about, run_deadline(timeout, deadline))
    mech = analysis.mech
    said: list[Note] = list(summary.unit_notes)
    if numeric_route(mech):  # linearized in numbers: no symbolic equations to write
        equations: tuple = ()
        said.append(Note(NoteKind.STEADY, NUMERIC_TEXT))
    else:  # under velocity constraints: with their multipliers, and the constraints themselves
        equations = tuple(mech.velocity_rows.equations if problem.velocity_constraints else mech.equations_of_motion)
    reduced = Reduced.of(mech.reduction)
    found: dict = {}
    steps = None
    if show_steps:
        try:
            gather(analysis, found)
            said += notes(analysis)
        except VibcalcError as exc:
            said.append(Note(NoteKind.STOPPED, f"the small-oscillation analysis stopped: {exc.message}"))
        steps = tuple(working(mech, analysis))
    return Derivation(summary, reduced, tuple(dict.fromkeys(said)), equations, findings(found), steps)


def _member_derivation(problem: m.Problem, show_steps: bool) -> Derivation:
    """``derive`` of a continuous member: its equation of motion (a partial differential equation);
    with ``show_steps`` the working to the frequencies (the frequency equation, its roots, the elements)."""
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.answers.member import member_modal, member_notes
    from vibcalc.working.continuum import member_steps

    result = analyse_problem(problem, None, convergence=show_steps)
    steps = member_steps(result)
    motion = steps[0].formula  # one equation, or a Timoshenko beam's two (w and ψ)
    equations = tuple(motion) if isinstance(motion, list) else (motion,)
    summary = ProblemSummary.of(problem)
    reduced = Reduced((), (), 0)
    if not show_steps:
        return Derivation(summary, reduced, tuple(summary.unit_notes), equations)
    modal = member_modal(result)
    return Derivation(
        summary, reduced, member_notes(summary, result), equations, Findings(None, modal=modal), tuple(steps), result
    )


def _structure_derivation(problem: m.Problem, show_steps: bool) -> Derivation:
    """``derive`` of several members: each member's equation of motion in its own field (a(x, t), b(x, t));
    with ``show_steps`` the working to the frequencies (the members, the coupling, the finite elements)."""
    from vibcalc.working.structure import member_equation, structure_steps

    summary = ProblemSummary.of(problem)
    equations = tuple(member_equation(member) for member in problem.members)
    reduced = Reduced((), (), 0)
    if not show_steps:
        return Derivation(summary, reduced, tuple(summary.unit_notes), equations)
    from vibcalc.analysis.continuum.structure import analyse_structure
    from vibcalc.answers.member import member_modal

    result = analyse_structure(problem)
    modal = member_modal(result)
    steps = tuple(structure_steps(result))
    notes = tuple(summary.unit_notes)
    return Derivation(summary, reduced, notes, equations, Findings(None, modal=modal), steps, result)
