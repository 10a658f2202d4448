"""Markdown with ``$…$`` math, for notes and reports."""

from __future__ import annotations

import sympy as sp

from vibcalc.render import RenderOptions
from vibcalc.render import text as tx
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


def _modes_table(report, options) -> list[str]:
    unit = options.unit
    lines = [
        f"| mode | ω closed form | {tx.UNIT_LABELS[unit]} | period [s] | kind |",
        "|---:|---|---:|---:|---|",
    ]
    for mode in report.modes:
        closed = f"${tx.latex(mode.closed_form)}$" if mode.closed_form is not None else "–"
        lines.append(
            f"| {mode.index} | {_cell(closed)} | {tx.number(tx.in_unit(mode.omega, unit))} | "
            f"{tx.number(mode.period)} | {tx.mode_kind_short(mode)}"
            + (f"; {_cell(tx.damped_mode_text(mode))}" if mode.modulus is not None else "")
            + " |"
        )
    return lines


def render_markdown(report, options: RenderOptions) -> str:
    lines = [
        f"# {report.title}",
        "",
        f"`{report.file}` — {tx.dof_sentence(report)}.",
        "",
    ]
    if report.command == "derive" and report.show_steps:
        for number, step in enumerate(report.steps, start=1):
            lines.append(f"## {number}. {step.title}")
            lines.append("")
            if step.explanation:
                lines.append(f"*{step.explanation}*")
                lines.append("")
            formulas = step.formula if isinstance(step.formula, list) else [step.formula]
            for formula in formulas:
                lines.append(f"- {_math(formula)}")
            lines.append("")
    elif report.command == "derive":
        lines.append("## Equations of motion")
        lines.append("")
        lines.extend(f"- {_math(eq)}" for eq in report.equations)
        lines.append("")
    elif report.command in ("freq", "modes"):
        if report.equilibrium is not None:
            eq = report.equilibrium
            values = ", ".join(_math(sp.Eq(sp.Symbol(k), v)) for k, v in eq.named().items())
            lines += [f"Equilibrium: {values} ({eq.stability}).", ""]
            for other in tx.other_equilibria(report):
                values = ", ".join(_math(sp.Eq(sp.Symbol(k), v)) for k, v in other.named().items())
                lines += [f"Other equilibrium: {values} ({other.stability}).", ""]
        lines += ["## Natural frequencies", ""] + _modes_table(report, options) + [""]
        lines += [f"{sentence[0].upper()}{sentence[1:]}." for sentence in tx.mode_sentences(report)]
        if report.command == "modes":
            shaped = [md for md in report.modes if md.shape is not None]
            if shaped:
                lines += [
                    "## Mode shapes",
                    "",
                    "| coordinate | " + " | ".join(f"mode {md.index}" for md in shaped) + " |",
                    "|---|" + "---:|" * len(shaped),
                ]
                for i, name in enumerate(report.modal_coordinates):
                    lines.append(f"| {name} | " + " | ".join(tx.number(md.shape[i], 5) for md in shaped) + " |")
                lines.append("")
    elif report.command == "verify":
        lines += ["| mode | quantity | predicted | simulated | rel. error | verdict |", "|---:|---|---:|---:|---:|---|"]
        for c in report.checks:
            verdict = "pass" if c.passed else ("not measured" if c.passed is None else "**FAIL**")
            lines.append(
                f"| {c.index} | {c.quantity} | {tx.number(c.predicted, 8)} | {tx.number(c.simulated, 8)} | "
                f"{tx.number(c.error, 2)} | {verdict} |"
            )
        lines.append("")
    elif report.command == "check":
        lines += ["| kind | statement |", "|---|---|"]
        lines += [f"| {kind} | `{_cell(text)}` |" for kind, text in report.elements]
        lines.append("")
    if report.modes and report.command == "derive":
        lines += ["## Natural frequencies", ""] + _modes_table(report, options) + [""]
    for note in report.notes:
        lines.append(f"> Note: {note}")
    return "\n".join(lines).rstrip("\n") + "\n"
