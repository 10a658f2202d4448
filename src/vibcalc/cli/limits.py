"""The run's limits as options: ``--timeout`` (the run's deadline) and ``--max-memory`` (its address space)."""

from __future__ import annotations

import math
from typing import Annotated

import typer

from vibcalc.cli.options import decimal_number, whole_number
from vibcalc.runtime.deadline import BACKSTOP, MAX_SECONDS

MAX_TIMEOUT = MAX_SECONDS


def _timeout(value: float) -> float:
    if not (math.isfinite(value) and 0 < value <= MAX_TIMEOUT):
        raise typer.BadParameter(f"must be a number of seconds above 0 and at most {MAX_TIMEOUT:g}, got {value}")
    return value


TimeoutOpt = Annotated[
    float,
    typer.Option(
        "--timeout",
        metavar="SECONDS",
        parser=decimal_number,
        callback=_timeout,
        help="The run's time budget in seconds of CPU, a safety net: a run that cannot finish in it stops "
        "with an error [E301] saying which step was too big, never with a different answer. CPU time, so a "
        f"busy machine does not reach it sooner; a backstop of {BACKSTOP:g}× as many seconds of wall time ends a "
        "stopped or starved run.",
    ),
]

# The run's address space, in MiB (RLIMIT_AS where the system has it): vibcalc with sympy, numpy and
# scipy loaded takes ~350 MiB, the largest analyses that finish within the default deadline well under
# 1 GiB; a runaway simplify (a 15-link symbolic pendulum reached 2.15 GB) stops at 4 GiB with a clean
# error, before the machine swaps or the OOM killer ends the process.
DEFAULT_MAX_MEMORY = 4096
MIN_MAX_MEMORY = 512  # below this the imports themselves do not fit
MAX_MAX_MEMORY = (2**63 - 1) // 2**20  # the largest address-space limit in bytes a 64-bit rlimit holds, in MiB


def _max_memory(value: int) -> int:
    if value != 0 and not MIN_MAX_MEMORY <= value <= MAX_MAX_MEMORY:
        raise typer.BadParameter(f"must be 0 (no limit) or from {MIN_MAX_MEMORY} to {MAX_MAX_MEMORY} MiB, got {value}")
    return value


MaxMemoryOpt = Annotated[
    int,
    typer.Option(
        "--max-memory",
        metavar="MIB",
        parser=whole_number(0),
        callback=_max_memory,
        help=f"The run's memory limit in MiB (address space; 0: none). An analysis that needs more stops "
        f"with an 'out of memory' error [E303]. Default {DEFAULT_MAX_MEMORY}.",
    ),
]


def limit_memory(mebibytes: int):
    """Lower the soft address-space limit to ``mebibytes`` for this run; return a function that
    restores the previous limit (does nothing where ``resource`` or RLIMIT_AS is missing)."""
    try:
        import resource

        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, AttributeError, OSError, ValueError):
        return lambda: None
    new = mebibytes * 1024**2
    if mebibytes == 0 or (hard != resource.RLIM_INFINITY and hard < new):
        new = hard
    if soft != resource.RLIM_INFINITY and soft <= new:
        return lambda: None  # a tighter limit set by the caller stays
    try:
        resource.setrlimit(resource.RLIMIT_AS, (new, hard))
    except (ValueError, OSError):
        return lambda: None
    return lambda: resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
