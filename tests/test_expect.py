"""Check my answer (``--expect``): the student's answers against truths written here by hand.

The right answers are the lecture note's closed forms (Tutorial 2.1's pulley,
Solution 1: ω = √(k/(m + I_c/a²)); Tutorial 2.2's spring pendulum, Eqs. 12–13:
√(k/m) and √(g/(l₀ + mg/k))) and a textbook 2-DOF chain (two masses, three
springs k: √(k/m), √(3k/m)); the numbers are computed here with math.
"""

from __future__ import annotations

import math

import pytest
from conftest import PROBLEMS, load

from vibcalc import answers
from vibcalc import expect as ex
from vibcalc.errors import VibcalcError


def _problem(name: str):
    return load(next(p for p in PROBLEMS if p.stem == name))


def _check(name: str, expect=(), expect_t=None, expect_v=None):
    return answers.expected(_problem(name), list(expect), expect_t, expect_v).expectation


PULLEY_OMEGA = math.sqrt(800 / (2 + 0.02 / 0.1**2))  # the note's √(k/(m + I_c/a²)) at the file's values


@pytest.mark.parametrize(
    "answer",
    [
        "sqrt(k/(m + I_c/a^2))",
        "sqrt(k*a^2/(m*a^2 + I_c))",
        "1/sqrt((m + I_c/a^2)/k)",
        "14.14",
        "14.1421356",
        "sqrt(200)",
    ],
)
def test_the_pulley_right_answers(answer):
    result = _check("pulley", [answer])
    assert result.passed, result.frequencies[0].how
    assert result.frequencies[0].verdict == ex.RIGHT
    assert result.frequencies[0].omega == pytest.approx(PULLEY_OMEGA, rel=1e-12)


@pytest.mark.parametrize(
    "answer",
    ["sqrt(k/m)", "sqrt(k/(m + I_c*a^2))", "sqrt(k/(m + I_c/a))", "14.2", "14.15", "sqrt(201)", "k/(m + I_c/a^2)"],
)
def test_the_pulley_wrong_answers(answer):
    result = _check("pulley", [answer])
    assert not result.passed
    assert result.frequencies[0].verdict == ex.WRONG
    assert result.first_difference == "the natural frequencies"


def test_a_symbolic_answer_is_checked_at_random_values_too():
    """√(k/(m + I_c/a²)) · a/a·(a/0.1)^0 ... equal at the file's values but not in general: wrong."""
    # equal at the file's values (a = 1/10, I_c = 1/50: I_c/a² = 2 = 100·I_c) but not as a formula
    result = _check("pulley", ["sqrt(k/(m + 100*I_c))"])
    assert result.frequencies[0].value == pytest.approx(PULLEY_OMEGA)
    assert result.frequencies[0].verdict == ex.WRONG
    assert "random" in result.frequencies[0].how


def test_the_spring_pendulum_in_any_order():
    right = _check("spring-pendulum", ["sqrt(g/(l0 + m*g/k))", "sqrt(k/m)"])
    assert right.passed
    assert sorted(c.mode for c in right.frequencies) == [1, 2]
    wrong = _check("spring-pendulum", ["sqrt(g/l0)", "sqrt(k/m)"])  # forgetting the static stretch
    assert not wrong.passed
    assert [c.verdict for c in wrong.frequencies] == [ex.WRONG, ex.RIGHT]


def test_the_spring_pendulum_energies_name_the_first_step_that_differs():
    T = "m*(r'^2 + r^2*theta'^2)/2"  # the note's translation energy
    V = "-m*g*r*cos(theta) + k*(r - l0)^2/2"  # the note's V1 + V2
    assert _check("spring-pendulum", ["sqrt(k/m)"], T, V).passed
    wrong_t = _check("spring-pendulum", ["sqrt(k/m)"], "m*(r'^2 + theta'^2)/2", V)
    assert not wrong_t.passed and wrong_t.first_difference == "the kinetic energy T"
    wrong_v = _check("spring-pendulum", ["sqrt(k/m)"], T, "m*g*r*cos(theta) + k*(r - l0)^2/2")
    assert wrong_v.first_difference == "the potential energy V"
    shifted = _check("spring-pendulum", [], None, V + " + 3*m*g*l0")  # V's zero level is free
    assert shifted.passed and "constant" in shifted.energies[0].how


