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
