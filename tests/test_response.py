"""Forced response (analysis/response.py) against hand formulas and a simulation run here.

Independent truths: the 1-DOF magnitude and phase X/F = 1/√((k − mω²)² + (cω)²),
φ = atan2(cω, k − mω²); the peak at ωₙ√(1 − 2ζ²); Den Hartog's undamped absorber
X₁ = F₀(kₐ − mₐω²)/[(k + kₐ − mω²)(kₐ − mₐω²) − kₐ²]; base-excitation transmissibility
√((k² + (cω)²)/((k − mω²)² + (cω)²)); a pendulum on a horizontally shaken pivot
θ'' + (g/l)θ = (Yω²/l) cos ωt; and scipy's solve_ivp integrating the equations written
by hand in the test to the steady state.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from vibcalc.analysis import Analysis
from vibcalc.analysis.response import forced_response, response_figure
from vibcalc.errors import PhysicsError, UsageError, VibcalcError
from vibcalc.lang.build import load
from vibcalc.mechanics import Mechanics

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"

DAMPED = """
coordinates: x
parameters: m = 2, k = 800, c = 8, F0 = 10, w = 15
mass m at x
spring k stretch x
damper c rate x'
force F0*cos(w*t) on x
"""


def analysis(text: str, name: str = "<test>", **overrides: str) -> Analysis:
    return Analysis(Mechanics(load(text, name, overrides=overrides or None)))


def library(name: str, **overrides: str) -> Analysis:
    path = PROBLEMS / name
    return analysis(path.read_text(encoding="utf-8"), str(path), **overrides)


def one_dof(w, m, k, c, F0):
    return F0 / np.sqrt((k - m * w**2) ** 2 + (c * w) ** 2), np.degrees(np.arctan2(c * w, k - m * w**2))


def test_damped_one_dof_matches_the_hand_formula_everywhere():
    r = forced_response(analysis(DAMPED))
    w = np.array(r.omega)
    amplitude, phase = one_dof(w, 2, 800, 8, 10)
    assert np.allclose(r.amplitude[0], amplitude, rtol=1e-12)
    assert np.allclose(r.phase[0], phase, atol=1e-9)
    # the default range: a decade below the lowest of ω_n = 20 and w = 15, a decade above the highest
    assert r.omega[0] == pytest.approx(1.5) and r.omega[-1] == pytest.approx(200.0)
    assert np.allclose(np.diff(np.log(w)), np.log(w[1] / w[0]))  # log spacing
    assert r.kind == "force" and r.frequency == "w" and not r.transmissibility


def test_damped_peak_is_refined_not_read_off_the_grid():
    r = forced_response(analysis(DAMPED), points=37)  # a coarse grid: the peak must still be exact
    (peak,) = [p for p in r.peaks if p.kind == "resonance"]
    zeta = 8 / (2 * math.sqrt(800 * 2))
    assert peak.omega == pytest.approx(20 * math.sqrt(1 - 2 * zeta**2), rel=1e-7)
    assert peak.amplitude == pytest.approx(10 / 800 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-10)
    assert peak.omega not in r.omega


def test_steady_state_at_the_files_frequency_and_closed_form():
    r = forced_response(analysis(DAMPED))
    amplitude, phase = one_dof(15.0, 2, 800, 8, 10)
    assert r.forcing.omega == 15.0
    assert r.forcing.amplitude[0] == pytest.approx(float(amplitude), rel=1e-12)
    assert r.forcing.phase[0] == pytest.approx(float(phase), abs=1e-9)
    import sympy as sp

    magnitude, lag = r.closed_form
    omega = sp.Symbol("omega", positive=True)
    point = {sp.Symbol(n): v for n, v in dict(m=2, k=800, c=8, F0=10).items()}
    at = {**{s: point[sp.Symbol(s.name)] for s in magnitude.free_symbols if s != omega}, omega: 15}
    assert float(magnitude.xreplace(at)) == pytest.approx(float(amplitude), rel=1e-12)
    at = {**{s: point[sp.Symbol(s.name)] for s in lag.free_symbols if s != omega}, omega: 15}
    assert math.degrees(float(lag.xreplace(at))) == pytest.approx(float(phase), rel=1e-12)


def test_steady_state_amplitude_equals_a_simulation_run_to_steady_state():
    from scipy.integrate import solve_ivp

    m, k, c, F0, w = 2.0, 800.0, 8.0, 10.0, 15.0
    r = forced_response(analysis(DAMPED))

    def rhs(t, y):
        return [y[1], (F0 * math.cos(w * t) - c * y[1] - k * y[0]) / m]

    # ζω_n = 2/s: after 12 s the transient is e^-24 of its start
    period = 2 * math.pi / w
    end = 12.0 + 3 * period
    sol = solve_ivp(rhs, (0.0, end), [0.0, 0.0], rtol=1e-10, atol=1e-13, dense_output=True)
    t = np.linspace(end - 3 * period, end, 4001)
    x = sol.sol(t)[0]
    assert (x.max() - x.min()) / 2 == pytest.approx(r.forcing.amplitude[0], rel=1e-5)
    # the phase: x = X cos(wt − φ) peaks at wt = φ (mod 2π)
    lag = math.radians(r.forcing.phase[0])
    fit = np.linalg.lstsq(np.stack([np.cos(w * t - lag), np.sin(w * t - lag)], 1), x, rcond=None)[0]
    assert fit[1] == pytest.approx(0.0, abs=1e-6 * r.forcing.amplitude[0])


def test_absorber_main_mass_stands_still_at_the_tuned_frequency():
    a = library("vibration-absorber.txt", c="0")  # Den Hartog's undamped absorber
    r = forced_response(a)
    m, k, ma, ka, F0 = 2.0, 800.0, 0.2, 80.0, 10.0
    w = np.array(r.omega)
    det = (k + ka - m * w**2) * (ka - ma * w**2) - ka**2
    assert np.allclose(r.amplitude[0], np.abs(F0 * (ka - ma * w**2) / det), rtol=1e-9)
    assert np.allclose(r.amplitude[1], np.abs(F0 * ka / det), rtol=1e-9)
    tuned = math.sqrt(ka / ma)
    anti = [p for p in r.peaks if p.kind == "anti-resonance" and p.coordinate == "x"]
    assert len(anti) == 1 and anti[0].omega == pytest.approx(tuned, rel=1e-8)
    steady = r.system.steady_state(tuned)
    assert steady.amplitude[0] < 1e-12 * F0 / k
    assert steady.amplitude[1] == pytest.approx(F0 / ka, rel=1e-12)
    # undamped: the resonances are the natural frequencies, unbounded
    resonances = sorted({p.omega for p in r.peaks if p.kind == "resonance"})
    lam = np.roots([m * ma, -(m * ka + ma * (k + ka)), k * ka])
    assert resonances == pytest.approx(sorted(np.sqrt(lam)), rel=1e-9)
    assert all(p.amplitude == math.inf for p in r.peaks if p.kind == "resonance")


def test_damped_absorber_against_a_hand_built_complex_solve_and_a_simulation():
    from scipy.integrate import solve_ivp

    r = forced_response(library("vibration-absorber.txt"))
    M = np.diag([2.0, 0.2])
    C = np.diag([4.0, 0.0])
    K = np.array([[880.0, -80.0], [-80.0, 80.0]])
    F = np.array([10.0, 0.0])
    for i in (0, 57, 200, 399):
        w = r.omega[i]
        X = np.linalg.solve(K - w**2 * M + 1j * w * C, F)
        assert [r.amplitude[j][i] for j in range(2)] == pytest.approx(list(np.abs(X)), rel=1e-12)
    # the main mass still stands still at √(ka/ma) with damping on the main mass only
    assert r.forcing.omega == 20.0 and r.forcing.amplitude[0] < 1e-12
    # away from the tuning, against a simulation to steady state
    w = 17.0
    steady = r.system.steady_state(w)

    def rhs(t, y):
        q, v = y[:2], y[2:]
        return np.concatenate([v, np.linalg.solve(M, F * math.cos(w * t) - C @ v - K @ q)])

    # the slowest decay: the absorber's motion is damped only through the main mass (rates ≈ 0.1 /s)
    end = 300.0
    period = 2 * math.pi / w
    sol = solve_ivp(rhs, (0.0, end), [0.0] * 4, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(end - 4 * period, end, 8001)
    q = sol.sol(t)[:2]
    for j in range(2):
        assert (q[j].max() - q[j].min()) / 2 == pytest.approx(steady.amplitude[j], rel=2e-3)


def test_base_excitation_transmissibility_against_the_hand_formula():
    r = forced_response(library("base-excited-oscillator.txt"))
    m, k, c, Y = 1.0, 100.0, 2.0, 0.01
    w = np.array(r.omega)
    ratio = (k + 1j * c * w) / (k - m * w**2 + 1j * c * w)
    assert r.kind == "base" and r.support_amplitude == pytest.approx(Y)
    assert np.allclose(r.transmissibility[0], np.abs(ratio), rtol=1e-10)
    assert np.allclose(r.amplitude[0], Y * np.abs(ratio), rtol=1e-10)
    assert np.allclose(r.phase[0], -np.degrees(np.angle(ratio)), atol=1e-8)
    assert r.forcing.transmissibility[0] == pytest.approx(abs((k + 15j * c) / (k - 225 * m + 15j * c)), rel=1e-12)
    # T = 1 at ω = √2 ω_n whatever the damping
    assert float(np.interp(math.sqrt(2) * 10, w, r.transmissibility[0])) == pytest.approx(1.0, rel=1e-3)


def test_shaken_pivot_is_base_excitation_with_inertia():
    text = """
