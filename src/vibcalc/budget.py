"""A time budget for symbolic steps that may run long (``solve``, ``roots``).

A step that overruns raises :class:`BudgetExceeded`; the caller falls back to
numbers and records a note, so vibcalc never hangs on hard algebra. The
budget uses ``SIGALRM`` and so works in the main thread on POSIX; elsewhere
the step simply runs unbounded.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager


class BudgetExceeded(Exception):
    pass


@contextmanager
def time_budget(seconds: float):
    usable = (
        hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
        and seconds > 0
    )
    if not usable:
        yield
        return

    def expire(signum, frame):
        raise BudgetExceeded()

    previous = signal.signal(signal.SIGALRM, expire)
    old_delay, _ = signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if old_delay:
            signal.setitimer(signal.ITIMER_REAL, old_delay)


def attempt(seconds: float, fn, *args, **kwargs):
    """Run ``fn`` within the budget; return ``(result, True)`` or ``(None, False)``."""
    try:
        with time_budget(seconds):
            return fn(*args, **kwargs), True
    except BudgetExceeded:
        return None, False
    except RecursionError:
        return None, False
