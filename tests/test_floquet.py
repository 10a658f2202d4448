"""Time-varying linearizations (issue 8 item 4): never frozen.

Independent truths: Liouville's formula (the product of the Floquet
multipliers is exp(-∫ tr(M⁻¹C) dt) over a period), the Mathieu stability
chart (x'' + (δ + ε cos t) x = 0 is unstable inside the tongue at δ = 1/4 and
stable at δ = 0.4, ε = 0.1), the effective gravity of a uniformly accelerated
pivot, and refusals that name the line bringing t in.
"""

from __future__ import annotations

import math

import pytest
from conftest import load

from vibcalc.errors import VibcalcError


def mathieu(delta: float, epsilon: float, c: float = 0.0) -> str:
    return f"""title: Mathieu
coordinates: x
parameters: d = {delta}, e = {epsilon}, c = {c}
kinetic x'^2/2
potential (d + e*cos(t))*x^2/2
damper c rate x'
"""


def analysis(text: str):
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    return Analysis(Mechanics(load(text)))


def test_mathieu_inside_the_principal_tongue_is_unstable():
    a = analysis(mathieu(0.25, 0.1))
    assert a.time_variation.kind == "periodic"
    assert a.floquet.period == pytest.approx(2 * math.pi, rel=1e-12)
    assert a.floquet.stability == "unstable" and a.equilibrium.stability == "unstable"
    assert a.modes == []
    # Landau & Lifshitz, Mechanics, sec. 27: x'' + ω0²(1 + h cos 2ω0 t) x = 0 grows at s = h ω0/4
    # to first order in h; here ω0 = 1/2 and h = ε/ω0² = 0.4, so s = 0.05
    assert a.floquet.growth_rate == pytest.approx(0.05, rel=0.02)


def test_mathieu_outside_the_tongues_is_stable_on_the_unit_circle():
    a = analysis(mathieu(0.4, 0.1))
    assert a.floquet.stability == "stable"
    assert all(abs(abs(mu) - 1) < 1e-8 for mu in a.floquet.multipliers)


def test_damped_mathieu_obeys_liouville():
    c = 0.1
    a = analysis(mathieu(0.25, 0.1, c))
    mu1, mu2 = a.floquet.multipliers
    assert abs(mu1 * mu2) == pytest.approx(math.exp(-c * 2 * math.pi), rel=1e-8)


def test_every_equilibrium_is_classified_by_floquet():
    text = """coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 0.1, W = 60
point S = (0, a*cos(W*t))
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""
    a = analysis(text)
    assert [e.stability for e in a.equilibria] == ["stable", "stable"]  # Kapitza: upright too


def test_steady_rotation_is_not_periodic():
    from conftest import PROBLEMS_DIR

    a = analysis((PROBLEMS_DIR / "turntable-oscillator.txt").read_text(encoding="utf-8"))
    assert a.time_variation.kind == "steady" and a.floquet is None and a.modes


def test_excitation_is_forced_vibration():
    a = analysis(
        "coordinates: x\nparameters: m = 1, k = 4, F = 1\nmass m at x\nspring k stretch x\nforce F*sin(3*t) on x"
    )
    assert a.time_variation.kind == "forced"
    assert [md.omega for md in a.modes] == pytest.approx([2.0])


def test_frozen_matrices_that_miss_a_term_are_refused():
    """A pivot accelerated uniformly (y = a t²) feels g + 2a: the time-free K misses 2a."""
    text = """coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 1
point S = (0, a*t^2)
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""
    with pytest.raises(VibcalcError) as info:
        _ = analysis(text).modes
    assert info.value.span.line == 3


