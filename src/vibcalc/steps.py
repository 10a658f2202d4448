"""Steps of the working: data recorded by the core, drawn by the renderers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass
class Step:
    """One line of the blackboard: a title, a formula (sympy object, or a list
    of them shown one per line) and a one-line explanation."""

    title: str
    formula: Any
    explanation: str = ""
    stage: str = ""  # e.g. "constraints", "energies", "lagrange", "equilibrium"


@dataclass
class Labelled:
    """``label = expr`` where the label is not an expression: words, or a
    partial derivative written as a person writes it. ``latex`` is the
    label's LaTeX form (the text form, escaped, when not given)."""

    label: str
    expr: Any
    latex: str | None = None


def dotted(name: str, order: int = 1) -> str:
    """``x`` → ``ẋ``, ``theta`` → ``θ̇`` (combining dots), for labels."""
    import sympy as sp

    base = sp.pretty(sp.Symbol(name), use_unicode=True)
    return base + ("\u0307" if order == 1 else "\u0308")


def partial(of: str, wrt: str, velocity: bool = False, time_derivative: bool = False) -> tuple[str, str]:
    """Text and LaTeX of ∂of/∂wrt (∂L/∂ẋ), optionally inside d/dt( )."""
    import sympy as sp

    wrt_text = dotted(wrt) if velocity else sp.pretty(sp.Symbol(wrt), use_unicode=True)
    wrt_latex = sp.latex(sp.Symbol(wrt))
    if velocity:
        wrt_latex = rf"\dot{{{wrt_latex}}}"
    text = f"∂{of}/∂{wrt_text}"
    latex = rf"\frac{{\partial {of}}}{{\partial {wrt_latex}}}"
    if time_derivative:
        text = f"d/dt({text})"
        latex = rf"\frac{{d}}{{dt}} {latex}"
    return text, latex


class StepLog(list):
    """An ordered list of :class:`Step`.

    ``add`` takes the formula, or a function that makes it: with recording
    off (a command that shows no working) the function is never called, so
    no time goes into tidying formulas nobody reads.
    """

    def __init__(self, recording: bool = True):
        super().__init__()
        self.recording = recording

    def add(self, stage: str, title: str, formula: Any, explanation: str = "") -> Step | None:
        if not self.recording:
            return None
        if callable(formula):
            formula = formula()
        step = Step(title, formula, explanation, stage)
        self.append(step)
        return step
