"""vibcalc backbone of several degrees of freedom: the nonlinear normal modes by shooting.

The system is Kerschen et al.'s (MSSP 23, 2009): x1'' + 2x1 − x2 + 0.5 x1³ = 0, x2'' + 2x2 − x1 = 0. The
references are independent of vibcalc:

* the first-order backbone derived by hand (Lindstedt / multiple scales on each mode alone): the linear modes
  are φ₁ = (1, 1)/√2 at ω = 1 and φ₂ = (1, −1)/√2 at ω = √3 (M = I); with x = q φ the modal equation is
  q'' + ω²q + φ·f(qφ) = 0, f = (0.5 x1³, 0), so φ·f = 0.5 (q/√2)³/√2 = q³/8, and for q'' + ω²q + c q³ = 0
  ω ≈ ω₀ + 3cQ²/(8ω₀). With Q = √2 A (A the deviation of x1): ω₁ ≈ 1 + (3/32) A², ω₂ ≈ √3 (1 + A²/32);
* solve_ivp on the equations written here by hand, started on the computed motion.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import mpmath
import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from scipy.integrate import solve_ivp

import vibcalc
from vibcalc.cli import app

PROBLEM = PROBLEMS_DIR / "nnm-two-dof.txt"
SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))


def rhs(t, y):
    x1, x2, v1, v2 = y
    return [v1, v2, -(2 * x1 - x2) - 0.5 * x1**3, -(2 * x2 - x1)]


def test_small_amplitude_follows_the_first_order_backbone():
    found = vibcalc.load(str(PROBLEM)).backbone(up_to=0.1, points=2).backbone
    first = {1: lambda a: 1 + 3 * a * a / 32, 2: lambda a: math.sqrt(3) * (1 + a * a / 32)}
    omega0 = {1: 1.0, 2: math.sqrt(3)}
    for md in found.modes:
        assert md.omega0 == pytest.approx(omega0[md.index], rel=1e-12)
        for p in md.points:
            correction = first[md.index](p.amplitude) - omega0[md.index]
            # the next order is O(A⁴): within 2 % of the first correction at A = 0.05 and 0.1
            assert p.omega - omega0[md.index] == pytest.approx(correction, rel=0.02)
            sign = 1 if md.index == 1 else -1  # the release is close to the linear shape
            assert p.release[1] == pytest.approx(sign * p.amplitude, rel=0.02)
        slope = (md.points[0].omega - omega0[md.index]) / md.points[0].amplitude ** 2
        assert slope == pytest.approx({1: 3 / 32, 2: math.sqrt(3) / 32}[md.index], rel=0.005)


@pytest.mark.parametrize("amplitude", [0.5, 1.5])
def test_a_simulation_started_on_the_mode_is_periodic_with_its_period_and_stays_on_it(amplitude):
    found = vibcalc.load(str(PROBLEM)).backbone(amplitude={"x1": amplitude}).backbone
    for md in found.modes:
        (p,) = md.points
        assert p.release[0] == amplitude
        y0 = [*p.release, 0.0, 0.0]
        periods = 5
        times = np.linspace(0, p.period, 41)
        sol = solve_ivp(rhs, (0, periods * p.period), y0, method="DOP853", rtol=1e-12, atol=1e-14, dense_output=True)
        scale = max(abs(x) for x in p.release)
        for j in range(1, periods + 1):  # back at the start after every period
            assert np.max(np.abs(sol.sol(j * p.period) - y0)) <= 1e-6 * scale
            # and on the same orbit in between: y(t + jT) = y(t)
            assert np.max(np.abs(sol.sol(times + (j - 1) * p.period) - sol.sol(times))) <= 1e-6 * scale
        half = sol.sol(p.period / 2)  # at rest at the half period (the other turning point)
        assert np.max(np.abs(half[2:])) <= 1e-6 * scale * p.omega
        # the period is the least one: x1 does not come back before T
        x1 = sol.sol(times[1:-1])[0]
        assert np.all(np.abs(x1 - amplitude) > 1e-3 * scale)


def test_the_backbones_harden_and_the_out_of_phase_mode_localises():
    found = vibcalc.load(str(PROBLEM)).backbone(up_to=2, points=4).backbone
    one, two = found.modes
    assert [p.omega for p in one.points] == sorted(p.omega for p in one.points)
    assert [p.omega for p in two.points] == sorted(p.omega for p in two.points)
    # the in-phase mode's x2 grows faster than x1 (the cubic spring stiffens mass 1), the out-of-phase
    # mode's x2 lags behind x1: the motion concentrates on mass 1
    assert all(p.release[1] > p.release[0] for p in one.points)
    assert all(-p.release[1] < p.release[0] for p in two.points)


def test_json_and_refusals(runner):
    done = runner.invoke(app, ["backbone", str(PROBLEM), "--up-to", "1", "--points", "2", "--json"])
    assert done.exit_code == 0, done.stderr
    data = json.loads(done.stdout)
    jsonschema.validate(data, SCHEMA)
    modes = data["backbone"]["modes"]
    assert [m["mode"] for m in modes] == [1, 2] and all(len(m["points"]) == 2 for m in modes)
    assert all(p["returned"] < 1e-7 for m in modes for p in m["points"])
    no_name = runner.invoke(app, ["backbone", str(PROBLEM), "--amplitude", "0.5"])
    assert no_name.exit_code == 2 and "say whose deviation" in no_name.stderr
    steps = runner.invoke(app, ["backbone", str(PROBLEM), "--show-steps"])
    assert steps.exit_code == 2 and "one degree of freedom" in steps.stderr
    forced = runner.invoke(app, ["backbone", str(PROBLEMS_DIR / "duffing-chain.txt")])
    assert forced.exit_code == 1 and "depends on time" in forced.stderr
    damped = runner.invoke(app, ["backbone", str(PROBLEMS_DIR / "damped-two-dof.txt")])
    assert damped.exit_code == 1 and "damped" in damped.stderr


# x1 hardens (x1⁴/4) while x2, weakly coupled, is about three times as stiff: mode 1's frequency rises into
# the 3:1 internal resonance 3ω₁(A) = ω₂ near x1 = 0.4, where the amplitude has a second family of periodic
# motions (a tongue) of almost the same period but another shape. A step of 0.2 lands on it (its shape x2/x1
# jumps from 0.026 to 0.037 and back); halving the step does not make the jump smaller.
INTERNAL = (
    "coordinates: x1, x2\nparameters: kc = 0.3, k2 = 12.5\nmass 1 at x1\nmass 1 at x2\n"
    "potential x1^2/2 + kc*(x2 - x1)^2/2 + k2*x2^2/2 + x1^4/4\n"
)


def test_an_internal_resonance_stops_the_continuation_with_the_reason():
    from vibcalc.answers import backbone_curve
    from vibcalc.errors import PhysicsError
    from vibcalc.lang.build import load

    with pytest.raises(PhysicsError, match=r"mode 1 changes family near x1 = 0\.4") as caught:
        backbone_curve(load(INTERNAL, "t"), up_to=0.6, points=3, timeout=600)
    # the other linear frequency, from the stiffness matrix by hand (M = I), is named as ≈ 3 × mode 1's
    omega2 = math.sqrt(max(np.linalg.eigvalsh([[1.3, -0.3], [-0.3, 12.8]])))
    assert f"a linear frequency {omega2:.3g} ≈ 3.0" in caught.value.hint


def _shot(amplitude: float, guess: tuple[float, float]) -> tuple[mpmath.mpf, mpmath.mpf]:
    """The truth of one point, by a shooting of our own: x2(0) and T/2 with ẋ(T/2) = 0 from rest at x1 = A,
    scipy's root on solve_ivp (DOP853, rtol 1e-13: ten times finer than vibcalc's); (ω = π/(T/2), x2(0))."""
    from scipy.optimize import root

    def residual(z):
        solution = solve_ivp(rhs, (0, z[1]), [amplitude, z[0], 0, 0], method="DOP853", rtol=1e-13, atol=1e-15)
        return solution.y[2:, -1]

    z = root(residual, guess, method="hybr", options={"xtol": 1e-13}).x
    assert np.max(np.abs(residual(z))) < 1e-12
    return mpmath.pi / mpmath.mpf(float(z[1])), mpmath.mpf(float(z[0]))


def _digits_right(printed: str, truth: mpmath.mpf, slack: float) -> int:
    """The printed number's significant digits, each checked: within half its last unit of the truth
    (plus ``slack``, the truth's own uncertainty)."""
    mantissa = printed.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    value = mpmath.mpf(printed)
    unit = mpmath.mpf(10) ** (mpmath.floor(mpmath.log10(abs(value))) - len(mantissa) + 1)
    assert abs(value - truth) <= unit / 2 + slack, f"{printed} against {mpmath.nstr(truth, 16)}"
    return len(mantissa)


def test_every_printed_number_of_the_modes_is_our_shootings_to_the_digits_its_bound_supports():
    # -q printed 12 digits of every ω with no bound (1.74582714335 of mode 2 at A = 0.5: its bound, the
    # Newton step left and the change with 100x looser tolerances, supports 10); JSON had no bound at all
    from vibcalc.answers import backbone_curve
    from vibcalc.lang.build import load
    from vibcalc.render import RenderOptions, render

    answer = backbone_curve(load(PROBLEM.read_text(encoding="utf-8"), PROBLEM.name), up_to=2, points=4)
    data = json.loads(render(answer, "json", RenderOptions()))
    jsonschema.validate(data, SCHEMA)
    quiet = render(answer, "plain", RenderOptions(quiet=True)).split()
    plain = render(answer, "plain", RenderOptions()).splitlines()
    rows = plain[plain.index("# backbone mode amplitude omega_rad_s ratio release_x1 release_x2") + 1 :][:8]
    omega0 = {1: 1.0, 2: math.sqrt(3)}
    slack = 1e-12  # the truth's: rtol 1e-13 against 1e-14 moves ω by 3e-15 and x2(0) by 1e-13 here
    points = [(m["mode"], p) for m in data["backbone"]["modes"] for p in m["points"]]
    assert len(points) == len(quiet) == len(rows) == 8
    for (mode, p), line, row in zip(points, quiet, rows, strict=True):
        omega, x2 = _shot(p["amplitude"], (p["release"]["x2"], p["period_s"] / 2))
        # the bounds are honest: the truth lies within them
        assert abs(p["omega_rad_s"] - omega) <= p["omega_error_rad_s"]
        assert abs(p["release"]["x2"] - x2) <= p["release_error"]["x2"]
        assert p["release_error"]["x1"] == 0 and p["release"]["x1"] == p["amplitude"]
        # and small: a bound of 1e-7 (the periodicity certificate) would say nothing about 12 digits
        assert p["omega_error_rad_s"] < 1e-10 and p["release_error"]["x2"] < 1e-9
        # every digit printed is right: -q, and the table's ω, ω/ω₀ and x2(0)
        assert _digits_right(line, omega, slack) >= 9
        cells = row.split()
        assert cells[:2] == [str(mode), f"{p['amplitude']:g}"]
        assert _digits_right(cells[2], omega, slack) >= 9
        assert _digits_right(cells[3], omega / omega0[mode], slack) >= 9
        assert _digits_right(cells[5], x2, slack) >= 8
