"""Each format carries the same results: TSV, units, Markdown and LaTeX for every command."""

from __future__ import annotations

import csv
import io
import json
import math
import re

import pytest
from conftest import PROBLEMS_DIR

from vibcalc.cli import app

TWO = str(PROBLEMS_DIR / "two-mass-three-springs.txt")


def test_tsv_has_one_header_row_and_tab_separated_fields(runner):
    result = runner.invoke(app, ["freq", TWO, "--format", "tsv"])
    rows = list(csv.reader(io.StringIO(result.stdout), delimiter="\t"))
    assert rows[0][:4] == ["mode", "kind", "omega_rad_s", "f_hz"]
    assert all(len(row) == len(rows[0]) for row in rows)
    assert [float(row[2]) for row in rows[1:]] == pytest.approx([10.0, math.sqrt(300)])
    assert not any(line.startswith("#") for line in result.stdout.splitlines())


@pytest.mark.parametrize("fmt", ["table", "plain", "markdown", "latex", "json"])
def test_rpm_everywhere(runner, fmt):
    result = runner.invoke(app, ["freq", TWO, "--unit", "rpm", "--format", fmt])
    assert result.exit_code == 0
    rpm = 10 * 60 / (2 * math.pi)  # 95.4930 rpm
    if fmt == "json":
        frequency = json.loads(result.stdout)["modes"][0]["frequency"]
        assert frequency["unit"] == "rpm" and frequency["value"] == pytest.approx(rpm)
    else:
        assert "95.49" in result.stdout
        assert "rpm" in result.stdout


@pytest.mark.parametrize("command", ["check", "freq", "modes", "verify", "derive"])
def test_markdown_and_latex_for_every_command(runner, command):
    for fmt in ("markdown", "latex"):
        result = runner.invoke(app, [command, TWO, "--format", fmt])
        assert result.exit_code == 0, result.stderr
        first = result.stdout.splitlines()[0]
        assert first.startswith("# Two masses") if fmt == "markdown" else first.startswith("% vibcalc")


def test_latex_escapes_user_text(runner):
    text = "title: 50% of a $5 & #1 {x}\ncoordinates: x\nparameters: m = 1, k = 1\nmass m at x\nspring k stretch x\n"
    result = runner.invoke(app, ["freq", "-", "--format", "latex"], input=text)
    assert r"\section*{\raggedright 50\% of a \$5 \& \#1 \{x\}}" in result.stdout


def test_latex_keeps_an_options_two_hyphens_and_an_en_dash_its_own():
    from vibcalc.render.latex import escape

    assert escape("(--modes 2)") == "(-{}-modes 2)"  # TeX would set '--' as an en dash
    assert escape("a–b") == "a--b"
    assert "--modes" not in escape("the 2 lowest of 3 modes (--modes 2)")


def test_latex_sets_comparisons_in_text_as_math():
    from vibcalc.render.latex import escape, math_text

    # without T1 font encoding (the page loads none) TeX's text font has ¡ and ¿ where < and > are
    assert escape("r > 0, x < 1, y ≥ 2") == r"r $>$ 0, x $<$ 1, y $\ge$ 2"
    assert math_text("stable if g·m > k·l₀").startswith(r"stable if $g \cdot m > k \cdot l")  # one formula


def test_markdown_shapes_table(runner):
    result = runner.invoke(app, ["modes", TWO, "--format", "markdown"])
    assert "**Mode shapes (largest component 1)**" in result.stdout
    assert "| $x_{1}$ | 1 | 1 |" in result.stdout


# ---- issue 9 item 2: every format draws the same document -----------------------------------

DAMPED = str(PROBLEMS_DIR / "damped-oscillator.txt")
INVERTED = str(PROBLEMS_DIR / "inverted-pendulum.txt")
PULLEY = str(PROBLEMS_DIR / "pulley.txt")
SPRING_PENDULUM = str(PROBLEMS_DIR / "spring-pendulum.txt")


@pytest.mark.parametrize("fmt", ["markdown", "latex"])
def test_damped_freq_shows_zeta_and_omega_d(runner, fmt):
    # damped-oscillator: m = 1, k = 100, c = 2 → ζ = c/(2√(km)) = 0.1, ω_d = 10·√(1 − 0.01)
    out = runner.invoke(app, ["freq", DAMPED, "--format", fmt]).stdout
    assert re.search(r"(^|[ |&])0\.10*( |$)", out, re.M)  # ζ = 0.1 to the digits its bound supports
    assert f"{10 * math.sqrt(0.99):.6g}" in out
    assert "zeta" in out or "ζ" in out


