"""``vibcalc verify``: check each predicted mode against a simulation of the full equations."""

from __future__ import annotations

import math
from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.running import Compute, Job, ProblemInput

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
    job: Job,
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
) -> Compute:
    """Check each predicted mode by integrating the full nonlinear equations of motion.

    Exits 1 if any mode's simulated frequency (or damping) disagrees beyond the tolerance.
    """
    return partial(_verification, amplitude=amplitude, periods=periods, tolerance=tolerance)


def _verification(job: Job, given: ProblemInput, **options):
    problem = given.load()
    from vibcalc.answers import verification

    return verification(problem, deadline=job.deadline, **options)


def register(app: typer.Typer) -> None:
    problem_command(
        app, verify, ("files", "sets", "about", "amplitude", "periods", "tolerance", *OUTPUT), epilog=EPILOG
    )
