"""Tapered members (issue 22 point 3): properties as expressions of the position x, by finite elements
with Gauss quadrature, a convergence table and the Rayleigh quotient as an upper bound.

The truths are independent of vibcalc's code: the linearly tapered bar in axial vibration, whose
frequency equation is in Bessel functions (solved here with scipy.special and brentq), and a dense
numpy finite-element model of a tapered cantilever with its own quadrature, written in this file.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import load
from reference.beams import tapered_hermite_cantilever
from scipy.optimize import brentq
from scipy.special import j0, j1, y0, y1

from vibcalc.cli import app
from vibcalc.errors import PhysicsError

ROD = (
    "parameters: EA0 = 3, rhoA0 = 2, L = 1.5\n"
    "rod r length L EA=EA0*(1-x/(2*L)) rhoA=rhoA0*(1-x/(2*L)) ends fixed free\n"
)
BEAM = (
    "parameters: EI0 = 2, rhoA0 = 1, L = 1\n"
    "beam b length L EI=EI0*(1-x/(2*L))^3 rhoA=rhoA0*(1-x/(2*L)) ends clamped free\n"
)


def analysed(text: str, count: int = 3):
    from vibcalc.analysis.continuum import analyse

    problem = load(text)
    return analyse(problem.members[0], problem.values, count, problem.source)


def bessel_rod(count: int, EA0=3.0, rhoA0=2.0, L=1.5) -> list[float]:
    """A bar whose area falls linearly to half, A ∝ ξ = 2L − x (the distance from the apex): (ξ u')' + k²ξ u = 0,
    u = a J₀(kξ) + b Y₀(kξ); fixed at x = 0 (ξ = 2L), free at x = L (ξ = L, u' = 0):
    J₀(2kL) Y₁(kL) − Y₀(2kL) J₁(kL) = 0, ω = k √(EA0/ρA0)."""

    def f(k):
        return j0(2 * k * L) * y1(k * L) - y0(2 * k * L) * j1(k * L)

    grid = np.linspace(1e-3, 4 * count, 200_000)
    values = f(grid)
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return [k * math.sqrt(EA0 / rhoA0) for k in roots[:count]]


def test_tapered_rod_against_its_bessel_frequency_equation():
    result = analysed(ROD)
    truth = bessel_rod(3)
    got = [md.omega for md in result.modes]
    assert got == pytest.approx(truth, rel=2e-7)
    assert result.methods == ("finite elements",) * 3 and result.equation is None
    # the convergence table shows the linear elements' h² rate, and its estimate is honest
    table = result.convergence
    changes = [abs(row[0]) for row in table.changes[1:]]
    assert changes[-2] / changes[-1] == pytest.approx(4.0, rel=0.05)
    assert abs(got[0] - truth[0]) < 3 * table.error_estimates[0] + 1e-12 * truth[0]


def test_rayleigh_quotient_is_an_upper_bound_of_the_exact_omega_1():
    result = analysed(ROD)
    exact = bessel_rod(1)[0]
    bound = result.rayleigh
    assert bound.omega >= exact and bound.omega == pytest.approx(exact, rel=0.02)
    assert "uniform fixed–free rod" in bound.trial


def test_tapered_cantilever_against_a_dense_numpy_model():
    result = analysed(BEAM)
    dense = tapered_hermite_cantilever(60, lambda x: 2 * (1 - x / 2) ** 3, lambda x: 1 - x / 2)
    # 60 dense elements are within 2e-7 of the limit for mode 3 (and round-off near 1e-8 for mode 1)
    assert [md.omega for md in result.modes] == pytest.approx(dense[:3], rel=5e-7)
    assert result.rayleigh.omega >= result.modes[0].omega


def test_a_property_not_positive_along_the_span_is_refused_at_it():
    text = "parameters: EI0 = 1, L = 1\nbeam b length L EI=EI0*(1-2*x/L) rhoA=1 ends clamped free\n"
    with pytest.raises(PhysicsError) as caught:
        analysed(text)
    assert "EI of the beam 'b' is 0 at x = 0.5" in caught.value.message
    assert (caught.value.span.line, caught.value.span.col) == (2, 20)
    with pytest.raises(PhysicsError, match="rhoA of the beam 'b' is 0 at x = 1"):
        analysed("beam b length 1 EI=1 rhoA=1-x ends clamped free")  # a taper to zero at the tip


def test_every_layer_carries_a_tapered_member(runner, tmp_path):
    from importlib import resources

    import jsonschema

    schema = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))
    path = tmp_path / "tapered.txt"
    path.write_text(BEAM, encoding="utf-8")
    for command in ("freq", "modes"):
        result = runner.invoke(app, [command, "--json", "--modes", "2", str(path)])
        assert result.exit_code == 0, result.output
        data = json.loads(result.stdout)
        jsonschema.validate(data, schema)
        assert data["continuum"]["tapered"] == {"EI": "EI0*(1 - x/(2*L))**3", "rhoA": "rhoA0*(1 - x/(2*L))"}
        assert data["continuum"]["rayleigh"]["omega_upper_bound_rad_s"] >= data["modes"][0]["omega_rad_s"]
    text = runner.invoke(app, ["freq", str(path), "--modes", "2"]).stdout
    assert "tapered member" in text and "Rayleigh quotient" in text
    steps = runner.invoke(app, ["derive", "--show-steps", str(path)]).stdout
    assert "tapered: EI(x) = EI0*(1 - x/(2*L))**3" in steps and "Gauss" in steps
    checked = runner.invoke(app, ["freq", str(path), "--expect", f"{analysed(BEAM, 1).modes[0].omega:.6g}"])
    assert checked.exit_code == 0, checked.output


def test_x_is_the_files_own_name_when_it_declares_one():
    # a parameter named x stays that parameter: the member is then uniform
    result = analysed("parameters: x = 2\nbeam b length 1 EI=x rhoA=1 ends pinned pinned", 1)
    assert result.equation is not None and result.modes[0].omega == pytest.approx(math.pi**2 * math.sqrt(2))


def test_the_bundled_tapered_rod_against_its_bessel_frequency_equation():
    from conftest import PROBLEMS_DIR

    text = (PROBLEMS_DIR / "tapered-rod.txt").read_text(encoding="utf-8")
    got = [md.omega for md in analysed(text).modes]
    truth = bessel_rod(3, EA0=1.0, rhoA0=1.0, L=1.0)
    assert got == pytest.approx(truth, rel=1e-6)
    assert truth == pytest.approx([1.79401090, 4.80206076, 7.90896171], abs=1e-8)  # the header's roots
