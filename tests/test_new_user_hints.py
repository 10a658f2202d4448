"""Messages a new user hit trying vibcalc from the docs alone: each hint names the actual fix, and a
primed example in a hint is not followed by a quote that would read as a second prime."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from vibcalc.answers import nonlinear_forced_response
from vibcalc.errors import PhysicsError, VibcalcError
from vibcalc.lang import diagnose
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
DUFFING = (
    "coordinates: x\nparameters: m = 1, k = 1, k3 = 1, F0 = 0.5, w = 1.2\nmass m at x\n"
    "potential k*x^2/2 + k3*x^4/4\nforce F0*cos(w*t) on x\n"
)
OSCILLATOR = "coordinates: x\nparameters: m = 1, k = 4, mu = 0.4\nmass m at x\npotential k*x^2/2\n"
BEAM = "parameters: EI = 1, rhoA = 1, L = 1\n"


def _error(text: str) -> VibcalcError:
    with pytest.raises(VibcalcError) as info:
        load(text, "p.txt")
    return info.value


def test_a_steady_rate_without_its_prime_is_told_to_write_the_prime():
    top = (PROBLEMS / "heavy-top.txt").read_text(encoding="utf-8")
    assert "steady gamma' = w3" in top
    error = _error(top.replace("steady gamma' = w3", "steady gamma = w3"))
    assert error.span is not None and error.span.col == 14
    assert error.hint == "the rate of a cyclic coordinate is written with a prime: steady gamma' = w3"


def test_a_damping_coefficient_of_the_position_is_given_as_the_equal_force():
    error = _error(OSCILLATOR + "damper mu*(1 - x^2) rate x'\n")
    assert "cannot depend on the coordinate 'x'" in str(error)
    assert error.hint is not None
    assert "force -mu*(1 - x^2)*x' on x" in error.hint  # the user's expression, the damper's sign
    assert "force mu*(1 - x^2)*x' on x" in error.hint  # docs/format.md's van der Pol
    assert "force -(1 - x^2)*x' on x" in _error(OSCILLATOR + "damper 1 - x^2 rate x'\n").hint


def test_the_hinted_force_damps_as_the_damper_would():
    """The hint's line, loaded: about x = 0 its damping is c(0) = mu, zeta = mu/(2 sqrt(k m)) = 0.1."""
    from vibcalc.answers import frequencies

    hint = _error(OSCILLATOR + "damper mu*(1 - x^2) rate x'\n").hint
    assert hint is not None
    line = re.search(r"this damper is (force .*? on x)", hint)
    assert line is not None
    (mode,) = frequencies(load(OSCILLATOR + line.group(1) + "\n", "p.txt")).modes
    assert mode.zeta == pytest.approx(0.4 / (2 * 2.0), rel=1e-12)


def test_an_undamped_nonlinear_response_hints_a_damper_without_a_second_prime():
    with pytest.raises(PhysicsError, match="undamped") as info:
        nonlinear_forced_response(load(DUFFING, "p.txt"))
    assert info.value.hint is not None and info.value.hint.endswith("add a damper: damper c rate x'")


def test_no_hint_quotes_a_primed_name_with_a_quote_after_it():
    hints = "\n".join(diagnose.STATEMENT_FORMS.values())
    for path in (Path(diagnose.__file__).parent.parent).rglob("*.py"):
        if not path.name.startswith("_"):
            hints += path.read_text(encoding="utf-8")
    # 'damper c rate x'' and 'steady gamma' = w3': a quoted example whose prime meets the closing quote
    assert not re.findall(r"'(?:damper|steady|constraint|force)[^'\n]*'[^\w\s]*'", hints)


@pytest.mark.parametrize(
    "line, col",
    [
        ("beam b length L EI=EI rhoA=rhoA ends clamped", 45),
        ("beam b length L EI=EI rhoA=rhoA ends", 37),
        ("beam b length L EI=EI rhoA=rhoA ends clamped with mass 1 at L", 51),
    ],
)
def test_a_member_with_one_end_condition_is_told_ends_takes_two(line, col):
    error = _error(BEAM + line + "\n")
    assert error.span is not None and error.span.col == col
    assert error.hint is not None
    assert "'ends' takes two conditions, one per end" in error.hint
    assert "'ends clamped free'" in error.hint
    assert error.hint.endswith("clamped, fixed, pinned, sliding, free")


def test_a_lean_on_a_rolling_disc_says_a_second_rate_is_not_supported():
    from vibcalc.answers import frequencies

    disc = (PROBLEMS / "rolling-disc.txt").read_text(encoding="utf-8")
    assert "about theta = 0\n" in disc
    with pytest.raises(VibcalcError, match="no steady motion at theta = 1/5") as info:
        frequencies(load(disc.replace("about theta = 0\n", "about theta = 0.2\n"), "p.txt"))
    assert info.value.hint is not None
    assert "steady turn at a lean" in info.value.hint and "not supported" in info.value.hint


@pytest.mark.parametrize("name, k", [("turntable-oscillator", "k"), ("gyroscopic-stabilised", "kx")])
def test_plain_static_stretch_lines_name_their_spring(name, k):
    """Two springs, two lines: without gravity or a load each spring is unstretched at x = y = 0."""
    from vibcalc.answers import frequencies
    from vibcalc.render import RenderOptions, render

    text = (PROBLEMS / f"{name}.txt").read_text(encoding="utf-8")
    out = render(frequencies(load(text, f"problems/{name}.txt")), "plain", RenderOptions(color=False))
    lines = [line for line in out.splitlines() if line.startswith("# static-stretch")]
    second = "ky" if k == "kx" else "k"
    assert lines == [
        f"# static-stretch delta_st=0 of spring {k} stretch x",
        f"# static-stretch delta_st=0 of spring {second} stretch y",
    ]


@pytest.mark.parametrize(
    "option, value, listed",
    [
        ("--set", "g=2*I_cc", "(m, k, a, I_c); did you mean 'I_c'?"),  # the parameters before g
        ("--set", "m=kk", "(none)"),  # m is the first: nothing before it
        ("--about", "x=qq", "(m, k, a, I_c, g)"),
    ],
)
def test_an_undefined_name_in_a_command_line_value_says_what_such_a_value_holds(runner, option, value, listed):
    """Not the file's 'declare it in parameters:': a value on the command line cannot declare anything."""
    from vibcalc.cli import app

    result = runner.invoke(app, ["freq", str(PROBLEMS / "pulley.txt"), option, value])
    assert result.exit_code == 2 and result.stdout == ""
    name = value.split("=")[1].split("*")[-1]
    column = value.split("=")[1].index(name) + 1
    assert f"{option} {value}:1:{column}: error: undefined name '{name}'" in result.stderr
    assert "^" in result.stderr and "Traceback" not in result.stderr  # the line with a caret, no traceback
    assert f"hint: a {option} value is a constant expression of numbers, pi and" in result.stderr
    assert listed in result.stderr and "declare it" not in result.stderr