@pytest.mark.parametrize("fmt", ["markdown", "latex"])
def test_f_in_hz_is_shown(runner, fmt):
    out = runner.invoke(app, ["freq", TWO, "--format", fmt]).stdout
    assert "[Hz]" in out and f"{10 / (2 * math.pi):.6g}" in out


def test_latex_verify_shows_predicted_simulated_and_verdict(runner):
    out = runner.invoke(app, ["verify", DAMPED, "--format", "latex"]).stdout
    assert "predicted" in out and "simulated" in out
    assert f"{10 * math.sqrt(0.99):.8g}" in out
    assert "Verdict: pass" in out


def test_markdown_verify_has_a_verdict(runner):
    out = runner.invoke(app, ["verify", DAMPED, "--format", "markdown"]).stdout
    assert "**Verdict: pass**" in out and "| pass |" in out


def test_latex_modes_shows_mode_shapes(runner):
    out = runner.invoke(app, ["modes", TWO, "--format", "latex"]).stdout
    assert "Mode shapes" in out and "0.707107" in out and "-0.707107" in out


def test_markdown_check_lists_parameters(runner):
    out = runner.invoke(app, ["check", PULLEY, "--format", "markdown"]).stdout
    assert "**Parameters**" in out
    assert "| $I_{c}$ | 0.02 |" in out and "| $k$ | $800$ |" in out


def test_modes_tsv_labels_its_tables(runner):
    out = runner.invoke(app, ["modes", TWO, "--format", "tsv"]).stdout
    blocks = out.strip().split("\n\n")
    assert [b.splitlines()[0] for b in blocks] == [
        "[modes]",
        "[closed-form-shapes]",
        "[shapes]",
        "[mass-normalised-shapes]",
    ]
    for b in blocks:
        rows = [line.split("\t") for line in b.splitlines()[1:]]
        assert all(len(row) == len(rows[0]) for row in rows)


INVERTED = "coordinates: theta\nparameters: m, l, g\npoint P = (l*sin(theta), -l*cos(theta))\n"
INVERTED += "mass m at P\ngravity g\nabout theta = pi\n"


@pytest.mark.parametrize(
    "fmt, label, form",
    [
        ("table", "σ closed form", "√(g/l)"),
        ("plain", "growth_rate_closed_form", "√(g/l)"),
        ("tsv", "growth_rate_closed_form", "sqrt(g/l)"),
        ("markdown", "σ closed form", r"\sqrt{\frac{g}{l}}"),
        ("latex", r"$\sigma$ closed form", r"\sqrt{\frac{g}{l}}"),
        ("html", "σ closed form", "<msqrt><mrow><mfrac><mi>g</mi><mi>l</mi></mfrac></mrow></msqrt>"),
    ],
)
def test_unstable_closed_form_is_the_growth_rate_in_every_format(runner, fmt, label, form):
    """Upright, θ'' = (g/l)θ by hand: s = ±σ with σ = √(g/l), and no real ω. Every format shows σ under a
    growth rate's label and no ω closed form (until now plain wrote i·√(g/l) as ω, JSON √(g/l))."""
    out = runner.invoke(app, ["freq", "-", "--format", fmt], input=INVERTED).stdout
    assert label in out and form in out
    assert "i·√" not in out and r"i \sqrt" not in out and "I*sqrt" not in out and "<mi>i</mi>" not in out


def test_unstable_closed_form_in_json_and_q_is_the_growth_rate(runner):
    import sympy as sp

    doc = json.loads(runner.invoke(app, ["freq", "-", "--json"], input=INVERTED).stdout)
    mode = doc["modes"][0]
    assert mode["kind"] == "unstable" and mode["closed_form"] is None  # ω² = −g/l: no real ω
    g, l = sp.symbols("g l", positive=True)
    local = {"g": g, "l": l}
    sigma = sp.parse_expr(mode["growth_rate_closed_form"]["expr"], local_dict=local)
    assert sp.simplify(sigma - sp.sqrt(g / l)) == 0  # σ² = g/l, by hand
    assert sp.simplify(sp.parse_expr(mode["omega_squared"]["expr"], local_dict=local) + g / l) == 0
    quiet = runner.invoke(app, ["freq", "-", "-q"], input=INVERTED).stdout
    assert quiet.strip() == "+sqrt(g/l)"  # its real eigenvalue s = +σ, signed as a number's line is


