"""The command line: parse options, call the core, pick a renderer, write.

The shell holds no physics. Results go to stdout only once a file has been
fully worked out (nothing is half-written); errors, warnings, notes and the
progress spinner go to stderr. Heavy modules (sympy, numpy) are imported
inside the commands, so ``vibcalc --help`` starts fast.
"""

from __future__ import annotations

import math
import os
import sys
import warnings
from dataclasses import dataclass
from enum import Enum
from typing import Annotated, TextIO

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


class OutputError(Exception):
    """Standard output cannot take the result (closed, disk full, an I/O error)."""


def _isatty(stream) -> bool:
    try:
        return bool(stream is not None and stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def _ascii_form(char: str) -> str:
    """A stand-in for a character the output stream cannot encode."""
    import unicodedata

    if char in ASCII_FORMS:
        return ASCII_FORMS[char]
    name = unicodedata.name(char, "")
    if name.startswith("GREEK "):  # ω -> omega, Ω -> Omega
        word = name.split()[-1].lower()
        return word.capitalize() if "CAPITAL" in name else word
    if name.startswith("BOX DRAWINGS"):
        return (
            "-"
            if "HORIZONTAL" in name and "VERTICAL" not in name
            else ("|" if "VERTICAL" in name and "HORIZONTAL" not in name else "+")
        )
    if name.startswith("SUPERSCRIPT"):
        return "^" + unicodedata.normalize("NFKD", char)
    decomposed = unicodedata.normalize("NFKD", char)
    if decomposed != char:
        return "".join(_ascii_form(c) if ord(c) > 127 else c for c in decomposed)
    if unicodedata.combining(char):
        return ""
    return "?"


ASCII_FORMS = {
    "\u2212": "-",
    "\u2013": "-",
    "\u2014": "--",
    "\u00b7": "*",
    "\u22c5": "*",
    "\u00d7": "x",
    "\u221a": "sqrt",
    "\u2202": "d",
    "\u2248": "~",
    "\u2026": "...",
    "\u2264": "<=",
    "\u2265": ">=",
    "\u2260": "!=",
    "\u2192": "->",
    "\u00b1": "+/-",
    "\u221e": "inf",
    "\u2211": "sum",
    "\u0307": "'",
    "\u0308": "''",  # combining dots: time derivatives
    "\u1d40": "^T",
    "\u2207": "grad",
    "\u2032": "'",
    "\u2033": "''",
    "\u2018": "'",
    "\u2019": "'",
    "\u201c": '"',
    "\u201d": '"',
    "\u00a0": " ",
}


def _takes_unicode(stream) -> bool:
    """Whether the stream's encoding can write the working's symbols (ω, θ̇, ²)."""
    try:
        "ω̇²√".encode(getattr(stream, "encoding", None) or "utf-8")
    except (UnicodeEncodeError, LookupError):
        return False
    return True


def fit(text: str, stream, json: bool = False) -> str:
    """``text`` as the stream's encoding can take it: characters it cannot
    encode become ASCII forms (− -> -, ω -> omega, θ̇ -> theta'), never an error.
    In JSON (``json=True``) they become ``\\uXXXX`` escapes, which read back the same."""
    encoding = getattr(stream, "encoding", None) or "utf-8"
    try:
        text.encode(encoding)
        return text
    except UnicodeEncodeError:
        pass
    except LookupError:
        encoding = "ascii"

    def takes(char: str) -> bool:
        try:
            char.encode(encoding)
            return True
        except UnicodeEncodeError:
            return False

    out = []
    for char in text:
        if takes(char):
            out.append(char)
        elif json:  # non-ASCII appears only inside JSON strings, where escapes are exact
            code = ord(char)
            if code > 0xFFFF:
                code -= 0x10000
                out.append(f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}")
            else:
                out.append(f"\\u{code:04x}")
        else:
            form = _ascii_form(char)
            out.append(form if takes(form) else "?")
    return "".join(out)


@dataclass
class Environment:
    """Where vibcalc reads and writes, and what it may assume about the terminal.

    The CLI takes everything from here (never from ``sys`` directly), so tests
    swap in a fake terminal: streams, TTY flags, colour and width.
    """

    stdin: TextIO | None
    stdout: TextIO | None
    stderr: TextIO | None
    stdout_isatty: bool
    stderr_isatty: bool
    color: bool  # colour allowed at all (NO_COLOR, TERM=dumb, --no-color)
    stdin_isatty: bool = False
    width: int = 100  # columns for tables (the terminal's, on a terminal)
    system: bool = False  # the process's own streams (file descriptors 0, 1, 2)

    @classmethod
    def from_system(cls, no_color: bool = False) -> Environment:
        import shutil

        color = not (no_color or "NO_COLOR" in os.environ or os.environ.get("TERM") == "dumb")
        stdout_isatty = _isatty(sys.stdout)
        width = shutil.get_terminal_size((100, 24)).columns if stdout_isatty else 100
        return cls(
            sys.stdin,
            sys.stdout,
            sys.stderr,
            stdout_isatty,
            _isatty(sys.stderr),
            color,
            _isatty(sys.stdin),
            width,
            system=True,
        )

    def without_color(self) -> Environment:
        from dataclasses import replace

        return replace(self, color=False)

    @property
    def spinner(self) -> bool:
        """A progress spinner only on a terminal's stderr, and never without colour
        (NO_COLOR, --no-color, TERM=dumb): a notebook cell or a log gets no frames."""
        return self.stderr_isatty and self.color and self.stderr is not None

    def write(self, text: str, json: bool = False) -> None:
        """Data: results, to stdout. A closed pipe raises BrokenPipeError (the
        caller ends quietly); any other failure raises :class:`OutputError`."""
        if self.stdout is None:
            raise OutputError("standard output is closed")
        try:
            self.stdout.write(fit(text, self.stdout, json=json))
            self.stdout.flush()
        except BrokenPipeError:
            raise
        except (OSError, ValueError) as exc:  # ValueError: write to a closed file
            raise OutputError(getattr(exc, "strerror", None) or str(exc)) from None

    def say(self, text: str) -> None:
        """Talk: warnings, notes, errors — to stderr (dropped if stderr is gone)."""
        if self.stderr is None:
            return
        try:
            self.stderr.write(fit(text.rstrip("\n") + "\n", self.stderr))
            self.stderr.flush()
        except (OSError, ValueError):
            pass

    def discard_stdout(self) -> None:
        """After a failed write: point the process's stdout at /dev/null, so that
        Python's final flush of what is still buffered cannot fail again."""
        if not self.system:
            return
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)
        except OSError:
            pass


