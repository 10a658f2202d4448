"""`verify` under prescribed motion (issue 24, point 1): the free vibration is simulated with every moving
support held still where the equilibrium analysis holds it (its mean position), a turning frame keeps
turning, a shaken pivot of a Floquet problem keeps shaking — and where verify cannot simulate the system
the prediction is of, it refuses instead of failing a right answer.

The truths are independent of vibcalc: closed forms worked by hand (√(k/m), √(g/l), √(k/m) ∓ Ω) and
scipy's solve_ivp of the free equation written out by hand in the test."""

from __future__ import annotations

import math

import pytest
from conftest import PROBLEMS, PROBLEMS_DIR, load

# a pendulum whose pivot is shaken sideways: the free pendulum (pivot still) swings at √(g/l)
SIDEWAYS = """\
title: Pendulum, pivot shaken sideways
coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 0.05, W = 7
point S = (a*cos(W*t), 0)
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""

# a mass hanging on a spring from a support moving up and down: √(k/m) about y = -Y - m g/k
HANGING = """\
title: Mass on a spring hung from a moving support
coordinates: y
parameters: m = 1, k = 100, g = 9.81, Y = 0.01, w = 15
point S = (0, Y*cos(w*t))
point P = (0, y)
mass m at P
spring k between S and P along (0, 1)
gravity g
"""

# a mass hung from a support moving sideways by a vertical spring k and a horizontal spring k2: √(k2/m), √(k/m)
HUNG_TWO_SPRINGS = """\
title: Mass hung by two springs from a support moving sideways
coordinates: x, y
parameters: m = 1, k = 100, k2 = 50, g = 9.81, Y = 0.01, w = 15
point S = (Y*cos(w*t), 0)
point P = (x, y)
mass m at P
spring k between S and P along (0, 1)
spring k2 between S and P along (1, 0)
gravity g
"""

# a spring pendulum hung from a pivot moving sideways: the pivot drives r and θ at once and changes the
# linearized coupling with t (K_rθ = m ẍ_S): no fixed equilibrium, refused by the analysis itself
SPRING_PENDULUM_MOVING = """\
title: Spring pendulum, pivot moving sideways
coordinates: r, theta
parameters: m = 1, k = 100, l0 = 0.5, g = 9.81, a = 0.01, W = 15
point S = (a*cos(W*t), 0)
point P = S + (r*sin(theta), -r*cos(theta))
mass m at P
spring k stretch r - l0
gravity g
"""


def _verify(text_or_path):
    from vibcalc.answers import verification

    return verification(load(text_or_path), timeout=3600)


def _free_period(rhs, y0, t_end):
    """The mean period of the upward zero crossings of y[0] over [0, t_end] (solve_ivp)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    def up(t, y):
        return y[0]

    up.direction = 1.0
    solution = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=1e-12, atol=1e-15, events=up)
    times = np.asarray(solution.t_events[0])
    return (times[-1] - times[0]) / (len(times) - 1)


def test_base_excited_oscillator_verifies_with_its_support_moving_in_the_file():
    """The bundled file as it is (no `verify with: Y=0`): the support is held at its mean, x = -Y."""
    import numpy as np

    report = _verify(PROBLEMS_DIR / "base-excited-oscillator.txt")
    assert report.passed
    (check,) = report.checks
    m, k, c, Y = 1.0, 100.0, 2.0, 0.01
    zeta = c / (2 * math.sqrt(k * m))
    omega_d = math.sqrt(k / m) * math.sqrt(1 - zeta**2)  # by hand: 9.9498743710662
    assert check.simulated == pytest.approx(omega_d, rel=1e-6)
    assert check.zeta_simulated == pytest.approx(zeta, rel=1e-4)

    # and by scipy: m x'' + c x' + k (x + Y) = 0 (the spring unstretched at t = 0, S held at its mean 0)
    def free(t, y):
        return [y[1], -(c * y[1] + k * (y[0] + Y)) / m]

    def shifted(t, z):  # z = x + Y: the crossings of the equilibrium
        return free(t, [z[0] - Y, z[1]])

    period = _free_period(shifted, np.array([1e-3, 0.0]), 5.0)  # decayed 150-fold by then
    assert 2 * math.pi / period == pytest.approx(check.simulated, rel=1e-7)
    assert any("mean position" in note.text for note in report.notes)