def test_unstable_mode_steps_name_the_growth_rate(runner):
    out = runner.invoke(app, ["derive", "-", "--show-steps", "--format", "plain"], input=INVERTED).stdout
    assert "σ₁ = √(g/l)" in out and "ω₁ = √(g/l)" not in out


DAMPED_TEXT = "coordinates: x\nparameters: m = 1, k = 100, c = 2\nmass m at x\nspring k stretch x\ndamper c rate x'\n"


@pytest.mark.parametrize(
    "fmt, form", [("plain", "c/(2·√(k)·√(m))"), ("table", "c/(2·√(k)·√(m))"), ("tsv", "c/(2*sqrt(k)*sqrt(m))")]
)
def test_zeta_closed_form_is_shown_beside_its_number(runner, fmt, form):
    """With values, the text formats showed ζ's closed form as "-" while JSON had it: ζ = c/(2√(km)) by
    hand, 0.1 at m = 1, k = 100, c = 2; both are in every format now."""
    import sympy as sp

    out = runner.invoke(app, ["freq", "-", "--format", fmt], input=DAMPED_TEXT).stdout
    assert form in out and "0.100000" in out
    doc = json.loads(runner.invoke(app, ["freq", "-", "--json"], input=DAMPED_TEXT).stdout)
    m, k, c = sp.symbols("m k c", positive=True)
    zeta = sp.parse_expr(doc["modes"][0]["zeta_closed_form"]["expr"], local_dict={"m": m, "k": k, "c": c})
    assert sp.simplify(zeta - c / (2 * sp.sqrt(k * m))) == 0 and doc["modes"][0]["zeta"] == pytest.approx(0.1)


HANGING = "coordinates: x\nparameters: m = 2, k = 100, g = 9.81\nmass m at x\nspring k stretch x\ngravity g along x\n"


@pytest.mark.parametrize(
    "fmt, shown",
    [
        ("plain", "x=g·m/k={}"),
        ("table", "x = g·m/k ≈ {}"),
        ("markdown", "≈ {}"),
        ("latex", r"\approx {}"),
        ("html", "≈ {}"),
    ],
)
def test_an_equilibriums_closed_form_has_its_number_beside_it(runner, fmt, shown):
    """A hanging mass rests at x = mg/k (by hand: 2·9.81/100 = 0.1962); only JSON gave that number, the
    text formats the closed form alone. An equilibrium that is a number already (θ = 0) gets none."""
    by_hand = 2 * 9.81 / 100
    out = runner.invoke(app, ["freq", "-", "--format", fmt], input=HANGING).stdout
    assert shown.format(f"{by_hand:.4g}") in out
    doc = json.loads(runner.invoke(app, ["freq", "-", "--json"], input=HANGING).stdout)
    assert doc["equilibrium"]["values"]["x"]["value"] == pytest.approx(by_hand, rel=1e-15)
    upright = runner.invoke(
        app, ["freq", "-", "--format", fmt], input=INVERTED.replace("m, l, g", "m = 1, l = 1, g = 9.81")
    )
    assert "3.14159" in upright.stdout and "= 0 ≈" not in upright.stdout and "0=0" not in upright.stdout


@pytest.mark.parametrize("fmt", ["plain", "tsv"])
def test_check_gives_every_parameters_number(runner, fmt):
    """`m = 3` showed "-" under check's number column, beside π² ≈ 9.8696: every value has its number now,
    the one JSON gives (3, π² = 9.8696044…, 981/100 = 9.81), and a parameter without a value none."""
    text = "coordinates: x\nparameters: m = 3, k = pi^2, g = 9.81, c\nmass m at x\nspring k stretch x\n"
    out = runner.invoke(app, ["check", "-", "--format", fmt], input=text).stdout
    rows = {r[0]: r for r in (line.split("\t" if fmt == "tsv" else " ") for line in out.splitlines()) if len(r) == 3}
    assert float(rows["m"][2]) == 3.0 and float(rows["g"][2]) == 9.81
    assert float(rows["k"][2]) == pytest.approx(math.pi**2, rel=1e-9)
    assert rows["c"][2] == "-" or rows["c"][2] == ""


# ---- item 3: notation ----------------------------------------------------------------------