_ENVIRONMENT: Environment | None = None  # set by main(env=...) in tests


def environment(no_color: bool = False) -> Environment:
    """The environment of this run: the one handed to :func:`main`, else the system's."""
    env = _ENVIRONMENT or Environment.from_system()
    return env.without_color() if no_color else env


# ---- shared options ----------------------------------------------------------------------

FilesArg = Annotated[
    list[str] | None,
    typer.Argument(help="Problem files; '-' reads standard input.", show_default=False),
]
FormatOpt = Annotated[
    Format | None,
    typer.Option("--format", "-f", help="Output format [default: table on a terminal, plain otherwise]."),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Short for --format json (one object a line).")]
SetOpt = Annotated[
    list[str] | None,
    typer.Option("--set", "-s", help="Override a parameter's value: --set k=1200 (repeatable).", metavar="NAME=VALUE"),
]
AboutOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--about", "-a", help="Start the equilibrium search here: --about theta=pi (repeatable).", metavar="COORD=VALUE"
    ),
]
UnitOpt = Annotated[Unit, typer.Option("--unit", "-u", help="Frequency unit.")]
QuietOpt = Annotated[
    bool,
    typer.Option(
        "--quiet",
        "-q",
        help="Only the numbers: one frequency a line. An unstable mode (ω² = −s²) prints −s, its growth "
        "rate negated, so every line is a number; a mode without a number prints nan.",
    ),
]
NoColorOpt = Annotated[bool, typer.Option("--no-color", help="No colour (NO_COLOR and TERM=dumb do the same).")]
DebugOpt = Annotated[bool, typer.Option("--debug", help="Show a traceback for internal errors.")]
AsciiOpt = Annotated[bool, typer.Option("--ascii", help="Plain output in pure ASCII (x'**2, theta), not Unicode.")]
FragmentOpt = Annotated[
    bool, typer.Option("--fragment", help="LaTeX: the body only (needs amsmath), not a complete document.")
]

