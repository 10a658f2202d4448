"""vibcalc response --nonlinear (issue 23, point 2) against independent truths: the first-harmonic
frequency-amplitude relation of the forced Duffing oscillator (solved here with numpy), the linear response
(k3 = 0), and solve_ivp simulations of the equations of motion written here by hand, swept up and down
through the folds (the jumps happen where the folds are)."""

from __future__ import annotations

import json
import math
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from reference import duffing
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

import vibcalc
from vibcalc.answers import forced_response, nonlinear_forced_response
from vibcalc.cli import main
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
HARDENING = (PROBLEMS / "duffing-forced-hardening.txt").read_text(encoding="utf-8")
SOFTENING = (PROBLEMS / "duffing-forced-softening.txt").read_text(encoding="utf-8")
CHAIN = (PROBLEMS / "duffing-chain.txt").read_text(encoding="utf-8")
# the files' parameters (m, k, k3, c, F0), the softening spring's k3 with its sign
HARD = (1.0, 1.0, 1.0, 0.1, 0.5)
SOFT = (1.0, 1.0, -0.1, 0.05, 0.1)


def _curve(text: str, **options):
    return nonlinear_forced_response(load(text, "test"), **options).nonlinear


def _duffing_omegas(A: float, m: float, k: float, k3: float, c: float, F: float) -> list[float]:
    """The ω > 0 at which the first-harmonic relation [(k/m − ω² + ¾k₃A²/m)² + (cω/m)²]A² = (F/m)² holds
    for the amplitude A: the roots of a quadratic in ω²."""
    p = k / m + 0.75 * k3 * A * A / m
    roots = np.roots([1.0, -(2 * p - (c / m) ** 2), p * p - (F / m) ** 2 / (A * A)])
    return sorted(math.sqrt(r.real) for r in roots if abs(r.imag) < 1e-12 and r.real > 0)


def _closed_form_folds(m, k, k3, c, F, top: float) -> list[float]:
    """The folds of the first-harmonic curve: the local extremes of ω(A) on its two branches (bounded Brent
    between the extremes a fine grid of A brackets)."""
    out = []
    grid = np.linspace(1e-3, top, 4001)
    for which in (0, 1):

        def omega(A: float, which: int = which) -> float:
            ws = _duffing_omegas(A, m, k, k3, c, F)
            return ws[which] if len(ws) == 2 else math.nan

        values = np.array([omega(a) for a in grid])
        for j in range(1, len(grid) - 1):
            a, b, d = values[j - 1], values[j], values[j + 1]
            if np.isfinite([a, b, d]).all() and (b - a) * (d - b) < 0:
                sign = -1.0 if b > a else 1.0
                found = minimize_scalar(
                    lambda A, s=sign, w=which: s * omega(A, w),
                    bounds=(grid[j - 1], grid[j + 1]),
                    method="bounded",
                    options={"xatol": 1e-12},
                )
                out.append(omega(found.x))
    return sorted(out)


# ---- the first-harmonic closed form ----------------------------------------------------------


@pytest.mark.parametrize(("text", "params"), [(HARDENING, HARD), (SOFTENING, SOFT)], ids=["hardening", "softening"])
def test_one_harmonic_is_the_classic_frequency_amplitude_relation(text, params):
    m, k, k3, c, F = params
    curve = _curve(text, harmonics=1, points=120)
    for w, A in zip(curve.omega, curve.amplitude[0]):
        left = ((k / m - w * w + 0.75 * k3 * A * A / m) ** 2 + (c * w / m) ** 2) * A * A
        assert left == pytest.approx((F / m) ** 2, rel=1e-9)
    expected = _closed_form_folds(m, k, k3, c, F, top=3.0)
    found = sorted(f.omega for f in curve.folds)
    assert len(found) == len(expected) >= 1
    assert found == pytest.approx(expected, rel=1e-8)