def test_plain_uses_superscripts_and_dots_and_ascii_on_request(runner):
    out = runner.invoke(app, ["derive", SPRING_PENDULUM, "--show-steps", "--format", "plain"]).stdout
    assert "**" not in out and "theta'" not in out
    assert "T = m·r²·θ̇²/2 + m·ṙ²/2" in out
    assert "l0" not in out.replace("l0 ", "")  # l₀, not l0, in the working (the file's own text aside)
    ascii_out = runner.invoke(app, ["derive", SPRING_PENDULUM, "--show-steps", "--format", "plain", "--ascii"]).stdout
    assert "T = m*r**2*theta'**2/2 + m*r'**2/2" in ascii_out


def test_headings_are_in_greek(runner):
    out = runner.invoke(app, ["derive", SPRING_PENDULUM, "--show-steps", "--format", "markdown"]).stdout
    assert "Lagrange's equation for θ" in out and "equation for theta" not in out
    table = runner.invoke(app, ["freq", SPRING_PENDULUM, "--format", "table"]).stdout
    assert "l₀" in table and "l0" not in table.split("\n", 1)[1].replace("stretch r - l0", "")


# ---- item 8: LaTeX -------------------------------------------------------------------------


def test_latex_is_a_complete_document_unless_a_fragment_is_asked_for(runner):
    full = runner.invoke(app, ["derive", PULLEY, "--show-steps", "--format", "latex"]).stdout
    assert r"\documentclass{article}" in full and full.rstrip().endswith(r"\end{document}")
    assert r"\begin{align}" in full  # numbered equations
    body = runner.invoke(app, ["derive", PULLEY, "--show-steps", "--format", "latex", "--fragment"]).stdout
    assert r"\documentclass" not in body and r"\end{document}" not in body
    assert "'spring" not in full and r"\surd" not in full
    assert (
        r"V_{\mathrm{eff}}"
        in runner.invoke(
            app, ["derive", str(PROBLEMS_DIR / "rotating-hoop.txt"), "--show-steps", "--format", "latex"]
        ).stdout
    )


# ---- item 4: the linearization step, as the note's Eqs. 11–13 ----------------------------------


def _steps(runner, path):
    data = json.loads(runner.invoke(app, ["derive", path, "--show-steps", "--json"]).stdout)
    names = {key: entry["name"] for key, entry in data.get("symbols", {}).items()}

    def named(formula):  # expr strings use the keys of the JSON's symbol table (docs/json.md)
        if isinstance(formula, list):
            return [named(f) for f in formula]
        if isinstance(formula, dict) and "expr" in formula:
            text = formula["expr"]
            for key in sorted(names, key=len, reverse=True):
                if key != names[key]:
                    text = re.sub(rf"\b{re.escape(key)}\b", names[key], text)
            return {**formula, "expr": text}
        return formula

    return {step["title"]: named(step["formula"]) for step in data["steps"]}


def test_linearization_shows_deviation_and_the_linear_equations_of_the_note(runner):
    import sympy as sp

    steps = _steps(runner, SPRING_PENDULUM)
    titles = list(steps)
    assert titles.index("Deviation from the equilibrium") < titles.index("Linearized equations of motion")
    assert titles.index("Linearized equations of motion") < titles.index("Characteristic equation")
    m, k, g, l0, r, t = sp.symbols("m k g l0 r t")
    (deviation,) = steps["Deviation from the equilibrium"]
    lhs, rhs = deviation["expr"].removeprefix("Eq(").removesuffix(")").split(", ", 1)
    assert lhs == "delta_r" and sp.simplify(sp.sympify(rhs) - (r - l0 - m * g / k)) == 0  # ρ = r − l₀ − mg/k
    rho, theta = sp.Function("delta_r")(t), sp.Function("theta")(t)
    note = [m * rho.diff(t, 2) + k * rho, (l0 + m * g / k) * theta.diff(t, 2) + g * theta]  # Eqs. 12, 13
    for formula, expected in zip(steps["Linearized equations of motion"], note):
        ours = sp.sympify(formula["expr"], locals={"delta_r": sp.Function("delta_r"), "theta": sp.Function("theta")})
        ratio = sp.simplify(ours.lhs / expected)
        assert ratio.free_symbols <= {m, k, g, l0} and not ratio.has(t)  # the same equation, up to a factor


