"""vibcalc cycle (issue 23, point 3): limit cycles of self-excited systems against independent truths —
the published period and amplitude of van der Pol's cycle at mu = 1, solve_ivp simulations of the equations
written here by hand (the settled motion's period, extremes and its Floquet multiplier exp∮div f dt),
the averaging's amplitude 2 and the small-mu expansion omega = 1 - mu^2/16 + 17 mu^4/3072."""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vibcalc
from vibcalc.answers import self_excited_oscillation
from vibcalc.cli import main
from vibcalc.errors import PhysicsError
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
VAN_DER_POL = (PROBLEMS / "van-der-pol.txt").read_text(encoding="utf-8")
RAYLEIGH = "coordinates: x\nparameters: mu = 1\nmass 1 at x\nspring 1 stretch x\nforce mu*(x' - x'^3/3) on x\n"


def _cycle(text: str, **options):
    return self_excited_oscillation(load(text, "test"), **options).cycle


def _vdp(mu: float) -> str:
    return VAN_DER_POL.replace("mu = 1", f"mu = {mu!r}")


def _settled(rhs, y0, until: float, divergence=None):
    """The motion of y' = rhs(y) run for ``until`` from ``y0`` (long enough to settle on the cycle): the last
    full period between two maxima of x, the largest and smallest x over it, and ∫div f dt over it."""

    def turning(t, y):
        return y[1]

    turning.direction = -1.0
    out = solve_ivp(lambda t, y: rhs(y), (0, until), y0, method="DOP853", rtol=1e-12, atol=1e-13, events=turning,
                    dense_output=True)  # fmt: skip
    t1, t2 = out.t_events[0][-2], out.t_events[0][-1]
    times = np.linspace(t1, t2, 20001)
    x = out.sol(times)[0]
    integral = None
    if divergence is not None:
        values = np.array([divergence(out.sol(t)) for t in times])
        integral = float(np.sum((values[1:] + values[:-1]) / 2 * np.diff(times)))
    return t2 - t1, float(out.sol(t2)[0]), float(np.min(x)), integral


def _vdp_rhs(mu: float):
    return lambda y: [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0]]


def test_van_der_pol_mu_1_gives_the_published_period_and_amplitude():
    found = _cycle(VAN_DER_POL)
    assert found.period == pytest.approx(6.663286859, abs=5e-9)
    assert found.amplitude == pytest.approx(2.00862, abs=5e-6)
    assert found.lower == pytest.approx(-found.amplitude, abs=1e-9)  # the cycle is symmetric
    assert found.stability == "stable"


def test_van_der_pol_against_a_simulation_and_liouville():
    found = _cycle(VAN_DER_POL)
    period, top, bottom, integral = _settled(
        _vdp_rhs(1.0), [0.1, 0.0], 120.0, divergence=lambda y: 1.0 * (1 - y[0] ** 2)
    )
    assert found.period == pytest.approx(period, rel=1e-9)
    assert found.amplitude == pytest.approx(top, rel=1e-8)
    assert found.lower == pytest.approx(bottom, rel=1e-6)
    assert found.multipliers[0] == pytest.approx(1.0, abs=1e-8)
    assert found.multiplier == pytest.approx(math.exp(integral), rel=1e-5)  # det Φ(T) = exp∮ tr J dt


@pytest.mark.parametrize("mu", [0.05, 0.2])
def test_small_mu_tends_to_the_averaging_amplitude_and_the_expansion(mu):
    found = _cycle(_vdp(mu))
    # Nayfeh & Mook / Andersen & Geer: omega = 1 - mu^2/16 + 17 mu^4/3072 + O(mu^6), amplitude 2 + O(mu^2)
    assert found.omega == pytest.approx(1 - mu**2 / 16 + 17 * mu**4 / 3072, abs=2 * mu**6)
    assert abs(found.amplitude - 2) < mu**2
    ((root,),) = (found.first.roots,)
    assert root.amplitude == 2 and root.omega_value == 1.0 and root.stable


