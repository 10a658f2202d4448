"""Numbers printed with the digits their bounds support: the Floquet multipliers (note, working, JSON) and a
lone real eigenvalue (working, -q, the overdamped note), each digit checked against mpmath at 30 digits of a
quantity built here by hand."""

from __future__ import annotations

import re
from pathlib import Path

import mpmath as mp
import pytest
from test_equilibrium_numbers import BEAD  # the bead on a circle whose equilibrium is found in numbers
from typer.testing import CliRunner

from vibcalc.cli import app

ROOT = Path(__file__).resolve().parents[1]
NUMBER = r"-?\d+\.?\d*(?:e[-+]?\d+)?"


def _monodromy_multipliers(stiffness, period) -> list[complex]:
    """The eigenvalues of Φ(T) of x'' + k(t) x = 0, each column integrated by mpmath's Taylor series at 30
    digits (no vibcalc)."""
    with mp.workdps(30):
        columns = []
        for start in ([1, 0], [0, 1]):
            solution = mp.odefun(lambda t, y: [y[1], -stiffness(t) * y[0]], 0, start)
            columns.append(solution(period))
        phi = mp.matrix([[columns[0][0], columns[1][0]], [columns[0][1], columns[1][1]]])
        return [complex(mu) for mu in mp.eig(phi)[0]]


def _mathieu():
    # problems/mathieu.txt: m = k = 1, k(t) = 1 + 0.1 cos 2t, T = π
    return _monodromy_multipliers(lambda t: 1 + mp.mpf("0.1") * mp.cos(2 * t), mp.pi)


def _kapitza():
    # problems/kapitza-stable.txt linearized at θ = π + φ: φ'' − (g − aW² cos Wt)/l φ = 0, T = 2π/W
    g, length, a, w = mp.mpf("9.81"), 1, mp.mpf("0.1"), 60
    return _monodromy_multipliers(lambda t: -(g - a * w**2 * mp.cos(w * t)) / length, 2 * mp.pi / w)


def _unit(text: str) -> float:
    """The unit of a printed number's last digit: 0.95496314 → 1e-8, 1.0000000 → 1e-7."""
    mantissa, _, exponent = text.lstrip("-").partition("e")
    places = len(mantissa.partition(".")[2])
    return 10.0 ** (-places + (int(exponent) if exponent else 0))


def _digits(text: str) -> int:
    return len(text.lstrip("-").partition("e")[0].replace(".", "").lstrip("0"))


def _right(text: str, truth: float) -> None:
    """Every digit printed is the truth's: within one unit of the last one."""
    assert abs(float(text) - truth) <= _unit(text), (text, truth)


def _run(*args: str) -> str:
    result = CliRunner().invoke(app, list(args))
    assert result.exit_code == 0, result.stderr
    return result.stdout + result.stderr


@pytest.mark.parametrize("name, truth", [("mathieu", _mathieu), ("kapitza-stable", _kapitza)])
def test_floquet_multipliers_print_the_digits_their_bound_supports(name, truth):
    import json

    exact = sorted(truth(), key=lambda z: (-abs(z), -z.imag))
    path = str(ROOT / "problems" / f"{name}.txt")
    found = json.loads(_run("freq", path, "--json"))["floquet"]
    for mu, error, true in zip(found["multipliers"], found["multiplier_errors"], exact, strict=True):
        assert abs(complex(mu["re"], mu["im"]) - true) <= error  # the bound holds
        assert error < 1e-6  # and says something
    note = re.search(r"multipliers μ = (.*?);", _run("freq", path)).group(1)
    working = "\n".join(line for line in _run("derive", path, "--show-steps").splitlines() if line.startswith("μ"))
    if name == "kapitza-stable":  # one pair μ, μ̄ = a ± bi, as a damped pair of eigenvalues prints
        top = next(z for z in exact if z.imag > 0)
        for text in (note, working.partition(" = ")[2]):
            real, imaginary = re.fullmatch(rf"({NUMBER}) ± ({NUMBER})i", text).groups()
            _right(real, top.real)
            _right(imaginary, top.imag)
            assert _digits(real) >= 7 and _digits(imaginary) >= 7
        assert working.startswith("μ₁,₂ = ")
    else:  # two real multipliers, each alone
        shown = [note.split(", "), re.findall(rf"μ[₁₂] = ({NUMBER})$", working, re.M)]
        for texts in shown:
            assert len(texts) == 2
            for text, true in zip(texts, exact, strict=True):
                _right(text, true.real)
                assert _digits(text) >= 7


@pytest.mark.parametrize("c", ["2.0000001", "2.000000001"])
def test_a_lone_real_eigenvalue_prints_the_digits_its_bound_supports(c, tmp_path):
    # m = k = 1, c just above 2√(km): two real roots close together, whose floating-point error is near √ε;
    # by hand s = −c/2 ± √(c²/4 − 1), ω_n = √(k/m) = 1, ζ = c/2
    path = tmp_path / "near-critical.txt"
    path.write_text(
        f"coordinates: x\nparameters: m = 1, k = 1, c = {c}\nmass m at x\nspring k stretch x\ndamper c rate x'\n",
        encoding="utf-8",
    )
    with mp.workdps(30):
        half = mp.mpf(c) / 2
        roots = [float(-half + mp.sqrt(half**2 - 1)), float(-half - mp.sqrt(half**2 - 1))]
        zeta = float(half)
    working = re.findall(rf"^s[₁₂] = ({NUMBER})$", _run("derive", str(path), "--show-steps"), re.M)
    quiet = _run("freq", str(path), "-q").split()
    table = [
        line.split()[8]
        for line in _run("freq", str(path), "--format", "plain").splitlines()
        if re.match(r"^[12] overdamped", line)
    ]
    for texts in (working, quiet, table):
        assert len(texts) == 2
        for text, true in zip(texts, roots, strict=True):
            _right(text, true)
            assert _digits(text) >= 6
    assert working == table  # the working's digits are the table's (one rule)
    note = re.search(rf"ω_n = ({NUMBER}) rad/s, ζ = ({NUMBER}) > 1", _run("freq", str(path))).groups()
    _right(note[0], 1.0)
    _right(note[1], zeta)


