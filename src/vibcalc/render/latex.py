"""LaTeX: the working as a document fragment (amsmath ``align*``).

The fragment needs ``\\usepackage{amsmath}``; text is escaped and the few
Unicode symbols of the explanations are spelled as LaTeX math.
"""

from __future__ import annotations

import sympy as sp

from vibcalc.render import RenderOptions
from vibcalc.render import text as tx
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
    "±": r"$\pm$",
    "Σ": r"$\Sigma$",
    "∂": r"$\partial$",
    "∇": r"$\nabla$",
    "√": r"$\surd$",
    "²": r"$^2$",
    "ᵀ": r"$^{T}$",
    "₀": r"$_0$",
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
}


def escape(text: str) -> str:
    out = []
    for char in text:
        if char in _SPECIAL:
            out.append(_SPECIAL[char])
        elif char in _UNICODE:
            out.append(_UNICODE[char])
        elif ord(char) < 128:
            out.append(char)
        else:
            out.append("?")
    return "".join(out)


def _line(formula) -> str:
    if isinstance(formula, Labelled):
        label = formula.latex or rf"\text{{{escape(formula.label)}}}"
        return rf"{label} &= {tx.latex(formula.expr)}"
    if isinstance(formula, sp.Equality):
        return f"{tx.latex(formula.lhs)} &= {tx.latex(formula.rhs)}"
    if isinstance(formula, list):
        return r",\quad ".join(_line(f).replace("&", "") for f in formula)
    return f"& {tx.latex(formula)}"


def align(formulas) -> list[str]:
    formulas = formulas if isinstance(formulas, list) else [formulas]
    if not formulas:
        return []
    body = " \\\\\n".join(_line(f) for f in formulas)
    return [r"\begin{align*}", body, r"\end{align*}"]


def _modes_table(report, options) -> list[str]:
    unit = options.unit
    label = {"rad/s": r"$\omega$ [rad/s]", "hz": "$f$ [Hz]", "rpm": "$n$ [rpm]"}[unit]
    lines = [
        r"\begin{tabular}{rllll}",
        rf"mode & $\omega$ closed form & {label} & period [s] & kind \\",
        r"\hline",
    ]
    for mode in report.modes:
        closed = f"${tx.latex(mode.closed_form)}$" if mode.closed_form is not None else "--"
        lines.append(
            f"{mode.index} & {closed} & {tx.number(tx.in_unit(mode.omega, unit))} & "
            f"{tx.number(mode.period)} & {escape(tx.mode_kind_short(mode))}"
            + (f"; {escape(tx.damped_mode_text(mode))}" if mode.modulus is not None else "")
            + " \\\\"
        )
    lines.append(r"\end{tabular}")
    return lines


def render_latex(report, options: RenderOptions) -> str:
    lines = [
        f"% vibcalc {report.command}: {escape(report.file)} -- needs \\usepackage{{amsmath}}",
        rf"\section*{{{escape(report.title)}}}",
        escape(tx.dof_sentence(report) + "."),
        "",
    ]
    if report.command == "derive" and report.show_steps:
        for step in report.steps:
            lines.append(rf"\subsection*{{{escape(step.title)}}}")
            if step.explanation:
                lines.append(r"\emph{" + escape(step.explanation) + "}")
            lines.extend(align(step.formula))
            lines.append("")
    elif report.command == "derive":
        lines.append(r"\subsection*{Equations of motion}")
        lines.extend(align(report.equations))
    elif report.command in ("freq", "modes", "verify"):
        if report.equilibrium is not None:
            lines.append(r"\subsection*{Equilibrium}")
            lines.extend(align([sp.Eq(sp.Symbol(k), v) for k, v in report.equilibrium.named().items()]))
        lines.append(r"\subsection*{Natural frequencies}")
        lines.extend(_modes_table(report, options))
    elif report.command == "check":
        lines.append(r"\begin{itemize}")
        for kind, text in report.elements:
            lines.append(rf"\item {escape(kind)}: \texttt{{{escape(text)}}}")
        lines.append(r"\end{itemize}")
    if report.modes and report.command == "derive":
        lines.append(r"\subsection*{Natural frequencies}")
        lines.extend(_modes_table(report, options))
    for note in report.notes:
        lines.append(rf"\par\emph{{Note: {escape(note)}}}")
    return "\n".join(lines) + "\n"