def test_lagrange_equations_in_textbook_order(runner):
    out = runner.invoke(app, ["derive", SPRING_PENDULUM, "--show-steps", "--format", "plain"]).stdout
    # the note's Eq. 9: m r̈ − m r θ̇² + k(r − l₀) − m g cos θ = 0: inertia first, loads last
    line = next(x for x in out.splitlines() if x.startswith("m·r̈"))
    assert line.index("θ̇²") < line.index("k·r") and line.endswith("- k·l₀ = 0")


# ---- item 10: T and V element by element, then summed (the note's Solution 1) -----------------


def test_energies_element_by_element_then_summed(runner):
    import sympy as sp

    steps = _steps(runner, PULLEY)
    titles = list(steps)
    assert titles.index("Kinetic energy of each element") + 1 == titles.index("Kinetic energy")
    assert titles.index("Potential energy of each element") + 1 == titles.index("Potential energy")
    m, k, g, a, I_c, t = sp.symbols("m k g a I_c t")
    x = sp.Function("x")(t)
    names = {"x": sp.Function("x"), "Derivative": sp.Derivative}

    def terms(title):
        return {f["label"]: sp.sympify(f["expr"], locals=names) for f in steps[title]}

    kinetic, potential = terms("Kinetic energy of each element"), terms("Potential energy of each element")
    assert sp.simplify(kinetic["mass m at x"] - m * x.diff(t) ** 2 / 2) == 0  # ½ m ẋ²
    assert sp.simplify(kinetic["rotor I_c angle theta"] - I_c * (x.diff(t) / a) ** 2 / 2) == 0  # ½ I_c (ẋ/a)²
    assert sp.simplify(potential["gravity g along x (on mass m at x)"] + m * g * x) == 0  # V₁ = −m g x
    assert sp.simplify(potential["spring k stretch y"] - k * x**2 / 2) == 0  # V₂ = ½ k y², y = x


@pytest.mark.parametrize(
    "args",
    [
        ["derive", "pulley.txt", "--show-steps"],
        ["freq", "heavy-top.txt"],
        ["derive", "heavy-top.txt", "--show-steps"],
        ["backbone", "duffing-hardening.txt"],
    ],
)
def test_ascii_is_pure_ascii_headings_and_notes_too(runner, args):
    """--ascii promises pure ASCII plain output (README, --help): the '#' headings and notes as well as the
    formulas (a new user found θ, Σ, ½, q̈ and M⁻¹ in them)."""
    args = [args[0], str(PROBLEMS_DIR / args[1]), *args[2:]]
    result = runner.invoke(app, [*args, "--format", "plain", "--ascii"])
    assert result.exit_code == 0, result.output
    result.stdout.encode("ascii")  # raises on any character past ASCII
    assert result.stdout.strip()


# ---- a member's equation of motion as a person writes it, in every format ---------------------------


def _member_derivations():
    from conftest import CONTINUOUS

    return [p for p in CONTINUOUS if re.search(r"^(beam|string|rod|shaft|cable) ", p.read_text("utf-8"), re.M)]


@pytest.mark.parametrize("path", _member_derivations(), ids=lambda p: p.stem)
def test_a_members_derivatives_are_written_as_a_person_writes_them(path):
    """No sympy notation (``Derivative(w(x, t), (x, 4))``) in any format of a bundled member's derive; the
    dots of ẅ over w alone in LaTeX (not over ``w(x, t)``)."""
    from conftest import load

    from vibcalc import answers as rp
    from vibcalc.render import RenderOptions, render

    report = rp.derivation(load(path), show_steps=True)
    for fmt in ("plain", "table", "markdown", "latex"):
        text = render(report, fmt, RenderOptions())
        assert "Derivative(" not in text, fmt
        assert not re.search(r"\\d+dot\{\w+\{\\left", text), fmt  # \ddot{w{\left(x,t \right)}}
    ascii_text = render(report, "plain", RenderOptions(ascii=True))
    formulas = [line for line in ascii_text.splitlines() if not line.startswith("#")]  # not the steps' prose
    assert not [line for line in formulas if "Derivative(" in line or "∂" in line]


