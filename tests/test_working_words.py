"""How conditions and names read in the working, in every format: a stability condition with its sign
between its sides (Ω²·m ≠ k, not sympy's Ne(Ω²·m, k)) and several joined by "and"; |r| for an absolute
value; a deviation's name δ_θ (not δₜₕₑₜₐ). The numbers are the analysis's; what is checked is the text, and
that the JSON still reads back to the relations worked out by hand."""

from __future__ import annotations

import json
import random

import pytest
import sympy as sp
from conftest import PROBLEMS_DIR
from sympy.core.function import AppliedUndef
from test_json_exact import read_back

from vibcalc.cli import app

# a mass on equal springs k in a frame turning at Omega (Meirovitch): K_eff = (k − mΩ²)·I, G = 2mΩ·J, so by hand
# det(−ω²M + iωG + K_eff) = (k − mΩ² − mω²)² − 4m²Ω²ω² = 0 has the roots ω = √(k/m) ± Ω: two distinct real
# frequencies unless k = mΩ², where they meet at ω = 0 (a double root: the system drifts)
TURNTABLE = """title: Turntable, every value a symbol
coordinates: x, y
parameters: m, k, Omega
point P = (x*cos(Omega*t) - y*sin(Omega*t), x*sin(Omega*t) + y*cos(Omega*t))
mass m at P
spring k stretch x
spring k stretch y
"""

# the same frame with springs kx, ky (gyroscopic stabilisation): a = kx − mΩ², b = ky − mΩ², and by hand
# m²ω⁴ − (m(a + b) + 4m²Ω²)ω² + ab = 0 has two distinct positive roots ω² iff ab > 0 and the discriminant
# (m(a + b) + 4m²Ω²)² − 4m²ab = m²(kx² + ky² − 2kx·ky + 8mΩ²(kx + ky)) > 0 (the sum kx + ky + 2mΩ² > 0 always)
ANISOTROPIC = TURNTABLE.replace("parameters: m, k, Omega", "parameters: m, kx, ky, Omega").replace(
    "spring k stretch x\nspring k stretch y", "spring kx stretch x\nspring ky stretch y"
)


def _run(runner, tmp_path, text, *args):
    path = tmp_path / "problem.txt"
    path.write_text(text, encoding="utf-8")
    result = runner.invoke(app, [args[0], str(path), *args[1:]])
    assert result.exit_code == 0, result.output
    return result.stdout


@pytest.mark.parametrize("fmt", ["table", "plain", "markdown", "html"])
def test_an_unequal_condition_reads_with_its_sign(runner, tmp_path, fmt):
    out = _run(runner, tmp_path, TURNTABLE, "freq", "--format", fmt)
    assert "stable if Ω²·m ≠ k" in out
    assert "Ne(" not in out


def test_an_unequal_condition_in_ascii_and_latex(runner, tmp_path):
    ascii_out = _run(runner, tmp_path, TURNTABLE, "freq", "--format", "plain", "--ascii")
    assert "stable if Omega^2*m != k" in ascii_out and "Ne(" not in ascii_out
    tex = _run(runner, tmp_path, TURNTABLE, "freq", "--format", "latex")
    assert r"stable if $\Omega ^{2} \cdot m \neq k$" in tex and "Ne(" not in tex and "≠" not in tex
    steps = _run(runner, tmp_path, TURNTABLE, "derive", "--show-steps", "--format", "latex")
    assert r"\neq" in steps and "Ne(" not in steps and "?" not in steps.split(r"\begin{document}")[1]


def test_the_json_condition_reads_back_to_the_hand_relation(runner, tmp_path):
    doc = json.loads(_run(runner, tmp_path, TURNTABLE, "freq", "--json"))
    condition = doc["equilibrium"]["condition"]
    m, k, W = sp.symbols("m k Omega", positive=True)
    assert read_back(condition["expr"], doc["symbols"]) == sp.Ne(m * W**2, k)
    assert condition["latex"] == r"\Omega^{2} m \neq k"


