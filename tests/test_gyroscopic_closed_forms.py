"""Closed-form frequencies of gyroscopic systems given without parameter values (``freq``, ``--expect``).

The truths are written here: Goldstein's sleeping top (Classical Mechanics, sec. 5.7),
ω = (I₃ω₃ ± √(I₃²ω₃² − 4I₁mgl))/(2I₁), stable for I₃²ω₃² > 4I₁mgl; the upright rolling disc (Neimark &
Fufaev, ch. III) ω² = (Ω²C(C + mr²)/A − mgr)/(A + mr²), A = mr²/4, C = mr²/2, stable for Ω² > g/(3r);
and a mass on springs kx, ky in a frame turning at Ω, whose small motions obey the hand-built
m ẍ − 2mΩ ẏ + (kx − mΩ²) x = 0, m ÿ + 2mΩ ẋ + (ky − mΩ²) y = 0, solved here as a numpy state matrix.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
import sympy as sp
from conftest import PROBLEMS_DIR, load
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from vibcalc import answers
from vibcalc import expect as ex
from vibcalc.analysis import Analysis
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics

TOP = """title: sleeping top
coordinates: alpha, beta, gamma
parameters: m, g, l, I1, I3, w3
frame F rotations x alpha, y beta, z gamma
point G = l*F.z
body m at G frame F inertia (I1, I1, I3) about O
gravity g along (0, 0, -1)
about alpha = 0, beta = 0
steady gamma' = w3
"""

DISC = """title: rolling disc
coordinates: psi, theta, phi, x, y
parameters: m, r, g, Omega
frame L rotations z psi, x theta
frame D in L rotations y phi
point G = (x, y, 0) + r*L.z
body m at G frame D inertia (m*r^2/4, m*r^2/2, m*r^2/4)
gravity g along (0, 0, -1)
rolling D axis y radius r on ground
about theta = 0
steady phi' = Omega
"""

TURNING = """title: oscillator in a turning frame
coordinates: x, y
parameters: m, kx, ky, Omega
point P = (x*cos(Omega*t) - y*sin(Omega*t), x*sin(Omega*t) + y*cos(Omega*t))
mass m at P
spring kx stretch x
spring ky stretch y
"""


def _analysis(text: str) -> Analysis:
    return Analysis(Mechanics(load(text)))


def _symbols(analysis: Analysis) -> dict:
    return {s.name: s for s in analysis.problem.values} | {
        s.name: s for md in analysis.modes if md.closed_form is not None for s in md.closed_form.free_symbols
    }


def _at(expr, point: dict) -> complex:
    return complex(sp.N(expr.xreplace(point), 30))


def _goldstein(I1, I3, w3, m, g, l):  # noqa: E741
    root = np.sqrt(I3**2 * w3**2 - 4 * I1 * m * g * l + 0j)
    return (I3 * w3 - root) / (2 * I1), (I3 * w3 + root) / (2 * I1)


@pytest.fixture(scope="module")
def top() -> Analysis:
    return _analysis(TOP)


def test_the_sleeping_top_has_goldsteins_frequencies(top):
    found = [md for md in top.modes if md.kind == "oscillatory"]
    assert len(found) == 2 and all(md.closed_form is not None for md in found)
    names = {s.name: s for md in found for s in md.closed_form.free_symbols}
    assert set(names) == {"I1", "I3", "w3", "m", "g", "l"}
    rng = random.Random(5)
    for _ in range(8):  # random tops that sleep: I3²w3² > 4 I1 m g l
        I1, I3, m, g, l = (rng.uniform(0.2, 3.0) for _ in range(5))
        w3 = np.sqrt(4 * I1 * m * g * l) / I3 * rng.uniform(1.05, 4.0)
        point = {names[k]: sp.Float(v, 30) for k, v in dict(I1=I1, I3=I3, w3=w3, m=m, g=g, l=l).items()}
        got = sorted(_at(md.closed_form, point).real for md in found)
        want = sorted(w.real for w in _goldstein(I1, I3, w3, m, g, l))
        assert got == pytest.approx(want, rel=1e-12)
        for md in found:  # ω² is the square of ω: the closed form and ω² are one root
            assert _at(md.closed_form, point) ** 2 == pytest.approx(_at(md.omega_squared, point), rel=1e-12)


def test_the_sleeping_top_states_goldsteins_condition(top):
    eq = top.equilibrium
    assert eq.stability == "conditional"
    names = {s.name: s for s in eq.condition.free_symbols}
    rng = random.Random(6)
    for _ in range(12):  # both sides of the critical spin 4 I1 m g l / I3²
        I1, I3, m, g, l = (rng.uniform(0.2, 3.0) for _ in range(5))
        w3 = np.sqrt(4 * I1 * m * g * l) / I3 * rng.choice([0.5, 0.9, 1.1, 2.0])
        point = {names[k]: sp.Float(v, 30) for k, v in dict(I1=I1, I3=I3, w3=w3, m=m, g=g, l=l).items()}
        assert bool(eq.condition.xreplace(point)) == (I3**2 * w3**2 > 4 * I1 * m * g * l)


def test_freq_and_derive_show_the_top_condition(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "top.txt"
    path.write_text(TOP, encoding="utf-8")
    freq = CliRunner().invoke(app, ["freq", str(path)])
    assert freq.exit_code == 0, freq.output
    assert "conditional: stable if I₃²·w₃² > 4·I₁·g·l·m" in freq.stdout
    derive = CliRunner().invoke(app, ["derive", str(path), "--show-steps"])
    assert derive.exit_code == 0, derive.output
    assert "Characteristic equation in ω²" in derive.stdout and "stable if I₃²·w₃² > 4·I₁·g·l·m" in derive.stdout


def test_the_rolling_disc_has_the_published_lean_frequency():
    analysis = _analysis(DISC)
    found = [md for md in analysis.modes if md.kind == "oscillatory"]
    assert len(found) == 1 and sum(md.kind == "rigid-body" for md in analysis.modes) == 2
    names = {s.name: s for s in found[0].omega_squared.free_symbols}
    rng = random.Random(7)
    for _ in range(6):
        m, r, g = (rng.uniform(0.3, 3.0) for _ in range(3))
        Omega = np.sqrt(g / (3 * r)) * rng.uniform(1.1, 3.0)
        A, C = m * r**2 / 4, m * r**2 / 2
        want = (Omega**2 * C * (C + m * r**2) / A - m * g * r) / (A + m * r**2)
        point = {names[k]: sp.Float(v, 30) for k, v in dict(m=m, r=r, g=g, Omega=Omega).items() if k in names}
        assert _at(found[0].omega_squared, point).real == pytest.approx(want, rel=1e-12)
    eq = analysis.equilibrium
    assert eq.stability == "conditional"
    names = {s.name: s for s in eq.condition.free_symbols}
    for Omega2, stable in ((0.2, False), (0.4, True)):  # g = r = 1: stable for Ω² > 1/3
        point = {names["Omega"]: sp.sqrt(sp.Float(Omega2, 30)), names["g"]: 1, names["r"]: 1}
        assert bool(eq.condition.xreplace(point)) is stable


def _turning_state_matrix(m, kx, ky, Omega):
    M = np.diag([m, m])
    G = np.array([[0.0, -2 * m * Omega], [2 * m * Omega, 0.0]])
    K = np.diag([kx - m * Omega**2, ky - m * Omega**2])
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ G]])


def test_the_turning_oscillator_against_its_hand_built_state_matrix():
    analysis = _analysis(TURNING)
    found = [md for md in analysis.modes if md.closed_form is not None]
    assert len(found) == 2
    eq = analysis.equilibrium
    names = {s.name: s for md in found for s in md.closed_form.free_symbols} | {
        s.name: s for s in eq.condition.free_symbols
    }
    rng = random.Random(8)
    stable_seen = unstable_seen = 0
    for _ in range(40):
        m, kx, ky, Omega = (rng.uniform(0.2, 4.0) for _ in range(4))
        s = np.linalg.eigvals(_turning_state_matrix(m, kx, ky, Omega))
        stable = bool(np.all(np.abs(s.real) < 1e-9 * np.max(np.abs(s))))
        point = {names[k]: sp.Float(v, 30) for k, v in dict(m=m, kx=kx, ky=ky, Omega=Omega).items()}
        assert bool(eq.condition.xreplace(point)) == stable, (m, kx, ky, Omega)
        if stable:  # gyroscopically stabilised (kx, ky < mΩ²) or stiff: ω = |Im s|
            stable_seen += 1
            got = sorted(_at(md.closed_form, point).real for md in found)
            assert got == pytest.approx(sorted(set(np.round(np.abs(s.imag), 9))), rel=1e-8)
        else:
            unstable_seen += 1
    assert stable_seen and unstable_seen


@pytest.mark.parametrize(
    ("answer", "verdict"),
    [
        ("(I3*w3 - sqrt(I3^2*w3^2 - 4*I1*m*g*l))/(2*I1)", ex.RIGHT),
        ("(I3*w3 + sqrt(I3^2*w3^2 - 4*I1*m*g*l))/(2*I1)", ex.RIGHT),
        ("(I3*w3 + sqrt(I3^2*w3^2 - 2*I1*m*g*l))/(2*I1)", ex.WRONG),
        ("I3*w3/I1", ex.WRONG),
    ],
)
def test_expect_judges_a_sleeping_top_formula(answer, verdict):
    result = answers.expected(load(TOP), [answer]).expectation
    assert result.frequencies[0].verdict == verdict, result.frequencies[0].how


def test_a_damped_gyroscopic_system_still_refuses():
    text = TURNING + "damper c rate x'\n"
    text = text.replace("parameters: m, kx, ky, Omega", "parameters: m, kx, ky, Omega, c")
    with pytest.raises(VibcalcError, match="no closed form was found"):
        _ = _analysis(text).modes


def test_the_bundled_top_keeps_its_numbers_and_gains_the_formula():
    analysis = Analysis(Mechanics(load(PROBLEMS_DIR / "heavy-top.txt")))
    found = [md for md in analysis.modes if md.kind == "oscillatory"]
    want = _goldstein(0.02, 0.008, 50, 1, 9.81, 0.1)
    assert [md.omega for md in found] == pytest.approx([w.real for w in want], rel=1e-9)
    values = analysis.problem.values
    assert [float(md.closed_form.xreplace(values)) for md in found] == pytest.approx([w.real for w in want], rel=1e-12)
    assert analysis.equilibrium.stability == "neutral"  # the numbers decide: the free spin γ


_W2 = sp.Symbol("w2")
_COEFFICIENTS = (
    sp.Integer(0),
    sp.Integer(1),
    sp.Integer(-3),
    sp.Rational(1, 2),
    sp.Symbol("m", positive=True),
    sp.Symbol("k", positive=True) * sp.Symbol("l", positive=True),
    sp.Symbol("Omega", positive=True) ** 2 * sp.Symbol("m", positive=True) - sp.Symbol("k", positive=True),
    sp.Symbol("I3", positive=True) ** 2 * sp.Symbol("w3") ** 2,
)


@settings(max_examples=150, deadline=None)  # sympy's roots of a quadratic with symbols: 5-50 ms
@given(st.lists(st.sampled_from(_COEFFICIENTS), min_size=1, max_size=3), st.integers(0, 2))
def test_the_count_of_closed_roots_of_a_quadratic_is_sympys(coefficients, zeros):
    """``closed_roots(..., roots=False)`` of a polynomial of degree ≤ 2 in ω² (with a power of ω² taken out: a
    rigid-body ω² = 0) counts what ``sympy.roots`` (factors and quadratics only) finds: as many as the
    degree, each with its multiplicity; higher degrees go to sympy's roots either way."""
    from vibcalc.analysis.modal.closed_forms import closed_roots

    char = sp.expand(sum(c * _W2**i for i, c in enumerate(coefficients)) * _W2**zeros)
    assume(char.has(_W2))
    polynomial = sp.Poly(char, _W2)
    sympys = sp.roots(polynomial, cubics=False, quartics=False)
    counted = closed_roots(char, _W2, roots=False)
    assert sum(counted.values()) == sum(sympys.values())
    assert closed_roots(char, _W2) == sympys
    if polynomial.degree() <= 2:
        assert sum(sympys.values()) == polynomial.degree()
    else:
        assert sum(counted.values()) == sum(sympys.values())  # a cubic or more: the count of sympy's roots


