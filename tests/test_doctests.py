"""The docstrings' examples of the core run and hold."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "vibcalc.deadline",
    "vibcalc.steps",
    "vibcalc.working",
    "vibcalc.answers",
    "vibcalc.answers.check",
    "vibcalc.answers.freq",
    "vibcalc.answers.derive",
    "vibcalc.answers.response",
    "vibcalc.answers.sweep",
    "vibcalc.answers.running",
    "vibcalc.working.answer_notes",
    "vibcalc.result",
    "vibcalc.notebook",
    "vibcalc.mechanics.constraints",
    "vibcalc.mechanics.energies",
    "vibcalc.mechanics.lagrange",
    "vibcalc.mechanics.tidy",
    "vibcalc.analysis",
    "vibcalc.analysis.forms",
    "vibcalc.analysis.equilibrium",
    "vibcalc.analysis.linearize",
    "vibcalc.analysis.modal",
    "vibcalc.analysis.closed_forms",
    "vibcalc.analysis.support",
    "vibcalc.analysis.ordering",
    "vibcalc.mechanics.newton",
    "vibcalc.lang.answer",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