def test_several_conditions_are_joined_by_and(runner, tmp_path):
    plain = _run(runner, tmp_path, ANISOTROPIC, "freq", "--format", "plain")
    line = next(x for x in plain.splitlines() if x.startswith("# equilibrium"))
    words = line.split("stable if ", 1)[1]
    assert " and " in words and "&" not in words and "And(" not in words
    assert "Omega**2" not in words and "Ω²·m" in words
    ascii_line = _run(runner, tmp_path, ANISOTROPIC, "freq", "--format", "plain", "--ascii")
    assert " and " in ascii_line and "&" not in ascii_line.split("stable if ", 1)[1].splitlines()[0]
    doc = json.loads(_run(runner, tmp_path, ANISOTROPIC, "freq", "--json"))
    condition = doc["equilibrium"]["condition"]
    assert r"\text{ and }" in condition["latex"] and r"\wedge" not in condition["latex"]
    read = read_back(condition["expr"], doc["symbols"])
    assert isinstance(read, sp.And) and len(read.args) == 2
    # the relations hold exactly where the hand conditions do, at random points of either side of each
    m, kx, ky, W = sp.symbols("m kx ky Omega", positive=True)
    a, b = kx - m * W**2, ky - m * W**2
    hand = sp.And(a * b > 0, kx**2 + ky**2 - 2 * kx * ky + 8 * m * W**2 * (kx + ky) > 0)
    rng = random.Random(3)
    outcomes = set()
    for _ in range(200):
        point = {s: sp.Rational(rng.randint(1, 40), rng.randint(1, 8)) for s in (m, kx, ky, W)}
        assert bool(read.xreplace(point)) == bool(hand.xreplace(point))
        outcomes.add(bool(hand.xreplace(point)))
    assert outcomes == {True, False}  # the points fall on both sides


def test_a_nested_condition_keeps_its_brackets():
    from vibcalc.working.statics import condition_words

    a, b, c = sp.symbols("a b c")
    assert condition_words(sp.Or(sp.And(a > 1, b < c), sp.Ne(a, b))) == "a ≠ b or (a > 1 and b < c)"
    assert condition_words(sp.Not(a >= b)) in ("a < b", "not (a ≥ b)")  # sympy may turn ¬(a ≥ b) into a < b
    assert condition_words(sp.Abs(a) <= 2) == "|a| ≤ 2"


# a mass on a line and a spring of free length l0 from the origin: by hand its length is |x|, V = k(|x| − l₀)²/2
LINE_SPRING = """title: Spring from the origin along a line
coordinates: x
parameters: m, k, l0
mass m at (x, 0)
spring k between (0, 0) and (x, 0) length l0
"""


def test_an_absolute_value_is_written_with_bars_in_the_text_formats(runner, tmp_path):
    plain = _run(runner, tmp_path, LINE_SPRING, "derive", "--show-steps", "--format", "plain")
    assert "V = k·(-l₀ + |x|)²/2" in plain and "Abs(" not in plain
    ascii_out = _run(runner, tmp_path, LINE_SPRING, "derive", "--show-steps", "--format", "plain", "--ascii")
    assert "V = k*(-l0 + |x|)**2/2" in ascii_out and "Abs(" not in ascii_out
    table = _run(runner, tmp_path, LINE_SPRING, "derive", "--show-steps", "--format", "table")
    assert "Abs(" not in table
    doc = json.loads(_run(runner, tmp_path, LINE_SPRING, "derive", "--show-steps", "--json"))
    energy = next(s for s in doc["steps"] if s["title"] == "Potential energy")["formula"]
    read = read_back(energy["expr"], doc["symbols"])
    names = {str(s.func) if s.args else s.name: s for s in read.rhs.atoms(sp.Symbol, AppliedUndef) - {sp.Symbol("t")}}
    rng = random.Random(5)
    for _ in range(20):  # x of either sign
        x, k, l0 = rng.uniform(-3, 3), rng.uniform(0.1, 5), rng.uniform(0.1, 2)
        value = float(read.rhs.xreplace({names["x"]: x, names["k"]: k, names["l0"]: l0}))
        assert value == pytest.approx(k * (abs(x) - l0) ** 2 / 2, rel=1e-12)


# the bundled pendulum under a constant moment M0: by hand its stable equilibrium is θ₀ = asin(M0/(m g l)), off 0,
# so the linear equation is written in the deviation δ_θ = θ − θ₀: m l² δ̈_θ + m g l cos θ₀ δ_θ = 0
MOMENT = (PROBLEMS_DIR / "pendulum-constant-moment.txt").read_text(encoding="utf-8")


