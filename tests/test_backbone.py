"""vibcalc backbone (issue 23, point 1) and verify --amplitude on the backbone (point 5), against
independent truths: the pendulum's elliptic integral, periods measured on solve_ivp simulations of the
equation of motion written here by hand, Nayfeh & Mook's first correction."""

from __future__ import annotations

import json
import math
from pathlib import Path

import mpmath
import pytest
from scipy.integrate import solve_ivp
from scipy.special import ellipk

import vibcalc
from vibcalc.answers import backbone_curve
from vibcalc.cli import main
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
PENDULUM = (PROBLEMS / "simple-pendulum.txt").read_text(encoding="utf-8")
QUADRATIC = "coordinates: x\nparameters: m = 1, k = 1, a2 = 0.3\nmass m at x\npotential k*x^2/2 + a2*x^3/3\n"
VARIABLE_MASS = "coordinates: x\nparameters: m = 1, k = 1, b = 0.5\nkinetic m*(1 + b*x^2)*x'^2/2\npotential k*x^2/2\n"


def _answer(text: str, **options):
    return backbone_curve(load(text, "test"), **options).backbone


def _pendulum_ratio(theta0: float) -> float:
    """T/T₀ = 2K(m)/π, m = sin²(θ₀/2) (scipy's ellipk takes the parameter m)."""
    return 2 * ellipk(math.sin(theta0 / 2) ** 2) / math.pi


def _simulated_period(mass, dmass, force, amplitude: float, guess: float) -> float:
    """The period of M(x)x'' + ½M'(x)x'² = F(x) released from rest at ``amplitude``, measured on solve_ivp:
    the time of the second return to a velocity of zero from the same side (events)."""

    def rhs(t, y):
        x, v = y
        return [v, (force(x) - 0.5 * dmass(x) * v * v) / mass(x)]

    def turning(t, y):
        return y[1]

    turning.direction = -1.0 if amplitude > 0 else 1.0  # the velocity crosses 0 at the release side's turning
    solution = solve_ivp(rhs, (0, 3.5 * guess), [amplitude, 0.0], rtol=1e-12, atol=1e-14, events=turning)
    times = [t for t in solution.t_events[0] if t > 0.1 * guess]
    return float(times[1] - times[0])


def test_pendulum_at_half_pi_gives_the_elliptic_integral():
    found = _answer(PENDULUM.replace("g = 9.81", "g = 1"), amplitude=math.pi / 2)
    point = found.points[0]
    assert point.period * found.omega0 / (2 * math.pi) == pytest.approx(1.18034060, abs=5e-9)
    assert point.period * found.omega0 / (2 * math.pi) == pytest.approx(_pendulum_ratio(math.pi / 2), rel=1e-11)
    assert point.omega == pytest.approx(0.847213085, abs=5e-10)
    assert (point.lower, point.upper) == pytest.approx((-math.pi / 2, math.pi / 2), abs=1e-12)


def test_pendulum_table_follows_the_elliptic_integral_and_the_first_correction():
    found = _answer(PENDULUM)
    omega0 = math.sqrt(9.81)
    assert found.omega0 == pytest.approx(omega0, rel=1e-12)
    # ω ≈ ω₀(1 − θ₀²/16): Landau & Lifshitz (28.13) with sin θ ≈ θ − θ³/6, so α = 0, β = −ω₀²/6
    assert str(found.correction) == "-A**2/16"
    assert len(found.points) == 10 and found.points[-1].amplitude < math.pi
    for p in found.points:
        assert 2 * math.pi / (p.omega * _pendulum_ratio(p.amplitude)) == pytest.approx(2 * math.pi / omega0, rel=1e-11)
        assert p.omega_first == pytest.approx(omega0 * (1 - p.amplitude**2 / 16), rel=1e-12)
    assert found.limit == pytest.approx(math.pi, rel=1e-12)


