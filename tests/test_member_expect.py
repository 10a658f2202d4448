"""``vibcalc freq --expect`` of a continuous member (issue 22): a teacher's check against the modes.

The truths are independent of vibcalc's code: Blevins' (βₙL)² for the cantilever, the asymptotic
root (2n − 1)π/2 of cos βL cosh βL = −1 (exact to e^(−βL)), the closed forms (nπ)²√(EI/ρA)/L² and
nπ√(T/ρ)/L, and the tip-mass cantilever's frequency equation solved here by scanning and brentq.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from scipy.optimize import brentq

from vibcalc.cli import app
from vibcalc.errors import PhysicsError, UsageError

CANTILEVER = str(PROBLEMS_DIR / "cantilever-beam.txt")
TIP_MASS = str(PROBLEMS_DIR / "cantilever-tip-mass.txt")
SPRING_MASS = str(PROBLEMS_DIR / "cantilever-spring-mass.txt")


def checked(path: str, *answers: str, **kw):
    from vibcalc import answers as core

    return core.expected(load(open(path, encoding="utf-8").read(), path), list(answers), **kw)


def verdicts(result) -> list[tuple[str, int | None, str]]:
    return [(c.answer.text, c.mode, c.verdict) for c in result.expectation.frequencies]


def test_blevins_cantilever_numbers_pass_in_any_order(runner):
    result = runner.invoke(app, ["freq", CANTILEVER, "--expect", "61.6972144", "--expect", "3.51601527",
                                 "--expect", "22.0344916", "--json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["expectation"]["passed"] is True
    assert [f["mode"] for f in data["expectation"]["frequencies"]] == [3, 1, 2]
    assert data["continuum"]["method"] == "frequency equation"


def test_a_wrong_number_fails_with_exit_1(runner):
    result = runner.invoke(app, ["freq", CANTILEVER, "--expect", "3.6"])
    assert result.exit_code == 1
    assert verdicts(checked(CANTILEVER, "3.6")) == [("3.6", 1, "wrong")]
    # 3.516 is ω₁ = 3.51601527 to the digits written; 3.517 is not
    assert verdicts(checked(CANTILEVER, "3.516", "3.517"))[0][2] == "right"
    assert verdicts(checked(CANTILEVER, "3.516", "3.517"))[1][2] == "wrong"


def test_a_high_mode_is_looked_for_beyond_the_six_listed():
    beta = (2 * 10 - 1) * math.pi / 2  # β₁₀L, to e^(−30)
    result = checked(CANTILEVER, f"{beta**2:.9f}")
    assert verdicts(result) == [(f"{beta**2:.9f}", 10, "right")]
    assert result.passed


def test_an_answer_above_the_lowest_64_modes_is_refused():
    with pytest.raises(UsageError, match="above the 64 lowest modes"):
        checked(CANTILEVER, "1e7")


def test_closed_forms_are_proved_equal_or_shown_different():
    pinned = str(PROBLEMS_DIR / "pinned-beam.txt")
    result = checked(pinned, "4*pi^2*sqrt(EI/rhoA)/L^2", "pi^2*sqrt(EI/rhoA)/L^2")
    assert verdicts(result) == [("4*pi^2*sqrt(EI/rhoA)/L^2", 2, "right"), ("pi^2*sqrt(EI/rhoA)/L^2", 1, "right")]
    assert "simplifies to 0" in result.expectation.frequencies[0].how
    wrong = checked(pinned, "pi^2*sqrt(EI/rhoA)/L")  # L, not L²: equal at L = 1, different elsewhere
    assert [c.verdict for c in wrong.expectation.frequencies] == ["wrong"]
    string = checked(str(PROBLEMS_DIR / "taut-string.txt"), "2*pi*sqrt(T/rho)/L")
    assert verdicts(string)[0][1:] == (2, "right")


def tip_mass_omegas(count: int) -> list[float]:
    """ω = (βL)² of the cantilever with a tip mass M = ρAL (EI = ρA = L = 1):
    1 + cos x cosh x + x(cos x sinh x − sin x cosh x) = 0, scanned and refined by brentq."""

    def f(x):
        return 1 + math.cos(x) * math.cosh(x) + x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))

    grid = np.linspace(1e-3, 12, 100_000)
    values = [f(x) for x in grid]
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return [x * x for x in roots[:count]]


def test_finite_element_modes_carry_their_error():
    # a spring-mass on the cantilever's tip (a lumped coordinate): finite elements; its frequency equation's
    # roots (tests/test_coupled_member.py solves it) are the truth
    omegas = [1.4193833766, 7.4469784938, 22.9991143534]
    six = [f"{w:.6g}" for w in omegas]
    result = checked(SPRING_MASS, *six)
    assert [c.verdict for c in result.expectation.frequencies] == ["right"] * 3
    assert all("±" in c.how for c in result.expectation.frequencies)
    # ω₃ to 10 digits is finer than the 128 elements decide: not decided, not wrong
    result = checked(SPRING_MASS, f"{omegas[2]:.10g}")
    assert [c.verdict for c in result.expectation.frequencies] == ["not decided"]
    assert not result.passed
    # a number off by far more than the error is wrong
    assert [c.verdict for c in checked(SPRING_MASS, f"{omegas[2] * 1.001:.6g}").expectation.frequencies] == ["wrong"]


def test_frequency_equation_modes_of_an_elastic_end_are_decided_to_the_digit():
    # the tip mass's frequency equation (continuum.elastic) gives exact roots: 9 digits are right, no ±
    omegas = tip_mass_omegas(3)
    result = checked(TIP_MASS, *[f"{w:.9g}" for w in omegas])
    assert [c.verdict for c in result.expectation.frequencies] == ["right"] * 3
    assert not any("±" in c.how for c in result.expectation.frequencies)


def test_expect_t_is_refused_at_the_member_line(runner):
    with pytest.raises(PhysicsError, match="not built for a continuous member"):
        checked(CANTILEVER, "3.516", expect_t="rhoA")
    result = runner.invoke(app, ["freq", CANTILEVER, "--expect-V", "EI"])
    assert result.exit_code == 1 and ":9:1:" in result.stderr


SHAFT_DISC = """title: fixed-fixed shaft with disc at 0.3
parameters: GJ = 2, rhoJ = 0.5, L = 1, J = 0.4
shaft q length L GJ=GJ rhoJ=rhoJ ends fixed fixed with disc J at 0.3
"""


def test_two_answers_for_one_mode_say_the_second_matches_it(tmp_path, runner):
    """4.0278 and 4.02784 both round ω₁ (the disc's equation GJ k (cot ka + cot k(L − a)) = J ω², k = ω/c,
    solved here by brentq): the second answer is told it matches mode 1, which answer 1 matched, never
    that it equals none of the modes; in the text table and the JSON."""
    c, a = math.sqrt(2 / 0.5), 0.3
    w1 = brentq(lambda w: 2 * (w / c) * (1 / math.tan(w / c * a) + 1 / math.tan(w / c * (1 - a))) - 0.4 * w * w, 3, 5)
    assert f"{w1:.6g}" == "4.02784" and f"{w1:.5g}" == "4.0278"
    path = tmp_path / "shaft-disc.txt"
    path.write_text(SHAFT_DISC, encoding="utf-8")
    for form in ("plain", "markdown", "latex", "html", "tsv"):
        out = runner.invoke(app, ["freq", str(path), "--expect", "4.0278", "--expect", "4.02784", "-f", form])
        assert out.exit_code == 1, out.output
        text = out.stdout.replace("_", " ")
        assert "equals none of the modes" not in text and "which answer 1 already matched" in text, form
    data = json.loads(
        runner.invoke(app, ["freq", str(path), "--expect", "4.0278", "--expect", "4.02784", "--json"]).stdout
    )
    rows = data["expectation"]["frequencies"]
    assert [(r["mode"], r["verdict"], r["already_matched_by_answer"]) for r in rows] == [
        (1, "right", None),
        (1, "wrong", 1),
    ]
    assert rows[1]["how"].startswith("it matches mode 1")


# Blevins table 8-1: the clamped-free beam's first root β₁L = 1.875104068711961 (of cos x cosh x = −1,
# checked here by brentq), ω₁ = (β₁L)² √(EI/(ρA L⁴)) for every EI, ρA, L
BETA1 = 1.875104068711961


def test_cantilever_formula_is_checked_away_from_the_file_values():
    root = brentq(lambda x: math.cos(x) * math.cosh(x) + 1, 1.5, 2.5, xtol=1e-15)
    assert abs(root - BETA1) < 1e-12
    right = f"{BETA1}^2*sqrt(EI/(rhoA*L^4))"
    # L⁴ replaced by L³·L_file (L = 1 in the file): equal there, wrong at any other L
    wrong = f"{BETA1}^2*sqrt(EI/(rhoA*L^3*1))"
    result = checked(CANTILEVER, right)
    assert verdicts(result) == [(right, 1, "right")]
    assert "random values of the parameters" in result.expectation.frequencies[0].how
    result = checked(CANTILEVER, wrong)
    assert verdicts(result) == [(wrong, 1, "wrong")]
    assert "equal at the file's values, but at" in result.expectation.frequencies[0].how


TAPERED_ROD = str(PROBLEMS_DIR / "tapered-rod.txt")


def test_finite_element_formula_is_checked_away_from_the_file_values():
    """The tapered rod (finite elements): its frequency equation J0(2kL) Y1(kL) − Y0(2kL) J1(kL) = 0
    (Bessel's equation, problems/tapered-rod.txt), solved here by brentq, gives ω₁ = (kL)₁ √(EA0/(ρA0 L²))
    for every EA0, ρA0, L; a formula with L·L_file for L² agrees at the file's L = 1 only."""
    from scipy.special import j0, j1, y0, y1

    kl = brentq(lambda x: j0(2 * x) * y1(x) - y0(2 * x) * j1(x), 1.5, 2.0, xtol=1e-14)
    right = f"{kl:.9f}*sqrt(EA0/(rhoA0*L^2))"
    wrong = f"{kl:.9f}*sqrt(EA0/(rhoA0*L*1))"
    result = checked(TAPERED_ROD, right)
    assert verdicts(result) == [(right, 1, "right")]
    assert "random values of the parameters" in result.expectation.frequencies[0].how
    result = checked(TAPERED_ROD, wrong)
    assert verdicts(result) == [(wrong, 1, "wrong")]
    assert "equal at the file's values, but at" in result.expectation.frequencies[0].how
    # one parameter missing (ρA0): equal at the file's values (ρA0 = 1), wrong elsewhere
    missing = f"{kl:.9f}*sqrt(EA0)/L"
    assert [c.verdict for c in checked(TAPERED_ROD, missing).expectation.frequencies] == ["wrong"]
