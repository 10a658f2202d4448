"""The options every renderer reads (:class:`RenderOptions`), and the formats and units they take."""

from __future__ import annotations

from vibcalc.records import record

FORMATS = ("table", "plain", "tsv", "json", "markdown", "latex", "html")
UNITS = ("rad/s", "hz", "rpm")


@record
class RenderOptions:
    unit: str = "rad/s"
    quiet: bool = False
    color: bool = False
    width: int | None = None  # terminal width for tables; None lets rich decide
    ascii: bool = False  # plain: pure ASCII (x'**2), not Unicode (ẋ²)
    fragment: bool = False  # latex: the body only, not a complete document
