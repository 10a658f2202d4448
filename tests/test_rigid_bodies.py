"""Issue 21: 3-D rigid bodies (frames by body-fixed rotations, T = ½ m v_G·v_G + ½ ω·I_G·ω), the sleeping heavy
top by Routh's procedure at a given spin, and the check errors of the new statements.

The truths are independent of vibcalc: the top's closed-form characteristic equation
I1² s⁴ + (I3² w3² − 2 I1 m g l) s² + (m g l)² = 0 (Goldstein sec. 5.7: with the tilts α, β of the axis about
the upright, Euler's equations give I1 α̈ + I3 w3 β̇ − m g l α = 0, I1 β̈ − I3 w3 α̇ − m g l β = 0), its
threshold w3² > 4 I1 m g l / I3², and the same top written in sympy.physics.mechanics (KanesMethod,
linearized about the sleeping motion).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR

import vibcalc

TOP = dict(m=1.0, g=9.81, l=0.1, I1=0.02, I3=0.008)


def top_closed_form(w3: float, m: float, g: float, l: float, I1: float, I3: float) -> np.ndarray:
    """The roots s of I1² s⁴ + (I3² w3² − 2 I1 m g l) s² + (m g l)² = 0."""
    return np.roots([I1**2, 0.0, I3**2 * w3**2 - 2 * I1 * m * g * l, 0.0, (m * g * l) ** 2])


def state_eigenvalues(result) -> np.ndarray:
    """Eigenvalues of M q̈ + (C + G) q̇ + K q = 0 from vibcalc's matrices."""
    arrays = result.matrices.arrays()
    M, K = arrays["mass"], arrays["stiffness"]
    n = M.shape[0]
    G = arrays.get("gyroscopic")
    C = arrays.get("damping")
    CG = np.zeros((n, n)) + (0 if G is None else G) + (0 if C is None else C)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ CG]])
    return np.linalg.eigvals(A)


def same_roots(a, b, tol=1e-8) -> bool:
    a, b = sorted(a, key=lambda z: (round(z.real, 6), z.imag)), sorted(b, key=lambda z: (round(z.real, 6), z.imag))
    return len(a) == len(b) and all(abs(x - y) <= tol * max(1.0, abs(y)) for x, y in zip(a, b))


def kane_top(w3: float) -> np.ndarray:
    """The sleeping top in sympy.physics.mechanics, written independently: tilts about N.x then A.y, spin
    about the body's z; linearized about α = β = 0, α' = β' = 0, γ' = w3. Returns the eigenvalues of the
    tilts' A matrix (the spin angle's and rate's rows dropped: γ is cyclic)."""
    import sympy as sp
    from sympy.physics.mechanics import KanesMethod, Point, ReferenceFrame, RigidBody, dynamicsymbols, inertia

    a, b, c = dynamicsymbols("a b c")
    u1, u2, u3 = dynamicsymbols("u1 u2 u3")
    N = ReferenceFrame("N")
    A = N.orientnew("A", "Body", (a, b, c), "XYZ")
    O = Point("O")
    O.set_vel(N, 0)
    G = O.locatenew("G", TOP["l"] * A.z)
    G.v2pt_theory(O, N, A)
    Ic = inertia(A, TOP["I1"] - TOP["m"] * TOP["l"] ** 2, TOP["I1"] - TOP["m"] * TOP["l"] ** 2, TOP["I3"])
    top = RigidBody("top", G, A, TOP["m"], (Ic, G))
    kane = KanesMethod(N, q_ind=[a, b, c], u_ind=[u1, u2, u3], kd_eqs=[a.diff() - u1, b.diff() - u2, c.diff() - u3])
    kane.kanes_equations([top], [(G, -TOP["m"] * TOP["g"] * N.z)])
    point = {a: 0, b: 0, c: 0, u1: 0, u2: 0, u3: w3}
    Amat, _ = kane.linearize(op_point=point, A_and_B=True)[:2]
    Amat = np.array(sp.Matrix(Amat).subs(point).doit().evalf(), dtype=float)
    keep = [0, 1, 3, 4]  # a, b, u1, u2
    return np.linalg.eigvals(Amat[np.ix_(keep, keep)])


