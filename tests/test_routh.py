"""Capability 11: a steady motion about a cyclic coordinate, by Routh's procedure.

The expected numbers are textbook closed forms derived by hand, not by
vibcalc: the conical pendulum (Ω² = g/(l cos θ₀), ω² = (g/l)(1 + 3cos²θ₀)/cos θ₀)
and a bead circling in a paraboloid bowl z = r²/(2a) (Ω² = g/a at every radius;
V_R'' = m g/a + 3p²/(m r⁴) = 4 m g/a and M_R = m(1 + r²/a²), so
ω² = 4g/(a(1 + r₀²/a²))); the simulation of the full equations checks both.
"""

from __future__ import annotations

import json
import math

import pytest
from conftest import PROBLEMS_DIR

SPHERICAL = (
    "coordinates: theta, phi\nparameters: m = 1, l = {l}, g = 9.81\n"
    "point P = (l*sin(theta)*cos(phi), l*sin(theta)*sin(phi), -l*cos(theta))\nmass m at P\ngravity g\n"
    "about theta = {theta}\nsteady phi\n"
)
BOWL = (
    "coordinates: r, phi\nparameters: m = 2, a = {a}, g = 9.81\n"
    "mass m at (r*cos(phi), r*sin(phi), r^2/(2*a))\ngravity g\nabout r = {r}\nsteady phi\n"
)


def run(command, text, tmp_path, *extra):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "problem.txt"
    path.write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, [command, str(path), "--json", *extra])
    doc = json.loads(result.stdout) if result.exit_code == 0 else None
    return result.exit_code, doc, result.stderr


def oscillating(doc):
    return [md["omega_rad_s"] for md in doc["modes"] if md["kind"] == "oscillatory"]


@pytest.mark.parametrize(("l", "theta"), [(1.0, 0.6), (0.5, 0.2), (2.0, 1.3)])
def test_conical_pendulum(l, theta, tmp_path):
    code, doc, err = run("freq", SPHERICAL.format(l=l, theta=theta), tmp_path)
    assert code == 0, err
    g = 9.81
    assert oscillating(doc) == pytest.approx([math.sqrt(g / l * (1 + 3 * math.cos(theta) ** 2) / math.cos(theta))])
    assert doc["steady"]["rate"]["value"] == pytest.approx(math.sqrt(g / (l * math.cos(theta))), rel=1e-12)
    p2 = (1 * l**2 * math.sin(theta) ** 2) ** 2 * g / (l * math.cos(theta))  # (m l² sin²θ Ω)²
    assert doc["steady"]["momentum_squared"]["value"] == pytest.approx(p2, rel=1e-12)
    assert [md["kind"] for md in doc["modes"]] == ["oscillatory", "rigid-body"]
    assert doc["modes"][1]["shape"] == [0.0, 1.0]


@pytest.mark.parametrize(("a", "r"), [(1.0, 0.5), (0.3, 0.9)])
def test_bead_in_a_paraboloid(a, r, tmp_path):
    code, doc, err = run("freq", BOWL.format(a=a, r=r), tmp_path)
    assert code == 0, err
    g = 9.81
    assert oscillating(doc) == pytest.approx([math.sqrt(4 * g / (a * (1 + r**2 / a**2)))], rel=1e-12)
    assert doc["steady"]["rate"]["value"] == pytest.approx(math.sqrt(g / a), rel=1e-12)


def test_working_shows_momentum_and_routhian(tmp_path):
    code, doc, err = run("derive", SPHERICAL.format(l=1, theta=0.6), tmp_path, "--show-steps")
    assert code == 0, err
    titles = [st["title"] for st in doc["steps"]]
    assert titles.index("Conserved momentum") < titles.index("Routhian") < titles.index("Steady motion")
    assert "Static equations" not in titles  # the statics of the steady motion replace those of rest
    assert any("Routh" in note for note in doc["notes"])


