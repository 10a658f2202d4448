"""Mapping a pure function over tasks past one process: ``--jobs N`` and ``--dask ADDRESS``.

A mapper is ``mapper(fn, tasks) -> [fn(*task) for task in tasks]`` (in order);
the sweep hands its chunks of the grid to one (:func:`vibcalc.analysis.sweep.evaluate_grid`).
Each mapper takes an optional ``progress(fraction)``, called with 0 before the first task and with
the share of tasks done as each one finishes (the CLI's progress bar); the results do not depend on it.
No scheduling of our own: a :mod:`multiprocessing` pool for local processes, a Dask
``distributed.Client`` for a cluster (imported only then: ``pip install 'vibcalc[dask]'``).

Local workers end with their parent, however the parent ends (issue 27): a pool is terminated when
the map fails or is interrupted, each worker asks the kernel for SIGKILL when its parent dies (Linux's
``PR_SET_PDEATHSIG``) and watches its parent's pid as well (every other system, and the moment before
the request took effect), and a worker lets go of the standard output at once, so that
``vibcalc sweep … --jobs 2 | wc -c`` ends when the parent does.
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

from vibcalc.errors import UsageError
from vibcalc.runtime.cpu_clock import pool_of_run
from vibcalc.runtime.streams import release_stdout

Mapper = Callable[[Callable[..., Any], Sequence[tuple]], list]
Progress = Callable[[float], None]


WATCH_SECONDS = 0.2  # how often a local worker looks whether its parent is still there


def _call(fn: Callable[..., Any], task: tuple) -> Any:
    return fn(*task)


def _call_indexed(job: tuple[int, Callable[..., Any], tuple]) -> tuple[int, Any]:
    index, fn, task = job
    return index, fn(*task)


def _ask_for_death_with_parent() -> None:
    """Linux: the kernel sends this process SIGKILL when its parent dies (prctl PR_SET_PDEATHSIG)."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1 is PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # no libc to ask: the watchdog below still ends the worker
        pass


def _watch_parent(parent: int) -> None:
    """End this process as soon as ``parent`` is no longer its parent (re-parented: the parent died)."""
    import time

    while os.getppid() == parent:
        time.sleep(WATCH_SECONDS)
    os._exit(1)


def start_worker(parent: int) -> None:
    """A local worker's first act: let go of stdout, and end with the ``parent`` process, however it ends.

    Workers write nothing to stdout (their results go back through the pool's pipes), so holding it
    would only keep a reader such as ``| wc -c`` waiting after the parent has gone.
    """
    release_stdout()
    _ask_for_death_with_parent()
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), name="vibcalc-parent-watch", daemon=True).start()


def serial_mapper(progress: Progress | None = None) -> Mapper:
    """Map in this process, one task after the other (the default), telling ``progress`` after each."""

    def mapper(fn: Callable[..., Any], tasks: Sequence[tuple]) -> list:
        results = []
        if progress is not None:
            progress(0.0)
        for task in tasks:
            results.append(fn(*task))
            if progress is not None:
                progress(len(results) / len(tasks))
        return results

    return mapper


def process_mapper(jobs: int, progress: Progress | None = None) -> Mapper:
    """Map over ``jobs`` local processes (one task per chunk, results in order; ``progress`` told as
    each task finishes, in whatever order they finish)."""
    if jobs < 1:
        raise UsageError(f"--jobs {jobs}: must be at least 1")

    def mapper(fn: Callable[..., Any], tasks: Sequence[tuple]) -> list:
        if jobs == 1 or len(tasks) <= 1:
            return serial_mapper(progress)(fn, tasks)
        import multiprocessing

        results: list[Any] = [None] * len(tasks)
        # leaving the block terminates the pool's workers: on an error or Ctrl-C nothing queued runs on
        with (
            pool_of_run(),  # the workers' CPU is the run's (its --timeout)
            multiprocessing.Pool(min(jobs, len(tasks)), initializer=start_worker, initargs=(os.getpid(),)) as pool,
        ):
            if progress is not None:
                progress(0.0)
            indexed = [(index, fn, task) for index, task in enumerate(tasks)]
            for done, (index, result) in enumerate(pool.imap_unordered(_call_indexed, indexed), 1):
                results[index] = result
                if progress is not None:
                    progress(done / len(tasks))
        return results

    return mapper


def dask_mapper(address: str, timeout: float = 10.0, progress: Progress | None = None) -> Mapper:
    """Map over an existing Dask distributed cluster at ``address`` (tcp://host:port)."""
    try:
        from distributed import Client
    except ImportError:
        raise UsageError(
            "--dask needs the 'distributed' package", hint="install vibcalc's extra: pip install 'vibcalc[dask]'"
        ) from None

    def mapper(fn: Callable[..., Any], tasks: Sequence[tuple]) -> list:
        try:
            client = Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"--dask {address}: no Dask scheduler answers there ({exc})") from None
        try:
            futures = client.map(_call, [fn] * len(tasks), list(tasks), pure=False)
            if progress is not None:
                from distributed import as_completed

                progress(0.0)
                # this client's loop: with set_as_default=False there is no default client to find it from
                for done, _ in enumerate(as_completed(futures, loop=client.loop), 1):
                    progress(done / len(futures))
            return list(client.gather(futures))
        finally:
            client.close()

    return mapper