MAX_TIMEOUT = 86400.0


def _timeout(value: float) -> float:
    if not (math.isfinite(value) and 0 < value <= MAX_TIMEOUT):
        raise typer.BadParameter(f"must be a number of seconds above 0 and at most {MAX_TIMEOUT:g}, got {value}")
    return value


TimeoutOpt = Annotated[
    float,
    typer.Option(
        "--timeout",
        metavar="SECONDS",
        callback=_timeout,
        help="The run's deadline: symbolic work that passes its share goes on numerically, and a "
        "run that cannot finish in time stops with an error saying which step was too big.",
    ),
]

# The run's address space, in MiB (RLIMIT_AS where the system has it): vibcalc with sympy, numpy and
# scipy loaded takes ~350 MiB, the largest analyses that finish within the default deadline well under
# 1 GiB; a runaway simplify (a 15-link symbolic pendulum reached 2.15 GB) stops at 4 GiB with a clean
# error, before the machine swaps or the OOM killer ends the process.
DEFAULT_MAX_MEMORY = 4096
MIN_MAX_MEMORY = 512  # below this the imports themselves do not fit


def _max_memory(value: int) -> int:
    if value != 0 and value < MIN_MAX_MEMORY:
        raise typer.BadParameter(f"must be 0 (no limit) or at least {MIN_MAX_MEMORY} MiB, got {value}")
    return value


MaxMemoryOpt = Annotated[
    int,
    typer.Option(
        "--max-memory",
        metavar="MIB",
        callback=_max_memory,
        help=f"The run's memory limit in MiB (address space; 0: none). An analysis that needs more stops "
        f"with an 'out of memory' error [E303]. Default {DEFAULT_MAX_MEMORY}.",
    ),
]


def _limit_memory(mebibytes: int):
    """Lower the soft address-space limit to ``mebibytes`` for this run; return a function that
    restores the previous limit (does nothing where ``resource`` or RLIMIT_AS is missing)."""
    try:
        import resource

        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, AttributeError, OSError, ValueError):
        return lambda: None
    new = mebibytes * 1024**2
    if mebibytes == 0 or (hard != resource.RLIM_INFINITY and hard < new):
        new = hard
    if soft != resource.RLIM_INFINITY and soft <= new:
        return lambda: None  # a tighter limit set by the caller stays
    try:
        resource.setrlimit(resource.RLIMIT_AS, (new, hard))
    except (ValueError, OSError):
        return lambda: None
    return lambda: resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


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
    timeout: float = 60.0
    max_memory: int = DEFAULT_MAX_MEMORY
    ascii: bool = False
    fragment: bool = False


