"""The command line: parse options, call the core, pick a renderer, write.

The shell holds no physics. Results go to stdout only once a file has been
fully worked out (nothing is half-written); errors, warnings, notes and the
progress spinner go to stderr. Heavy modules (sympy, numpy) are imported
inside the commands, so ``vibcalc --help`` starts fast.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from enum import Enum
from typing import Annotated, Optional, TextIO

import typer

from vibcalc import __version__
from vibcalc.errors import ExitCode, VibcalcError

EXIT_CODES_HELP = "Exit codes: 0 success, 1 a problem in the input or the physics, 2 wrong usage."

app = typer.Typer(
    name="vibcalc",
    help=(
        "A calculator for mechanical vibrations: from a text description of a system "
        "to Lagrange's equations, the equilibrium and the natural frequencies, with "
        "the working shown.\n\n" + EXIT_CODES_HELP
    ),
    epilog="Start with: vibcalc examples pulley > my.txt; vibcalc freq my.txt",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"]},
)


class Format(str, Enum):
    table = "table"
    plain = "plain"
    tsv = "tsv"
    json = "json"
    markdown = "markdown"
    latex = "latex"


class Unit(str, Enum):
    rad_s = "rad/s"
    hz = "hz"
    rpm = "rpm"


# ---- the environment (swapped by tests) ----------------------------------------------


@dataclass
class Environment:
    stdin: TextIO
    stdout: TextIO
    stderr: TextIO
    stdout_isatty: bool
    stderr_isatty: bool
    color: bool  # colour allowed at all (NO_COLOR, TERM=dumb, --no-color)
    stdin_isatty: bool = False

    @classmethod
    def from_system(cls, no_color: bool = False) -> "Environment":
        def tty(stream) -> bool:
            try:
                return stream.isatty()
            except (AttributeError, ValueError):
                return False

        color = not (no_color or "NO_COLOR" in os.environ or os.environ.get("TERM") == "dumb")
        return cls(sys.stdin, sys.stdout, sys.stderr, tty(sys.stdout), tty(sys.stderr), color, tty(sys.stdin))

    def say(self, text: str) -> None:
        """Talk: warnings, notes, errors — to stderr."""
        self.stderr.write(text.rstrip("\n") + "\n")
        self.stderr.flush()


# ---- shared options ----------------------------------------------------------------------

FilesArg = Annotated[
    Optional[list[str]],
    typer.Argument(help="Problem files; '-' reads standard input.", show_default=False),
]
FormatOpt = Annotated[
    Optional[Format],
    typer.Option("--format", "-f", help="Output format [default: table on a terminal, plain otherwise]."),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Short for --format json (one object a line).")]
SetOpt = Annotated[
    Optional[list[str]],
    typer.Option("--set", "-s", help="Override a parameter's value: --set k=1200 (repeatable).", metavar="NAME=VALUE"),
]
AboutOpt = Annotated[
    Optional[list[str]],
    typer.Option("--about", "-a", help="Start the equilibrium search here: --about theta=pi (repeatable).",
                 metavar="COORD=VALUE"),
]
UnitOpt = Annotated[Unit, typer.Option("--unit", "-u", help="Frequency unit.")]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="Only the numbers: one frequency a line.")]
NoColorOpt = Annotated[bool, typer.Option("--no-color", help="No colour (NO_COLOR and TERM=dumb do the same).")]
DebugOpt = Annotated[bool, typer.Option("--debug", help="Show a traceback for internal errors.")]


def _assignments(texts: list[str] | None, option: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for text in texts or []:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise typer.BadParameter(f"expected NAME=VALUE, got '{text}'", param_hint=option)
        out[name] = value.strip()
    return out


@dataclass
class Job:
    command: str
    files: list[str]
    fmt: Format | None
    as_json: bool
    sets: list[str] | None = None
    about: list[str] | None = None
    unit: Unit = Unit.rad_s
    quiet: bool = False
    no_color: bool = False
    debug: bool = False
    show_steps: bool = False
    verify_options: dict | None = None


def _read(env: Environment, name: str) -> str:
    if name == "-":
        if env.stdin_isatty:
            env.say("vibcalc: reading a problem from standard input; end it with Ctrl-D "
                    "(or give a file: vibcalc examples lists some)")
        return env.stdin.read()
    from vibcalc.errors import Source

    where = Source(name, "")
    try:
        with open(name, encoding="utf-8") as handle:
            return handle.read()
    except FileNotFoundError:
        raise VibcalcError("no such file", hint="'vibcalc examples' lists the bundled problems",
                           source=where) from None
    except IsADirectoryError:
        raise VibcalcError("is a directory, not a problem file", source=where) from None
    except UnicodeDecodeError:
        raise VibcalcError("is not UTF-8 text", source=where) from None
    except OSError as exc:
        raise VibcalcError(exc.strerror or "cannot be read", source=where) from None


def _compute(job: Job, text: str, name: str, overrides: dict, about: dict):
    from vibcalc import report as core
    from vibcalc.lang.build import load

    problem = load(text, name, overrides, about)
    if job.command == "check":
        return core.check(problem)
    if job.command == "freq":
        return core.frequencies(problem)
    if job.command == "modes":
        return core.mode_shapes(problem)
    if job.command == "derive":
        return core.derivation(problem, show_steps=job.show_steps)
    if job.command == "verify":
        from vibcalc.verify import verification

        return verification(problem, **(job.verify_options or {}))
    raise AssertionError(job.command)


def run(job: Job, env: Environment | None = None) -> int:
    """Work through every file of a job; return the exit code."""
    import shutil

    from vibcalc.progress import delayed_spinner
    from vibcalc.render import RenderOptions, render

    env = env or Environment.from_system(job.no_color)
    fmt = Format.json if job.as_json else job.fmt
    if fmt is None:
        fmt = Format.table if env.stdout_isatty else Format.plain
    overrides = _assignments(job.sets, "--set")
    about = _assignments(job.about, "--about")
    options = RenderOptions(
        unit=job.unit.value,
        quiet=job.quiet,
        color=env.color and env.stdout_isatty and fmt == Format.table,
        width=shutil.get_terminal_size((100, 24)).columns if env.stdout_isatty else 100,
    )
    files = job.files or ["-"]
    failed = False
    for index, name in enumerate(files):
        try:
            text = _read(env, name)
            with delayed_spinner(env.stderr if env.stderr_isatty else None, f"working on {name}"):
                report = _compute(job, text, "<stdin>" if name == "-" else name, overrides, about)
            output = render(report, fmt.value, options)
        except VibcalcError as exc:
            env.say(exc.format())
            failed = True
            continue
        except KeyboardInterrupt:
            raise
        except Exception as exc:  # a bug in vibcalc, not in the input
            if job.debug:
                raise
            env.say(f"{name}: internal error: {type(exc).__name__}: {exc}\n  hint: run again with --debug for a traceback")
            failed = True
            continue
        if fmt == Format.table and len(files) > 1 and index > 0:
            env.stdout.write("\n")
        env.stdout.write(output)
        env.stdout.flush()
        for warning in report.warnings:
            env.say(warning.format())
        if fmt in (Format.table, Format.plain, Format.tsv) or job.quiet:
            for note in report.notes:
                env.say(f"{report.file}: note: {note}")
        if getattr(report, "passed", True) is False:
            failed = True
    return ExitCode.PROBLEM if failed else ExitCode.OK


def _finish(job: Job) -> None:
    try:
        code = run(job)
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted\n")
        raise typer.Exit(ExitCode.INTERRUPTED) from None
    raise typer.Exit(code)


# ---- commands ------------------------------------------------------------------------------


def _version(value: bool) -> None:
    if value:
        typer.echo(f"vibcalc {__version__}")
        raise typer.Exit()


@app.callback()
def main_callback(
    version: Annotated[
        bool, typer.Option("--version", "-V", callback=_version, is_eager=True, help="Show the version and exit.")
    ] = False,
) -> None:
    pass


@app.command(
    epilog="\b\nExamples:\n  vibcalc check problems/pulley.txt\n  cat my.txt | vibcalc check -\n"
    "  vibcalc check problems/*.txt --json",
)
def check(
    files: FilesArg = None,
    sets: SetOpt = None,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    quiet: QuietOpt = False,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Validate a problem file and summarise it: coordinates, parameters, elements, DOF."""
    _finish(Job("check", files or [], fmt, as_json, sets=sets, quiet=quiet, no_color=no_color, debug=debug))


