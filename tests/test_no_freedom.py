"""Constraints that leave no degree of freedom (issue: the new users' empty table, exit 0, no note).

The truth is the count, by hand: 2 coordinates, 2 independent constraints, s = n − m = 0: nothing can move,
so there is no natural frequency, no mode and no motion. freq, modes, check and derive answer with dof 0 and
a W208 note on stderr; verify, response, sweep, simulate, backbone and cycle refuse at the last constraint."""

from __future__ import annotations

import json

import pytest

from vibcalc.cli import app

FIXED = """title: fixed point
coordinates: x, y
parameters: m = 1, k = 2, F0 = 1, w = 1
mass m at (x, y)
spring k between O and (x, y)
force F0*cos(w*t) on x
constraint x = 1
constraint x^2 + y^2 = 5
"""


@pytest.fixture
def fixed(tmp_path):
    path = tmp_path / "fixed.txt"
    path.write_text(FIXED, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize("command", ["freq", "modes", "check", "derive"])
def test_describing_commands_answer_dof_0_with_a_note(command, fixed, runner):
    result = runner.invoke(app, [command, fixed])
    assert result.exit_code == 0, result.output
    assert "# dof 0" in result.stdout
    assert "W208" in result.stderr and "no degree of freedom" in result.stderr
    assert f"{fixed}:8:1:" in result.stderr


def test_freq_json_says_dof_0_and_no_modes(fixed, runner):
    result = runner.invoke(app, ["freq", fixed, "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == 0 and data.get("modes", []) == []  # no mode: the key is left out, as for any answer without
    assert any(w["code"] == "W208" for w in data["warnings"])


@pytest.mark.parametrize(
    "args",
    [["verify"], ["response"], ["sweep", "k=1:2:3n"], ["simulate"], ["backbone"], ["cycle"]],
    ids=lambda a: a[0],
)
def test_motion_commands_refuse_at_the_last_constraint(args, fixed, runner):
    result = runner.invoke(app, [args[0], fixed, *args[1:]])
    assert result.exit_code == 1, result.output
    assert result.stdout == ""
    assert f"{fixed}:8:1: error: nothing to {args[0]}" in result.stderr
    assert "lines 7 and 8 leave no degree of freedom" in result.stderr
    assert "Traceback" not in result.stderr


# every coordinate fixed by a constraint of its own, by hand x = 0 and y = 1: no generalized coordinate is left
EXPLICIT = """title: a mass held at a point
coordinates: x, y
parameters: m = 1, k = 10, g = 9.81
mass m at (x, y)
spring k stretch x
gravity g
constraint x = 0
constraint y = 1
"""


@pytest.mark.parametrize(
    "args", [["freq"], ["modes"], ["derive"], ["derive", "--show-steps"], ["modes", "--show-steps"]]
)
def test_a_system_that_cannot_move_says_so_in_place_of_an_empty_equilibrium(args, runner, tmp_path):
    path = tmp_path / "held.txt"
    path.write_text(EXPLICIT, encoding="utf-8")
    table = runner.invoke(app, [*args, str(path), "--format", "table"])
    assert table.exit_code == 0, table.output
    words = " ".join(table.stdout.split())  # the table's lines wrap at the terminal's width
    assert "x = 0" in words and "y = 1" in words and "no motion to analyse" in words
    assert "(stable)" not in words and "natural frequencies" not in words
    assert "Lagrange's equations" not in words and "Equilibria" not in words
    plain = runner.invoke(app, [*args, str(path), "--format", "plain"]).stdout
    assert "x=0 y=1" in plain or "x = 0" in plain
    assert "# equilibrium" not in plain and "# mode kind" not in plain
    tex = runner.invoke(app, [*args, str(path), "--format", "latex"]).stdout
    assert "no motion to analyse" in " ".join(tex.split())


# FIXED by hand: x = 1 is eliminated, y is kept with x² + y² = 5, which is y² − 4 = 0 once x = 1: two
# coordinates less two constraints leave s = 0, and the point is held at (1, ±2), where nothing can move
@pytest.mark.parametrize(
    "args", [["freq"], ["modes"], ["derive"], ["derive", "--show-steps"], ["modes", "--show-steps"]]
)
def test_coordinates_tied_by_as_many_implicit_constraints_cannot_move(args, fixed, runner):
    table = runner.invoke(app, [*args, fixed, "--format", "table"])
    assert table.exit_code == 0, table.output
    words = " ".join(table.stdout.split())
    assert "x = 1" in words and "no motion to analyse" in words
    assert "(stable)" not in words and "natural frequencies" not in words and "equilibrium: y" not in words
    assert "Lagrange's equations" not in words and "Equations of motion" not in words
    plain = runner.invoke(app, [*args, fixed, "--format", "plain"]).stdout
    assert "# no-motion" in plain or "# No motion" in plain
    assert "# equilibrium" not in plain and "# mode kind" not in plain


@pytest.mark.parametrize("command", ["freq", "modes", "derive", "check"])
def test_json_of_a_system_that_cannot_move_says_no_motion(command, fixed, runner):
    from importlib import resources

    import jsonschema
    import sympy as sp
    from test_json_exact import read_back

    result = runner.invoke(app, [command, fixed, "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    assert data["dof"] == 2 - 2  # by hand: n − m
    for key in ("equilibrium", "equilibria", "matrices", "modes", "equations"):
        assert key not in data, key
    assert "stable" not in result.stdout
    # the equations it gives, read back by docs/json.md's recipe, hold exactly the hand's points (1, ±2) of
    # x = 1, x² + y² = 5
    held = [read_back(f["expr"], data["symbols"]) for f in data["no_motion"]["fixed"]]
    x, y = sorted(set().union(*(eq.free_symbols for eq in held)), key=str)
    assert (x.name, y.name) == ("x", "y")
    points = {(p[x], p[y]) for p in sp.solve(held, [x, y], dict=True)}
    assert points == {(sp.Integer(1), sp.Integer(2)), (sp.Integer(1), sp.Integer(-2))}


def test_one_implicit_constraint_on_two_coordinates_still_moves(runner, tmp_path):
    # by hand: 2 coordinates, 1 constraint (a circle of radius √5): s = 1, a pendulum of length √5, ω² = g/√5
    path = tmp_path / "circle.txt"
    path.write_text(
        "coordinates: x, y\nparameters: m = 1, g = 9.81\nmass m at (x, y)\ngravity g\nconstraint x^2 + y^2 = 5\n"
        "about x = 0, y = -2.2\n",
        encoding="utf-8",
    )
    result = runner.invoke(app, ["freq", str(path), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == 1 and "no_motion" not in data and data["equilibrium"]["stability"] == "stable"
    assert [md["omega_rad_s"] for md in data["modes"]] == pytest.approx([(9.81 / 5**0.5) ** 0.5], rel=1e-9)


def test_a_prescribed_coordinate_is_not_said_to_stand_still(runner, tmp_path):
    # by hand: x = sin(t) moves (ẋ = cos t ≠ 0) but nothing is free: 1 coordinate, 1 constraint, s = 0
    path = tmp_path / "driven.txt"
    path.write_text(
        "coordinates: x\nparameters: m = 1, k = 1\nmass m at x\nspring k stretch x\nconstraint x = sin(t)\n"
    )
    result = runner.invoke(app, ["freq", str(path), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["dof"] == 0 and "modes" not in data
    reason = data["no_motion"]["reason"]
    assert "prescribe every coordinate as a function of time" in reason and "fix every coordinate" not in reason
    warning = next(w["message"] for w in data["warnings"] if w["code"] == "W208")
    assert "the motion is prescribed" in warning and "nothing can move" not in warning
