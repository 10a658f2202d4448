"""HTML: one self-contained page (``--format html``) — the working, the tables and the pictures, offline.

Formulas are MathML (sympy's presentation printer, with dots for time derivatives and the names as the
other formats write them), which every current browser draws without a script or a font download;
pictures are inline SVG: still figures as matplotlib draws them, moving ones (the mode shapes) as SMIL
animations (:mod:`vibcalc.render.svg`). Nothing on the page is fetched. Every text that comes from the
problem file (its title, the names in captions, notes and code cells) is escaped.
"""

from __future__ import annotations

import html
import re

import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.mathml import MathMLPresentationPrinter

from vibcalc import document as d
from vibcalc.figure import Absent, Animation, Figure
from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions
from vibcalc.steps import Labelled, several_letters

STYLE = """
body { font-family: sans-serif; max-width: 60rem; margin: 1.5rem auto; padding: 0 1rem; line-height: 1.45; }
h1 { font-size: 1.5rem; } h2 { font-size: 1.15rem; margin-top: 1.6rem; }
.file { color: #555; font-family: monospace; }
table { border-collapse: collapse; margin: 0.6rem 0 1rem; }
caption { font-weight: bold; text-align: left; padding-bottom: 0.3rem; }
th, td { border-bottom: 1px solid #ccc; padding: 0.25rem 0.6rem; text-align: left; vertical-align: middle; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
ul.equations { list-style: none; padding-left: 1rem; }
ul.equations li { margin: 0.35rem 0; }
.explanation { font-style: italic; }
.note { color: #444; font-style: italic; }
.verdict.pass { color: #1a7f37; font-weight: bold; } .verdict.fail { color: #b42318; font-weight: bold; }
figure { margin: 1rem 0; } svg { max-width: 100%; height: auto; }
math[display="block"] { margin: 0.4rem 0; }
"""


def _text(value: str) -> str:
    """User or program text for the page: escaped, quotes included."""
    return html.escape(value, quote=True)


_ENTITY = re.compile(r"&([A-Za-z][A-Za-z0-9]*);|&#(x?[0-9A-Fa-f]+);")


def _characters(markup: str) -> str:
    """sympy writes some characters as entities (&InvisibleTimes;, &dd;, &#x2202;): as the characters,
    except the three that must stay escaped."""

    def one(match: re.Match) -> str:
        if match.group(1) in ("lt", "gt", "amp", "quot"):
            return match.group(0)
        char = html.unescape(match.group(0))
        return match.group(0) if char == match.group(0) else _text(char)

    return _ENTITY.sub(one, markup)


class _Printer(MathMLPresentationPrinter):
    """sympy's presentation MathML, with vibcalc's forms: θ(t) as θ, θ' as θ̇ (a dot over it), a name
    holding ``__`` or starting with ``_`` as written, and an ordered sum (steps.ordered_sum) in its order."""

    def _mi(self, text: str):
        mi = self.dom.createElement("mi")
        mi.appendChild(self.dom.createTextNode(text))
        return mi

    def _print_Symbol(self, sym, style="plain"):
        if "__" in sym.name or sym.name.startswith("_"):
            return self._mi(sym.name)
        return super()._print_Symbol(sym, style)

    def _print_ConjugatePair(self, e):  # s₁,₂ = a ± bi (steps.conjugate_pair), as the text writes it
        real, imaginary = e.texts
        row = self.dom.createElement("mrow")
        for tag, text in ((("mn", real), ("mo", "±")) if real else (("mo", "±"),)) + (
            ("mn", imaginary[:-1]),
            ("mi", "i"),
        ):
            node = self.dom.createElement(tag)
            node.appendChild(self.dom.createTextNode(text))
            row.appendChild(node)
        return row

    def _print_Dotted(self, e):
        if several_letters(e.base):  # zs′, as the labels write it: a dot would sit over one of its letters
            row = self.dom.createElement("mrow")
            row.appendChild(self._print(sp.Symbol(e.base)))
            prime = self.dom.createElement("mo")
            prime.appendChild(self.dom.createTextNode("\u2032" * e.order))
            row.appendChild(prime)
            return row
        over = self.dom.createElement("mover")
        over.setAttribute("accent", "true")
        over.appendChild(self._print(sp.Symbol(e.base)))
        mark = self.dom.createElement("mo")
        mark.appendChild(self.dom.createTextNode("\u02d9" if e.order == 1 else "\u00a8"))
        over.appendChild(mark)
        return over

    def _print_OrderedSum(self, expr):
        mrow = self.dom.createElement("mrow")
        for i, term in enumerate(expr.args):
            coeff, _ = term.as_coeff_Mul()
            negative = bool(coeff.is_negative)
            if i or negative:
                mo = self.dom.createElement("mo")
                mo.appendChild(self.dom.createTextNode("-" if negative else "+"))
                mrow.appendChild(mo)
            shown = -term if negative else term
            if isinstance(shown, sp.Add):
                mrow.appendChild(self._parenthesized(shown))
            else:
                mrow.appendChild(self._print(shown))
        return mrow

    def _print_Mul(self, expr):
        # 2g/(3(R − r)) as the other formats print it: sympy's fraction() would multiply the 3 back in (3R − 3r)
        numer, denom = sp.fraction(expr)
        if isinstance(denom, sp.Add):
            content, primitive = denom.as_content_primitive()
            if content != 1:
                if expr.could_extract_minus_sign():
                    mrow = self.dom.createElement("mrow")
                    mo = self.dom.createElement("mo")
                    mo.appendChild(self.dom.createTextNode("-"))
                    mrow.appendChild(mo)
                    mrow.appendChild(self._print(-expr))
                    return mrow
                frac = self.dom.createElement("mfrac")
                frac.appendChild(self._print(numer))
                frac.appendChild(self._print(sp.Mul(content, primitive, evaluate=False)))
                return frac
        return super()._print_Mul(expr)

    def _parenthesized(self, expr):
        mrow = self.dom.createElement("mrow")
        for part in ("(", None, ")"):
            if part is None:
                mrow.appendChild(self._print(expr))
            else:
                mo = self.dom.createElement("mo")
                mo.appendChild(self.dom.createTextNode(part))
                mrow.appendChild(mo)
        return mrow