def test_a_deviation_is_named_delta_theta_in_the_text_formats(runner, tmp_path):
    plain = _run(runner, tmp_path, MOMENT, "derive", "--show-steps", "--format", "plain")
    assert "δ_θ = θ - asin(M₀/(g·l·m))" in plain
    assert "l²·m·δ̈_θ" in plain and "ₜₕₑₜₐ" not in plain
    table = _run(runner, tmp_path, MOMENT, "derive", "--show-steps", "--format", "table")
    assert "δ_θ" in table and "δ̈_θ" in table and "ₜₕₑₜₐ" not in table
    assert "delta_theta''" in _run(runner, tmp_path, MOMENT, "derive", "--show-steps", "--format", "plain", "--ascii")
    tex = _run(runner, tmp_path, MOMENT, "derive", "--show-steps", "--format", "latex")
    assert r"\delta_{\theta}" in tex and r"\ddot{\delta}_{\theta}" in tex
    doc = json.loads(_run(runner, tmp_path, MOMENT, "derive", "--show-steps", "--json"))
    deviation = next(s for s in doc["steps"] if s["title"] == "Deviation from the equilibrium")["formula"][0]
    read = read_back(deviation["expr"], doc["symbols"])
    assert read.lhs.name == "delta_theta"  # the name reads back as it was
    names = {x.name: x for x in read.rhs.free_symbols}
    theta, m, l, g, M0 = (names[n] for n in ("theta", "m", "l", "g", "M0"))
    assert sp.simplify(read.rhs - (theta - sp.asin(M0 / (m * g * l)))) == 0


def test_names_with_a_greek_subscript_read_as_the_letter():
    from vibcalc.steps import symbol_text

    assert symbol_text("delta_theta") == "δ_θ" and symbol_text("delta_theta1") == "δ_θ₁"
    assert symbol_text("k_theta") == "k_θ" and symbol_text("delta_alpha") == "δ_α"
    # the names Unicode has subscripts for stay as sympy writes them
    assert symbol_text("delta_r") == "δᵣ" and symbol_text("omega_1") == "ω₁" and symbol_text("theta1") == "θ₁"


def test_the_characteristic_equation_is_written_with_the_shown_K(runner, tmp_path):
    """The Cartesian spring pendulum, every value a symbol: by hand, at an equilibrium (0, y₀) the spring's length
    is r₀ = |y₀|, K = diag(k(1 − L/r₀), k), M = diag(m, m), so det(K − ω²M) = (k(1 − L/r₀) − mω²)(k − mω²). The
    working writes its second factor k − m·ω², as its K shows K₂₂ = k, not the Hessian's three terms."""
    text = (PROBLEMS_DIR / "cartesian-spring-pendulum.txt").read_text(encoding="utf-8")
    text = text.replace("parameters: m = 1, k = 100, L = 1, g = 9.81", "parameters: m, k, L, g")
    plain = _run(runner, tmp_path, text, "derive", "--show-steps", "--format", "plain")
    lines = plain.splitlines()
    equation = lines[lines.index(next(x for x in lines if x.startswith("# Characteristic equation"))) + 1]
    assert "(k - m·ω²)" in equation and ")²" not in equation
    doc = json.loads(_run(runner, tmp_path, text, "derive", "--show-steps", "--json"))
    step = next(s for s in doc["steps"] if s["title"] == "Characteristic equation")["formula"]
    lhs = read_back(step["expr"], doc["symbols"]).lhs
    names = {x.name: x for x in lhs.free_symbols}
    y0 = read_back(doc["equilibrium"]["values"]["y"]["expr"], doc["symbols"])
    y0 = y0.xreplace({x: names[x.name] for x in y0.free_symbols if x.name in names})
    m, k, L, w = (names[n] for n in ("m", "k", "L", "omega"))
    r0 = sp.Abs(y0)
    hand = (k * (1 - L / r0) - m * w**2) * (k - m * w**2)
    rng = random.Random(11)
    for _ in range(10):
        point = {s: rng.uniform(0.2, 3.0) for s in lhs.free_symbols | y0.free_symbols}
        assert float(lhs.xreplace(point)) == pytest.approx(float(hand.xreplace(point)), rel=1e-9, abs=1e-9)