def test_small_amplitude_slope_is_the_lindstedt_correction():
    # (ω/ω₀ − 1)/A² → c as A → 0, on the exact curve: pendulum (c = −1/16), quadratic (asymmetric)
    for text, c in ((PENDULUM, -1 / 16), (QUADRATIC, -5 * 0.3**2 / 12)):
        for a in (1e-2, -1e-2):
            found = _answer(text, amplitude=a)
            slope = (found.points[0].omega / found.omega0 - 1) / a**2
            assert slope == pytest.approx(c, rel=2e-2, abs=1e-6)


def test_quadratic_nonlinearity_first_correction_is_nayfeh_and_mook():
    """x'' + ω₀²x + a₂x² + a₃x³ = 0: ω ≈ ω₀[1 + (9a₃ω₀² − 10a₂²)/(24ω₀⁴) A²], as printed in Nayfeh & Mook,
    Nonlinear Oscillations (Wiley 1979), ch. 2 (conservative single-degree-of-freedom systems), §2.3 (the
    Lindstedt–Poincaré method), and in Landau & Lifshitz, Mechanics (3rd ed. 1976), §28 "Anharmonic
    oscillations", eq. (28.13): ẍ + ω₀²x = −αx² − βx³ has ω = ω₀ + (3β/(8ω₀) − 5α²/(12ω₀³)) a². Both are
    written below from the books (the section numbers from the editions named), the second in its own
    variables, and must be the same closed form as vibcalc's."""
    import sympy as sp

    text = "coordinates: x\nparameters: m, k, a2, a3\nmass m at x\npotential k*x^2/2 + a2*x^3/3 + a3*x^4/4\n"
    found = _answer(text)
    m, k, a2, a3, A = sp.symbols("m k a2 a3 A", positive=True)
    w0sq = k / m
    expected = (9 * (a3 / m) * w0sq - 10 * (a2 / m) ** 2) / (24 * w0sq**2) * A**2
    got = found.correction.subs({sp.Symbol(n): s for n, s in zip(("m", "k", "a2", "a3", "A"), (m, k, a2, a3, A))})
    assert sp.simplify(got - expected) == 0
    alpha, beta, w0 = a2 / m, a3 / m, sp.sqrt(k / m)  # Landau & Lifshitz (28.13), per unit mass
    landau = (3 * beta / (8 * w0) - 5 * alpha**2 / (12 * w0**3)) * A**2 / w0  # ω/ω₀ − 1
    assert sp.simplify(got - landau) == 0
    assert found.points == ()  # no values: the closed form only


@pytest.mark.parametrize("amplitude", [0.5, -0.5, 1.5, -2.0])
def test_quadratic_nonlinearity_against_a_simulation(amplitude):
    found = _answer(QUADRATIC, amplitude=amplitude)
    simulated = _simulated_period(lambda x: 1.0, lambda x: 0.0, lambda x: -(x + 0.3 * x * x), amplitude, 2 * math.pi)
    assert found.points[0].period == pytest.approx(simulated, rel=1e-9)
    if amplitude > 0:
        assert found.points[0].lower < -amplitude  # stiffer on the release side: farther on the other


@pytest.mark.parametrize(("name", "k3"), [("duffing-hardening", 1.0), ("duffing-softening", -0.1)])
def test_bundled_duffing_against_a_simulation_and_the_header(name, k3):
    from conftest import agree, expected_answers

    path = PROBLEMS / f"{name}.txt"
    expected = expected_answers(path)
    found = _answer(path.read_text(encoding="utf-8"), amplitude=1.0)
    problem = load(path.read_text(encoding="utf-8"), path.name)
    assert agree(found.correction.subs("A", 1), expected.backbone_correction, problem.values)
    ((amplitude, omega),) = expected.backbone_omegas
    assert amplitude == 1.0 and found.points[0].omega == pytest.approx(omega, abs=5e-9)
    for a in (0.3, 1.0, 2.0):
        period = _answer(path.read_text(encoding="utf-8"), amplitude=a).points[0].period
        simulated = _simulated_period(lambda x: 1.0, lambda x: 0.0, lambda x: -(x + k3 * x**3), a, 2 * math.pi)
        assert period == pytest.approx(simulated, rel=1e-9)
        assert (2 * math.pi / period > 1) == (k3 > 0)  # hardening rises, softening falls


