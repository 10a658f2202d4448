"""The shape the nonlinear answers share (``backbone``, ``cycle``, ``response --nonlinear``): the linear
findings about the equilibrium (its statics and modes), one nonlinear result beside them, and the working
when asked. The JSON object is the findings' keys, the result's object under its own key, then the steps;
the document the equilibria, the modes table, the working, then the result's blocks."""

from __future__ import annotations

from typing import Any, ClassVar

from vibcalc.answers import blocks as b
from vibcalc.answers.parts import Findings, ProblemSummary, gather, step_section
from vibcalc.answers.running import analysis_of
from vibcalc.runtime.deadline import Deadline


class BesideTheLinear:
    """A mixin for an :class:`~vibcalc.answers.answer.Answer` dataclass with the fields ``findings`` and
    ``steps``: its :meth:`sections` and :meth:`blocks` from the result's (:meth:`result_object`, under
    ``SECTION``, and :meth:`result_blocks`)."""

    SECTION: ClassVar[str] = ""
    problem: ProblemSummary
    findings: Findings
    steps: tuple | None

    @property
    def modes(self) -> tuple[Any, ...]:
        """The linear modes about the equilibrium (analysis.Mode)."""
        return self.findings.modes

    def result_object(self, unit: str) -> dict:
        """The result's JSON object (under ``SECTION``)."""
        raise NotImplementedError

    def result_blocks(self, unit: str) -> list:
        """The result's document blocks (after the working)."""
        raise NotImplementedError

    def sections(self, unit: str) -> dict:
        """The findings' keys, the result's object, the steps."""
        return {
            **self.findings.sections(self.problem.values, unit),
            self.SECTION: self.result_object(unit),
            **step_section(self.steps),
        }

    def blocks(self, unit: str) -> list:
        """The equilibria, the modes table, the working (when asked), the result's blocks."""
        out: list = [
            *b.equilibria(self.findings.statics, self.problem.values),
            b.modes_table(self.findings.modes, unit),
        ]
        if self.steps is not None:
            out += b.step_blocks(self.steps)
        return out + self.result_blocks(unit)


def linear_part(problem: Any, about: dict | None, run: Deadline) -> tuple[ProblemSummary, Any, dict]:
    """The problem's summary, its analysis about the equilibrium ``about`` (within ``run``) and the linear
    findings gathered from it (for :func:`~vibcalc.answers.parts.findings`)."""
    summary = ProblemSummary.of(problem)
    analysis = analysis_of(problem, about, run)
    found: dict = {}
    gather(analysis, found)
    return summary, analysis, found