def test_unstable_node_mu_3_against_a_simulation():
    found = _cycle(_vdp(3.0))
    assert found.eigenvalues[0].imag == 0 and min(z.real for z in found.eigenvalues) > 0  # an unstable node
    period, top, _, _ = _settled(_vdp_rhs(3.0), [0.01, 0.0], 200.0)
    assert found.period == pytest.approx(period, rel=1e-9)
    assert found.amplitude == pytest.approx(top, rel=1e-8)


def test_rayleigh_has_van_der_pols_period():
    # y = x' of Rayleigh's x'' - mu(x' - x'^3/3) + x = 0 solves van der Pol's equation: the same period
    found = _cycle(RAYLEIGH)
    assert found.period == pytest.approx(6.663286859, abs=5e-9)
    period, top, bottom, _ = _settled(lambda y: [y[1], (y[1] - y[1] ** 3 / 3) - y[0]], [0.1, 0.0], 120.0)
    assert found.amplitude == pytest.approx(top, rel=1e-8) and found.lower == pytest.approx(bottom, rel=1e-6)
    # the averaging: a' = (mu a/2)(1 - (3/4)(a^2/3)) = 0 at a = 2
    assert [r.amplitude for r in found.first.roots] == [2]


def test_an_equilibrium_away_from_zero():
    text = "coordinates: x\nparameters: mu = 1\nmass 1 at x\nspring 1 stretch x - 1\nforce mu*(1 - (x - 1)^2)*x' on x\n"
    answer = self_excited_oscillation(load(text, "shifted"))
    found = answer.cycle
    assert found.equilibrium == pytest.approx(1.0)
    assert found.period == pytest.approx(6.663286859, abs=5e-9)
    assert found.amplitude == pytest.approx(2.00862, abs=5e-6)
    turning = answer.to_dict()["cycle"]["turning_points"]
    assert turning == pytest.approx([1 - 2.0086198609, 1 + 2.0086198609], abs=1e-8)


def test_the_header_of_the_bundled_problem():
    from conftest import expected_answers

    expected = expected_answers(PROBLEMS / "van-der-pol.txt")
    found = _cycle(VAN_DER_POL)
    assert found.period == pytest.approx(expected.cycle_period, abs=5e-9)
    assert found.amplitude == pytest.approx(expected.cycle_amplitude, abs=5e-6)


@pytest.mark.parametrize(
    ("text", "words", "at"),
    [
        (VAN_DER_POL.replace("mu = 1", "mu = -1"), "stable focus", "force mu*(1 - x^2)*x' on x"),
        (
            "coordinates: x\nparameters: c = 3\nmass 1 at x\nspring 1 stretch x\ndamper c rate x'\n",
            "stable node",
            "damper c rate x'",
        ),
        ("coordinates: x\nmass 1 at x\npotential x^2/2 + x^4/4\n", "centre", None),
        ((PROBLEMS / "negative-damper.txt").read_text(encoding="utf-8"), "grows without bound", None),
        ((PROBLEMS / "mathieu.txt").read_text(encoding="utf-8"), "not autonomous", "cos(W*t)"),
        ((PROBLEMS / "inverted-pendulum.txt").read_text(encoding="utf-8"), "no restoring force", "coordinates:"),
        ((PROBLEMS / "damped-two-dof.txt").read_text(encoding="utf-8"), "only one degree of freedom", None),
        (VAN_DER_POL.replace("mu = 1", "mu"), "every parameter needs a value", "parameters:"),
    ],
    ids=["stable-focus", "stable-node", "centre", "unbounded", "time", "saddle", "two-dof", "symbolic"],
)
def test_refusals_say_why(text, words, at):
    """Each refusal says why, and points at the line it is about where there is one (``at``: a piece of
    that line's text)."""
    with pytest.raises(PhysicsError) as caught:
        _cycle(text)
    message = caught.value.args[0]
    assert words in message and message.startswith("cycle: ")
    if at is None:
        assert caught.value.span is None
    else:
        assert at in text.splitlines()[caught.value.span.line - 1]


def test_cli_refusal_is_an_error_for_people(capsys):
    assert main(["cycle", str(PROBLEMS / "damped-oscillator.txt")]) == 1
    err = capsys.readouterr().err
    assert "stable focus" in err and "hint" in err and "Traceback" not in err


