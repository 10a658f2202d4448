"""Renderers: draw a :class:`~vibcalc.report.Report` as text. No physics here."""

from __future__ import annotations

from vibcalc.render.options import FORMATS, UNITS, RenderOptions

__all__ = ["FORMATS", "UNITS", "RenderOptions", "draw", "render"]


def render(report, fmt: str, options: RenderOptions) -> str:
    """The whole output of one report as a string (written only on success)."""
    if options.quiet:
        from vibcalc.render.quiet import render_quiet

        return render_quiet(report, options)
    if fmt == "json":
        from vibcalc.render.json import render_json

        return render_json(report, options)
    from vibcalc.document import document

    return draw(document(report, options.unit), fmt, options)


def draw(doc, fmt: str, options: RenderOptions) -> str:
    """A :class:`~vibcalc.document.Document` in a human or tabular format."""
    if fmt == "table":
        from vibcalc.render.table import render_table

        return render_table(doc, options)
    if fmt in ("plain", "tsv"):
        from vibcalc.render.plain import render_plain

        return render_plain(doc, options, tsv=fmt == "tsv")
    if fmt == "markdown":
        from vibcalc.render.markdown import render_markdown

        return render_markdown(doc, options)
    if fmt == "latex":
        from vibcalc.render.latex import render_latex

        return render_latex(doc, options)
    raise ValueError(fmt)
