"""The shared ``--plot TARGET`` option: a picture of a command's results, drawn by :mod:`vibcalc.render.plot`.

Targets: ``FILE.png``, ``FILE.svg``, ``FILE.pdf`` (matplotlib; the file is
written whole or not at all, before the results go to stdout), or ``term``:
the same curves as text. The terminal picture goes to stdout after the results
when stdout is a terminal and the format is not JSON; otherwise to stderr, so
a pipe's data never carry a picture. Colour (ANSI) only on a terminal and
never with NO_COLOR, TERM=dumb or --no-color.
"""

from __future__ import annotations

from typing import Annotated

import typer

from vibcalc.cli.environment import Environment
from vibcalc.cli.options import Format


def plot_target(value: str | None) -> str | None:
    """Checked before any work: an unknown target is wrong usage (exit 2)."""
    if value is None:
        return None
    from vibcalc.errors import UsageError
    from vibcalc.render.plot import plot_kind

    try:
        plot_kind(value)
    except UsageError as exc:
        raise typer.BadParameter(f"cannot draw to {value!r}: {exc.hint}") from None
    return value


PlotOpt = Annotated[
    str | None,
    typer.Option(
        "--plot",
        metavar="TARGET",
        callback=plot_target,
        help="Draw a picture: FILE.png, FILE.svg or FILE.pdf, or 'term' for the terminal "
        "(after the results on stdout when that is a terminal, else on stderr).",
        show_default=False,
    ),
]


def animation_target(value: str | None) -> str | None:
    """``modes --animate``: an .svg or .gif file name (checked before any work)."""
    if value is None:
        return None
    from pathlib import Path

    suffix = Path(value).suffix.lower()
    if suffix not in (".svg", ".gif") or not Path(value).name[: -len(suffix)]:
        raise typer.BadParameter(f"cannot draw to {value!r}: give a file name ending in .svg or .gif")
    return value


AnimateOpt = Annotated[
    str | None,
    typer.Option(
        "--animate",
        metavar="FILE",
        callback=animation_target,
        help="Write the mode shapes moving, as the mechanism drawing of --plot: FILE.svg animates itself "
        "in any browser (no script), FILE.gif loops in any image viewer. One problem file.",
        show_default=False,
    ),
]


def write_animation(target: str | None, animation) -> None:
    """Write the moving picture's file (before the results, as :func:`draw_file`)."""
    if target is None or animation is None:
        return
    from pathlib import Path

    if Path(target).suffix.lower() == ".gif":
        from vibcalc.render.gif import write_gif

        write_gif(animation, Path(target))
    else:
        from vibcalc.render.svg import write_animation as write

        write(animation, Path(target))


def check_batch(target: str | None, files: list[str]) -> None:
    """A picture file holds one problem's picture: with several files, only ``term``."""
    if target is not None and target != "term" and len(files) > 1:
        raise typer.BadParameter(
            f"one picture file for {len(files)} problem files: give one file, or --plot term", param_hint="--plot"
        )


def draw_file(target: str | None, figure) -> None:
    """Write the picture file (before the results are written: a failure leaves neither)."""
    if target is None or target == "term" or figure is None:
        return
    from vibcalc.render.plot import draw

    draw(figure, target)


def show_in_terminal(env: Environment, target: str | None, figure, fmt: Format) -> None:
    """The terminal picture, after the results: stdout on a terminal (not JSON), stderr otherwise."""
    if target != "term" or figure is None:
        return
    from vibcalc.render.plot import terminal_text

    to_stdout = env.stdout_isatty and fmt != Format.json
    terminal = env.stdout_isatty if to_stdout else env.stderr_isatty
    text = terminal_text(figure, color=env.color and terminal, width=env.width if terminal else None)
    if to_stdout:
        env.write("\n" + text)
    else:
        env.say(text)