def test_the_hardening_folds_are_the_headers_and_the_middle_branch_is_unstable():
    curve = _curve(HARDENING)
    up, down = sorted(curve.folds, key=lambda f: -f.omega)
    assert (up.sweep, down.sweep) == ("up", "down")
    # against the periodic response's exact folds (shooting, tests/reference/duffing.py): five harmonics are
    # 7e-8 off at the upper fold (measured) and 3e-11 at the lower
    exact_down, exact_up = duffing.periodic_folds(*HARD)
    assert up.omega == pytest.approx(exact_up, abs=2e-7) and down.omega == pytest.approx(exact_down, abs=2e-7)
    assert up.lands[0] < up.amplitude[0] and down.lands[0] > down.amplitude[0]  # a drop, a jump up
    # stable, then unstable between the folds (the overhang's middle), then stable: exactly two changes
    changes = [k for k in range(len(curve.stable) - 1) if curve.stable[k] != curve.stable[k + 1]]
    assert len(changes) == 2
    for k, fold in zip(changes, (up, down)):
        lo, hi = sorted((curve.omega[k], curve.omega[k + 1]))
        assert lo - 1e-3 <= fold.omega <= hi + 1e-3
    middle = [w for w, s in zip(curve.omega[changes[0] + 1 : changes[1] + 1], curve.stable[changes[0] + 1 :]) if s]
    assert not middle


def test_more_harmonics_lower_the_residual_and_keep_the_folds():
    five, nine = _curve(HARDENING, points=80), _curve(HARDENING, harmonics=9, points=80)
    assert nine.largest_residual < five.largest_residual / 50
    assert [f.omega for f in nine.folds] == pytest.approx([f.omega for f in five.folds], rel=1e-6)


# ---- the linear limit --------------------------------------------------------------------------


def test_without_the_cubic_term_it_is_the_linear_response():
    text = HARDENING.replace("k3 = 1,", "k3 = 0,")
    curve = _curve(text, points=60)
    linear = forced_response(load(text, "t")).response.system
    assert not curve.folds and all(curve.stable)
    assert curve.largest_residual < 1e-10
    X = linear.amplitudes(np.array(curve.omega))[:, 0]
    assert np.allclose(curve.amplitude[0], np.abs(X), rtol=1e-9)
    m, k, _, c, F = HARD
    w = np.array(curve.omega)
    assert np.allclose(curve.amplitude[0], F / np.sqrt((k - m * w * w) ** 2 + (c * w) ** 2), rtol=1e-9)
    assert all(h == pytest.approx(0.0, abs=1e-10) for point in curve.coefficients for h in point[0][3:])


# ---- time simulation, sweeping up and down ------------------------------------------------------


def _duffing_rhs(m, k, k3, c, F, w):
    def rhs(t, y):
        x, v = y
        return [v, (F * math.cos(w * t) - c * v - k * x - k3 * x**3) / m]

    return rhs


