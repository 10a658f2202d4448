"""A continuous member beside lumped elements, coupled at its points b(a) (issue 22, point 1).

The truths are independent of vibcalc's code: the frequency equations of the coupled systems (the
spring-mass acting on the beam's tip as the frequency-dependent mass m k/(k − m ω²), Gürgöze 1996),
solved here by scanning and brentq; Blevins' tip-mass table for the limit k → ∞; and a dense numpy
finite-element model of the beam with the lumped coordinate, assembled in this file.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from reference.beams import cantilever_spring_mass
from scipy.linalg import eigh
from scipy.optimize import brentq

import vibcalc
from vibcalc.cli import app
from vibcalc.errors import VibcalcError

ABSORBER = PROBLEMS_DIR / "cantilever-spring-mass.txt"
BLEVINS_TIP_MASS = [1.55729786, 16.2500852, 50.8958428]  # Blevins table 8-8, M = ρAL, EI = ρA = L = 1

BEAM_WITH = """coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = {m}, k = {k}
beam b length L EI=EI rhoA=rhoA ends {ends}
mass m at z
spring k stretch z - b({at})
"""


def omegas(text: str, count: int = 6) -> list[float]:
    from vibcalc import answers

    return [md.omega for md in answers.frequencies(load(text), modes=count).modes]


def scan_roots(f, top: float, count: int) -> list[float]:
    grid = np.linspace(1e-6, top, 200_001)
    values = [f(x) for x in grid]
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return roots[:count]


def absorber_roots(m: float, k: float, count: int) -> list[float]:
    """ω of a cantilever (EI = ρA = L = 1) with a spring-mass at its tip (reference.beams.cantilever_spring_mass)."""
    return [x * x for x in scan_roots(cantilever_spring_mass(m, k), 12.0, count)]


def dense_beam_with_spring_mass(n: int, m: float, k: float, at_node: int) -> np.ndarray:
    """ω of a clamped–free beam of n Hermite elements (EI = ρA = L = 1) with a mass m joined by a spring k
    to the deflection of node ``at_node``, dense."""
    h = 1.0 / n
    ke = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h**3  # fmt: skip
    me = h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                             [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])  # fmt: skip
    size = 2 * (n + 1) + 1
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        K[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += ke
        M[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += me
    w, z = 2 * at_node, size - 1
    K[np.ix_([w, z], [w, z])] += k * np.array([[1, -1], [-1, 1]])
    M[z, z] += m
    keep = list(range(2, size))  # clamped at x = 0
    return np.sqrt(eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True))


def test_bundled_absorber_gives_the_roots_of_its_frequency_equation():
    exact = absorber_roots(1.0, 10.0, 4)
    assert exact == pytest.approx([1.41938338, 7.44697849, 22.9991144, 62.0267776], rel=5e-9)  # the header, to 9 digits
    got = [md.omega_rad_s for md in vibcalc.load(ABSORBER).freq(modes=4).modes]
    assert got == pytest.approx(exact, rel=2e-8)


def test_a_stiff_spring_tends_to_blevins_tip_mass():
    # k → ∞: the spring-mass becomes Blevins' tip mass M = ρAL. The frequency equation at k = 1e12 is the
    # table to its digits; vibcalc at k = 1e4, 1e5, 1e6 follows the frequency equation and closes on
    # the table as 1/k (the mass's excess m²ω²/k). Stiffer springs cost round-off (ε·k/λ₁ in λ₁).
    assert absorber_roots(1.0, 1e12, 3) == pytest.approx(BLEVINS_TIP_MASS, rel=2e-8)
    gaps = []
    for k in (1e4, 1e5, 1e6):
        got = omegas(BEAM_WITH.format(m=1, k=k, ends="clamped free", at="L"), 4)
        assert got[:3] == pytest.approx(absorber_roots(1.0, k, 3), rel=1e-7), k
        gaps.append([abs(g - b) / b for g, b in zip(got[:3], BLEVINS_TIP_MASS, strict=True)])
    for coarse, fine in zip(gaps, gaps[1:]):
        assert all(f < c / 5 for c, f in zip(coarse, fine, strict=True))
    assert max(gaps[-1]) < 5e-5


def test_agrees_with_a_dense_numpy_model_at_a_span_point():
    # the spring at x = 0.5 (the middle node): the dense model on each mesh of the convergence table is
    # the same discretisation, so they agree to round-off (a Hermite beam's λ carries about ε·N⁴ of it:
    # 1e-10 at 16 elements, 6e-8 at 128)
    table = vibcalc.parse(BEAM_WITH.format(m=0.3, k=40, ends="clamped free", at="L/2")).freq(modes=5).to_dict()
    convergence = table["continuum"]["convergence"]
    for n, row in zip(convergence["elements"], convergence["omega_rad_s"], strict=True):
        dense = dense_beam_with_spring_mass(n, 0.3, 40.0, n // 2)[:5]
        assert row == pytest.approx(list(dense), rel=1e-9 if n <= 16 else 1e-7), n


def test_free_free_beam_with_a_mass_on_a_spring_has_two_rigid_body_modes():
    text = BEAM_WITH.format(m=0.5, k=20, ends="free free", at="0.3")
    result = vibcalc.parse(text).freq(modes=5)
    assert [md.kind for md in result.modes[:2]] == ["rigid-body", "rigid-body"]
    assert result.to_dict()["continuum"]["rigid_body_modes"] == 2
    # the beam and the mass translating and rotating together: no strain, no stretch of the spring


def test_shaft_with_a_disc_geared_to_a_rotor():
    """A torsion shaft fixed at x = 0 with a disc Jd at L, whose gear (r1) meshes with a rotor's (r2)
    through a tooth stiffness km: the rotor acts on the shaft's end as the inertia I' k'/(k' − I' ω²),
    I' = I2 (r1/r2)², k' = km r1², so (k' − I'ω²) cos x = (Jd (k' − I'ω²) + I' k') x sin x, x = ωL/c."""
    text = """coordinates: theta
