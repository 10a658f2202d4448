"""The command line: parse options, call the core, pick a renderer, write.

The shell holds no physics. Results go to stdout only once a file has been
fully worked out (nothing is half-written); errors, warnings, notes and the
progress spinner go to stderr. Heavy modules (sympy, numpy) are imported
inside the commands, so ``vibcalc --help`` starts fast.

The package, by job: ``environment`` (streams, terminal, encodings), ``options`` and ``limits`` (the shared
options), ``command`` (a problem command's options, its Job, its run), ``running`` (a job: read, compute,
render, write), and ``commands/``, one module a command (or group of commands), each with a
``register(app)``. Adding a command is a new module in ``commands/`` and its name in ``COMMANDS`` below.
"""

from __future__ import annotations

from typing import Annotated

import typer
import typer.core

from vibcalc import __version__
from vibcalc.cli import nearest
from vibcalc.cli.commands import backbone as _backbone_commands
from vibcalc.cli.commands import check as _check_commands
from vibcalc.cli.commands import cycle as _cycle_commands
from vibcalc.cli.commands import derive as _derive_commands
from vibcalc.cli.commands import modal as _modal_commands
from vibcalc.cli.commands import reference as _reference_commands
from vibcalc.cli.commands import response as _response_commands
from vibcalc.cli.commands import simulate as _simulate_commands
from vibcalc.cli.commands import sweep as _sweep_commands
from vibcalc.cli.commands import verify as _verify_commands
from vibcalc.cli.commands.check import check
from vibcalc.cli.commands.derive import derive
from vibcalc.cli.commands.reference import Topic, docs, examples
from vibcalc.cli.commands.verify import MAX_PERIODS, MIN_PERIODS, verify
from vibcalc.cli.environment import (
    ASCII_FORMS,
    Environment,
    OutputError,
    environment,
    fit,
    use_environment,
)
from vibcalc.cli.limits import DEFAULT_MAX_MEMORY, MAX_TIMEOUT, MIN_MAX_MEMORY
from vibcalc.cli.options import Format, Unit
from vibcalc.cli.running import Job, run, writing
from vibcalc.errors import ExitCode

EXIT_CODES_HELP = (
    "Exit codes: 0 success, 1 a problem in the input or the physics, 2 wrong usage, 3 the answer could not be written."
)


def _app(modules) -> typer.Typer:
    """The command line with the commands of ``modules``."""
    built = typer.Typer(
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
        cls=nearest.Group,
    )
    built.callback()(main_callback)
    for module in modules:
        module.register(built)
    for info in built.registered_commands:  # an unknown option gets the nearest real one (cli/nearest.py)
        if info.cls in (None, typer.core.TyperCommand):
            info.cls = nearest.Command
    return built


def _version(value: bool) -> None:
    if value:
        env = environment()
        writing(env, lambda: env.write(f"vibcalc {__version__}\n"))


def main_callback(
    version: Annotated[
        bool, typer.Option("--version", "-V", callback=_version, is_eager=True, help="Show the version and exit.")
    ] = False,
) -> None:
    pass


# The commands, in the order --help lists them: each module's register(app) adds its commands.
COMMANDS = (
    _check_commands,
    _modal_commands,
    _derive_commands,
    _verify_commands,
    _response_commands,
    _sweep_commands,
    _simulate_commands,
    _backbone_commands,
    _cycle_commands,
    _reference_commands,
)

app = _app(COMMANDS)


def _names(module) -> list[str]:
    """The command names ``module`` registers."""
    from typer.main import get_command_name

    registered = _app([module]).registered_commands
    return [info.name or get_command_name(info.callback.__name__) for info in registered if info.callback]


# Command name -> its module. Turning a Typer app into click commands costs ~1.5 ms a command, so a run of
# one command builds a command line with that command alone (its --help and errors are the same).
_MODULE_OF = {name: module for module in COMMANDS for name in _names(module)}


def _app_for(args: list[str]) -> typer.Typer:
    module = _MODULE_OF.get(args[0]) if args else None
    return app if module is None else _app([module])


def main(argv: list[str] | None = None, env: Environment | None = None) -> int:
    """Run the command line on ``argv`` (default: the process's) and return the exit code.

    ``env`` replaces the system's streams and terminal (tests pass a fake one).
    A closed pipe ends quietly with 0 and Ctrl-C with 130; the console script
    (``vibcalc.__main__``) installs the Ctrl-C handler before anything is imported.
    """
    import sys

    previous = use_environment(env)
    try:
        _app_for(sys.argv[1:] if argv is None else list(argv))(args=argv, prog_name="vibcalc", standalone_mode=True)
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
        use_environment(previous)
    return ExitCode.OK


__all__ = [
    "ASCII_FORMS",
    "DEFAULT_MAX_MEMORY",
    "EXIT_CODES_HELP",
    "MAX_PERIODS",
    "MAX_TIMEOUT",
    "MIN_MAX_MEMORY",
    "MIN_PERIODS",
    "Environment",
    "Format",
    "Job",
    "OutputError",
    "Topic",
    "Unit",
    "app",
    "check",
    "derive",
    "docs",
    "environment",
    "examples",
    "fit",
    "main",
    "run",
    "verify",
]
