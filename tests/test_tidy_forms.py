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
