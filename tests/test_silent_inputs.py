"""What was accepted without a word and changed the answer (issue 24, point 7): each is now refused at
its place or warned about with a code, the positions counted here by hand."""

from __future__ import annotations

import json

import pytest
from conftest import load

from vibcalc.cli import app
from vibcalc.errors import ModelError, ParseError

TWO_MASSES = """coordinates: x1, x2
parameters: m = 1, k = 100, c = 2
mass m at x1
mass m at x2
spring k stretch x1
spring k stretch x2 - x1
damper c rate {rate}
"""


def test_a_rate_with_a_term_free_of_velocities_is_refused_at_that_term():
    """x2' - x1 (a forgotten prime) would be a damper force c x1 at rest: a spring's work, written as a
    damper. The error points at 'x1', line 7 column 21 (counted: "damper c rate x2' - " is 20 characters)."""
    with pytest.raises(ModelError) as caught:
        load(TWO_MASSES.format(rate="x2' - x1"))
    error = caught.value
    assert error.code == "E202"
    assert (error.span.line, error.span.col) == (7, 21)
    assert "x1" in error.message and "velocity" in error.message
    # the same with the position term first, a constant, and a position inside a product
    for rate, col in (("x1 + x2'", 15), ("x2' - 1", 21), ("x2' + k/m*x1", 21), ("2*(x2' - x1)", 15)):
        with pytest.raises(ModelError) as caught:
            load(TWO_MASSES.format(rate=rate))
        assert (caught.value.span.line, caught.value.span.col) == (7, col), rate


def test_a_rate_of_velocities_or_of_a_moving_support_is_accepted():
    """Velocities, a velocity times a function of the positions, and a support's velocity (a function of t
    only: the damper joins a moving base) are damper rates."""
    for rate in ("x2' - x1'", "x2'*cos(x1)", "x1' - 0.1*cos(3*t)"):
        problem = load(TWO_MASSES.format(rate=rate))
        assert problem.warnings == [], rate


def _codes(problem):
    return [(w.code, w.span.line if w.span else None) for w in problem.warnings]


def test_a_parameter_given_a_value_and_used_nowhere_is_warned_about():
    """'g = 9.81' without a 'gravity g' line, and 'c = 5' without a damper: each changes the answer the
    reader expects, so each gets W206 at its declaration (line 2)."""
    forgotten = load("coordinates: theta\nparameters: m = 1, l = 1, g = 9.81, c = 5\n"
                     "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\nspring 10 stretch theta\n")  # fmt: skip
    warnings = {w.message: w for w in forgotten.warnings}
    assert _codes(forgotten) == [("W206", 2), ("W206", 2)]
    assert [w.span.col for w in forgotten.warnings] == [27, 37]
    assert any("'g'" in message and "gravity g" in w.hint for message, w in warnings.items())
    # used only in another parameter's value, a loop's range, 'about' or a force: used
    used = load("coordinates: x\nparameters: a = 2, b = 3*a, N = 1, x0 = 0.1\nfor i in 1..N: mass b at x\n"
                "spring 1 stretch x\nabout x = x0\n")  # fmt: skip
    assert used.warnings == []
    # a parameter without a value is a symbol of the answer, not a number it silently changes
    assert load("coordinates: x\nparameters: m, k, c\nmass m at x\nspring k stretch x\n").warnings == []


def test_unused_parameter_warning_on_stderr_and_in_json(runner, tmp_path):
    path = tmp_path / "forgot.txt"
    path.write_text("coordinates: x\nparameters: m = 1, k = 4, c = 5\nmass m at x\nspring k stretch x\n")
    plain = runner.invoke(app, ["freq", str(path), "-q"])
    assert plain.exit_code == 0
    assert float(plain.stdout) == 2.0  # ω = √(k/m): the data is untouched
    assert "W206" in plain.stderr and "'c'" in plain.stderr
    doc = json.loads(runner.invoke(app, ["freq", str(path), "--json"]).stdout)
    assert [w["code"] for w in doc["warnings"]] == ["W206"]


def test_a_body_whose_angle_a_constraint_fixes_is_warned_about():
    """The constraint 'theta = 0' eliminates the body's angle: I_G then adds nothing to T (hand: T = m x'²/2,
    ω = √(k/m) whatever I_G), which the reader did not ask for without knowing it."""
    from vibcalc import answers

    text = ("coordinates: x, theta\nparameters: m = 1, I = 3, k = 4\nbody m, I at (x, 0) angle theta\n"
            "spring k stretch x\nconstraint theta = 0\n")  # fmt: skip
    result = answers.frequencies(load(text))
    assert [w.code for w in result.warnings] == ["W207"]
    assert result.warnings[0].span.line == 3
    assert "theta" in result.warnings[0].message
    assert [md.omega for md in result.modes] == pytest.approx([2.0])
    # a constraint that leaves the angle moving (rolling: theta = x/r) is no reason to warn
    rolling = text.replace("constraint theta = 0", "constraint theta = x/2")
    assert answers.frequencies(load(rolling)).warnings == ()


def test_a_missing_comma_in_parameters_gets_the_comma_hint():
    """'m = 1 k = 1' reads 'k' as a unit of 1 until the '=': the hint is the comma, not 'constraint'."""
    with pytest.raises(ParseError) as caught:
        load("coordinates: x\nparameters: m = 1 k = 1\nmass m at x\nspring k stretch x\n")
    hint = caught.value.hint or ""
    assert "','" in hint and "m = 1, k" in hint, hint
    assert "constraint" not in hint