coordinates: theta
parameters: m = 1, l = 0.5, g = 9.81, Y = 0.02, W = 3
point S = (Y*cos(W*t), 0)
point B = S + (l*sin(theta), -l*cos(theta))
mass m at B
gravity g
"""
    r = forced_response(analysis(text))
    w = np.array(r.omega)
    g, l, Y = 9.81, 0.5, 0.02
    theta = (Y * w**2 / l) / (g / l - w**2)
    assert np.allclose(r.amplitude[0], np.abs(theta), rtol=1e-10)
    assert r.forcing.amplitude[0] == pytest.approx(abs((Y * 9 / l) / (g / l - 9)), rel=1e-12)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            "coordinates: x\nparameters: m = 1, k = 4, c = 1\nmass m at x\nspring k stretch x\ndamper c rate x'",
            "nothing forces",
        ),
        (
            "coordinates: x\nparameters: m = 1, k = 4, F0 = 1, w1 = 1, w2 = 3\nmass m at x\nspring k stretch x\n"
            "force F0*cos(w1*t) + F0*sin(w2*t) on x",
            "several frequencies",
        ),
        (
            "coordinates: x\nparameters: m = 1, k = 4, F0 = 1\nmass m at x\nspring k stretch x\nforce F0*cos(3*t) on x",
            "not one parameter",
        ),
        (
            "coordinates: x\nparameters: m = 1, k = 4, F0 = 1, w = 2\nmass m at x\nspring k stretch x\n"
            "force F0*cos(w*t)^2 on x",
            "not one harmonic",
        ),
        (
            "coordinates: x\nparameters: m = 1, k = 4, F0 = 1, w = 2\nmass m at x\nspring k stretch x\n"
            "force F0*t*cos(w*t) on x",
            "other than through sin and cos",
        ),
        (
            "coordinates: x\nparameters: m = 1, k, F0 = 1, w = 2\nmass m at x\nspring k stretch x\n"
            "force F0*cos(w*t) on x",
            "need values for: k",
        ),
        (
            "coordinates: x\nparameters: m = 1, k = -4, c = 1, F0 = 1, w = 2\nmass m at x\nspring k stretch x\n"
            "damper c rate x'\nforce F0*cos(w*t) on x",
            "unstable",
        ),
    ],
)
def test_refusals_say_why(text, words):
    with pytest.raises(VibcalcError) as info:
        forced_response(analysis(text))
    assert words in info.value.message


def test_parametric_excitation_is_refused_not_frozen():
    with pytest.raises(PhysicsError, match="parametric excitation"):
        forced_response(library("kapitza-stable.txt"))


def test_a_frequency_that_changes_the_system_is_refused():
    text = """
