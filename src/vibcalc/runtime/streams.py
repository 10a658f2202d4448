"""The process's standard streams, below every stage that touches them."""

from __future__ import annotations

import os


def release_stdout() -> None:
    """Point file descriptor 1 at /dev/null, so that nothing more reaches (or holds open) the real stdout.

    A local worker does it at its start (its results go back through the pool's pipes, and holding the
    pipe would keep a reader such as ``| wc -c`` waiting after the parent has gone); the CLI does it after
    a failed write, so that Python's final flush of what is still buffered cannot fail again.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)
    except OSError:
        pass