def _modal_command(name: str, summary: str, examples: list[str]) -> None:
    """Register ``freq`` or ``modes``: the same options, different reports."""

    def command(
        files: FilesArg = None,
        sets: SetOpt = None,
        about: AboutOpt = None,
        unit: UnitOpt = Unit.rad_s,
        quiet: QuietOpt = False,
        fmt: FormatOpt = None,
        as_json: JsonOpt = False,
        no_color: NoColorOpt = False,
        debug: DebugOpt = False,
    ) -> None:
        _finish(Job(name, files or [], fmt, as_json, sets, about, unit, quiet, no_color, debug))

    command.__doc__ = summary
    epilog = "\b\nExamples:\n" + "".join(f"  {line}\n" for line in examples)
    app.command(name=name, epilog=epilog.rstrip("\n"))(command)


_modal_command(
    "freq",
    "Natural frequencies about the equilibrium: closed form where one exists, numbers always.",
    ["vibcalc freq problems/pulley.txt", "vibcalc freq problems/pulley.txt --set k=1200 -q",
     "vibcalc freq problems/*.txt --json | jq .modes[0].omega_rad_s"],
)
_modal_command(
    "modes",
    "Mode shapes (largest component 1, and mass-normalised) with the frequencies.",
    ["vibcalc modes problems/double-pendulum.txt", "vibcalc modes problems/three-mass-chain.txt --format tsv"],
)