def _read(env: Environment, name: str) -> str:
    """The text of a problem file, or of standard input for '-'.

    Both reads go through ``lang.reading.read_bounded``: at most 10 MB, UTF-8, no NUL bytes.
    """
    from vibcalc.errors import ParseError, Source
    from vibcalc.lang.reading import read_bounded

    where = Source("<stdin>" if name == "-" else name, "")
    if name == "-":
        if env.stdin is None:
            raise ParseError("standard input is closed", hint="give a problem file", source=where, code="E109")
        if env.stdin_isatty:
            env.say(
                "vibcalc: reading a problem from standard input; end it with Ctrl-D "
                "(or give a file: vibcalc examples lists some)"
            )
        try:
            # the bytes, decoded as UTF-8 like a file: not in the locale's or
            # PYTHONIOENCODING's encoding, which is for the terminal
            return read_bounded(env.stdin, "-")
        except OSError as exc:
            raise ParseError(exc.strerror or "cannot be read", source=where, code="E109") from None
    try:
        with open(name, "rb") as handle:
            return read_bounded(handle, name)
    except FileNotFoundError:
        raise ParseError(
            "no such file", hint="'vibcalc examples' lists the bundled problems", source=where, code="E109"
        ) from None
    except IsADirectoryError:
        raise ParseError("is a directory, not a problem file", source=where, code="E109") from None
    except OSError as exc:
        raise ParseError(exc.strerror or "cannot be read", source=where, code="E109") from None


def _compute(job: Job, text: str, name: str, overrides: dict, about: dict):
    from vibcalc import report as core
    from vibcalc.lang.build import load

    problem = load(text, name, overrides, about)
    timeout = job.timeout
    if job.command == "check":
        return core.check(problem, timeout=timeout)
    if job.command == "freq":
        return core.frequencies(problem, timeout=timeout)
    if job.command == "modes":
        return core.mode_shapes(problem, timeout=timeout)
    if job.command == "derive":
        return core.derivation(problem, show_steps=job.show_steps, timeout=timeout)
    if job.command == "verify":
        from vibcalc.verify import verification

        return verification(problem, timeout=timeout, **(job.verify_options or {}))
    raise AssertionError(job.command)


def run(job: Job, env: Environment | None = None) -> int:
    """Work through every file of a job; return the exit code.

    Raises BrokenPipeError when the reader of stdout has gone, and
    :class:`OutputError` when stdout cannot take the result.
    """
    from vibcalc.render import RenderOptions

    env = env or environment()
    if job.no_color:
        env = env.without_color()
    fmt = Format.json if job.as_json else job.fmt
    if fmt is None:
        fmt = Format.table if env.stdout_isatty else Format.plain
    overrides = _assignments(job.sets, "--set")
    about = _assignments(job.about, "--about")
    options = RenderOptions(
        unit=job.unit.value,
        quiet=job.quiet,
        color=env.color and env.stdout_isatty and fmt == Format.table,
        width=env.width,
        ascii=job.ascii or not _takes_unicode(env.stdout),
        fragment=job.fragment,
    )
    files = job.files or ["-"]
    restore = _limit_memory(job.max_memory)
    try:
        return _run_files(job, env, files, fmt, options, overrides, about)
    finally:
        restore()


def _run_files(job: Job, env: Environment, files, fmt, options, overrides, about) -> int:
    from vibcalc.errors import OUT_OF_MEMORY, PhysicsError, Source, UsageError
    from vibcalc.progress import delayed_spinner
    from vibcalc.render import render

    failed = usage = False
    for index, name in enumerate(files):
        shown = "<stdin>" if name == "-" else name
        text = ""
        try:
            text = _read(env, name)
            with delayed_spinner(env.stderr if env.spinner else None, f"working on {shown}"), warnings.catch_warnings():
                # numpy's RuntimeWarnings (overflow, invalid value) from lambdified code are not for people:
                # a bad number ends as a clean error or a note, never as a source line on stderr
                warnings.simplefilter("ignore", RuntimeWarning)
                report = _compute(job, text, shown, overrides, about)
            output = render(report, fmt.value, options)
        except VibcalcError as exc:
            if exc.code is None:  # the core's plain errors are physics errors (E3xx) until they say which
                exc.code = "E300"
            env.say(exc.with_source(Source(shown, text)).format())  # every error names its file
            failed = True
            usage = usage or isinstance(exc, UsageError)
            continue
        except KeyboardInterrupt:
            raise
        except MemoryError:
            limit = f" of {job.max_memory} MiB" if job.max_memory else ""
            error = PhysicsError(
                f"out of memory: the analysis needed more than the run's limit{limit}",
                hint="give the parameters values (numbers need far less memory), analyse fewer degrees "
                "of freedom, or raise --max-memory",
                code=OUT_OF_MEMORY,
            )
            env.say(error.with_source(Source(shown, text)).format())
            failed = True
            continue
        except Exception as exc:  # a bug in vibcalc, not in the input
            if job.debug:
                raise
            env.say(
                f"{shown}: internal error: {type(exc).__name__}: {exc}\n  hint: run again with --debug for a traceback"
            )
            failed = True
            continue
        if fmt == Format.table and len(files) > 1 and index > 0:
            output = "\n" + output
        env.write(output, json=fmt == Format.json)
        for warning in report.warnings:
            env.say(warning.with_source(Source(shown, text)).format())
        if fmt in (Format.table, Format.plain, Format.tsv) or job.quiet:
            for note in report.notes:
                env.say(f"{report.file}: note: {note}")
        if getattr(report, "passed", True) is False:
            failed = True
    if usage:  # a wrong --set/--about name is wrong usage, whatever else the batch did
        return ExitCode.USAGE
    return ExitCode.PROBLEM if failed else ExitCode.OK


