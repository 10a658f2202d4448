"""A step under the run's deadline, its expiry as the error people read (E301): without sympy, so that the
numeric route (:mod:`vibcalc.numeric.freq`) runs under the same bound as every answer."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from vibcalc.errors import PhysicsError, codes
from vibcalc.runtime.deadline import Deadline, DeadlineExpired

if TYPE_CHECKING:
    from vibcalc import model as m


def in_time(
    deadline: Deadline, fn: Callable[..., Any], *args: Any, problem: m.Problem | None = None, **kwargs: Any
) -> Any:
    """``fn(*args, **kwargs)`` under ``deadline`` (:meth:`~vibcalc.runtime.deadline.Deadline.run`); its
    expiry as the error E301 (the step it names, the CPU seconds used), whose hint fits ``problem``
    (numbers or symbols) when it is known.

    >>> in_time(Deadline(5.0), sum, [1, 2])
    3
    """
    try:
        return deadline.run(fn, *args, **kwargs)
    except DeadlineExpired as exc:
        numeric = problem is None or problem.fully_numeric
        raise PhysicsError(
            str(exc) or deadline.expiry_text(),
            hint=f"{deadline.more_time()}, or analyse fewer degrees of freedom"
            if numeric
            else "give the parameters values (in the file or with --set) so numbers can be used, or "
            + deadline.more_time(),
            code=codes.OUT_OF_TIME,
        ) from None