coordinates: x
parameters: m = 1, k = 4, F0 = 1, w = 2
mass m at x
spring k + w stretch x
force F0*cos(w*t) on x
"""
    with pytest.raises(PhysicsError, match="also changes M, C or K"):
        forced_response(analysis(text))


@pytest.mark.parametrize(("options", "words"), [({"points": 5}, "--points"), ({"start": 10.0, "stop": 1.0}, "range")])
def test_bad_ranges_are_usage_errors(options, words):
    with pytest.raises(UsageError, match=words):
        forced_response(analysis(DAMPED), **options)


def test_explicit_range_and_points():
    r = forced_response(analysis(DAMPED), start=5.0, stop=50.0, points=11)
    assert len(r.omega) == 11 and r.omega[0] == 5.0 and r.omega[-1] == pytest.approx(50.0)


def test_bode_figure_holds_the_printed_numbers():
    r = forced_response(library("base-excited-oscillator.txt"))
    figure = response_figure(r).to_dict()
    magnitude, phase, transmissibility = figure["panels"]
    assert magnitude["logx"] and magnitude["logy"] and phase["logx"] and not phase["logy"]
    assert magnitude["series"][0]["x"] == list(r.omega)
    assert magnitude["series"][0]["y"] == list(r.amplitude[0])
    assert phase["series"][0]["y"] == list(r.phase[0])
    assert transmissibility["series"][0]["y"] == list(r.transmissibility[0])
    assert [m["x"] for m in magnitude["markers"]] == [p.omega for p in r.peaks if p.kind == "resonance"]


@pytest.mark.parametrize("name", ["forced-oscillator.txt", "vibration-absorber.txt", "base-excited-oscillator.txt"])
def test_response_json_follows_the_schema_and_holds_the_results(name):
    import json
    from importlib import resources

    import jsonschema

    from vibcalc import answers as rp
    from vibcalc.render import RenderOptions
    from vibcalc.render.json import render_json

    path = PROBLEMS / name
    report = rp.forced_response(load(path.read_text(encoding="utf-8"), str(path)), points=50)
    data = json.loads(render_json(report, RenderOptions()))
    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator(schema).validate(data)
    r = report.response
    assert data["response"]["omega_rad_s"] == list(r.omega)
    for j, coordinate in enumerate(r.coordinates):
        assert data["response"]["curves"][coordinate]["amplitude"] == list(r.amplitude[j])


def test_force_vector_at_a_point_drives_a_pendulum():
    text = """
