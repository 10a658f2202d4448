"""``vibcalc backbone``: the free frequency against the amplitude (several DOF: the nonlinear normal modes)."""

from __future__ import annotations

import math
from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.options import whole_number
from vibcalc.cli.plotting import check_batch
from vibcalc.cli.running import Compute, Job, ProblemInput

MIN_POINTS, MAX_POINTS = 2, 1000  # answers.backbone's (not imported: --help stays light)


def _up_to(value: float | None) -> float | None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise typer.BadParameter(f"must be a finite amplitude above 0, got {value:g}")
    return value


EPILOG = (
    "\b\nExamples:\n"
    "  vibcalc backbone problems/simple-pendulum.txt\n"
    "  vibcalc backbone problems/simple-pendulum.txt --amplitude theta=1.5707963 --set g=1 --set l=1\n"
    "  vibcalc backbone problems/duffing-hardening.txt --up-to 2 --points 20 --plot backbone.png\n"
    "  vibcalc backbone problems/duffing-softening.txt --show-steps\n"
    "  vibcalc backbone problems/nnm-two-dof.txt --up-to 2        # two DOF: the nonlinear normal modes"
)


def backbone(
    job: Job,
    amplitude: Annotated[
        str | None,
        typer.Option(
            metavar="COORD=A",
            help="One amplitude: the deviation from the equilibrium at which the system is released from "
            "rest (theta=1.2; negative for the other side), in the coordinate's unit. Default: a table.",
            show_default=False,
        ),
    ] = None,
    up_to: Annotated[
        float | None,
        typer.Option(
            "--up-to",
            callback=_up_to,
            metavar="A",
            help="The table's largest amplitude (default: 0.9 of the separatrix's, else where the first "
            "correction reaches 30 %, rounded down to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 × 10ⁿ: 2.5 for the pendulum).",
            show_default=False,
        ),
    ] = None,
    points: Annotated[
        int,
        typer.Option(
            "--points",
            parser=whole_number(MIN_POINTS, MAX_POINTS),
            metavar="N",
            help=f"Rows of the table, {MIN_POINTS} to {MAX_POINTS}, evenly spaced amplitudes up to --up-to.",
        ),
    ] = 10,
    show_steps: Annotated[
        bool, typer.Option("--show-steps", help="The Lindstedt–Poincaré working, step by step.")
    ] = False,
) -> Compute:
    """Free frequency against amplitude (backbone curve); several DOF: the nonlinear normal modes.

    The first correction ω ≈ ω₀(1 + cA²) by the Lindstedt–Poincaré method (the working with
    --show-steps), and the exact frequency at each amplitude from the period integral
    T = 2∫√(M/(2(E − V))) between the turning points. Several degrees of freedom: per linear mode the
    periodic motion released from rest, by shooting with continuation in the amplitude. Refused, with
    the reason, past a separatrix (the pendulum beyond θ = π), where the motion is not periodic, and
    with damping or forcing.
    """
    if amplitude is not None and up_to is not None:
        raise typer.BadParameter("--amplitude gives one amplitude, --up-to a table: give one", param_hint="--up-to")
    check_batch(job.plot, job.files)
    return partial(_backbone, amplitude=amplitude, up_to=up_to, points=points, show_steps=show_steps)


def _backbone(job: Job, given: ProblemInput, **options):
    from vibcalc.answers import backbone_curve
    from vibcalc.answers.backbone import backbone_figure

    answer = backbone_curve(given.load(), timeout=job.timeout, **options)
    if job.plot is not None:
        job.figure = backbone_figure(answer)
    return answer


def register(app: typer.Typer) -> None:
    layout = ("files", "amplitude", "up_to", "points", "show_steps", "sets", "about", "unit", "quiet", "plot", *OUTPUT)
    problem_command(app, backbone, layout, epilog=EPILOG)
