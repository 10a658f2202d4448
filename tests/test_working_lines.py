"""The working drawn as a teacher writes it: the multiplier's value beside K (and K's label matching the
computation), a ∂D/∂q̇ line per coordinate, and the rate of a name of several letters written so that it
cannot be read as the rate of its last letter, in every format. Each number against a derivation by hand."""

from __future__ import annotations

import json

import pytest
import sympy as sp
from conftest import PROBLEMS_DIR
from typer.testing import CliRunner

from vibcalc.cli import app


def _run(problem: str, *options: str) -> str:
    result = CliRunner().invoke(app, ["derive", str(PROBLEMS_DIR / problem), "--show-steps", *options])
    assert result.exit_code == 0, result.output
    return result.stdout


def _steps(problem: str) -> dict:
    return {st["title"]: st for st in json.loads(_run(problem, "--json"))["steps"]}


def _read(expr: str, *symbols: sp.Symbol) -> sp.Basic:
    """A JSON ``expr`` (sympy's text; its names carry the schema's trailing ``_`` marks), in ``symbols``."""
    by_name = {str(s): s for s in symbols}
    done = sp.sympify(expr)
    return done.xreplace({s: by_name.get(s.name.rstrip("_"), s) for s in done.free_symbols})


def _multiplier_by_hand(f: sp.Expr, V: sp.Expr, q: list, at: dict) -> sp.Expr:
    """λ from the static equations of L = T − V + λ f at rest: ∂V/∂q = λ ∂f/∂q (one equation suffices
    where ∂f/∂q ≠ 0)."""
    for qi in q:
        gradient = f.diff(qi).subs(at)
        if gradient != 0:
            return sp.simplify(V.diff(qi).subs(at) / gradient)
    raise AssertionError("the constraint's gradient vanishes")


def test_point_on_circle_multiplier_and_the_stiffness_it_makes():
    """f = x² + y² − R², V = m g y, hanging at (0, −R): m g = λ·2y gives λ = −m g/(2R), and the tangent
    stiffness ∂²(V − λ f)/∂x² = −2λ = m g/R (the simple pendulum's m g/R per unit length along x)."""
    x, y, m, g, R = sp.symbols("x y m g R", positive=True)
    f, V = x**2 + y**2 - R**2, m * g * y
    lam = _multiplier_by_hand(f, V, [x, y], {x: 0, y: -R})
    stiffness = _steps("point-on-circle.txt")["Stiffness matrix"]
    assert "∂²(V_eff − λ·f)/∂q∂q" in stiffness["explanation"]
    shown_lam, shown_K = stiffness["formula"]
    assert shown_lam["label"] == "λ" and shown_lam["label_latex"] == r"\lambda"
    assert sp.simplify(_read(shown_lam["expr"], m, g, R) - lam) == 0
    assert shown_K["expr"].startswith("Eq(K, ")
    (row,) = json.loads(_run("point-on-circle.txt", "--json"))["matrices"]["stiffness"]["expr"]
    by_hand = (V - lam * f).diff(x, 2)  # on the tangent N = (1, 0)
    assert sp.simplify(_read(row[0], m, g, R) - by_hand) == 0


def test_bead_on_ellipse_multiplier_in_numbers():
    """f = x²/a² + y²/b² − 1, V = m g y, at (0, −b): λ = −m g b/2, with the file's numbers beside it."""
    x, y, m, g, a, b = sp.symbols("x y m g a b", positive=True)
    lam = _multiplier_by_hand(x**2 / a**2 + y**2 / b**2 - 1, m * g * y, [x, y], {x: 0, y: -b})
    assert "constraint x^2/a^2 + y^2/b^2 = 1" in (PROBLEMS_DIR / "bead-on-ellipse.txt").read_text()
    formulas = _steps("bead-on-ellipse.txt")["Stiffness matrix"]["formula"]
    shown = [_read(f["expr"], m, g, a, b) for f in formulas if f.get("label") == "λ"]
    assert len(shown) == 2  # exact, then in numbers
    assert sp.simplify(shown[0] - lam) == 0
    values = json.loads(_run("bead-on-ellipse.txt", "--json"))["parameters"]
    at = {s: values[str(s)]["value"] for s in (m, g, a, b)}
    assert float(shown[1]) == pytest.approx(float(lam.subs(at)), rel=1e-9)


