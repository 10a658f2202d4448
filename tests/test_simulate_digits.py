"""The printed digits of `simulate` of a member beside lumped elements: every number against the exact
motion, and the same output whatever the BLAS thread count.

The truth: the cantilever of problems/cantilever-spring-mass.txt released from rest along one mode is that
mode alone, w(x, t) = A φₙ(x) cos ωₙt and z(t) = A zₙ cos ωₙt, with φₙ, zₙ, ωₙ the exact Euler–Bernoulli
boundary-value problem's (the spring-mass acting on the free end as k m ω²/(k − m ω²); mpmath, 40 digits) and
A from the start, whose largest |value| of the member's and the lumped coordinates' is the amplitude.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = ROOT / "problems"
M, K = 1, 10


def _frequency(b):
    w2 = b**4
    return (K - M * w2) * (1 + mp.cos(b) * mp.cosh(b)) + M * K * b * (mp.cos(b) * mp.sinh(b) - mp.sin(b) * mp.cosh(b))


def _mode(n: int):
    """ω, φ(x) and z of the n-th exact mode (any scale)."""
    beta, count, x, step = None, 0, mp.mpf("0.01"), mp.mpf("0.01")
    while count < n:
        if mp.sign(_frequency(x)) != mp.sign(_frequency(x + step)):
            beta, count = mp.findroot(_frequency, (x, x + step), solver="anderson"), count + 1
        x += step
    c1, c3 = mp.sinh(beta) + mp.sin(beta), -(mp.cosh(beta) + mp.cos(beta))  # φ''(1) = 0, clamped at 0

    def phi(s):
        return c1 * (mp.cosh(beta * s) - mp.cos(beta * s)) + c3 * (mp.sinh(beta * s) - mp.sin(beta * s))

    return beta**2, phi, K * phi(1) / (K - M * beta**4)


def _unit(text: str) -> float:
    """The unit of ``text``'s last printed digit."""
    mantissa, _, exponent = text.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (int(exponent or 0) - decimals)


def _right(text: str, truth) -> bool:
    """``text`` is ``truth`` to its printed digits (within half a unit of its last one)."""
    return abs(mp.mpf(text) - truth) <= mp.mpf(_unit(text)) / 2 * (1 + mp.mpf("1e-9"))


@pytest.mark.parametrize(("mode", "coarsest"), [(1, 1e-9), (3, 1e-5)])
def test_simulate_prints_only_right_digits(mode, coarsest):
    # 7d0bf06 printed 10 digits whatever the mesh supports: the mode-3 start's w(L/4) is 2e-9 off the exact
    # mode at 128 elements, and its last digits changed with the BLAS threads
    args = ["simulate", str(PROBLEMS / "cantilever-spring-mass.txt"), "--until", "20", "--every", "0.5"]
    out = CliRunner().invoke(app, [*args, "--initial", f"mode{mode}=0.01", "--timeout", "3600"])
    assert out.exit_code == 0, out.output
    lines = out.stdout.splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("# time-response"))
    assert lines[head].split()[2:] == ["t", "w(L/4)", "w(L/2)", "w(3L/4)", "w(L)", "z"]
    rows = [line.split() for line in lines[head + 1 :] if line and not line.startswith("#")]
    assert len(rows) == 41
    with mp.workdps(40):
        omega, phi, z = _mode(mode)
        at = [phi(mp.mpf(x)) for x in ("0.25", "0.5", "0.75", "1")] + [z]
        first = [mp.mpf(v) for v in rows[0][1:]]
        big = max(range(5), key=lambda j: abs(at[j]))
        scale = mp.mpf("0.01") * mp.sign(first[big]) / at[big]  # the start: its largest |value| 0.01
        wrong, digits = [], []
        for row in rows:
            t = mp.mpf(row[0])
            for text, amplitude in zip(row[1:], at, strict=True):
                truth = scale * amplitude * mp.cos(omega * t)
                if text == "-" or not _right(text, truth):
                    wrong.append((row[0], text, mp.nstr(truth, 15)))
                elif row is not rows[0]:  # (z(0) = 0.01 is printed as 0.01: trailing zeros are dropped)
                    digits.append(_unit(text))
    assert not wrong, wrong
    # and the digits are there: mode 3's ω is 4.7e-7 rad/s from the half mesh's, 9e-6 of its phase by t = 20
    assert max(digits) <= coarsest, max(digits)


