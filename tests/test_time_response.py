"""``vibcalc simulate``'s core: the time response against truths written here.

Each truth is independent of vibcalc's equations: scipy's solve_ivp run in
the test on the equations of motion written by hand (a simple pendulum at a
large amplitude, a forced damped oscillator), the damped oscillator's
closed-form free response, and the conservation of energy."""

import math

import numpy as np
import pytest
from conftest import load
from scipy.integrate import solve_ivp

from vibcalc.answers import simulation as time_response
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.time_response import nice_step, output_times, time_response_figure
from vibcalc.working import NoteKind

PENDULUM = """coordinates: theta
parameters: m = 0.7, l = 1.2, g = 9.81
point P = (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""

DAMPED = """coordinates: x
parameters: m = 2, k = 50, c = 1.5
mass m at x
spring k stretch x
damper c rate x'
"""

FORCED = """coordinates: x
parameters: m = 2, k = 50, c = 1.5, F0 = 3, w = 4
mass m at x
spring k stretch x
damper c rate x'
force F0*cos(w*t) on x
"""

DOUBLE = """coordinates: theta1, theta2
parameters: m = 1, l = 1, g = 9.81
point P1 = (l*sin(theta1), -l*cos(theta1))
point P2 = P1 + (l*sin(theta2), -l*cos(theta2))
mass m at P1
mass m at P2
gravity g
"""


def _column(result, name):
    i = result.coordinates.index(name)
    return np.array([row[i] for row in result.positions])


def test_large_swing_of_a_pendulum_matches_its_hand_written_equation():
    result = time_response(load(PENDULUM), until=5.0, every=0.05, initial=("theta=1.2",)).time_response
    g, l = 9.81, 1.2
    truth = solve_ivp(
        lambda t, y: [y[1], -g / l * math.sin(y[0])],
        (0, 5.0),
        [1.2, 0.0],
        t_eval=result.times,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert len(result.times) == 101 and result.times[-1] == 5.0
    assert np.allclose(_column(result, "theta"), truth.y[0], atol=1e-8)
    assert np.allclose([row[0] for row in result.velocities], truth.y[1], atol=1e-7)
    # its energy is conserved: T + V = m l² θ'²/2 − m g l cos θ
    assert result.conservative
    energy = 0.5 * 0.7 * l * l * truth.y[1] ** 2 - 0.7 * g * l * np.cos(truth.y[0])
    assert np.allclose(result.energy, energy, rtol=1e-8)
    assert result.energy_relative_drift < 1e-8


def test_free_damped_oscillator_follows_the_closed_form():
    m, k, c, x0 = 2.0, 50.0, 1.5, 0.1
    result = time_response(load(DAMPED), until=4.0, every=0.01, initial=("x=0.1",)).time_response
    omega = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    omega_d = omega * math.sqrt(1 - zeta**2)
    t = np.array(result.times)
    closed = np.exp(-zeta * omega * t) * (x0 * np.cos(omega_d * t) + zeta * omega * x0 / omega_d * np.sin(omega_d * t))
    assert np.allclose(_column(result, "x"), closed, atol=1e-9)
    assert not result.conservative and result.energy is None and result.energy_drift is None


def test_time_dependent_force_acts():
    result = time_response(load(FORCED), until=6.0, every=0.02, initial=("x=0", "x'=0.5")).time_response
    m, k, c, F0, w = 2.0, 50.0, 1.5, 3.0, 4.0
    truth = solve_ivp(
        lambda t, y: [y[1], (F0 * math.cos(w * t) - c * y[1] - k * y[0]) / m],
        (0, 6.0),
        [0.0, 0.5],
        t_eval=result.times,
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
    )
    assert result.forced and not result.conservative
    assert np.allclose(_column(result, "x"), truth.y[0], atol=1e-9)
    assert result.initial_velocities == (0.5,)


def test_double_pendulum_conserves_its_energy_and_starts_on_its_first_mode():
    report = time_response(load(DOUBLE), until=8.0)
    result = report.time_response
    assert result.every == 0.05 and len(result.times) == 161
    # the first mode of M = [[2, 1], [1, 1]], K = g [[2, 0], [0, 1]] (l = m = 1): φ = (1, √2), largest 1
    phi = np.array([1.0, math.sqrt(2.0)]) / math.sqrt(2.0)
    assert np.allclose(result.initial_positions, 0.01 * phi, atol=1e-12) or np.allclose(
        result.initial_positions, -0.01 * phi, atol=1e-12
    )
    assert result.initial_velocities == (0.0, 0.0)
    assert "mode 1" in result.start
    assert result.conservative and result.energy_relative_drift < 1e-7
    # started on one mode at a small amplitude, it stays on it: θ2/θ1 ≈ √2 throughout
    theta1, theta2 = _column(result, "theta1"), _column(result, "theta2")
    big = np.abs(theta1) > 3e-3
    assert np.allclose(theta2[big] / theta1[big], math.sqrt(2.0), rtol=2e-2)


def test_figure_is_t_against_each_coordinate():
    result = time_response(load(DOUBLE), until=1.0, every=0.1).time_response
    figure = time_response_figure(result, "Double pendulum")
    assert [p.title for p in figure.panels] == ["θ₁", "θ₂"]
    for i, panel in enumerate(figure.panels):
        (series,) = panel.series
        assert series.x == result.times
        assert series.y == tuple(row[i] for row in result.positions)


def test_output_step_and_rows():
    assert nice_step(10.0) == 0.05
    assert nice_step(3.0) == pytest.approx(0.02)
    assert output_times(1.0, 0.3) == pytest.approx([0.0, 0.3, 0.6, 0.9, 1.0])
    assert output_times(1.0, 0.25)[-1] == 1.0 and len(output_times(1.0, 0.25)) == 5
    with pytest.raises(UsageError, match="more than"):
        output_times(1000.0, 1e-4)
    with pytest.raises(UsageError, match="positive"):
        output_times(-1.0, 0.1)


@pytest.mark.parametrize(
    ("initial", "code"),
    [(("phi=0.1",), "E402"), (("theta=abc",), "E403"), (("theta",), "E403"), (("theta=nan",), "E403")],
)
def test_bad_initial_values_are_usage_errors(initial, code):
    with pytest.raises(UsageError) as caught:
        time_response(load(PENDULUM), until=1.0, initial=initial)
    assert caught.value.code == code


def test_needs_every_value():
    with pytest.raises(PhysicsError.__mro__[1], match="every parameter needs a value"):
        time_response(load(PENDULUM.replace("g = 9.81", "g")), until=1.0)


def test_progress_is_reported_up_to_the_end():
    seen = []
    time_response(load(PENDULUM), until=2.0, progress=seen.append)
    assert seen and seen[-1] == 1.0 and all(0 <= x <= 1 for x in seen)
    assert seen == sorted(seen)


def test_default_length_is_twenty_periods_of_the_slowest_mode():
    report = time_response(load(DAMPED))
    omega_d = math.sqrt(50 / 2) * math.sqrt(1 - (1.5 / (2 * math.sqrt(100))) ** 2)
    assert 20 * 2 * math.pi / omega_d == pytest.approx(25.2, abs=0.1)
    assert report.time_response.until == 50.0  # 25.2 s rounded up to 1, 2 or 5 × 10ⁿ
    assert report.time_response.every == 0.5


def test_periodic_coefficients_are_simulated_too():
    from conftest import PROBLEMS

    problem = load(next(p for p in PROBLEMS if p.stem == "kapitza-stable"))
    result = time_response(problem, until=0.5, every=0.05).time_response
    assert result.forced is False and not result.conservative  # the pivot's prescribed motion: explicit time
    assert len(result.times) == 11


def test_a_stiff_system_is_refused_at_once_with_a_shorter_until():
    text = """coordinates: x1, x2
