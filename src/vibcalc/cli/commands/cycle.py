"""``vibcalc cycle``: the limit cycle of a self-excited system (one degree of freedom)."""

from __future__ import annotations

from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.plotting import check_batch
from vibcalc.cli.running import Compute, Job, ProblemInput

EPILOG = (
    "\b\nExamples:\n"
    "  vibcalc cycle problems/van-der-pol.txt\n"
    "  vibcalc cycle problems/van-der-pol.txt --set mu=0.1 --show-steps\n"
    "  vibcalc cycle problems/van-der-pol.txt --json\n"
    "  vibcalc cycle problems/van-der-pol.txt --plot cycle.png"
)


def cycle(
    job: Job,
    show_steps: Annotated[
        bool,
        typer.Option("--show-steps", help="The working: the unstable focus and the averaging, step by step."),
    ] = False,
) -> Compute:
    """Limit cycle of a self-excited system: amplitude, period, stability (one degree of freedom).

    For an autonomous system whose equilibrium is an unstable focus (a negative damping at small
    amplitude, limited by a nonlinear term: van der Pol, Rayleigh). The cycle by shooting on the
    Poincaré section x′ = 0, its period, its Floquet multipliers; the first approximation by averaging
    (Krylov–Bogoliubov) beside it. Refused, with the reason, where the equilibrium is stable or a centre,
    where the motion grows without bound, where the system depends on time, and for more than one degree
    of freedom.
    """
    check_batch(job.plot, job.files)
    return partial(_cycle, show_steps=show_steps)


def _cycle(job: Job, given: ProblemInput, **options):
    from vibcalc.answers import self_excited_oscillation
    from vibcalc.answers.cycle import cycle_figure

    answer = self_excited_oscillation(given.load(), timeout=job.timeout, **options)
    if job.plot is not None:
        job.figure = cycle_figure(answer)
    return answer


def register(app: typer.Typer) -> None:
    layout = ("files", "show_steps", "sets", "about", "unit", "quiet", "plot", *OUTPUT)
    problem_command(app, cycle, layout, epilog=EPILOG)