def test_position_dependent_mass_against_a_simulation_and_its_slope():
    found = _answer(VARIABLE_MASS, amplitude=0.8)
    simulated = _simulated_period(lambda x: 1 + 0.5 * x * x, lambda x: x, lambda x: -x, 0.8, 2 * math.pi)
    assert found.points[0].period == pytest.approx(simulated, rel=1e-9)
    assert str(found.correction) == "-A**2*b/4"  # by hand: the secular terms of (1 + bx²)x'' + bxx'² + x = 0
    c = float(found.correction.subs({s: {"A": 1, "b": 0.5}[s.name] for s in found.correction.free_symbols}))
    small = _answer(VARIABLE_MASS, amplitude=1e-2).points[0]
    assert (small.omega - 1) / 1e-4 == pytest.approx(c, rel=1e-3)


def test_pendulum_past_and_on_the_separatrix_is_refused():
    with pytest.raises(PhysicsError, match=r"does not oscillate: past the separatrix at θ = π"):
        _answer(PENDULUM, amplitude=3.5)
    with pytest.raises(PhysicsError, match=r"on the separatrix at θ = π"):
        _answer(PENDULUM, amplitude=math.pi)
    with pytest.raises(PhysicsError, match=r"past the separatrix at θ = −π"):
        _answer(PENDULUM, amplitude=-3.5)


def test_energy_above_the_barrier_on_the_other_side_is_not_periodic():
    # W = x²/2 + 0.1x³: the barrier at x = −1/0.3 holds 1/(6·0.09) = 1.852; released at x = 2, E = 2.8
    with pytest.raises(PhysicsError, match=r"not periodic at this amplitude.*barrier at x = -3\.33333"):
        _answer(QUADRATIC, amplitude=2.0)
    with pytest.raises(PhysicsError, match=r"past the separatrix at x = -3\.33333"):
        _answer(QUADRATIC, amplitude=-3.5)


def test_no_restoring_force_and_damping_are_refused():
    with pytest.raises(PhysicsError, match="no restoring force") as caught:
        _answer("coordinates: x\nparameters: m = 1\nmass m at x\n", amplitude=1.0)
    assert (caught.value.span.line, caught.value.span.col) == (1, 14)  # at the coordinate x
    with pytest.raises(PhysicsError, match="no restoring force"):  # a pure cubic spring: ω₀ = 0
        _answer("coordinates: x\nparameters: m = 1\nmass m at x\npotential x^4/4\n", amplitude=1.0)
    damped = (PROBLEMS / "damped-oscillator.txt").read_text(encoding="utf-8")
    with pytest.raises(PhysicsError, match="damped") as caught:
        _answer(damped)
    assert damped.splitlines()[caught.value.span.line - 1] == "damper c rate x'"  # the line, with its caret
    assert "^^^^" in caught.value.format()
    # several degrees of freedom are no longer refused: the nonlinear normal modes (tests/test_nnm.py); at a
    # small amplitude the double pendulum's tend to the linear ω² = (2 ∓ √2) g/l
    found = _answer((PROBLEMS / "double-pendulum.txt").read_text(encoding="utf-8"), amplitude="theta1=0.0001")
    linear = [math.sqrt((2 - math.sqrt(2)) * 9.81), math.sqrt((2 + math.sqrt(2)) * 9.81)]
    assert [md.points[0].omega for md in found.modes] == pytest.approx(linear, rel=1e-7)  # the correction ~ A²


def test_refusals_point_at_the_line_they_are_about():
    """A time-dependent spring, a force depending on the velocity, a symbolic parameter of the normal modes
    and a coordinate that does not oscillate: each refusal's span is that statement's line."""
    cases = [
        ((PROBLEMS / "mathieu.txt").read_text(encoding="utf-8"), {}, "depends on time", "spring k*(1 + eps*cos"),
        ((PROBLEMS / "van-der-pol.txt").read_text(encoding="utf-8"), {}, "depends on the velocity", "force mu*"),
        (
            (PROBLEMS / "nnm-two-dof.txt").read_text(encoding="utf-8").replace("knl = 0.5", "knl"),
            {},
            "needs a value",
            "parameters:",
        ),
        ("coordinates: x, y\nmass 1 at x\nmass 1 at y\npotential x^2/2 + x^4/4\n", {}, "oscillation", "coordinates"),
    ]
    for text, options, words, at in cases:
        with pytest.raises(PhysicsError, match=words) as caught:
            _answer(text, **options)
        assert caught.value.span is not None, words
        assert at in text.splitlines()[caught.value.span.line - 1], words