def test_a_coordinate_named_lambda_leaves_the_multiplier_mu_in_every_label():
    steps = _steps("coordinate-named-lambda.txt")
    assert "+ μ ∂f/∂q" in steps["Lagrange's equations"]["explanation"]
    assert steps["Static equations"]["formula"][0]["label"].startswith("∂(V − μ·f)/∂")
    assert "∂²(V_eff − μ·f)/∂q∂q" in steps["Stiffness matrix"]["explanation"]


def test_rayleigh_line_per_coordinate():
    """D = c ẋ₁²/2 written by hand: ∂D/∂ẋ₁ = c ẋ₁, ∂D/∂ẋ₂ = 0; each coordinate's step shows it."""
    t, c = sp.Symbol("t"), sp.Symbol("c")
    x1, x2 = sp.Function("x1")(t), sp.Function("x2")(t)
    D = c * x1.diff(t) ** 2 / 2
    steps = _steps("damped-two-dof.txt")
    for name, q in (("x₁", x1), ("x₂", x2)):
        lines = {f["label"]: f["expr"] for f in steps[f"Lagrange's equation for {name}"]["formula"]}
        shown = _read(lines[f"∂D/∂{'ẋ₁' if name == 'x₁' else 'ẋ₂'}"], c)
        shown = shown.xreplace({f: {"x1": x1, "x2": x2}[f.func.__name__] for f in shown.atoms(sp.Function)})
        assert sp.simplify(shown - D.diff(q.diff(t))) == 0


def test_no_rayleigh_line_without_dissipation():
    lines = _steps("pulley.txt")["Lagrange's equation for x"]["formula"]
    assert [f["label"] for f in lines] == ["∂L/∂ẋ", "d/dt(∂L/∂ẋ)", "∂L/∂x"]


@pytest.mark.parametrize("fmt", ["plain", "table", "markdown", "latex", "html", "json"])
def test_rate_of_a_name_of_several_letters(fmt):
    """zs's rate is never drawn as z followed by ṡ (a dot over its last letter) in any format: text writes
    zs' (the file's own notation), LaTeX puts the dot over the whole word, \\dot{\\mathit{zs}}."""
    out = _run("quarter-car.txt", "--format", fmt)
    assert "zṡ" not in out and "s\u0307" not in out and "s\u0308" not in out
    if fmt in ("plain", "table"):
        assert "∂L/∂zs' = ms·zs'" in out
        assert "d/dt(∂L/∂zs') = ms·zs''" in out
    if fmt in ("latex", "markdown"):
        assert r"\frac{\partial L}{\partial \dot{\mathit{zs}}}" in out
        assert r"\dot{zs}" not in out
    if fmt == "html":
        assert "<mi>zs</mi><mo>′</mo>" in out
    if fmt == "json":
        assert r"\\partial \\dot{\\mathit{zs}}" in out
        assert "∂L/∂zs'" in out


def test_complex_eigenvalues_one_line_a_pair_to_the_digits_known():
    """damped-two-dof (m = 1, k = 100, c = 1: a spring k to the ground and one between the masses, the
    damper on the first): the state matrix [[0, I], [−K, −C]] built by hand, its eigenvalues by numpy. Each
    pair is one line s = a ± bi, and every digit printed is right: a, b within half a unit of the last."""
    import re

    import numpy as np

    m, k, c = 1.0, 100.0, 1.0
    M, K, C = np.diag([m, m]), np.array([[2 * k, -k], [-k, k]]), np.diag([c, 0.0])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    upper = sorted((s for s in np.linalg.eigvals(A) if s.imag > 0), key=lambda s: s.imag)
    out = _run("damped-two-dof.txt", "--format", "plain")
    pairs = re.findall(r"^s(\S+) = (-?[0-9.]+) ± ([0-9.]+)i$", out, flags=re.M)
    assert [p[0] for p in pairs] == ["₁,₂", "₃,₄"]
    for (_, a, b), s in zip(pairs, upper):
        for text, exact in ((a, s.real), (b, s.imag)):
            last = 10.0 ** -len(text.split(".")[1])
            assert abs(float(text) - exact) <= last / 2 + 1e-15, (text, exact)
    assert "·I" not in out
    assert r"s_{1,2} &= " in _run("damped-two-dof.txt", "--format", "latex")
    assert "<mo>±</mo>" in _run("damped-two-dof.txt", "--format", "html")
    step = _steps("damped-two-dof.txt")["Eigenvalues of the state matrix"]["formula"][0]
    roots = sp.sympify(step["expr"])
    assert isinstance(roots, sp.FiniteSet) and len(roots) == 2
    assert min(abs(complex(r) - upper[0]) for r in roots) < 1e-9
