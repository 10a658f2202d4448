"""LaTeX: a complete document (``--fragment``: the body only, which needs amsmath).

Equations are numbered (``align``); text is escaped, and the symbols of the
captions (θ̇, ω², V_eff, √) are typeset as math.
"""

from __future__ import annotations

import re
import unicodedata

import sympy as sp

from vibcalc import document as d
from vibcalc.render import text as tx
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
    "½": r"$\tfrac{1}{2}$",
    "₀": r"$_{0}$",
    "−": "-",
    "→": r"$\to$",
    "·": r"$\cdot$",
    "≤": r"$\le$",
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


def math_text(text: str) -> str:
    """Escape a caption, typesetting its symbols as math: θ̇ → $\\dot{\\theta}$, V_eff → $V_{\\mathrm{eff}}$."""
    text = unicodedata.normalize("NFD", text)
    out: list[str] = []
    i = 0
    while i < len(text):
        if text.startswith("d/dt", i):
            out.append(r"$\frac{d}{dt}$")
            i += 4
            continue
        ident = _IDENT.match(text, i)
        before = text[i - 1] if i else " "
        if ident and not (before.isascii() and before.isalnum()):
            sub = ident.group(2)
            sub = rf"\mathrm{{{sub}}}" if len(sub) > 1 and not sub.isdigit() else sub
            base = _UNICODE.get(ident.group(1), ident.group(1)).strip("$")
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
            base = _UNICODE.get(char, char).strip("$")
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
            depth, j = 0, i + 1
            while j < len(text):
                depth += text[j] == "("
                depth -= text[j] == ")"
                if depth == 0:
                    break
                j += 1
            inner = math_text(text[i + 2 : j]).replace("$", "")
            out.append(f"$\\sqrt{{{inner}}}$")
            i = j + 1
            continue
        else:
            out.append(escape(char))
        i += 1
    joined = _merged_superscripts(re.sub(r"\$\s*\$", " ", "".join(out)))  # neighbouring symbols share one $…$
    return re.sub(r"\$(\s*[=+/-]\s*)\$", r"\1", joined)  # and so do the operators between them


def _line(formula) -> str:
    if isinstance(formula, Labelled):
        label = formula.latex or rf"\text{{{math_text(formula.label)}}}"
        return rf"{label} &= {tx.latex(formula.expr)}"
    if isinstance(formula, sp.Equality):
        return f"{tx.latex(formula.lhs)} &= {tx.latex(formula.rhs)}"
    if isinstance(formula, list):
        return r",\quad ".join(_line(f).replace("&", "") for f in formula)
    return f"& {tx.latex(formula)}"


def align(formulas, numbered: bool = True) -> list[str]:
    formulas = formulas if isinstance(formulas, (list, tuple)) else [formulas]
    if not formulas:
        return []
    env = "align" if numbered else "align*"
    body = " \\\\\n".join(_line(f) for f in formulas)
    return [rf"\begin{{{env}}}", body, rf"\end{{{env}}}"]


def _cell(column: d.Column, value) -> str:
    text = tx.cell_text(column, value, lambda e: f"${tx.latex(e)}$")
    if column.kind == "expr" and value is not None:
        return text
    if column.kind == "code" and value is not None:
        return rf"\texttt{{{escape(text)}}}"
    return math_text(text) if text != "-" else "--"


def _heading(column: d.Column) -> str:
    """A column heading: a symbol (ω, f, ζ, ω_d) as math, words as text, then the unit."""
    label = column.label
    shown = f"${label}$" if len(label) == 1 and label.isascii() else math_text(label)
    return shown + (f" [{escape(column.unit)}]" if column.unit else "")


def _table(block: d.Table) -> list[str]:
    shown = block.shown_columns()
    columns = [block.columns[i] for i in shown]
    spec = "".join("r" if c.kind == "number" else "l" for c in columns)
    lines = [
        r"\begin{center}",
        rf"\textbf{{{math_text(block.title[0].upper() + block.title[1:])}}}\\[2pt]",
        rf"\begin{{tabular}}{{{spec}}}",
        " & ".join(_heading(c) for c in columns) + r" \\",
        r"\hline",
    ]
    for row in block.rows:
        lines.append(" & ".join(_cell(c, row[i]) for i, c in zip(shown, columns)) + r" \\")
    return lines + [r"\end{tabular}", r"\end{center}"]


PREAMBLE = (
    r"\documentclass{article}",
    r"\usepackage[utf8]{inputenc}",
    r"\usepackage{amsmath}",
    r"\usepackage{amssymb}",
    r"\begin{document}",
)


def render_latex(doc: d.Document, options: RenderOptions) -> str:
    """A complete LaTeX document (``options.fragment``: the body only)."""
    lines = [
        f"% vibcalc {doc.command}: {escape(doc.file)}" + (" -- needs \\usepackage{amsmath}" if options.fragment else "")
    ]
    if not options.fragment:
        lines += PREAMBLE
    for block in doc.blocks:
        if isinstance(block, d.Summary):
            lines += [rf"\section*{{{escape(block.title)}}}", math_text(block.sentence + "."), ""]
        elif isinstance(block, d.Statement):
            label = math_text(block.label[0].upper() + block.label[1:])
            values = r",\ ".join(f"{tx.latex(f.lhs)} = {tx.latex(f.rhs)}" for f in block.formulas)
            words = f" ({escape(block.words)})" if block.words else ""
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
                rf"\par\noindent\textbf{{Verdict: {'pass' if block.passed else 'FAIL'}}} -- {math_text(block.text)}.",
                "",
            ]
    if not options.fragment:
        lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"
