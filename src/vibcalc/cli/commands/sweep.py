"""``vibcalc sweep``: ω, ζ and the growth rate of every mode as one or two parameters vary."""

from __future__ import annotations

from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.running import Compute, Job, ProblemInput, picture

MAX_JOBS = 256

EPILOG = (
    "\b\nExamples:\n"
    "  vibcalc sweep problems/three-mass-chain.txt k=50:500:10\n"
    "  vibcalc sweep problems/gyroscopic-stabilised.txt Omega=0:3:301n      # a Campbell diagram\n"
    "  vibcalc sweep problems/pulley.txt k=100:1e5:200n --log --format tsv\n"
    "  vibcalc sweep problems/two-mass-three-springs.txt k=10:100:10 m=1:2:0.25 --jobs 2\n"
    "  vibcalc sweep problems/turntable-oscillator.txt Omega=0:30:0.1 --plot campbell.png\n"
    "  vibcalc sweep problems/cantilever-tip-mass.txt M=0.5:2:16n    # a member: freq's route at each point\n"
    "  vibcalc sweep problems/cantilever-spring-mass.txt k=2:200:100n   # a member beside a spring-mass\n"
    "\b\nA range is name=start:stop:step (stop included when the step lands on it), name=start:stop:Nn "
    "(N points) or name=start:stop (101 points); at most 1000000 points in all."
)


def _jobs(value: int | None) -> int | None:
    if value is not None and not 1 <= value <= MAX_JOBS:
        raise typer.BadParameter(f"must be from 1 to {MAX_JOBS}, got {value}")
    return value


def _orders(value: str) -> str:
    try:
        orders = [int(x) for x in value.split(",")]
    except ValueError:
        raise typer.BadParameter(f"expected whole numbers separated by commas, like 1,2,3; got {value!r}") from None
    if not orders or any(n < 1 or n > 100 for n in orders):
        raise typer.BadParameter(f"each order is a whole number from 1 to 100, got {value!r}")
    return value


def sweep(
    job: Job,
    file: Annotated[
        str, typer.Argument(help="The problem file; '-' reads standard input.", show_default=False, metavar="FILE")
    ],
    ranges: Annotated[
        list[str],
        typer.Argument(
            help="One or two ranges: name=start:stop:step, name=start:stop:Nn (N points) or name=start:stop.",
            show_default=False,
            metavar="NAME=START:STOP[:STEP|:Nn]...",
        ),
    ],
    log: Annotated[
        bool, typer.Option("--log", help="Space the points evenly in log(value) (needs :Nn, start > 0).")
    ] = False,
    campbell: Annotated[
        str | None,
        typer.Option(
            help="The swept parameter that is a rotation rate (Campbell diagram, critical speeds ω = nΩ) "
            "[default: found: it multiplies t in a prescribed rotation, it is a steady rate itself "
            "(steady phi' = Omega), or the gyroscopic matrix holds it].",
            metavar="NAME",
        ),
    ] = None,
    no_campbell: Annotated[bool, typer.Option("--no-campbell", help="No Campbell lines or critical speeds.")] = False,
    orders: Annotated[
        str, typer.Option(callback=_orders, help="The engine orders n of the lines ω = nΩ.", metavar="N,N...")
    ] = "1,2",
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs", "-j", callback=_jobs, help="Evaluate the grid's chunks in N local processes (same numbers)."
        ),
    ] = None,
    dask: Annotated[
        str | None,
        typer.Option(
            help="Evaluate the chunks on an existing Dask cluster, e.g. tcp://10.0.0.5:8786 "
            "(needs pip install 'vibcalc[dask]'; same numbers).",
            metavar="ADDRESS",
        ),
    ] = None,
) -> Compute:
    """ω, ζ and the growth rate of every mode over a grid of one or two parameters.

    M, C, G and K are built once in symbols and evaluated for the whole grid in numpy. Where the
    system changes stability between grid points (ω² through zero, or flutter), the point is found
    by root finding; with a rotation rate swept, so are the critical speeds where ω = nΩ. The table
    prints each number to the digits its bound (freq's, per grid point) supports; --json keeps them all.
    """
    if jobs is not None and dask is not None:
        raise typer.BadParameter("give --jobs or --dask, not both", param_hint="--dask")
    if campbell is not None and no_campbell:
        raise typer.BadParameter("give --campbell or --no-campbell, not both", param_hint="--campbell")
    job.files = [file]
    return partial(
        _parameter_sweep,
        ranges=list(ranges),
        log=log,
        campbell=False if no_campbell else campbell,
        orders=tuple(int(x) for x in orders.split(",")),
        jobs=jobs,
        dask=dask,
    )


def _parameter_sweep(job: Job, given: ProblemInput, *, ranges, log, campbell, orders, jobs, dask):
    """The grid from the command line, the mapper for --jobs/--dask, the answer."""
    from vibcalc.analysis.sweep import check_grid, load_swept, parse_axis
    from vibcalc.answers import parameter_sweep

    axes = [parse_axis(text, log) for text in ranges]
    check_grid(axes)
    from vibcalc.runtime.parallel import dask_mapper, process_mapper, serial_mapper

    # every finished chunk of the grid moves the progress bar (a no-op off a terminal)
    if jobs:
        mapper = process_mapper(jobs, progress=job.progress)
    elif dask:
        mapper = dask_mapper(dask, progress=job.progress)
    else:
        mapper = serial_mapper(progress=job.progress)
    problem = load_swept(given.text, given.name, given.overrides, given.about, axes)
    answer = parameter_sweep(problem, axes, campbell=campbell, orders=orders, mapper=mapper, deadline=job.deadline)
    if job.pictured():
        from vibcalc.analysis.sweep import sweep_figure

        job.figure = picture(job, lambda: sweep_figure(answer.sweep), asked=job.plot is not None)
    return answer


def register(app: typer.Typer) -> None:
    layout = (
        "file",
        "ranges",
        "sets",
        "about",
        "log",
        "campbell",
        "no_campbell",
        "orders",
        "jobs",
        "dask",
        "plot",
        "unit",
    )
    problem_command(app, sweep, layout + OUTPUT, epilog=EPILOG, bar="sweeping")
