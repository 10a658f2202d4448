"""The console script (and ``python -m vibcalc``).

Ctrl-C must end quietly with exit 130 at any moment, even while the first
imports run, so the handler is installed here before anything else is imported.
"""

import os
import signal
import sys


def _interrupted(signum, frame):  # pragma: no cover - exercised through a real process
    try:
        if sys.stderr is not None and sys.stderr.isatty():
            os.write(2, b"\x1b[?25h")  # a spinner may have hidden the cursor
        os.write(2, b"\ninterrupted\n")
    except OSError:
        pass
    os._exit(130)  # no traceback, wherever the signal lands (an import, a thread's join)


def _one_blas_thread() -> None:
    """One BLAS thread unless the user chose otherwise, set before numpy loads.

    vibcalc's matrices are small or banded: on a shared 2-core machine OpenBLAS's threads made a 300-mass
    chain's eigensolves cost 1.4 s of CPU instead of 0.5 s (bench/blas_threads.py), and gained nothing alone.
    """
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")


def main() -> None:
    signal.signal(signal.SIGINT, _interrupted)
    _one_blas_thread()
    from vibcalc.cli import main as run

    sys.exit(run())


if __name__ == "__main__":
    main()
