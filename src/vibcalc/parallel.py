"""Mapping a pure function over tasks past one process: ``--jobs N`` and ``--dask ADDRESS``.

A mapper is ``mapper(fn, tasks) -> [fn(*task) for task in tasks]`` (in order);
the sweep hands its chunks of the grid to one (:func:`vibcalc.analysis.sweep.evaluate_grid`).
No scheduling of our own: :mod:`concurrent.futures` for local processes, a Dask
``distributed.Client`` for a cluster (imported only then: ``pip install 'vibcalc[dask]'``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from vibcalc.errors import UsageError

Mapper = Callable[[Callable[..., Any], Sequence[tuple]], list]


def _call(fn: Callable[..., Any], task: tuple) -> Any:
    return fn(*task)


def process_mapper(jobs: int) -> Mapper:
    """Map over ``jobs`` local processes (one task per chunk, results in order)."""
    if jobs < 1:
        raise UsageError(f"--jobs {jobs}: must be at least 1")

    def mapper(fn: Callable[..., Any], tasks: Sequence[tuple]) -> list:
        if jobs == 1 or len(tasks) <= 1:
            return [fn(*task) for task in tasks]
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=min(jobs, len(tasks))) as pool:
            return list(pool.map(_call, [fn] * len(tasks), tasks))

    return mapper


def dask_mapper(address: str, timeout: float = 10.0) -> Mapper:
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
            return list(client.gather(futures))
        finally:
            client.close()

    return mapper
