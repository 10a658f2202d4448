"""Mapping a pure function over tasks past one process: ``--jobs N`` and ``--dask ADDRESS``.

A mapper is ``mapper(fn, tasks) -> [fn(*task) for task in tasks]`` (in order);
the sweep hands its chunks of the grid to one (:func:`vibcalc.analysis.sweep.evaluate_grid`).
Each mapper takes an optional ``progress(fraction)``, called with 0 before the first task and with
the share of tasks done as each one finishes (the CLI's progress bar); the results do not depend on it.
No scheduling of our own: :mod:`concurrent.futures` for local processes, a Dask
``distributed.Client`` for a cluster (imported only then: ``pip install 'vibcalc[dask]'``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from vibcalc.errors import UsageError

Mapper = Callable[[Callable[..., Any], Sequence[tuple]], list]
Progress = Callable[[float], None]


def _call(fn: Callable[..., Any], task: tuple) -> Any:
    return fn(*task)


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
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=min(jobs, len(tasks))) as pool:
            futures = [pool.submit(_call, fn, task) for task in tasks]
            if progress is not None:
                progress(0.0)
                for done, _ in enumerate(as_completed(futures), 1):
                    progress(done / len(futures))
            return [future.result() for future in futures]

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
