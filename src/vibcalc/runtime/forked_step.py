"""A step in a forked child process (:func:`in_child`): how :meth:`~vibcalc.runtime.deadline.Deadline.attempt`
bounds a step where no alarm can (a worker thread, a system without ``SIGALRM``).

The parent waits until the run's time is up (the child's CPU counts on the run's clock while it runs and
once reaped: :func:`~vibcalc.runtime.cpu_clock.forked_child`), kills the child if it overruns, and unpickles the
result otherwise. A result that cannot be pickled counts as a failure.

>>> in_child(lambda: False, lambda: 1.0, sum, ([1, 2],), {})
('ok', 3)
"""

from __future__ import annotations

import os
import pickle
import signal
from collections.abc import Callable
from typing import Any

from vibcalc.runtime.cpu_clock import forked_child


def in_child(
    expired: Callable[[], bool], wake: Callable[[], float], fn: Callable[..., Any], args: tuple, kwargs: dict
) -> tuple:
    """``fn(*args, **kwargs)`` in a forked child, looked at every ``wake()`` seconds until ``expired()``:
    ``("ok", value)``, ``("error", name, text)`` when it raised, ``("over",)`` when the run's time passed
    first (the child is killed), ``("lost",)`` when its result did not come back."""
    import select
    import warnings

    read_end, write_end = os.pipe()
    with warnings.catch_warnings():  # fork from a threaded process: the child only computes and exits
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child
        os.close(read_end)
        try:
            try:
                payload = pickle.dumps(("ok", fn(*args, **kwargs)))
            except BaseException as exc:  # noqa: BLE001 - reported to the parent as a failure
                payload = pickle.dumps(("error", type(exc).__name__, str(exc)[:200]))
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
        finally:
            os._exit(0)
    os.close(write_end)
    chunks = []
    with forked_child(pid):  # its CPU is the run's: the clock counts it, and the block reaps it at its end
        try:
            with os.fdopen(read_end, "rb") as pipe:
                while True:
                    if expired():
                        return ("over",)
                    ready, _, _ = select.select([pipe], [], [], wake())
                    if not ready:
                        continue
                    chunk = os.read(pipe.fileno(), 1 << 16)
                    if not chunk:
                        break
                    chunks.append(chunk)
        finally:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    try:
        return tuple(pickle.loads(b"".join(chunks)))
    except Exception:  # the child died, or its result does not pickle
        return ("lost",)
