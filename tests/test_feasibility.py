"""Constraints with no real solution are refused at their line (mechanics.feasibility).

The truth is the algebra, done by hand in each case: x² + y² = −1 has no real point (a sum of squares is
never negative); (x + y)² + 1 = 0 neither; x² + y² = 1 and x² + y² = 4 together say 3 = 0; with R > 0,
x² + y² = R² and x² + y² = 4R² say 3R² = 0. A constraint through a known real point is never refused
(hypothesis builds one through a random point)."""

from __future__ import annotations

import pytest
from conftest import load
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.cli import app
from vibcalc.errors import VibcalcError

HEAD = "title: t\ncoordinates: x, y\nparameters: m = 1, g = 9.81{extra}\nmass m at (x, y)\ngravity g\n"


def problem(*constraints: str, extra: str = "") -> str:
    return HEAD.format(extra=extra) + "".join(f"constraint {c}\n" for c in constraints)


def refused(text: str):
    from vibcalc.mechanics import reduce_constraints

    with pytest.raises(VibcalcError) as info:
        reduce_constraints(load(text))
    return info.value


@pytest.mark.parametrize(
    "constraint, extra",
    [
        ("x^2 + y^2 = -1", ""),
        ("x^2 + y^2 = -R^2", ", R"),  # R > 0 without a value
        ("x^2 + y^2 = R^2 - 4", ", R = 1"),  # −3 at the file's value
        ("(x + y)^2 + 1 = 0", ""),  # a square of a combination
        ("(x - 1)^2 + 2*(y + 3)^2 + 1/10 = 0", ""),
        ("x^4 + y^2 = -2", ""),
    ],
)
def test_a_sum_of_squares_equal_to_a_negative_number_is_refused_at_its_line(constraint, extra):
    error = refused(problem(constraint, extra=extra))
    assert error.span.line == 6
    assert "no real solution" in error.message
    assert error.hint


def test_two_contradicting_constraints_are_refused_at_the_second_naming_both():
    error = refused(problem("x^2 + y^2 = 1", "x^2 + y^2 = 4"))
    assert error.span.line == 7 and "lines 6 and 7" in error.message
    error = refused(problem("x^2 + y^2 = R^2", "x^2 + y^2 = 4*R^2", extra=", R"))
    assert error.span.line == 7 and "lines 6 and 7" in error.message


def test_an_eliminated_constraint_substituted_into_another_is_refused_with_the_form_it_took():
    error = refused(problem("y = 2", "x^2 + y^2 = 1"))  # x² + 4 = 1
    assert error.span.line == 7
    assert "x^2 + 3 = 0" in error.hint


def test_the_cli_refusal_is_located_with_a_caret_and_nothing_on_stdout(tmp_path, runner):
    path = tmp_path / "neg.txt"
    path.write_text(problem("x^2 + y^2 = -1"), encoding="utf-8")
    for command in ("freq", "derive", "check", "modes"):
        result = runner.invoke(app, [command, str(path)])
        assert result.exit_code == 1, (command, result.output)
        assert result.stdout == ""
        assert f"{path}:6:1: error:" in result.stderr and "^^^" in result.stderr
        assert "Traceback" not in result.stderr


@pytest.mark.parametrize(
    "constraints, extra",
    [
        (("x^2 + y^2 = R^2",), ", R"),
        (("x^2 + y^2 = 0",), ""),  # one real point: the origin
        (("x^2 + y^2 = R^2 - 4",), ", R = 3"),
        (("x^2 - y^2 = -1",), ""),  # a hyperbola
        (("x^2 + y^2 = 1", "x^2 + y^2 = 2*x"), ""),
    ],
)
def test_satisfiable_constraints_are_not_refused(constraints, extra):
    from vibcalc.mechanics import reduce_constraints

    reduce_constraints(load(problem(*constraints, extra=extra)))


coefficient = st.integers(-5, 5)


@settings(max_examples=40, deadline=None)
@given(a=coefficient, b=coefficient, c=coefficient, d=coefficient, e=coefficient, px=coefficient, py=coefficient)
def test_a_quadratic_constraint_through_a_real_point_is_never_refused(a, b, c, d, e, px, py):
    """a x² + b xy + c y² + d x + e y + f = 0 with f chosen so that (px, py) lies on it."""
    from vibcalc.mechanics import reduce_constraints

    if a == 0 and b == 0 and c == 0:
        return  # linear: eliminated, not this module's
    f = -(a * px * px + b * px * py + c * py * py + d * px + e * py)
    text = problem(f"{a}*x^2 + {b}*x*y + {c}*y^2 + {d}*x + {e}*y + {f} = 0")
    try:
        reduce_constraints(load(text))
    except VibcalcError as error:
        assert "no real solution" not in error.message, text


def test_what_cannot_be_decided_keeps_its_message_and_names_the_constraint(tmp_path, runner):
    # x⁴ − x² + 1 + y² ≥ 3/4 (its least value, at x² = 1/2): no real solution, beyond the two proofs
    path = tmp_path / "quartic.txt"
    path.write_text(problem("x^4 - x^2 + 1 + y^2 = 0"), encoding="utf-8")
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    assert "no equilibrium was found" in result.stderr
    assert "the constraint on line 6" in result.stderr
    # symbolic parameters: the symbolic search's message names the lines too
    path.write_text(problem("x^4 - x^2 + 1 + y^2 = 0").replace("m = 1, g = 9.81", "m, g"), encoding="utf-8")
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    assert "the constraint on line 6" in result.stderr, result.stderr
