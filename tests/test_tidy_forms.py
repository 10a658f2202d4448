"""Issue 25, point 4: the working's forms and labels as a textbook writes them (the numbers are unchanged)."""

from __future__ import annotations

import pytest
from conftest import PROBLEMS_DIR, load

from vibcalc import answers as rp
from vibcalc.render import RenderOptions, render


def _working(name: str, fmt: str = "plain") -> str:
    problem = load(PROBLEMS_DIR / f"{name}.txt")
    return render(rp.derivation(problem, show_steps=True), fmt, RenderOptions())


def test_each_gravity_line_of_v_names_the_mass_it_acts_on():
    """One gravity statement gives a term of V for each mass: each line says which (the cart's, the bob's)."""
    text = _working("pendulum-on-cart")
    assert "gravity g (on mass M at C) = 0" in text
    assert "gravity g (on mass m at P) = -g·l·m·cos(θ)" in text
    assert "\ngravity g = " not in text


def test_the_generalized_coordinates_are_said_once():
    text = _working("pulley")
    heading = next(line for line in text.splitlines() if line.startswith("# Generalized coordinates"))
    assert heading.lower().count("generalized coordinates") == 1, heading


SHAKEN_PENDULUM = """title: Pendulum on a shaken pivot
coordinates: theta
parameters: m = 1, l = 1, g = 9.81, c = 0.1, Y = 0.01, w = 2
point S = (Y*cos(w*t), 0)
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
damper c rate l*theta'
"""


def test_an_angle_over_the_supports_length_is_no_transmissibility():
    """|Θ|/Y is in rad/m: a frequency response magnitude; only a length over Y is a transmissibility."""
    from conftest import load as read

    report = rp.forced_response(read(SHAKEN_PENDULUM, "shaken.txt"), points=20)
    assert report.response.angles == ("theta",)
    text = render(report, "plain", RenderOptions())
    assert "rad/m: a frequency response magnitude" in text
    assert "transmissibility = " not in text
    table = render(report, "table", RenderOptions(width=200))
    assert "transmissibility X/Y" not in table and "|theta|/Y" in table.replace("θ", "theta")


def test_a_length_over_the_supports_length_is_a_transmissibility():
    report = rp.forced_response(load(PROBLEMS_DIR / "base-excited-oscillator.txt"), points=20)
    assert report.response.angles == ()
    assert "transmissibility = |X|/Y for x" in render(report, "plain", RenderOptions())


def test_a_closed_form_has_its_minus_signs_pulled_out_in_every_format():
    """The disc in its track: √(2g/(3(R − r))), where √(-2·g/(-3·R+3·r)) was printed; the same value."""
    import sympy as sp

    report = rp.frequencies(load(PROBLEMS_DIR / "disc-in-circular-track.txt"))
    form = report.modes[0].closed_form
    g, R, r = (sp.Symbol(x, positive=True) for x in "gRr")
    assert sp.simplify(form - sp.sqrt(2 * g / (3 * (R - r)))) == 0  # the textbook's closed form
    assert "√(2·g/(3·(R-r)))" in render(report, "plain", RenderOptions())
    assert r"\sqrt{\frac{2 g}{3 \left(R - r\right)}}" in render(report, "latex", RenderOptions())
    data = report.to_dict()
    assert data["modes"][0]["closed_form"]["expr"] == "sqrt((2/3)*(g/(R - r)))"  # reads back as itself
    assert r"\frac{2 g}{3 \left(R - r\right)}" in render(report, "markdown", RenderOptions())
    html = render(report, "html", RenderOptions())
    assert "<mn>3</mn><mo>\u2062</mo><mrow><mo>(</mo><mrow><mi>R</mi><mo>\u2212</mo><mi>r</mi></mrow>" in html


CART_ON_A_SPRING = """title: Pendulum on a cart held by a spring
coordinates: x, theta
parameters: M = 2, m = 1, l = 1, g = 9.81, k = 50
point C = (x, 0)
point P = C + (l*sin(theta), -l*cos(theta))
mass M at C
mass m at P
spring k stretch x
gravity g
"""


def test_the_discriminant_of_a_quadratic_in_omega_squared_stays_factored():
    """ω² = ((M + m)g + kl ± √(((M + m)g + kl)² − 4Mgkl))/(2Ml), not the discriminant's six expanded terms;
    the frequencies are those of numpy's generalized eigenproblem of the hand-built M and K."""
    import numpy as np
    import sympy as sp
    from scipy.linalg import eigh

    report = rp.frequencies(load(CART_ON_A_SPRING, "cart.txt"))
    M, m, l, g, k = 2.0, 1.0, 1.0, 9.81, 50.0
    mass = np.array([[M + m, m * l], [m * l, m * l**2]])
    stiffness = np.array([[k, 0.0], [0.0, m * g * l]])
    expected = np.sqrt(eigh(stiffness, mass, eigvals_only=True))
    assert [md.omega for md in report.modes] == pytest.approx(sorted(expected), rel=1e-9)
    Ms, ms, ls, gs, ks = sp.symbols("M m l g k", positive=True)
    b = (Ms + ms) * gs + ks * ls
    for mode in report.modes:
        roots = mode.closed_form.args[0].atoms(sp.Pow)
        discriminant = next(p.base for p in roots if p.exp == sp.Rational(1, 2))
        assert sp.expand(discriminant - (b**2 - 4 * Ms * gs * ks * ls)) == 0
        assert len(sp.Add.make_args(discriminant)) == 2, discriminant  # b² − 4ac, as written
        value = float(mode.closed_form.subs({Ms: M, ms: m, ls: l, gs: g, ks: k}))
        assert value == pytest.approx(mode.omega, rel=1e-12)
