"""The first approximation by averaging (Krylov–Bogoliubov): u'' + ω₀²u = h(u, u') with h small.

With u = a cos φ, u' = −aω₀ sin φ, φ = ω₀t + θ (variation of constants), a and θ change slowly; averaged
over one turn of φ,

    a' = −1/(2πω₀) ∫₀^2π h(a cos φ, −aω₀ sin φ) sin φ dφ = G(a),
    θ' = −1/(2πω₀a) ∫₀^2π h(a cos φ, −aω₀ sin φ) cos φ dφ = H(a).

A limit cycle is a root a* > 0 of G, stable when G'(a*) < 0, with the frequency ω ≈ ω₀ + H(a*). For van
der Pol, u'' − μ(1 − u²)u' + u = 0: G = (μa/2)(1 − a²/4), so a* = 2 and ω = 1 (Nayfeh & Mook, ch. 3).
Exact in sympy when h is a polynomial in u and u'; otherwise not attempted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.cycle.system import Autonomous


@dataclass(frozen=True)
class Root:
    """One amplitude of the averaged equation: a* (sympy and a number), its stability, ω there."""

    amplitude: Any
    amplitude_value: float
    slope: float  # G'(a*): negative for a stable cycle
    omega: Any
    omega_value: float

    @property
    def stable(self) -> bool:
        return self.slope < 0


@dataclass(frozen=True)
class Averaging:
    """The averaged equations a' = G(a), θ' = H(a) of u'' + ω₀²u = h(u, u'), and their cycles."""

    a: sp.Symbol
    phi: sp.Symbol
    omega0: Any
    remainder: Any  # h(u, v)
    rate: Any  # G(a)
    phase_rate: Any  # H(a)
    roots: tuple[Root, ...]  # a* > 0, smallest first


def turn_average(m: int, n: int) -> sp.Rational:
    """The mean of cos^m φ sin^n φ over a turn: (m−1)!!(n−1)!!/(m+n)!! when m and n are even, else 0.

    >>> turn_average(2, 0), turn_average(2, 2), turn_average(1, 1)
    (1/2, 1/8, 0)
    """
    if m % 2 or n % 2:
        return sp.Integer(0)
    return sp.factorial2(m - 1) * sp.factorial2(n - 1) / sp.factorial2(m + n)


def averaging(system: Autonomous) -> Averaging | None:
    """The first approximation of ``system`` by averaging; None where h is not a polynomial in u, v."""
    u, v = system.u, system.v
    h = system.remainder
    try:
        terms = sp.Poly(h, u, v).terms()
    except sp.PolynomialError:
        return None
    a = sp.Symbol("a", positive=True)
    phi = sp.Symbol("phi", real=True)
    omega0 = sp.sqrt(system.stiffness)
    # h(a cos φ, −aω₀ sin φ) = Σ c a^(i+j) (−ω₀)^j cos^i φ sin^j φ, averaged term by term
    sine = sum((c * a ** (i + j) * (-omega0) ** j * turn_average(i, j + 1) for (i, j), c in terms), sp.Integer(0))
    cosine = sum((c * a ** (i + j) * (-omega0) ** j * turn_average(i + 1, j) for (i, j), c in terms), sp.Integer(0))
    rate = sp.factor(-sine / omega0)
    phase_rate = sp.simplify(-cosine / (omega0 * a))
    roots = []
    numeric_rate = rate.xreplace(system.values)
    for root in sp.solve(sp.cancel(rate / a), a):
        value = complex(sp.N(root.xreplace(system.values)))
        if abs(value.imag) > 1e-12 * max(1.0, abs(value)) or value.real <= 0:
            continue
        slope = float(sp.N(sp.diff(numeric_rate, a).xreplace({a: value.real})))
        omega = sp.simplify(omega0 + phase_rate.xreplace({a: root}))
        roots.append(Root(root, value.real, slope, omega, float(sp.N(omega.xreplace(system.values)))))
    roots.sort(key=lambda r: r.amplitude_value)
    return Averaging(a, phi, omega0, h, rate, phase_rate, tuple(roots))