def test_working_shows_the_averaging():
    answer = self_excited_oscillation(load(VAN_DER_POL, "vdp"), show_steps=True)
    titles = [step.title for step in answer.steps]
    assert "Averaging (Krylov–Bogoliubov)" in titles and "Limit cycle, first approximation" in titles
    rate = answer.cycle.first.rate
    a, mu, m = (next(s for s in rate.free_symbols if s.name == n) for n in ("a", "mu", "m"))
    assert (rate - mu * a / (2 * m) * (1 - a**2 / 4)).expand() == 0  # by hand: a' = (mu a/2)(1 - a^2/4)
    assert answer.to_dict()["steps"][0]["stage"] == "cycle"


@pytest.mark.parametrize("fmt", ["table", "plain", "tsv", "markdown", "latex", "html", "json"])
def test_every_format(fmt, capsys):
    code = main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--format", fmt, "--show-steps"])
    out = capsys.readouterr().out
    assert code == 0 and "6.663286859" in out
    if fmt == "json":
        data = json.loads(out)
        assert data["command"] == "cycle" and data["cycle"]["stability"] == "stable"


def test_json_validates_and_quiet_gives_amplitude_period_omega(capsys):
    import jsonschema

    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--json", "--show-steps"]) == 0
    data = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(schema).validate(data)
    assert data["cycle"]["averaging"]["cycles"][0]["amplitude"]["expr"] == "2"
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "-q"]) == 0
    amplitude, period, omega = (float(x) for x in capsys.readouterr().out.split())
    assert period == pytest.approx(6.663286859, abs=5e-9) and omega == pytest.approx(2 * math.pi / period)


def test_plot_file(tmp_path, capsys):
    target = tmp_path / "cycle.png"
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--plot", str(target)]) == 0
    assert target.stat().st_size > 1000


def test_api():
    result = vibcalc.load(PROBLEMS / "van-der-pol.txt").cycle(set={"mu": 1})
    assert result.command == "cycle"
    assert result.cycle.period == pytest.approx(6.663286859, abs=5e-9)
    assert result.to_dict()["cycle"]["amplitude"] == pytest.approx(2.00862, abs=5e-6)


# ---- sweep: the Hopf onset (issue 23, point 3) ------------------------------------------------------


def test_sweep_names_van_der_pols_onset_a_hopf_onset_at_mu_0_omega_1(capsys):
    result = vibcalc.load(PROBLEMS / "van-der-pol.txt").sweep("mu=-1:1:0.3")
    (change,) = result.sweep.crossings
    # s^2 - mu s + 1 = 0: the pair s = mu/2 ± i√(1 − mu²/4) crosses Re s = 0 at mu = 0 with ω = 1
    assert change.kind == "unstable" and change.how == "flutter" and change.hopf
    assert abs(change.value) < 1e-9 and change.omega == pytest.approx(1.0, rel=1e-9)
    assert main(["sweep", str(PROBLEMS / "van-der-pol.txt"), "mu=-1:1:0.3"]) == 0
    out = capsys.readouterr().out
    assert "Hopf" in out and "a Hopf onset at mu = 0" in out


def test_sweep_hopf_onset_of_a_two_mass_chain_against_hand_built_matrices():
    from scipy.optimize import brentq

    text = (
        "coordinates: x1, x2\nparameters: c1 = 0.5, c2 = 0\n"
        "mass 1 at x1\nmass 1 at x2\nspring 1 stretch x1\nspring 1 stretch x2 - x1\n"
        "damper c1 rate x1'\ndamper c2 rate x2'\n"
    )
    result = vibcalc.parse(text).sweep("c2=-2:0.5:0.25")
    (change,) = result.sweep.crossings

    def pair(c2: float) -> complex:
        M, C, K = np.eye(2), np.diag([0.5, c2]), np.array([[2.0, -1.0], [-1.0, 1.0]])
        A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
        s = np.linalg.eigvals(A)
        return complex(s[np.argmax(s.real)])

    onset = brentq(lambda c: pair(c).real, -2.0, 0.0, xtol=1e-14)
    assert change.kind == "stable" and change.hopf
    assert change.value == pytest.approx(onset, abs=1e-9)
    assert change.omega == pytest.approx(abs(pair(onset).imag), rel=1e-7)