def test_verify_simulates_the_steady_motion():
    from conftest import load

    from vibcalc.answers import verification

    report = verification(load(PROBLEMS_DIR / "spherical-pendulum-steady.txt"))
    assert report.passed
    assert [c.passed for c in report.checks] == [True, True]
    assert report.checks[0].simulated == pytest.approx(6.01462392, rel=1e-4)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (SPHERICAL.format(l=1, theta=2.0), "no steady motion at theta = 2"),
        (SPHERICAL.format(l=1, theta=0.6).replace("gravity g\n", "gravity g\ntorsion 3 angle phi\n"), "not cyclic"),
        (SPHERICAL.format(l=1, theta=0.6).replace("about theta = 0.6\n", ""), "needs the values of the other"),
        (SPHERICAL.format(l=1, theta=0.6).replace("steady phi", "steady phi, theta"), "more than one cyclic"),
    ],
    ids=["above-the-pivot", "not-cyclic", "no-about", "two-cyclic"],
)
def test_refusals(text, words, tmp_path):
    code, doc, err = run("freq", text, tmp_path)
    assert code == 1
    assert words in err
    assert "Traceback" not in err


# ---- gyroscopic (velocity-linear) kinetic terms (issue 24, point 6) ----------------------------------

TOP = (
    "coordinates: theta, phi\nparameters: I1 = 1, I3 = 2, m = 1, g = 9.81, l = 0.5, w3 = {w3}\n"
    "kinetic I1/2*(theta'^2 + sin(theta)^2*phi'^2)\nkinetic I3*w3*cos(theta)*phi'\n"
    "potential m*g*l*cos(theta)\nabout theta = {theta}\nsteady phi\n"
)


def _top_by_hand(w3: float, theta0: float):
    """The heavy symmetric top with its spin eliminated (p_ψ = I3 ω3 = a held): L = I1/2 (θ'² + sin²θ φ'²)
    + a φ' cos θ − m g l cos θ. Steady precession: I1 cos θ0 Ω² − a Ω + m g l = 0 (two rates, the slow one
    first). With p_φ = I1 sin²θ0 Ω + a cos θ0 held, the Routhian's effective potential is
    V_R(θ) = m g l cos θ + (p_φ − a cos θ)²/(2 I1 sin²θ), and the nutation ω² = V_R''(θ0)/I1 (central
    differences of the hand-written V_R)."""
    I1, I3, mgl = 1.0, 2.0, 9.81 * 0.5
    a = I3 * w3
    disc = a * a - 4 * I1 * math.cos(theta0) * mgl
    slow = (a - math.sqrt(disc)) / (2 * I1 * math.cos(theta0))
    fast = (a + math.sqrt(disc)) / (2 * I1 * math.cos(theta0))
    p = I1 * math.sin(theta0) ** 2 * slow + a * math.cos(theta0)

    def V_R(th):
        return mgl * math.cos(th) + (p - a * math.cos(th)) ** 2 / (2 * I1 * math.sin(th) ** 2)

    h = 1e-4
    second = (V_R(theta0 + h) - 2 * V_R(theta0) + V_R(theta0 - h)) / h**2
    return slow, fast, math.sqrt(second / I1), p, a


def _simulated_nutation(w3: float, theta0: float) -> float:
    """The same top integrated from Lagrange's equations written here (solve_ivp): θ'' = sin θ cos θ φ'²
    − (a/I1) φ' sin θ + (m g l/I1) sin θ with φ' = (p_φ − a cos θ)/(I1 sin²θ), from θ0 + 1e-4 at rest in
    θ; the period of θ from its upward crossings of the mean."""
    import numpy as np
    from scipy.integrate import solve_ivp

    I1, mgl = 1.0, 9.81 * 0.5
    _, _, omega, p, a = _top_by_hand(w3, theta0)

    def rhs(t, y):
        th, dth = y
        dphi = (p - a * math.cos(th)) / (I1 * math.sin(th) ** 2)
        return [dth, math.sin(th) * math.cos(th) * dphi**2 - a / I1 * dphi * math.sin(th) + mgl / I1 * math.sin(th)]

    periods = 20
    t_end = periods * 2 * math.pi / omega
    sol = solve_ivp(rhs, (0, t_end), [theta0 + 1e-4, 0.0], rtol=1e-11, atol=1e-13, dense_output=True)
    t = np.linspace(0, t_end, 200001)
    th = sol.sol(t)[0] - np.mean(sol.sol(t)[0])
    up = [t[i] - th[i] * (t[i + 1] - t[i]) / (th[i + 1] - th[i]) for i in range(len(t) - 1) if th[i] < 0 <= th[i + 1]]
    return 2 * math.pi / ((up[-1] - up[0]) / (len(up) - 1))


