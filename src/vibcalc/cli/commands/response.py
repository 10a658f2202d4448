"""``vibcalc response``: the steady-state response to the file's harmonic excitation, swept over its frequency."""

from __future__ import annotations

import math
from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.options import whole_number
from vibcalc.cli.plotting import plot_target
from vibcalc.cli.running import Compute, Job, ProblemInput, picture

# the same bounds as analysis.response (not imported: it would import sympy for --help)
MIN_POINTS, MAX_POINTS = 10, 100_000


def _frequency(value: float | None) -> float | None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"must be a finite frequency above 0 rad/s, got {value:g}")
    return value


EPILOG = (
    "\b\nExamples:\n  vibcalc response problems/vibration-absorber.txt\n"
    "  vibcalc response problems/base-excited-oscillator.txt --from 1 --to 100 --points 200 --format tsv\n"
    "  vibcalc response problems/forced-oscillator.txt --json | jq .response.at_forcing\n"
    "  vibcalc response problems/vibration-absorber.txt --plot absorber.svg"
)


def response(
    job: Job,
    start: Annotated[
        float | None,
        typer.Option(
            "--from",
            callback=_frequency,
            help="Lowest frequency [rad/s] (default: a tenth of the lowest natural frequency).",
            show_default=False,
        ),
    ] = None,
    stop: Annotated[
        float | None,
        typer.Option(
            "--to",
            callback=_frequency,
            help="Highest frequency [rad/s] (default: ten times the highest natural frequency).",
            show_default=False,
        ),
    ] = None,
    points: Annotated[
        int,
        typer.Option(
            "--points",
            parser=whole_number(MIN_POINTS, MAX_POINTS),
            metavar="N",
            help=f"Log-spaced frequencies, {MIN_POINTS} to {MAX_POINTS}.",
        ),
    ] = 400,
    plot: Annotated[
        str | None,
        typer.Option(
            "--plot",
            callback=plot_target,
            metavar="TARGET",
            help="Also draw the Bode plot (amplitude log-log, phase; transmissibility under base excitation): "
            "a file .png, .svg or .pdf, or 'term' for the terminal (after the results on stdout when that is a "
            "terminal, else on stderr).",
            show_default=False,
        ),
    ] = None,
) -> Compute:
    """Forced response: amplitude and phase of every coordinate against the excitation frequency.

    The excitation is the file's: 'force F0*cos(w*t) on x', 'force (F0*cos(w*t), 0) at P', or a support
    moving as 'point S = (Y*cos(w*t), 0)' (base excitation, with the transmissibility). w, the parameter
    multiplying t, is swept; resonances are refined between the frequencies, and the steady state at the
    file's own w is given when w has a value.
    """
    if start is not None and stop is not None and start >= stop:
        raise typer.BadParameter(f"--from {start:g} must be below --to {stop:g}", param_hint="--from/--to")
    job.plot = plot
    return partial(_forced_response, start=start, stop=stop, points=points)


def _forced_response(job: Job, given: ProblemInput, **sweep):
    from vibcalc.answers import forced_response

    answer = forced_response(given.load(), deadline=job.deadline, **sweep)
    if job.pictured():
        from vibcalc.analysis.response import response_figure

        job.figure = picture(job, lambda: response_figure(answer.response), asked=job.plot is not None)
    return answer


def register(app: typer.Typer) -> None:
    layout = ("files", "start", "stop", "points", "plot", "sets", "about", *OUTPUT)
    problem_command(app, response, layout, epilog=EPILOG)
