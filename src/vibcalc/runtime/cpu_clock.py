"""The run's CPU clock (:func:`cpu_seconds`), on which ``--timeout`` is counted
(:class:`~vibcalc.runtime.deadline.Deadline`).

CPU time, not wall time, so that a busy machine does not end a run sooner: the same problem passes its
budget or not at any load. It counts all the process's threads (``time.process_time``: a BLAS thread, a
watcher), its child processes that have ended and been waited for (``os.times``: a ``--jobs`` pool's
workers once the pool is closed, an attempt's forked child), and those still running: on Linux from
``/proc/PID/stat`` (a pool's workers, as :mod:`multiprocessing` lists them, and the children registered
with :func:`forked_child`); elsewhere a registered child counts by its wall time until it ends (at most a
single-threaded child's CPU) and a pool's worker only once it has ended. A ``--dask`` cluster's work is
not this process's and is not counted.

>>> cpu_seconds() > 0
True
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

_TICK = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") and "SC_CLK_TCK" in os.sysconf_names else 100
_PROC = os.path.exists("/proc/self/stat")  # Linux: a running process's CPU is in /proc/PID/stat
_forked: dict[int, float] = {}  # a registered child still running: pid -> its start on the wall clock


def cpus() -> int:
    """The CPUs this process may run on: its CPU clock runs at most this many times as fast as the wall's.

    >>> cpus() >= 1
    True
    """
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):
        return max(os.cpu_count() or 1, 1)


@contextmanager
def forked_child(pid: int) -> Iterator[None]:
    """While the block runs, the child process ``pid`` (forked for the run) counts in :func:`cpu_seconds`."""
    _forked[pid] = time.monotonic()
    try:
        yield
    finally:
        _forked.pop(pid, None)


def _live_children() -> dict[int, float | None]:
    """The child processes started for a run and still running: pid -> their wall-clock start (None: unknown)."""
    live: dict[int, float | None] = dict(_forked)
    process = sys.modules.get("multiprocessing.process")  # a --jobs pool's workers, when one was made
    for child in list(getattr(process, "_children", ())):
        popen = getattr(child, "_popen", None)
        if popen is not None and getattr(popen, "returncode", None) is None:
            live.setdefault(popen.pid, None)
    return live


def _child_cpu(pid: int, started: float | None) -> float:
    """A running child's CPU seconds (and its ended children's), from ``/proc`` on Linux; elsewhere its wall
    time since ``started``, or 0 until it ends (``os.times`` counts it then)."""
    if not _PROC:
        return time.monotonic() - started if started is not None else 0.0
    try:
        with open(f"/proc/{pid}/stat", "rb") as handle:
            fields = handle.read().rsplit(b")", 1)[1].split()
        return sum(int(f) for f in fields[11:15]) / _TICK  # utime, stime, cutime, cstime
    except (OSError, IndexError, ValueError):  # reaped already: os.times has it
        return 0.0


def cpu_seconds() -> float:
    """The CPU seconds this process has used: all its threads, its child processes that have ended, and
    those still running.

    >>> cpu_seconds() > 0
    True
    """
    live = sum(_child_cpu(pid, started) for pid, started in _live_children().items())  # before the ended:
    times = os.times()  # a child that ends in between is counted twice for a moment, never missed
    return time.process_time() + times.children_user + times.children_system + live
