"""Markdown with ``$…$`` math, for notes and reports."""

from __future__ import annotations

from vibcalc import document as d
from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions
from vibcalc.steps import Labelled


def _cell(text: str) -> str:
    return text.replace("|", r"\|")


def _math(formula) -> str:
    if isinstance(formula, Labelled):
        if formula.latex:
            return f"${formula.latex} = {tx.latex(formula.expr)}$"
        return f"{formula.label}: ${tx.latex(formula.expr)}$"
    if isinstance(formula, list):
        return ", ".join(_math(f) for f in formula)
    return f"${tx.latex(formula)}$"


def _expr_cell(expr) -> str:
    return f"${tx.latex(expr)}$"


def _table(block: d.Table) -> list[str]:
    shown = block.shown_columns()
    columns = [block.columns[i] for i in shown]
    lines = [
        f"**{block.title[0].upper()}{block.title[1:]}**",
        "",
        "| " + " | ".join(_cell(c.heading) for c in columns) + " |",
        "|" + "".join("---:|" if c.kind == "number" else "---|" for c in columns),
    ]
    for row in block.rows:
        cells = []
        for i, c in zip(shown, columns):
            text = tx.cell_text(c, row[i], _expr_cell)
            cells.append(f"`{text}`" if c.kind == "code" and row[i] is not None else text)
        lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return lines + [""]


def render_markdown(doc: d.Document, options: RenderOptions) -> str:
    """Headings, ``$…$`` math and pipe tables."""
    lines: list[str] = []
    number = 0
    for block in doc.blocks:
        if isinstance(block, d.Summary):
            lines += [f"# {block.title}", "", f"`{block.file}` — {block.sentence}.", ""]
        elif isinstance(block, d.Statement):
            values = ", ".join(_math(f) + tx.beside(block.number_of(i)) for i, f in enumerate(block.formulas))
            label = block.label[0].upper() + block.label[1:]
            lines += [f"{label}: {values}" + (f" ({block.words})." if block.words else "."), ""]
        elif isinstance(block, d.Table):
            lines += _table(block)
        elif isinstance(block, d.Heading):
            lines += [f"## {block.text}", ""]
        elif isinstance(block, d.Equations):
            number += 1
            lines += [f"## {number}. {block.title}", ""]
            if block.explanation:
                lines += [f"*{block.explanation}*", ""]
            lines += [f"- {_math(f)}" for f in block.formulas] + [""]
        elif isinstance(block, d.Matrix):
            lines += [f"$${block.symbol} = {tx.latex(block.matrix)}$$", ""]
        elif isinstance(block, d.Note):
            lines += [
                f"> Note: {block.text}" if block.kind == "note" else block.text[0].upper() + block.text[1:] + ".",
                "",
            ]
        elif isinstance(block, d.Verdict):
            lines += [f"**Verdict: {d.verdict_word(block.passed)}** — {block.text}.", ""]
    return "\n".join(lines).rstrip("\n") + "\n"
