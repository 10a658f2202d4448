"""``vibcalc freq --expect``: the frequencies, with the student's answers (and T, V) checked against them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc import model as m
from vibcalc.answers.answer import Answer
from vibcalc.answers.freq import Frequencies, analysed
from vibcalc.answers.running import one_run
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline

if TYPE_CHECKING:
    from vibcalc.expect import Expectation


@dataclass(frozen=True)
class CheckedAnswers(Answer):
    """A :class:`~vibcalc.answers.freq.Frequencies` answer and the student's answers checked
    against it (:class:`vibcalc.expect.Expectation`); :attr:`passed` is whether all are right."""

    COMMAND = "freq"

    frequencies: Frequencies
    expectation: Expectation

    @property
    def passed(self) -> bool:
        return self.expectation.passed

    @property
    def modes(self) -> tuple[Any, ...]:
        """vibcalc's modes (analysis.Mode)."""
        return self.frequencies.modes

    def sections(self, unit: str) -> dict:
        from vibcalc.render import json as js

        expectation = self.expectation
        checked = {
            "passed": expectation.passed,
            "summary": expectation.summary,
            "first_difference": expectation.first_difference or None,
            "unanswered_modes": list(expectation.unanswered),
            "energies": [
                {
                    "quantity": c.quantity,
                    "answer": c.answer.text,
                    "vibcalc": js.expression(c.vibcalc),
                    "verdict": c.verdict,
                    "how": c.how,
                }
                for c in expectation.energies
            ],
            "frequencies": [
                {
                    "answer": c.answer.text,
                    "mode": c.mode,
                    "closed_form": None if c.closed_form is None else js.expression(c.closed_form),
                    "omega_rad_s": js.finite(c.omega),
                    "value_rad_s": js.finite(c.value),
                    "verdict": c.verdict,
                    "how": c.how,
                }
                for c in expectation.frequencies
            ],
        }
        return {**self.frequencies.sections(unit), "expectation": checked}

    def blocks(self, unit: str) -> list:
        return [*self.frequencies.blocks(unit), *self._checked()]

    def _checked(self) -> list:
        """Each answer, what it was compared with, how it was decided, and the verdict."""
        from vibcalc.document import Column, Note, Table, Verdict

        expectation = self.expectation
        out: list = []
        if expectation.energies:
            out.append(
                Table(
                    "expected-energies",
                    "your energies",
                    (
                        Column("quantity", "quantity"),
                        Column("answer", "your answer", kind="code"),
                        Column("vibcalc", "vibcalc's", kind="expr"),
                        Column("verdict", "verdict"),
                        Column("how", "how it was decided"),
                    ),
                    tuple((c.quantity, c.answer.text, c.vibcalc, c.verdict, c.how) for c in expectation.energies),
                )
            )
        if expectation.frequencies:
            out.append(
                Table(
                    "expected-frequencies",
                    "your natural frequencies",
                    (
                        Column("answer", "your answer", kind="code"),
                        Column("mode", "mode"),
                        Column("closed_form", "vibcalc's closed form", kind="expr", sparse=True),
                        Column("omega_rad_s", "vibcalc's ω", "rad/s", kind="number", sparse=True),
                        Column("value_rad_s", "your ω", "rad/s", kind="number", sparse=True),
                        Column("verdict", "verdict"),
                        Column("how", "how it was decided"),
                    ),
                    tuple(
                        (
                            c.answer.text,
                            "-" if c.mode is None else str(c.mode),
                            c.closed_form,
                            c.omega,
                            c.value,
                            c.verdict,
                            c.how,
                        )
                        for c in expectation.frequencies
                    ),
                )
            )
        if expectation.unanswered:
            out.append(Note("no answer was given for mode " + ", ".join(str(i) for i in expectation.unanswered)))
        out.append(Verdict(expectation.passed, expectation.summary))
        return out

    def quiet(self, unit: str) -> list[str]:
        return self.frequencies.quiet(unit)


@one_run
def expected(
    problem: m.Problem,
    expect=(),
    expect_t: str | None = None,
    expect_v: str | None = None,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> CheckedAnswers:
    """``freq`` with the student's answers checked: ``.expectation``, and ``.passed`` for the exit code."""
    from vibcalc.expect import check_answers, read_answers

    deadline = deadline if deadline is not None else Deadline(timeout)
    answers = read_answers(problem, expect, expect_t, expect_v)
    frequencies, analysis = analysed(problem, about, deadline=deadline)
    expectation = check_answers(analysis, answers, deadline)
    return CheckedAnswers(frequencies.problem, frequencies.reduced, frequencies.notes, frequencies, expectation)
