"""Dimensional analysis of a model written with units: mismatches are errors at their statement."""

from __future__ import annotations

import pytest
from conftest import PROBLEMS

from vibcalc.errors import ModelError
from vibcalc.lang.build import load

PENDULUM = (
    "coordinates: theta\n"
    "parameters: m = 2 kg, l = 30 cm, g = 9.81 m/s^2, k = 1.2 kN/m, kt = 3 N*m/rad\n"
    "point P = (l*sin(theta), -l*cos(theta))\n"
    "mass m at P\n"
    "gravity g\n"
)
SLIDER = "coordinates: x\nparameters: m = 2 kg, k = 1.2 kN/m, c = 4 N*s/m, l = 30 mm, F = 2 N\nmass m at x\n"


def error(text: str) -> str:
    with pytest.raises(ModelError) as info:
        load(text, "p.txt")
    assert info.value.code == "E208"
    return info.value.format()


def test_a_linear_spring_on_an_angle_is_an_error_at_its_line():
    text = error(PENDULUM + "spring k stretch theta\n")
    assert text.startswith("p.txt:6:1: error: spring k stretch theta: the stretch is an angle, k is in N/m [E208]")
    assert "torsion" in text  # the hint says what was meant


def test_a_torsion_spring_on_an_angle_is_right():
    problem = load(PENDULUM + "torsion kt angle theta\n", "p.txt")
    assert not any(w.code == "W205" for w in problem.warnings)


@pytest.mark.parametrize(
    "statement, words",
    [
        ("torsion k angle theta", "the torsional stiffness k is a stiffness (N/m), not N*m/rad"),
        ("potential k*theta", "the potential energy is a stiffness (N/m), not an energy (J)"),
        ("potential m*g*theta", "the potential energy is a force (N), not an energy (J)"),
        ("kinetic m*l*theta'^2/2", "the kinetic energy is a force (N), not an energy (J)"),
        ("potential m*g*l*cos(l)", "the argument of cos must be dimensionless, and l is a length (m)"),
        ("potential m*g*(l + theta)", "l is a length (m) and theta is an angle: they cannot be added"),
        ("moment m on theta", "the moment m is a mass (kg), not a moment (N*m)"),
    ],
)
def test_terms_of_the_energies_must_be_energies(statement, words):
    assert words in error(PENDULUM + statement + "\n")


@pytest.mark.parametrize(
    "statement, words",
    [
        ("spring k stretch x - l", None),
        ("spring k stretch x - 0.3", None),  # a bare number is SI, of whatever the sum needs
        ("damper c rate x'", None),
        ("force F on x", None),
        ("potential k*x^2/2 + F*x", None),
        ("potential k*x", "the potential energy is a force (N), not an energy (J)"),
        ("damper k rate x'", "the rate is a speed (m/s), k is in N/m"),
        ("force k on x", "the force is a stiffness (N/m), and x is a length"),
        ("spring c stretch x", "the stretch is a length (m), c is in N*s/m"),
        ("cable m between (0, 0) and (x, 0)", "the tension m is a mass (kg), not a force"),
        ("constraint x = m", "x is a length (m) and m is a mass (kg)"),
    ],
)
def test_a_line_of_masses_springs_and_dampers(statement, words):
    text = SLIDER + statement + "\n"
    if words is None:
        problem = load(text, "p.txt")
        assert not any(w.code == "W205" for w in problem.warnings), [w.message for w in problem.warnings]
    else:
        assert words in error(text)


def test_mixed_mm_and_m_are_converted_not_mismatched():
    problem = load(SLIDER + "spring k stretch x - l\n", "p.txt")
    assert next(p.value for p in problem.parameters if p.name == "l") * 1000 == 30


def test_derived_values_carry_the_dimensions_of_their_names():
    text = "coordinates: phi\nparameters: m = 2 kg, R = 10 cm, I = m*R^2/2, w = I*R\nrotor w angle phi\n"
    assert "the moment of inertia w is in kg*m^3, not kg*m^2" in error(text)


def test_a_derived_value_that_adds_unlike_things_is_an_error():
    assert "cannot be added" in error("coordinates: x\nparameters: m = 2 kg, l = 3 m, a = m + l\nmass m at x\n")


def test_names_without_units_make_the_check_partial_and_say_which():
    problem = load("coordinates: x\nparameters: m = 2 kg, k, c = 3\nmass m at x\nspring k stretch x\n", "p.txt")
    partial = [w for w in problem.warnings if w.code == "W205"]
    assert len(partial) == 1 and "no unit for k" in partial[0].message and "c" not in partial[0].message.split(":")[-1]


def test_dimensionless_marks_a_ratio():
    problem = load(
        "coordinates: x\nparameters: m = 2 kg, k = 8 N/m, zeta = 0.1 dimensionless, c = 2*zeta*sqrt(k*m)\n"
        "mass m at x\nspring k stretch x\ndamper c rate x'\n",
        "p.txt",
    )
    assert not any(w.code == "W205" for w in problem.warnings)


def test_about_with_a_unit_says_what_a_coordinate_is():
    text = "coordinates: x\nparameters: m = 2 kg, k = 3 N/m\nmass m at 0\nspring k stretch x\nabout x = 10 deg\n"
    assert "the stretch is an angle" in error(text)


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.stem for p in PROBLEMS])
def test_bundled_problems_without_units_get_no_dimension_warning(path):
    problem = load(path.read_text(encoding="utf-8"), path.name)
    assert not any(w.code in ("W205", "E208") for w in problem.warnings)


def test_a_mismatch_names_a_velocity_as_the_file_writes_it():
    """The E208 message prints x', as the line does, never sympy's Derivative(x, t)."""
    text = error(SLIDER + "kinetic m*x'^2/2 + x'\n")
    assert "m*x'^2/2 is an energy (J) and x' is a speed (m/s)" in text
    assert "Derivative" not in text and "**" not in text
