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