@pytest.fixture(scope="module")
def top_problem():
    return vibcalc.load(PROBLEMS_DIR / "heavy-top.txt")


@pytest.mark.parametrize("w3", [50.0, 30.0, 80.0])
def test_sleeping_top_characteristic_equation(top_problem, w3):
    result = top_problem.freq(set={"w3": w3})
    assert same_roots(state_eigenvalues(result), top_closed_form(w3, **TOP))


def test_sleeping_top_against_kanes_method(top_problem):
    result = top_problem.freq(set={"w3": 50.0})
    assert same_roots(state_eigenvalues(result), kane_top(50.0), tol=1e-7)


def test_sleeping_top_frequencies_precession_and_nutation(top_problem):
    m, g, l, I1, I3 = (TOP[k] for k in ("m", "g", "l", "I1", "I3"))
    w3 = 50.0
    root = math.sqrt(I3**2 * w3**2 - 4 * I1 * m * g * l)
    expected = sorted([(I3 * w3 - root) / (2 * I1), (I3 * w3 + root) / (2 * I1)])
    got = sorted(f for f in top_problem.freq().frequencies if f > 1e-9)
    assert got == pytest.approx(expected, rel=1e-9)


def test_sleeping_top_stability_threshold(top_problem):
    m, g, l, I1, I3 = (TOP[k] for k in ("m", "g", "l", "I1", "I3"))
    threshold = math.sqrt(4 * I1 * m * g * l / I3**2)
    for w3, stable in ((threshold * 1.01, True), (threshold * 0.99, False)):
        eig = state_eigenvalues(top_problem.freq(set={"w3": w3}))
        assert bool(max(eig.real) < 1e-7) is stable
    unstable = top_problem.freq(set={"w3": threshold * 0.9})
    assert any(mode.kind == "flutter" for mode in unstable.modes)


# ---- the kinematics: ω from the rotation sequence, against hand-written Euler-angle formulas -----------


def test_euler_zxz_angular_velocity_matches_the_textbook():
    """Goldstein (4.87): for z-x-z Euler angles (ψ, θ, φ) the body components of ω are
    ω1 = ψ' sin θ sin φ + θ' cos φ, ω2 = ψ' sin θ cos φ − θ' sin φ, ω3 = ψ' cos θ + φ'."""
    import sympy as sp

    from vibcalc import rotations
    from vibcalc.lang.build import load

    problem = load(
        "coordinates: psi, theta, phi\nparameters: m, J\nframe F rotations z psi, x theta, z phi\n"
        "body m at (0, 0, 0) frame F inertia (J, J, J)\nabout theta = 1\n"
    )
    t = problem.time
    psi, theta, phi = (c.symbol for c in problem.coordinates)
    omega = rotations.angular_velocity(problem.frames[0], t)
    expected = [
        psi.diff(t) * sp.sin(theta) * sp.sin(phi) + theta.diff(t) * sp.cos(phi),
        psi.diff(t) * sp.sin(theta) * sp.cos(phi) - theta.diff(t) * sp.sin(phi),
        psi.diff(t) * sp.cos(theta) + phi.diff(t),
    ]
    assert all(sp.simplify(a - b) == 0 for a, b in zip(omega, expected))


def test_chained_frame_equals_one_sequence():
    """A frame relative to another chains: 'frame B in A rotations z c' after 'frame A rotations x a, y b'
    gives the orientation and ω of 'rotations x a, y b, z c'."""
    import sympy as sp

    from vibcalc import rotations
    from vibcalc.lang.build import load

    head = "coordinates: a, b, c\nparameters: m, J\n"
    body = "body m at (0, 0, 0) frame B inertia (J, J, J)\n"
    chained = load(head + "frame A rotations x a, y b\nframe B in A rotations z c\n" + body)
    single = load(head + "frame B rotations x a, y b, z c\n" + body)
    t = chained.time
    fb, sb = chained.frames[1], single.frames[0]
    assert sp.simplify(rotations.orientation(fb) - rotations.orientation(sb)) == sp.zeros(3, 3)
    assert sp.simplify(rotations.angular_velocity(fb, t) - rotations.angular_velocity(sb, t)) == sp.zeros(3, 1)


