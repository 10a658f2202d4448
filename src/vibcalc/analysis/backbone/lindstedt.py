"""The Lindstedt–Poincaré first correction of a one-degree-of-freedom oscillator, in exact series arithmetic.

The equation of motion about the equilibrium, to third order in the deviation x
(``M ≈ m₀ + m₁x + m₂x²``, ``W' ≈ k₁x + k₂x² + k₃x³``), with time stretched as τ = ωt and
``x = εx₁ + ε²x₂ + ε³x₃``, ``ω = ω₀ + εω₁ + ε²ω₂``, x(0) = A, x'(0) = 0: at each order the term in
cos τ (secular) is set to zero, which fixes ω₁ and ω₂. The series in τ are :class:`Harmonics`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.backbone.exprs import as_expr

# ---- the series in τ: Σ c_n cos nτ + Σ s_n sin nτ, coefficients exact --------------------------


@dataclass(frozen=True)
class Harmonics:
    """A trigonometric polynomial in τ: ``cos[n]`` the coefficient of cos nτ (n ≥ 0), ``sin[n]`` of sin nτ.

    >>> (Harmonics.cosine(1) * Harmonics.cosine(1)).cos == {0: sp.Rational(1, 2), 2: sp.Rational(1, 2)}
    True
    """

    cos: dict
    sin: dict

    @staticmethod
    def cosine(n: int, coefficient: Any = 1) -> Harmonics:
        """``coefficient·cos nτ``."""
        return Harmonics({n: as_expr(coefficient)}, {})

    def __add__(self, other: Harmonics) -> Harmonics:
        return Harmonics(_added(self.cos, other.cos), _added(self.sin, other.sin))

    def scaled(self, factor: Any) -> Harmonics:
        """``factor`` times the series."""
        return Harmonics({n: c * factor for n, c in self.cos.items()}, {n: c * factor for n, c in self.sin.items()})

    def __mul__(self, other: Harmonics) -> Harmonics:
        cos: dict = {}
        sin: dict = {}
        half = sp.Rational(1, 2)
        for m, a in self.cos.items():
            for n, b in other.cos.items():  # cos m cos n = ½[cos(m−n) + cos(m+n)]
                _put(cos, abs(m - n), half * a * b)
                _put(cos, m + n, half * a * b)
            for n, b in other.sin.items():  # cos m sin n = ½[sin(n+m) + sin(n−m)]
                _put_sin(sin, n + m, half * a * b)
                _put_sin(sin, n - m, half * a * b)
        for m, a in self.sin.items():
            for n, b in other.sin.items():  # sin m sin n = ½[cos(m−n) − cos(m+n)]
                _put(cos, abs(m - n), half * a * b)
                _put(cos, m + n, -half * a * b)
            for n, b in other.cos.items():  # sin m cos n = ½[sin(m+n) + sin(m−n)]
                _put_sin(sin, m + n, half * a * b)
                _put_sin(sin, m - n, half * a * b)
        return Harmonics(_tidy(cos), _tidy(sin))

    def derivative(self) -> Harmonics:
        """d/dτ."""
        cos = {n: n * s for n, s in self.sin.items()}
        sin = {n: -n * c for n, c in self.cos.items() if n}
        return Harmonics(_tidy(cos), _tidy(sin))

    def at_zero(self) -> Any:
        """The value at τ = 0."""
        return sp.Add(*self.cos.values())

    def expression(self, tau: sp.Symbol) -> sp.Expr:
        """The series as a sympy expression in τ."""
        terms = [sp.factor(c) * (sp.cos(n * tau) if n else 1) for n, c in sorted(self.cos.items())]
        terms += [sp.factor(s) * sp.sin(n * tau) for n, s in sorted(self.sin.items())]
        return sp.Add(*terms)


def _put(table: dict, n: int, value: Any) -> None:
    table[n] = table.get(n, 0) + value


def _put_sin(table: dict, n: int, value: Any) -> None:
    if n:  # sin(−n) = −sin n, sin 0 = 0
        _put(table, abs(n), value if n > 0 else -value)


def _added(a: dict, b: dict) -> dict:
    out = dict(a)
    for n, c in b.items():
        _put(out, n, c)
    return _tidy(out)


def _tidy(table: dict) -> dict:
    out = {n: sp.expand(c) for n, c in table.items()}
    return {n: c for n, c in out.items() if c != 0}


def _solved(forcing: Harmonics) -> Harmonics:
    """x with x'' + x = forcing (no cos τ, sin τ left in it) and x(0) = 0, x'(0) = 0 (sin terms: none here)."""
    cos = {n: c / (1 - n * n) for n, c in forcing.cos.items()}
    particular = Harmonics(_tidy(cos), {})
    return particular + Harmonics.cosine(1, -particular.at_zero())


# ---- the expansion and the Lindstedt–Poincaré correction ------------------------------------


