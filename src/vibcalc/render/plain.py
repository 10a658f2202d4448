"""Plain text and TSV for pipes: no boxes, no wrapping, one record a line.

Plain lines are whitespace-separated fields (``awk`` splits them); comment
lines start with ``#``. Expressions are written without spaces so they stay
one field. TSV has one header row and tab-separated fields.
"""

from __future__ import annotations

from vibcalc import document as d
from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions
from vibcalc.render.quiet import render_quiet  # noqa: F401  (its home before render/quiet.py)
from vibcalc.steps import Labelled


def _expr(expr) -> str:
    return tx.plain(expr).replace(" ", "")


def _unicode(expr) -> str:
    return tx.compact(expr).replace(" ", "")


def _join(fields, sep):
    return sep.join(f for f in fields if f is not None)


def render_plain(doc: d.Document, options: RenderOptions, tsv: bool = False) -> str:
    """Comment lines (``#``) for words, whitespace- or tab-separated fields for data."""
    sep = "\t" if tsv else " "
    field = _expr if options.ascii or tsv else _unicode
    spaced = tx.plain if options.ascii else tx.compact
    lines: list[str] = []
    tables = doc.of(d.Table)

    def comment(text):
        if not tsv:
            lines.append(f"# {text}")

    def formula(f) -> str:
        if isinstance(f, Labelled):
            return f"{f.label} = {spaced(f.expr)}"
        if isinstance(f, list):
            return ", ".join(spaced(x) for x in f)
        return spaced(f)

    for block in doc.blocks:
        if isinstance(block, d.Summary):
            comment(block.title if block.title == block.file else f"{block.title} ({block.file})")
            comment(
                f"dof {'inf' if block.dof is None else block.dof} coordinates {','.join(block.coordinates)}"
                + (
                    f" independent {','.join(block.independent)} dependent {','.join(block.dependent)}"
                    if block.independent
                    else f" generalized {','.join(block.generalized)}"
                    if block.generalized
                    else ""
                )
            )
        elif isinstance(block, d.Statement):
            values = " ".join(  # names stay keys; a closed form's number after a second '='
                f"{_expr(f.lhs)}={field(f.rhs)}" + tx.beside(block.number_of(i), "=", 10)
                for i, f in enumerate(block.formulas)
            )
            subject = f" of {block.subject}" if block.subject else ""  # two springs' lines tell which is which
            comment(f"{block.key} {values}" + (f" {block.words}" if block.words else "") + subject)
        elif isinstance(block, d.Table):
            keys = [c.key for c in block.columns]
            if tsv:
                if len(tables) > 1:  # several tables: a blank line and the table's name before each
                    if lines:
                        lines.append("")
                    lines.append(f"[{block.key}]")
                lines.append(_join(keys, sep))
            else:
                name = "" if block is tables[0] else f"{block.key} "
                lines.append("# " + name + " ".join(keys))
            for row in block.rows:
                cells = [tx.cell_text(c, v, field, digits=max(c.digits, 10)) for c, v in zip(block.columns, row)]
                if not tsv:
                    cells = [
                        cell.replace(" ", "_") if c.kind != "code" else cell for c, cell in zip(block.columns, cells)
                    ]
                lines.append(_join(cells, sep))
        elif isinstance(block, d.Heading):
            comment(block.text)
        elif isinstance(block, d.Equations):
            comment(f"{block.title}: {block.explanation}" if block.explanation else block.title)
            lines.extend(formula(f) for f in block.formulas)
        elif isinstance(block, d.Matrix):
            lines.append(f"{block.symbol} = {field(block.matrix)}")
        elif isinstance(block, d.Note):
            if block.kind == "sentence":
                comment(block.text)
        elif isinstance(block, d.Verdict):
            comment(d.verdict_word(block.passed, "passed", "FAILED") + (f": {block.text}" if block.text else ""))
    return "\n".join(lines) + "\n"
