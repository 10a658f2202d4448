"""Steady motions under velocity constraints beside an implicit position constraint, linearized in numbers
(analysis/numeric_steady.py): the benchmark bicycle from its bodies, and a rolling disc whose height is a
coordinate tied to its lean by the contact.

Truths independent of vibcalc: the paper's Table 2 and its weave and capsize speeds (Meijaard,
Papadopoulos, Ruina & Schwab 2007), tests/reference/bicycle.py (the same bodies linearized with sympy's
derivatives and numpy, no vibcalc), and the upright disc's closed form (A + m r²) s² = m g r − Ω² C(C + m r²)/A.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from typer.testing import CliRunner

import vibcalc
from vibcalc.cli import app

BICYCLE = PROBLEMS_DIR / "whipple-bicycle.txt"
TABLE_2 = [
    -0.77534188219585 + 4.46486771378823j,
    -0.77534188219585 - 4.46486771378823j,
    -0.32286642900409,
    -14.07838969279820,
]
WEAVE_SPEED, CAPSIZE_SPEED = 4.29238253634111, 6.02426201538837

# the disc's height z a coordinate, placed through z + z³ so that the contact cannot be solved for it: it
# stays an implicit constraint, and Newton finds z + z³ = r from the 'about' guess
DISC = """title: disc whose height the contact ties implicitly
coordinates: psi, theta, phi, x, y, z
parameters: m = 1, r = 1, g = 1, Omega = 1
frame L rotations z psi, x theta
frame D in L rotations y phi
point G = (x, y, z + z^3)
body m at G frame D inertia (m*r^2/4, m*r^2/2, m*r^2/4)
gravity g along (0, 0, -1)
constraint G.z = r*sqrt(1 - dot(D.y, (0, 0, 1))^2)
rolling D axis y radius r on ground
about theta = 0, z = 0.5
steady phi' = Omega
"""


def _moving(values) -> list[complex]:
    return sorted((complex(s) for s in values if abs(s) > 1e-9), key=lambda s: (s.real, s.imag))


@pytest.mark.parametrize("Omega", [1.0, 0.3])
def test_disc_with_an_implicit_contact_gives_the_closed_form(Omega):
    A, C = 1 / 4, 1 / 2  # m = r = g = 1
    root = np.sqrt(complex((1 - Omega**2 * C * (C + 1) / A) / (A + 1)))
    result = vibcalc.parse(DISC).freq(set={"Omega": Omega})
    got = np.asarray(result.eigenvalues, dtype=complex)
    assert len(got) == 6  # three motion degrees of freedom: psi, theta, phi
    expected = sorted([root, -root], key=lambda s: (s.real, s.imag))
    assert all(abs(a - b) <= 1e-10 * abs(b) for a, b in zip(_moving(got), expected, strict=True))


def test_the_reference_is_solved_by_newton_and_the_steps_say_the_method():
    derivation = vibcalc.parse(DISC).derive(steps=True).to_dict()
    text = json.dumps(derivation, ensure_ascii=False)
    assert "Position constraints solved by Newton" in text and "second-order jets" in text
    from vibcalc.analysis import Analysis
    from vibcalc.lang.build import load
    from vibcalc.mechanics import Mechanics

    motion = Analysis(Mechanics(load(DISC))).constrained
    z = motion.numeric.reference[motion.numeric.names.index("z")]
    assert abs(z + z**3 - 1) < 1e-13  # the contact: z + z³ = r at the upright disc
    assert motion.numeric.residual < 1e-10


def test_a_motion_that_is_not_steady_is_refused_at_the_steady_line():
    text = DISC.replace("about theta = 0, z = 0.5", "about theta = 0.2, z = 0.5")
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text, name="disc.txt").freq()
    assert "no steady motion" in info.value.message and "not balanced" in info.value.message
    assert info.value.span.line == text.splitlines().index("steady phi' = Omega") + 1


def test_an_element_the_numeric_path_does_not_take_is_refused_at_its_line():
    text = DISC.replace("gravity g", "damper 1 rate theta'\ngravity g")
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(text).freq()
    assert "not 'damper 1 rate theta'' yet" in info.value.message
    assert info.value.span.line == text.splitlines().index("damper 1 rate theta'") + 1


def test_simulate_keeps_the_implicit_contact():
    """simulate of the same disc (Maggi's equations in numbers, tests/test_bicycle_simulate.py): z is solved by
    Newton at every evaluation, so z + z³ = r cos θ holds to rounding all along."""
    motion = vibcalc.parse(DISC).simulate(until=2.0, timeout=3600).time_response
    names = list(motion.coordinates)
    z, theta = (np.asarray(motion.positions)[:, names.index(name)] for name in ("z", "theta"))
    assert float(np.max(np.abs(theta))) > 1e-3  # it leans: the contact moves
    assert float(np.max(np.abs(z + z**3 - np.cos(theta)))) <= 1e-12
    assert motion.constraint_drift <= 1e-10


@pytest.mark.slow
def test_bicycle_gives_table_2_through_the_api_and_the_independent_build():
    from reference.bicycle import benchmark_bicycle_eigenvalues

    problem = vibcalc.load(BICYCLE)
    got = np.asarray(problem.freq(set={"v": 5}, timeout=900).eigenvalues, dtype=complex)
    assert len(got) == 6 and sum(abs(s) < 1e-9 for s in got) == 2
    moving = _moving(got)
    for expected in TABLE_2:
        assert min(abs(s - expected) for s in moving) < 1e-10 * abs(expected)
    # another speed, against the build of the same bodies without vibcalc (sympy's derivatives, numpy)
    at_3 = _moving(np.asarray(problem.freq(set={"v": 3}, timeout=900).eigenvalues, dtype=complex))
    truth = _moving(benchmark_bicycle_eigenvalues(3.0))
    assert len(at_3) == len(truth) == 4
    assert all(abs(a - b) < 1e-10 * abs(b) for a, b in zip(at_3, truth, strict=True))


@pytest.mark.slow
def test_bicycle_every_format_shows_table_2():
    runner = CliRunner()
    slack = ["--timeout", "900"]  # the budget is wall time: a loaded machine must not fail the answer
    done = runner.invoke(app, ["freq", str(BICYCLE), "--json", *slack])
    assert done.exit_code == 0, done.output
    data = json.loads(done.stdout)
    eigenvalues = [complex(s["re"], s["im"]) if isinstance(s, dict) else complex(s)
                   for mode in data["modes"] for s in mode.get("eigenvalues_per_s") or []]  # fmt: skip
    for expected in TABLE_2:
        assert min(abs(s - expected) for s in eigenvalues) < 1e-10 * abs(expected)
    for fmt in ("plain", "tsv", "markdown", "latex", "html"):
        done = runner.invoke(app, ["freq", str(BICYCLE), "--format", fmt, *slack])
        assert done.exit_code == 0, done.output
        for x in (14.07838969279820, 0.32286642900409, 4.46486771378823):  # as each format rounds them
            assert any(f"{x:.{digits}g}" in done.stdout for digits in (10, 6, 4)), (fmt, x)
    from vibcalc.answers import frequencies
    from vibcalc.lang.build import load
    from vibcalc.render import RenderOptions, render

    table = render(
        frequencies(load(BICYCLE.read_text(encoding="utf-8")), timeout=900), "table", RenderOptions(width=400)
    )
    for x in (14.07838969279820, 0.32286642900409, 4.46486771378823):
        assert any(f"{x:.{digits}g}" in table for digits in (10, 6, 4)), ("table", x)


@pytest.mark.slow
def test_bicycle_sweep_finds_the_weave_and_capsize_speeds():
    data = vibcalc.load(BICYCLE).sweep("v=0:10:100n", timeout=900).to_dict()
    crossings = data["crossings"] if "crossings" in data else data["sweep"]["crossings"]
    weave = [c["value"] for c in crossings if c["kind"] == "stable"]
    capsize = [c["value"] for c in crossings if c["kind"] == "unstable"]
    assert weave and abs(weave[0] - WEAVE_SPEED) < 1e-8
    assert capsize and abs(capsize[0] - CAPSIZE_SPEED) < 1e-8
    # v is a speed in m/s (the wheels turn at v/rR): no Campbell lines ω = n·v
    assert not [c for c in crossings if c["kind"] == "critical speed"]
