"""The integration behind ``vibcalc simulate``, with a bound on each number it gives.

y' = f(t, y) is integrated by DOP853 (scipy's solve_ivp) at :data:`RTOL`, and again at tolerances
:data:`LOOSER` times looser, as the Floquet multipliers are bounded (:mod:`vibcalc.analysis.periodic`): the
looser run's error is the larger by about that factor, so the two runs' difference (:func:`error_bounds`)
bounds the first's error, and the tables print the digits that bound supports (:func:`vibcalc.numeric.digits.rounded`).
A tolerance alone does not: at rtol 1e-10 the pendulum released from 3.0 rad is wrong from the 7th digit by t = 9 s.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from vibcalc.errors import PhysicsError, codes
from vibcalc.runtime.deadline import Deadline, DeadlineExpired

RTOL = 1e-10
ATOL = 1e-12
LOOSER = 100.0  # the second integration, which bounds the first's error: its tolerances this many times looser
COARSE_SHARE = 0.35  # of the progress bar: the looser run takes about 100^(-1/8) of the first's steps
ROUND_OFF = 1e-13  # no bound below this times the coordinate's largest |value| so far


def out_of_time(deadline: Deadline, source: Any, expiry: DeadlineExpired) -> PhysicsError:
    """The refusal of a simulation past the run's time budget (E301), in the words of its ``expiry`` (the
    step it names, the CPU seconds used)."""
    return PhysicsError(
        str(expiry),
        hint=f"simulate a shorter time (--until), {deadline.more_time()}, or a smaller system",
        source=source,
        code=codes.OUT_OF_TIME,
    )


def integrate_twice(
    rhs: Callable, y0: Any, until: float, times: Any, deadline: Deadline, progress: Callable | None, source: Any
) -> tuple[Any, Any, int]:
    """:func:`integrate` at the usual tolerances and again at :data:`LOOSER` times looser: the first's
    solution, the second's y at ``times`` (whose difference :func:`error_bounds` turns into bounds) and the
    first's number of calls. The looser run goes first, on the first :data:`COARSE_SHARE` of ``progress``."""

    def share(start: float, part: float) -> Callable | None:
        return None if progress is None else (lambda done: progress(start + part * done))

    coarse, _ = integrate(rhs, y0, until, times, deadline, share(0.0, COARSE_SHARE), source, LOOSER)
    solution, calls = integrate(rhs, y0, until, times, deadline, share(COARSE_SHARE, 1 - COARSE_SHARE), source)
    return solution, coarse.y, calls


def error_bounds(fine: Any, coarse: Any) -> tuple[tuple[float, ...], ...]:
    """A bound on each number of ``fine`` (one row a time, one column a coordinate), the integration at the
    usual tolerances: the largest |fine − coarse| of its column up to that time, ``coarse`` integrated with
    tolerances :data:`LOOSER` times looser (its error the larger by about that factor, so the difference
    bounds the finer one's; the running maximum keeps a moment where the two runs cross, and a turning
    point where both errors pass through 0, from passing for accuracy), and never below :data:`ROUND_OFF`
    times the column's largest |value| so far.

    >>> error_bounds([[1.0, 0.0], [0.5, 0.0], [0.25, 0.0]], [[1.0, 0.0], [0.625, 0.0], [0.25, 0.0]])
    ((1e-13, 0.0), (0.125, 0.0), (0.125, 0.0))
    """
    import numpy as np

    fine, coarse = np.asarray(fine, dtype=float), np.asarray(coarse, dtype=float)
    spread = np.maximum.accumulate(np.abs(fine - coarse), axis=0)
    floor = ROUND_OFF * np.maximum.accumulate(np.abs(fine), axis=0)
    return tuple(tuple(float(e) for e in row) for row in np.maximum(spread, floor))


def integrate(
    rhs: Callable,
    y0: Any,
    until: float,
    times: Any,
    deadline: Deadline,
    progress: Callable | None,
    source: Any,
    looser: float = 1.0,
) -> tuple[Any, int]:
    """solve_ivp's solution of y' = rhs(t, y) from y0 over [0, until] at ``times`` (DOP853 at RTOL, ATOL
    scaled by |y0|, both ``looser`` times looser), every call under ``deadline`` and reported to
    ``progress``, and the number of calls; a run past the deadline or an integration that stops early is a
    located PhysicsError."""
    import numpy as np
    from scipy.integrate import solve_ivp

    calls = [0]
    last = [0.0]

    def bounded(time, y):
        deadline.check()
        calls[0] += 1
        if progress is not None and time > last[0]:
            last[0] = time
            progress(min(1.0, time / until))
        return rhs(time, y)

    try:
        with deadline.step(f"the simulation (solve_ivp from t = 0 to {until:g} s)"):
            solution = solve_ivp(
                bounded,
                (0.0, until),
                y0,
                method="DOP853",
                t_eval=times,
                rtol=RTOL * looser,
                atol=ATOL * looser * max(1.0, float(np.max(np.abs(y0)))),
            )
    except DeadlineExpired as exc:
        raise out_of_time(deadline, source, exc) from None
    if solution.status != 0 or solution.y.shape[1] != len(times) or not np.all(np.isfinite(solution.y)):
        raise PhysicsError(
            f"the integration stopped at t = {solution.t[-1] if solution.t.size else 0.0:.6g} s: {solution.message}",
            hint="the motion may leave every bound (an unstable system), or the equations be too stiff",
            source=source,
        )
    if progress is not None:
        progress(1.0)
    return solution, calls[0]
