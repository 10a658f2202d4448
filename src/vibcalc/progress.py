"""A spinner on stderr for long symbolic work, shown only on a terminal and
only once the work has taken more than a moment."""

from __future__ import annotations

import threading
from contextlib import contextmanager

DELAY_SECONDS = 0.8


@contextmanager
def delayed_spinner(stream, message: str):
    if stream is None:
        yield
        return
    from rich.console import Console

    console = Console(file=stream, stderr=True)
    status = console.status(message)
    started = threading.Event()

    def start():
        started.set()
        status.start()

    timer = threading.Timer(DELAY_SECONDS, start)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        if started.is_set():
            status.stop()
