"""The options every command shares, and the choices they take (formats, units)."""

from __future__ import annotations

from enum import Enum
from typing import Annotated

import typer

from vibcalc.lang.numerals import read_decimal, read_whole


def whole_number(low: int, high: int | None = None):
    """A parser for an option that takes a whole number from ``low`` (to ``high``), with the error in words
    ("'abc' is not a whole number", "0 is too small: 1 or more"), not click's "not a valid int range"."""

    def whole(value: object) -> int:
        text = str(value).strip()
        try:
            number = read_whole(text)
        except ValueError:
            raise typer.BadParameter(f"{text!r} is not a whole number") from None
        if number < low or (high is not None and number > high):
            span = f"{low} to {high}" if high is not None else f"{low} or more"
            raise typer.BadParameter(f"{number} is out of range: {span}")
        return number

    return whole


def decimal_number(value: object) -> float:
    """A parser for an option that takes a number: ASCII digits only, as in a problem file (click's float
    also reads "৪" as 4, "1_0" as 10, and "nan")."""
    text = str(value).strip()
    try:
        return read_decimal(text)
    except ValueError:
        raise typer.BadParameter(f"{text!r} is not a number (digits 0-9, e.g. 30 or 1.5e2)") from None


class Format(str, Enum):
    table = "table"
    plain = "plain"
    tsv = "tsv"
    json = "json"
    markdown = "markdown"
    latex = "latex"
    html = "html"


class Unit(str, Enum):
    rad_s = "rad/s"
    hz = "hz"
    rpm = "rpm"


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
        help="Only the numbers: one frequency a line, unsigned (|s| of a damped pair), each to the digits its error "
        "bound supports where it has one (as the tables). A mode that does not "
        "oscillate prints its real eigenvalue s with its sign always written: +σ grows (unstable), -|s| decays "
        "(overdamped); a mode known only in closed form (no values) prints its formula, sqrt(k/m); a mode without "
        "a number or a formula prints nan. With several files, each file's numbers follow a "
        "line '# FILE'.",
    ),
]
NoColorOpt = Annotated[bool, typer.Option("--no-color", help="No colour (NO_COLOR and TERM=dumb do the same).")]
DebugOpt = Annotated[bool, typer.Option("--debug", help="Show a traceback for internal errors.")]
AsciiOpt = Annotated[bool, typer.Option("--ascii", help="Plain output in pure ASCII (x'**2, theta), not Unicode.")]
FragmentOpt = Annotated[
    bool,
    typer.Option(
        "--fragment",
        help="LaTeX: the body only (needs amsmath, and \\allowdisplaybreaks for a display longer than a page).",
    ),
]
ModesOpt = Annotated[
    int | None,
    typer.Option(
        "--modes",
        parser=whole_number(1),
        metavar="N",
        help="Only the N lowest modes, in the full list's order: growing ones first, then rigid-body ones, "
        "then by frequency (ω; |s| when damped or gyroscopic), a massless direction last. A big undamped "
        "system then solves for those alone. N above the number of modes lists them all. Not with --expect.",
        show_default=False,
    ),
]
