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


class StepLog(list):
    """An ordered list of :class:`Step` with a convenience ``add``."""

    def add(self, stage: str, title: str, formula: Any, explanation: str = "") -> Step:
        step = Step(title, formula, explanation, stage)
        self.append(step)
        return step
