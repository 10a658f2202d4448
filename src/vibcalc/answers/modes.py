"""``vibcalc modes``: the frequencies with the mode shapes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.freq import SHAPE_STAGES, Frequencies, analysed
from vibcalc.answers.running import refuse_several_members
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis


@dataclass(frozen=True)
class ModeShapes(Frequencies):
    """:class:`~vibcalc.answers.freq.Frequencies` with the shapes drawn as tables (closed form,
    largest component 1, mass-normalised); the JSON holds the shapes in either."""

    COMMAND = "modes"
    STAGES = SHAPE_STAGES

    def more_blocks(self) -> list:
        return [*b.shape_tables(self.findings.modal), *b.deflections(self.findings.statics)]


def mode_shapes(
    problem: m.Problem,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
    export: bool = False,
    show_steps: bool = False,
) -> ModeShapes:
    """Like :func:`~vibcalc.answers.freq.frequencies`, with the mode shapes shown (and with ``show_steps``
    the working to them). A continuous member has its own answer,
    :class:`~vibcalc.answers.member_shapes.MemberModeShapes` (φ as a function of position)."""
    if problem.members:
        return member_shapes_answer(problem, timeout, deadline, modes, export, show_steps)  # type: ignore[return-value]
    return shapes_analysed(problem, about, timeout, deadline, modes, export, show_steps)[0]


def member_shapes_answer(
    problem: m.Problem,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
    export: bool = False,
    show_steps: bool = False,
):
    """``modes`` of a continuous member (:class:`~vibcalc.answers.member_shapes.MemberModeShapes`)."""
    from vibcalc.answers.member_shapes import member_mode_shapes

    refuse_several_members(problem, "modes")
    if export:
        from vibcalc.errors import UsageError, codes

        raise UsageError(
            "--export: a continuous member has no lumped M, K to export yet",
            source=problem.source,
            code=codes.BAD_VALUE,
        )
    return member_mode_shapes(problem, show_steps, timeout, deadline, modes)


def shapes_analysed(
    problem: m.Problem,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
    export: bool = False,
    show_steps: bool = False,
) -> tuple[ModeShapes, Analysis]:
    """:func:`mode_shapes`' answer and the analysis behind it (for a picture of the modes). Under velocity
    constraints the shapes hold every coordinate: the dependent ones' entries follow from the linearized
    constraints (null where a mode with s = 0 leaves them free: :mod:`vibcalc.analysis.modal.dependent`)."""
    answer, analysis = analysed(
        problem,
        about,
        show_steps,
        timeout=timeout,
        deadline=deadline,
        modes=modes,
        kind=ModeShapes,
        export=export,
    )
    assert isinstance(answer, ModeShapes)
    return answer, analysis
