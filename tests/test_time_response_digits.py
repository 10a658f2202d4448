"""The printed digits of ``vibcalc simulate`` of a lumped system: every number against the exact motion, in
every format, and JSON's bound on every number.

The truths, each written here and none from vibcalc:
- the simple pendulum released from rest at θ₀: sin(θ/2) = k sn(K − ω₀t | k²), k = sin(θ₀/2), K = K(k²), and
  θ' = −2kω₀ cn(K − ω₀t | k²) (Jacobi's elliptic functions, mpmath at 40 digits);
- the damped oscillator's closed form, x = e^(−ζωₙt)(x₀ cos ω_d t + ζωₙx₀/ω_d sin ω_d t);
- a damped 2-DOF chain by the matrix exponential of its hand-built state matrix (scipy.linalg.expm).
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import jsonschema
import mpmath as mp
import numpy as np
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = ROOT / "problems"


def _unit(text: str) -> float:
    """The unit of ``text``'s last printed digit."""
    mantissa, _, exponent = text.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 10.0 ** (int(exponent or 0) - decimals)


def _right(text: str, truth) -> bool:
    """``text`` is ``truth`` to its printed digits (within half a unit of its last one)."""
    return abs(mp.mpf(text.replace("−", "-")) - truth) <= mp.mpf(_unit(text)) / 2 * (1 + mp.mpf("1e-9"))


def _run(*args: str) -> str:
    out = CliRunner().invoke(app, ["simulate", *args, "--timeout", "3600"])
    assert out.exit_code == 0, out.output
    return out.stdout


def _table(text: str, fmt: str) -> list[list[str]]:
    """The time response's rows (t and each coordinate) as printed in ``fmt``."""
    lines = text.splitlines()
    if fmt in ("plain", "tsv"):
        mark = "# time-response" if fmt == "plain" else "[time-response]"
        head = next(i for i, line in enumerate(lines) if line.startswith(mark)) + (fmt == "tsv")
        rows = []
        for line in lines[head + 1 :]:
            if not line or line.startswith("#"):
                break
            rows.append(line.split())
        return rows
    mark = {"table": "│", "markdown": "|"}[fmt]
    head = next(i for i, line in enumerate(lines) if "ime response (" in line)
    rows = []
    for line in lines[head + 1 :]:
        cells = [c.strip() for c in line.strip().strip(mark).split(mark)]
        if line.strip().startswith(mark) and cells and cells[0].replace(".", "").replace("e-", "").isdigit():
            rows.append(cells)
        elif rows and not line.strip().startswith(mark) and not line.strip().startswith(("╰", "├")):
            break
    return rows


def _check(rows: list[list[str]], truth, finest: float | None = None) -> None:
    """Every printed number is right to its digits; with ``finest``, the last printed digit's unit is at most
    that somewhere (the bound does not throw every digit away)."""
    wrong, units = [], []
    for row in rows:
        t = mp.mpf(row[0])
        for j, text in enumerate(row[1:]):
            exact = truth(t, j)
            if text == "-":
                continue  # not even the first digit is known: nothing is claimed
            if not _right(text, exact):
                wrong.append((row[0], j, text, mp.nstr(exact, 15)))
            units.append(_unit(text))
    assert not wrong, wrong
    if finest is not None:
        assert units and min(units) <= finest, min(units)


def _within_bounds(simulation: dict, truth, own) -> None:
    """Every position and velocity of the JSON ``simulation`` within its bound (plus the truth's ``own``
    round-off) of ``truth(t)``: (the positions, the velocities)."""
    bounds = simulation["error_bounds"]
    for t, q, v, eq, ev in zip(
        simulation["times_s"],
        simulation["positions"],
        simulation["velocities"],
        bounds["positions"],
        bounds["velocities"],
        strict=True,
    ):
        exact_q, exact_v = truth(t)
        for value, exact, e in (*zip(q, exact_q, eq, strict=True), *zip(v, exact_v, ev, strict=True)):
            assert abs(value - exact) <= e + own, (t, value, exact, e)


