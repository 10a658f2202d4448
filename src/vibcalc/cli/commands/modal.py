"""``vibcalc freq`` and ``vibcalc modes``: one command shape, two reports."""

from __future__ import annotations

import inspect
from pathlib import Path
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
    ModesOpt,
    NoColorOpt,
    QuietOpt,
    SetOpt,
    Unit,
    UnitOpt,
)
from vibcalc.cli.plotting import PlotOpt, check_batch
from vibcalc.cli.running import Job, _finish

EXPORT_SUFFIXES = (".npz", ".mat", ".csv", ".json")  # render/export.py's (not imported: --help stays light)


def _export_path(value: str | None) -> str | None:
    if value is not None and Path(value).suffix.lower() not in EXPORT_SUFFIXES:
        raise typer.BadParameter(f"{value!r}: the file must end in " + ", ".join(EXPORT_SUFFIXES))
    return value


ExportOpt = Annotated[
    str | None,
    typer.Option(
        "--export",
        callback=_export_path,
        metavar="FILE",
        help="Also write M, C, G, K, the state matrix A (and B for a harmonic force), the coordinates and the "
        "equilibrium as numbers to FILE: .npz (numpy), .mat (MATLAB/Octave), .csv or .json. One problem file.",
        show_default=False,
    ),
]


ExpectOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--expect",
        help="Check my answer: a natural frequency [rad/s] in the problem language, "
        "--expect 'sqrt(k/(m + I_c/a^2))' or --expect 14.14 (repeat once a mode, any order). "
        "Exit 0 if every answer is right, 1 if any is wrong or cannot be decided.",
        metavar="EXPR",
        show_default=False,
    ),
]
ExpectTOpt = Annotated[
    str | None,
    typer.Option(
        "--expect-T",
        help="Check my kinetic energy T (x' for a velocity); the verdict names the first step that differs.",
        metavar="EXPR",
        show_default=False,
    ),
]
ExpectVOpt = Annotated[
    str | None,
    typer.Option(
        "--expect-V", help="Check my potential energy V (up to a constant).", metavar="EXPR", show_default=False
    ),
]


def modal_command(app: typer.Typer, name: str, summary: str, examples: list[str]) -> None:
    """Register ``freq`` or ``modes``: the same options, different reports (``freq`` also checks
    answers, ``modes`` also draws)."""

    def command(
        files: FilesArg = None,
        sets: SetOpt = None,
        about: AboutOpt = None,
        unit: UnitOpt = Unit.rad_s,
        quiet: QuietOpt = False,
        modes: ModesOpt = None,
        fmt: FormatOpt = None,
        as_json: JsonOpt = False,
        timeout: TimeoutOpt = 60.0,
        max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
        no_color: NoColorOpt = False,
        debug: DebugOpt = False,
        ascii: AsciiOpt = False,
        fragment: FragmentOpt = False,
        export: ExportOpt = None,
        plot: PlotOpt = None,
        expect: ExpectOpt = None,
        expect_t: ExpectTOpt = None,
        expect_v: ExpectVOpt = None,
    ) -> None:
        if export is not None and len(files or []) > 1:
            raise typer.BadParameter("--export writes one problem's matrices: give one file", param_hint="--export")
        check_batch(plot, files or [])
        if modes is not None and (expect or expect_t is not None or expect_v is not None):
            raise typer.BadParameter(
                "--expect checks an answer against every mode: leave out --modes", param_hint="--modes"
            )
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
        job.ascii, job.fragment, job.plot = ascii, fragment, plot
        job.export = export
        job.modes = modes
        if expect or expect_t is not None or expect_v is not None:
            job.expect = {"expect": list(expect or []), "expect_t": expect_t, "expect_v": expect_v}
        _finish(job)

    # freq checks answers, modes draws: each command shows only its own options
    hidden = {"plot"} if name == "freq" else {"expect", "expect_t", "expect_v"}
    parameters = list(inspect.signature(command, eval_str=True).parameters.values())
    command.__signature__ = inspect.Signature([p for p in parameters if p.name not in hidden])  # type: ignore[attr-defined]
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
            "vibcalc freq problems/quarter-car.txt --export quarter-car.npz",
            "vibcalc freq problems/pulley.txt --expect 'sqrt(k/(m + I_c/a^2))'",
            "vibcalc freq problems/n-link-pendulum.txt --modes 3",
            "vibcalc freq problems/spring-pendulum.txt --expect 'sqrt(k/m)' --expect 'sqrt(g/l0)'",
        ],
    )
    modal_command(
        app,
        "modes",
        "Mode shapes (largest component 1, and mass-normalised) with the frequencies.",
        ["vibcalc modes problems/double-pendulum.txt", "vibcalc modes problems/three-mass-chain.txt --format tsv"],
    )