def test_point_fixed_in_a_body_and_parallel_axis_shift():
    """The tip-written top: I_G = I_tip − m l² transversally, unchanged axially; a spring at a point fixed in
    the body (F.z's end) pulls it as any point."""
    from vibcalc.lang.build import load

    problem = load((PROBLEMS_DIR / "heavy-top.txt").read_text())
    body = next(e for e in problem.elements if type(e).__name__ == "RigidBody")
    values = problem.values
    inertia = [float(x.xreplace(values)) for row in body.inertia for x in row]
    assert inertia == pytest.approx([0.02 - 0.01, 0, 0, 0, 0.02 - 0.01, 0, 0, 0, 0.008])
    assert [float(x.xreplace(values)) for x in body.offset] == pytest.approx([0, 0, 0.1])


def test_spring_on_a_body_point_gives_the_hand_stiffness():
    """A rod turning about a fixed axis z by a 3-D body, held by a spring k at its end along y: the same as
    the planar k a²: ω² = k a² / (J + m a²) for the centre at distance a along x of the body."""
    text = (
        "coordinates: th\nparameters: m = 2, a = 0.5, J = 0.1, k = 100\n"
        "frame F rotations z th\npoint G = a*F.x\n"
        "body m at G frame F inertia (J, J, J)\n"
        "spring k between (a, 0, 0) and a*F.x along (0, 1, 0)\n"
    )
    result = vibcalc.parse(text).freq()
    expected = math.sqrt(100 * 0.5**2 / (0.1 + 2 * 0.5**2))
    assert float(result.frequencies[0]) == pytest.approx(expected, rel=1e-10)


# ---- check errors ---------------------------------------------------------------------------------------

HEAD = "coordinates: a, b, c\nparameters: m = 1, l = 0.1, g = 9.81\n"
TAIL = "gravity g\n"


def check_error(text: str):
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text, name="p.txt")
    return info.value


@pytest.mark.parametrize(
    "lines, code, line, col, words",
    [
        ("frame F rotations x a, y b, z c\nbody m at l*F.z frame F\n", "E220", 4, 24, "needs its inertia"),
        ("frame F rotations x a, y b, z c\nbody m at l*F.z frame F inertia (1, 1, 3)\n", "E220", 4, 33, "triangle"),
        (
            "frame F rotations x a, y b, z c\nbody m at l*F.z frame F inertia ((1, 0.1, 0), (0.2, 1, 0), (0, 0, 1))\n",
            "E220",
            4,
            48,
            "not symmetric",
        ),
        (
            "frame F rotations x a, y b, z c\nbody m at l*F.z frame F inertia ((1, 2, 0), (2, 1, 0), (0, 0, 1))\n",
            "E220",
            4,
            33,
            "not positive definite",
        ),
        (
            "frame F rotations x a, y b, z c\nbody m at l*F.z frame F inertia (0.005, 0.005, 0.002) about O\n",
            "E220",
            4,
            33,
            "after the parallel-axis shift",
        ),
        ("frame F rotations x a, w b, z c\nbody m at l*F.z frame F inertia (1, 1, 1)\n", "E221", 3, 24, "axis 'w'"),
        ("frame F rotations z a, x b, z c\nbody m at l*F.z frame F inertia (1, 1, 1)\n", "E222", 3, 19, "singular"),
        (
            "frame F rotations x a, y b, z c\nbody m at l*F.z frame F inertia (1, 1, 1) about (1, 0, 0)\n",
            "E223",
            4,
            49,
            "not fixed in the body",
        ),
    ],
)
def test_check_errors(lines, code, line, col, words):
    error = check_error(HEAD + lines + TAIL)
    assert error.code == code
    assert (error.span.line, error.span.col) == (line, col)
    assert words in error.message
    assert error.hint


def test_euler_sequence_regular_away_from_its_singularity():
    text = HEAD + "frame F rotations z a, x b, z c\nbody m at l*F.z frame F inertia (1, 1, 1)\nabout b = 0.5\n" + TAIL
    vibcalc.parse(text)  # no E222 at b = 0.5


