"""A tapered Timoshenko beam (issue 22): EI(x), ρA(x), κGA(x) and ρI(x) as expressions of the position, by
vibcalc's interdependent Timoshenko elements with the properties integrated over each (Gauss).

The truths are independent of vibcalc's code: a dense numpy model of another element formulation (three-node
Lagrange elements, quadratic w and ψ, the shear by reduced quadrature: tests/reference/beams.py), the exact
pinned–pinned Timoshenko spectrum of problems/timoshenko-beam.txt (its header) for the uniform case, and a
tapered Euler–Bernoulli Hermite model (reference.beams) for the slender limit.
"""

from __future__ import annotations

import dataclasses
import json
import math
from importlib import resources

import jsonschema
import pytest
from conftest import PROBLEMS_DIR, expected_answers, load
from reference.beams import frequencies, tapered_hermite_cantilever, timoshenko_beam

from vibcalc.cli import app
from vibcalc.errors import PhysicsError

TAPERED = PROBLEMS_DIR / "tapered-timoshenko-beam.txt"
KGA0 = 5 / 6 * (1 / 0.01) / (2 * 1.3)  # the file's kGA0: L/r = 10, κ = 5/6, ν = 0.3


def taper(x):
    return 1 - x / 2


def analysed(problem, count: int = 6):
    from vibcalc.analysis.continuum import analyse

    return analyse(problem.members[0], problem.values, count, problem.source)


def bounds(result) -> list[float]:
    return list(result.convergence.error_estimates)


def test_the_bundled_tapered_beam_against_a_lagrange_element_model():
    K, M = timoshenko_beam(
        400, 1.0, lambda x: taper(x) ** 3, taper, lambda x: KGA0 * taper(x), lambda x: 0.01 * taper(x) ** 3
    )
    truth = frequencies(K, M, ("clamped", "free"), 6)
    header = expected_answers(TAPERED).omega_numbers
    assert list(truth) == pytest.approx(header, rel=1e-8)  # the header's numbers are the other formulation's
    result = analysed(load(TAPERED))
    assert result.methods == ("finite elements",) * 6 and result.equation is None
    assert result.convergence.element == "Timoshenko (interdependent)" and result.convergence.order == 2
    for md, want, bound in zip(result.modes, truth, bounds(result), strict=True):
        error = abs(md.omega - want)
        assert error <= bound, (md.index, md.omega, want, bound)  # the stated bound holds
        assert bound < 5 * error  # and is not loose by more than the rate's allowance
        assert md.omega > want  # a conforming element: upper bounds
    changes = [abs(row[0]) for row in result.convergence.changes[1:]]
    assert changes[-2] / changes[-1] == pytest.approx(4.0, rel=0.02)  # h²


def test_the_rayleigh_bound_of_a_tapered_timoshenko_beam():
    result = analysed(load(TAPERED), 1)
    K, M = timoshenko_beam(
        200, 1.0, lambda x: taper(x) ** 3, taper, lambda x: KGA0 * taper(x), lambda x: 0.01 * taper(x) ** 3
    )
    exact = frequencies(K, M, ("clamped", "free"), 1)[0]
    bound = result.rayleigh
    assert bound.omega >= exact and bound.omega == pytest.approx(exact, rel=0.1)
    assert "ψ = φ'" in bound.trial
    slender = analysed(load("beam b length 1 EI=(1-x/2)^3 rhoA=1-x/2 ends clamped free"), 1)
    assert bound.omega < slender.rayleigh.omega  # ∫ρI φ'² adds to the denominator: a lower, sharper bound


def test_the_uniform_beam_through_the_tapered_route_gives_the_bundled_answers():
    problem = load(PROBLEMS_DIR / "timoshenko-beam.txt")
    member = dataclasses.replace(problem.members[0], tapered=True)  # constants as functions of x
    from vibcalc.analysis.continuum import analyse

    result = analyse(member, problem.values, 6, problem.source)
    assert result.shear_profile is not None and result.equation is None
    header = expected_answers(PROBLEMS_DIR / "timoshenko-beam.txt").omega_numbers
    for md, want, bound in zip(result.modes, header, bounds(result), strict=True):
        assert abs(md.omega - want) <= bound, (md.index, md.omega, want, bound)


@pytest.mark.parametrize("kga", [1e3, 1e4, 1e5])
def test_the_slender_limit_tends_to_the_tapered_euler_bernoulli_beam(kga):
    euler = tapered_hermite_cantilever(60, lambda x: taper(x) ** 3, taper)[:3]
    text = (
        f"beam b length 1 EI=(1-x/2)^3 rhoA=1-x/2 kGA={kga:g}*(1-x/2) rhoI={1e4 / kga**2:g}*(1-x/2)^3 ends clamped free"
    )
    got = [md.omega for md in analysed(load(text), 3).modes]
    gaps = [(e - g) / e for g, e in zip(got, euler, strict=True)]
    assert all(gap > 0 for gap in gaps)  # shear and rotary inertia lower every mode
    assert max(gaps) < 200 / kga  # a correction of order EI/(κGA L²) (mode 3: about 60/κGA here)


def test_a_shear_property_not_positive_along_the_span_is_refused_at_it():
    text = "beam b length 1 EI=1 rhoA=1 kGA=100*(1-x) rhoI=0.01 ends clamped free\n"
    with pytest.raises(PhysicsError, match=r"kGA of the beam 'b' is 0 at x = 1") as refused:
        analysed(load(text))
    assert refused.value.span.col == text.index("100*(1-x)") + 1


def test_every_layer_carries_a_tapered_timoshenko_beam(runner):
    path = str(TAPERED)
    out = runner.invoke(app, ["freq", "--json", path])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    jsonschema.validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    continuum = data["continuum"]
    assert set(continuum["tapered"]) == {"EI", "rhoA", "kGA", "rhoI"}
    assert continuum["values"]["kGA(L)"] == pytest.approx(KGA0 / 2)
    assert continuum["timoshenko"]["cutoff_rad_s"] == pytest.approx((KGA0 / 0.01) ** 0.5)  # lowest: at x = 0
    steps = runner.invoke(app, ["derive", "--show-steps", path])
    assert steps.exit_code == 0 and "kGA(x) = " in steps.stdout and "rhoI(x)" in steps.stdout
    modes = runner.invoke(app, ["modes", "--json", path])
    assert modes.exit_code == 0, modes.output
    shapes = json.loads(modes.stdout)["continuum"]["shapes"]["modes"]
    assert shapes[0]["phi"][0] == 0 and shapes[0]["psi"][0] == 0 and max(abs(v) for v in shapes[0]["phi"]) == 1
    motion = runner.invoke(app, ["simulate", "--json", path, "--initial", "mode1=0.01", "--until", "1"])
    assert motion.exit_code == 0, motion.output
    simulation = json.loads(motion.stdout)["simulation"]
    tip = simulation["coordinates"].index("w(L)")
    omega = expected_answers(TAPERED).omega_numbers[0]  # the other formulation's ω₁
    for t, row in zip(simulation["times_s"], simulation["positions"], strict=True):
        assert row[tip] == pytest.approx(0.01 * math.cos(omega * t), abs=1e-7)  # the first mode alone
