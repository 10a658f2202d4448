"""A spinner on stderr for long symbolic work, shown only on a terminal and
only once the work has taken more than a moment.

The caller decides whether a spinner may run at all (stderr a TTY, colour
allowed: not NO_COLOR, --no-color or TERM=dumb) and passes ``None`` otherwise.
"""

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
    from rich.live import Live
    from rich.spinner import Spinner

    console = Console(file=stream, stderr=True, highlight=False)
    # redirect_stdout=False: rich would otherwise swap sys.stdout for a proxy with
    # no encoding while the spinner runs, and sympy, imported meanwhile, would
    # then turn its Unicode pretty printing off for the whole run.
    live = Live(
        Spinner("dots", text=message),
        console=console,
        transient=True,
        redirect_stdout=False,
        redirect_stderr=False,
        refresh_per_second=12.5,
    )
    started = threading.Event()
    lock = threading.Lock()
    done = False

    def start():
        with lock:
            if not done:
                started.set()
                live.start()

    timer = threading.Timer(DELAY_SECONDS, start)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        with lock:
            done = True
            if started.is_set():
                live.stop()
