"""The static stretch of a spring at an equilibrium found in numbers: a number, not a numeric search's
float mixed with the parameters' symbols (``1.15298958103521 - l₀``), against the equilibrium solved here in
mpmath."""

from __future__ import annotations

import json

import mpmath as mp
from typer.testing import CliRunner

from vibcalc.cli import app

BEAD = """coordinates: x, y
parameters: m = 1, R = 1, g = 9.81, k = 20, l0 = 0.5
mass m at (x, y)
spring k between (2, 0) and (x, y) length l0
gravity g
constraint x^2 + y^2 = R^2
"""


def _stretch_truth() -> mp.mpf:
    """The bead at (cos φ, sin φ): V = m g sin φ + k (d − l₀)²/2, d the distance to (2, 0); the stable root of
    dV/dφ near φ = −0.41 (x ≈ 0.918, y ≈ −0.397), its stretch d − l₀."""
    mp.mp.dps = 40
    m, g, k, l0 = mp.mpf(1), mp.mpf("9.81"), mp.mpf(20), mp.mpf("0.5")

    def distance(phi):
        return mp.sqrt((mp.cos(phi) - 2) ** 2 + mp.sin(phi) ** 2)

    def potential(phi):
        return m * g * mp.sin(phi) + k * (distance(phi) - l0) ** 2 / 2

    phi = mp.findroot(lambda p: mp.diff(potential, p), mp.mpf("-0.41"))
    assert mp.diff(potential, phi, 2) > 0  # the stable one
    return distance(phi) - l0


def test_stretch_at_a_numeric_equilibrium_is_a_number(tmp_path):
    path = tmp_path / "bead.txt"
    path.write_text(BEAD, encoding="utf-8")
    truth = _stretch_truth()
    plain = CliRunner().invoke(app, ["freq", "--format", "plain", str(path)])
    assert plain.exit_code == 0, plain.output
    line = next(ln for ln in plain.stdout.splitlines() if ln.startswith("# static-stretch"))
    shown = line.split()[2].removeprefix("delta_st=")
    assert "l" not in shown, line  # no symbol left beside the number
    assert abs(mp.mpf(shown) - truth) < mp.mpf(10) ** (-(len(shown.split(".")[1]) - 1)), (shown, truth)
    data = json.loads(CliRunner().invoke(app, ["freq", "--json", str(path)]).stdout)
    (deflection,) = data["static_deflections"]
    assert abs(deflection["value"] - float(truth)) < 1e-12
    assert "l0" not in deflection["expr"]