def _settle(rhs, y0, w: float, periods: int = 120, measured: int = 10, n: int = 1):
    """Integrate ``periods`` forcing periods from ``y0``; the first-harmonic amplitude of each coordinate over
    the last ``measured`` periods (a Fourier coefficient of the dense solution) and the end state."""
    T = 2 * math.pi / w
    end = periods * T
    solution = solve_ivp(rhs, (0, end), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(end - measured * T, end, 200 * measured, endpoint=False)
    x = solution.sol(t)[:n]
    a = 2 * np.mean(x * np.cos(w * t), axis=1)
    b = 2 * np.mean(x * np.sin(w * t), axis=1)
    return np.hypot(a, b), solution.y[:, -1]


def _start_on(curve, k: int) -> list[float]:
    """The state (x, x') at t = 0 of the curve's point k (its harmonics summed)."""
    w = curve.omega[k]
    z = curve.coefficients[k][0]
    x = z[0] + sum(z[2 * h - 1] for h in range(1, curve.harmonics + 1))
    v = w * sum(h * z[2 * h] for h in range(1, curve.harmonics + 1))
    return [x, v]


def _nearest_stable(curve, w: float, upper: bool) -> int:
    candidates = [k for k, s in enumerate(curve.stable) if s and abs(curve.omega[k] - w) < 0.03]
    return (max if upper else min)(candidates, key=lambda k: curve.amplitude[0][k])


def test_a_simulated_sweep_up_drops_at_the_upper_fold():
    curve = _curve(HARDENING, points=300)
    up = max(curve.folds, key=lambda f: f.omega)
    m, k, k3, c, F = HARD
    below, above = up.omega * (1 - 4e-3), up.omega * (1 + 4e-3)
    start = _start_on(curve, _nearest_stable(curve, below, upper=True))
    # on the upper branch just below the fold the motion stays there ...
    amplitude, state = _settle(_duffing_rhs(m, k, k3, c, F, below), start, below)
    k_up = _nearest_stable(curve, below, upper=True)
    assert amplitude[0] > 0.8 * up.amplitude[0]
    assert amplitude[0] == pytest.approx(np.interp(below, *_branch(curve, k_up)), rel=5e-3)
    # ... and a step of the frequency past the fold drops it to the lower branch, where the fold says it lands
    amplitude, _ = _settle(_duffing_rhs(m, k, k3, c, F, above), state, above, periods=200)
    assert amplitude[0] == pytest.approx(up.lands[0], rel=0.05)
    assert amplitude[0] < 0.2 * up.amplitude[0]


def test_a_simulated_sweep_down_jumps_up_at_the_lower_fold():
    curve = _curve(HARDENING, points=300)
    down = min(curve.folds, key=lambda f: f.omega)
    m, k, k3, c, F = HARD
    above, below = down.omega * (1 + 4e-3), down.omega * (1 - 4e-3)
    start = _start_on(curve, _nearest_stable(curve, above, upper=False))
    amplitude, state = _settle(_duffing_rhs(m, k, k3, c, F, above), start, above)
    assert amplitude[0] < 1.1 * down.amplitude[0]  # still on the lower branch just above the fold
    amplitude, _ = _settle(_duffing_rhs(m, k, k3, c, F, below), state, below, periods=200)
    assert amplitude[0] == pytest.approx(down.lands[0], rel=0.03)  # jumped up
    assert amplitude[0] > 1.5 * down.amplitude[0]


def _branch(curve, k: int):
    """The stable run of points around k, in increasing ω (for np.interp)."""
    j0 = j1 = k
    while j0 > 0 and curve.stable[j0 - 1] and curve.piece[j0 - 1] == curve.piece[k]:
        j0 -= 1
    while j1 + 1 < len(curve.omega) and curve.stable[j1 + 1] and curve.piece[j1 + 1] == curve.piece[k]:
        j1 += 1
    w = np.array(curve.omega[j0 : j1 + 1])
    a = np.array(curve.amplitude[0][j0 : j1 + 1])
    order = np.argsort(w)
    return w[order], a[order]


def test_a_point_of_the_middle_branch_is_unstable_in_the_simulation():
    curve = _curve(HARDENING, points=200)
    k = max(range(len(curve.omega)), key=curve.multiplier.__getitem__)  # the most unstable point
    assert not curve.stable[k] and curve.multiplier[k] > 1.5
    w = curve.omega[k]
    m, k_, k3, c, F = HARD
    x, v = _start_on(curve, k)
    amplitude, _ = _settle(_duffing_rhs(m, k_, k3, c, F, w), [x * (1 + 1e-4), v], w, periods=250)
    others = [
        curve.amplitude[0][j] for j in range(len(curve.omega)) if curve.stable[j] and abs(curve.omega[j] - w) < 0.02
    ]
    assert abs(amplitude[0] - curve.amplitude[0][k]) > 0.1  # it left the unstable motion ...
    assert min(abs(amplitude[0] - a) for a in others) < 0.02 * amplitude[0]  # ... for a stable one


def test_the_chain_agrees_with_a_simulation_on_both_branches():
    curve = _curve(CHAIN, points=200)
    assert len(curve.folds) == 4 and curve.largest_residual < 1e-2
    m, k, k3, c, F = 1.0, 1.0, 0.5, 0.05, 0.1

    def rhs_at(w):
        def rhs(t, y):
            x1, x2, v1, v2 = y
            s1, s2 = k * x1 + k3 * x1**3, k * (x2 - x1) + k3 * (x2 - x1) ** 3
            return [v1, v2, (F * math.cos(w * t) - c * v1 - s1 + s2) / m, (-c * v2 - s2) / m]

        return rhs

    up = max(curve.folds, key=lambda f: f.omega)  # the second resonance's upper fold
    near = [j for j in range(len(curve.omega)) if curve.stable[j] and abs(curve.omega[j] - 0.97 * up.omega) < 0.03]
    upper = max(near, key=lambda j: curve.amplitude[0][j])
    lower = min(near, key=lambda j: curve.amplitude[0][j])
    assert curve.amplitude[0][upper] > 3 * curve.amplitude[0][lower]  # two stable motions at nearly one ω
    for k_ in (upper, lower):
        w = curve.omega[k_]
        z1, z2 = curve.coefficients[k_]
        H = curve.harmonics
        start = [
            sum(z1[2 * h - 1] for h in range(1, H + 1)) + z1[0],
            sum(z2[2 * h - 1] for h in range(1, H + 1)) + z2[0],
            w * sum(h * z1[2 * h] for h in range(1, H + 1)),
            w * sum(h * z2[2 * h] for h in range(1, H + 1)),
        ]
        amplitude, _ = _settle(rhs_at(w), start, w, periods=150, n=2)
        assert amplitude == pytest.approx([curve.amplitude[0][k_], curve.amplitude[1][k_]], rel=2e-3)


# ---- refusals ----------------------------------------------------------------------------------


def test_too_few_harmonics_for_the_residual_asked_for():
    with pytest.raises(PhysicsError, match="harmonic count is too small") as caught:
        _curve(HARDENING, harmonics=1, residual=1e-3, points=40)
    assert "--harmonics 3" in caught.value.hint
    assert "error: the truncation to 1 harmonic leaves a residual" in str(caught.value)  # a count's grammar


def test_no_forcing_is_refused():
    with pytest.raises(PhysicsError, match="nothing forces the system harmonically"):
        _curve((PROBLEMS / "duffing-hardening.txt").read_text(encoding="utf-8"))


def test_no_restoring_force_is_refused():
    text = "coordinates: x\nparameters: m = 1, c = 0.1, F0 = 1, w = 1\nmass m at x\ndamper c rate x'\n"
    text += "force F0*cos(w*t) on x"
    with pytest.raises(PhysicsError, match="no restoring force") as caught:
        _curve(text)
    assert (caught.value.span.line, caught.value.span.col) == (1, 14)  # the coordinate x, with a caret
    with pytest.raises(PhysicsError, match="needs numbers for: k3") as caught:
        _curve(HARDENING.replace("k3 = 1,", "k3,"))
    assert HARDENING.splitlines()[caught.value.span.line - 1].startswith("parameters:")


def test_an_undamped_system_is_refused_with_the_reason():
    with pytest.raises(PhysicsError, match="undamped"):
        _curve(HARDENING.replace("damper c rate x'\n", ""))


def test_bad_options():
    with pytest.raises(UsageError, match="--harmonics"):
        _curve(HARDENING, harmonics=0)
    with pytest.raises(UsageError, match="--residual"):
        _curve(HARDENING, residual=2.0)


# ---- the working, every format, the CLI and the API --------------------------------------------


def test_working_shows_the_ansatz_the_equations_and_duffings_relation():
    answer = nonlinear_forced_response(load(HARDENING, "t"), points=30, show_steps=True)
    titles = [step.title for step in answer.steps]
    assert titles[:4] == [
        "Equations of motion with the forcing",
        "Harmonic-balance ansatz (first harmonic)",
        "First-harmonic balance: the algebraic equations",
        "Duffing's frequency–amplitude relation",
    ]
    import sympy as sp

    a, b, w = sp.Symbol("a", real=True), sp.Symbol("b", real=True), sp.Symbol("omega", positive=True)
    m, c, k, k3, F0 = sp.symbols("m c k k3 F0", positive=True)
    equations = [item.expr.lhs for item in answer.steps[2].formula]
    # by hand: x = a cos ωt + b sin ωt in m x'' + c x' + k x + k3 x³ = F0 cos ωt, with cos³ = ¾cos + ¼cos 3
    cos_part = (k - m * w**2) * a + c * w * b + sp.Rational(3, 4) * k3 * a * (a**2 + b**2) - F0
    sin_part = (k - m * w**2) * b - c * w * a + sp.Rational(3, 4) * k3 * b * (a**2 + b**2)
    names = {s.name: s for s in (m, c, k, k3, F0)}
    for found, expected in zip(equations, (cos_part, sin_part)):
        found = found.xreplace({s: names[s.name] for s in found.free_symbols if s.name in names})
        assert sp.expand(found - expected) == 0
    assert answer.to_dict()["steps"][0]["stage"] == "harmonic balance"


SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("fmt", ["table", "plain", "tsv", "markdown", "latex", "html", "json"])
def test_every_format(fmt, capsys):
    args = ["response", str(PROBLEMS / "duffing-chain.txt"), "--nonlinear", "--points", "40", "--format", fmt]
    assert main([*args, "--show-steps"]) == 0
    out = capsys.readouterr().out
    assert out
    if fmt == "json":
        data = json.loads(out)
        jsonschema.Draft202012Validator(SCHEMA).validate(data)
        found = data["nonlinear_response"]
        assert data["command"] == "response" and found["harmonics"] == 5 and len(found["folds"]) == 4
        assert {p["stable"] for p in found["points"]} == {True, False}
    if fmt == "tsv":
        assert "unstable" in out and "stable" in out


def test_cli_errors_are_for_people(capsys):
    assert main(["response", str(PROBLEMS / "duffing-forced-hardening.txt"), "--harmonics", "3"]) != 0
    assert "only with --nonlinear" in capsys.readouterr().err
    args = ["response", str(PROBLEMS / "duffing-forced-hardening.txt"), "--nonlinear", "--harmonics", "1"]
    assert main([*args, "--residual", "1e-4", "--points", "20"]) == 1
    err = capsys.readouterr().err
    assert "harmonic count is too small" in err and "Traceback" not in err


def test_plot_draws_the_unstable_branch_dashed(tmp_path, capsys):
    from vibcalc.analysis.harmonic import nonlinear_figure

    curve = _curve(HARDENING, points=40)
    figure = nonlinear_figure(curve)
    styles = {s.style for s in figure.panels[0].series}
    assert styles == {"line", "dashed"}
    dashed = [s for s in figure.panels[0].series if s.style == "dashed"]
    unstable = {w for w, s in zip(curve.omega, curve.stable) if not s}
    assert unstable <= {x for s in dashed for x in s.x}
    target = tmp_path / "duffing.svg"
    assert main(["response", str(PROBLEMS / "duffing-forced-hardening.txt"), "--nonlinear", "--plot", str(target)]) == 0
    assert target.stat().st_size > 1000


def test_api():
    result = vibcalc.parse(HARDENING).response(nonlinear=True, points=40, harmonics=3)
    assert [round(f.omega, 3) for f in result.nonlinear_response.folds] == [2.212, 1.439]
    with pytest.raises(UsageError):
        vibcalc.parse(HARDENING).response(harmonics=3)


def test_the_tables_piece_is_the_jsons(capsys):
    # docs/json.md: `piece` is 0, and 1 for the part traced from the high end; the text tables number them alike
    args = ["response", str(PROBLEMS / "duffing-forced-softening.txt"), "--nonlinear"]
    assert main([*args, "--json"]) == 0
    pieces = [point["piece"] for point in json.loads(capsys.readouterr().out)["nonlinear_response"]["points"]]
    assert set(pieces) == {0, 1}
    assert main([*args, "-f", "tsv"]) == 0
    table = capsys.readouterr().out.split("[nonlinear_response]\n")[1].splitlines()
    column = table[0].split("\t").index("piece")
    assert [int(row.split("\t")[column]) for row in table[1 : 1 + len(pieces)]] == pieces


def test_the_files_own_frequency_gets_a_note_with_nonlinear_and_the_help_says_so():
    """`response --help` promises the steady state at the file's own w; --nonlinear traces a curve by
    continuation and does not solve at that w (one w may have several steady states), so a note says why
    it is not given, on stderr and in the JSON's notes; a file whose w has no value gets no such note."""
    from typer.testing import CliRunner

    from vibcalc.answers import nonlinear_forced_response
    from vibcalc.cli import app
    from vibcalc.lang.build import load

    text = (
        "coordinates: x\nparameters: m = 1, k = 1, k3 = 1, c = 0.1, F0 = 0.5, w{}\nmass m at x\n"
        "potential k*x^2/2 + k3*x^4/4\ndamper c rate x'\nforce F0*cos(w*t) on x"
    )
    valued = nonlinear_forced_response(load(text.format(" = 1.5")), points=60)
    said = [note.text for note in valued.notes]
    assert any("no steady state is given at the file's own w = 1.5 rad/s" in t for t in said)
    unvalued = nonlinear_forced_response(load(text.format("")), points=60)
    assert not any("file's own" in note.text for note in unvalued.notes)
    help_text = " ".join(CliRunner().invoke(app, ["response", "--help"], env={"COLUMNS": "200"}).output.split())
    assert "with --nonlinear a note says why not" in help_text