def _writing(env: Environment, produce) -> None:
    """Run ``produce()`` (which writes to ``env``) and end the command by the
    output's fate: a closed pipe ends quietly with 0, a failed write is an error (1)."""
    try:
        code = produce()
    except BrokenPipeError:
        env.discard_stdout()
        raise typer.Exit(ExitCode.OK) from None
    except OutputError as exc:
        env.discard_stdout()
        env.say(f"error: cannot write the output: {exc}")
        raise typer.Exit(ExitCode.PROBLEM) from None
    except KeyboardInterrupt:
        env.say("\ninterrupted")
        raise typer.Exit(ExitCode.INTERRUPTED) from None
    raise typer.Exit(code or ExitCode.OK)


def _finish(job: Job) -> None:
    env = environment()
    _writing(env, lambda: run(job, env))


# ---- commands ------------------------------------------------------------------------------


def _version(value: bool) -> None:
    if value:
        env = environment()
        _writing(env, lambda: env.write(f"vibcalc {__version__}\n"))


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


_modal_command(
    "freq",
    "Natural frequencies about the equilibrium: closed form where one exists, numbers always.",
    [
        "vibcalc freq problems/pulley.txt",
        "vibcalc freq problems/pulley.txt --set k=1200 -q",
        "vibcalc freq problems/*.txt --json | jq .modes[0].omega_rad_s",
    ],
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


MIN_PERIODS, MAX_PERIODS = 2.0, 200.0


def _finite(value: float) -> float:
    if not math.isfinite(value):
        raise typer.BadParameter(f"must be a finite number, got {value}")
    return value


def _amplitude(value: float) -> float:
    if _finite(value) <= 0:
        raise typer.BadParameter(f"must be above 0, got {value:g}")
    return value


def _periods(value: float) -> float:
    if not MIN_PERIODS <= _finite(value) <= MAX_PERIODS:
        raise typer.BadParameter(f"must be from {MIN_PERIODS:g} to {MAX_PERIODS:g}, got {value:g}")
    return value


def _tolerance(value: float) -> float:
    if not 0 < _finite(value) < 1:
        raise typer.BadParameter(f"must be above 0 and below 1, got {value:g}")
    return value


@app.command(
    epilog="\b\nExamples:\n  vibcalc verify problems/double-pendulum.txt\n"
    "  vibcalc verify problems/spring-pendulum.txt --set m=1 --set k=100 --set l0=0.5 --set g=9.81",
)
def verify(
    files: FilesArg = None,
    sets: SetOpt = None,
    about: AboutOpt = None,
    amplitude: Annotated[
        float,
        typer.Option(
            callback=_amplitude,
            help="Initial displacement along each mode, "
            "relative to the system's size (or in radians for angles); above 0.",
        ),
    ] = 1e-3,
    periods: Annotated[
        float,
        typer.Option(
            callback=_periods,
            help=f"How many periods of each mode to simulate, "
            f"{MIN_PERIODS:g} to {MAX_PERIODS:g}: the frequency is timed between "
            "zero crossings, and more periods cost run time, not accuracy.",
        ),
    ] = 20.0,
    tolerance: Annotated[
        float, typer.Option(callback=_tolerance, help="Largest relative error that passes, above 0 and below 1.")
    ] = 1e-3,
    fmt: FormatOpt = None,
    as_json: JsonOpt = False,
    timeout: TimeoutOpt = 60.0,
    max_memory: MaxMemoryOpt = DEFAULT_MAX_MEMORY,
    no_color: NoColorOpt = False,
    debug: DebugOpt = False,
    ascii: AsciiOpt = False,
    fragment: FragmentOpt = False,
) -> None:
    """Check each predicted mode by integrating the full nonlinear equations of motion.

    Exits 1 if any mode's simulated frequency (or damping) disagrees beyond the tolerance.
    """
    job = Job(
        "verify",
        files or [],
        fmt,
        as_json,
        sets,
        about,
        Unit.rad_s,
        False,
        no_color,
        debug,
        timeout=timeout,
        max_memory=max_memory,
    )
    job.ascii, job.fragment = ascii, fragment
    job.verify_options = {"amplitude": amplitude, "periods": periods, "tolerance": tolerance}
    _finish(job)


@app.command(
    epilog="\b\nExamples:\n  vibcalc examples\n  vibcalc examples pulley > my.txt",
)
def examples(
    name: Annotated[str | None, typer.Argument(help="A bundled problem to print.", show_default=False)] = None,
) -> None:
    """List the bundled example problems, or print one to start from."""
    from vibcalc.examples import bundled, find

    env = environment()
    if name is None:
        rows = bundled()
        width = max((len(p.stem) for p, _ in rows), default=0)
        _writing(env, lambda: env.write("".join(f"{path.stem:<{width}}  {title}\n" for path, title in rows)))
        return
    path = find(name)
    if path is None:
        import difflib

        names = [p.stem for p, _ in bundled()]
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.4)
        env.say(
            f"error: no bundled problem '{name}'"
            + (f"\n  hint: did you mean '{close[0]}'?" if close else "\n  hint: 'vibcalc examples' lists them")
        )
        raise typer.Exit(ExitCode.PROBLEM)
    _writing(env, lambda: env.write(path.read_text(encoding="utf-8")))