@pytest.mark.parametrize(
    ("shaking", "message"),
    [
        ("a*t*cos(W*t)", "not periodically"),
        ("a*exp(-t)", "not periodically"),
        ("a*cos(W*t) + a*cos(sqrt(2)*W*t)", "not periodically"),
    ],
)
def test_time_dependence_that_is_not_periodic_is_refused_on_its_line(shaking, message):
    text = f"""coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 0.1, W = 60
point S = (0, {shaking})
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""
    with pytest.raises(VibcalcError) as info:
        _ = analysis(text).modes
    assert message in info.value.message
    assert info.value.span.line == 3


def test_floquet_needs_numbers():
    text = mathieu(0.25, 0.1).replace("d = 0.25", "d")
    with pytest.raises(VibcalcError) as info:
        _ = analysis(text).modes
    assert "needs numbers for d" in info.value.message


def test_floquet_in_every_format():
    from conftest import PROBLEMS_DIR
    from typer.testing import CliRunner

    from vibcalc.cli import app

    for fmt in ("table", "plain", "tsv", "json", "markdown", "latex"):
        result = CliRunner().invoke(app, ["freq", str(PROBLEMS_DIR / "kapitza-unstable.txt"), "-f", fmt])
        assert result.exit_code == 0, result.stderr
        assert "floquet" in (result.stdout + result.stderr).lower(), fmt


ASYMMETRIC_ROTOR = """title: Asymmetric rotor seen from the inertial frame
coordinates: x, y
parameters: m = 1, kx = 4, ky = 1, Omega = 0.7
point P = (x, y)
mass m at P
spring kx stretch x*cos(Omega*t) + y*sin(Omega*t)
spring ky stretch -x*sin(Omega*t) + y*cos(Omega*t)
"""


def _rotor_monodromy(m: float, kx: float, ky: float, W: float, period: float):
    """Φ(T) of the inertial-frame rotor, K(t) = R(Ωt) diag(kx, ky) R(Ωt)ᵀ built here, by solve_ivp."""
    import numpy as np
    from scipy.integrate import solve_ivp

    def flow(t, z):
        c, s = math.cos(W * t), math.sin(W * t)
        R = np.array([[c, -s], [s, c]])
        K = R @ np.diag([kx, ky]) @ R.T
        Z = z.reshape(4, 4)
        return np.vstack([Z[2:], -K @ Z[:2] / m]).ravel()

    run = solve_ivp(flow, (0.0, period), np.eye(4).ravel(), method="DOP853", rtol=1e-12, atol=1e-14)
    return run.y[:, -1].reshape(4, 4)


def test_an_asymmetric_rotor_has_the_shortest_period_and_its_multipliers():
    """K(t) of an asymmetric rotor turns at 2Ω (cos², sin·cos of Ωt): the coefficients' shortest period is π/Ω,
    not 2π/Ω. The multipliers over π/Ω are checked against a solve_ivp monodromy written here and against the
    rotating frame, where the rotor is time-invariant: q = R(Ωt)ξ with R(π) = −I gives μ = −exp(λπ/Ω), λ the
    eigenvalues of m ξ'' + 2mΩJ ξ' + (diag(kx, ky) − mΩ²) ξ = 0."""
    import numpy as np

    m, kx, ky, W = 1.0, 4.0, 1.0, 0.7
    a = analysis(ASYMMETRIC_ROTOR)
    assert a.floquet.period == pytest.approx(math.pi / W, rel=1e-12)
    want = np.linalg.eigvals(_rotor_monodromy(m, kx, ky, W, math.pi / W))
    got = np.array(a.floquet.multipliers)
    assert sorted(got, key=lambda z: (round(z.real, 6), z.imag)) == pytest.approx(
        sorted(want, key=lambda z: (round(z.real, 6), z.imag)), abs=1e-8
    )
    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-(np.diag([kx, ky]) - m * W**2 * np.eye(2)) / m, -2 * W * J]])
    rotating = -np.exp(np.linalg.eigvals(A) * math.pi / W)
    assert sorted(got, key=lambda z: (round(z.real, 6), z.imag)) == pytest.approx(
        sorted(rotating, key=lambda z: (round(z.real, 6), z.imag)), abs=1e-8
    )


# ---- digits2: what the bounds support (the growth rate known from above, max |μ| and T to their digits) ----


def _mathieu_multipliers(a: float, q: float, period: float) -> tuple[complex, complex]:
    """The multipliers of y'' + (a + q cos(2π t/T)) y = 0 over one period T: Φ(T) by solve_ivp at rtol 1e-13."""
    import numpy as np
    from scipy.integrate import solve_ivp

    w = 2 * math.pi / period

    def rhs(t, y):
        k = a + q * math.cos(w * t)
        return [y[1], -k * y[0], y[3], -k * y[2]]

    out = solve_ivp(rhs, (0.0, period), [1.0, 0.0, 0.0, 1.0], method="DOP853", rtol=1e-13, atol=1e-15)
    phi = out.y[:, -1].reshape(2, 2).T
    mu = np.linalg.eigvals(phi)
    return complex(mu[0]), complex(mu[1])


HEAVY = """title: heavily damped parametric oscillator
coordinates: x
parameters: m = 1, c = 30, k = 225, eps = 0.1, W = 2
mass m at x
damper c rate x'
spring k*(1 + eps*cos(W*t)) stretch x
"""


