"""One BLAS thread for vibcalc's numbers, whatever the entry point: :func:`one_thread`.

vibcalc's matrices are small or banded: on a shared 2-core machine OpenBLAS's threads made a 300-mass
chain's eigensolves cost 1.4 s of CPU instead of 0.5 s (bench/blas_threads.py), and ``verify`` through
the Python API 17–56 times slower under load, while they gained nothing on an idle one. The console
script sets ``OPENBLAS_NUM_THREADS`` before numpy loads; the API, notebooks and the test suite load
numpy on their own, so the first analysis limits the loaded BLAS with threadpoolctl, once per process.
A user who chose a number (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS`` or ``MKL_NUM_THREADS`` set)
keeps it. ``import vibcalc`` loads neither numpy nor threadpoolctl.
"""

from __future__ import annotations

import os
import threading

CHOICES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")  # a user's choice, honoured
_LOCK = threading.Lock()
_done = False


def one_thread() -> None:
    """Limit the BLAS numpy uses to one thread in this process, unless the user chose a number.

    Called where the analysis first needs numpy (``Analysis``); the limit stays for the process, as the
    console script's does. Cheap after the first call.

    >>> one_thread(); one_thread()
    """
    global _done
    if _done:
        return
    with _LOCK:
        if _done:
            return
        if not any(name in os.environ for name in CHOICES):
            import numpy  # noqa: F401  # loads the BLAS library that threadpoolctl then finds
            from threadpoolctl import threadpool_limits

            threadpool_limits(limits=1, user_api="blas")
        _done = True
