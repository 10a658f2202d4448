"""``vibcalc freq`` and ``vibcalc modes``: one command shape, two reports."""

from __future__ import annotations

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
    QuietOpt,
    SetOpt,
    Unit,
    UnitOpt,
)
from vibcalc.cli.running import Job, _finish


def modal_command(app: typer.Typer, name: str, summary: str, examples: list[str]) -> None:
    """Register ``freq`` or ``modes``: the same options, different reports."""

    def command(
        files: FilesArg = None,
        sets: SetOpt = None,
        about: AboutOpt = None,
        unit: UnitOpt = Unit.rad_s,
        quiet: QuietOpt = False,
        fmt: FormatOpt = None,
        as_json: JsonOpt = False,
        timeout: TimeoutOpt = 60.0,
        max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
        no_color: NoColorOpt = False,
        debug: DebugOpt = False,
        ascii: AsciiOpt = False,
        fragment: FragmentOpt = False,
    ) -> None:
        job = Job(
            name,
            files or [],
            fmt,
            as_json,
            sets,
            about,
            unit,
            quiet,
            no_color,
            debug,
            timeout=timeout,
            max_memory=max_memory,
        )
        job.ascii, job.fragment = ascii, fragment
        _finish(job)

    command.__doc__ = summary
    epilog = "\b\nExamples:\n" + "".join(f"  {line}\n" for line in examples)
    app.command(name=name, epilog=epilog.rstrip("\n"))(command)


def register(app: typer.Typer) -> None:
    modal_command(
        app,
        "freq",
        "Natural frequencies about the equilibrium: closed form where one exists, numbers always.",
        [
            "vibcalc freq problems/pulley.txt",
            "vibcalc freq problems/pulley.txt --set k=1200 -q",
            "vibcalc freq problems/*.txt --json | jq .modes[0].omega_rad_s",
        ],
    )
    modal_command(
        app,
        "modes",
        "Mode shapes (largest component 1, and mass-normalised) with the frequencies.",
        ["vibcalc modes problems/double-pendulum.txt", "vibcalc modes problems/three-mass-chain.txt --format tsv"],
    )