def _pendulum(theta0: str, g: str = "9.81", length: str = "1"):
    """θ(t) and θ'(t) of the simple pendulum released from rest at θ₀ (Jacobi's sn and cn)."""
    k = mp.sin(mp.mpf(theta0) / 2)
    w0 = mp.sqrt(mp.mpf(g) / mp.mpf(length))
    m = k**2
    K = mp.ellipk(m)

    def theta(t):
        return 2 * mp.asin(k * mp.ellipfun("sn", K - w0 * t, m))

    def rate(t):
        return -2 * k * w0 * mp.ellipfun("cn", K - w0 * t, m)

    return theta, rate


PENDULUM = [str(PROBLEMS / "simple-pendulum.txt"), "--until", "10", "--every", "0.5", "--initial", "theta=3.0"]


@pytest.mark.parametrize("fmt", ["plain", "tsv", "table", "markdown"])
def test_a_large_swing_of_the_pendulum_prints_only_right_digits(fmt):
    # rtol 1e-10 printed θ(9) = -0.1661226064 released from 3.0 rad: the exact one is -0.16612267378
    text = _run(*PENDULUM, "-f", fmt)
    rows = _table(text, fmt)
    assert len(rows) == 21 and rows[18][0] == "9"
    with mp.workdps(40):
        theta, _ = _pendulum("3.0")
        _check(rows, lambda t, j: theta(t), finest=1e-7 if fmt in ("plain", "tsv") else 1e-5)


@pytest.mark.parametrize("theta0", ["1.5", "3.0", "3.1"])
def test_the_pendulums_json_is_within_its_bounds_of_the_exact_motion(theta0):
    args = [str(PROBLEMS / "simple-pendulum.txt"), "--until", "10", "--every", "0.25", "--initial"]
    simulation = json.loads(_run(*args, f"theta={theta0}", "--json"))["simulation"]
    bounds = simulation["error_bounds"]
    with mp.workdps(40):
        theta, rate = _pendulum(theta0)
        own = mp.mpf("1e-30")  # the truth's own round-off at 40 digits (θ'(0) = cn(K) is 1e-42, not 0)
        _within_bounds(simulation, lambda t: ([theta(mp.mpf(t))], [rate(mp.mpf(t))]), own)
        assert max(e[0] for e in bounds["positions"]) < 1e-3  # a bound, not a shrug


def test_the_damped_oscillator_prints_only_the_closed_forms_digits():
    m_, k_, c_, x0 = 1, 100, 2, mp.mpf("0.1")  # problems/damped-oscillator.txt
    text = _run(
        str(PROBLEMS / "damped-oscillator.txt"), "--until", "5", "--every", "0.1", "--initial", "x=0.1", "-f", "tsv"
    )
    rows = _table(text, "tsv")
    assert len(rows) == 51
    with mp.workdps(40):
        wn = mp.sqrt(mp.mpf(k_) / m_)
        zeta = mp.mpf(c_) / (2 * mp.sqrt(mp.mpf(k_) * m_))
        wd = wn * mp.sqrt(1 - zeta**2)

        def x(t, _j):
            return mp.exp(-zeta * wn * t) * (x0 * mp.cos(wd * t) + zeta * wn * x0 / wd * mp.sin(wd * t))

        _check(rows, x, finest=1e-10)


def test_a_damped_two_dof_chain_is_the_matrix_exponential_to_its_digits():
    from scipy.linalg import expm

    k_, c_ = 100.0, 1.0  # problems/damped-two-dof.txt: m = 1, k from the ground to x1 and x1 to x2, c on x1
    K = np.array([[2 * k_, -k_], [-k_, k_]])
    C = np.array([[c_, 0.0], [0.0, 0.0]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-K, -C]])
    y0 = np.array([0.1, 0.0, 0.0, 0.0])
    args = [str(PROBLEMS / "damped-two-dof.txt"), "--until", "4", "--every", "0.2", "--initial", "x1=0.1"]
    rows = _table(_run(*args, "-f", "plain"), "plain")
    assert len(rows) == 21

    def state(t):
        return expm(A * float(t)) @ y0

    _check(rows, lambda t, j: mp.mpf(float(state(t)[j])), finest=1e-9)
    document = json.loads(_run(*args, "--json"))
    jsonschema.validate(document, json.loads((resources.files("vibcalc") / "schema.json").read_text("utf-8")))
    simulation = document["simulation"]
    floor = 1e-14  # the matrix exponential's own round-off at these sizes
    _within_bounds(simulation, lambda t: (state(t)[:2], state(t)[2:]), floor)