def test_singular_sequence_in_the_cli_has_caret_and_hint(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "euler.txt"
    path.write_text(HEAD + "frame F rotations z a, x b, z c\nbody m at l*F.z frame F inertia (1, 1, 1)\n" + TAIL)
    result = CliRunner().invoke(app, ["check", str(path)])
    assert result.exit_code == 1
    assert f"{path}:3:19: error" in result.stderr
    assert "^^^^" in result.stderr and "hint:" in result.stderr and "Tait" in result.stderr


def test_steady_rate_refused_where_no_steady_motion(tmp_path):
    text = (
        (PROBLEMS_DIR / "heavy-top.txt").read_text().replace("about alpha = 0, beta = 0", "about alpha = 0.3, beta = 0")
    )
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text).freq()
    assert "no steady motion" in info.value.message


# ---- the Stodola rotor: gyroscopic whirl --------------------------------------------------------------

ROTOR = dict(Id=0.01, Ip=0.02, kt=100.0)


def whirl(Omega: float, Id: float, Ip: float, kt: float) -> tuple[float, float]:
    """Backward and forward whirl of the tilting disc, derived by hand: from
    Id a'' + Ip Ω b' + kt a = 0, Id b'' − Ip Ω a' + kt b = 0 with a + i b = e^{iωt}:
    Id ω² ∓ Ip Ω ω − kt = 0, so ω = (∓Ip Ω + √((Ip Ω)² + 4 Id kt))/(2 Id)."""
    root = math.sqrt((Ip * Omega) ** 2 + 4 * Id * kt)
    return (root - Ip * Omega) / (2 * Id), (root + Ip * Omega) / (2 * Id)


@pytest.fixture(scope="module")
def rotor_problem():
    return vibcalc.load(PROBLEMS_DIR / "stodola-rotor.txt")


@pytest.mark.parametrize("Omega", [0.0, 50.0, 200.0, 1000.0])
def test_rotor_whirl_closed_form(rotor_problem, Omega):
    result = rotor_problem.freq(set={"Omega": Omega})
    assert sorted(float(f) for f in result.frequencies) == pytest.approx(sorted(whirl(Omega, **ROTOR)), rel=1e-9)


def test_rotor_matrices_by_hand(rotor_problem):
    """M = Id E, K = kt E and the gyroscopic matrix ±Ip Ω off the diagonal (numpy, by hand)."""
    arrays = rotor_problem.freq(set={"Omega": 200.0}).matrices.arrays()
    Id, Ip, kt = ROTOR["Id"], ROTOR["Ip"], ROTOR["kt"]
    assert np.allclose(arrays["mass"], Id * np.eye(2))
    assert np.allclose(arrays["stiffness"], kt * np.eye(2))
    assert np.allclose(np.abs(arrays["gyroscopic"]), Ip * 200.0 * np.array([[0, 1], [1, 0]]))
    assert np.allclose(arrays["gyroscopic"], -arrays["gyroscopic"].T)


def test_rotor_campbell_sweep(rotor_problem):
    """The sweep over Ω follows both whirls (the Campbell diagram), and finds the backward whirl's critical
    speeds ω = nΩ (a thin disc, Ip > Id, has no forward one)."""
    sweep = rotor_problem.sweep("Omega=0:1000:50").sweep
    assert sweep.campbell == "Omega"
    for Omega, omegas in zip(sweep.grid[:, 0], sweep.omega):
        assert sorted(omegas) == pytest.approx(sorted(whirl(float(Omega), **ROTOR)), rel=1e-9)
    Id, Ip, kt = ROTOR["Id"], ROTOR["Ip"], ROTOR["kt"]
    critical = {c.order: c.value for c in sweep.crossings if c.kind == "critical speed"}
    # ω_backward = nΩ: Id n²Ω² + Ip n Ω² = kt
    assert critical[1] == pytest.approx(math.sqrt(kt / (Id + Ip)), rel=1e-8)
    assert critical[2] == pytest.approx(math.sqrt(kt / (4 * Id + 2 * Ip)), rel=1e-8)


