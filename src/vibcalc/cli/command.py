"""A problem command's shape: its options in one order, a :class:`Job` of the shared ones, one way to run it.

A command module writes only what is its own: a function ``(job, <own options>) -> compute`` (its docstring
is the command's help) whose options are typer ``Annotated`` parameters, and the order of every option in
``--help``: the names of its own parameters and of the shared ones in :data:`SHARED`. The shared values become
the :class:`Job`'s fields of the same names; the function checks its own options, may set more of the job
(``plot``, ``export``, ``files``) and returns the job's ``compute`` (``(job, ProblemInput) -> Report``).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence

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
from vibcalc.cli.plotting import PlotOpt
from vibcalc.cli.running import Compute, Job, finish


def _shared(name: str, annotation, default) -> inspect.Parameter:
    return inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD, annotation=annotation, default=default)


# The options every problem command may take, by their Job field's name, with their defaults.
SHARED = {
    parameter.name: parameter
    for parameter in (
        _shared("files", FilesArg, None),
        _shared("sets", SetOpt, None),
        _shared("about", AboutOpt, None),
        _shared("unit", UnitOpt, Unit.rad_s),
        _shared("quiet", QuietOpt, False),
        _shared("plot", PlotOpt, None),
        _shared("fmt", FormatOpt, None),
        _shared("as_json", JsonOpt, False),
        _shared("timeout", TimeoutOpt, 60.0),
        _shared("max_memory", MaxMemoryOpt, DEFAULT_MAX_MEMORY),
        _shared("no_color", NoColorOpt, False),
        _shared("debug", DebugOpt, False),
        _shared("ascii", AsciiOpt, False),
        _shared("fragment", FragmentOpt, False),
    )
}

FORMAT = ("fmt", "as_json")  # --format, --json
RUN = ("timeout", "max_memory", "no_color", "debug", "ascii", "fragment")  # how the run goes and writes
OUTPUT = FORMAT + RUN  # the last options of every command, in this order


def problem_command(
    app: typer.Typer,
    own: Callable[..., Compute],
    layout: Sequence[str],
    *,
    epilog: str,
    name: str | None = None,
    summary: str | None = None,
) -> None:
    """Register ``own`` as the command ``name`` (default: its function's name) with the options of
    ``layout`` in that order. Its own parameters (after ``job``) that ``layout`` leaves out keep their
    defaults and are no options of this command; ``summary`` replaces its docstring as the help."""
    command = name or own.__name__
    parameters = inspect.signature(own, eval_str=True).parameters
    mine = [key for key in parameters if key != "job"]
    options = [parameters[key] if key in mine else SHARED[key] for key in layout]

    def run(**values) -> None:
        job = Job(command, **{key: value for key, value in values.items() if key not in mine})
        job.files = job.files or []
        job.compute = own(job, **{key: value for key, value in values.items() if key in mine})
        finish(job)

    run.__name__ = run.__qualname__ = command
    run.__doc__ = summary or own.__doc__
    run.__signature__ = inspect.Signature(options)  # type: ignore[attr-defined]
    app.command(name=command, epilog=epilog)(run)
