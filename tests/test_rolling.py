"""Velocity (nonholonomic) constraints: the rolling disc, a knife edge, a constraint written on velocities.

Truths independent of vibcalc: the upright disc's linearized lean equation (closed form, derived below),
sympy.physics.mechanics' KanesMethod + linearize of the disc written from its contact point up (as in
sympy's test_linearize_rolling_disc_kane), the Chaplygin sleigh's reduced equations by hand, and a rolling
cylinder on a spring by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from reference import rolling_disc

import vibcalc

DISC = PROBLEMS_DIR / "rolling-disc.txt"


def disc_closed_form(Omega: float, m: float = 1.0, r: float = 1.0, g: float = 1.0) -> np.ndarray:
    """The upright disc's six roots: four zeros (heading, spin angle, spin rate) and s² from
    A ψ̈ + C Ω θ̇ = 0 and (A + m r²) θ̈ − (C + m r²) Ω ψ̇ − m g r θ = 0 (A = m r²/4 about a diameter,
    C = m r²/2 about the axis; Euler's equations about the contact point with v = Ω r):
    (A + m r²) s² = m g r − Ω² C (C + m r²)/A."""
    A, C = m * r**2 / 4, m * r**2 / 2
    s2 = (m * g * r - Omega**2 * C * (C + m * r**2) / A) / (A + m * r**2)
    root = np.sqrt(complex(s2))
    return np.array([0, 0, 0, 0, root, -root], dtype=complex)


def same_roots(a, b, tol=1e-9) -> bool:
    a = sorted(np.asarray(a, dtype=complex), key=lambda z: (round(z.real, 7), round(z.imag, 7)))
    b = sorted(np.asarray(b, dtype=complex), key=lambda z: (round(z.real, 7), round(z.imag, 7)))
    return len(a) == len(b) and all(abs(x - y) <= tol * max(1.0, abs(y)) for x, y in zip(a, b))


@pytest.fixture(scope="module")
def disc():
    return vibcalc.load(DISC)


@pytest.fixture(scope="module")
def kane_disc():
    """The disc in sympy.physics.mechanics, independently of vibcalc (tests/reference/rolling_disc.py),
    linearized about q = 0, u = (0, Ω, 0). Returns A(Ω, m, r, g) as a function."""
    import sympy as sp

    m, r, g, Om = sp.symbols("m r g Omega", positive=True)  # the reference's own symbols: equal by name
    A = rolling_disc.upright_roll_state_matrix(rolling_disc.kane_disc(), Om)
    return sp.lambdify((Om, m, r, g), A, "numpy")


@pytest.mark.parametrize("Omega", [0.0, 0.3, 0.5, 0.6, 1.0, 3.0])
def test_disc_closed_form(disc, Omega):
    got = disc.freq(set={"Omega": Omega}).eigenvalues
    assert same_roots(got, disc_closed_form(Omega))


@pytest.mark.parametrize("Omega", [4.0, 10.0])
def test_disc_closed_form_other_parameters(disc, Omega):
    values = {"m": 2.0, "r": 0.3, "g": 9.81, "Omega": Omega}
    got = disc.freq(set=values).eigenvalues
    assert same_roots(got, disc_closed_form(Omega, 2.0, 0.3, 9.81))


@pytest.mark.parametrize("Omega, m, r, g", [(0.4, 1.0, 1.0, 1.0), (1.0, 1.0, 1.0, 1.0), (6.0, 2.0, 0.3, 9.81)])
def test_disc_against_kanes_method(disc, kane_disc, Omega, m, r, g):
    A = np.array(kane_disc(Omega, m, r, g), dtype=float)
    got = disc.freq(set={"Omega": Omega, "m": m, "r": r, "g": g}).eigenvalues
    assert same_roots(got, np.linalg.eigvals(A), tol=1e-8)


def test_disc_stable_above_one_over_root_three(disc):
    slow = disc.freq(set={"Omega": 0.5}).eigenvalues
    fast = disc.freq(set={"Omega": 0.6}).eigenvalues
    assert max(s.real for s in slow) > 0.1  # the lean falls over
    assert max(abs(s.real) for s in fast) < 1e-9  # the lean oscillates


def test_disc_sweep_finds_the_boundary(disc):
    sweep = disc.sweep("Omega=0:2:0.05").sweep
    boundary = [c.value for c in sweep.crossings if c.kind == "stable"]
    assert boundary == pytest.approx([1 / math.sqrt(3)], rel=1e-12)
    # Omega is the steady spin itself: a Campbell diagram, the lean mode meeting ω = Ω where, by the closed
    # form, Ω²(C(C + m r²)/A − (A + m r²)) = m g r: Ω = √(4/7)
    critical = [c.value for c in sweep.crossings if c.kind == "critical speed" and c.order == 1]
    assert critical == pytest.approx([math.sqrt(4 / 7)], rel=1e-10)


HOOP = """title: hoop rolling upright
coordinates: psi, theta, phi, x, y
parameters: m = 2, r = 0.5, g = 9.81, Omega = 5
frame L rotations z psi, x theta
frame D in L rotations y phi
point G = (x, y, 0) + r*L.z
body m at G frame D inertia (m*r^2/2, m*r^2, m*r^2/2)
gravity g along (0, 0, -1)
rolling D axis y radius r on ground
about theta = 0
steady phi' = Omega
"""


def test_hoop_sweep_boundary_to_every_printed_digit():
    """The divergence boundary of a disc whose spin and heading are rigid (det K = 0 everywhere) is refined
    on the lowest coefficient of the characteristic polynomial, not by bisection on the real parts, whose
    round-off near the triple zero root is ~1e-7 (a new user found 2.21472381751 printed for 2.21472345904).
    Truth: the closed form of disc_closed_form's docstring with A = m r²/2, C = m r² (a hoop):
    Ω² = m g r A / (C (C + m r²)) = g / (4 r)."""
    sweep = vibcalc.parse(HOOP, "hoop.txt").sweep("Omega=0:10:0.1").sweep
    boundary = [c.value for c in sweep.crossings if c.kind == "stable"]
    assert boundary == pytest.approx([math.sqrt(9.81 / (4 * 0.5))], rel=1e-12)


def test_disc_dof_configuration_and_motion(disc):
    out = disc.check().to_dict()
    assert out["dof"] == 5 and out["motion_dof"] == 3
    assert out["velocity_constraints"] == ["rolling D axis y radius r on ground"]


def test_derive_has_the_multipliers_and_the_constraints(disc):
    equations = disc.derive().equations
    assert len(equations) == 5 + 2
    text = " ".join(str(eq) for eq in equations)
    assert "lambda1(t)" in text and "lambda2(t)" in text


def test_working_says_how_the_equations_are_formed(disc):
    steps = disc.derive(steps=True).to_dict()["steps"]
    titles = [step["title"] for step in steps]
    for wanted in (
        "Velocity constraints",
        "Lagrange's equations with the constraint forces",
        "Independent and dependent speeds",
        "Steady motion",
        "Linearized equations in the independent coordinates",
    ):
        assert wanted in titles
    eliminated = next(step for step in steps if step["title"].startswith("Multipliers eliminated"))
    assert "Maggi" in eliminated["explanation"] and "Kane" in eliminated["explanation"]
    assert "Lagrange's equations" not in titles  # the equations without their constraint forces are not shown


def test_modes_of_the_disc_answer_every_coordinate(disc):
    result = disc.modes()
    assert list(result.mode_coordinates) == ["psi", "theta", "phi", "x", "y"]


def test_no_rate_is_refused(disc):
    text = DISC.read_text().replace("steady phi' = Omega", "")
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text).freq()
    assert "steady phi' = Omega" in info.value.hint


def test_leaning_disc_at_rest_is_no_steady_motion():
    text = DISC.read_text().replace("about theta = 0", "about theta = 0.3")
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text).freq()
    assert "no steady motion" in info.value.message


# ---- a knife edge: the Chaplygin sleigh ------------------------------------------------------------------

SLEIGH = """coordinates: x, y, theta
parameters: m = 2, a = 0.4, J = 0.05, v = 1.5
frame F rotations z theta
point P = (x, y, 0)
body m at P + a*F.x frame F inertia (J, J, J)
knife at P along F.x
about theta = 0
steady x' = v
"""


@pytest.mark.parametrize("v", [1.5, -1.5])
def test_chaplygin_sleigh_by_hand(v):
    """The sleigh's blade at P, its centre a ahead: with u the speed along the blade and ω = θ', by hand
    (momentum along the blade and angular momentum about P), u' = a ω², (J + m a²) ω' = −m a u ω. About
    u = v, ω = 0: δω' = −m a v/(J + m a²) δω, and δu' = 0: roots 0, 0, 0, −m a v/(J + m a²) (stable going
    forward, centre ahead of the blade; unstable backward)."""
    m, a, J = 2.0, 0.4, 0.05
    got = vibcalc.parse(SLEIGH.replace("v = 1.5", f"v = {v}")).freq().eigenvalues
    assert same_roots(got, [0, 0, 0, -m * a * v / (J + m * a**2)])


def test_user_velocity_constraint_rolling_cylinder_by_hand():
    """x' = r φ' (a cylinder rolling on a spring, written on velocities): ω² = k/(m + J/r²)."""
    text = (
        "coordinates: x, phi\nparameters: m = 2, J = 0.3, r = 0.5, k = 40\nmass m at x\nrotor J angle phi\n"
        "spring k stretch x\nconstraint x' = r*phi'\nsteady x' = 0\n"
    )
    got = vibcalc.parse(text).freq().frequencies
    assert list(got) == pytest.approx([math.sqrt(40 / (2 + 0.3 / 0.25))], rel=1e-12)


# ---- located errors ------------------------------------------------------------------------------------

HEAD = (
    "coordinates: psi, theta, phi, x, y\nparameters: m = 1, r = 1, g = 1\nframe L rotations z psi, x theta\n"
    "frame D in L rotations y phi\n"
)
BODY = "point G = (x, y, 0) + r*L.z\nbody m at G frame D inertia (m/4, m/2, m/4)\n"


@pytest.mark.parametrize(
    "lines, line, col, words",
    [
        (BODY + "rolling E axis y radius r\n", 7, 9, "'E'"),
        (BODY + "rolling L axis y radius r\n", 7, 9, "no body has the frame 'L'"),
        (BODY + "rolling D axis w radius r\n", 7, 16, "unknown axis 'w'"),
        (BODY + "rolling D axis y radius r on table\n", 7, 30, "not supported yet"),
        (BODY.replace("(x, y, 0) + r*L.z", "(x, y, r)") + "rolling D axis y radius r\n", 7, 1, "height"),
        (BODY + "knife at G along L.z\n", 7, 18, "vertical part"),
        (BODY + "constraint x'^2 = r*phi'\n", 7, 1, "linear in the velocities"),
        (BODY + "constraint x'' = r*phi'\n", 7, 1, "acceleration"),
        (BODY + "constraint x' = r*phi' + 1\n", 7, 1, "without any"),
    ],
)
def test_velocity_constraint_errors(lines, line, col, words):
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(HEAD + lines, name="p.txt")
    error = info.value
    assert (error.span.line, error.span.col) == (line, col)
    assert words in error.message
    assert error.hint


def test_error_in_the_cli_has_caret_and_hint(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "disc.txt"
    path.write_text(HEAD + BODY + "rolling D axis y radius r on table\n")
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert f"{path}:7:30: error" in result.stderr and "^^^^^" in result.stderr and "hint:" in result.stderr


@pytest.mark.parametrize("command", ["check", "freq", "derive", "simulate"])
def test_json_validates_against_the_schema(command):
    import json
    from importlib import resources

    import jsonschema
    from typer.testing import CliRunner

    from vibcalc.cli import app

    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    args = [command, str(PROBLEMS_DIR / "chaplygin-sleigh.txt"), "--json"] + (
        ["--show-steps"] if command == "derive" else ["--until", "1"] if command == "simulate" else []
    )
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    jsonschema.Draft202012Validator(schema).validate(data)
    assert data["dof"] == 3 and data["motion_dof"] == 2
    if command == "simulate":
        assert data["simulation"]["constraint_drift"] < 1e-12


@pytest.mark.parametrize("fmt", ["table", "plain", "markdown", "latex", "html"])
def test_working_in_every_format(fmt):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = str(PROBLEMS_DIR / "chaplygin-sleigh.txt")
    result = CliRunner().invoke(app, ["derive", path, "--show-steps", "--format", fmt])
    assert result.exit_code == 0, result.stderr
    assert "Velocity constraints" in result.stdout and "Multipliers eliminated" in result.stdout
    if fmt == "latex":
        assert "?" not in result.stdout  # every character of the steps has its LaTeX


@pytest.mark.parametrize("command", ["response", "backbone"])
def test_cli_commands_refuse_velocity_constraints(tmp_path, command):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "cylinder.txt"
    path.write_text(
        "coordinates: x, phi\nparameters: m = 2, J = 0.3, r = 0.5, k = 40\nmass m at x\nrotor J angle phi\n"
        "spring k stretch x\nconstraint x' = r*phi'\nsteady x' = 0\n"
    )
    result = CliRunner().invoke(app, [command, str(path)])
    assert result.exit_code == 1, result.stdout
    assert f"{path}:6:1: error" in result.stderr and "velocity constraints" in result.stderr


def test_the_dependent_coordinates_have_their_amplitudes(disc):
    """The contact point's x and y follow the rolling constraint's rates: with heading ψ, y' = r Ω ψ, so
    y = r Ω ψ / s in the lean mode (tests/test_dependent_amplitudes.py checks it against KanesMethod);
    in the modes with s = 0 they are not fixed: JSON writes null there, never 0."""
    import json as json_module
    from importlib import resources

    import jsonschema

    doc = disc.freq().to_dict()
    schema = json_module.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    jsonschema.validate(doc, schema)
    names = doc["coordinates"]
    lean = next(m for m in doc["modes"] if m["kind"] == "oscillatory")
    by_name = dict(zip(names, lean["shape"]))
    assert by_name["x"] == 0.0 and abs(by_name["y"]) == pytest.approx(1 / math.sqrt(1.6), rel=1e-12)
    assert by_name["psi"] == 1.0 and isinstance(by_name["theta"], float) and by_name["theta"] != 0
    for mode in doc["modes"]:
        if mode["kind"] == "rigid-body":
            assert dict(zip(names, mode["shape"]))["x"] is None


@pytest.mark.parametrize("steady", ["", "steady phi' = 0\n"])
def test_an_integrable_velocity_constraint_is_refused_with_its_position_form(tmp_path, steady):
    """Rolling written as x' = R*phi' (a new user's): refused, at its line, as integrable, with the position
    constraint to write; written so, the cylinder rolling on a spring has ω² = k/(m + J/R²) = 2k/(3m) by
    hand (J = mR²/2), the same as the bundled file that writes x = R*phi."""
    from typer.testing import CliRunner

    from vibcalc.cli import app

    original = (PROBLEMS_DIR / "rolling-cylinder-spring.txt").read_text(encoding="utf-8")
    assert "constraint x = R*phi" in original
    path = tmp_path / "cylinder.txt"
    path.write_text(original.replace("constraint x = R*phi", "constraint x' = R*phi'") + steady, encoding="utf-8")
    line = next(i for i, text in enumerate(path.read_text().splitlines(), 1) if text.startswith("constraint"))
    result = CliRunner().invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    assert f"{path}:{line}:1: error" in result.stderr and "integrable" in result.stderr
    assert "x = R*phi + a constant" in result.stderr and "Traceback" not in result.stderr
    hint = result.stderr.split("hint:", 1)[1]
    form = hint.split("it is: ", 1)[1].split(" (", 1)[0]
    assert form == "constraint x = R*phi"
    m, k = 3.0, 300.0  # the file's values
    for text in (original.replace("constraint x = R*phi", form), original):
        omega = vibcalc.parse(text).freq().frequencies
        assert list(omega) == pytest.approx([math.sqrt(2 * k / (3 * m))], rel=1e-12)


@pytest.mark.parametrize("Omega", [0.3, 0.5])
def test_disc_below_the_threshold_has_a_divergence_pair_not_an_overdamped_mode(disc, kane_disc, Omega):
    """Below Ω = 1/√3 the lean's roots are a real pair ±a (sympy's KanesMethod, linearized): the rolling
    constraint does no work and nothing else dissipates, so the decaying root is the growing one's partner,
    in every renderer, never "overdamped" (its symmetric velocity terms are not damping)."""
    from typer.testing import CliRunner

    kane = np.linalg.eigvals(np.array(kane_disc(Omega, 1.0, 1.0, 1.0), dtype=float))
    a = max(kane.real)
    assert a > 0.1
    result = disc.freq(set={"Omega": Omega})
    kinds = {md.kind: md for md in result.modes}
    assert "overdamped" not in kinds
    assert kinds["unstable"].growth_rate_per_s == pytest.approx(a, rel=1e-9)
    assert kinds["divergence-decaying"].eigenvalues[0].real == pytest.approx(-a, rel=1e-9)
    assert kinds["divergence-decaying"].time_constant_s == pytest.approx(1 / a, rel=1e-9)
    from vibcalc.cli import app

    runner = CliRunner()
    for option in ([], ["--json"], ["--format", "table"]):
        out = runner.invoke(app, ["freq", str(DISC), "--set", f"Omega={Omega}", *option]).output
        assert "overdamped" not in out and "divergence" in out
    text = runner.invoke(app, ["freq", str(DISC), "--set", f"Omega={Omega}"]).output
    assert "divergence pair: nothing dissipates here" in text
    kinds_json = [md["kind"] for md in result.to_dict()["modes"]]
    assert "divergence-decaying" in kinds_json and "overdamped" not in kinds_json
