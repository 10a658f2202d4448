"""Running a command: read each file, compute its answer (:mod:`vibcalc.answers`), render it, write it.

Results go to stdout only once a file has been fully worked out (nothing is half-written); errors,
warnings, notes and the progress spinner go to stderr.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import field
from typing import Any

import typer

from vibcalc.cli.backstop import hard_stop
from vibcalc.cli.environment import Environment, OutputError, ascii_text, environment, takes_unicode
from vibcalc.cli.limits import DEFAULT_MAX_MEMORY, limit_memory
from vibcalc.cli.options import Format, Unit
from vibcalc.errors import ExitCode, VibcalcError, WriteError, codes
from vibcalc.records import frozen_record, record


def _assignments(texts: list[str] | None, option: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for text in [part for given in texts or [] for part in _comma_form(given)]:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name or not value.strip():
            raise typer.BadParameter(f"expected NAME=VALUE, got '{text}'", param_hint=option)
        out[name] = value.strip()
    return out


def _comma_form(text: str) -> list[str]:
    """``q1=pi,q2=pi`` as ``q1=pi`` and ``q2=pi``, the comma form of a file's 'about' line; a comma inside
    brackets, or one not followed by NAME=, stays in the value (``atan2(0, -1)``)."""
    import re

    parts, depth, start = [], 0, 0
    for i, char in enumerate(text):
        depth += char in "([{"
        depth -= char in ")]}"
        if char == "," and depth == 0 and re.match(r"\s*[A-Za-z_][A-Za-z0-9_]*\s*=", text[i + 1 :]):
            parts.append(text[start:i])
            start = i + 1
    return [*parts, text[start:]]


@record
class Job:
    """One run of a command: the shared options (cli/command.py), what computes a file's answer, and the
    state of the file being worked on."""

    command: str
    files: list[str] = field(default_factory=list)
    fmt: Format | None = None
    as_json: bool = False
    sets: list[str] | None = None
    about: list[str] | None = None
    unit: Unit = Unit.rad_s
    quiet: bool = False
    no_color: bool = False
    debug: bool = False
    timeout: float = 60.0
    max_memory: int = DEFAULT_MAX_MEMORY
    ascii: bool = False
    fragment: bool = False
    plot: str | None = None  # --plot TARGET (cli/plotting.py)
    export: str | None = None  # freq/modes --export PATH: the linear system written there
    compute: Compute | None = None  # the command's work on one file
    # the numeric route (freq -q, vibcalc.numeric.freq): the file's answer without sympy, or None (compute answers)
    numeric: Compute | None = None
    figure: Any = None  # the picture of the file being run, when --plot or the HTML page asks for one
    animate: str | None = None  # modes --animate FILE.svg: the moving modes written there
    animation: Any = None  # the moving picture of the file being run (--animate, the HTML page)
    progress: Any = None  # simulate, sweep: update(fraction) of the progress bar
    bar: str | None = None  # the progress bar's words ("simulating"), for a command that shows one
    deadline: Any = None  # the Deadline of the file being worked on: its parse, answer and rendering

    def pictured(self) -> bool:
        """Whether the command builds its picture (``figure``): --plot asks for one, and so does the HTML page."""
        return self.plot is not None or self.page()

    def page(self) -> bool:
        """Whether the output is the HTML page (which shows the pictures, ``animation`` before ``figure``)."""
        return self.fmt == Format.html and not self.as_json and not self.quiet


def picture(job: Job, build: Callable[[], Any], asked: bool) -> Any:
    """The picture ``build()`` makes, when ``asked`` (a file or the terminal: its error is the run's) or for the
    HTML page (which shows why instead: a :class:`~vibcalc.figure.Absent`); None when nothing wants one."""
    if asked:
        return build()
    if not job.page():
        return None
    try:
        return build()
    except VibcalcError as exc:
        from vibcalc.figure import Absent

        return Absent(exc.message)


@frozen_record
class ProblemInput:
    """A problem file's text as read, with the run's --set and --about."""

    text: str
    name: str
    overrides: dict
    about: dict
    program: Any = None  # the text's parse tree, where the numeric route parsed it already (:meth:`parsed`)

    def parsed(self) -> ProblemInput:
        """This input with its parse tree (``lang.syntax.parse``, as ``lang.build.load`` parses), or as it
        is where the text does not parse: :meth:`load` then reports the error, as ever."""
        from dataclasses import replace

        from vibcalc.errors import Source
        from vibcalc.lang.syntax import parse

        try:
            return replace(self, program=parse(Source(self.name, self.text.removeprefix("\ufeff"))))
        except VibcalcError:
            return self

    def load(self):
        """The problem (``lang.build.load``; ``lang.build.build`` of the parse tree where it is known)."""
        if self.program is None:
            from vibcalc.lang.build import load

            return load(self.text, self.name, self.overrides, self.about)
        from vibcalc.lang.build import build

        return build(self.program, self.overrides, self.about)


# A command's work on one file: its answer (it sets ``job.figure`` when ``job.plot`` asks for a picture).
Compute = Callable[[Job, ProblemInput], Any]


def _read(env: Environment, name: str, timeout: float) -> str:
    """The text of a problem file, or of standard input for '-'.

    Both reads go through ``lang.reading.read_bounded``: at most 10 MB, UTF-8, no NUL bytes. What can wait
    forever for a writer (a piped stdin, a FIFO, a device) waits at most the wall-time backstop of the run's
    ``--timeout`` (``lang.reading.read_in_time``); a terminal has a person at it, and a regular file never waits.
    """
    import os
    import stat

    from vibcalc.errors import ParseError, Source
    from vibcalc.lang.reading import read_bounded, read_in_time

    where = Source("<stdin>" if name == "-" else name, "")
    if name == "-":
        if env.stdin is None:
            raise ParseError(
                "standard input is closed", hint="give a problem file", source=where, code=codes.CANNOT_OPEN
            )
        if env.stdin_isatty:
            env.say(
                "vibcalc: reading a problem from standard input; end it with Ctrl-D "
                "(or give a file: vibcalc examples lists some)"
            )
        try:
            # the bytes, decoded as UTF-8 like a file: not in the locale's or
            # PYTHONIOENCODING's encoding, which is for the terminal
            stdin = env.stdin
            if env.stdin_isatty:
                return read_bounded(stdin, "-")
            return read_in_time(lambda: read_bounded(stdin, "-"), "-", timeout)
        except OSError as exc:
            raise ParseError(exc.strerror or "cannot be read", source=where, code=codes.CANNOT_OPEN) from None

    def read_file() -> str:
        with open(name, "rb") as handle:
            return read_bounded(handle, name)

    try:
        if stat.S_ISREG(os.stat(name).st_mode):
            return read_file()
        return read_in_time(read_file, name, timeout)
    except FileNotFoundError:
        raise ParseError(
            "no such file", hint="'vibcalc examples' lists the bundled problems", source=where, code=codes.CANNOT_OPEN
        ) from None
    except IsADirectoryError:
        raise ParseError("is a directory, not a problem file", source=where, code=codes.CANNOT_OPEN) from None
    except OSError as exc:
        raise ParseError(exc.strerror or "cannot be read", source=where, code=codes.CANNOT_OPEN) from None


# Called once, when the core (sympy, the language, the answers) has been imported: the console script
# (vibcalc.__main__) sets it to freeze the import-time objects out of the garbage collector.
ON_CORE_IMPORTED: Callable[[], None] | None = None


def _core_imported() -> None:
    global ON_CORE_IMPORTED
    hook, ON_CORE_IMPORTED = ON_CORE_IMPORTED, None
    if hook is not None:
        hook()


def _import_core(command: str) -> None:
    """The core (sympy, the language, the command's answer), imported before the hook below (the job's
    compute imports what else it needs): before a file's deadline starts, which times the work on the file,
    not the process's imports. Only the command's own answer module (``vibcalc.answers`` imports each on
    first use)."""
    from vibcalc import answers
    from vibcalc.lang import build  # noqa: F401

    answers.import_question(command)

    _core_imported()


def _compute(job: Job, text: str, name: str, overrides: dict, about: dict):
    """The answer of one file: the numeric route's where it gives one, else the job's own compute, once the
    core is imported."""
    given = ProblemInput(text, name, overrides, about)
    if job.numeric is not None:
        given = given.parsed()  # once: the numeric route reads the tree, the general route builds the same
        if (answer := job.numeric(job, given)) is not None:
            return answer
    _import_core(job.command)
    assert job.compute is not None, job.command
    return job.compute(job, given)


def _answered(job: Job, text: str, name: str, overrides: dict, about: dict, fmt, options) -> tuple[Any, str]:
    """The answer of one file and its rendering, all of it under the file's deadline (``job.deadline``):
    parsing, every stage of the answer and the writing out of big expressions stop with E301 when it
    passes, as any step does."""
    from vibcalc.render import render
    from vibcalc.runtime.expiry import in_time

    def answer_and_output() -> tuple[Any, str]:
        with job.deadline.step(f"the parse and set-up of vibcalc {job.command}"):  # the question names itself
            answer = _compute(job, text, name, overrides, about)
        pictures = tuple(p for p in (job.animation or job.figure,) if p is not None) if job.page() else ()
        with job.deadline.step("the writing out of the answer"):
            return answer, render(answer, fmt.value, options, pictures)

    return in_time(job.deadline, answer_and_output)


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
        ascii=job.ascii or not takes_unicode(env.stdout),
        fragment=job.fragment,
    )
    files = job.files or ["-"]
    if fmt == Format.html and not job.quiet and len(files) > 1:
        raise typer.BadParameter(
            f"one page for {len(files)} problem files: give one file (a page each)", param_hint="--format html"
        )
    restore = limit_memory(job.max_memory)
    try:
        return _run_files(job, env, files, fmt, options, overrides, about)
    finally:
        restore()


def _run_files(job: Job, env: Environment, files, fmt, options, overrides, about) -> int:
    from vibcalc.cli import plotting
    from vibcalc.errors import PhysicsError, Source
    from vibcalc.runtime.deadline import Deadline
    from vibcalc.runtime.progress import delayed_progress, delayed_spinner

    statuses: list[ExitCode] = []  # the exit status of each file that failed (errors/codes.py decides)
    for index, name in enumerate(files):
        shown = "<stdin>" if name == "-" else name
        text = ""
        try:
            text = _read(env, name, job.timeout)  # a FIFO waits for its writer: within the run's wall-time backstop
            if job.numeric is None:  # the numeric route imports the core only where it falls back
                _import_core(job.command)
            job.deadline = Deadline(job.timeout)  # the file's run: its parse, its answer and their rendering
            job.figure = job.animation = None
            stream = env.stderr if env.spinner else None
            # a simulation or a sweep shows a progress bar instead of the spinner (one live display at a time)
            barred = job.bar is not None
            bar = delayed_progress(stream, f"{job.bar} {shown}") if barred else nullcontext()
            spinner = delayed_spinner(None if barred else stream, f"working on {shown}")
            with (
                spinner,
                bar as update,
                warnings.catch_warnings(),
                hard_stop(env, job.deadline, Source(shown, text), lambda error: _say_error(env, error, fmt), statuses),
            ):
                # numpy's RuntimeWarnings (overflow, invalid value) from lambdified code are not for people:
                # a bad number ends as a clean error or a note, never as a source line on stderr
                warnings.simplefilter("ignore", RuntimeWarning)
                job.progress = update
                answer, output = _answered(job, text, shown, overrides, about, fmt, options)
            if job.export is not None:  # the file first: a failed export leaves stdout untouched
                from vibcalc.render.export import write_export

                written = write_export(answer.linear_system, job.export, answer.title, answer.file)
            plotting.draw_file(job.plot, job.figure)  # before the results: a failure leaves neither
            plotting.write_animation(job.animate, job.animation)
        except VibcalcError as exc:
            if exc.code is None:  # the core's plain errors are physics errors (E3xx) until they say which
                exc.code = codes.PHYSICS
            _say_error(env, exc.with_source(Source(shown, text)), fmt)  # every error names its file
            statuses.append(exc.exit_code)
            continue
        except KeyboardInterrupt:
            raise
        except MemoryError:
            limit = f" of {job.max_memory} MiB" if job.max_memory else ""
            error = PhysicsError(
                f"out of memory: the analysis needed more than the run's limit{limit}",
                hint="give the parameters values (numbers need far less memory), analyse fewer degrees "
                "of freedom, or raise --max-memory",
                code=codes.OUT_OF_MEMORY,
            )
            _say_error(env, error.with_source(Source(shown, text)), fmt)
            statuses.append(error.exit_code)
            continue
        except Exception as exc:  # a bug in vibcalc, not in the input
            if job.debug:
                raise
            env.say(
                f"{shown}: internal error: {type(exc).__name__}: {exc}\n  hint: run again with --debug for a traceback"
            )
            statuses.append(ExitCode.PROBLEM)
            continue
        if job.quiet and len(files) > 1:  # a batch's numbers, each file's under a line naming it
            output = quiet_marker(shown) + output
        elif fmt == Format.table and len(files) > 1 and index > 0:
            output = "\n" + output
        if options.ascii and fmt == Format.plain:  # pure ASCII: the headings and notes too, not only formulas
            output = ascii_text(output)
        env.write(output, json=fmt == Format.json)
        if job.export is not None:
            env.say(f"{answer.file}: note: wrote {written} to {job.export}")
        if job.plot not in (None, "term") and job.figure is not None:
            env.say(f"{answer.file}: note: drew {job.figure.title.replace(chr(10), '; ')} to {job.plot}")
        if job.animate is not None and job.animation is not None:
            env.say(f"{answer.file}: note: drew the moving {job.animation.title} to {job.animate}")
        plotting.show_in_terminal(env, job.plot, job.figure, fmt)
        for warning in answer.warnings:
            env.say(warning.with_source(Source(shown, text)).format())
        if fmt in (Format.table, Format.plain, Format.tsv) or job.quiet:
            for note in answer.notes:
                env.say(f"{answer.file}: note: {note.text}")
        if answer.passed is False:
            statuses.append(ExitCode.PROBLEM)
    return codes.combined(statuses)  # usage over I/O over a problem, whatever else the batch did


def quiet_marker(name: str) -> str:
    """The line before a file's numbers when ``-q`` is given several files: ``# FILE`` (as plain output's comment
    lines, so ``grep -v '^#'`` gives the numbers alone); a line break in the name is written ``\\n``.

    >>> quiet_marker("problems/pulley.txt")
    '# problems/pulley.txt\\n'
    """
    return "# " + name.replace("\\", "\\\\").replace("\n", "\\n").replace("\r", "\\r") + "\n"


def _say_error(env: Environment, error: VibcalcError, fmt) -> None:
    """An error for people, or under --json one JSON line on stderr (docs/json.md, "Errors")."""
    if fmt == Format.json:
        from vibcalc.render.json import render_error

        env.say(render_error(error).rstrip("\n"))
    else:
        env.say(error.format())


def writing(env: Environment, produce) -> None:
    """Run ``produce()`` (which writes to ``env``) and end the command by the
    output's fate: a closed pipe ends quietly with 0, a failed write is an I/O error (E503, exit 3)."""
    try:
        code = produce()
    except BrokenPipeError:
        env.discard_stdout()
        raise typer.Exit(ExitCode.OK) from None
    except OutputError as exc:
        env.discard_stdout()
        error = WriteError(f"cannot write the output: {exc}", code=codes.OUTPUT_UNWRITABLE)
        env.say(error.format())
        raise typer.Exit(error.exit_code) from None
    except KeyboardInterrupt:
        env.say("\ninterrupted")
        raise typer.Exit(ExitCode.INTERRUPTED) from None
    raise typer.Exit(code or ExitCode.OK)


def finish(job: Job) -> None:
    """Run ``job`` in the current environment and end the command (the exit code, the output flushed)."""
    env = environment()
    writing(env, lambda: run(job, env))
