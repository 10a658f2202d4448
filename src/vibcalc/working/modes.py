"""The working of the modes: the characteristic equation and the frequencies."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Step

if TYPE_CHECKING:
    from vibcalc.analysis import (
        ClosedForms,
        Mode,
    )


def characteristic_steps(closed: ClosedForms) -> list[Step]:
    """det(K − ω²M) = 0, when it was formed."""
    if closed.characteristic is None:
        return []
    explanation = "det(K − ω²M) = 0"
    if closed.diagonal:
        explanation += "; M and K are diagonal, so the coordinates are already modal"
    return [Step("Characteristic equation", closed.characteristic, explanation, "modes")]


def frequency_steps(modes: Iterable[Mode]) -> list[Step]:
    """ω of each mode, closed form where there is one, with the rigid-body and unstable modes in words."""
    modes = list(modes)
    formulas = []
    for mode in modes:
        symbol = sp.Symbol(f"omega_{mode.index}")
        if mode.closed_form is not None:
            formulas.append(sp.Eq(symbol, mode.closed_form))
        elif mode.omega is not None:
            formulas.append(sp.Eq(symbol, sp.Float(mode.omega, 6)))
    words = []
    for mode in modes:
        if mode.kind == "rigid-body":
            words.append(f"mode {mode.index} is a rigid-body mode (ω = 0): the system moves freely along it")
        elif mode.kind == "unstable":
            words.append(f"mode {mode.index} is unstable (ω² < 0): small motions grow")
    return [
        Step(
            "Natural frequencies",
            formulas,
            "; ".join(words) or "ω = √(ω²) for each root of the characteristic equation",
            "modes",
        )
    ]