coordinates: theta
parameters: m = 1, l = 1, g = 9.81, c = 0.5, F0 = 0.2, w = 2
point B = (l*sin(theta), -l*cos(theta))
mass m at B
gravity g
damper c rate theta'
force (F0*cos(w*t), 0) at B
"""
    r = forced_response(analysis(text))
    # m l² θ'' + c θ' + m g l θ = F0 l cos(wt): Q = F·∂B/∂θ at θ = 0
    w = np.array(r.omega)
    assert np.allclose(r.amplitude[0], 0.2 / np.sqrt((9.81 - w**2) ** 2 + (0.5 * w) ** 2), rtol=1e-10)


def test_implicit_constraint_response_on_its_tangent():
    text = """
coordinates: x, y
parameters: m = 1, R = 1, g = 9.81, c = 0.3, F0 = 0.1, w = 2
point P = (x, y)
mass m at P
gravity g
constraint x^2 + y^2 = R^2
damper c rate x'
force F0*cos(w*t) on x
"""
    r = forced_response(analysis(text))
    # at the bottom the tangent is x: m x'' + c x' + (m g/R) x = F0 cos(wt), y still to first order
    assert r.forcing.amplitude[0] == pytest.approx(0.1 / math.hypot(9.81 - 4, 0.6), rel=1e-10)
    assert r.forcing.amplitude[1] == 0.0 and r.forcing.phase[1] is None


def test_a_support_that_changes_the_stiffness_is_refused():
    text = """