parameters: GJ = 1, rhoJ = 1, L = 1, Jd = 0.5, I2 = 2, r1 = 0.05, r2 = 0.1, km = 4000
shaft q length L GJ=GJ rhoJ=rhoJ ends fixed free with disc Jd at L
rotor I2 angle theta
spring km stretch r1*q(L) + r2*theta
"""
    inertia, stiffness = 2 * 0.25, 4000 * 0.0025

    def f(x):
        soft = stiffness - inertia * x * x
        return soft * math.cos(x) - (0.5 * soft + inertia * stiffness) * x * math.sin(x)

    exact = scan_roots(f, 12.0, 4)
    result = vibcalc.parse(text).freq(modes=4)
    got = [md.omega_rad_s for md in result.modes]
    errors = result.to_dict()["continuum"]["convergence"]["error_estimate_rad_s"]
    # linear elements, 4096 of them: ω within a few times the table's Richardson estimate (at the finest
    # mesh round-off is part of the change: mode 1's error is 1e-9 relative)
    for g, e, err in zip(got, exact, errors, strict=True):
        assert abs(g - e) <= max(4 * err, 2e-9 * e), (g, e, err)


def test_every_layer_carries_the_coupling(runner):
    path = str(ABSORBER)
    out = runner.invoke(app, ["freq", "--json", path])
    assert out.exit_code == 0
    data = json.loads(out.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    coupled = data["continuum"]["coupled"]
    assert coupled["coordinates"] == ["z"] and coupled["points"] == [{"name": "b(L)", "position": 1.0}]
    assert coupled["stiffness_matrix"] == [[10.0, -10.0], [-10.0, 10.0]] and coupled["mass_matrix"] == [[1.0]]
    assert data["continuum"]["mode_methods"] == ["finite elements"] * 6
    text = runner.invoke(app, ["freq", path]).stdout
    assert "coupled to lumped elements (z) at b(L)" in text and "convergence" in text
    steps = runner.invoke(app, ["derive", "--show-steps", path]).stdout
    assert "Lumped elements beside the member" in steps and "K (z, b(L)) = [[10, -10], [-10, 10]]" in steps
    assert "Schur complement" in steps
    checked = runner.invoke(app, ["freq", path, "--expect", "1.41938", "--expect", "7.4469785"])
    assert checked.exit_code == 0 and "passed" in checked.stdout
    wrong = runner.invoke(app, ["freq", path, "--expect", "1.5573"])
    assert wrong.exit_code == 1
    assert runner.invoke(app, ["check", path]).exit_code == 0
    assert vibcalc.load(ABSORBER).freq().to_dict()["continuum"]["coupled"] == coupled  # the API
    shapes = runner.invoke(app, ["modes", path])  # the coupled shapes: tests/test_coupled_modes.py
    assert shapes.exit_code == 0 and "# member-shapes-lumped coordinate" in shapes.stdout


@pytest.mark.parametrize(
    ("lines", "where", "words"),
    [
        ("mass m at b(L)\nspring k stretch z - b(L)", "4:1", "only a spring or a damper may join the member"),
        ("mass m at z\nspring k stretch z - b(2*L)", "5:24", "b(2) is off the beam"),
        ("mass m at z\nspring k stretch sin(z - b(L))", "5:1", "must be linear"),
        ("mass m at z\nspring k stretch z - b(L)\ndamper k rate b(L/2)' - b(L)'", "6:1", "damper between two points"),
        ("mass m at z\nspring k stretch z - b(L, 1)", "5:22", "one position"),
        ("mass m at z\nconstraint z = b(L)", "5:1", "a constraint on the point b(L)"),
        ("mass m at z\nspring k stretch z - b(L)\nspring k stretch b(L/2) - b(L)", "6:1", "between two points"),
    ],
)
def test_what_is_not_supported_is_refused_at_its_place(lines, where, words):
    text = (
        "coordinates: z\nparameters: EI = 1, rhoA = 1, L = 1, m = 1, k = 10\n"
        "beam b length L EI=EI rhoA=rhoA ends clamped free\n" + lines + "\n"
    )
    with pytest.raises(VibcalcError) as caught:
        vibcalc.parse(text).freq()
    assert words in caught.value.message
    span = caught.value.span
    assert f"{span.line}:{span.col}" == where


def test_a_spring_written_before_the_member_is_told_to_move(runner, tmp_path):
    path = tmp_path / "order.txt"
    path.write_text(
        "coordinates: z\nparameters: m = 1, k = 10\nmass m at z\nspring k stretch z - b(1)\n"
        "beam b length 1 EI=1 rhoA=1 ends clamped free\n",
        encoding="utf-8",
    )
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and ":4:22:" in result.stderr and "declared on line 5" in result.stderr
