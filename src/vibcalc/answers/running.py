"""One run of a question: one :class:`~vibcalc.runtime.deadline.Deadline` (``timeout`` seconds overall, or
the ``deadline`` given) passed down to every stage, and its expiry outside a guarded step said as
an error for people; the lazy analysis the questions read."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from vibcalc import model as m
from vibcalc.errors import PhysicsError, codes
from vibcalc.runtime.deadline import Deadline, DeadlineExpired

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

F = TypeVar("F", bound=Callable[..., Any])


def one_run(fn: F) -> F:
    """The run's deadline expired outside a guarded step: say so, as an error for people."""

    @functools.wraps(fn)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except DeadlineExpired as exc:
            problem = next((a for a in args if isinstance(a, m.Problem)), None)
            numeric = problem is not None and problem.fully_numeric
            raise PhysicsError(
                str(exc) or "the analysis ran out of time",
                hint="give a larger --timeout, or analyse fewer degrees of freedom"
                if numeric
                else "give the parameters values (in the file or with --set) so numbers can be used",
                code=codes.OUT_OF_TIME,
            ) from None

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


def analysis_of(problem: m.Problem, about: dict | None, deadline: Deadline, modes: int | None = None) -> Analysis:
    """The lazy analysis of a problem (each stage computed when first asked for)."""
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    refuse_member(problem)
    analysis = Analysis(Mechanics(problem, deadline), about)
    analysis.mode_count = check_mode_count(modes)
    return analysis


def refuse_member(problem: m.Problem) -> None:
    """A question that needs the lumped mechanics (shapes, response, simulation, sweeps, --expect) refuses a
    continuous member with its line: only freq, derive and check answer one yet."""
    if not problem.members:
        return
    member = problem.members[0]
    raise PhysicsError(
        f"only 'vibcalc freq', 'derive' and 'check' analyse a continuous member ({member.kind} '{member.name}') yet",
        member.span,
        hint="its mode shapes, forced response, simulation, sweeps and --expect checks are not built yet",
        source=problem.source,
        code=codes.PHYSICS,
    )
