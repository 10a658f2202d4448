"""``vibcalc freq``: the equilibrium, M, C, G, K there and the natural frequencies."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced, findings, gather, modal, step_section
from vibcalc.answers.running import analysis_of, one_run, run_deadline
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis
    from vibcalc.answers.member import MemberFrequencies
    from vibcalc.answers.structure import StructureFrequencies

ANALYSIS_STAGES = ("constraints", "equilibrium", "linearization", "modes")
SHAPE_STAGES = (*ANALYSIS_STAGES, "shapes")  # the working of ``modes --show-steps``


@frozen_record
class Frequencies(Answer):
    """The natural frequencies about the equilibrium, with the matrices and, when asked, the working.

    ``linear_system`` holds the numbers ``--export`` writes, when they were asked for."""

    COMMAND = "freq"
    STAGES: ClassVar[tuple[str, ...]] = ANALYSIS_STAGES  # the stages of its working (show_steps)

    findings: Findings
    steps: tuple | None = None  # the working up to the modes (show_steps), else None
    linear_system: Any = None  # analysis.response.LinearSystem, for --export

    @property
    def modes(self) -> tuple[Any, ...]:
        """The modes (analysis.Mode), lowest first."""
        return self.findings.modes

    def sections(self, unit: str) -> dict:
        return {**self.findings.sections(self.problem.values, unit), **step_section(self.steps)}

    def blocks(self, unit: str) -> list:
        working = b.step_blocks(self.steps) if self.steps is not None else []
        if fixed := b.no_motion(self.reduced):  # the constraints fix every coordinate: no equilibrium, no mode
            return [*working, *fixed, *self.more_blocks()]
        return [
            *working,
            *b.equilibria(self.findings.statics, self.problem.values),
            *b.modal_blocks(self.findings, unit),
            *self.more_blocks(),
        ]

    def more_blocks(self) -> list:
        """What follows the modes: the static stretch of each element."""
        return b.deflections(self.findings.statics)

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)


@frozen_record
class FrequencyNumbers(Frequencies):
    """The modes' numbers and bounds alone (``freq -q``): no equilibria, matrices or deflections, and where
    the modes are numbers no closed forms of ω or shapes (:attr:`~vibcalc.analysis.Analysis.numbers_only`);
    where they are not, the closed forms are the numbers. Its document is the modes table."""

    def blocks(self, unit: str) -> list:
        return b.modal_blocks(self.findings, unit)


@one_run
def numbers_analysed(
    problem: m.Problem,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> FrequencyNumbers:
    """:func:`frequency_numbers`' answer of a lumped system: the analysis asked for its modes only."""
    analysis = analysis_of(problem, about, run_deadline(timeout, deadline), modes, numbers_only=True)
    found = modal(analysis)
    return FrequencyNumbers(**_heading(problem, analysis), findings=Findings(modal=found))


def _heading(problem: m.Problem, analysis: Analysis) -> dict:
    """The fields every frequency answer opens with: the problem's summary, its reduction, the notes."""
    from vibcalc.working import notes

    summary = ProblemSummary.of(problem)
    constrained = analysis.constrained if problem.velocity_constraints else None
    return {
        "problem": summary,
        "reduced": Reduced.of(analysis.mech.reduction).split(constrained),
        "notes": (*summary.unit_notes, *notes(analysis)),
    }


def frequency_numbers(
    problem: m.Problem,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> Frequencies | MemberFrequencies | StructureFrequencies:
    """What ``freq -q`` prints and nothing more: the modes' numbers, the digits their bounds support, the notes
    and warnings; its :meth:`~Frequencies.quiet` lines are :func:`frequencies`' to the byte. A continuous
    member takes :func:`frequencies`' path.

    >>> from vibcalc.lang.build import load
    >>> problem = load("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x")
    >>> frequency_numbers(problem).quiet("rad/s")
    ['2.00000000000']
    """
    if problem.members:
        return frequencies(problem, about, timeout=timeout, deadline=deadline, modes=modes)
    return numbers_analysed(problem, about, timeout, deadline, modes)


@one_run
def analysed(
    problem: m.Problem,
    about: dict | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
    kind: type[Frequencies] = Frequencies,
    export: bool = False,
) -> tuple[Frequencies, Analysis]:
    """:func:`frequencies`' answer together with the analysis behind it, for the questions (verify,
    simulate, --expect, a picture of the modes) that go on with the same mechanics. ``kind``: the
    answer's class (:class:`~vibcalc.answers.modes.ModeShapes` for ``modes``); ``export``: with
    the numbers of the linear system (refused when there are none)."""
    from vibcalc.working import working

    analysis = analysis_of(problem, about, run_deadline(timeout, deadline), modes)
    found: dict = {}
    gather(analysis, found)
    system = None
    if export:
        from vibcalc.analysis.response import linear_system

        system = linear_system(analysis)
    answer = kind(
        **_heading(problem, analysis),
        findings=findings(found),
        steps=tuple(working(analysis.mech, analysis, kind.STAGES)) if show_steps else None,
        linear_system=system,
    )
    return answer, analysis


def frequencies(
    problem: m.Problem,
    about: dict | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
    export: bool = False,
) -> Frequencies | MemberFrequencies | StructureFrequencies:
    """Equilibrium, M/C/K there and the natural frequencies — no equations of motion.

    The working is built only with ``show_steps``. ``timeout`` is the run's time budget in seconds
    (or pass a ``deadline``). ``modes``: only the N lowest modes (:func:`vibcalc.analysis.modal.modes.lowest`
    says which; ``vibcalc freq --modes N``). ``export``: with the numbers ``--export`` writes.

    >>> from vibcalc.lang.build import load
    >>> frequencies(load("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x")).modes[0].omega
    2.0

    A continuous member (a beam, a string...) has its own answer, :class:`~vibcalc.answers.member.MemberFrequencies`;
    several members theirs, :class:`~vibcalc.answers.structure.StructureFrequencies`.
    """
    if problem.members:
        from vibcalc.answers.member import member_frequencies

        if export:
            from vibcalc.errors import UsageError, codes

            raise UsageError(
                "--export: a continuous member has no lumped M, K to export yet",
                source=problem.source,
                code=codes.BAD_VALUE,
            )
        if len(problem.members) > 1:
            from vibcalc.answers.structure import structure_frequencies

            return structure_frequencies(problem, show_steps, timeout, deadline, modes)
        return member_frequencies(problem, show_steps, timeout, deadline, modes)
    return analysed(problem, about, show_steps, timeout, deadline, modes, export=export)[0]
