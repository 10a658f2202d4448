"""Renderers: draw an answer (:mod:`vibcalc.answers`) as text. No physics here, and no command:
the JSON is the answer's ``to_dict()``, ``-q`` its ``quiet()`` lines, every other format its document's blocks
(HTML also draws the pictures it is given: figures and animations, data from :mod:`vibcalc.figure`)."""

from __future__ import annotations

from vibcalc.render.options import FORMATS, UNITS, RenderOptions

__all__ = ["FORMATS", "UNITS", "RenderOptions", "draw", "render"]


def render(answer, fmt: str, options: RenderOptions, pictures: tuple = ()) -> str:
    """The whole output of one answer as a string (written only on success)."""
    if options.quiet:
        from vibcalc.render.quiet import render_quiet

        return render_quiet(answer, options)
    if fmt == "json":
        from vibcalc.render.json import render_json

        return render_json(answer, options)
    return draw(answer.document(options.unit), fmt, options, pictures)


def draw(doc, fmt: str, options: RenderOptions, pictures: tuple = ()) -> str:
    """A :class:`~vibcalc.document.Document` in a human or tabular format; ``pictures`` (Figures and
    Animations) are drawn by the HTML page only."""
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
    if fmt == "html":
        from vibcalc.render.html import render_html

        return render_html(doc, options, pictures)
    raise ValueError(fmt)
