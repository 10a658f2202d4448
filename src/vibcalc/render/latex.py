"""LaTeX: a complete document (``--fragment``: the body only, which needs amsmath).

Equations are numbered (``align``); text is escaped, and the symbols of the
captions (θ̇, ω², V_eff, √) are typeset as math.

Why it is over 400 lines: one renderer, whose caption escaping (symbols as math, units upright) is its own.
"""

from __future__ import annotations

import re
import unicodedata

import sympy as sp

from vibcalc import document as d
from vibcalc.render import latex_lines as ll
from vibcalc.render import text as tx
from vibcalc.render.greek import greek, greek_math
from vibcalc.render.options import RenderOptions
from vibcalc.steps import Labelled

_SPECIAL = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "$": r"\$",
    "&": r"\&",
    "#": r"\#",
    "^": r"\^{}",
    "_": r"\_",
    "%": r"\%",
    "~": r"\~{}",
    ">": r"$>$",  # text mode's > < | are other glyphs (¿ ¡ —) in TeX's standard font encoding
    "<": r"$<$",
    "|": r"$|$",
}
_UNICODE = {
    "θ": r"$\theta$",
    "φ": r"$\varphi$",
    "ω": r"$\omega$",
    "λ": r"$\lambda$",
    "ζ": r"$\zeta$",
    "τ": r"$\tau$",
    "σ": r"$\sigma$",
    "±": r"$\pm$",
    "Σ": r"$\Sigma$",
    "∂": r"$\partial$",
    "∇": r"$\nabla$",
    "√": r"$\sqrt{}$",
    "²": r"$^{2}$",
    "ᵀ": r"$^{T}$",
    "⁻": r"$^{-}$",
    "¹": r"$^{1}$",
    **{c: f"$^{{{d}}}$" for c, d in zip("⁰³⁴⁵⁶⁷⁸⁹", "03456789")},  # Ω⁴ of a condition
    "½": r"$\tfrac{1}{2}$",
    "₀": r"$_{0}$",
    "−": "-",
    "→": r"$\to$",
    "·": r"$\cdot$",
    "≤": r"$\le$",
    "≥": r"$\ge$",
    "≠": r"$\neq$",
    "ẋ": r"$\dot{x}$",
    "–": "--",
    "—": "---",
    "’": "'",
    "π": r"$\pi$",
    "ε": r"$\varepsilon$",
    "δ": r"$\delta$",
    "μ": r"$\mu$",
    "α": r"$\alpha$",
    "β": r"$\beta$",
    "γ": r"$\gamma$",
    "ψ": r"$\psi$",
    "Ω": r"$\Omega$",
    "×": r"$\times$",
    "≈": r"$\approx$",
    "′": "'",
    "″": "''",
    "ρ": r"$\rho$",
    "₋": r"$_{-}$",
    "₊": r"$_{+}$",
    "ᵐ": r"$^{m}$",
    "ⁿ": r"$^{n}$",
    "∮": r"$\oint$",
    "⟨": r"$\langle$",
    "⟩": r"$\rangle$",
}


def escape(text: str) -> str:
    out = []
    previous = ""
    for char in text:
        if char == "-" and previous == "-":
            out.append("{}-")  # TeX sets '--' as an en dash: an option's name (--modes) keeps its two hyphens
        elif char in _SPECIAL:
            out.append(_SPECIAL[char])
        elif char in _UNICODE:
            out.append(_UNICODE[char])
        elif ord(char) < 128:
            out.append(char)
        elif (letter := greek(char)) is not None:
            out.append(f"${letter}$")
        else:
            out.append("?")
        previous = char
    return _merged_superscripts("".join(out))


def _merged_superscripts(text: str) -> str:
    """Neighbouring superscripts (subscripts) as one: M⁻¹ is M^{-1}, never ^{-}^{1}, and Aᵣᵢ is A_{ri}
    (TeX's "Double superscript", "Double subscript")."""
    merged = re.sub(r"([\^_])\{([^{}]*)\}(\$\$|\s*)\1\{([^{}]*)\}", r"\1{\2\4}", text)
    return merged if merged == text else _merged_superscripts(merged)


