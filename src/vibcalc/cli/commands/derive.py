"""``vibcalc derive``: Lagrange's equations, and with --show-steps the working."""

from __future__ import annotations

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
    UnitOpt,
)
from vibcalc.cli.running import Job, _finish

EPILOG = (
    "\b\nExamples:\n  vibcalc derive problems/spring-pendulum.txt\n"
    "  cat problems/pulley.txt | vibcalc derive --show-steps\n"
    "  vibcalc derive problems/pulley.txt --show-steps --format latex > working.tex"
)


def derive(
    files: FilesArg = None,
    show_steps: Annotated[bool, typer.Option("--show-steps", help="The whole working, step by step.")] = False,
    sets: SetOpt = None,
    about: AboutOpt = None,
    unit: UnitOpt = Unit.rad_s,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    timeout: TimeoutOpt = 60.0,
    max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
    ascii: AsciiOpt = False,
    fragment: FragmentOpt = False,
) -> None:
    """Lagrange's equations of motion; with --show-steps the working from T and V to ω.

    With no FILE, reads the problem from standard input.
    """
    job = Job(
        "derive",
        files or [],
        fmt,
        as_json,
        sets,
        about,
        unit,
        False,
        no_color,
        debug,
        show_steps,
        timeout=timeout,
        max_memory=max_memory,
    )
    job.ascii, job.fragment = ascii, fragment
    _finish(job)


def register(app: typer.Typer) -> None:
    app.command(epilog=EPILOG)(derive)
