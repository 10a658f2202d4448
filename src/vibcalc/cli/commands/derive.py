"""``vibcalc derive``: Lagrange's equations, and with --show-steps the working."""

from __future__ import annotations

from functools import partial
from typing import Annotated

import typer

from vibcalc.cli.command import OUTPUT, problem_command
from vibcalc.cli.running import Compute, Job, ProblemInput

EPILOG = (
    "\b\nExamples:\n  vibcalc derive problems/spring-pendulum.txt\n"
    "  cat problems/pulley.txt | vibcalc derive --show-steps\n"
    "  vibcalc derive problems/pulley.txt --show-steps --format latex > working.tex"
)


def derive(
    job: Job,
    show_steps: Annotated[bool, typer.Option("--show-steps", help="The whole working, step by step.")] = False,
) -> Compute:
    """Lagrange's equations of motion; with --show-steps the working from T and V to ω.

    With no FILE, reads the problem from standard input.
    """
    return partial(_derivation, show_steps=show_steps)


def _derivation(job: Job, given: ProblemInput, show_steps: bool):
    from vibcalc.answers import derivation

    return derivation(given.load(), show_steps=show_steps, deadline=job.deadline)


def register(app: typer.Typer) -> None:
    problem_command(app, derive, ("files", "show_steps", "sets", "about", "unit", *OUTPUT), epilog=EPILOG)
