"""The command line: parse options, call the core, pick a renderer, write.

The shell holds no physics. Results go to stdout only once a file has been
fully worked out (nothing is half-written); errors, warnings, notes and the
progress spinner go to stderr. Heavy modules (sympy, numpy) are imported
inside the commands, so ``vibcalc --help`` starts fast.

The package, by job: ``environment`` (streams, terminal, encodings), ``options`` and ``limits`` (the shared
options), ``command`` (a problem command's options, its Job, its run), ``running`` (a job: read, compute,
render, write), and ``commands/``, one module a command (or group of commands), each with a
``register(app)``. Adding a command is a new module in ``commands/``, its name in ``COMMAND_MODULES`` and its
commands in ``MODULE_OF`` below (a run of one command imports its module alone).
"""

from __future__ import annotations

from typing import Annotated

import typer
import typer.core

from vibcalc import __version__
from vibcalc.cli import nearest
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


# The command modules of vibcalc.cli.commands, in the order --help lists their commands; each module's
# register(app) adds its commands.
COMMAND_MODULES = (
    "check",
    "modal",
    "derive",
    "verify",
    "response",
    "sweep",
    "simulate",
    "backbone",
    "cycle",
    "reference",
)

# Command name -> the module that registers it. A run of one command imports that module alone and builds a
# command line with that command alone (its --help and errors are the same): importing the other nine
# modules and turning a Typer app into click commands (~1.5 ms a command) cost every run time it does not
# need. tests/test_cli.py checks this table against what each module registers.
MODULE_OF = {
    "check": "check",
    "freq": "modal",
    "modes": "modal",
    "derive": "derive",
    "verify": "verify",
    "response": "response",
    "sweep": "sweep",
    "simulate": "simulate",
    "backbone": "backbone",
    "cycle": "cycle",
    "examples": "reference",
    "docs": "reference",
}


def command_module(name: str):
    """The module ``vibcalc.cli.commands.<name>`` (imported on first use).

    >>> command_module("modal").__name__
    'vibcalc.cli.commands.modal'
    """
    import importlib

    return importlib.import_module(f"vibcalc.cli.commands.{name}")


def commands_of(name: str) -> list[str]:
    """The command names the module ``name`` of vibcalc.cli.commands registers.

    >>> commands_of("modal")
    ['freq', 'modes']
    """
    from typer.main import get_command_name

    registered = _app([command_module(name)]).registered_commands
    return [info.name or get_command_name(info.callback.__name__) for info in registered if info.callback]


def _whole_app() -> typer.Typer:
    """The command line with every command (``app``: built on first use)."""
    built = globals().get("app")
    if built is None:
        built = globals()["app"] = _app([command_module(name) for name in COMMAND_MODULES])
    return built


# names of the command modules kept at this package's top (imported on first use)
_FROM_COMMANDS = {
    "check": "check",
    "derive": "derive",
    "verify": "verify",
    "MAX_PERIODS": "verify",
    "MIN_PERIODS": "verify",
    "Topic": "reference",
    "docs": "reference",
    "examples": "reference",
}


def __getattr__(name: str):
    if name == "app":
        return _whole_app()
    if name in _FROM_COMMANDS:
        return getattr(command_module(_FROM_COMMANDS[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _app_for(args: list[str]) -> typer.Typer:
    module = MODULE_OF.get(args[0]) if args else None
    return _whole_app() if module is None else _app([command_module(module)])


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
