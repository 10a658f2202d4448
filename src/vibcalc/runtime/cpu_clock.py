"""The run's CPU clock (:func:`cpu_seconds`), on which ``--timeout`` is counted
(:class:`~vibcalc.runtime.deadline.Deadline`).

CPU time, not wall time, so that a busy machine does not end a run sooner: the same problem passes its
budget or not at any load. It counts all the process's threads (``time.process_time``: a BLAS thread, a
watcher) and the child processes that vibcalc starts for its runs, and no other: a child that another part
of the program started (a test runner's, a notebook's ``subprocess``), reaped while a run goes on, is not
the run's work, and counting it once ended a run with E301 that needed a few seconds.

* A step's forked child (:func:`forked_child`): while it runs, from ``/proc/PID/stat`` on Linux (elsewhere by
  its wall time, at most a single-threaded child's CPU); once it ends, its own account, which
  :func:`forked_child` reaps it with (``os.wait4``).
* A ``--jobs`` pool's workers (:func:`pool_of_run` around the pool): while they run, from ``/proc`` on Linux
  (:mod:`multiprocessing` lists them); the pool reaps them itself, so what the process's children account
  (``os.times``) gains while the block is open counts, less what :func:`forked_child` reaped meanwhile.
  Elsewhere a worker counts only once it has ended.

A ``--dask`` cluster's work is not this process's and is not counted.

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
_ended = [0.0]  # the CPU seconds of the run's children that have ended and been reaped (never decreases)
_reaped = [0.0]  # of which reaped by forked_child (the pool blocks subtract them: os.times has them too)
_pools: list[tuple[float, float]] = []  # open pool blocks: (the children's account, _reaped) at their start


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
    """While the block runs, the child process ``pid`` (forked for the run) counts in :func:`cpu_seconds`; at
    its end the block reaps the child (end it first) and keeps its CPU from the child's own account."""
    _forked[pid] = time.monotonic()
    try:
        yield
    finally:
        try:
            _, _, usage = os.wait4(pid, 0)
            spent = usage.ru_utime + usage.ru_stime
            _ended[0] += spent
            _reaped[0] += spent
        except ChildProcessError:  # reaped already (by whoever): its CPU cannot be told apart
            pass
        finally:
            _forked.pop(pid, None)


@contextmanager
def pool_of_run() -> Iterator[None]:
    """The child processes that :mod:`multiprocessing` runs and reaps inside the block (a ``--jobs`` pool's
    workers) are the run's: their CPU counts in :func:`cpu_seconds`, running and ended."""
    _pools.append((_children_account(), _reaped[0]))
    try:
        yield
    finally:
        _ended[0] += _pool_share(_pools.pop())


def _children_account() -> float:
    """The CPU seconds of every ended and reaped child of the process (``os.times``)."""
    times = os.times()
    return times.children_user + times.children_system


def _pool_share(start: tuple[float, float]) -> float:
    """What the children reaped since ``start`` used, less those :func:`forked_child` reaped (counted there)."""
    account, reaped = start
    return max(_children_account() - account - (_reaped[0] - reaped), 0.0)


def _live_children() -> dict[int, float | None]:
    """The run's child processes still running: pid -> their wall-clock start (None: unknown)."""
    live: dict[int, float | None] = dict(_forked)
    process = sys.modules.get("multiprocessing.process") if _pools else None  # a --jobs pool's workers
    for child in list(getattr(process, "_children", ())):
        popen = getattr(child, "_popen", None)
        if popen is not None and getattr(popen, "returncode", None) is None:
            live.setdefault(popen.pid, None)
    return live


def _child_cpu(pid: int, started: float | None) -> float:
    """A running child's CPU seconds (and its ended children's), from ``/proc`` on Linux; elsewhere its wall
    time since ``started``, or 0 until it ends."""
    if not _PROC:
        return time.monotonic() - started if started is not None else 0.0
    try:
        with open(f"/proc/{pid}/stat", "rb") as handle:
            fields = handle.read().rsplit(b")", 1)[1].split()
        return sum(int(f) for f in fields[11:15]) / _TICK  # utime, stime, cutime, cstime
    except (OSError, IndexError, ValueError):  # reaped already: counted as ended
        return 0.0


def cpu_seconds() -> float:
    """The CPU seconds this process has used for its runs: all its threads, and the child processes started
    for them (:func:`forked_child`, :func:`pool_of_run`), running or ended.

    >>> cpu_seconds() > 0
    True
    """
    live = sum(_child_cpu(pid, started) for pid, started in _live_children().items())  # before the ended:
    pools = _pool_share(_pools[0]) if _pools else 0.0  # a child that ends in between counts twice for a moment
    return time.process_time() + _ended[0] + pools + live
