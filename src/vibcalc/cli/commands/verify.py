"""``vibcalc verify``: check each predicted mode against a simulation of the full equations."""

from __future__ import annotations

import math
from typing import Annotated

import typer

from vibcalc.cli.limits import DEFAULT_MAX_MEMORY, MaxMemoryOpt, TimeoutOpt
from vibcalc.cli.options import (
    AboutOpt,
    AsciiOpt,
    DebugOpt,
    FilesArg,
    FormatOpt,
    FragmentOpt,
    JsonOpt,
    NoColorOpt,
    SetOpt,
    Unit,
)
from vibcalc.cli.running import Job, _finish

MIN_PERIODS, MAX_PERIODS = 2.0, 200.0


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise typer.BadParameter(f"must be a finite number, got {value}")
    return value


def _amplitude(value: float) -> float:
    if _finite(value) <= 0:
        raise typer.BadParameter(f"must be above 0, got {value:g}")
    return value


def _periods(value: float) -> float:
    if not MIN_PERIODS <= _finite(value) <= MAX_PERIODS:
        raise typer.BadParameter(f"must be from {MIN_PERIODS:g} to {MAX_PERIODS:g}, got {value:g}")
    return value


def _tolerance(value: float) -> float:
    if not 0 < _finite(value) < 1:
        raise typer.BadParameter(f"must be above 0 and below 1, got {value:g}")
    return value


EPILOG = (
    "\b\nExamples:\n  vibcalc verify problems/double-pendulum.txt\n"
    "  vibcalc verify problems/spring-pendulum.txt --set m=1 --set k=100 --set l0=0.5 --set g=9.81"
)


def verify(
    files: FilesArg = None,
    sets: SetOpt = None,
    about: AboutOpt = None,
    amplitude: Annotated[
        float,
        typer.Option(
            callback=_amplitude,
            help="Initial displacement along each mode, "
            "relative to the system's size (or in radians for angles); above 0.",
        ),
    ] = 1e-3,
    periods: Annotated[
        float,
        typer.Option(
            callback=_periods,
            help=f"How many periods of each mode to simulate, "
            f"{MIN_PERIODS:g} to {MAX_PERIODS:g}: the frequency is timed between "
            "zero crossings, and more periods cost run time, not accuracy.",
        ),
    ] = 20.0,
    tolerance: Annotated[
        float, typer.Option(callback=_tolerance, help="Largest relative error that passes, above 0 and below 1.")
    ] = 1e-3,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    timeout: TimeoutOpt = 60.0,
    max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
    ascii: AsciiOpt = False,
    fragment: FragmentOpt = False,
) -> None:
    """Check each predicted mode by integrating the full nonlinear equations of motion.

    Exits 1 if any mode's simulated frequency (or damping) disagrees beyond the tolerance.
    """
    job = Job(
        "verify",
        files or [],
        fmt,
        as_json,
        sets,
        about,
        Unit.rad_s,
        False,
        no_color,
        debug,
        timeout=timeout,
        max_memory=max_memory,
    )
    job.ascii, job.fragment = ascii, fragment
    job.verify_options = {"amplitude": amplitude, "periods": periods, "tolerance": tolerance}
    _finish(job)


def register(app: typer.Typer) -> None:
    app.command(epilog=EPILOG)(verify)