coordinates: x, y
parameters: m = 1, k = 100, l0 = 1, Y = 0.1, w = 3
point S = (Y*cos(w*t), 2)
point P = (x, y)
mass m at P
spring k between S and P length l0
spring k stretch x
spring k stretch y
"""
    with pytest.raises(VibcalcError, match="changes the linearized coefficients"):
        forced_response(analysis(text))


# ---- the command line ----------------------------------------------------------------------------


def test_cli_response_json_and_stdin(runner):
    import json

    from vibcalc.cli import app

    text = (PROBLEMS / "forced-oscillator.txt").read_text(encoding="utf-8")
    result = runner.invoke(app, ["response", "-", "--json", "--points", "30", "--set", "c=0"], input=text)
    assert result.exit_code == 2  # c is not a parameter of that file: wrong usage
    result = runner.invoke(app, ["response", "-", "--json", "--points", "30"], input=text)
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["command"] == "response" and data["file"] == "<stdin>"
    # undamped: X = F0/|k − mω²| at the file's w = 15 (m = 0.5, k = 200, F0 = 10)
    assert data["response"]["at_forcing"]["amplitude"]["x"] == pytest.approx(10 / (200 - 0.5 * 225), rel=1e-12)
    assert len(data["response"]["omega_rad_s"]) == 30


@pytest.mark.parametrize(
    "arguments",
    [
        ["--points", "5"],
        ["--points", "200000"],
        ["--from", "0"],
        ["--from", "-3"],
        ["--to", "nan"],
        ["--from", "10", "--to", "1"],
    ],
)
def test_cli_response_bad_options_are_usage_errors(runner, arguments):
    from vibcalc.cli import app

    result = runner.invoke(app, ["response", str(PROBLEMS / "forced-oscillator.txt"), *arguments])
    assert result.exit_code == 2
    assert result.stdout == ""


def test_cli_response_refusal_is_an_error_for_people(runner):
    from vibcalc.cli import app

    result = runner.invoke(app, ["response", str(PROBLEMS / "damped-oscillator.txt")])
    assert result.exit_code == 1 and result.stdout == ""
    assert "damped-oscillator.txt" in result.stderr and "nothing forces the system" in result.stderr
    assert "Traceback" not in result.stderr


def test_cli_response_plot_draws_the_printed_numbers(runner, tmp_path):
    import json
    import xml.etree.ElementTree as ET

    from vibcalc.cli import app

    target = tmp_path / "absorber.svg"
    path = str(PROBLEMS / "vibration-absorber.txt")
    result = runner.invoke(app, ["response", path, "--json", "--points", "60", "--plot", str(target)])
    assert result.exit_code == 0, result.stderr
    assert ET.parse(target).getroot().tag.endswith("svg")
    assert f"to {target}" in result.stderr
    data = json.loads(result.stdout)
    # the figure the CLI drew is built from the report it printed
    from vibcalc import answers as rp

    r = rp.forced_response(load((PROBLEMS / "vibration-absorber.txt").read_text(encoding="utf-8"), path), points=60)
    figure = response_figure(r.response).to_dict()
    assert figure["panels"][0]["series"][0]["y"] == data["response"]["curves"]["x"]["amplitude"]
    assert figure["panels"][1]["series"][1]["y"] == data["response"]["curves"]["xa"]["phase_deg"]
    term = runner.invoke(app, ["response", path, "--points", "30", "--plot", "term"])
    assert term.exit_code == 0 and "amplitude" in term.stderr and "┌" not in term.stdout
    bad = runner.invoke(app, ["response", path, "--plot", str(tmp_path / "x.gif")])
    assert bad.exit_code == 2 and bad.stdout == ""


SYMMETRIC = """
coordinates: x1, x2
parameters: m = 1.3, k = 7.1, c = 0.37, F0 = 1.1, w = {w}
mass m at x1
mass m at x2
spring k stretch x1
spring k stretch x2
damper c rate x2' - x1'
force F0*cos(w*t) on x1
force F0*cos(w*t) on x2
"""


@pytest.mark.parametrize("w, lag", [(1.7, 0.0), (3.1, 180.0)])
def test_a_phase_within_its_round_off_of_0_or_180_is_that(w, lag):
    """Both masses forced alike move alike, so the damper between them never works: X₁ = X₂ = F₀/(k − mΩ²),
    real, in phase below √(k/m) = 2.337 and in antiphase above. The solve leaves ~1e-15° of round-off."""
    r = forced_response(analysis(SYMMETRIC.format(w=w)))
    expected = 1.1 / abs(7.1 - 1.3 * w**2)
    assert r.forcing.amplitude == pytest.approx((expected, expected), rel=1e-12)
    assert r.forcing.phase == (lag, lag)  # exactly: 1.208e-15 was printed
    below = np.array(r.omega) < math.sqrt(7.1 / 1.3) * (1 - 1e-6)
    above = np.array(r.omega) > math.sqrt(7.1 / 1.3) * (1 + 1e-6)
    for phase in r.phase:
        assert set(np.array(phase)[below]) == {0.0} and set(np.array(phase)[above]) == {180.0}