def test_simulate_is_the_same_with_one_and_two_blas_threads():
    # the tuned-mass damper's w(L/4) at t = 0.5 printed 2.177628774e-06 with one thread, ...775e-06 with two
    outputs = []
    for threads in ("1", "2"):
        env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "MKL_NUM_THREADS")}
        env |= {"OPENBLAS_NUM_THREADS": threads, "PYTHONPATH": str(ROOT / "src"), "NO_COLOR": "1"}
        done = subprocess.run(
            [sys.executable, "-m", "vibcalc", "simulate", str(PROBLEMS / "cantilever-tmd.txt"), "--timeout", "3600"],
            capture_output=True,
            text=True,
            env=env,
            cwd=ROOT,
            timeout=1800,
        )
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    assert outputs[0] == outputs[1]
    assert "2.17763e-06" in outputs[0]  # w(L/4) at t = 0.5, to the digits the mesh supports


def test_simulate_json_keeps_every_digit_within_its_bound():
    args = ["simulate", "--json", str(PROBLEMS / "cantilever-spring-mass.txt"), "--until", "20", "--every", "0.5"]
    out = CliRunner().invoke(app, [*args, "--initial", "mode3=0.01", "--timeout", "3600"])
    assert out.exit_code == 0, out.output
    simulation = json.loads(out.stdout)["simulation"]
    bounds = simulation["member"]["error_bounds"]
    with mp.workdps(40):
        omega, phi, z = _mode(3)
        at = [phi(mp.mpf(x)) for x in ("0.25", "0.5", "0.75", "1")] + [z]
        first = simulation["positions"][0]
        big = max(range(5), key=lambda j: abs(at[j]))
        scale = mp.mpf("0.01") * mp.sign(first[big]) / at[big]
        names = list(simulation["initial_positions"])
        assert names == ["w(L/4)", "w(L/2)", "w(3L/4)", "w(L)", "z"] == list(bounds["initial_positions"])
        for j, name in enumerate(names):
            q0, e = simulation["initial_positions"][name], bounds["initial_positions"][name]
            assert abs(q0 - scale * at[j]) <= e, (j, q0, e)
        for t, row, errors in zip(simulation["times_s"], simulation["positions"], bounds["positions"], strict=True):
            for j, (value, e) in enumerate(zip(row, errors, strict=True)):
                truth = scale * at[j] * mp.cos(omega * mp.mpf(t))
                assert abs(value - truth) <= e, (t, j, value, mp.nstr(truth, 15), e)


def test_a_plucked_string_is_within_its_bounds_of_dalembert(tmp_path):
    # a start at a point has a kink, slower to converge than h²: plucked at 0.3 the h² rule's bound was
    # exceeded once (1.10 × at one station and time); the bound of a point start takes the rate h^½
    import numpy as np

    path = tmp_path / "string.txt"
    path.write_text("string s length 1 T=1 rho=1 ends fixed fixed\n", encoding="utf-8")
    args = ["simulate", "--json", str(path), "--until", "2", "--every", "0.02", "--initial", "s(0.3)=0.01"]
    out = CliRunner().invoke(app, [*args, "--timeout", "3600"])
    assert out.exit_code == 0, out.output
    simulation = json.loads(out.stdout)["simulation"]
    x = np.array(simulation["member"]["stations"])
    t = np.array(simulation["times_s"])
    h, a = 0.01, 0.3

    def f(z):  # the triangle through (a, h), extended odd and 2-periodic: u = ½[f(x − t) + f(x + t)]
        z = np.mod(z + 1, 2) - 1
        s = np.abs(z)
        return np.sign(z) * np.where(s <= a, h * s / a, h * (1 - s) / (1 - a))

    exact = 0.5 * (f(x[None, :] - t[:, None]) + f(x[None, :] + t[:, None]))
    error = np.abs(np.array(simulation["positions"]) - exact)
    assert np.all(error <= np.array(simulation["member"]["error_bounds"]["positions"]))
