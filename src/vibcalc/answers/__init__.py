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
Adding a question is one module, one line in :data:`QUESTIONS` and its names in ``_WHERE``.

Each question's module is imported when one of its names is first asked for (PEP 562): a command imports
its own answer alone (``freq`` neither ``verify`` nor ``sweep`` nor ``derive``: ≈ 35 ms of a 1-DOF run's
start on an idle machine). ``check`` is imported at once, because its function shares its module's name
(an import of the module would put the module where the function is).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from vibcalc.answers.answer import Answer
from vibcalc.answers.check import ProblemCheck, check
from vibcalc.answers.running import check_mode_count
from vibcalc.records import frozen_record

if TYPE_CHECKING:
    from vibcalc.answers.backbone import BackboneCurve, backbone_curve
    from vibcalc.answers.cycle import SelfExcitedOscillation, self_excited_oscillation
    from vibcalc.answers.derive import Derivation, derivation
    from vibcalc.answers.expect import CheckedAnswers, expected
    from vibcalc.answers.freq import Frequencies, FrequencyNumbers, analysed, frequencies, frequency_numbers
    from vibcalc.answers.modes import ModeShapes, mode_shapes, shapes_analysed
    from vibcalc.answers.nonlinear_response import NonlinearForcedResponse, nonlinear_forced_response
    from vibcalc.answers.response import ForcedResponse, forced_response
    from vibcalc.answers.simulate import SimulatedMotion, simulation
    from vibcalc.answers.sweep import ParameterSweep, parameter_sweep
    from vibcalc.answers.verify import Verification, verification

_WHERE = {  # a name -> the module of the question it belongs to, imported on first use
    "BackboneCurve": "backbone",
    "backbone_curve": "backbone",
    "SelfExcitedOscillation": "cycle",
    "self_excited_oscillation": "cycle",
    "Derivation": "derive",
    "derivation": "derive",
    "CheckedAnswers": "expect",
    "expected": "expect",
    "Frequencies": "freq",
    "analysed": "freq",
    "frequencies": "freq",
    "FrequencyNumbers": "freq",
    "frequency_numbers": "freq",
    "ModeShapes": "modes",
    "mode_shapes": "modes",
    "shapes_analysed": "modes",
    "NonlinearForcedResponse": "nonlinear_response",
    "nonlinear_forced_response": "nonlinear_response",
    "ForcedResponse": "response",
    "forced_response": "response",
    "SimulatedMotion": "simulate",
    "simulation": "simulate",
    "ParameterSweep": "sweep",
    "parameter_sweep": "sweep",
    "Verification": "verify",
    "verification": "verify",
}


def __getattr__(name: str) -> Any:
    """A question's name, its module imported now; ``QUESTIONS`` (every question's module)."""
    if name == "QUESTIONS":
        found: Any = _questions()
    elif name in _WHERE:
        found = getattr(_imported(_WHERE[name]), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = found
    return found


@frozen_record
class Question:
    """A question vibcalc answers: its name (the command), the function computing its answer, the answer's class."""

    name: str
    compute: Callable[..., Answer]
    answer: type[Answer]


def _questions() -> dict[str, Question]:
    """Every question by name: ``QUESTIONS["freq"].compute(problem)`` is a :class:`Frequencies` (each
    question's module imported)."""
    found = globals().get("QUESTIONS")
    if found is not None:
        return found
    pairs = [
        ("check", "check", "ProblemCheck"),
        ("freq", "frequencies", "Frequencies"),
        ("modes", "mode_shapes", "ModeShapes"),
        ("derive", "derivation", "Derivation"),
        ("verify", "verification", "Verification"),
        ("response", "forced_response", "ForcedResponse"),
        ("sweep", "parameter_sweep", "ParameterSweep"),
        ("simulate", "simulation", "SimulatedMotion"),
        ("expect", "expected", "CheckedAnswers"),
        ("backbone", "backbone_curve", "BackboneCurve"),
        ("cycle", "self_excited_oscillation", "SelfExcitedOscillation"),
    ]
    here = sys.modules[__name__]
    found = {name: Question(name, getattr(here, compute), getattr(here, answer)) for name, compute, answer in pairs}
    globals()["QUESTIONS"] = found
    return found


def import_question(command: str) -> None:
    """Import the module of the command's question now (before a file's deadline starts), if it has one."""
    if command in _WHERE.values() or command == "check":
        _imported(command)


def _imported(module: str) -> Any:
    """``vibcalc.answers.<module>``, imported as an import statement imports it (``-X importtime`` shows it)."""
    return __import__(f"{__name__}.{module}", fromlist=["__name__"])


QUESTIONS: dict[str, Question]  # made by __getattr__ on first use (no value here, so that it is asked for)


def question(name: str) -> Question:
    """The question of that name (a KeyError names an unknown one).

    >>> question("freq").answer.__name__
    'Frequencies'
    """
    return _questions()[name]


__all__ = [
    "QUESTIONS",
    "Answer",
    "BackboneCurve",
    "CheckedAnswers",
    "Derivation",
    "ForcedResponse",
    "Frequencies",
    "FrequencyNumbers",
    "ModeShapes",
    "NonlinearForcedResponse",
    "ParameterSweep",
    "ProblemCheck",
    "Question",
    "SelfExcitedOscillation",
    "SimulatedMotion",
    "Verification",
    "analysed",
    "backbone_curve",
    "check",
    "check_mode_count",
    "derivation",
    "self_excited_oscillation",
    "expected",
    "forced_response",
    "frequencies",
    "frequency_numbers",
    "import_question",
    "mode_shapes",
    "nonlinear_forced_response",
    "parameter_sweep",
    "question",
    "shapes_analysed",
    "simulation",
    "verification",
]