@app.command(
    epilog="\b\nExamples:\n  vibcalc derive problems/spring-pendulum.txt\n"
    "  cat problems/pulley.txt | vibcalc derive --show-steps\n"
    "  vibcalc derive problems/pulley.txt --show-steps --format latex > working.tex",
)
def derive(
    files: FilesArg = None,
    show_steps: Annotated[bool, typer.Option("--show-steps", help="The whole working, step by step.")] = False,
    sets: SetOpt = None,
    about: AboutOpt = None,
    unit: UnitOpt = Unit.rad_s,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Lagrange's equations of motion; with --show-steps the working from T and V to ω.

    With no FILE, reads the problem from standard input.
    """
    _finish(Job("derive", files or [], fmt, as_json, sets, about, unit, False, no_color, debug, show_steps))


@app.command(
    epilog="\b\nExamples:\n  vibcalc verify problems/double-pendulum.txt\n"
    "  vibcalc verify problems/spring-pendulum.txt --set m=1 --set k=100 --set l0=0.5 --set g=9.81",
)
def verify(
    files: FilesArg = None,
    sets: SetOpt = None,
    about: AboutOpt = None,
    amplitude: Annotated[float, typer.Option(help="Initial displacement along each mode, relative to the "
                                                  "system's size (or in radians for angles).")] = 1e-3,
    periods: Annotated[float, typer.Option(help="How many periods of each mode to simulate.")] = 20.0,
    tolerance: Annotated[float, typer.Option(help="Largest relative error that passes.")] = 1e-3,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
) -> None:
    """Check each predicted mode by integrating the full nonlinear equations of motion.

    Exits 1 if any mode's simulated frequency (or damping) disagrees beyond the tolerance.
    """
    job = Job("verify", files or [], fmt, as_json, sets, about, Unit.rad_s, False, no_color, debug)
    job.verify_options = {"amplitude": amplitude, "periods": periods, "tolerance": tolerance}
    _finish(job)


@app.command(
    epilog="\b\nExamples:\n  vibcalc examples\n  vibcalc examples pulley > my.txt",
)
def examples(
    name: Annotated[Optional[str], typer.Argument(help="A bundled problem to print.", show_default=False)] = None,
) -> None:
    """List the bundled example problems, or print one to start from."""
    from vibcalc.examples import bundled, find

    env = Environment.from_system()
    if name is None:
        rows = bundled()
        width = max((len(p.stem) for p, _ in rows), default=0)
        for path, title in rows:
            env.stdout.write(f"{path.stem:<{width}}  {title}\n")
        return
    path = find(name)
    if path is None:
        import difflib

        names = [p.stem for p, _ in bundled()]
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.4)
        env.say(f"error: no bundled problem '{name}'" + (f"\n  hint: did you mean '{close[0]}'?" if close else
                "\n  hint: 'vibcalc examples' lists them"))
        raise typer.Exit(ExitCode.PROBLEM)
    env.stdout.write(path.read_text(encoding="utf-8"))


class Topic(str, Enum):
    format = "format"
    json = "json"


@app.command(
    epilog="\b\nExamples:\n  vibcalc docs format\n  vibcalc docs json | less\n  vibcalc docs format --open",
)
def docs(
    topic: Annotated[Topic, typer.Argument(help="format: the problem language; json: the JSON schema.")],
    open_: Annotated[bool, typer.Option("--open", help="Open the reference in the default viewer instead.")] = False,
) -> None:
    """Print a bundled reference: the problem-file language or the JSON output."""
    from vibcalc.examples import reference

    env = Environment.from_system()
    path = reference(topic.value)
    if open_:
        if typer.launch(str(path)) != 0:
            env.say(f"{path}: error: could not open a viewer\n  hint: 'vibcalc docs {topic.value}' prints it")
            raise typer.Exit(ExitCode.PROBLEM)
        return
    env.stdout.write(path.read_text(encoding="utf-8"))


def main() -> None:
    """Entry point: a closed pipe or Ctrl-C ends quietly."""
    try:
        app()
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        sys.exit(ExitCode.OK)
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted\n")
        sys.exit(ExitCode.INTERRUPTED)
