"""The answers: one module per question vibcalc answers, each with a frozen, typed result.

A question's module holds its answer class (a frozen :class:`~vibcalc.answers.answer.Answer`),
the function that computes it from the stages (:mod:`vibcalc.analysis` and the checkers
:mod:`vibcalc.verify`, :mod:`vibcalc.expect`, :mod:`vibcalc.time_response`), its blocks for the
document (:mod:`vibcalc.document`), its ``-q`` lines and its ``to_dict()``, from which the JSON
output comes (docs/json.md). An answer is built once and never changed: ``verify`` builds a
:class:`~vibcalc.answers.verify.Verification` from a
:class:`~vibcalc.answers.freq.Frequencies` answer and its checks.

The parts answers share (the problem's summary, the equilibria, the matrices, the modes) are small
frozen classes in :mod:`vibcalc.answers.parts`, their blocks in :mod:`vibcalc.answers.blocks`.
Adding a question is one module and one line in :data:`QUESTIONS`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from vibcalc.answers.answer import Answer
from vibcalc.answers.backbone import BackboneCurve, backbone_curve
from vibcalc.answers.check import ProblemCheck, check
from vibcalc.answers.derive import Derivation, derivation
from vibcalc.answers.expect import CheckedAnswers, expected
from vibcalc.answers.freq import Frequencies, analysed, frequencies
from vibcalc.answers.modes import ModeShapes, mode_shapes, shapes_analysed
from vibcalc.answers.nonlinear_response import NonlinearForcedResponse, nonlinear_forced_response
from vibcalc.answers.response import ForcedResponse, forced_response
from vibcalc.answers.running import check_mode_count
from vibcalc.answers.simulate import SimulatedMotion, simulation
from vibcalc.answers.sweep import ParameterSweep, parameter_sweep
from vibcalc.answers.verify import Verification, verification


@dataclass(frozen=True)
class Question:
    """A question vibcalc answers: its name (the command), the function computing its answer, the answer's class."""

    name: str
    compute: Callable[..., Answer]
    answer: type[Answer]


QUESTIONS: dict[str, Question] = {
    question.name: question
    for question in (
        Question("check", check, ProblemCheck),
        Question("freq", frequencies, Frequencies),
        Question("modes", mode_shapes, ModeShapes),
        Question("derive", derivation, Derivation),
        Question("verify", verification, Verification),
        Question("response", forced_response, ForcedResponse),
        Question("sweep", parameter_sweep, ParameterSweep),
        Question("simulate", simulation, SimulatedMotion),
        Question("expect", expected, CheckedAnswers),
        Question("backbone", backbone_curve, BackboneCurve),
    )
}
"""Every question by name: ``QUESTIONS["freq"].compute(problem)`` is a :class:`Frequencies`."""


def question(name: str) -> Question:
    """The question of that name (a KeyError names an unknown one).

    >>> question("freq").answer.__name__
    'Frequencies'
    """
    return QUESTIONS[name]


__all__ = [
    "QUESTIONS",
    "Answer",
    "BackboneCurve",
    "CheckedAnswers",
    "Derivation",
    "ForcedResponse",
    "Frequencies",
    "ModeShapes",
    "NonlinearForcedResponse",
    "ParameterSweep",
    "ProblemCheck",
    "Question",
    "SimulatedMotion",
    "Verification",
    "analysed",
    "backbone_curve",
    "check",
    "check_mode_count",
    "derivation",
    "expected",
    "forced_response",
    "frequencies",
    "mode_shapes",
    "nonlinear_forced_response",
    "parameter_sweep",
    "question",
    "shapes_analysed",
    "simulation",
    "verification",
]