def test_sweep_undamped_flutter_is_not_a_hopf_onset():
    # Ziegler's follower-force pendulum: two frequencies meet on the imaginary axis (no damping)
    result = vibcalc.load(PROBLEMS / "ziegler-follower.txt").sweep("P0=0:40:1")
    (change,) = result.sweep.crossings
    assert change.how == "flutter" and not change.hopf and change.omega is None


# ---- the second multiplier below round-off (cyclefix): against the Liouville integral at rtol 1e-13 ------


def _vdp_liouville(mu: float) -> tuple[float, float]:
    """ln ρ = ∮ mu(1 − x²) dt over one period of van der Pol's settled cycle, and the period: solve_ivp at
    rtol 1e-13, settled from x = 2 at rest, then one period from a maximum to the next with the integral
    carried as a third state (ρ = exp of it: the nontrivial multiplier of one coordinate, the other is 1)."""

    def rhs(_t, y):
        return [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0], mu * (1 - y[0] ** 2)]

    def maximum(_t, y):
        return y[1]

    maximum.direction = -1.0
    out = solve_ivp(rhs, (0, 20 * (1.6 * mu + 2 * math.pi)), [2.0, 0.0, 0.0], method="DOP853", rtol=1e-13,
                    atol=1e-15, events=maximum)  # fmt: skip
    start = [float(out.y_events[0][-1][0]), 0.0, 0.0]
    one = solve_ivp(rhs, (0, 2 * (1.6 * mu + 2 * math.pi)), start, method="DOP853", rtol=1e-13, atol=1e-15,
                    events=maximum)  # fmt: skip
    after = next(i for i, t in enumerate(one.t_events[0]) if t > 1.0)  # not the start's own v = 0
    return float(one.y_events[0][after][2]), float(one.t_events[0][after])


def _last_digit(text: str) -> float:
    """The unit of the last digit printed in ``text`` (a number such as 6.98948e-16)."""
    mantissa, _, power = text.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(power or 0) - decimals)


@pytest.mark.parametrize("mu", [2.0, 2.5, 3.0, 5.0, 8.0])
def test_second_multiplier_below_round_off_against_the_liouville_integral(mu, capsys):
    log_rho, period = _vdp_liouville(mu)
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--set", f"mu={mu!r}", "-f", "tsv"]) == 0
    out = capsys.readouterr().out
    header, row = out.split("[cycle]\n")[1].splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    rho, exponent = cells["multiplier"], cells["exponent"]
    assert float(rho) > 0  # exp∮div f dt: never negative, never zero
    assert len(rho.lower().partition("e")[0].replace(".", "").lstrip("0")) >= 6  # digits a bound supports
    assert abs(float(rho) - math.exp(log_rho)) <= _last_digit(rho)  # every digit printed is right
    assert abs(float(exponent) - log_rho / period) <= _last_digit(exponent)
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--set", f"mu={mu!r}", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["cycle"]
    second = data["multipliers"][1]
    assert second["im"] == 0 and second["re"] == pytest.approx(math.exp(log_rho), rel=1e-8)
    assert abs(second["re"] - math.exp(log_rho)) <= 2 * data["multiplier_error"]  # the bound holds
    assert data["exponent_per_s"] == pytest.approx(log_rho / period, rel=1e-9)
    assert abs(data["exponent_per_s"] - log_rho / period) <= 2 * data["exponent_error_per_s"]
    assert data["stability"] == "stable"


