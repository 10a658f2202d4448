"""``vibcalc freq --expect``: the frequencies, with the student's answers (and T, V) checked against them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc import model as m
from vibcalc.answers.answer import Answer
from vibcalc.answers.freq import Frequencies, analysed
from vibcalc.answers.running import one_run, refuse_several_members
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline

if TYPE_CHECKING:
    from vibcalc.answers.member import MemberFrequencies
    from vibcalc.expect import Expectation


@dataclass(frozen=True)
class CheckedAnswers(Answer):
    """A :class:`~vibcalc.answers.freq.Frequencies` answer and the student's answers checked
    against it (:class:`vibcalc.expect.Expectation`); :attr:`passed` is whether all are right."""

    COMMAND = "freq"

    frequencies: Frequencies | MemberFrequencies  # a continuous member's, for a member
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
                    "already_matched_by_answer": c.matched_by,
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
    """``freq`` with the student's answers checked: ``.expectation``, and ``.passed`` for the exit code.

    A continuous member's answers are checked against its modes (:func:`member_expected`)."""
    from vibcalc.expect import check_answers, read_answers

    deadline = deadline if deadline is not None else Deadline(timeout)
    if problem.members:
        refuse_several_members(problem, "freq --expect")
        return member_expected(problem, expect, expect_t, expect_v, deadline)
    answers = read_answers(problem, expect, expect_t, expect_v)
    frequencies, analysis = analysed(problem, about, deadline=deadline)
    expectation = check_answers(analysis, answers, deadline)
    return CheckedAnswers(frequencies.problem, frequencies.reduced, frequencies.notes, frequencies, expectation)


MOST_MODES = 64  # a member's answers are looked for among at most this many lowest modes


def member_expected(problem: m.Problem, expect, expect_t, expect_v, deadline: Deadline) -> CheckedAnswers:
    """``freq --expect`` of a continuous member: each answer against its lowest modes, as many as the
    largest numerical answer needs (at least six, at most :data:`MOST_MODES`); a finite-element mode's ω
    carries twice the convergence table's error estimate, and a number within it of rounding either way
    is not decided."""
    from vibcalc.analysis.continuum import DEFAULT_MODES
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.answers.member import member_answer
    from vibcalc.errors import PhysicsError, UsageError, codes
    from vibcalc.expect import check_member_answers, read_answers

    member = problem.members[0]
    if expect_t is not None or expect_v is not None:
        raise PhysicsError(
            f"--expect-T and --expect-V are not built for a continuous member ({member.kind} '{member.name}') yet",
            member.span,
            hint="its T and V are integrals along the span; --expect checks its natural frequencies",
            source=problem.source,
            code=codes.PHYSICS,
        )
    answers = read_answers(problem, expect)
    numbers = [
        float(a.expr.xreplace(problem.values)) for a in answers if not (a.expr.free_symbols - set(problem.values))
    ]
    count = max(DEFAULT_MODES, len(answers))
    while True:
        result = analyse_problem(problem, count)
        highest = max(md.omega or 0.0 for md in result.modes)
        if not numbers or max(numbers) < 1.01 * highest:
            break
        if count >= MOST_MODES:
            raise UsageError(
                f"--expect: an answer of {max(numbers):.6g} rad/s is above the {count} lowest modes of the "
                f"{member.kind} '{member.name}' (the highest, ω = {highest:.6g} rad/s)",
                hint=f"vibcalc checks a member's answers among its {MOST_MODES} lowest modes",
                source=problem.source,
                code=codes.BAD_VALUE,
            )
        count = min(2 * count, MOST_MODES)
    errors = _member_errors(result)
    numbers = _member_numbers(problem, count)
    expectation = check_member_answers(result.modes, problem.values, answers, errors, deadline, numbers)
    frequencies = member_answer(problem, result)
    return CheckedAnswers(frequencies.problem, frequencies.reduced, frequencies.notes, frequencies, expectation)


def _member_errors(result) -> dict[int, float]:
    """Mode index → how far a finite-element ω may be from the true one (none for a root of the frequency
    equation)."""
    errors: dict[int, float] = {}
    if result.convergence is not None and result.equation is None:  # finite elements gave the flexible modes
        for i, estimate in enumerate(result.convergence.error_estimates):
            omega = result.modes[result.rigid + i].omega or 0.0
            # twice Richardson's estimate: it is an estimate, not a bound (the tip-mass cantilever's ω₃ is
            # 3.6e-7 from the frequency equation's root where the table says 3.3e-7)
            errors[result.rigid + i + 1] = max(2 * estimate, 1e-12 * omega)
    return errors


MEMBER_SAMPLES = 3  # random points a member's formula is checked at beyond the file's values (each is a solve)


def _member_numbers(problem: m.Problem, count: int):
    """The member's ω of its ``count`` lowest modes at other values of the parameters, by the route ``freq``
    takes there (a formula that equals ω at the file's values only is wrong elsewhere); None without
    parameters to vary."""
    import dataclasses

    import sympy as sp

    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.errors import VibcalcError
    from vibcalc.expect import NumbersAt

    symbols = frozenset(problem.values)
    if not symbols or not problem.fully_numeric:
        return None

    def at(point: dict) -> list[tuple[float, float]] | None:
        parameters = [
            dataclasses.replace(p, value=sp.Float(float(point[p.symbol]), 30)) if p.symbol in point else p
            for p in problem.parameters
        ]
        try:
            result = analyse_problem(dataclasses.replace(problem, parameters=parameters), count)
        except (VibcalcError, ValueError, ZeroDivisionError):
            return None  # no answer there (a value outside the route's range)
        errors = _member_errors(result)
        return [(md.omega, errors.get(md.index, 0.0)) for md in result.modes if md.omega]

    return NumbersAt(symbols, at, MEMBER_SAMPLES)
