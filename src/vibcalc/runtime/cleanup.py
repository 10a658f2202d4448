"""Files to remove however the run ends: the temporary file of a write in progress.

The console script ends at once on Ctrl-C or SIGTERM (``os._exit``: no traceback, wherever the signal
lands), so a ``finally`` in the writer never runs; its handler removes what is registered here first.
"""

from __future__ import annotations

import os
import secrets
import tempfile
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


@contextmanager
def temporary_file(prefix: str, suffix: str, directory: str | os.PathLike) -> Iterator[tuple[int, str]]:
    """A new private file in ``directory`` (as ``tempfile.mkstemp`` makes one: ``(handle, path)``), registered
    for removal (:func:`removed_if_interrupted`) before it exists: a signal that ends the process at any
    moment leaves it behind never (with ``mkstemp`` one landing between the creation and the registration
    did: the fuzzer's signals family found that window). Raises ``OSError`` as ``mkstemp`` does.

    >>> with temporary_file(".x-", ".part", tempfile.gettempdir()) as (handle, path):
    ...     os.close(handle); path in _PENDING
    True
    """
    flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_BINARY", 0)
    for _ in range(tempfile.TMP_MAX):
        path = os.path.join(os.fspath(directory), f"{prefix}{secrets.token_hex(6)}{suffix}")
        _PENDING.add(path)  # first: from here on a signal's handler removes it, if it is there
        try:
            handle = os.open(path, flags, 0o600)
        except FileExistsError:  # someone else's: not ours to remove
            _PENDING.discard(path)
            continue
        except BaseException:
            _PENDING.discard(path)
            raise
        break
    else:
        raise FileExistsError(f"no free temporary name in {directory}")
    try:
        yield handle, path
    finally:
        _PENDING.discard(path)