@pytest.mark.parametrize("mu", [1.0, 5.0])
def test_the_period_is_printed_to_the_digits_its_bound_supports(mu, capsys):
    """T in the table and in the note against one period of the settled cycle by solve_ivp at rtol 1e-13: every
    digit printed right (before, the note printed 10 figures and the table 10 whatever the bound)."""
    import re

    _, period = _vdp_liouville(mu)
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--set", f"mu={mu!r}", "-f", "tsv"]) == 0
    out = capsys.readouterr().out
    header, row = out.split("[cycle]\n")[1].splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    assert main(["cycle", str(PROBLEMS / "van-der-pol.txt"), "--set", f"mu={mu!r}", "-f", "plain"]) == 0
    noted = re.search(r"the limit cycle: .*T = ([0-9.]+) s", capsys.readouterr().out)
    assert noted is not None
    for text in (cells["period_s"], noted.group(1)):
        assert abs(float(text) - period) <= _last_digit(text) / 2 + 1e-12
        assert len(text.replace(".", "")) >= 6
    omega = cells["omega_rad_s"]
    assert abs(float(omega) - 2 * math.pi / period) <= _last_digit(omega) / 2 + 1e-12


CIRCLE = """title: a self-excited oscillator whose cycle is the unit circle
coordinates: x
parameters: eps = 1
mass 1 at x
spring 1 stretch x
force eps*(1 - x^2 - x'^2)*x' on x
"""


def _circle_file(tmp_path, eps: float) -> str:
    """x'' + x = eps(1 − x² − x'²)x': x = cos t is its cycle exactly (x² + x'² = 1 makes the force vanish), so
    A = 1, T = 2π, and ∮div f dt = ∮eps(1 − x² − 3x'²) dt = −2π·eps along it (Liouville)."""
    path = tmp_path / "circle.txt"
    path.write_text(CIRCLE.replace("eps = 1", f"eps = {eps!r}"), encoding="utf-8")
    return str(path)