def test_units_and_dimensions_of_a_body():
    """With units the top gives the same numbers; an inertia in kg·m is refused at its body (E208)."""
    text = (PROBLEMS_DIR / "heavy-top.txt").read_text()
    line = next(x for x in text.splitlines() if x.startswith("parameters:"))
    with_units = "parameters: m = 1 kg, g = 9.81 m/s^2, l = 10 cm, I1 = 0.02 kg*m^2, I3 = 0.008 kg*m^2, w3 = 50 rad/s"
    got = sorted(float(f) for f in vibcalc.parse(text.replace(line, with_units)).freq().frequencies)
    assert got == pytest.approx([0.0, 2.86207313, 17.13792687], rel=1e-8)
    wrong = with_units.replace("I1 = 0.02 kg*m^2", "I1 = 0.02 kg*m")
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text.replace(line, wrong))
    assert info.value.code == "E208" and "kg*m^2" in info.value.message


# ---- the working, in every format ------------------------------------------------------------------------


@pytest.mark.parametrize("fmt", ["table", "plain", "markdown", "latex", "json"])
def test_working_shows_rotations_omega_inertia_and_T_per_body(fmt):
    import json
    from importlib import resources

    import jsonschema
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = str(PROBLEMS_DIR / "heavy-top.txt")
    result = CliRunner().invoke(app, ["derive", path, "--show-steps", "--format", fmt])
    assert result.exit_code == 0, result.stderr
    out = result.stdout.replace("$F$", "F")  # LaTeX sets the frame's name in math
    assert "?" not in out.replace("?'", "")  # no character the format cannot write
    for title in ("Rotation matrix of frame F", "Angular velocity of the body", "Inertia of the body"):
        assert title in out
    assert "Kinetic energy of the body in frame F" in out
    if fmt == "json":
        doc = json.loads(out)
        schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
        jsonschema.Draft202012Validator(schema).validate(doc)
        texts = " ".join(json.dumps(step) for step in doc["steps"])
        assert "I_G = I_O" in texts  # the parallel-axis shift is shown


ROTOR_IN_CASE = """\
coordinates: alpha, beta, gamma, s
parameters: m = 1, g = 9.81, l = 0.1, I1 = 0.015, I3 = 0.002, J1 = 0.008, J3 = 0.006, w = 100
frame F rotations x alpha, y beta, z gamma
frame D in F rotations z s
point G = l*F.z
body m/2 at G frame F inertia (I1, I1, I3) about O
body m/2 at G frame D inertia (J1, J1, J3) about O
gravity g along (0, 0, -1)
about alpha = 0, beta = 0, gamma = 0
steady s' = w
"""


def test_rotor_spinning_in_a_tilting_case_closed_form():
    """A wheel on a frame turned by three angles has four moving angles in its chain (a bicycle's wheel on its
    leaning, pitching frame), which is not gimbal lock: the chain spans the three axes. The case (I1, I3 about
    the tip) with a rotor (J1, J3) spinning in it at w, sleeping: the tilts obey the top's equations with the
    transverse moment I1 + J1 and the axial momentum J3 w (the case does not spin), so
    ω = (J3 w ∓ √(J3² w² − 4 (I1 + J1) m g l)) / (2 (I1 + J1))."""
    I1, J1, J3, w, mgl = 0.015, 0.008, 0.006, 100.0, 9.81 * 0.1
    root = math.sqrt(J3**2 * w**2 - 4 * (I1 + J1) * mgl)
    expected = sorted([(J3 * w - root) / (2 * (I1 + J1)), (J3 * w + root) / (2 * (I1 + J1))])
    got = sorted(f for f in vibcalc.parse(ROTOR_IN_CASE).freq().frequencies if f > 1e-9)
    assert got == pytest.approx(expected, rel=1e-9)


def test_four_angle_chain_with_its_own_rotations_in_line_is_singular():
    """A frame's own rotations about the same axis at the configuration (z a, x b, z c at b = 0 in a chain
    that starts with another frame's angle) are still gimbal lock, with four angles in the chain."""
    text = (
        "coordinates: p, a, b, c\nparameters: m = 1, l = 1\nframe P rotations y p\n"
        "frame F in P rotations z a, x b, z c\nbody m at l*F.z frame F inertia (1, 1, 1)\n"
    )
    error = check_error(text)
    assert error.code == "E222"
    assert (error.span.line, error.span.col) == (4, 24)