@dataclass(frozen=True)
class Expansion:
    """The equation of motion about the equilibrium q₀, x = q − q₀, to third order:
    M(x) ≈ m₀ + m₁x + m₂x², W'(x) ≈ k₁x + k₂x² + k₃x³ (sympy coefficients)."""

    coordinate: str
    equilibrium: Any  # q₀
    mass: tuple  # m₀, m₁, m₂
    stiffness: tuple  # k₁, k₂, k₃

    def equation(self, x: sp.Symbol) -> sp.Expr:
        """The left side of the equation of motion to third order (x'' written ẍ, x'² written ẋ²)."""
        m0, m1, m2 = self.mass
        k1, k2, k3 = self.stiffness
        xdd, xd = sp.Symbol(f"{x}''"), sp.Symbol(f"{x}'")
        return (m0 + m1 * x + m2 * x**2) * xdd + (m1 / 2 + m2 * x) * xd**2 + k1 * x + k2 * x**2 + k3 * x**3


@dataclass(frozen=True)
class Lindstedt:
    """The Lindstedt–Poincaré expansion to O(ε³): the forcing of each order (the right side of
    x_n'' + x_n = F_n, divided by k₁) before the secular term is removed, the corrections ω₁, ω₂
    that remove it, x₂, and the result ω ≈ ω₀(1 + c A²)."""

    omega0: Any  # √(k₁/m₀)
    second: Harmonics  # F₂ with ω₁ unknown
    omega1: Any
    x2: Harmonics
    third: Harmonics  # F₃ with ω₂ unknown
    omega2: Any
    correction: Any  # c, with A the amplitude symbol
    amplitude: sp.Symbol
    omega1_symbol: sp.Symbol
    omega2_symbol: sp.Symbol


def lindstedt(expansion: Expansion) -> Lindstedt:
    """The first correction to the frequency by Lindstedt–Poincaré (see the module's docstring).

    >>> e = Expansion("x", 0, (1, 0, 0), (1, 0, sp.Symbol("k3")))
    >>> lindstedt(e).correction
    3*A**2*k3/8
    """
    m0, m1, m2 = (as_expr(v) for v in expansion.mass)
    k1, k2, k3 = (as_expr(v) for v in expansion.stiffness)
    A = sp.Symbol("A")
    w1, w2 = sp.Symbol("omega_1"), sp.Symbol("omega_2")
    w0sq = k1 / m0
    w0 = sp.sqrt(w0sq)
    x1 = Harmonics.cosine(1, A)
    d1, dd1 = x1.derivative(), x1.derivative().derivative()
    # O(ε²): k₁(x₂'' + x₂) = −[ω₀²(m₁x₁x₁'' + ½m₁x₁'²) + 2ω₀ω₁m₀x₁'' + k₂x₁²]
    inner2 = (x1 * dd1).scaled(m1) + (d1 * d1).scaled(m1 / 2)
    F2 = (inner2.scaled(w0sq) + dd1.scaled(2 * w0 * w1 * m0) + (x1 * x1).scaled(k2)).scaled(-1 / k1)
    omega1 = _secular_root(F2, w1)
    x2 = _solved(_without_secular(F2, w1, omega1))
    d2, dd2 = x2.derivative(), x2.derivative().derivative()
    # O(ε³): k₁(x₃'' + x₃) = −[ω₀²(P₃ − m₀x₃'') + 2ω₀ω₁P₂ + (ω₁² + 2ω₀ω₂)m₀x₁'' + 2k₂x₁x₂ + k₃x₁³]
    P3 = (x1 * dd2 + x2 * dd1 + d1 * d2).scaled(m1) + (x1 * x1 * dd1 + x1 * d1 * d1).scaled(m2)
    P2 = dd2.scaled(m0) + inner2
    F3 = (
        P3.scaled(w0sq)
        + P2.scaled(2 * w0 * omega1)
        + dd1.scaled((omega1**2 + 2 * w0 * w2) * m0)
        + (x1 * x2).scaled(2 * k2)
        + (x1 * x1 * x1).scaled(k3)
    ).scaled(-1 / k1)
    omega2 = _secular_root(F3, w2)
    correction = sp.factor(sp.simplify(omega2 / w0))
    return Lindstedt(w0, F2, omega1, x2, F3, omega2, correction, A, w1, w2)


def _secular_root(forcing: Harmonics, unknown: sp.Symbol) -> Any:
    """The value of ``unknown`` that removes the cos τ term (the forcing is linear in it)."""
    secular = forcing.cos.get(1, sp.Integer(0))
    slope = sp.diff(secular, unknown)
    if slope == 0:
        return sp.Integer(0)
    return sp.simplify(-secular.xreplace({unknown: 0}) / slope)


def _without_secular(forcing: Harmonics, unknown: sp.Symbol, value: Any) -> Harmonics:
    cos = {n: sp.expand(c.xreplace({unknown: value})) for n, c in forcing.cos.items() if n != 1}
    sin = {n: sp.expand(c.xreplace({unknown: value})) for n, c in forcing.sin.items() if n != 1}
    return Harmonics(_tidy(cos), _tidy(sin))