_FACTOR_COEFFICIENTS = (
    sp.Integer(1),
    sp.Integer(-2),
    sp.Rational(3, 2),
    sp.Symbol("m", positive=True),
    sp.Symbol("k", positive=True),
    sp.Symbol("g", positive=True) * sp.Symbol("l", positive=True),
    sp.Symbol("k", positive=True) - sp.Symbol("m", positive=True) * sp.Symbol("g", positive=True),
    1 / sp.Symbol("m", positive=True),
)


@settings(max_examples=80, deadline=None)  # sympy's roots of a cubic or quartic with symbols: 10-200 ms
@given(
    st.lists(
        st.tuples(st.lists(st.sampled_from(_FACTOR_COEFFICIENTS), min_size=2, max_size=4), st.integers(1, 2)),
        min_size=1,
        max_size=3,
    ),
    st.booleans(),
)
def test_the_count_of_closed_roots_of_a_product_is_sympys(factors, refactored):
    """``closed_roots(..., roots=False)`` of det(K − ω²M) written as a product (as ``sympy.factor`` gives it):
    where no factor is of degree above 2 in ω² it counts every root without ``sympy.roots``; the count is
    sympy's own (factors and quadratics only), for products of linear, quadratic and cubic factors with
    symbols, powers of them, and their ``sympy.factor``."""
    from vibcalc.analysis.modal.closed_forms import closed_roots, factors_of_degree_two

    char = sp.Mul(*[sum(c * _W2**i for i, c in enumerate(cs)) ** k for cs, k in factors])
    if refactored:
        char = sp.factor(char)
    assume(char.has(_W2))
    polynomial = sp.Poly(char, _W2)
    sympys = sp.roots(polynomial, cubics=False, quartics=False)
    counted = closed_roots(char, _W2, roots=False)
    assert sum(counted.values()) == sum(sympys.values())
    if factors_of_degree_two(char, _W2):
        assert sum(sympys.values()) == polynomial.degree()  # every root found: the count is the degree


