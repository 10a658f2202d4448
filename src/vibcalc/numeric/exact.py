"""M and K of the numeric route's problems exactly, in fractions, at a point whose coordinates are multiples of
π/2 (where sin and cos of whole multiples of them are 0 or ±1): each entry then rounded once to a float, as
the general route rounds its exact rational matrices (:func:`~vibcalc.analysis.rational.as_float`).

>>> linear(("+", ("q", 0), ("*", ("c", Fraction(2)), ("q", 1))))
({0: Fraction(1, 1), 1: Fraction(2, 1)}, Fraction(0, 1))
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from vibcalc.numeric.reader import Expr, NumericProblem


class Doubt(Exception):
    """A step of the numeric route cannot vouch that the general route would give the same: it answers."""


def linear(e: Expr) -> tuple[dict[int, Fraction], Fraction]:
    """``e`` as Σ c_j q_j + c (the coefficients by coordinate, the constant), or Doubt."""
    kind = e[0]
    if kind == "c":
        if not isinstance(e[1], Fraction):
            raise Doubt("an inexact number")
        return {}, e[1]
    if kind == "q":
        return {e[1]: Fraction(1)}, Fraction(0)
    if kind == "+":
        (a, x), (b, y) = linear(e[1]), linear(e[2])
        out = dict(a)
        for j, c in b.items():
            out[j] = out.get(j, Fraction(0)) + c
        return {j: c for j, c in out.items() if c != 0}, x + y
    if kind == "*":
        (a, x), (b, y) = linear(e[1]), linear(e[2])
        if a and b:
            raise Doubt("a product of coordinates")
        scale, (terms, offset) = (y, (a, x)) if not b else (x, (b, y))
        return {j: c * scale for j, c in terms.items() if c * scale != 0}, offset * scale
    raise Doubt("not linear in the coordinates")


class _ExactJet:
    """A value with its sparse gradient and Hessian in fractions."""

    __slots__ = ("value", "gradient", "hessian")

    def __init__(self, value: Fraction, gradient: dict, hessian: dict):
        self.value, self.gradient, self.hessian = value, gradient, hessian


def _exact_jet(e: Expr, half_turns: tuple[int, ...], memo: dict) -> _ExactJet:
    key = id(e)
    if key in memo:
        return memo[key][1]
    kind = e[0]
    if kind == "c":
        out = _ExactJet(e[1], {}, {})
    elif kind == "+":
        a, b = _exact_jet(e[1], half_turns, memo), _exact_jet(e[2], half_turns, memo)
        out = _ExactJet(a.value + b.value, _summed(a.gradient, b.gradient), _summed(a.hessian, b.hessian))
    elif kind == "*":
        a, b = _exact_jet(e[1], half_turns, memo), _exact_jet(e[2], half_turns, memo)
        gradient = _summed(_times(a.gradient, b.value), _times(b.gradient, a.value))
        hessian = _summed(_times(a.hessian, b.value), _times(b.hessian, a.value))
        for i, x in a.gradient.items():
            for j, y in b.gradient.items():
                hessian[(i, j)] = hessian.get((i, j), 0) + x * y
                hessian[(j, i)] = hessian.get((j, i), 0) + x * y
        out = _ExactJet(a.value * b.value, gradient, hessian)
    else:  # sin or cos of Σ c_j q_j, whole c_j (the rule): at multiples of π/2, 0 or ±1
        coefficients, _ = linear(e[2])
        k = sum(int(c) * half_turns[j] for j, c in coefficients.items()) % 4
        sin, cos = (0, 1, 0, -1)[k], (1, 0, -1, 0)[k]
        f0, f1, f2 = (sin, cos, -sin) if e[1] == "sin" else (cos, -sin, -cos)
        gradient = {j: f1 * c for j, c in coefficients.items()}
        hessian = {(i, j): f2 * a * b for i, a in coefficients.items() for j, b in coefficients.items()}
        out = _ExactJet(Fraction(f0), gradient, hessian)
    memo[key] = (e, out)  # the node is kept alive with its jet: its id names no other node meanwhile
    return out


def _summed(a: dict, b: dict) -> dict:
    out = dict(a)
    for key, x in b.items():
        out[key] = out.get(key, 0) + x
    return out


def _times(a: dict, c: Fraction) -> dict:
    return {key: x * c for key, x in a.items()} if c else {}


def exact_matrices(problem: NumericProblem, half_turns: tuple[int, ...]) -> tuple[Any, Any, bool]:
    """M = Σ m JᵀJ and K = ∇²(Σ m g h) at the point whose coordinates are ``half_turns`` × π/2, each entry
    rounded once to a float (as the general route rounds its exact matrices), and whether every entry is
    a float exactly (its ``floats_exact``)."""
    n = len(problem.coordinates)
    g = problem.exact_gravity
    assert g is not None  # the rule: gravity given
    M: dict = {}
    K: dict = {}
    memo: dict = {}
    for mass, (_, position, _) in zip(problem.exact_masses, problem.masses, strict=True):
        jets = [_exact_jet(c, half_turns, memo) for c in position]
        for jet in jets:
            for i, x in jet.gradient.items():
                for j, y in jet.gradient.items():
                    M[(i, j)] = M.get((i, j), 0) + mass * x * y
        for key, x in jets[-1].hessian.items():  # up: +y in the plane, +z in space
            K[key] = K.get(key, 0) + mass * g * x
    (Mf, Kf), exact = rounded_matrices(M, K, n=n)
    return Mf, Kf, exact


def rounded_matrices(*matrices: Any, n: int | None = None) -> tuple[list, bool]:
    """Each matrix (``{(i, j): x}`` of n × n, or its rows) in floats, each entry rounded once (as the general
    route rounds its exact matrices), and whether every entry is a float exactly (its ``floats_exact``).

    >>> rounded_matrices([[Fraction(1, 2), 0], [0, Fraction(1, 10)]])[1]
    False
    """
    import numpy as np

    exact = True
    arrays = []
    for matrix in matrices:
        entries = (
            matrix
            if isinstance(matrix, dict)
            else {(i, j): x for i, row in enumerate(matrix) for j, x in enumerate(row) if x}
        )
        size = len(matrix) if n is None else n
        out = np.zeros((size, size))
        for (i, j), x in entries.items():
            x = Fraction(x)
            out[i, j] = int(x.numerator) / int(x.denominator)
            exact = exact and _float_exact(x)
        arrays.append(out)
    return arrays, exact


def _float_exact(x: Fraction) -> bool:
    """analysis.rational.floats_exact's test of one entry: a dyadic rational a float holds exactly."""
    den = x.denominator
    return den & (den - 1) == 0 and abs(x.numerator) < 2**53 * den and Fraction(float(x)) == x
