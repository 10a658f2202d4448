"""Issue 25, point 5: LaTeX a teacher can hand out. The slow every-problem pdflatex check (no box over
10 pt too wide) is tests/test_parity.py::test_latex_of_every_problem_fits_the_page; these are its parts."""

from __future__ import annotations

import re

import sympy as sp
from conftest import PROBLEMS_DIR, load

from vibcalc import answers as rp
from vibcalc.render import RenderOptions, render
from vibcalc.render import latex_lines as ll
from vibcalc.render import text as tx


def _latex(report) -> str:
    return render(report, "latex", RenderOptions())


def _environments(tex: str) -> dict[str, str]:
    """Each step's title → the environment its equations are set in."""
    found = re.findall(r"\\subsection\*\{([^}]*)\}\n(?:\\emph\{.*\}\n)?\\begin\{(align\*?)\}", tex)
    return dict(found)


def test_only_the_equations_worth_citing_are_numbered():
    tex = _latex(rp.derivation(load(PROBLEMS_DIR / "pulley.txt"), show_steps=True))
    env = _environments(tex)
    for cited in ("Lagrange's equations", "Linearized equations of motion", "Characteristic equation"):
        assert env[cited] == "align", cited
    assert env["Natural frequencies"] == "align"
    for listed in ("Generalized coordinates", "Kinetic energy of each element", "Eliminated by substitution"):
        assert env[listed] == "align*", listed


def test_det_is_set_in_math():
    tex = _latex(rp.derivation(load(PROBLEMS_DIR / "pulley.txt"), show_steps=True))
    assert r"$\det(K - \omega ^{2} M)$ = 0" in tex
    assert "det($" not in tex


def test_a_long_sum_is_broken_at_its_signs_into_lines_that_fit():
    x = sp.symbols("a0:40")
    expr = sp.Add(*[s * sp.cos(s) for s in x])
    fragments = ll.broken(expr, 250, tx.latex)
    assert len(fragments) > 3
    assert all(ll.width(f) <= 250 for f in fragments)
    assert " ".join(fragments) == tx.latex(expr)  # the same formula, cut at its plus signs


def test_a_long_closed_form_is_set_below_the_table():
    """The final table of a cart pendulum on a spring keeps its numbers; its long closed forms go below it."""
    text = (
        "coordinates: x, theta\nparameters: M = 2, m = 1, l = 1, g = 9.81, k = 50\npoint C = (x, 0)\n"
        "point P = C + (l*sin(theta), -l*cos(theta))\nmass M at C\nmass m at P\nspring k stretch x\ngravity g\n"
    )
    report = rp.frequencies(load(text, "cart.txt"))
    tex = _latex(report)
    table = tex[tex.index(r"\begin{tabular}") : tex.rindex(r"\end{tabular}")]
    assert "below" in table and r"\sqrt" not in table
    after = tex[tex.rindex(r"\end{tabular}") :]
    assert "closed form, mode 1" in after and "closed form, mode 2" in after and r"\begin{align*}" in after
    for row in table.splitlines():
        if "&" in row:
            assert ll.width(r"\text{" + row.replace("&", " ") + "}") < ll.TEXT_WIDTH


def test_greek_coordinate_names_in_a_table_are_latex_commands(runner):
    """A Timoshenko beam's simulate table lists ψ(L/4) …: pdflatex stops at a bare ψ (the slow
    test_latex_of_every_problem_compiles found it), so each Greek letter is its command."""
    from vibcalc.cli import app

    out = runner.invoke(
        app, ["simulate", str(PROBLEMS_DIR / "timoshenko-beam.txt"), "--format", "latex", "--until", "0.2"]
    )
    assert out.exit_code == 0, out.output
    assert r"${\psi}(L/4)$" in out.stdout
    body = out.stdout.split(r"\begin{document}")[1]
    assert not any(ord(c) > 127 for c in body), sorted({c for c in body if ord(c) > 127})


def test_units_in_a_caption_are_upright_text_and_symbols_stay_math():
    """A note's "rad/s" was set rad/$s$ (the unit's s a math-italic symbol); the column headings write
    [rad/s] as text: every unit the same way, while a ratio of symbols (k/m) stays math."""
    from vibcalc.render.latex import math_text

    assert math_text("within about 0.14 rad/s of the limit") == "within about 0.14 rad/s of the limit"
    assert math_text("grows at 0.3 1/s") == "grows at 0.3 1/s"
    assert math_text("α in rad/s² here") == r"$\alpha$ in rad/s$^{2}$ here"
    assert "$" in math_text("k/m") and "rad/s" not in math_text("k/m")
    assert math_text("of T") == "of $T$"  # a lone letter is still a symbol


def test_a_member_note_writes_rad_per_second_upright():
    """a member carrying a spring and a mass notes the frequency's reach "within about … rad/s": no rad/$s$."""
    page = _latex(rp.frequencies(load(PROBLEMS_DIR / "cantilever-spring-mass.txt")))
    assert "rad/$s$" not in page and "1/$s$" not in page