def test_a_product_with_a_cubic_or_an_algebraic_number_goes_to_sympys_roots():
    """A factor of degree 3 (Cardano is no closed form here), or √2 among the coefficients (a ring where
    √2² = 2), is left to ``sympy.roots``: the shortcut does not apply."""
    from vibcalc.analysis.modal.closed_forms import factors_of_degree_two

    k, m = sp.Symbol("k", positive=True), sp.Symbol("m", positive=True)
    assert not factors_of_degree_two(k * (m * _W2**3 - k), _W2)
    assert not factors_of_degree_two((_W2 - sp.sqrt(2)) * (_W2**2 + sp.sqrt(2) * _W2 + 2), _W2)
    assert not factors_of_degree_two((_W2 - sp.cos(sp.Rational(1, 2))) * (_W2 - k), _W2)
    assert factors_of_degree_two((m * _W2 - k) ** 2 * (_W2**2 - 3 * k * _W2 / m + k**2), _W2)


def _said(runner, path, *options) -> tuple[str, str]:
    """(the working's word for the analysed equilibrium or steady motion, the answer's word)."""
    from vibcalc.cli import app

    result = runner.invoke(app, ["modes", str(path), "--show-steps", "--format", "plain", *options])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    step = next(line for line in lines if line.startswith(("# Equilibria:", "# Steady motion:")))
    answer = next(line for line in lines if line.startswith("# equilibrium "))
    return step, answer