def test_a_pendulum_whose_pivot_is_shaken_sideways_swings_at_sqrt_g_over_l():
    import numpy as np

    report = _verify(SIDEWAYS)
    assert report.passed
    (check,) = report.checks
    g, l = 9.81, 1.0
    assert check.simulated == pytest.approx(math.sqrt(g / l), rel=1e-6)  # not the pivot's W = 7

    def pendulum(t, y):  # θ'' = -(g/l) sin θ: the pivot held still
        return [y[1], -g / l * math.sin(y[0])]

    period = _free_period(pendulum, np.array([0.0, 1e-3 * math.sqrt(g / l)]), 20.0)
    assert 2 * math.pi / period == pytest.approx(check.simulated, rel=1e-7)


def test_a_mass_hung_from_a_moving_support_vibrates_at_sqrt_k_over_m():
    report = _verify(HANGING)
    assert report.passed
    (check,) = report.checks
    assert check.simulated == pytest.approx(math.sqrt(100.0 / 1.0), rel=1e-6)


def test_a_mass_hung_by_two_springs_from_a_moving_support():
    report = _verify(HUNG_TWO_SPRINGS)
    assert report.passed
    simulated = sorted(c.simulated for c in report.checks)
    assert simulated == pytest.approx([math.sqrt(50.0), math.sqrt(100.0)], rel=1e-6)


def test_a_spring_pendulum_on_a_pivot_moving_sideways_is_refused_not_failed():
    from vibcalc.errors import VibcalcError

    with pytest.raises(VibcalcError, match="no equilibrium|no fixed equilibrium"):
        _verify(SPRING_PENDULUM_MOVING)


def test_a_turning_frame_keeps_turning():
    """The turntable's t is the frame's, not a support's: in the turning frame ω = √(k/m) ∓ Ω (8 and 12)."""
    report = _verify(PROBLEMS_DIR / "turntable-oscillator.txt")
    assert report.passed
    simulated = sorted(c.simulated for c in report.checks)
    assert simulated == pytest.approx([10.0 - 2.0, 10.0 + 2.0], rel=1e-6)


def test_a_wrong_answer_under_a_moving_support_fails(monkeypatch):
    from dataclasses import replace

    from vibcalc.analysis.modal import modes as modal

    original = modal.numeric_modes

    def off_by_one_percent(*args):
        return [replace(mode, omega=mode.omega * 1.01) for mode in original(*args)]

    monkeypatch.setattr(modal, "numeric_modes", off_by_one_percent)
    report = _verify(SIDEWAYS)
    assert report.passed is False


TURNTABLE_PUSHED = """\
title: Oscillator on a turntable, pushed at the turning rate
coordinates: x, y
parameters: m = 1, k = 100, Omega = 2, F0 = 1
point P = (x*cos(Omega*t) - y*sin(Omega*t), x*sin(Omega*t) + y*cos(Omega*t))
mass m at P
spring k stretch x
spring k stretch y
force F0*cos(Omega*t) on x
"""


def test_a_force_at_the_turning_rate_leaves_the_frame_turning():
    """The force's cos(Ω t) is excitation (left out); the frame's, the same function, stays: 8 and 12."""
    report = _verify(TURNTABLE_PUSHED)
    assert report.passed
    assert sorted(c.simulated for c in report.checks) == pytest.approx([8.0, 12.0], rel=1e-6)


def test_holding_what_turns_the_frame_is_refused_not_failed(monkeypatch):
    """Were the frame's cos(Ω t) taken for a support's, the held system would lose its inertia: verify
    must see that it no longer simulates the system the answer is of, and say so."""
    import sympy as sp

    from vibcalc.analysis import moving_supports
    from vibcalc.errors import VibcalcError

    omega_t = sp.Symbol("Omega", positive=True) * sp.Symbol("t")
    monkeypatch.setattr(moving_supports, "support_arguments", lambda problem: frozenset({omega_t}))
    with pytest.raises(VibcalcError, match="cannot simulate the free vibration.*changes the linearized M"):
        _verify(TURNTABLE_PUSHED)


