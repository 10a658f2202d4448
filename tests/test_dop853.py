"""`vibcalc.dop853`: DOP853 with crossings, against scipy's solve_ivp on the same problems (the same steps,
the same numbers) and against closed-form motions; verify on it still fails a prediction 0.5 % off."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load

from vibcalc.brent import brent
from vibcalc.dop853 import Crossing, integrate


def _scipy(fun, t_end, y0, rtol, atol, crossings):
    from scipy.integrate import solve_ivp

    events = []
    for c in crossings:

        def event(t, y, i=c.index, level=c.level):
            return y[i] - level

        event.direction = c.direction  # type: ignore[attr-defined]
        events.append(event)
    return solve_ivp(fun, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=atol, events=events)


def _pendulums(t, y):
    """Two uncoupled stacks of a damped pendulum and a Duffing oscillator (nonlinear, with several time scales)."""
    theta, omega, x, v = y
    return np.array([omega, -0.05 * omega - 9.81 * math.sin(theta), v, -0.1 * v - 25.0 * x - 40.0 * x**3])


def test_the_same_steps_and_crossings_as_solve_ivp():
    y0 = np.array([1.2, 0.0, 0.3, -0.4])
    crossings = [Crossing(0, 0.0, 1.0), Crossing(1, 0.0, -1.0), Crossing(2, 0.05, 0.0)]
    atol = np.array([1e-12, 1e-12, 1e-13, 1e-13])
    ours = integrate(_pendulums, 12.0, y0, 1e-10, atol, crossings)
    theirs = _scipy(_pendulums, 12.0, y0, 1e-10, atol, crossings)
    assert ours.status == theirs.status == 0
    # scipy evaluates its dense output at the end as well (3 more calls); the steps are the same
    assert ours.nfev in (theirs.nfev, theirs.nfev - 3)
    np.testing.assert_allclose(ours.y, theirs.y[:, -1], rtol=1e-14, atol=1e-15)
    for a, b, ya, yb in zip(ours.t_events, theirs.t_events, ours.y_events, theirs.y_events):
        assert len(a) == len(b) > 3
        np.testing.assert_allclose(a, b, rtol=1e-14, atol=0)
        np.testing.assert_allclose(ya, yb, rtol=1e-13, atol=1e-15)


def test_a_damped_oscillator_crosses_where_the_closed_form_does():
    """x = e^(−ζωt) sin(ω_d t): upward through 0 at t = 2πk/ω_d; the velocity falls through 0 at the peaks,
    tan(ω_d t) = ω_d/(ζω) (each maximum,
    one a period), where x is the closed form's."""
    omega, zeta = 3.0, 0.02
    omega_d = omega * math.sqrt(1 - zeta**2)

    def oscillator(t, y):
        return np.array([y[1], -2 * zeta * omega * y[1] - omega**2 * y[0]])

    run = integrate(
        oscillator, 20.0, np.array([0.0, omega_d]), 1e-11, 1e-14, [Crossing(0, 0.0, 1.0), Crossing(1, 0.0, -1.0)]
    )
    up, peaks = run.t_events[0], run.t_events[1]
    k = np.arange(len(up))
    np.testing.assert_allclose(up, 2 * math.pi * k / omega_d, rtol=0, atol=1e-10)
    assert len(up) == math.floor(20.0 * omega_d / (2 * math.pi)) + 1
    first = math.atan(omega_d / (zeta * omega)) / omega_d
    np.testing.assert_allclose(peaks, first + 2 * math.pi * np.arange(len(peaks)) / omega_d, rtol=0, atol=1e-10)
    exact = np.exp(-zeta * omega * peaks) * np.sin(omega_d * peaks)
    np.testing.assert_allclose(run.y_events[1][:, 0], exact, rtol=0, atol=1e-10)


@pytest.mark.parametrize("rtol", [1e-6, 1e-9, 1e-12])
def test_the_error_follows_the_tolerance(rtol):
    """The Kepler orbit of eccentricity 0.5 (period 2π) returns to its start; the error at the end of one
    revolution is within a small multiple of the tolerance asked, and shrinks with it."""
    e = 0.5

    def kepler(t, y):
        r3 = (y[0] ** 2 + y[1] ** 2) ** 1.5
        return np.array([y[2], y[3], -y[0] / r3, -y[1] / r3])

    y0 = np.array([1 - e, 0.0, 0.0, math.sqrt((1 + e) / (1 - e))])
    run = integrate(kepler, 2 * math.pi, y0, rtol, rtol * 1e-2)
    assert run.status == 0
    assert float(np.max(np.abs(run.y - y0))) < 1e3 * rtol


def test_a_blow_up_fails_with_scipy_s_message():
    """y' = y², y(0) = 1 is infinite at t = 1: the step shrinks to the spacing of numbers and the run fails."""
    run = integrate(lambda t, y: y * y, 2.0, np.array([1.0]), 1e-8, 1e-10)
    theirs = _scipy(lambda t, y: y * y, 2.0, np.array([1.0]), 1e-8, 1e-10, [])
    assert run.status == theirs.status == -1
    assert run.message == theirs.message


def test_brent_finds_roots_as_brentq():
    from scipy.optimize import brentq

    for f, a, b in [
        (math.cos, 0.0, 3.0),
        (lambda x: x**3 - 2 * x - 5, 2.0, 3.0),
        (lambda x: math.exp(x) - 10, 0.0, 5.0),
    ]:
        eps4 = 4 * np.finfo(float).eps  # solve_ivp's tolerances for an event's root
        assert brent(f, a, b, eps4, eps4) == pytest.approx(brentq(f, a, b, xtol=eps4, rtol=eps4), rel=1e-15)
    assert brent(lambda x: x - 1.0, 1.0, 2.0, 1e-15, 1e-15) == 1.0  # a root at an end


def test_verify_of_ten_links_fails_a_mode_predicted_half_a_percent_off(monkeypatch):
    """The 10-link pendulum (the numeric equations, integrated by this module): its fastest mode predicted
    0.5 % too fast fails, and only it; the simulated ω are the bundled file's Laguerre-zero law, ω² = λ g/l
    with λ the zeros of L₁₀ (numpy's Gauss–Laguerre nodes), whatever was predicted."""
    from dataclasses import replace

    from vibcalc import answers
    from vibcalc.analysis.modal import modes as modal

    original = modal.numeric_modes

    def off(*args):
        return [replace(mode, omega=mode.omega * 1.005) if i == 9 else mode for i, mode in enumerate(original(*args))]

    monkeypatch.setattr(modal, "numeric_modes", off)
    report = answers.verification(load(PROBLEMS_DIR / "n-link-pendulum.txt", overrides={"N": "10"}), timeout=3600)
    assert report.passed is False
    assert [c.passed for c in report.checks] == [True] * 9 + [False]
    assert report.checks[9].error == pytest.approx(0.005 / 1.005, rel=1e-2)
    zeros, _ = np.polynomial.laguerre.laggauss(10)
    truth = np.sqrt(zeros * 9.81)
    assert [c.simulated for c in report.checks] == pytest.approx(list(truth), rel=1e-4)


def test_verify_of_the_n_link_pendulum_imports_no_scipy_integrate():
    """The stacked integration of the modes is this module's: scipy.integrate (≈ 0.4 s of imports with
    scipy.special, scipy.optimize and scipy.sparse.linalg) is not loaded by a verify whose checks all pass."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from vibcalc import api\n"
        f"report = api.load({str(PROBLEMS_DIR / 'n-link-pendulum.txt')!r}).verify(timeout=3600)\n"
        "print(report.passed, 'scipy.integrate' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["True", "False"]
