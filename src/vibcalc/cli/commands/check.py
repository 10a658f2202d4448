"""``vibcalc check``: validate a problem file and summarise it."""

from __future__ import annotations

import typer

from vibcalc.cli.limits import DEFAULT_MAX_MEMORY, MaxMemoryOpt, TimeoutOpt
from vibcalc.cli.options import (
    AsciiOpt,
    DebugOpt,
    FilesArg,
    FormatOpt,
    FragmentOpt,
    JsonOpt,
    NoColorOpt,
    QuietOpt,
    SetOpt,
)
from vibcalc.cli.running import Job, _finish

EPILOG = (
    "\b\nExamples:\n  vibcalc check problems/pulley.txt\n  cat my.txt | vibcalc check -\n"
    "  vibcalc check problems/*.txt --json"
)


def check(
    files: FilesArg = None,
    sets: SetOpt = None,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    quiet: QuietOpt = False,
    timeout: TimeoutOpt = 60.0,
    max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
    ascii: AsciiOpt = False,
    fragment: FragmentOpt = False,
) -> None:
    """Validate a problem file and summarise it: coordinates, parameters, elements, DOF."""
    job = Job(
        "check",
        files or [],
        fmt,
        as_json,
        sets=sets,
        quiet=quiet,
        no_color=no_color,
        debug=debug,
        timeout=timeout,
        max_memory=max_memory,
    )
    job.ascii, job.fragment = ascii, fragment
    _finish(job)


def register(app: typer.Typer) -> None:
    app.command(epilog=EPILOG)(check)
