"""Dimensional analysis of a model written with units: mismatches are errors at their statement."""

from __future__ import annotations

import math

import pytest
from conftest import PROBLEMS
from hypothesis import given, settings
from hypothesis import strategies as st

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


def test_a_spring_in_the_wrong_unit_says_what_its_stiffness_is_in():
    text = error("coordinates: x\nparameters: m = 2 kg, k = 800 kg\nmass m at x\nspring k stretch x\n")
    assert "hint: k is in kg, x is a length (m); a spring's stiffness is in N/m on a stretch that is a length" in text
    text = error(SLIDER.replace("c = 4 N*s/m", "c = 4 N") + "damper c rate x'\n")
    assert "a damper's coefficient is in N*s/m on a rate that is a speed" in text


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


# ---- continuous members: their properties, length and what they carry have the units of their kind ----------

# βL of a cantilever (clamped–free): the roots of cos βL·cosh βL = −1 (Blevins, table 8-1)
CANTILEVER_BETA_L = (1.8751040687, 4.6940911330, 7.8547574382)
MEMBER_LINES = {
    "string": "string s length L T=T rho=rho ends fixed fixed",
    "rod": "rod r length L EA=EA rhoA=rhoA ends fixed free",
    "shaft": "shaft q length L GJ=GJ rhoJ=rhoJ ends fixed free",
    "beam": "beam b length L EI=EI rhoA=rhoA kGA=kGA rhoI=rhoI ends clamped free",
}
RIGHT_UNITS = {
    "T": "70 N",
    "rho": "0.005 kg/m",
    "EA": "2e7 N",
    "rhoA": "3.9 kg/m",
    "GJ": "1000 N*m^2/rad",
    "rhoJ": "0.1 kg*m",
    "EI": "2000 N*m^2",
    "kGA": "5e7 N",
    "rhoI": "0.01 kg*m",
    "L": "2 m",
}
# one plausible slip for each: the unit of a neighbouring quantity (a density for a mass per length...)
WRONG_UNITS = {
    "T": "70 N/m",
    "rho": "7800 kg/m^3",
    "EA": "2e7 Pa",
    "rhoA": "3.9 kg",
    "GJ": "1000 N*m",
    "rhoJ": "0.1 kg",
    "EI": "2000 N*m",
    "kGA": "5e7 Pa",
    "rhoI": "0.01 kg*m^2",
    "L": "2 kg",
}
EXPECTED_UNIT = {
    "T": "N",
    "rho": "kg/m",
    "EA": "N",
    "rhoA": "kg/m",
    "GJ": "N*m^2/rad",
    "rhoJ": "kg*m",
    "EI": "N*m^2",
    "kGA": "N",
    "rhoI": "kg*m",
    "L": "m",
}


def member_file(kind: str, units: dict[str, str]) -> str:
    line = MEMBER_LINES[kind]
    names = ["L", *(b.split("=")[0] for b in line.split() if "=" in b)]
    return "parameters: " + ", ".join(f"{n} = {units[n]}" for n in names) + "\n" + line + "\n"


def member_error(text: str, **kw):
    with pytest.raises(ModelError) as info:
        load(text, "p.txt", **kw)
    assert info.value.code == "E208", info.value.format()
    return info.value


MEMBER_CASES = [
    (kind, name)
    for kind, line in MEMBER_LINES.items()
    for name in ["L", *(b.split("=")[0] for b in line.split() if "=" in b)]
]


@pytest.mark.parametrize("kind, name", MEMBER_CASES)
def test_a_members_property_in_the_wrong_unit_is_refused_at_its_value(kind, name):
    text = member_file(kind, {**RIGHT_UNITS, name: WRONG_UNITS[name]})
    load(member_file(kind, RIGHT_UNITS), "p.txt")  # the right units read
    exc = member_error(text)
    line = text.splitlines()[1]
    column = line.index(f"{name}={name}") + len(name) + 2 if name != "L" else line.index("length L") + 8
    assert (exc.span.line, exc.span.col) == (2, column)
    assert f"must be in {EXPECTED_UNIT[name]}, and {name} is" in exc.message
    assert EXPECTED_UNIT[name] in exc.hint and "parameters:" in exc.hint