_SUBSCRIPTS = dict(zip("₀₁₂₃₄₅₆₇₈₉ₐₑₒₓₕₖₗₘₙₚₛₜᵢⱼᵣᵤᵥ", "0123456789aeoxhklmnpstijruv"))
_IDENT = re.compile(r"([A-Za-zα-ωΑ-Ω])_([A-Za-z0-9]+)\b")
_UNIT = re.compile(r"(?:rad|1)/s(?:²)?(?![A-Za-z0-9])")  # a unit in a caption: upright text, as in the headings


def _bracket(text: str, start: int) -> tuple[str, int]:
    """What the bracket opening at ``start`` holds, and the index just past its closing bracket."""
    depth, j = 0, start
    while j < len(text):
        depth += text[j] == "("
        depth -= text[j] == ")"
        if depth == 0:
            break
        j += 1
    return text[start + 1 : j], j + 1


def math_text(text: str) -> str:
    """Escape a caption, typesetting its symbols as math: θ̇ → $\\dot{\\theta}$, V_eff → $V_{\\mathrm{eff}}$; units
    (rad/s, 1/s) stay upright text.

    >>> math_text("within 0.1 rad/s of T")
    'within 0.1 rad/s of $T$'
    """
    text = unicodedata.normalize("NFD", text).replace("=\u0338", "≠")  # NFD writes ≠ as = and a stroke
    out: list[str] = []
    i = 0
    while i < len(text):
        if text.startswith("d/dt", i):
            out.append(r"$\frac{d}{dt}$")
            i += 4
            continue
        before = text[i - 1] if i else " "
        if text.startswith("det(", i) and not (before.isascii() and before.isalnum()):
            inner, end = _bracket(text, i + 3)
            out.append(f"$\\det({math_text(inner).replace('$', '')})$")  # det(K − ω²M) as math, not words
            i = end
            continue
        unit = _UNIT.match(text, i)
        if unit and not (before.isascii() and before.isalnum()):
            out.append(escape(unit.group(0)))  # rad/s, not rad/$s$: a unit is text
            i = unit.end()
            continue
        ident = _IDENT.match(text, i)
        if ident and not (before.isascii() and before.isalnum()):
            sub = ident.group(2)
            sub = rf"\mathrm{{{sub}}}" if len(sub) > 1 and not sub.isdigit() else sub
            base = _UNICODE.get(ident.group(1), greek(ident.group(1)) or ident.group(1)).strip("$")
            out.append(f"${base}_{{{sub}}}$")
            i = ident.end()
            continue
        char = text[i]
        nxt = text[i + 1] if i + 1 < len(text) else ""
        after = text[i + 1 : i + 2] or " "
        in_word = (before.isascii() and before.isalnum()) or before in "'’"
        if char.isascii() and char.isalpha() and char != "a" and not in_word:
            if not (after.isascii() and after.isalnum()) and after not in ("\u0307", "\u0308", "_"):
                out.append(f"${char}$")  # a lone letter is a symbol: T, V, q, n
                i += 1
                continue
        if nxt in ("\u0307", "\u0308"):
            base = _UNICODE.get(char, greek(char) or char).strip("$")
            accent = "dot" if nxt == "\u0307" else "ddot"
            out.append(f"$\\{accent}{{{base}}}$")
            i += 2
            continue
        if nxt == "\u0301" and char.isascii() and char.isalpha():  # Poincaré: an acute accent
            out.append(f"\\'{{{char}}}")
            i += 2
            continue
        if char in _SUBSCRIPTS:
            out.append(f"$_{{{_SUBSCRIPTS[char]}}}$")
        elif char == "√" and nxt == "(":
            inner, i = _bracket(text, i + 1)
            out.append(f"$\\sqrt{{{math_text(inner).replace('$', '')}}}$")
            continue
        else:
            out.append(escape(char))
        i += 1
    joined = _merged_superscripts(re.sub(r"\$\s*\$", " ", "".join(out)))  # neighbouring symbols share one $…$
    return re.sub(r"\$(\s*[=+/-]\s*)\$", r"\1", joined)  # and so do the operators between them


