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


@contextmanager
def delayed_progress(stream, message: str):
    """A progress bar on stderr for a long numeric run (a simulation), shown once it has taken more than
    :data:`DELAY_SECONDS`; yields ``update(fraction)``, called with the share done (0 to 1).

    ``stream`` None (a pipe, NO_COLOR, not a terminal): no bar, and ``update`` does nothing."""
    if stream is None:
        yield lambda fraction: None
        return
    import time

    from rich.console import Console
    from rich.progress import BarColumn, Progress, TaskProgressColumn, TextColumn, TimeRemainingColumn

    console = Console(file=stream, stderr=True, highlight=False)
    bar = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        TaskProgressColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=True,
        redirect_stdout=False,
        redirect_stderr=False,
    )
    task = bar.add_task(message, total=1.0)
    begun = time.monotonic()
    shown = False

    def update(fraction: float) -> None:
        nonlocal shown
        if not shown:
            if time.monotonic() - begun < DELAY_SECONDS:
                return
            bar.start()
            shown = True
        bar.update(task, completed=max(0.0, min(1.0, fraction)))

    try:
        yield update
    finally:
        if shown:
            bar.stop()