@pytest.mark.parametrize(
    "carried, words, token",
    [
        ("with mass M at L", "the mass's value must be in kg, and M is a force (N)", "M"),
        ("with mass 2 at a", "the position of the mass must be in m, and a is a mass (kg)", "a"),
        ("with spring ks at L", "the spring's value must be in N/m, and ks is a force (N)", "ks"),
        ("with disc J at L", "the disc's value must be in kg*m^2, and J is a mass (kg)", "J"),
        ("with force F0*cos(w*t) at L", "the force's value must be in N, and F0 is a mass (kg)", "F0"),
        ("with force F*cos(w2*t) at L", "the frequency w2 of the force must be in rad/s", "F*"),
    ],
)
def test_what_a_beam_carries_and_where_have_their_units(carried, words, token):
    text = (
        "parameters: L = 2 m, EI = 2000 N*m^2, rhoA = 3.9 kg/m, M = 5 N, a = 1 kg, ks = 3 N, J = 2 kg, "
        "F0 = 1 kg, w = 3 rad/s, F = 1 N, w2 = 3 m\n"
        f"beam b length L EI=EI rhoA=rhoA ends clamped free {carried}\n"
    )
    exc = member_error(text)
    assert words in exc.message
    line = text.splitlines()[1]
    assert (exc.span.line, exc.span.col) == (2, line.index(carried) + carried.rindex(" " + token) + 2)


@pytest.mark.parametrize(
    "damping, words",
    [
        ("zeta=z", "ζ must be in 1 (dimensionless), and z is a mass (kg)"),
        ("alpha=al", "must be in 1/s, and al is a time"),
        ("beta=be", "must be in s, and be is a rate"),
    ],
)
def test_a_members_damping_has_its_units(damping, words):
    text = (
        "parameters: L = 2 m, EI = 2000 N*m^2, rhoA = 3.9 kg/m, z = 0.02 kg, al = 0.1 s, be = 0.001 rad/s\n"
        f"beam b length L EI=EI rhoA=rhoA {damping} ends clamped free\n"
    )
    exc = member_error(text)
    assert words in exc.message
    assert exc.span.col == text.splitlines()[1].index(damping) + damping.index("=") + 2
    load(text.replace("0.02 kg", "0.02 dimensionless").replace("0.1 s", "0.1 rad/s").replace("0.001 rad/s", "0.001 s"))


def test_a_shafts_spring_is_torsional():
    base = "parameters: L = 1 m, GJ = 1000 N*m^2/rad, rhoJ = 0.1 kg*m, kt = 50 {unit}\n"
    line = "shaft q length L GJ=GJ rhoJ=rhoJ ends fixed free with spring kt at L\n"
    load(base.format(unit="N*m/rad") + line, "p.txt")
    assert (
        "the spring's value must be in N*m/rad, and kt is a stiffness (N/m)"
        in member_error(base.format(unit="N/m") + line).message
    )


def test_a_point_of_a_member_in_a_lumped_statement_is_at_a_length():
    text = (
        "coordinates: z\nparameters: L = 2 m, EI = 2000 N*m^2, rhoA = 3.9 kg/m, m = 1 kg, k = 100 N/m, a = 1 kg\n"
        "beam b length L EI=EI rhoA=rhoA ends pinned pinned\nmass m at z\nspring k stretch z - b(a)\n"
    )
    exc = member_error(text)
    assert "the position on the beam 'b' must be in m, and a is a mass (kg)" in exc.message
    assert (exc.span.line, exc.span.col) == (5, 22)
    # b(a) is a displacement: a lumped spring against it in the wrong unit is refused as any other
    assert (
        "the stretch" in member_error(text.replace("a = 1 kg", "a = 1 m").replace("k = 100 N/m", "k = 100 N")).message
    )


def test_a_wrong_unit_through_set_is_refused_and_says_it_came_from_set():
    exc = member_error(member_file("beam", RIGHT_UNITS), overrides={"L": "2 kg"})
    assert "its length must be in m, and L is a mass (kg)" in exc.message
    assert exc.hint.startswith("L = 2 kg comes from --set")
    exc = member_error(member_file("string", RIGHT_UNITS), overrides={"rho": "7800 kg/m^3"})
    assert "rho = 7800 kg/m^3 comes from --set" in exc.hint


def test_a_member_file_with_some_units_warns_that_the_check_is_partial():
    problem = load(
        "parameters: L = 2 m, EI = 2000, rhoA = 3.9 kg/m\nbeam b length L EI=EI rhoA=rhoA ends clamped free\n"
    )
    (warning,) = [w for w in problem.warnings if w.code == "W205"]
    assert "no unit for EI" in warning.message


def test_a_member_file_without_units_is_not_checked():
    problem = load("parameters: L = 2, EI = 2000, rhoA = 3.9\nbeam b length L EI=EI rhoA=rhoA ends clamped free\n")
    assert not [w for w in problem.warnings if w.code == "W205"]