def _parts(formula) -> tuple[str | None, object]:
    """(the left-hand side as LaTeX or None, the right-hand side as sympy) of one line of the working."""
    if isinstance(formula, Labelled):
        return formula.latex or rf"\text{{{math_text(formula.label)}}}", formula.expr
    if isinstance(formula, sp.Equality):
        return tx.latex(formula.lhs), formula.rhs
    return None, formula


def _entries(symbol: str, matrix) -> list:
    """A matrix too wide for the page, entry by entry: M₁₁ = …, M₁₂ = …"""
    base = f"{{{symbol}}}" if "_" in symbol or "^" in symbol else symbol  # φ₁'s entries: {\phi_{1}}_{2}
    if any(c in symbol for c in " +-"):
        base = rf"\left({symbol}\right)"  # (K − ω₁²M)₁₂
    rows, columns = matrix.shape
    sep = "," if max(rows, columns) > 9 else ""

    def index(i: int, j: int) -> str:
        return f"{i + 1}" if columns == 1 else f"{j + 1}" if rows == 1 else f"{i + 1}{sep}{j + 1}"

    return [(f"{base}_{{{index(i, j)}}}", matrix[i, j]) for i in range(rows) for j in range(columns)]


def _rows(formula, left_room: float | None) -> list[list[str]]:
    """One formula as rows of an align (each ``lhs & rhs``), broken to fit the line: a list of formulas on
    one line (``a = 1, b = 2``) when they fit, else one a row; a matrix too wide entry by entry; a long
    right-hand side at its signs. ``left_room``: the width of the block's left column (None: the left-hand
    side goes into the right column, for a block whose left-hand sides are long)."""
    if isinstance(formula, list):
        joined = r",\quad ".join(_joined(f) for f in formula)
        if ll.width(joined) <= ll.LINE:
            return [[f"& {joined}"]]
        return [row for f in formula for row in _rows(f, None)]
    lhs, rhs = _parts(formula)
    if isinstance(rhs, sp.MatrixBase) and lhs is not None and rhs.shape[0] * rhs.shape[1] > 1:
        if ll.width(lhs + tx.latex(rhs)) + 14 > ll.LINE:
            return [row for name, entry in _entries(lhs, rhs) for row in _entry_rows(name, entry)]
    if lhs is None:
        fragments = ll.broken(rhs, ll.LINE - 20, tx.latex)
        return [[f"& {fragments[0]}"] + [rf"&\quad {f}" for f in fragments[1:]]]
    if rhs == 0 and isinstance(formula, sp.Equality) and not isinstance(formula.lhs, sp.Symbol):
        # an equation of motion, "… = 0": its left-hand side broken, "= 0" at its end
        whole = f"{lhs} = 0"
        if ll.width(whole) <= ll.LINE:
            return [[f"{lhs} &= 0"]] if left_room is not None else [[f"& {whole}"]]
        fragments = ll.broken(formula.lhs, ll.LINE - 40, tx.latex)
        fragments[-1] += " = 0"
        return [[f"& {fragments[0]}"] + [rf"&\quad {f}" for f in fragments[1:]]]
    if isinstance(formula, sp.Equality) and ll.width(lhs) > ll.LINE - 60:
        # a long left-hand side (an equation with the constraint forces on the right): both sides broken
        left = ll.broken(formula.lhs, ll.LINE - 30, tx.latex)
        right = ll.broken(rhs, ll.LINE - 30, tx.latex)
        left[-1] += " ="
        return [[f"& {left[0]}"] + [rf"&\quad {f}" for f in left[1:] + right]]
    return _entry_rows(lhs, rhs, left_room)