def test_right_energies_and_a_wrong_frequency_say_where_to_look():
    result = _check("pulley", ["sqrt(k/(m + I_c*a^2))"], "m*x'^2/2 + I_c*theta'^2/2", "-m*g*x + k*y^2/2")
    assert [e.verdict for e in result.energies] == [ex.RIGHT, ex.RIGHT]
    assert result.first_difference == "the natural frequencies"
    assert "T and V agree" in result.summary


def test_a_two_dof_chain():
    m, k = 1.0, 100.0
    assert _check("two-mass-three-springs", ["sqrt(3*k/m)", "sqrt(k/m)"]).passed
    assert _check("two-mass-three-springs", [f"{math.sqrt(k / m):.4f}", f"{math.sqrt(3 * k / m):.4f}"]).passed
    wrong = _check("two-mass-three-springs", ["sqrt(2*k/m)", "sqrt(k/m)"])
    assert [c.verdict for c in wrong.frequencies] == [ex.WRONG, ex.RIGHT]
    one = _check("two-mass-three-springs", ["sqrt(k/m)"])
    assert one.passed and one.unanswered == (2,)


@pytest.mark.parametrize(
    "payload",
    [
        "__import__('os').system('true')",
        '__import__("os")',
        "exec('1')",
        "eval(k)",
        "k.__class__",
        "lambda: 1",
        "sqrt(k/m); import os",
        "x",  # a coordinate is no frequency
        "nosuchname",
    ],
)
def test_an_injection_or_a_bad_name_is_refused(payload):
    with pytest.raises(VibcalcError) as info:
        _check("pulley", [payload])
    assert info.value.source.name.startswith("--expect")


def test_nothing_to_check_is_a_usage_error():
    with pytest.raises(VibcalcError):
        _check("pulley")


def test_the_json_of_an_expectation_validates():
    import json
    from importlib import resources

    import jsonschema

    schema = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))
    report = answers.expected(_problem("pulley"), ["sqrt(k/m)", "14.14"], "m*x'^2/2", "-m*g*x + k*y^2/2")
    data = json.loads(json.dumps(report.to_dict()))
    jsonschema.Draft202012Validator(schema).validate(data)
    assert data["expectation"]["passed"] is False
    assert [row["verdict"] for row in data["expectation"]["frequencies"]] == ["wrong", "right"]


# ---- the command line ---------------------------------------------------------------------------


def _cli(*args):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    return CliRunner().invoke(app, ["freq", *args])


def test_the_exit_code_says_right_or_wrong():
    pulley = str(next(p for p in PROBLEMS if p.stem == "pulley"))
    right = _cli(pulley, "--expect", "sqrt(k/(m + I_c/a^2))", "-f", "plain")
    assert right.exit_code == 0, right.output
    assert "right" in right.output and "passed" in right.output
    wrong = _cli(pulley, "--expect", "sqrt(k/m)", "--expect-T", "m*x'^2/2", "-f", "plain")
    assert wrong.exit_code == 1
    assert "the kinetic energy T" in wrong.output
    number = _cli(pulley, "--expect", "14.14", "--json")
    assert number.exit_code == 0 and '"verdict": "right"' in number.output


def test_an_injection_on_the_command_line_is_refused_with_nothing_on_stdout():
    from typer.testing import CliRunner

    from vibcalc.cli import app

    pulley = str(next(p for p in PROBLEMS if p.stem == "pulley"))
    result = CliRunner().invoke(app, ["freq", pulley, "--expect", "__import__('os').system('echo pwned')"])
    assert result.exit_code == 1
    assert "pwned" not in result.stdout and result.stdout == ""
    assert "--expect" in result.stderr


def test_modes_has_no_expect():
    from typer.testing import CliRunner

    from vibcalc.cli import app

    result = CliRunner().invoke(app, ["modes", "x.txt", "--expect", "1"])
    assert result.exit_code == 2


def test_an_answer_repeating_a_matched_mode_says_so():
    """Two answers both equal to the spring pendulum's √(k/m): the second is not "none of the modes", it
    matches the mode the first already matched (one answer a mode), in the verdict's words and the JSON."""
    import json

    result = answers.expected(_problem("spring-pendulum"), ["sqrt(k/m)", "sqrt(k/m)"])
    first, second = result.expectation.frequencies
    assert first.verdict == ex.RIGHT and first.matched_by is None
    assert second.verdict == ex.WRONG
    assert second.mode == first.mode and second.matched_by == 1
    assert f"matches mode {first.mode}" in second.how and "which answer 1 already matched" in second.how
    assert "equals none of the modes" not in second.how
    data = json.loads(json.dumps(result.to_dict()))
    assert [f["already_matched_by_answer"] for f in data["expectation"]["frequencies"]] == [None, 1]