def test_the_tip_inertia_beam_reads_as_written(runner):
    """The cantilever with a tip mass and disc: EI·∂⁴w/∂x⁴ + rhoA·ẅ = 0, as a textbook writes it."""
    path = str(PROBLEMS_DIR / "cantilever-tip-inertia.txt")
    out = {
        fmt: runner.invoke(app, ["derive", path, "--show-steps", "--format", fmt]).stdout
        for fmt in ("plain", "markdown", "latex")
    }
    assert "EI·∂⁴w/∂x⁴ + rhoA·ẅ = 0" in out["plain"]
    ascii_out = runner.invoke(app, ["derive", path, "--show-steps", "--format", "plain", "--ascii"]).stdout
    assert "EI*d^4w/dx^4 + rhoA*w'' = 0" in ascii_out
    for fmt in ("markdown", "latex"):
        assert r"\mathit{rhoA} \cdot \ddot{w}{\left(x,t \right)}" in out[fmt], fmt
        assert r"\mathit{EI} \cdot \frac{\partial^{4}}{\partial x^{4}}" in out[fmt], fmt


def test_a_lumped_problems_multi_letter_name_is_one_word_too():
    """nnm-two-dof's cubic spring knl: \\mathit{knl} · x₁⁴, not k·n·l·x₁⁴, as ``knl x_{1}^{4}`` reads."""
    from conftest import load

    from vibcalc import answers as rp
    from vibcalc.render import RenderOptions, render

    tex = render(rp.derivation(load(PROBLEMS_DIR / "nnm-two-dof.txt"), show_steps=True), "latex", RenderOptions())
    assert r"\frac{\mathit{knl} \cdot x_{1}^{4}}{4}" in tex
    assert "knl x_" not in tex


def test_a_name_of_several_letters_before_its_subscript_is_one_word(runner, tmp_path):
    """th1, th2 (a student's double pendulum): \\dot{\\mathit{th}}_{1}, the rate of the word th with subscript 1,
    as docs/steps.md promises for zs, not \\dot{th}_{1}, which reads as t times the rate of h; and --ascii writes
    the rate x1' on both sides of ∂L/∂ẋ₁ = m₁·ẋ₁ (not dL/dx'1 = m1*x1')."""
    problem = tmp_path / "th.txt"
    problem.write_text(
        "coordinates: th1, th2\nparameters: m = 1, l = 1, g = 9.81\npoint P1 = (l*sin(th1), -l*cos(th1))\n"
        "point P2 = P1 + (l*sin(th2), -l*cos(th2))\nmass m at P1\nmass m at P2\ngravity g\n",
        encoding="utf-8",
    )
    tex = runner.invoke(app, ["derive", str(problem), "--show-steps", "--format", "latex"]).stdout
    assert r"\ddot{\mathit{th}}_{1}" in tex and r"\sin{\left(\mathit{th}_{1} \right)}" in tex
    assert r"\dot{th}" not in tex and r"\ddot{th}" not in tex and "{th}_" not in tex.replace(r"\mathit{th}_", "")
    chain = tmp_path / "chain.txt"
    chain.write_text(
        "coordinates: x1\nparameters: m1 = 1, k = 4\nmass m1 at x1\nspring k stretch x1\n", encoding="utf-8"
    )
    ascii_out = runner.invoke(app, ["derive", str(chain), "--show-steps", "--format", "plain", "--ascii"]).stdout
    assert "dL/dx1' = m1*x1'" in ascii_out and "x'1" not in ascii_out


def test_every_equilibriums_stability_condition_is_written_as_the_tables_write_formulas(runner, tmp_path):
    """A bead on a hoop turning at W, every value a symbol: by hand V_eff = −mgR cos θ − mR²W² sin²θ/2, so θ = 0
    is stable iff g > R·W², and the off-axis θ = ±acos(g/(RW²)) (real only where RW² ≥ g) are stable iff
    R²W⁴ > g². Each equilibrium's line says its condition, in the tables' one-line form (R·W², not R*W**2)."""
    problem = tmp_path / "hoop.txt"
    problem.write_text(
        "coordinates: theta\nparameters: m, R, g, W\n"
        "point P = (R*sin(theta)*cos(W*t), R*sin(theta)*sin(W*t), -R*cos(theta))\nmass m at P\ngravity g\n",
        encoding="utf-8",
    )
    out = runner.invoke(app, ["freq", str(problem), "--format", "plain"]).stdout
    assert "# equilibrium theta=0 conditional: stable if g > R·W²" in out
    assert out.count("conditional: stable if R²·W⁴ > g²") == 2
    assert "**" not in out and "R*W" not in out
    steps = runner.invoke(app, ["derive", str(problem), "--show-steps", "--format", "plain"]).stdout
    assert "1: stable if g > R·W² (analysed)" in steps
