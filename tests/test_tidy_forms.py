"""Issue 25, point 4: the working's forms and labels as a textbook writes them (the numbers are unchanged)."""

from __future__ import annotations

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