def _entry_rows(lhs: str, rhs, left_room: float | None = None) -> list[list[str]]:
    """``lhs = rhs`` as rows: on one when it fits, else the right-hand side broken at its signs."""
    right = tx.latex(rhs)
    own = ll.width(lhs)
    if left_room is not None:
        room = ll.LINE - left_room - 14
        if ll.width(right) <= room:
            return [[f"{lhs} &= {right}"]]
        fragments = ll.broken(rhs, room, tx.latex)
        return [[f"{lhs} &= {fragments[0]}"] + [rf"&\quad {f}" for f in fragments[1:]]]
    if own + 14 + ll.width(right) <= ll.LINE:
        return [[f"& {lhs} = {right}"]]
    room = ll.LINE - own - 14
    if room < 140:  # a long label: the formula on the lines below it
        fragments = ll.broken(rhs, ll.LINE - 30, tx.latex)
        return [[f"& {lhs} ="] + [rf"&\quad {f}" for f in fragments]]
    fragments = ll.broken(rhs, room, tx.latex)
    return [[f"& {lhs} = {fragments[0]}"] + [rf"&\quad {f}" for f in fragments[1:]]]


def _joined(formula) -> str:
    lhs, rhs = _parts(formula)
    return tx.latex(rhs) if lhs is None else f"{lhs} = {tx.latex(rhs)}"


def _aligned(formulas, left_room: float | None) -> list[str]:
    rows: list[str] = []
    for formula in formulas:
        for group in _rows(formula, left_room):
            rows += [row + r" \notag" for row in group[:-1]] + [group[-1]]
    return rows


def align(formulas, numbered: bool = True) -> list[str]:
    """Formulas as one ``align`` (``align*`` when not ``numbered``): each formula one number, at its last
    line, when numbered; every formula broken into lines that fit the page (:mod:`~vibcalc.render.latex_lines`)."""
    formulas = formulas if isinstance(formulas, (list, tuple)) else [formulas]
    if not formulas:
        return []
    env = "align" if numbered else "align*"
    lefts = [_parts(f)[0] for f in formulas if not isinstance(f, list)]
    widest = max((ll.width(left) for left in lefts if left is not None), default=0.0)
    # the left column is as wide as its widest entry: a long label would push every right-hand side off
    left_room = widest if widest <= 110 else None
    rows = _aligned(formulas, left_room)
    if left_room is not None and any(row.startswith("& ") for row in rows):
        rows = _aligned(formulas, None)  # a row set in the right column alone: all of them there, as a list
    body = greek_math(" \\\\\n".join(rows))  # a Greek letter written into a formula's text (ψ'(0) = 0)
    return [rf"\begin{{{env}}}", body, rf"\end{{{env}}}"]


def _cell(column: d.Column, value) -> str:
    text = tx.cell_text(column, value, lambda e: f"${tx.latex(e)}$")
    if column.kind == "expr" and value is not None:
        return greek_math(text)  # a Greek coordinate name (a Timoshenko beam's ψ(L/4)): pdflatex stops at ψ
    if column.kind == "code" and value is not None:
        return rf"\texttt{{{escape(text)}}}"
    return math_text(text) if text != "-" else "--"


def _heading(column: d.Column) -> str:
    """A column heading: a symbol (ω, f, ζ, ω_d) as math, words as text, then the unit."""
    label = column.label
    shown = f"${label}$" if len(label) == 1 and label.isascii() else math_text(label)
    return shown + (f" [{escape(column.unit)}]" if column.unit else "")


def _text_width(cell: str) -> float:
    """A table cell's width in points: its math as math, its words at about 5 pt a character."""
    return ll.width(r"\text{" + cell + "}")


def _column_width(heading: str, cells: list[str]) -> float:
    return max([_text_width(heading), *(_text_width(c) for c in cells)]) + 12.0  # \tabcolsep on each side


