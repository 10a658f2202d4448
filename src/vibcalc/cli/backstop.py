"""The backstop of a file's deadline in the console script (:func:`hard_stop`)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from vibcalc.cli.environment import Environment
from vibcalc.errors import Source, VibcalcError, codes
from vibcalc.runtime.deadline import Deadline

WATCH_SECONDS = 0.01  # the watcher's shortest wait between two looks at the deadline
HARD_STOP_GRACE = 0.75  # wall seconds past the deadline before a step stuck in compiled code ends the process


@contextmanager
def hard_stop(
    env: Environment, deadline: Deadline, source: Source, say: Callable[[VibcalcError], None], statuses: list
) -> Iterator[None]:
    """The backstop of the file's deadline in the console script: the alarm stops Python code (sympy
    included) at the deadline, but not one call of compiled code (a LAPACK SVD of a 3000-mass chain's
    K runs for seconds). If the block is still running ``HARD_STOP_GRACE`` seconds after the deadline passed
    (its CPU budget or its wall-time backstop), a watcher thread says E301 as the alarm would and ends the
    process (the files not yet run are not run). It looks at the deadline's CPU clock no oftener than the
    clock can pass its end (:meth:`~vibcalc.runtime.deadline.Deadline.wake_in`).

    Only for the process's own streams (``env.system``): a caller's process is never ended."""
    if not env.system:
        yield
        return
    import os
    import threading

    done = threading.Event()
    ending = threading.Lock()  # held by the one who ends the block: the run, or the watcher

    def watch() -> None:
        while not deadline.expired:
            if done.wait(max(deadline.wake_in(), WATCH_SECONDS)):
                return
        if done.wait(HARD_STOP_GRACE):
            return
        ending.acquire()  # the run cannot go on to write its answer now: the process ends here
        if done.is_set():
            ending.release()
            return
        from vibcalc.errors import PhysicsError
        from vibcalc.runtime import cleanup

        cleanup.remove_pending()
        error = PhysicsError(
            deadline.expiry_text(),
            hint=f"{deadline.more_time()}, or analyse fewer degrees of freedom",
            code=codes.OUT_OF_TIME,
        )
        say(error.with_source(source))
        os._exit(codes.combined([*statuses, error.exit_code]))

    threading.Thread(target=watch, name="vibcalc-deadline-watch", daemon=True).start()
    try:
        yield
    finally:
        with ending:
            done.set()
