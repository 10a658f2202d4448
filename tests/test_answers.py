"""The answers: one frozen answer per question, built once; notes chosen by kind; the registry; the API's view."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import vibcalc
from vibcalc import answers
from vibcalc.answers.parts import ORDER
from vibcalc.lang.build import load
from vibcalc.working import NoteKind

SPRING = "coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\n"
FORCED = SPRING.replace("k = 4", "k = 4, F0 = 2, w = 1") + "force F0*cos(w*t) on x\n"


def test_every_question_is_registered_with_its_answer_class():
    assert set(answers.QUESTIONS) == {
        "check",
        "freq",
        "modes",
        "derive",
        "verify",
        "response",
        "sweep",
        "simulate",
        "expect",
        "backbone",
        "cycle",
    }
    for name, question in answers.QUESTIONS.items():
        assert question.name == name
        assert issubclass(question.answer, answers.Answer)
        assert dataclasses.is_dataclass(question.answer)
    assert answers.question("freq").compute(load(SPRING)).modes[0].omega == 2.0


def test_an_answer_is_frozen():
    answer = answers.frequencies(load(SPRING))
    with pytest.raises(dataclasses.FrozenInstanceError):
        answer.notes = ()  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        answer.findings.modal.modes = ()  # type: ignore[misc]


def test_verify_builds_its_answer_from_a_frequencies_answer_and_leaves_that_unchanged():
    answer = answers.verification(load(SPRING))
    assert isinstance(answer.frequencies, answers.Frequencies)
    assert answer.command == "verify" and answer.frequencies.command == "freq"
    assert answer.passed is True and [c.passed for c in answer.checks] == [True]
    assert answer.checks[0].simulated == pytest.approx(2.0, rel=1e-6)  # ω = √(k/m), by hand
    assert "verification" in answer.to_dict() and "verification" not in answer.frequencies.to_dict()


def test_the_json_keys_come_in_the_schemas_one_order():
    for answer in (
        answers.frequencies(load(SPRING)),
        answers.derivation(load(SPRING), show_steps=True),
        answers.forced_response(load(FORCED), points=20),
    ):
        keys = [key for key in answer.to_dict() if key != "symbols"]
        assert keys == sorted(keys, key=ORDER.index)


def test_notes_are_chosen_by_kind_not_by_their_words():
    freq = answers.frequencies(load(FORCED))
    assert [note.kind for note in freq.notes] == [NoteKind.EXCITATION]
    response = answers.forced_response(load(FORCED), points=20)
    assert response.notes == ()  # the excitation is response's answer, not a note
    motion = answers.simulation(load(FORCED), until=0.5, every=0.1)
    assert [note.kind for note in motion.notes] == [NoteKind.FORCES_ACT]


def test_quiet_lines_come_from_the_answer():
    assert answers.check(load(SPRING)).quiet("rad/s") == ["1"]
    assert answers.frequencies(load(SPRING)).quiet("rad/s") == ["2.00000000000"]  # the 12 digits its bound supports
    assert answers.frequencies(load(SPRING)).quiet("hz") == [repr(float(f"{2 / (2 * math.pi):.12g}"))]
    symbolic = SPRING.replace(" = 1", "").replace(" = 4", "")
    assert answers.derivation(load(symbolic)).quiet("rad/s") == ["k*x+m*x''=0"]  # k x + m ẍ = 0


def test_the_api_result_holds_the_answer_with_numpy_arrays():
    problem = vibcalc.parse(SPRING)
    result = problem.freq()
    assert isinstance(result.answer, answers.Frequencies)
    assert isinstance(result.frequencies, np.ndarray)
    np.testing.assert_array_equal(result.frequencies, [2.0])
    np.testing.assert_allclose(result.frequencies_hz, [2.0 / (2 * math.pi)], rtol=1e-15)
    assert isinstance(result.modes[0].shape, np.ndarray)
    assert result.to_dict() == result.answer.to_dict()
    symbolic = vibcalc.parse(SPRING.replace(" = 1", "").replace(" = 4", "")).freq()
    assert np.isnan(symbolic.frequencies).all() and symbolic.modes[0].closed_form is not None


def test_every_exported_name_resolves_and_check_stays_the_function():
    import importlib
    import sys

    assert answers.check is sys.modules["vibcalc.answers.check"].check  # not the module of the same name
    for name in answers.__all__:
        value = getattr(answers, name)
        assert callable(value) or isinstance(value, dict), name
    assert answers.verification is importlib.import_module("vibcalc.answers.verify").verification
    assert answers.QUESTIONS["sweep"].answer is answers.ParameterSweep
    with pytest.raises(AttributeError):
        answers.no_such_answer  # noqa: B018


def test_importing_the_answers_imports_no_question_but_check():
    code = (
        "import sys\n"
        "import vibcalc.answers as a\n"
        "names = ('freq', 'modes', 'derive', 'verify', 'response', 'sweep', 'simulate', 'expect',\n"
        "         'backbone', 'cycle')\n"
        "before = [n for n in names if f'vibcalc.answers.{n}' in sys.modules]\n"
        "a.frequencies\n"
        "after = [n for n in names if f'vibcalc.answers.{n}' in sys.modules]\n"
        "print(before, after, 'vibcalc.answers.check' in sys.modules)\n"
    )
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.stdout.strip() == "[] ['freq'] True", done.stderr