def test_a_multiplier_that_underflows_is_null_and_its_logarithm_exact(tmp_path, capsys):
    """eps = 120: ρ = e^{−240π} ≈ 1e-328 underflows a float; ln ρ and ln ρ/T = −eps still print."""
    path = _circle_file(tmp_path, 120.0)
    assert main(["cycle", path, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["cycle"]
    assert data["multipliers"][1]["re"] is None and data["multipliers"][1]["modulus"] is None
    assert data["liouville_multiplier"] is None and data["multiplier_error"] is None
    assert abs(data["log_multiplier"] - (-240 * math.pi)) <= 2 * data["log_multiplier_error"] + 1e-9
    assert data["exponent_per_s"] == pytest.approx(-120.0, rel=1e-9)
    assert data["stability"] == "stable"
    assert main(["cycle", path, "-f", "tsv"]) == 0
    header, row = capsys.readouterr().out.split("[cycle]\n")[1].splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    assert cells["multiplier"] == "-"  # no digit of ρ survives the underflow
    assert abs(float(cells["exponent"]) + 120) <= _last_digit(cells["exponent"]) / 2
    assert abs(float(cells["amplitude"]) - 1) <= _last_digit(cells["amplitude"]) / 2


def test_a_weakly_attracting_cycle_prints_only_the_amplitudes_sure_digits(tmp_path, capsys):
    """eps = 1e-6: P(A) − A is flat near A = 1, so the fixed point is known to about 4e-7 only (it printed
    0.9999997099, ten figures of which four are wrong); every digit printed now is right, and the bound holds."""
    path = _circle_file(tmp_path, 1e-6)
    assert main(["cycle", path, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["cycle"]
    assert abs(data["amplitude"] - 1) <= data["amplitude_error"]
    assert abs(data["lower"] + 1) <= data["amplitude_error"]
    assert main(["cycle", path, "-f", "tsv"]) == 0
    header, row = capsys.readouterr().out.split("[cycle]\n")[1].splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    for key, exact in (("amplitude", 1.0), ("lower", -1.0), ("upper", 1.0), ("period_s", 2 * math.pi)):
        assert abs(float(cells[key]) - exact) <= _last_digit(cells[key]) / 2, (key, cells[key])
    assert abs(float(cells["exponent"]) + 1e-6) <= _last_digit(cells["exponent"]) / 2


SHIFTED = CIRCLE.replace("spring 1 stretch x", "spring 1 stretch x - 1").replace("(1 - x^2", "(1 - (x - 1)^2")


def test_a_turning_point_at_zero_that_the_bound_covers_is_printed_as_no_sure_digit(tmp_path, capsys):
    """The circle about x = 1, eps = 1e-6: the cycle is x = 1 + cos t exactly, so x₋ = 0. The fixed point is
    known to about 4e-7 only, so x₋ comes out as 3e-7 ± 4e-7: not even its first digit is sure, and the
    table prints "-" (no sure digit), while A = 1 and x₊ = 2 keep the digits their bound supports."""
    path = tmp_path / "shifted.txt"
    path.write_text(SHIFTED.replace("eps = 1", "eps = 1e-06"), encoding="utf-8")
    assert main(["cycle", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["cycle"]
    lower = data["equilibrium"] + data["lower"]
    assert abs(lower - 0.0) <= data["amplitude_error"]  # the bound holds at the truth, 0
    assert abs(lower) < data["amplitude_error"]  # and it covers the number itself: no digit of it is sure
    assert main(["cycle", str(path), "-f", "tsv"]) == 0
    header, row = capsys.readouterr().out.split("[cycle]\n")[1].splitlines()[:2]
    cells = dict(zip(header.split("\t"), row.split("\t")))
    assert cells["lower"] == "-"
    for key, exact in (("amplitude", 1.0), ("upper", 2.0), ("period_s", 2 * math.pi)):
        assert abs(float(cells[key]) - exact) <= _last_digit(cells[key]) / 2, (key, cells[key])


def test_quiet_prints_only_the_digits_the_bounds_support(tmp_path, capsys):
    """-q of the weakly attracting circle (A = 1, T = 2π, ω = 1 exactly): it printed A = 0.999999709932, twelve
    figures of which the last six are wrong; each line now to the digits its bound supports, as the table."""
    path = _circle_file(tmp_path, 1e-6)
    assert main(["cycle", path, "-q"]) == 0
    lines = capsys.readouterr().out.split()
    assert len(lines) == 3
    for text, exact in zip(lines, (1.0, 2 * math.pi, 1.0), strict=True):
        assert abs(float(text) - exact) <= _last_digit(text) / 2, (text, exact)
    assert len(lines[1].replace(".", "")) >= 9  # T's bound is tight: its digits stay


def _shot(mu: float) -> tuple[float, float]:
    """The cycle by shooting, written here: released from rest at x = A, the next maximum P(A) (DOP853, rtol
    1e-13); A = P(A) by Brent's method; T the time of that turn."""
    from scipy.optimize import brentq

    def turn(amplitude: float) -> tuple[float, float]:
        def maximum(t, y):
            return y[1] if t > 1.0 else -1.0

        maximum.direction = -1.0
        out = solve_ivp(lambda t, y: _vdp_rhs(mu)(y), (0, 20.0), [amplitude, 0.0], method="DOP853", rtol=1e-13,
                        atol=1e-14, events=maximum)  # fmt: skip
        return float(out.y_events[0][0][0]), float(out.t_events[0][0])

    amplitude = brentq(lambda a: turn(a)[0] - a, 1.9, 2.1, xtol=1e-15, rtol=1e-15)
    return amplitude, turn(amplitude)[1]


@pytest.mark.parametrize("mu", [1.0, 0.1])
def test_quiet_prints_the_digits_the_bounds_support_each_right(mu, tmp_path, capsys):
    """-q's A, T and ω, each right against a shooting written here, and A with no digit past what its JSON
    bound supports (A ± bound share every digit printed: -q printed the double's 12 whatever the bound)."""
    path = tmp_path / "vdp.txt"
    path.write_text(_vdp(mu))
    assert main(["cycle", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["cycle"]
    assert main(["cycle", str(path), "-q"]) == 0
    lines = capsys.readouterr().out.split()
    amplitude, period = _shot(mu)
    for text, truth in zip(lines, (amplitude, period, 2 * math.pi / period), strict=True):
        digits = len(text.replace(".", "").lstrip("0"))
        assert digits >= 6, text
        unit = 10.0 ** (math.floor(math.log10(abs(truth))) - digits + 1)
        assert abs(float(text) - truth) <= unit, (text, truth)
    value, error = data["amplitude"], data["amplitude_error"]
    digits = len(lines[0].replace(".", "").lstrip("0"))
    assert f"{value - error:.{digits}g}" == f"{value + error:.{digits}g}", (lines[0], value, error)