def test_an_equilibrium_found_in_numbers_and_its_stretch_print_their_bounds_digits_everywhere(tmp_path):
    # the bead at (cos φ, sin φ) on the unit circle, a spring to (2, 0): dV/dφ = 0 for
    # V = m g sin φ + k (d − l₀)²/2 solved by mpmath at 30 digits; the stretch is d − l₀ there
    import json

    path = tmp_path / "bead.txt"
    path.write_text(BEAD, encoding="utf-8")
    with mp.workdps(30):

        def distance(phi):
            return mp.sqrt((mp.cos(phi) - 2) ** 2 + mp.sin(phi) ** 2)

        def potential(phi):
            return mp.mpf("9.81") * mp.sin(phi) + 20 * (distance(phi) - mp.mpf("0.5")) ** 2 / 2

        phi = mp.findroot(lambda p: mp.diff(potential, p), mp.mpf("-0.41"))
        truth = {"x": mp.cos(phi), "y": mp.sin(phi), "stretch": distance(phi) - mp.mpf("0.5")}
    plain = _run("freq", str(path), "--format", "plain")
    x, y = re.search(rf"^# equilibrium x=({NUMBER}) y=({NUMBER})", plain, re.M).groups()
    stretch = re.search(rf"^# static-stretch delta_st=({NUMBER}) ", plain, re.M).group(1)
    working = _run("derive", str(path), "--show-steps")
    assert f"x = {x}, y = {y}" in working and f"length l0 = {stretch}" in working  # the working's digits too
    for text, name in ((x, "x"), (y, "y"), (stretch, "stretch")):
        digits = _digits(text)
        assert digits >= 13, text
        with mp.workdps(30):  # every digit printed is the truth's, rounded there
            assert mp.mpf(text) == mp.mpf(mp.nstr(truth[name], digits, strip_zeros=False)), (text, truth[name])
    data = json.loads(_run("freq", str(path), "--json"))
    chosen = data["equilibrium"]["values"]
    (deflection,) = data["static_deflections"]
    assert (chosen["x"]["latex"], chosen["y"]["latex"], deflection["latex"]) == (x, y, stretch)
    assert abs(deflection["value"] - float(truth["stretch"])) < 1e-15  # the value keeps the double


HEAVILY_DAMPED_MATHIEU = """coordinates: x
parameters: m = 1, k = 1, eps = 0.1, W = 2, c = 20
mass m at x
spring k*(1 + eps*cos(W*t)) stretch x
damper c rate x'
"""


def test_a_multiplier_below_its_bound_gives_its_exponent_only_from_above(tmp_path):
    """x'' + 20 x' + (1 + 0.1 cos 2t) x = 0: Liouville's formula gives μ₁μ₂ = exp(−c/m·T) = e^(−20π) exactly,
    so the small multiplier (≈ 6e-28) lies far below the monodromy's round-off (≈ 1e-13). Its exponent,
    −c/m − Re(λ₁) ≈ −19.95, must not be printed as a number (it was −13.24, and 0 in the note); the note gives
    the true upper bound ``≤ …`` and JSON a null real part and error."""
    import json
    import math

    problem = tmp_path / "damped-mathieu.txt"
    problem.write_text(HEAVILY_DAMPED_MATHIEU, encoding="utf-8")
    runner = CliRunner()
    result = runner.invoke(app, ["freq", "--json", str(problem)])
    assert result.exit_code == 0, result.output
    floquet = json.loads(result.stdout)["floquet"]
    import numpy as np
    from scipy.integrate import solve_ivp

    period = math.pi

    def rhs(t, y):
        return [y[1], -20.0 * y[1] - (1 + 0.1 * math.cos(2 * t)) * y[0]]

    columns = [
        solve_ivp(rhs, (0, period), start, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
        for start in ([1, 0], [0, 1])
    ]
    big = float(max(abs(np.linalg.eigvals(np.column_stack(columns)))))  # the large multiplier, well above round-off
    assert abs(floquet["multipliers"][0]["re"] - big) <= floquet["multiplier_errors"][0] + 1e-10
    exponents = floquet["exponents_per_s"]
    truth_small = -20.0 - math.log(big) / period  # ln(μ₂)/T from μ₁μ₂ = e^(−20T)
    assert truth_small < -19.9
    assert exponents[1]["re"] is None and floquet["exponent_errors_per_s"][1] is None
    assert abs(exponents[0]["re"] - math.log(big) / period) <= floquet["exponent_errors_per_s"][0]
    note = runner.invoke(app, ["freq", str(problem)]).stderr
    shown = re.search(r"ln\(μ\)/T = (\S+), ≤ (" + NUMBER + r") 1/s", note)
    assert shown is not None, note
    assert truth_small <= float(shown.group(2))  # a bound that holds
    assert float(shown.group(2)) < -9  # and says something: below the round-off's ln(1e-13)/T ≈ −9.5