parameters: m = 1, k = 1, K = 1e10
mass m at x1
mass m at x2
spring k stretch x1
spring K stretch x2 - x1
"""
    with pytest.raises(PhysicsError, match="too many steps for the explicit integrator") as caught:
        time_response(load(text), until=10.0)
    assert "--until" in caught.value.hint


def test_the_forcing_note_says_that_the_force_acts():
    report = time_response(load(FORCED), until=0.5, every=0.1)
    assert not any("left out" in note.text for note in report.notes)
    assert any("forces act in the simulation" in note.text for note in report.notes)
    assert not any(note.kind is NoteKind.EXCITATION for note in report.notes)
    assert [note.kind for note in report.notes].count(NoteKind.FORCES_ACT) == 1


CIRCLE = """coordinates: x, y
parameters: m = 0.2, R = 0.8, g = 9.81
mass m at (x, y)
gravity g
constraint x^2 + y^2 = R^2
"""

CRANK = """coordinates: theta, x
parameters: m = 1, r = 0.3, Ls = 0.5, M = 2, k = 200, x0 = 0.4, g = 9.81
point A = (r*sin(theta), -r*cos(theta))
body m, rod_end(m, r) - m*r^2/4 at A/2 angle theta
mass M at (x, 0)
spring k stretch x - x0
gravity g
constraint (x - A.x)^2 + A.y^2 = Ls^2
about theta = 0, x = 0.4
"""


def test_a_given_coordinate_is_held_and_the_other_solved_from_the_constraint():
    # the bead on x² + y² = R² is a pendulum of length R: φ'' = −(g/R) sin φ, x = R sin φ, y = −R cos φ
    R, g = 0.8, 9.81
    result = time_response(load(CIRCLE), until=1.0, every=0.05, initial=("x=0.1",)).time_response
    assert result.initial_positions == (0.1, pytest.approx(-math.sqrt(R**2 - 0.1**2), rel=1e-14, abs=0))
    assert "moved" not in result.start and "y" in result.start
    phi0 = math.asin(0.1 / R)
    truth = solve_ivp(
        lambda t, y: [y[1], -(g / R) * math.sin(y[0])],
        (0, 1.0),
        [phi0, 0.0],
        t_eval=result.times,
        rtol=1e-11,
        atol=1e-13,
    )
    np.testing.assert_allclose(_column(result, "x"), R * np.sin(truth.y[0]), atol=1e-7)
    np.testing.assert_allclose(_column(result, "y"), -R * np.cos(truth.y[0]), atol=1e-7)


def test_a_given_velocity_is_held_and_the_others_solved_from_the_constraint():
    R, g = 0.8, 9.81
    result = time_response(load(CIRCLE), until=0.5, every=0.05, initial=("x=0.1", "x'=0.3")).time_response
    y0 = -math.sqrt(R**2 - 0.1**2)
    assert result.initial_velocities == (0.3, pytest.approx(-0.1 * 0.3 / y0, rel=1e-13))  # x x' + y y' = 0
    phi0 = math.asin(0.1 / R)
    truth = solve_ivp(
        lambda t, y: [y[1], -(g / R) * math.sin(y[0])],
        (0, 0.5),
        [phi0, 0.3 / (R * math.cos(phi0))],
        t_eval=result.times,
        rtol=1e-11,
        atol=1e-13,
    )
    np.testing.assert_allclose(_column(result, "x"), R * np.sin(truth.y[0]), atol=1e-7)


def test_the_crank_slider_starts_at_the_given_angle():
    # one degree of freedom θ, x(θ) = r sin θ + √(Ls² − r² cos² θ) (the branch of the equilibrium, x = 0.4):
    # T = ½ (m r²/3 + M x_θ²) θ'², V = ½ k (x − x0)² − m g (r/2) cos θ
    import sympy as sp

    m, r, Ls, M, k, x0, g = 1.0, 0.3, 0.5, 2.0, 200.0, 0.4, 9.81
    th = sp.Symbol("th")
    xs = r * sp.sin(th) + sp.sqrt(Ls**2 - r**2 * sp.cos(th) ** 2)
    x_of, x1, x2 = (sp.lambdify(th, e) for e in (xs, xs.diff(th), xs.diff(th, 2)))

    def rhs(t, y):
        a, w = y
        inertia = m * r**2 / 3 + M * x1(a) ** 2
        force = M * x1(a) * x2(a) * w**2 + k * (x_of(a) - x0) * x1(a) + m * g * r / 2 * math.sin(a)
        return [w, -force / inertia]

    result = time_response(load(CRANK), until=1.0, every=0.05, initial=("theta=0.5",)).time_response
    assert result.initial_positions[0] == 0.5
    assert result.initial_positions[1] == pytest.approx(0.5688998863, abs=1e-10)
    assert result.initial_positions[1] == pytest.approx(x_of(0.5), rel=1e-14)
    truth = solve_ivp(rhs, (0, 1.0), [0.5, 0.0], t_eval=result.times, rtol=1e-11, atol=1e-13)
    np.testing.assert_allclose(_column(result, "theta"), truth.y[0], atol=1e-6)
    np.testing.assert_allclose(_column(result, "x"), [x_of(a) for a in truth.y[0]], atol=1e-6)


@pytest.mark.parametrize(
    ("initial", "words"),
    [(("x=0.9",), "x=0.9"), (("x=0.1", "y=0.1"), "x=0.1, y=0.1"), (("x=0.1", "x'=1", "y'=1"), "x'=1, y'=1")],
)
def test_a_start_off_the_constraints_is_refused_and_nothing_given_is_moved(initial, words):
    with pytest.raises(PhysicsError, match="--initial") as caught:
        time_response(load(CIRCLE), until=1.0, initial=initial)
    assert words in str(caught.value) and "constraint" in str(caught.value)
