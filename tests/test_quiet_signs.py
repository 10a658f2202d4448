"""``freq -q``: a mode that does not oscillate prints its real eigenvalue s signed, so that a growing
real mode (+σ) can be told from a decaying one (−|s|) and from a frequency (unsigned).

Independent truth: the roots of m s² + c s + k = 0, s = (−c ± √(c² − 4mk))/(2m), i.e.
s = −ζω ± ω√(ζ² − 1) when k > 0, written here by hand.
"""

from __future__ import annotations

import math

import pytest

from vibcalc.cli import app

ONE = """
coordinates: x
parameters: m = {m}, c = {c}, k = {k}
mass m at x
spring k stretch x
damper c rate x'
"""


def roots(m: float, c: float, k: float) -> list[float]:
    d = math.sqrt(c * c - 4 * m * k)
    return [(-c + d) / (2 * m), (-c - d) / (2 * m)]


def quiet(runner, text: str, *more: str) -> list[str]:
    result = runner.invoke(app, ["freq", "-", "-q", *more], input=text)
    assert result.exit_code == 0, result.stderr
    return result.stdout.split()


def check(lines: list[str], expected: list[float]) -> None:
    """Each line is its root s with the sign written: '+' for growth, '-' for decay."""
    assert sorted(float(x) for x in lines) == pytest.approx(sorted(expected), rel=1e-10)
    for line in lines:
        assert line[0] in "+-", line  # never unsigned: that is a frequency's form
        assert (line[0] == "+") == (float(line) > 0)


@pytest.mark.parametrize("m, c, k", [(1.0, 5.0, 4.0), (2.0, 9.0, 3.0)])
def test_an_overdamped_mode_prints_both_decaying_roots_negative(runner, m, c, k):
    lines = quiet(runner, ONE.format(m=m, c=c, k=k))
    zeta, omega = c / (2 * math.sqrt(k * m)), math.sqrt(k / m)
    assert zeta > 1
    check(lines, [-zeta * omega + omega * math.sqrt(zeta**2 - 1), -zeta * omega - omega * math.sqrt(zeta**2 - 1)])
    assert all(x.startswith("-") for x in lines)


def test_a_damped_divergence_prints_its_growing_root_with_a_plus(runner):
    lines = quiet(runner, ONE.format(m=1, c=1, k=-4))
    check(lines, roots(1, 1, -4))  # (−1 ± √17)/2: one grows, one decays
    assert sum(x.startswith("+") for x in lines) == 1


def test_an_undamped_divergence_prints_plus_sigma(runner):
    lines = quiet(runner, "coordinates: x\nparameters: m = 1, k = -9\nmass m at x\nspring k stretch x\n")
    assert lines == ["+3.0"]  # s = ±√(−k/m) = ±3: the growing root


def test_an_oscillation_prints_an_unsigned_frequency(runner):
    (line,) = quiet(runner, ONE.format(m=1, c=0.4, k=4))
    assert line[0].isdigit() and float(line) == pytest.approx(2.0, rel=1e-9)  # |s| = √(k/m)


def test_a_symbolic_divergence_prints_plus_its_closed_form(runner):
    text = "coordinates: x\nparameters: m, k\nmass m at x\nspring -k stretch x\n"
    (line,) = quiet(runner, text)
    assert line.startswith("+") and "sqrt" in line and "-" not in line
