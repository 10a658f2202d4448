"""``--set name=value`` and ``--about name=value``: values from the command line.

Their text is parsed with the problem language's own expression parser (never
``eval``) and reported against a source named after the option, so an error
points into the option (``--set k=2x:1:2: error: ...``).
"""

from __future__ import annotations

import difflib
from contextlib import contextmanager
from typing import TYPE_CHECKING

from vibcalc.errors import ModelError, ParseError, Source, UsageError, VibcalcError, codes
from vibcalc.lang import syntax as syn

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc.lang.draft import Draft


@contextmanager
def reporting_against(builder: Draft, source: Source, *, as_usage: bool = False):
    """Within the block, errors point into ``source`` (the text of ``--set`` or ``--about``), not the file.

    With ``as_usage`` (``--set``, ``--about``) a value that does not read (its syntax, unit, names) is wrong
    usage of the option (E404, exit 2), as a name that is not a parameter or coordinate is."""
    saved, builder.source = builder.source, source
    try:
        yield
    except VibcalcError as exc:
        if as_usage and isinstance(exc, (ParseError, ModelError)):
            raise UsageError(
                exc.message, exc.span, hint=exc.hint, expected=exc.expected, source=source, code=codes.BAD_SETTING
            ) from exc
        exc.source = source
        raise
    finally:
        builder.source = saved


def override_value(builder: Draft, name: str):
    """The value given on the command line (``--set name=text``)."""
    text = builder.overrides[name]
    source = Source(f"--set {name}={text}", text)
    try:
        with reporting_against(builder, source, as_usage=True):
            node = syn.parse_expression(text, source)
            return builder.parameter_value(node, name)
    except VibcalcError as exc:
        raise value_hint(exc, builder, "--set", f"the parameters listed before {name}") from None


def value_hint(exc: VibcalcError, builder: Draft, option: str, which: str = "the file's parameters") -> VibcalcError:
    """``exc`` with the hint a command-line value needs for an undefined name: what such a value may hold
    (numbers and ``which`` parameters: those read so far), not the file's 'declare it in parameters:'."""
    if not exc.message.startswith("undefined name '"):
        return exc
    name = exc.message.split("'")[1]
    known = [p.name for p in builder.parameters]
    close = difflib.get_close_matches(name, known, n=1, cutoff=0.5)
    exc.hint = (
        f"a {option} value is a constant expression of numbers, pi and {which} ("
        + (", ".join(known) or "none")
        + ")"
        + (f"; did you mean '{close[0]}'?" if close else "")
    )
    return exc


def check_overrides(builder: Draft) -> None:
    """Every ``--set`` name must be a parameter of the file."""
    known = [p.name for p in builder.parameters]
    for name in builder.overrides:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=1)
            raise UsageError(
                f"--set {name}=...: '{name}' is not a parameter of {builder.source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its parameters are: " + (", ".join(known) or "none"),
                code=codes.NOT_A_PARAMETER,
            )


def apply_about_overrides(builder: Draft) -> None:
    """``--about name=value``: starting values that replace the file's 'about'."""
    coordinates = [c.name for c in builder.coordinates]
    for name, text in builder.about_overrides.items():
        entry = builder.names.get(name)
        if entry is None or entry.kind != "coordinate":
            close = difflib.get_close_matches(name, coordinates, n=1)
            raise UsageError(
                f"--about {name}=...: '{name}' is not a coordinate of {builder.source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its coordinates are: " + ", ".join(coordinates),
                code=codes.NOT_A_COORDINATE,
            )
        source = Source(f"--about {name}={text}", text)
        try:
            with reporting_against(builder, source, as_usage=True):
                node = syn.parse_expression(text, source)
                builder.about[name] = builder.about_value(node, name)
        except VibcalcError as exc:
            raise value_hint(exc, builder, "--about") from None