def test_every_multiplier_below_its_bound_gives_the_growth_rate_only_from_above(capsys, tmp_path):
    """x'' + 30x' + 225(1 + 0.1 cos 2t)x = 0 with x = e^{-15t} y is y'' + 22.5 cos(2t) y = 0: its multipliers are
    e^{-15π} times Mathieu's (both about 1e-20, below the 1e-13 bound), so the largest real part of the exponents
    is −15 + ln max|ν|/π, and their product e^{−30π} (Liouville)."""
    import json
    from importlib import resources

    from jsonschema import validate

    from vibcalc.cli import main

    nu = _mathieu_multipliers(0.0, 22.5, math.pi)
    assert abs(nu[0] * nu[1] - 1) < 1e-10  # Liouville: y'' + k(t) y has no damping
    truth = -15 + max(math.log(abs(v)) for v in nu) / math.pi
    result = analysis(HEAVY).floquet
    assert all(abs(mu) <= e for mu, e in zip(result.multipliers, result.multiplier_errors, strict=True))
    upper = result.growth_rate_upper_bound
    assert upper is not None and truth <= upper
    assert upper < 0  # still says it decays
    path = tmp_path / "heavy.txt"
    path.write_text(HEAVY, encoding="utf-8")
    assert main(["freq", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    assert data["floquet"]["growth_rate_per_s"] is None
    assert data["floquet"]["growth_rate_upper_bound_per_s"] >= truth


def test_a_known_growth_rate_has_no_upper_bound_and_matches_mathieus():
    result = analysis(mathieu(0.25, 0.1)).floquet
    nu = _mathieu_multipliers(0.25, 0.1, 2 * math.pi)
    truth = max(math.log(abs(v)) for v in nu) / (2 * math.pi)
    assert result.growth_rate_upper_bound is None
    assert abs(result.growth_rate - truth) <= result.growth_rate_error + 1e-12


def _last_unit(text: str) -> float:
    mantissa, _, power = text.lower().partition("e")
    return 10.0 ** (int(power or 0) - len(mantissa.partition(".")[2]))


def test_the_working_prints_largest_multiplier_and_period_to_their_bounds(capsys):
    """derive --show-steps on problems/mathieu.txt (x'' + (1 + 0.1 cos 2t) x = 0): largest |μ| against Φ(T) by
    solve_ivp, every printed digit right and more than the six figures it printed whatever its bound; T = π."""
    import re
    from pathlib import Path

    from vibcalc.cli import main

    problem = Path(__file__).resolve().parent.parent / "problems" / "mathieu.txt"
    assert main(["derive", str(problem), "--show-steps", "-f", "plain"]) == 0
    out = capsys.readouterr().out
    found = re.search(r"period T = ([0-9.]+) s.*largest \|μ\| = ([0-9.]+)", out)
    assert found is not None
    period, largest = found.group(1), found.group(2)
    truth = max(abs(v) for v in _mathieu_multipliers(1.0, 0.1, math.pi))
    assert abs(float(largest) - truth) <= _last_unit(largest) / 2 + 1e-12
    assert len(largest.replace(".", "").lstrip("0")) > 6
    assert abs(float(period) - math.pi) <= _last_unit(period) / 2
    assert len(period.replace(".", "")) > 6


def _damped_on_the_circle(c: float) -> str:
    """x'' + c x' + (k + cos 2t) x = 0 with k = c²/4 + 2.5: x = e^{−ct/2} y gives y'' + (2.5 + cos 2t) y = 0,
    a stable Hill equation (between Mathieu's first two tongues), whose multipliers lie on the unit circle;
    so both of x's have |μ| = e^{−cT/2} exactly, T = π, and every exponent's real part is −c/2."""
    k = c * c / 4 + 2.5
    return HEAVY.replace("c = 30, k = 225, eps = 0.1", f"c = {c!r}, k = {k!r}, eps = {1 / k!r}")


@pytest.mark.parametrize("c", [10.0, 20.0, 25.0, 30.0])
def test_the_multipliers_bound_holds_where_the_monodromy_is_far_below_one(c):
    """‖Φ(T)‖ from 2e-6 down to 2e-15: the integration's error does not shrink with ‖Φ(T)‖ (each column of Φ
    starts at unit size; DOP853's atol is absolute), so the floor of the bound must not either. At c = 25 the
    multipliers come out as 3.8e-17 against the exact 8.8e-18, and the 100× looser run differs by only
    2.8e-17: a floor relative to ‖Φ(T)‖ (1e-13·1.5e-15) would leave a bound the truth lies outside."""
    hill = _mathieu_multipliers(2.5, 1.0, math.pi)
    assert all(abs(abs(v) - 1) < 1e-10 for v in hill)  # the Hill equation is stable: |ν| = 1
    exact = math.exp(-c * math.pi / 2)
    result = analysis(_damped_on_the_circle(c)).floquet
    assert result.period == pytest.approx(math.pi, rel=1e-12)
    for mu, error in zip(result.multipliers, result.multiplier_errors, strict=True):
        assert abs(abs(mu) - exact) <= error  # | |μ| − |μ exact| | ≤ |μ − μ exact| ≤ δμ
    if result.growth_rate_upper_bound is None:  # the exponent is known: to within its bound
        assert abs(result.growth_rate - (-c / 2)) <= result.growth_rate_error
    else:  # known only from above: and the truth is below
        assert -c / 2 <= result.growth_rate_upper_bound < 0
    if c == 10.0:  # |μ| = 1.5e-7 lies far above the floor: the exponent has its digits
        assert result.growth_rate_upper_bound is None and result.growth_rate_error < 1e-6