_DOTTED: list = []


def _dotted_class() -> type:
    """An atom standing for a coordinate's velocity or acceleration (θ̇, θ̈): printed as the name with a dot
    over it, and never put in brackets as sympy's printers put a Derivative ((θ̇)², m·(ṙ))."""

    class Dotted(sp.Symbol):
        order = 1

        def __new__(cls, name: str, order: int):
            made = super().__new__(cls, f"{name}{chr(0x2032) * order}")  # θ′, θ″: sorted just after θ
            made.base, made.order = name, order
            return made

        @classmethod
        def class_key(cls):
            return sp.Symbol.class_key()  # ordered among the other names, as the plain format orders them

    return Dotted


def _readable(expr):
    """θ(t) as the symbol θ and its time derivatives as dotted atoms, for the printer."""
    if not isinstance(expr, sp.Basic):
        return expr
    if not _DOTTED:
        _DOTTED.append(_dotted_class())
    t = sp.Symbol("t")
    swap: dict = {}
    for derivative in expr.atoms(sp.Derivative):
        counts = list(derivative.variable_count)
        if isinstance(derivative.expr, AppliedUndef) and len(counts) == 1 and counts[0][0] == t:
            if int(counts[0][1]) in (1, 2):
                swap[derivative] = _DOTTED[0](derivative.expr.func.__name__, int(counts[0][1]))
    for call in expr.atoms(AppliedUndef):
        if call.args == (t,):
            swap[call] = sp.Symbol(call.func.__name__)
    if not swap:
        return expr
    with sp.evaluate(False):  # the form shown stays as it is
        return expr.xreplace(swap)


def mathml(expr, display: bool = False) -> str:
    """A sympy expression (or equation) as a ``<math>`` element.

    >>> mathml(sp.Symbol("omega"))
    '<math><mi>ω</mi></math>'
    """
    if isinstance(expr, float):
        expr = sp.Float(expr, 12)
    elif isinstance(expr, int):
        expr = sp.Integer(expr)
    body = _characters(_Printer({"mul_symbol": None}).doprint(_readable(expr)))
    body = body.replace("<mo>-</mo>", "<mo>\u2212</mo>")  # a minus sign, not a hyphen
    return f'<math display="block">{body}</math>' if display else f"<math>{body}</math>"


def _formula(formula) -> str:
    if isinstance(formula, Labelled):
        return f'<span class="label">{_text(formula.label)}</span> = {mathml(formula.expr)}'
    if isinstance(formula, list):
        return ", ".join(_formula(f) for f in formula)
    return mathml(formula)


def _cell(column: d.Column, value) -> str:
    if value is None:
        return "–"
    if column.kind == "expr" or (column.kind == "number" and isinstance(value, sp.Basic) and not value.is_number):
        if isinstance(value, float):
            return _text(tx.number(value, 12))
        return mathml(value)
    text = _text(tx.cell_text(column, value))
    return f"<code>{text}</code>" if column.kind == "code" else text