def _cantilever_omegas(text: str, **kw) -> list[float]:
    from vibcalc import answers

    return [md.omega for md in answers.frequencies(load(text, "p.txt", **kw), modes=3).modes]


# prefixed units of each property and their factor to SI
_SCALED = {
    "EI": [("N*m^2", 1.0), ("kN*m^2", 1e3), ("N*mm^2", 1e-6), ("MPa*cm^4", 1e6 * 1e-8)],
    "rhoA": [("kg/m", 1.0), ("g/mm", 1.0), ("g/cm", 0.1), ("t/m", 1e3)],
    "L": [("m", 1.0), ("mm", 1e-3), ("cm", 1e-2), ("km", 1e3)],
}
_WRONG_FOR = {
    "EI": ["N*m", "N", "Pa", "kg*m^2", "N/m", "N*m^3"],
    "rhoA": ["kg", "kg/m^3", "kg*m", "N/m", "kg/m^2"],
    "L": ["kg", "s", "m^2", "N", "rad/s"],
}


@given(
    name=st.sampled_from(sorted(_WRONG_FOR)),
    unit=st.data(),
    value=st.floats(min_value=0.5, max_value=50.0),
)
@settings(max_examples=25, deadline=None)
def test_random_unit_mistakes_on_a_cantilever_are_refused(name, unit, value):
    wrong = unit.draw(st.sampled_from(_WRONG_FOR[name]))
    values = {"EI": "2000 N*m^2", "rhoA": "3.9 kg/m", "L": "2 m", name: f"{value!r} {wrong}"}
    text = (
        f"parameters: EI = {values['EI']}, rhoA = {values['rhoA']}, L = {values['L']}\n"
        "beam b length L EI=EI rhoA=rhoA ends clamped free\n"
    )
    exc = member_error(text)
    assert f"must be in {EXPECTED_UNIT[name]}" in exc.message


@given(
    ei=st.tuples(st.floats(min_value=100.0, max_value=1e5), st.sampled_from(_SCALED["EI"])),
    rhoa=st.tuples(st.floats(min_value=0.5, max_value=50.0), st.sampled_from(_SCALED["rhoA"])),
    length=st.tuples(st.floats(min_value=0.5, max_value=5.0), st.sampled_from(_SCALED["L"])),
)
@settings(max_examples=15, deadline=None)
def test_right_units_give_the_cantilevers_closed_form(ei, rhoa, length):
    """In any units, ω = (βL)²·√(EI/(ρA·L⁴)) in SI (the closed form), and the same as the file in SI numbers."""
    (ei_si, (ei_unit, ei_f)), (ra_si, (ra_unit, ra_f)), (l_si, (l_unit, l_f)) = ei, rhoa, length
    written = (
        f"parameters: EI = {ei_si / ei_f!r} {ei_unit}, rhoA = {ra_si / ra_f!r} {ra_unit}, L = {l_si / l_f!r} {l_unit}\n"
        "beam b length L EI=EI rhoA=rhoA ends clamped free\n"
    )
    bare = f"parameters: EI = {ei_si!r}, rhoA = {ra_si!r}, L = {l_si!r}\n" + written.splitlines()[1] + "\n"
    exact = [bl**2 * math.sqrt(ei_si / (ra_si * l_si**4)) for bl in CANTILEVER_BETA_L]
    assert _cantilever_omegas(written) == pytest.approx(exact, rel=1e-8)
    assert _cantilever_omegas(bare) == pytest.approx(exact, rel=1e-8)


def test_the_cli_refuses_a_member_unit_mistake_with_nothing_on_stdout(runner, tmp_path):
    from vibcalc.cli import app

    path = tmp_path / "e.txt"
    path.write_text(member_file("beam", {**RIGHT_UNITS, "rhoA": "3.9 kg"}), encoding="utf-8")
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    column = MEMBER_LINES["beam"].index("rhoA=rhoA") + len("rhoA=") + 1
    assert f"e.txt:2:{column}: error: the beam 'b': the mass per length ρA must be in kg/m" in result.stderr
    assert "\n    | " + " " * (column - 1) + "^^^^\n" in result.stderr and "Traceback" not in result.stderr
    path.with_name("ok.txt").write_text(member_file("beam", RIGHT_UNITS), encoding="utf-8")
    result = runner.invoke(app, ["freq", str(path.with_name("ok.txt")), "--set", "L=-1"])
    assert result.exit_code == 1 and result.stdout == ""
    assert "the length of a member must be positive, not -1 (L = -1 from --set)" in result.stderr