@pytest.mark.parametrize("Omega", [0.5, 1.2, 3.0])
def test_the_working_gives_the_turning_oscillators_stability_as_the_answer_does(Omega, runner, tmp_path):
    # the truth: the hand-built state matrix's eigenvalues (m = 1, kx = 1, ky = 2): at Ω = 3 K is negative
    # definite (kx, ky < mΩ²) yet every eigenvalue is imaginary; at Ω = 1.2 K is indefinite and one grows;
    # at Ω = 0.5 K is positive definite
    s = np.linalg.eigvals(_turning_state_matrix(1.0, 1.0, 2.0, Omega))
    truth = "stable" if np.all(np.abs(s.real) < 1e-9 * np.max(np.abs(s))) else "unstable"
    K_definite = 1.0 - Omega**2 > 0 and 2.0 - Omega**2 > 0
    path = tmp_path / "turning.txt"
    path.write_text(
        TURNING.replace("parameters: m, kx, ky, Omega", f"parameters: m = 1, kx = 1, ky = 2, Omega = {Omega}")
    )
    step, answer = _said(runner, path)
    assert answer.endswith(f" {truth}")
    assert f"1: {truth} (analysed)" in step
    # where K alone would say otherwise (Ω = 3), the step says that it does not decide
    assert ("K alone (Sylvester's test) would give unstable" in step) == (truth == "stable" and not K_definite)


def test_the_working_gives_the_turning_oscillators_condition_as_the_answer_does(runner, tmp_path):
    path = tmp_path / "turning.txt"
    path.write_text(TURNING)
    step, answer = _said(runner, path)
    condition = answer.split(" conditional: ")[1]  # the answer's condition, checked against numpy above
    assert f"1: {condition} (analysed)" in step and "would give stable if" in step


@pytest.mark.parametrize("w3", [20, 50])
def test_the_tops_steady_motion_step_says_the_answers_word(w3, runner, tmp_path):
    # by hand (Goldstein sec. 5.7): the sleeping top's tilts are stable for I3²w3² > 4 I1 m g l, here
    # w3 > √(4·0.02·1·9.81·0.1)/0.008 = 35.02 rad/s; at 20 they grow
    text = (PROBLEMS_DIR / "heavy-top.txt").read_text(encoding="utf-8").replace("w3 = 50", f"w3 = {w3}")
    path = tmp_path / "top.txt"
    path.write_text(text)
    step, answer = _said(runner, path)
    word = answer.rsplit(" ", 1)[1]
    assert step.endswith(f"held fixed ({word})")
    sleeps = 0.008**2 * w3**2 > 4 * 0.02 * 1 * 9.81 * 0.1
    assert (word == "unstable") == (not sleeps) and word != "unknown"