def _table(block: d.Table) -> list[str]:
    shown = block.shown_columns()
    columns = [block.columns[i] for i in shown]
    lines = [
        f'<table class="{_text(block.key)}">',
        f"<caption>{_text(block.title[0].upper() + block.title[1:])}</caption>",
        "<thead><tr>" + "".join(f"<th>{_text(c.heading)}</th>" for c in columns) + "</tr></thead>",
        "<tbody>",
    ]
    for row in block.rows:
        cells = []
        for i, c in zip(shown, columns):
            kind = ' class="number"' if c.kind == "number" else ""
            cells.append(f"<td{kind}>{_cell(c, row[i])}</td>")
        lines.append("<tr>" + "".join(cells) + "</tr>")
    return lines + ["</tbody>", "</table>"]


def _picture(picture) -> list[str]:
    from vibcalc.render.svg import animation_svg, figure_svg

    if isinstance(picture, Absent):
        return [f'<p class="note">No picture: {_text(picture.reason)}.</p>']
    if isinstance(picture, Animation):
        return ['<figure class="animation">', animation_svg(picture, standalone=False), "</figure>"]
    assert isinstance(picture, Figure), picture
    return ['<figure class="plot">', figure_svg(picture), "</figure>"]


def _scoped(style: str) -> str:
    """The page's style for a fragment: every rule's selectors under ``.vibcalc`` (``body``: the fragment's
    own box), so that the page around it (a notebook's) keeps its own look.

    >>> _scoped("body { margin: 0; } h1, td.number { color: red; }")
    '.vibcalc { margin: 0; } .vibcalc h1, .vibcalc td.number { color: red; }'
    """

    rules = []
    for selectors, declarations in re.findall(r"([^{}]+)\{([^{}]*)\}", style):
        scoped = [".vibcalc" if part.strip() == "body" else f".vibcalc {part.strip()}" for part in selectors.split(",")]
        rules.append(", ".join(scoped) + " {" + declarations + "}")
    return " ".join(rules)


def render_html(doc: d.Document, options: RenderOptions, pictures: tuple = (), fragment: bool = False) -> str:
    """One complete HTML page: the document's blocks in order, then ``pictures`` (Figures drawn still,
    Animations moving). ``fragment``: the same content as one ``<div class="vibcalc">`` with its style
    scoped to it, for embedding in another page (the API's ``_repr_html_`` in a notebook)."""
    del options  # the page has one form: Unicode, MathML, no terminal width
    body: list[str] = []
    number = 0
    for block in doc.blocks:
        if isinstance(block, d.Summary):
            body += [
                f"<h1>{_text(block.title)}</h1>",
                f'<p><span class="file">{_text(block.file)}</span> — {_text(block.sentence)}.</p>',
            ]
        elif isinstance(block, d.Statement):
            values = ", ".join(mathml(f) + tx.beside(block.number_of(i)) for i, f in enumerate(block.formulas))
            label = _text(block.label[0].upper() + block.label[1:])
            words = f" ({_text(block.words)})" if block.words else ""
            body.append(f'<p class="statement">{label}: {values}{words}.</p>')
        elif isinstance(block, d.Table):
            body += _table(block)
        elif isinstance(block, d.Heading):
            body.append(f"<h2>{_text(block.text)}</h2>")
        elif isinstance(block, d.Equations):
            number += 1
            body.append(f"<h2>{number}. {_text(block.title)}</h2>")
            if block.explanation:
                body.append(f'<p class="explanation">{_text(block.explanation)}</p>')
            if block.formulas:
                body += ['<ul class="equations">', *(f"<li>{_formula(f)}</li>" for f in block.formulas), "</ul>"]
        elif isinstance(block, d.Matrix):
            body.append(mathml(sp.Eq(sp.Symbol(block.symbol), block.matrix, evaluate=False), display=True))
        elif isinstance(block, d.Note):
            text = block.text[0].upper() + block.text[1:]
            body.append(
                f'<p class="note">Note: {_text(text)}</p>' if block.kind == "note" else f"<p>{_text(text)}.</p>"
            )
        elif isinstance(block, d.Verdict):
            kind = {True: "pass", False: "fail", None: "undecided"}[block.passed]
            body.append(f'<p class="verdict {kind}">Verdict: {d.verdict_word(block.passed)} — {_text(block.text)}.</p>')
    for picture in pictures:
        body += _picture(picture)
    if fragment:
        return "\n".join(['<div class="vibcalc">', f"<style>{_scoped(STYLE)}</style>", *body, "</div>"]) + "\n"
    head = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f'<meta name="generator" content="vibcalc {_text(doc.command)}">',
        f"<title>{_text(doc.title)}</title>",
        f"<style>{STYLE}</style>",
        "</head>",
        "<body>",
    ]
    return "\n".join([*head, *body, "</body>", "</html>"]) + "\n"
