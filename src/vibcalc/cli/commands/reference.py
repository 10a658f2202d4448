"""``vibcalc examples`` and ``vibcalc docs``: the bundled problems and references."""

from __future__ import annotations

from enum import Enum
from typing import Annotated

import typer

from vibcalc.cli.environment import environment
from vibcalc.cli.running import writing
from vibcalc.errors import ExitCode

EXAMPLES_EPILOG = "\b\nExamples:\n  vibcalc examples\n  vibcalc examples pulley > my.txt"


def examples(
    name: Annotated[str | None, typer.Argument(help="A bundled problem to print.", show_default=False)] = None,
) -> None:
    """List the bundled example problems, or print one to start from."""
    from vibcalc.examples import bundled, find

    env = environment()
    if name is None:
        rows = bundled()
        width = max((len(p.stem) for p, _ in rows), default=0)
        writing(env, lambda: env.write("".join(f"{path.stem:<{width}}  {title}\n" for path, title in rows)))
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
        raise typer.Exit(ExitCode.USAGE)
    writing(env, lambda: env.write(path.read_text(encoding="utf-8")))


class Topic(str, Enum):
    language = "format"  # not `format`: that name is str.format
    json = "json"


DOCS_EPILOG = "\b\nExamples:\n  vibcalc docs format\n  vibcalc docs json | less\n  vibcalc docs format --open"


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
    writing(env, lambda: env.write(path.read_text(encoding="utf-8")))


def register(app: typer.Typer) -> None:
    app.command(epilog=EXAMPLES_EPILOG)(examples)
    app.command(epilog=DOCS_EPILOG)(docs)
