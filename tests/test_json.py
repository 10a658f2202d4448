"""JSON output validates against the schema shipped in the package."""

from __future__ import annotations

import json
from importlib import resources

import jsonschema
import pytest
from conftest import PROBLEMS_DIR

from vibcalc.cli import app

SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)

CASES = [
    ("check", "pulley"),
    ("freq", "pulley"),
    ("freq", "spring-pendulum"),
    ("freq", "point-on-circle"),
    ("freq", "cylinder-on-wedge"),
    ("freq", "inverted-pendulum"),
    ("freq", "damped-two-dof"),
    ("modes", "double-pendulum"),
    ("modes", "bead-on-ellipse"),
    ("derive", "spring-pendulum"),
    ("verify", "damped-oscillator"),
]


def test_schema_is_valid():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("command, name", CASES, ids=[f"{c}-{n}" for c, n in CASES])
def test_output_validates(runner, command, name):
    args = [command, str(PROBLEMS_DIR / f"{name}.txt"), "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    VALIDATOR.validate(data)
    assert data["command"] == command


def test_steps_validate(runner):
    result = runner.invoke(app, ["derive", str(PROBLEMS_DIR / "pulley.txt"), "--show-steps", "--json"])
    data = json.loads(result.stdout)
    VALIDATOR.validate(data)
    titles = [step["title"] for step in data["steps"]]
    # the order of the lecture note's Solution 1
    order = [
        "Coordinates and constraints",
        "Kinetic energy",
        "Potential energy",
        "Lagrangian",
        "Lagrange's equation for x",
        "Lagrange's equations",
        "Static equations",
        "Mass matrix",
        "Stiffness matrix",
        "Characteristic equation",
        "Natural frequencies",
    ]
    positions = [titles.index(t) for t in order]
    assert positions == sorted(positions)


def test_numbers_are_numbers_and_nothing_is_nan(runner):
    result = runner.invoke(app, ["freq", str(PROBLEMS_DIR / "inverted-pendulum.txt"), "--json"])
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout
    mode = json.loads(result.stdout)["modes"][0]
    assert mode["omega_rad_s"] is None and mode["kind"] == "unstable"
    assert isinstance(mode["growth_rate_per_s"], float)
