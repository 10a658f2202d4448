"""``Problem.response``, ``Problem.sweep`` and ``Problem.simulate``: the CLI's commands from Python, their
``to_dict()`` the CLI's JSON for the same problem and options, and the numbers against closed forms."""

from __future__ import annotations

import io
import json
import math
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import vibcalc
from vibcalc.cli import Environment, main

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = ROOT / "problems"
SCHEMA = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))


def _cli_json(*args: str) -> dict:
    out, err = io.StringIO(), io.StringIO()
    env = Environment(None, out, err, False, False, False)
    assert main(list(args), env=env) == 0, err.getvalue()
    return json.loads(out.getvalue())


def _same_as_cli(result, *args: str) -> dict:
    data = result.to_dict()
    jsonschema.validate(data, SCHEMA)
    assert data == _cli_json(*args, "--json")
    assert json.loads(json.dumps(data)) == data
    return data


def test_response_is_the_clis_and_den_hartogs():
    path = str(PROBLEMS / "vibration-absorber.txt")
    result = vibcalc.load(path).response()
    assert result.command == "response"
    _same_as_cli(result, "response", path)
    # options and set= as on the command line
    result = vibcalc.load(path).response(start=5, stop=50, points=50, set={"c": 8})
    _same_as_cli(result, "response", path, "--from", "5", "--to", "50", "--points", "50", "--set", "c=8")
    # the main mass stands still at w = sqrt(ka/ma) = 20 rad/s (the file's forcing frequency)
    forcing = result.response.forcing
    assert forcing.amplitude[0] == pytest.approx(0, abs=1e-9)
    assert forcing.amplitude[1] == pytest.approx(10 / 80, rel=1e-9)  # the absorber's F0/ka


def test_response_of_one_dof_is_the_closed_form():
    p = vibcalc.parse(
        "coordinates: x\nparameters: m = 2, k = 50, c = 3, F0 = 4, w = 1\n"
        "mass m at x\nspring k stretch x\ndamper c rate x'\nforce F0*cos(w*t) on x\n",
        name="one.txt",
    )
    r = p.response(start=1, stop=20, points=40).response
    w = np.asarray(r.omega)
    assert np.allclose(r.amplitude[0], 4 / np.sqrt((50 - 2 * w**2) ** 2 + (3 * w) ** 2), rtol=1e-10)


def test_sweep_is_the_clis_and_finds_the_closed_form_instability():
    path = str(PROBLEMS / "gyroscopic-stabilised.txt")
    result = vibcalc.load(path).sweep("Omega=0:3:0.01")
    assert result.command == "sweep"
    _same_as_cli(result, "sweep", path, "Omega=0:3:0.01")
    edges = sorted(c.value for c in result.sweep.crossings if c.kind in ("unstable", "stable"))
    assert edges == pytest.approx([1.0, math.sqrt(2)], rel=1e-10)  # unstable for 1 < Ω < √2 (the file's header)
    chain = str(PROBLEMS / "two-mass-three-springs.txt")
    two = vibcalc.load(chain).sweep("k=10:100:10", "m=1:2:5n", jobs=2, orders=(1,), campbell=False)
    _same_as_cli(two, "sweep", chain, "k=10:100:10", "m=1:2:5n", "--jobs", "2", "--orders", "1", "--no-campbell")


def test_simulate_is_the_clis_and_the_small_swing_is_harmonic():
    path = str(PROBLEMS / "simple-pendulum.txt")
    result = vibcalc.load(path).simulate(until=2, every=0.5, initial={"theta": 1.5})
    assert result.command == "simulate"
    _same_as_cli(result, "simulate", path, "--until", "2", "--every", "0.5", "--initial", "theta=1.5")
    small = vibcalc.load(path).simulate(until=3, every=0.25, initial={"theta": 1e-4, "theta'": 0})
    _same_as_cli(
        small, "simulate", path, "--until", "3", "--every", "0.25", "--initial", "theta=0.0001", "--initial", "theta'=0"
    )
    omega = small.frequencies[0]
    t = np.asarray(small.time_response.times)
    theta = np.asarray(small.time_response.positions)[:, 0]
    assert np.allclose(theta, 1e-4 * np.cos(omega * t), atol=1e-9)  # θ₀ cos ωt, ω = √(g/l)


@pytest.mark.parametrize(
    "call",
    [
        lambda p: p.response(points=5),
        lambda p: p.response(start=10, stop=1),
        lambda p: p.response(start=-1),
        lambda p: p.sweep(),
        lambda p: p.sweep("k=1:2:3n", orders=(0,)),
        lambda p: p.sweep("k=1:2:3n", jobs=0),
        lambda p: p.simulate(until=-1),
        lambda p: p.simulate(until=2e6),
        lambda p: p.simulate(initial={"x": [1]}),
        lambda p: p.simulate(initial={"nope": 1}),
    ],
)
def test_wrong_options_are_usage_errors(call):
    p = vibcalc.load(PROBLEMS / "vibration-absorber.txt")
    with pytest.raises(vibcalc.UsageError):
        call(p)
