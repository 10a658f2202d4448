"""One run of a question: one :class:`~vibcalc.runtime.deadline.Deadline` (``timeout`` seconds overall, or
the ``deadline`` given) passed down to every stage, and its expiry outside a guarded step said as
an error for people; the lazy analysis the questions read."""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from vibcalc import model as m
from vibcalc.errors import PhysicsError, codes
from vibcalc.runtime.deadline import Deadline
from vibcalc.runtime.expiry import in_time
from vibcalc.runtime.randomness import seeded

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

F = TypeVar("F", bound=Callable[..., Any])

# a question's words for an expiry in it that no stage names (the stages name themselves), where its name
# is not already them ("the derivation", "the simulation", "the parameter sweep"...)
QUESTION_WORDS = {
    "analysed": "the analysis",
    "numbers_analysed": "the analysis",  # freq -q's: the same words as the whole answer's
    "expected": "the comparison with the expected values",
}


def one_run(fn: F) -> F:
    """A question's whole run under its one deadline (``deadline``, else ``timeout`` seconds from now, both
    parameters of ``fn``): every stage, guarded step or not, stops when it passes, and the expiry is said
    as an error for people (E301). Inside a run already under that deadline (the CLI's, which also
    times the parse and the rendering), only the deadline is filled in. sympy's random numbers start from
    one seed in each run (:func:`~vibcalc.runtime.randomness.seeded`)."""
    signature = inspect.signature(fn)
    assert "deadline" in signature.parameters and "timeout" in signature.parameters, fn

    @functools.wraps(fn)
    def run(*args: Any, **kwargs: Any) -> Any:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        deadline = run_deadline(bound.arguments["timeout"], bound.arguments["deadline"])
        bound.arguments["deadline"] = deadline
        problem = next((a for a in bound.arguments.values() if isinstance(a, m.Problem)), None)
        words = QUESTION_WORDS.get(fn.__name__, f"the {fn.__name__.replace('_', ' ')}")
        with deadline.step(words), seeded():  # sympy's random draws the same in every run (runtime/randomness)
            return in_time(deadline, fn, *bound.args, problem=problem, **bound.kwargs)

    return run  # type: ignore[return-value]


def run_deadline(timeout: float, deadline: Deadline | None) -> Deadline:
    """The run's deadline: the one given, else ``timeout`` seconds from now."""
    return deadline if deadline is not None else Deadline(timeout)


def check_mode_count(modes: Any) -> int | None:
    """``--modes N``: N, a whole number ≥ 1 (None: every mode).

    >>> check_mode_count(3)
    3
    """
    if modes is None:
        return None
    if isinstance(modes, bool) or not isinstance(modes, int) or modes < 1:
        from vibcalc.errors import UsageError

        raise UsageError(
            f"--modes takes a whole number of modes, 1 or more (got {modes!r})",
            hint="--modes 5 lists the 5 lowest modes",
            code=codes.BAD_VALUE,
        )
    return modes


def analysis_of(
    problem: m.Problem,
    about: dict | None,
    deadline: Deadline,
    modes: int | None = None,
    numbers_only: bool = False,
) -> Analysis:
    """The lazy analysis of a problem (each stage computed when first asked for); ``numbers_only``: freq -q's
    modes' numbers alone."""
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    refuse_member(problem)
    return Analysis(Mechanics(problem, deadline), about, mode_count=check_mode_count(modes), numbers_only=numbers_only)


def refuse_member(problem: m.Problem) -> None:
    """A question that needs the lumped mechanics (the nonlinear ones) refuses a continuous member with its
    line: only freq, modes, response, simulate, verify, derive, check and sweep answer one yet."""
    if not problem.members:
        return
    member = problem.members[0]
    raise PhysicsError(
        f"only 'vibcalc freq', 'modes', 'response' (linear), 'simulate', 'verify', 'derive' and 'check' analyse a "
        "continuous member "
        f"({member.kind} '{member.name}') yet",
        member.span,
        hint="its nonlinear response (--nonlinear), backbone and limit cycles are not built yet",
        source=problem.source,
        code=codes.PHYSICS,
    )


def refuse_several_members(problem: m.Problem, command: str) -> None:
    """A question not built for several members refuses the second one at its line (its answer would leave
    the other members out: a wrong number)."""
    if len(problem.members) < 2:
        return
    second = problem.members[1]
    raise PhysicsError(
        f"'vibcalc {command}' analyses one continuous member a file yet; the {second.kind} '{second.name}' is a "
        "second one",
        second.span,
        hint="'vibcalc freq' and 'vibcalc derive' take several members coupled by lumped elements; for this "
        "question analyse one member a file",
        source=problem.source,
        code=codes.PHYSICS,
    )


def refuse_velocity_constraints(problem: m.Problem, command: str) -> None:
    """A question that does not handle velocity (nonholonomic) constraints yet refuses them, at their line:
    its answer would leave the constraint forces out (a wrong number)."""
    if problem.velocity_constraints:
        first = problem.velocity_constraints[0]
        raise PhysicsError(
            f"'{command}' does not handle velocity constraints (rolling, knife edges, constraints on velocities) "
            "yet: its answer would leave their forces out",
            first.span,
            hint="'vibcalc freq' and 'vibcalc sweep' linearize about the steady motion with the dependent speeds "
            "eliminated, 'vibcalc simulate' and 'vibcalc verify' integrate it; 'vibcalc check' reads the file",
            source=problem.source,
        )


def refuse_no_freedom(problem: m.Problem, command: str) -> None:
    """A question about motion refuses a lumped system its constraints fix (0 degrees of freedom), at the last
    constraint: there is nothing to verify, force, sweep, simulate or follow (docs/format.md)."""
    if problem.members or not problem.coordinates or not problem.constraints:
        return
    if problem.motion_degrees_of_freedom > 0:
        return
    from vibcalc.mechanics.feasibility import lines_of

    raise PhysicsError(
        f"nothing to {command}: the constraints on {lines_of(problem.constraints)} leave no degree of freedom",
        problem.constraints[-1].span,
        hint="remove a constraint to let the system move; 'vibcalc check' and 'vibcalc derive' describe it",
        source=problem.source,
        code=codes.PHYSICS,
    )
