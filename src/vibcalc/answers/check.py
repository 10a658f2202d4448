"""``vibcalc check``: the problem validated and summarised (no physics beyond the DOF count)."""

from __future__ import annotations

from vibcalc import model as m
from vibcalc.answers.answer import Answer
from vibcalc.answers.blocks import plural
from vibcalc.answers.parts import ProblemSummary, Reduced
from vibcalc.answers.running import one_run, run_deadline
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline


@frozen_record
class ProblemCheck(Answer):
    """The problem as read: parameters, elements, constraints and the degrees of freedom."""

    COMMAND = "check"

    @property
    def dof(self) -> int | None:
        """The degrees of freedom (None: a continuous member, infinitely many)."""
        return self.problem.dof

    def blocks(self, unit: str) -> list:
        import sympy as sp

        from vibcalc.document import Column, Note, Table

        problem = self.problem
        out: list = [
            Table(
                "parameters",
                "parameters",
                (
                    Column("name", "name", kind="expr"),
                    Column("value", "value", kind="expr"),
                    Column("number", "number", kind="number", sparse=True),
                ),
                tuple((sp.Symbol(name), _parameter_value(value), _number(value)) for name, value in problem.parameters),
            ),
            Table(
                "elements",
                "elements",
                (Column("kind", "kind"), Column("statement", "statement", kind="code")),
                tuple(problem.elements),
            ),
        ]
        if problem.constraints:
            out.append(
                Table(
                    "constraints",
                    "constraints",
                    (Column("constraint", "constraint", kind="code"),),
                    tuple((c,) for c in problem.constraints),
                )
            )
        if problem.velocity_constraints:
            out.append(
                Table(
                    "velocity_constraints",
                    "velocity constraints",
                    (Column("statement", "statement", kind="code"),),
                    tuple((c,) for c in problem.velocity_constraints),
                )
            )
        if problem.dof is None:
            out.append(
                Note("a continuous member: infinitely many degrees of freedom ('vibcalc freq' lists the lowest modes)")
            )
            return out
        n, mm = len(problem.coordinates), len(problem.constraints)
        out.append(Note(f"n − m = {n} − {mm} = {plural(problem.dof, 'degree')} of freedom"))
        if problem.motion_dof is not None:  # velocity constraints: the configuration's DOF and the motion's
            rows = problem.dof - problem.motion_dof
            out.append(
                Note(
                    f"velocity constraints: s − r = {problem.dof} − {rows} = "
                    f"{plural(problem.motion_dof, 'motion degree')} of freedom (independent speeds); the "
                    f"configuration keeps {plural(problem.dof, 'degree')} of freedom"
                )
            )
        return out

    def quiet(self, unit: str) -> list[str]:
        return ["inf" if self.problem.dof is None else str(self.problem.dof)]


def _parameter_value(value):
    if value is None:
        return None
    if value.is_Rational and not value.is_Integer:
        return float(value)
    return value


def _number(value) -> float | None:
    """A parameter's value as a number (π/6: 0.5236; 3: 3), the same for every parameter that has one, so
    that the column is one a script can read; None without a value."""
    if value is None or not value.is_number:
        return None
    return float(value)


@one_run
def check(problem: m.Problem, timeout: float = DEFAULT_SECONDS, deadline: Deadline | None = None) -> ProblemCheck:
    """Validate a problem and summarise it (no physics beyond the DOF count).

    >>> from vibcalc.lang.build import load
    >>> check(load("coordinates: x, y\\nparameters: m\\nmass m at x\\nmass m at y\\nconstraint y = x")).dof
    1
    """
    from vibcalc.mechanics import reduce_constraints

    summary = ProblemSummary.of(problem)
    reduced = Reduced.of(reduce_constraints(problem, run_deadline(timeout, deadline)))
    return ProblemCheck(summary, reduced, summary.unit_notes)
