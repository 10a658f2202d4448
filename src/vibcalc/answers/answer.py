"""What every answer has: the problem's summary, the reduction, the notes; its JSON object, its
document and its ``-q`` lines, from the parts each answer class adds."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

from vibcalc.answers.parts import ProblemSummary, Reduced, json_object, without_motion
from vibcalc.errors import codes
from vibcalc.records import frozen_record
from vibcalc.working.answer_notes import Note

if TYPE_CHECKING:
    from vibcalc.document import Document

UNITS = ("rad/s", "hz", "rpm")


@frozen_record
class Answer:
    """One question's answer, frozen: a subclass per question adds its results, its JSON
    :meth:`sections`, its document :meth:`blocks` and its :meth:`quiet` lines."""

    COMMAND: ClassVar[str] = ""

    problem: ProblemSummary
    reduced: Reduced
    notes: tuple[Note, ...]

    @property
    def command(self) -> str:
        """The command that asks this question (the JSON ``command``)."""
        return self.COMMAND

    @property
    def file(self) -> str:
        """The problem file's name."""
        return self.problem.file

    @property
    def title(self) -> str:
        """The problem's title."""
        return self.problem.title

    @property
    def warnings(self) -> tuple[Any, ...]:
        """The problem's warnings, then the reduction's new ones (errors.ProblemWarning)."""
        given = self.problem.warnings
        return given + tuple(w for w in self.reduced.warnings if w not in given)

    @property
    def passed(self) -> bool | None:
        """Whether a check passed (verify, --expect); None where the question checks nothing."""
        return None

    def sections(self, unit: str) -> dict:
        """The JSON keys this answer adds to the problem's, frequencies in ``unit`` (any order:
        :func:`~vibcalc.answers.parts.json_object` puts them in the schema's)."""
        return {}

    def head(self) -> dict:
        """The JSON object's first keys: schema, command, the problem, notes and warnings."""
        return self.problem.head(self.command, self.reduced.generalized, self.notes, self.warnings)

    def blocks(self, unit: str) -> list:
        """The document's blocks between the summary and the notes."""
        return []

    def quiet(self, unit: str) -> list[str]:
        """``-q``: only the numbers, one a line."""
        return []

    def to_dict(self, unit: str = "rad/s") -> dict:
        """The JSON object (schema ``vibcalc/3``, docs/json.md); ``unit`` is ``--unit``'s."""
        from vibcalc.render.json import with_symbols

        if unit not in UNITS:
            from vibcalc.errors import UsageError

            raise UsageError(f"unit: expected one of {', '.join(UNITS)}, got {unit!r}", code=codes.BAD_VALUE)
        # the head too is built inside: its parameters' expressions are keyed in the symbols table
        return with_symbols(lambda: json_object(self.head(), without_motion(self.reduced, self.sections(unit))))

    def document(self, unit: str = "rad/s") -> Document:
        """The blocks in reading order: the summary, this answer's blocks, the notes."""
        from vibcalc.answers.blocks import note_blocks, summary
        from vibcalc.document import Document

        blocks = (summary(self.problem, self.reduced), *self.blocks(unit), *note_blocks(self.notes))
        return Document(self.command, self.title, self.file, blocks)