class Topic(str, Enum):
    language = "format"  # not `format`: that name is str.format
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

    env = environment()
    path = reference(topic.value)
    if open_:
        if typer.launch(str(path)) != 0:
            env.say(f"{path}: error: could not open a viewer\n  hint: 'vibcalc docs {topic.value}' prints it")
            raise typer.Exit(ExitCode.PROBLEM)
        return
    _writing(env, lambda: env.write(path.read_text(encoding="utf-8")))


def main(argv: list[str] | None = None, env: Environment | None = None) -> int:
    """Run the command line on ``argv`` (default: the process's) and return the exit code.

    ``env`` replaces the system's streams and terminal (tests pass a fake one).
    A closed pipe ends quietly with 0 and Ctrl-C with 130; the console script
    (``vibcalc.__main__``) installs the Ctrl-C handler before anything is imported.
    """
    global _ENVIRONMENT
    previous, _ENVIRONMENT = _ENVIRONMENT, env
    try:
        app(args=argv, prog_name="vibcalc", standalone_mode=True)
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else ExitCode.PROBLEM)
    except BrokenPipeError:
        (env or Environment.from_system()).discard_stdout()
        return ExitCode.OK
    except KeyboardInterrupt:
        (env or Environment.from_system()).say("\ninterrupted")
        return ExitCode.INTERRUPTED
    finally:
        _ENVIRONMENT = previous
    return ExitCode.OK