@pytest.mark.parametrize(("w3", "theta0"), [(10.0, 0.5), (6.0, 0.3)])
def test_the_heavy_top_with_its_spin_eliminated_precesses_and_nutates(w3, theta0, tmp_path):
    """'kinetic I3*w3*cos(theta)*phi'' is linear in the velocities (gyroscopic): Routh's procedure takes it
    into p_φ and V_R. The slow precession is analysed, its rate and nutation as by hand and by simulation."""
    slow, fast, omega, _, _ = _top_by_hand(w3, theta0)
    assert _simulated_nutation(w3, theta0) == pytest.approx(omega, rel=1e-4)  # the two truths agree
    code, doc, err = run("freq", TOP.format(w3=w3, theta=theta0), tmp_path)
    assert code == 0, err
    assert oscillating(doc) == pytest.approx([omega], rel=1e-6)
    assert doc["steady"]["rate"]["value"] == pytest.approx(slow, rel=1e-9)
    assert any(f"{fast:.6g}" in note for note in doc["notes"]), doc["notes"]  # the other steady motion, named


def test_a_refusal_names_its_true_reason(tmp_path):
    """Prescribed motion is named only where a position depends on t; a kinetic term linear in the
    velocities is no longer refused at all."""
    turning = SPHERICAL.format(l=1, theta=0.6).replace(
        "point P = (l*sin(theta)*cos(phi), l*sin(theta)*sin(phi), -l*cos(theta))",
        "point P = (l*sin(theta)*cos(phi) + 0.1*cos(2*t), l*sin(theta)*sin(phi), -l*cos(theta))",
    )
    code, _, err = run("freq", turning, tmp_path)
    assert code == 1 and "depending on t" in err
    code, _, err = run("freq", TOP.format(w3=10, theta=0.5), tmp_path)
    assert code == 0 and "prescribed motion" not in err


@pytest.mark.parametrize("name", ["heavy-top", "spherical-pendulum-steady"])
def test_routhian_is_the_textbook_one(name):
    """R = L − p φ̇ derived by hand (Goldstein 5.7 for the top: ω₃ = γ̇ + α̇ sin β for the x, y, z tilts, so
    R = ½I₁(α̇² cos²β + β̇²) + p α̇ sin β − p²/(2I₃) − m g l cos α cos β; the conical pendulum:
    R = ½ m l² θ̇² − p²/(2 m l² sin²θ) + m g l cos θ), equal at random points and as short (each monomial's
    coefficient simplified: no sin² + cos² left)."""
    import random

    import sympy as sp
    from conftest import load

    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    routhian = Analysis(Mechanics(load(PROBLEMS_DIR / f"{name}.txt"))).steady.routhian
    s = {x.name: x for x in routhian.free_symbols}
    if name == "heavy-top":
        I1, I3, m, g, l, p = (s[n] for n in ("I1", "I3", "m", "g", "l", "p_gamma"))
        alpha, beta, da, db = s["alpha"], s["beta"], s["_v_alpha"], s["_v_beta"]
        textbook = (
            I1 * (da**2 * sp.cos(beta) ** 2 + db**2) / 2
            + p * da * sp.sin(beta)
            - p**2 / (2 * I3)
            - m * g * l * sp.cos(alpha) * sp.cos(beta)
        )
    else:
        m, g, l, p, theta, dt = (s[n] for n in ("m", "g", "l", "p_phi", "theta", "_v_theta"))
        textbook = m * l**2 * dt**2 / 2 - p**2 / (2 * m * l**2 * sp.sin(theta) ** 2) + m * g * l * sp.cos(theta)
    assert textbook.free_symbols == routhian.free_symbols
    rng = random.Random(7)
    for _ in range(5):
        point = {x: rng.uniform(0.2, 1.4) for x in routhian.free_symbols}
        assert float(routhian.xreplace(point)) == pytest.approx(float(textbook.xreplace(point)), rel=1e-12)
    assert sp.count_ops(routhian) <= sp.count_ops(sp.expand(textbook))
