"""Numbers in the working (issue 25 point 3): M, K and det(K − ω²M) = 0 with the file's values put in, checked
against hand-built numpy matrices; the rounding for the eye happens once, after the last operation."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from conftest import PROBLEMS_DIR, load


def _steps(name):
    from vibcalc.answers import derivation

    answer = derivation(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    return {step.title: step for step in answer.steps}


def _read(matrix):
    """A shown matrix as the reader reads it: each entry's printed digits."""
    return np.array([[float(sp.sstr(e)) for e in row] for row in matrix.tolist()])


def test_coupled_pendulums_matrices_and_characteristic_equation_in_numbers():
    # m = 1, l = 1, g = 9.81, k = 5: M = m l² I, K = [[mgl + kl², −kl²], [−kl², mgl + kl²]], by hand
    M = np.eye(2)
    K = np.array([[9.81 + 5, -5], [-5, 9.81 + 5]])
    steps = _steps("coupled-pendulums")
    assert _read(steps["Mass matrix"].formula[1].rhs) == pytest.approx(M, rel=1e-12)
    assert _read(steps["Stiffness matrix"].formula[1].rhs) == pytest.approx(K, rel=1e-12)
    lhs = steps["Characteristic equation"].formula[1].lhs.doit()
    (omega,) = lhs.free_symbols
    # det(K − ω²M) with m l² = 1: its coefficients in ω² are numpy's characteristic polynomial of M⁻¹K
    coefficients = [float(sp.sstr(c)) for c in sp.Poly(lhs, omega).all_coeffs()[::2]]
    assert coefficients == pytest.approx(list(np.poly(np.linalg.solve(M, K))), rel=1e-12)


def test_a_number_is_rounded_for_the_eye_only_after_the_arithmetic():
    from vibcalc.steps import shown_number

    assert str(shown_number(sp.Rational(981, 100))) == "9.81"
    assert shown_number(sp.Rational(4, 2)) == 2 and str(shown_number(sp.Rational(1, 3))) == "0.3333333333"
    # 14.81² − 25 = 194.3361 exactly: multiplied before rounding, it keeps every digit
    step = _steps("coupled-pendulums")["Characteristic equation"]
    assert "194.3361" in sp.sstr(step.formula[1].lhs) and "29.62*" in sp.sstr(step.formula[1].lhs)


def test_the_deviation_from_an_equilibrium_found_in_numbers_has_the_equilibriums_digits():
    """A pendulum pulled by a preloaded spring (a student's file): its equilibrium θ₀ is found in numbers.
    The deviation's line δ_θ = θ − θ₀ gives θ₀ to the digits the Equilibria line gives, not the double's 15
    (θ − 0.160866057804959 beside θ = 0.16086605780496), and both are θ₀ to their last digit: by hand
    V(θ) = −mgl cos θ + k(|P − A| − l₀)²/2, whose root of V'(θ) mpmath finds at 30 digits."""
    import mpmath

    from vibcalc.answers import derivation

    text = (
        "coordinates: theta\nparameters: m = 1, l = 1, k = 40, d = 0.5, l0 = 0.3, g = 9.81\n"
        "point P = (l*sin(theta), -l*cos(theta))\npoint A = (d, -l)\nmass m at P\n"
        "spring k between P and A length l0\ngravity g\n"
    )
    steps = {step.title: step for step in derivation(load(text), show_steps=True).steps}
    (shown,) = (f.rhs for f in steps["Equilibria"].formula[0])
    (deviation,) = steps["Deviation from the equilibrium"].formula
    written = sp.sstr(deviation.rhs)
    assert written == f"theta - {sp.sstr(shown)}", written
    mpmath.mp.dps = 30
    m, l, k, d, l0, g = 1, 1, 40, mpmath.mpf("0.5"), mpmath.mpf("0.3"), mpmath.mpf("9.81")

    def V(th):
        return (
            -m * g * l * mpmath.cos(th)
            + k * (mpmath.hypot(l * mpmath.sin(th) - d, l - l * mpmath.cos(th)) - l0) ** 2 / 2
        )

    root = mpmath.findroot(lambda th: mpmath.diff(V, th), 0.16)
    digits = sp.sstr(shown)
    half_unit = 0.5 * 10 ** -(len(digits.split(".")[1]))
    assert abs(float(digits) - float(root)) <= half_unit, (digits, root)