def test_a_forced_damped_file_points_at_the_force_not_the_damper():
    """Damped and forced: the time refusal comes first, so its caret is on the force (the statement that
    brings t in), not on the damper before it, whose x' is a rate, not time."""
    text = (
        "coordinates: x\nparameters: m = 2, k = 8, k3 = 3, c = 0.4, F0 = 1, w = 1.5\nmass m at x\n"
        "potential k*x^2/2 + k3*x^4/4\ndamper c rate x'\nforce F0*cos(w*t) on x\n"
    )
    with pytest.raises(PhysicsError, match="depends on time") as caught:
        _answer(text)
    assert (caught.value.span.line, caught.value.span.col) == (6, 1)
    assert text.splitlines()[5] == "force F0*cos(w*t) on x"


def test_amplitude_option_names_the_coordinate():
    assert _answer(PENDULUM, amplitude="theta=1").points[0].amplitude == 1.0
    assert _answer(PENDULUM, amplitude={"theta": -1.0}).points[0].amplitude == -1.0
    with pytest.raises(UsageError, match="not the coordinate"):
        _answer(PENDULUM, amplitude="x=1")
    with pytest.raises(UsageError, match="other than 0"):
        _answer(PENDULUM, amplitude=0.0)


def test_working_shows_the_lindstedt_steps():
    answer = backbone_curve(load(PENDULUM, "p"), amplitude=1.0, show_steps=True)
    titles = [step.title for step in answer.steps]
    assert "Lindstedt–Poincaré expansion" in titles and "Secular term removed (order ε³)" in titles
    assert answer.to_dict()["steps"][0]["stage"] == "backbone"


@pytest.mark.parametrize("fmt", ["table", "plain", "tsv", "markdown", "latex", "json"])
def test_every_format(fmt, capsys):
    code = main(["backbone", str(PROBLEMS / "duffing-hardening.txt"), "--format", fmt, "--show-steps"])
    out = capsys.readouterr().out
    assert code == 0 and out
    if fmt == "json":
        data = json.loads(out)
        assert data["command"] == "backbone" and len(data["backbone"]["points"]) == 10


def test_json_validates_and_quiet_gives_the_frequencies(capsys):
    from importlib import resources

    import jsonschema

    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    assert main(["backbone", str(PROBLEMS / "simple-pendulum.txt"), "--json", "--points", "4"]) == 0
    data = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator(schema).validate(data)
    assert main(["backbone", str(PROBLEMS / "simple-pendulum.txt"), "--amplitude", "theta=1", "-q"]) == 0
    ratio = _pendulum_ratio(1.0)
    assert float(capsys.readouterr().out) == pytest.approx(math.sqrt(9.81) / ratio, rel=1e-11)


def test_cli_refusal_is_an_error_for_people(capsys):
    assert main(["backbone", str(PROBLEMS / "simple-pendulum.txt"), "--amplitude", "theta=4"]) == 1
    err = capsys.readouterr().err
    assert "past the separatrix at θ = π" in err and "Traceback" not in err


def test_plot_file(tmp_path, capsys):
    target = tmp_path / "backbone.png"
    assert main(["backbone", str(PROBLEMS / "duffing-softening.txt"), "--plot", str(target)]) == 0
    assert target.stat().st_size > 1000


def test_api():
    result = vibcalc.load(PROBLEMS / "simple-pendulum.txt").backbone(amplitude={"theta": math.pi / 2}, set={"g": 1})
    assert result.command == "backbone"
    assert result.backbone.points[0].omega == pytest.approx(0.847213085, abs=5e-10)
    assert result.to_dict()["backbone"]["points"][0]["period_ratio"] == pytest.approx(1.18034060, abs=5e-9)


