"""Steps of the working: plain data built by :mod:`vibcalc.working`, drawn by the renderers."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Step:
    """One line of the blackboard: a title, a formula (sympy object, or a list
    of them shown one per line) and a one-line explanation."""

    title: str
    formula: Any
    explanation: str = ""
    stage: str = ""  # e.g. "constraints", "energies", "lagrange", "equilibrium"


@dataclass(frozen=True)
class Labelled:
    """``label = expr`` where the label is not an expression: words, or a
    partial derivative written as a person writes it. ``latex`` is the
    label's LaTeX form (the text form, escaped, when not given)."""

    label: str
    expr: Any
    latex: str | None = None


def dotted(name: str, order: int = 1) -> str:
    """``x`` → ``ẋ``, ``theta`` → ``θ̇`` (combining dots), for labels.

    >>> dotted("x") == "x\u0307"
    True
    """
    import sympy as sp

    base = sp.pretty(sp.Symbol(name), use_unicode=True)
    return base + ("\u0307" if order == 1 else "\u0308")


def partial(of: str, wrt: str, velocity: bool = False, time_derivative: bool = False) -> tuple[str, str]:
    """Text and LaTeX of ∂of/∂wrt (∂L/∂ẋ), optionally inside d/dt( ).

    >>> print(partial("L", "x")[1])
    \\frac{\\partial L}{\\partial x}
    """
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