def _table(block: d.Table) -> list[str]:
    """A table that fits the page: a long closed form is set below it, in a list of displayed formulas
    (the table says "below"); columns that still do not fit go on into a second table, the first
    column (the mode) repeated."""
    shown = block.shown_columns()
    columns = [block.columns[i] for i in shown]
    cells = [[_cell(c, row[i]) for i, c in zip(shown, columns)] for row in block.rows]
    headings = [_heading(c) for c in columns]
    widths = [_column_width(h, [r[j] for r in cells]) for j, h in enumerate(headings)]
    below: list[tuple[str, object]] = []
    if sum(widths) > ll.TEXT_WIDTH:
        for j, column in enumerate(columns):
            if column.kind != "expr" or widths[j] <= 90:
                continue
            for row, values in zip(cells, block.rows):
                value = values[shown[j]]
                if value is not None and not isinstance(value, float):
                    name = math_text(f"{column.label}, {block.columns[0].label} {values[0]}")
                    below.append((rf"\text{{{name}}}", value))
                    row[j] = "below"
            widths[j] = _column_width(headings[j], [r[j] for r in cells])
    groups: list[list[int]] = [[]]
    used = 0.0
    for j, w in enumerate(widths):
        if groups[-1] and used + w > ll.TEXT_WIDTH:
            groups.append([0] if j else [])
            used = widths[0]
        groups[-1].append(j)
        used += w
    title = rf"\textbf{{{math_text(block.title[0].upper() + block.title[1:])}}}\\[2pt]"
    out = [r"\begin{center}", title]
    for k, group in enumerate(groups):
        spec = "".join("r" if columns[j].kind == "number" else "l" for j in group)
        if k:
            out.append(r"\\[6pt]")
        out += [rf"\begin{{tabular}}{{{spec}}}", " & ".join(headings[j] for j in group) + r" \\", r"\hline"]
        out += [" & ".join(row[j] for j in group) + r" \\" for row in cells]
        out.append(r"\end{tabular}")
    out.append(r"\end{center}")
    if below:
        out += align([Labelled("", value, latex=name) for name, value in below], numbered=False)
    return out


PREAMBLE = (
    r"\documentclass{article}",
    r"\usepackage[utf8]{inputenc}",
    r"\usepackage{amsmath}",
    r"\usepackage{amssymb}",
    r"\allowdisplaybreaks",  # a display longer than the page (six broken closed forms) goes on over the next
    r"\begin{document}",
)


FRAGMENT_NEEDS = " -- needs \\usepackage{amsmath} and, for displays longer than a page, \\allowdisplaybreaks"


def render_latex(doc: d.Document, options: RenderOptions) -> str:
    """A complete LaTeX document (``options.fragment``: the body only)."""
    lines = [f"% vibcalc {doc.command}: {escape(doc.file)}" + (FRAGMENT_NEEDS if options.fragment else "")]
    if not options.fragment:
        lines += PREAMBLE
    for block in doc.blocks:
        if isinstance(block, d.Summary):
            lines += [rf"\section*{{\raggedright {escape(block.title)}}}", math_text(block.sentence + "."), ""]
        elif isinstance(block, d.Statement):
            label = math_text(block.label[0].upper() + block.label[1:])
            values = r",\ ".join(
                f"{tx.latex(f.lhs)} = {tx.latex(f.rhs)}" + tx.beside(block.number_of(i), r" \approx ")
                for i, f in enumerate(block.formulas)
            )
            words = f" ({math_text(block.words)})" if block.words else ""  # a condition's symbols as math
            lines += [rf"\par\noindent {label}: ${values}${words}.", ""]
        elif isinstance(block, d.Table):
            lines += _table(block) + [""]
        elif isinstance(block, d.Heading):
            lines.append(rf"\subsection*{{{math_text(block.text)}}}")
        elif isinstance(block, d.Equations):
            lines.append(rf"\subsection*{{{math_text(block.title)}}}")
            if block.explanation:
                lines.append(r"\emph{" + math_text(block.explanation) + "}")
            lines += align(list(block.formulas), block.numbered) + [""]
        elif isinstance(block, d.Matrix):
            lines += align([sp.Eq(sp.Symbol(block.symbol), block.matrix, evaluate=False)], numbered=False)
        elif isinstance(block, d.Note):
            text = math_text(block.text[0].upper() + block.text[1:])
            lines.append(rf"\par\emph{{Note: {text}}}" if block.kind == "note" else rf"\par {text}.")
        elif isinstance(block, d.Verdict):
            lines += [
                rf"\par\noindent\textbf{{Verdict: {d.verdict_word(block.passed)}}} -- {math_text(block.text)}.",
                "",
            ]
    if not options.fragment:
        lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"
