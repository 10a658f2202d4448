"""Issue 9, item 7: no floats in closed forms. Exact work stays exact (rationals, √2), and where the
equilibrium is known only in numbers the matrices are numbers throughout, not half a formula."""

from __future__ import annotations

import math

import pytest
import sympy as sp
from conftest import PROBLEMS, load

from vibcalc import answers as rp

ROD = """title: Uniform rod hinged at one end, a spring at its tip
coordinates: theta
parameters: m, L, k, g
body m, rod(m, L) at (L/2*sin(theta), -L/2*cos(theta)) angle theta
spring k between (L*sin(theta), -L*cos(theta)) and (L, -L)
gravity g
"""


def _floats(expr) -> set:
    return set() if expr is None else expr.atoms(sp.Float)


@pytest.mark.parametrize(
    "name", ["pulley", "hanging-mass", "compound-pendulum", "double-pendulum", "three-mass-chain", "spring-pendulum"]
)
def test_closed_forms_and_matrices_hold_no_float(name):
    report = rp.frequencies(load(next(p for p in PROBLEMS if p.stem == name)))
    for matrix in (report.findings.linear.matrices.mass, report.findings.linear.matrices.stiffness):
        assert not _floats(matrix), matrix
    closed = [md.closed_form for md in report.modes if md.closed_form is not None]
    assert closed, "a closed form is expected"
    for expr in closed:
        assert not _floats(expr), expr


def test_the_hinged_rod_with_a_spring_is_exact():
    """T = ½(m L²/4 + m L²/12) θ̇² = ½(m L²/3) θ̇²: M = m L²/3 exactly, no 0.3333."""
    problem = load(ROD)
    report = rp.frequencies(problem)
    m, L = (next(p.symbol for p in problem.parameters if p.name == n) for n in ("m", "L"))
    assert report.findings.linear.matrices.mass[0, 0] == m * L**2 / 3
    assert not _floats(report.findings.linear.matrices.stiffness) and not _floats(report.modes[0].closed_form)


def test_a_numeric_equilibrium_gives_numbers_not_half_a_formula():
    """Pendulum with a horizontal force F: tan θ₀ = F/(m g), K = l·√((m g)² + F²), M = m l² (by hand).

    Before: K = 0.454·F·l + 0.891·g·l·m, which reads as K's dependence on F and g and is not."""
    report = rp.frequencies(load(next(p for p in PROBLEMS if p.stem == "pendulum-horizontal-force")))
    m, l, g, F = 1.0, 1.0, 9.81, 5.0
    K, M = report.findings.linear.matrices.stiffness[0, 0], report.findings.linear.matrices.mass[0, 0]
    assert not K.free_symbols and not M.free_symbols
    assert float(K) == pytest.approx(l * math.hypot(m * g, F), rel=1e-10)
    assert float(M) == pytest.approx(m * l**2, rel=1e-12)
    assert report.modes[0].closed_form is None
    assert report.modes[0].omega == pytest.approx(math.sqrt(math.hypot(m * g, F) / (m * l)), rel=1e-9)