def test_a_support_left_moving_is_refused_not_failed(monkeypatch):
    """Were the support not held, the simulated system would be driven at the equilibrium: refused (the
    old verify failed the right answer, timing the forcing frequency)."""
    from vibcalc.analysis import moving_supports
    from vibcalc.errors import VibcalcError

    monkeypatch.setattr(moving_supports, "support_arguments", lambda problem: frozenset())
    with pytest.raises(VibcalcError, match="cannot simulate the free vibration.*does not rest"):
        _verify(PROBLEMS_DIR / "base-excited-oscillator.txt")


def _uses_time(path) -> bool:
    """Whether a line of the file (not a comment, not the title) uses the time t."""
    import re

    lines = (line.split("#")[0] for line in path.read_text(encoding="utf-8").splitlines())
    return any(re.search(r"(?<![\w.])t(?![\w(])", line) for line in lines if not line.startswith("title:"))


PRESCRIBED = [p for p in PROBLEMS if _uses_time(p)]


def test_the_bundled_problems_with_prescribed_motion_are_found():
    names = {p.stem for p in PRESCRIBED}
    assert {"base-excited-oscillator", "kapitza-stable", "turntable-oscillator", "rotating-hoop"} <= names


@pytest.mark.parametrize("path", PRESCRIBED, ids=[p.stem for p in PRESCRIBED])
def test_every_bundled_problem_with_prescribed_motion_verifies_as_written(path):
    """No values changed, no case switched off: the file as it is."""
    report = _verify(path)
    measured = [c for c in report.checks if c.passed is not None]
    assert measured
    assert all(c.passed for c in measured), report.checks
    assert report.passed


def test_no_bundled_problem_switches_verify_off():
    """`# verify with:` may give values to a symbolic file, never change one it has (that would hide a case)."""
    import re

    for path in PROBLEMS:
        text = path.read_text(encoding="utf-8")
        match = re.search(r"^# verify with: (.+)$", text, re.MULTILINE)
        if match is None:
            continue
        given = {p.name: p.value for p in load(path).parameters}
        for item in match.group(1).split(","):
            name = item.split("=")[0].strip()
            assert given.get(name) is None, f"{path.name}: 'verify with' overrides {name}, which has a value"


@pytest.mark.parametrize(
    ("text", "omega"),
    [
        (SIDEWAYS.replace("a = 0.05, W = 7", "a, W"), math.sqrt(9.81 / 1.0)),  # √(g/l): a and W only move S
        (HANGING.replace(", w = 15", ", w"), math.sqrt(100.0 / 1.0)),  # √(k/m): w only in the motion
    ],
)
def test_a_moving_supports_frequency_and_amplitude_need_no_value_when_held_still(text, omega):
    # the free vibration holds the support at its mean: what only its motion holds needs no value (session 15
    # did this for a force's w and F0); verify once asked for them
    report = _verify(text)
    assert report.passed
    (check,) = report.checks
    assert check.simulated == pytest.approx(omega, rel=1e-6)


def test_the_base_excited_oscillator_needs_no_w_but_its_rest_position_needs_y():
    from vibcalc.errors import VibcalcError

    text = (PROBLEMS_DIR / "base-excited-oscillator.txt").read_text()
    report = _verify(text.replace(", w = 15", ", w"))
    (check,) = report.checks
    zeta = 2.0 / (2 * math.sqrt(100.0))
    assert report.passed and check.simulated == pytest.approx(10.0 * math.sqrt(1 - zeta**2), rel=1e-6)
    # the spring is unstretched at t = 0 with S at Y: the held system rests at x = -Y, so Y is needed (not w)
    with pytest.raises(VibcalcError, match=r"missing: Y \["):
        _verify(text.replace(", Y = 0.01, w = 15", ", Y, w"))
