"""Files to remove however the run ends: the temporary file of a write in progress.

The console script ends at once on Ctrl-C or SIGTERM (``os._exit``: no traceback, wherever the signal
lands), so a ``finally`` in the writer never runs; its handler removes what is registered here first.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager

_PENDING: set[str] = set()


@contextmanager
def removed_if_interrupted(path: str) -> Iterator[None]:
    """While the block runs, ``path`` is removed if the process is interrupted (:func:`remove_pending`).

    >>> with removed_if_interrupted("/tmp/x.part"):
    ...     "/tmp/x.part" in _PENDING
    True
    """
    _PENDING.add(path)
    try:
        yield
    finally:
        _PENDING.discard(path)


def remove_pending() -> None:
    """Remove every registered file (called by the signal handler just before the process ends)."""
    for path in list(_PENDING):
        try:
            os.unlink(path)
        except OSError:
            pass
    _PENDING.clear()
