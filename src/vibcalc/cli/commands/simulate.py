"""``vibcalc simulate``: the time response from a start (the full nonlinear equations; a member's modal solution)."""

from __future__ import annotations

import math
from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.plotting import check_batch
from vibcalc.cli.running import Compute, Job, ProblemInput, picture

MAX_UNTIL = 1e6  # seconds of simulated time at most (the rows are bounded too: --every)


def _positive(value: float | None) -> float | None:
    if value is None:
        return None
    if not math.isfinite(value) or value <= 0:
        raise typer.BadParameter(f"must be a positive number of seconds, got {value:g}")
    return value


def _until(value: float | None) -> float | None:
    _positive(value)
    if value is not None and value > MAX_UNTIL:
        raise typer.BadParameter(f"must be at most {MAX_UNTIL:g} s, got {value:g}")
    return value


def _amplitude(value: float) -> float:
    if not math.isfinite(value) or value <= 0:
        raise typer.BadParameter(f"must be above 0, got {value:g}")
    return value


EPILOG = (
    "\b\nExamples:\n"
    "  vibcalc simulate problems/simple-pendulum.txt --until 10 --initial theta=0.1\n"
    "  vibcalc simulate problems/forced-oscillator.txt --until 2 --every 0.01 --format tsv > x.tsv\n"
    "  vibcalc simulate problems/double-pendulum.txt --initial theta1=2 --plot motion.png"
)


def simulate(
    job: Job,
    until: Annotated[
        float | None,
        typer.Option(
            callback=_until,
            help="Simulate from t = 0 to this time [s] (default: 20 periods of the slowest mode, else 10 s).",
            show_default=False,
        ),
    ] = None,
    every: Annotated[
        float | None,
        typer.Option(
            callback=_positive,
            help="Output step [s] (default: about 200 rows, a step of 1, 2 or 5 × 10ⁿ); at most 100000 rows.",
            show_default=False,
        ),
    ] = None,
    initial: Annotated[
        list[str] | None,
        typer.Option(
            "--initial",
            "-i",
            metavar="COORD=VALUE",
            help="Start value of a coordinate (theta=0.1) or of its velocity (theta'=0.5), a number; "
            "the others start at the equilibrium at rest, or are solved from an implicit constraint with the given "
            "ones held (repeatable). Default: the equilibrium "
            "displaced along the first mode by --amplitude. A member: mode2=0.01 (a mode's shape) or "
            "w(L/2)=0.01 (a displacement at a point).",
        ),
    ] = None,
    amplitude: Annotated[
        float,
        typer.Option(callback=_amplitude, help="Without --initial: the displacement along the first mode."),
    ] = 0.01,
) -> Compute:
    """Simulate the motion from a start, with the file's forces.

    Lumped elements: the full nonlinear equations of motion integrated in time. A continuous member:
    the exact motion of its finite-element model by modal superposition over all its modes (no time
    step), at stations along it, with its change against half the elements. Prints t and every
    coordinate (station); where nothing dissipates or drives the system, the drift of its energy
    measures the error. A progress bar shows on a terminal's stderr.
    """
    check_batch(job.plot, job.files)
    return partial(_time_response, until=until, every=every, initial=tuple(initial or ()), amplitude=amplitude)


def _time_response(job: Job, given: ProblemInput, **options):
    problem = given.load()
    from vibcalc.answers import simulation
    from vibcalc.time_response import time_response_figure

    answer = simulation(problem, deadline=job.deadline, progress=job.progress, **options)
    if job.pictured():
        title = f"time response: {answer.title}"
        job.figure = picture(job, lambda: time_response_figure(answer.time_response, title), asked=job.plot is not None)
    return answer


def register(app: typer.Typer) -> None:
    layout = ("files", "until", "every", "initial", "amplitude", "sets", "about", "plot", *OUTPUT)
    problem_command(app, simulate, layout, epilog=EPILOG, bar="simulating")