def test_verify_large_amplitude_pendulum_passes_on_the_backbone():
    result = vibcalc.load(PROBLEMS / "simple-pendulum.txt").verify(amplitude=1.0)
    assert result.passed
    check = result.answer.checks[0]
    assert check.predicted == pytest.approx(math.sqrt(9.81) / _pendulum_ratio(1.0), rel=1e-11)
    assert any("backbone" in note for note in result.notes)


def test_verify_can_still_fail(monkeypatch):
    import vibcalc.analysis.backbone as backbone

    right = backbone.backbone_frequency
    monkeypatch.setattr(backbone, "backbone_frequency", lambda analysis, a: 1.01 * right(analysis, a))
    result = vibcalc.load(PROBLEMS / "simple-pendulum.txt").verify(amplitude=1.0)
    assert result.passed is False
    assert result.answer.checks[0].error == pytest.approx(0.01 / 1.01, rel=1e-6)


@pytest.mark.parametrize("amplitude", [1e-3, -1e-3, 1e-5, 2.5e-7])
def test_far_equilibrium_small_amplitude_turning_point_at_round_off(amplitude):
    """Fuzz input 6602 (issue 27's long run): a linear spring whose equilibrium is at β = 9.81, at a
    small amplitude. The sampled mirror point 9.809000000000001 is the turning point to the round-off
    of positions near 9.81 (W' there times an ulp of β, far above 1e-12 of the energy), and the root
    bracket then had one sign: an internal error. T = ½·10·(β'² + β'²), V = ½·4·(β − 9.81)²: a linear
    oscillator, ω = √(4/20) at every amplitude, turning points 9.81 ∓ A."""
    text = "coordinates: beta\nparameters: m1 = 10\nmass m1 at (beta, beta)\nspring 4 stretch beta - (9.81)\n"
    point = _answer(text, amplitude=amplitude).points[0]
    assert point.omega == pytest.approx(math.sqrt(4 / 20), rel=1e-9)
    assert (point.lower, point.upper) == pytest.approx((9.81 - abs(amplitude), 9.81 + abs(amplitude)), abs=1e-12)


def _elliptic_omega(amplitude: str) -> mpmath.mpf:
    """ω = ω₀π/(2K(sin²(A/2))) of the pendulum (g = 9.81, l = 1), at the decimal amplitude, in mpmath."""
    with mpmath.workdps(40):
        a = mpmath.mpf(amplitude)
        return mpmath.sqrt(mpmath.mpf("9.81")) * mpmath.pi / (2 * mpmath.ellipk(mpmath.sin(a / 2) ** 2))


def _digits_right(printed: str, truth: mpmath.mpf) -> int:
    """The printed number's significant digits, each checked: |printed − truth| within half its last unit."""
    mantissa = printed.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    value = mpmath.mpf(printed)
    unit = mpmath.mpf(10) ** (mpmath.floor(mpmath.log10(abs(value))) - len(mantissa) + 1)
    assert abs(value - truth) <= unit / 2, f"{printed} against {mpmath.nstr(truth, 15)}"
    return len(mantissa)


@pytest.mark.parametrize(("amplitude", "least"), [("3.141", 9), ("3.14159", 7), ("3.141592", 6), ("3.1415926", 5)])
def test_near_the_separatrix_every_printed_digit_is_the_elliptic_integrals(amplitude, least, capsys):
    # the energy gap near the top is a difference of nearly equal energies: at 3.14159 the lower turning
    # point was off by 6e-11 and ω by 7e-7 relative; shown now to the digits its error bound supports
    code = main(["backbone", str(PROBLEMS / "simple-pendulum.txt"), "--amplitude", f"theta={amplitude}", "-q"])
    out, err = capsys.readouterr()
    if code == 1:  # a refusal must say why truthfully: the quadrature, not an energy above the barrier
        assert float(amplitude) > 3.1415 and "too near the separatrix" in err and not out
        return
    assert code == 0
    assert _digits_right(out.strip(), _elliptic_omega(amplitude)) >= least


