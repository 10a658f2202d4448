"""``vibcalc sweep`` of a continuous member (issue 22): each grid point's frequencies from the route ``freq``
takes there.

The truths are independent of vibcalc's code: the cantilever's tip-mass frequency equation
1 + cos x cosh x + μx(cos x sinh x − sin x cosh x) = 0 (Blevins table 8-8) and the determinant of a free–free
beam's end conditions on two springs (EI w'''(0) = −k w(0), EI w'''(L) = k w(L), w'' = 0; Rao sec. 8.5), and
beside lumped elements a cantilever's tip spring-mass equation (Gürgöze 1996, reference.beams), all solved
here by a scan and brentq; and ``freq --set`` at a grid point (the same route, called apart).
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from reference.beams import cantilever_spring_mass, free_free_on_springs
from scipy.optimize import brentq

from vibcalc.cli import app
from vibcalc.errors import VibcalcError

ABSORBER = PROBLEMS_DIR / "cantilever-spring-mass.txt"


def sweep(text: str, spec: str):
    from vibcalc.analysis.sweep import parse_axis
    from vibcalc.answers import parameter_sweep

    return parameter_sweep(load(text), [parse_axis(spec)]).sweep


def scan(f, top: float, count: int) -> list[float]:
    grid = np.linspace(1e-3, top, 100_001)
    values = [f(x) for x in grid]
    return [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0][
        :count
    ]


def tip_mass_roots(mu: float, count: int) -> list[float]:
    def f(x):
        c, ch, s, sh = math.cos(x), math.cosh(x), math.sin(x), math.sinh(x)
        return (1 + c * ch + mu * x * (c * sh - s * ch)) / ch

    return scan(f, 20.0, count)


def springs_roots(k: float, count: int) -> list[float]:
    return scan(free_free_on_springs(k), 12.0, count)


def test_a_tip_mass_swept_against_the_frequency_equation():
    result = sweep((PROBLEMS_DIR / "cantilever-tip-mass.txt").read_text(encoding="utf-8"), "M=0.25:2:8n")
    masses = result.grid[:, 0]
    assert list(masses) == pytest.approx([0.25 * (i + 1) for i in range(8)])
    for row, M in zip(result.omega, masses, strict=True):
        truth = [x * x for x in tip_mass_roots(M, 4)]  # EI = ρA = L = 1: μ = M, ω = x²
        assert list(row[:4]) == pytest.approx(truth, rel=1e-9)
    assert result.undamped and result.crossings == () and all(result.stable)


def test_end_springs_swept_against_their_determinant():
    result = sweep((PROBLEMS_DIR / "beam-on-springs.txt").read_text(encoding="utf-8"), "k=10:1000:3n")
    for row, k in zip(result.omega, result.grid[:, 0], strict=True):
        truth = [b * b for b in springs_roots(k, 4)]
        assert list(row[:4]) == pytest.approx(truth, rel=1e-8)


def test_a_point_of_a_finite_element_sweep_is_freqs_number():
    from vibcalc import answers

    text = "parameters: k = 50\nbeam b length 1 EI=1 rhoA=1 ends pinned pinned with spring k at 0.3\n"
    result = sweep(text, "k=50:450:3n")
    for row, k in zip(result.omega, result.grid[:, 0], strict=True):
        alone = answers.frequencies(load(text, overrides={"k": f"{k:g}"}))
        assert list(row) == pytest.approx([md.omega for md in alone.modes], rel=1e-12)
    assert result.omega[0, 0] > math.pi**2 and result.omega[0, 0] < result.omega[-1, 0]  # the spring stiffens it
    assert "finite elements" in result.notes[0]


def test_the_cli_sweeps_a_member_in_json(runner):
    path = str(PROBLEMS_DIR / "cantilever-tip-mass.txt")
    out = runner.invoke(app, ["sweep", "--json", path, "M=1:2:2n"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)["sweep"]
    assert data["points"]["omega_rad_s"][0][0] == pytest.approx(1.55729786, rel=1e-8)
    refused = runner.invoke(app, ["sweep", path, "M=1:2:2n", "--campbell", "M"])
    assert refused.exit_code == 2 and "no rotation rate" in refused.output  # a usage error


def spring_mass_roots(m: float, k: float, count: int) -> list[float]:
    return [x * x for x in scan(cantilever_spring_mass(m, k), 12.0, count)]


def test_a_spring_beside_a_member_swept_against_the_frequency_equation():
    """The coupled finite elements at each k against the roots of Gürgöze's equation (the problem's header)."""
    result = sweep(ABSORBER.read_text(encoding="utf-8"), "k=2:200:5n")
    assert list(result.grid[:, 0]) == pytest.approx([2, 51.5, 101, 150.5, 200])
    for row, errors, k in zip(result.omega, result.errors, result.grid[:, 0], strict=True):
        truth = spring_mass_roots(1.0, k, 4)
        assert list(row[:4]) == pytest.approx(truth, rel=2e-8)
        assert all(abs(w - t) <= e for w, t, e in zip(row[:4], truth, errors[:4], strict=True))  # bounds hold
    assert result.undamped and result.crossings == () and all(result.stable)
    assert "lumped elements beside the member (z)" in result.notes[0]


def test_the_lumped_mass_swept_against_the_frequency_equation():
    result = sweep(ABSORBER.read_text(encoding="utf-8"), "m=0.25:4:4n")
    for row, m in zip(result.omega, result.grid[:, 0], strict=True):
        assert list(row[:4]) == pytest.approx(spring_mass_roots(m, 10.0, 4), rel=2e-8)


def test_a_coupled_sweep_point_is_freqs_number(runner):
    from vibcalc import answers

    text = ABSORBER.read_text(encoding="utf-8")
    result = sweep(text, "k=5:45:3n")
    for row, k in zip(result.omega, result.grid[:, 0], strict=True):
        alone = answers.frequencies(load(text, overrides={"k": f"{k:g}"}))
        assert list(row) == pytest.approx([md.omega for md in alone.modes], rel=1e-12)
    # the table's digits are those freq's modes table shows at the point
    swept = runner.invoke(app, ["sweep", str(ABSORBER), "k=25:35:2n"])
    freq = runner.invoke(app, ["freq", str(ABSORBER), "--set", "k=25"])
    assert swept.exit_code == 0 and freq.exit_code == 0, swept.output + freq.output
    row = next(line for line in swept.stdout.splitlines() if line.startswith("25 ")).split()
    shown = [line.split()[2] for line in freq.stdout.splitlines() if line.split()[1:2] == ["oscillatory"]]
    assert row[1::2][:6] == shown and len(shown) == 6


def test_a_coupled_sweep_in_json_carries_the_bounds(runner):
    out = runner.invoke(app, ["sweep", "--json", str(ABSORBER), "k=10:20:2n"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    points = data["sweep"]["points"]
    assert points["omega_rad_s"][0][:4] == pytest.approx(spring_mass_roots(1.0, 10.0, 4), rel=2e-8)
    errors = points["omega_error_rad_s"][0]
    assert all(0 < e < 1e-3 for e in errors)  # each ω's convergence bound, as freq's table gives it
    alone = runner.invoke(app, ["sweep", "--json", str(PROBLEMS_DIR / "cantilever-tip-mass.txt"), "M=1:2:2n"])
    assert "omega_error_rad_s" not in json.loads(alone.stdout)["sweep"]["points"]  # roots of an equation


def test_a_coupled_sweep_refuses_where_freq_does_and_says_where():
    with pytest.raises(VibcalcError, match=r"mass matrix is singular.*at the grid point m = 0\)") as refused:
        sweep(ABSORBER.read_text(encoding="utf-8"), "m=0:1:2n")
    assert refused.value.span is not None and refused.value.span.line == 14  # the coordinate's line


def test_a_coupled_sweep_has_no_campbell_diagram():
    from vibcalc.analysis.sweep import parse_axis
    from vibcalc.answers import parameter_sweep

    with pytest.raises(VibcalcError, match="no rotation rate"):
        parameter_sweep(load(ABSORBER.read_text(encoding="utf-8")), [parse_axis("k=1:2:2n")], campbell="k")
