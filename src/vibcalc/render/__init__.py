"""Renderers: draw a :class:`~vibcalc.report.Report` as text. No physics here."""

from __future__ import annotations

from dataclasses import dataclass

FORMATS = ("table", "plain", "tsv", "json", "markdown", "latex")
UNITS = ("rad/s", "hz", "rpm")


@dataclass
class RenderOptions:
    unit: str = "rad/s"
    quiet: bool = False
    color: bool = False
    width: int | None = None  # terminal width for tables; None lets rich decide


def render(report, fmt: str, options: RenderOptions) -> str:
    """The whole output of one report as a string (written only on success)."""
    if options.quiet:
        from vibcalc.render.plain import render_quiet

        return render_quiet(report, options)
    if fmt == "table":
        from vibcalc.render.table import render_table

        return render_table(report, options)
    if fmt in ("plain", "tsv"):
        from vibcalc.render.plain import render_plain

        return render_plain(report, options, tsv=fmt == "tsv")
    if fmt == "json":
        from vibcalc.render.json import render_json

        return render_json(report, options)
    if fmt == "markdown":
        from vibcalc.render.markdown import render_markdown

        return render_markdown(report, options)
    if fmt == "latex":
        from vibcalc.render.latex import render_latex

        return render_latex(report, options)
    raise ValueError(fmt)