def test_near_the_separatrix_the_turning_points_are_symmetric_and_no_barrier_is_claimed():
    found = _answer(PENDULUM, amplitude=3.14159).points[0]
    assert found.lower == -3.14159 and found.upper == 3.14159  # W(−A) = W(A): the same float
    assert found.error > 0 and abs(found.omega - float(_elliptic_omega("3.14159"))) <= found.error
    with pytest.raises(PhysicsError) as refused:  # E below the barrier at −π by 6e-17 of 19.62: no false claim
        _answer(PENDULUM, amplitude=3.14159265)
    assert "above the barrier" not in str(refused.value)


def test_default_table_reaches_a_round_number_below_nine_tenths_of_the_separatrix():
    found = _answer(PENDULUM)
    assert found.points[-1].amplitude == 2.5 <= 0.9 * math.pi < 3


def _softening_omega(amplitude: str, split: float) -> mpmath.mpf:
    """ω of x'' + x − 0.1x³ = 0 released at rest at A, by the period integral T = 4∫₀^A dx/√(2(V(A) − V(x)))
    with x = A sin θ (V(A) − V(x) = (A² − x²)(1/2 − k₃(A² + x²)/4)), mpmath's tanh-sinh at 40 digits, the
    interval split at ``split``·π/2 (the integrand peaks at θ = π/2 near the separatrix √10)."""
    with mpmath.workdps(40):
        A, k3 = mpmath.mpf(amplitude), mpmath.mpf("0.1")

        def integrand(theta):
            return 1 / mpmath.sqrt(1 - k3 * (A**2 + (A * mpmath.sin(theta)) ** 2) / 2)

        half = mpmath.pi / 2
        T = 4 * mpmath.quad(integrand, [0, split * half, (1 + split) / 2 * half, half])
        return 2 * mpmath.pi / T


def test_softening_spring_near_its_separatrix_every_printed_digit_is_the_period_integrals(capsys):
    # duffing-softening at A = 3.162277, 6.6e-7 below the separatrix √10: printed 0.132478176, never checked
    truth = _softening_omega("3.162277", 0.9)
    assert abs(truth - _softening_omega("3.162277", 0.99)) < mpmath.mpf(10) ** -25  # the quadrature agrees
    code = main(["backbone", str(PROBLEMS / "duffing-softening.txt"), "--amplitude", "x=3.162277", "-q"])
    out, _ = capsys.readouterr()
    assert code == 0
    assert _digits_right(out.strip(), truth) >= 8


def _duffing_omega(amplitude: str) -> mpmath.mpf:
    """ω of x'' + x + x³ = 0 released at rest at A: T = 4K(m)/√(1 + A²), m = A²/(2(1 + A²)) (the cn solution),
    mpmath at 30 digits."""
    with mpmath.workdps(30):
        a2 = mpmath.mpf(amplitude) ** 2
        return 2 * mpmath.pi * mpmath.sqrt(1 + a2) / (4 * mpmath.ellipk(a2 / (2 * (1 + a2))))


def test_every_number_of_the_duffing_table_is_the_elliptic_integrals(capsys):
    """Each cell of the plain table (the exact ω, ω/ω₀, T/T₀, the first correction ω₀(1 + 3A²/8) and its
    relative error) against the cn solution's period: every printed digit right."""
    assert main(["backbone", str(PROBLEMS / "duffing-hardening.txt"), "--up-to", "2", "--points", "4"]) == 0
    lines = capsys.readouterr().out.splitlines()
    rows = lines[lines.index(next(x for x in lines if x.startswith("# backbone amplitude"))) + 1 :][:4]
    for row, amplitude in zip(rows, ("0.5", "1", "1.5", "2"), strict=True):
        cells = row.split()
        omega = _duffing_omega(amplitude)
        first = 1 + 3 * mpmath.mpf(amplitude) ** 2 / 8
        assert cells[:3] == [amplitude, f"-{amplitude}", amplitude]
        truths = (omega, omega, 1 / omega, first, abs(first - omega) / omega)
        digits = [_digits_right(text, truth) for text, truth in zip(cells[3:], truths, strict=True)]
        assert min(digits[:3]) >= 9 and digits[4] >= 9  # the first correction is exact: 1.375 has 4
