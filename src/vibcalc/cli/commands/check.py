"""``vibcalc check``: validate a problem file and summarise it."""

from __future__ import annotations

import typer

from vibcalc.cli.command import FORMAT, RUN, problem_command
from vibcalc.cli.running import Compute, Job, ProblemInput

EPILOG = (
    "\b\nExamples:\n  vibcalc check problems/pulley.txt\n  cat my.txt | vibcalc check -\n"
    "  vibcalc check problems/*.txt --json"
)


def check(job: Job) -> Compute:
    """Validate a problem file and summarise it: coordinates, parameters, elements, DOF."""
    return _summary


def _summary(job: Job, given: ProblemInput):
    from vibcalc.answers import check

    return check(given.load(), deadline=job.deadline)


def register(app: typer.Typer) -> None:
    problem_command(app, check, ("files", "sets", *FORMAT, "quiet", *RUN), epilog=EPILOG)