def test_a_wrong_answer_that_matches_no_mode_keeps_its_words():
    result = answers.expected(_problem("spring-pendulum"), ["sqrt(k/m)", "sqrt(2*k/m)"])
    second = result.expectation.frequencies[1]
    assert second.verdict == ex.WRONG and second.matched_by is None
    assert "already matched" not in second.how and second.mode != result.expectation.frequencies[0].mode


# ---- modes without a closed form: vibcalc's numbers at other values of the parameters ----------------------

_TOP = "(I3*w3 {} sqrt(I3^2*w3^2 - 4*I1*m*g*l))/(2*I1)"  # the sleeping top's nutation and precession (Goldstein)


@pytest.mark.parametrize("sign", ["-", "+"])
def test_a_sleeping_tops_frequencies_are_proved_against_its_closed_form(sign):
    """heavy-top.txt's modes have a closed form now (det(s²M + sG + K) is a quadratic in s²); the textbook's
    ω = (I₃ω₃ ± √(I₃²ω₃² − 4I₁mgl))/(2I₁) is right, proved equal to it."""
    [check] = _check("heavy-top", [_TOP.format(sign)]).frequencies
    assert check.closed_form is not None
    assert check.verdict == ex.RIGHT, check.how
    assert "simplifies to 0" in check.how


@pytest.mark.parametrize("sign", ["-", "+"])
def test_a_formula_right_only_at_the_files_values_is_wrong(sign):
    """The new user's case: the top's formula times m is equal wherever m = 1, the file's value, and nowhere else
    (once called right at the file's values alone): the closed form differs at random values."""
    [check] = _check("heavy-top", [_TOP.format(sign) + "*m"]).frequencies
    assert check.verdict == ex.WRONG, check.how


_DISC = """title: thick disc rolling upright
coordinates: psi, theta, phi, x, y
parameters: m = 2, r = 0.3, g = 9.81, A = 0.06, C = 0.1, Omega = 5
frame L rotations z psi, x theta
frame D in L rotations y phi
point G = (x, y, 0) + r*L.z
body m at G frame D inertia (A, C, A)
gravity g along (0, 0, -1)
rolling D axis y radius r on ground
about theta = 0
steady phi' = Omega
"""


def test_a_rolling_discs_wobble_is_checked_at_other_values():
    """The upright rolling disc's wobble, ω² = (Ω²C(C + mr²)/A − mgr)/(A + mr²) (Neĭmark and Fufaev; the
    disc's polar moment C, diametral A): right; the same times m/2 (m = 2 in the file) wrong."""
    from vibcalc.lang.build import load as load_text

    problem = load_text(_DISC, "disc.txt")
    wobble = "sqrt((Omega^2*C*(C + m*r^2)/A - m*g*r)/(A + m*r^2))"
    [right] = answers.expected(problem, [wobble], None, None).expectation.frequencies
    [wrong] = answers.expected(problem, [wobble + "*m/2"], None, None).expectation.frequencies
    assert right.verdict == ex.RIGHT, right.how
    assert wrong.verdict == ex.WRONG, wrong.how


def test_an_equilibrium_found_in_numbers_leaves_a_formula_undecided():
    """A spring pendulum whose rest angle solves a transcendental equation (found by Newton, at the file's values
    only): a formula that equals ω there cannot be checked elsewhere, so it is not called right."""
    from vibcalc.lang.build import load as load_text

    text = (
        "coordinates: theta\nparameters: m = 1, l = 1, g = 9.81, k = 7\n"
        "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\n"
        "spring k stretch theta - 1\n"
    )
    problem = load_text(text, "p.txt")
    analysis_answer = answers.expected(problem, ["1"], None, None).expectation.frequencies[0]
    omega = analysis_answer.omega
    # ω² = (m g l cos θ₀ + k)/(m l²) at the rest angle; written with the file's numbers as a formula in k
    [check] = answers.expected(problem, [f"sqrt(k + {omega**2 - 7!r})"], None, None).expectation.frequencies
    assert check.verdict == ex.UNDECIDED, check.how
    assert "file's values only" in check.how
