"""The forced Duffing oscillator m x'' + c x' + k x + k₃x³ = F cos ωt without vibcalc: the first-harmonic
amplitudes (Nayfeh & Mook, Nonlinear Oscillations (1979), §4.1: the roots u = A² of a cubic, numpy), the
folds where their number changes, and a solve_ivp run's settled first-harmonic amplitude."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp


def amplitudes(w: float, m: float, k: float, k3: float, c: float, F: float) -> list[float]:
    """The first-harmonic amplitudes A at ω: the positive real roots u = A² of the cubic
    (9/16)k₃²u³ + (3/2)k₃(k − mω²)u² + ((k − mω²)² + (cω)²)u − F² = 0."""
    d = k - m * w * w
    roots = np.roots([9 / 16 * k3 * k3, 1.5 * k3 * d, d * d + (c * w) ** 2, -F * F])
    return sorted(math.sqrt(r.real) for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)


def folds(count: Callable[[float], int], grid) -> list[float]:
    """Where ``count`` (the number of steady amplitudes at ω) changes over ``grid``, by bisection."""
    counts = [count(w) for w in grid]
    out = []
    for j in range(len(grid) - 1):
        if counts[j] != counts[j + 1]:
            a, b = grid[j], grid[j + 1]
            for _ in range(60):
                mid = (a + b) / 2
                a, b = (mid, b) if count(mid) == counts[j] else (a, mid)
            out.append((a + b) / 2)
    return out


def settled_amplitude(
    w: float, y0: list[float], m: float, k: float, k3: float, c: float, F: float, periods: int
) -> float:
    """The first-harmonic amplitude over the last 10 of ``periods`` forcing periods from (x, x') = ``y0``."""

    def rhs(t, y):
        return [y[1], (F * math.cos(w * t) - c * y[1] - k * y[0] - k3 * y[0] ** 3) / m]

    T = 2 * math.pi / w
    end = periods * T
    solution = solve_ivp(rhs, (0, end), y0, method="DOP853", rtol=1e-9, atol=1e-11, dense_output=True)
    t = np.linspace(end - 10 * T, end, 2000, endpoint=False)
    x = solution.sol(t)[0]
    return float(np.hypot(2 * np.mean(x * np.cos(w * t)), 2 * np.mean(x * np.sin(w * t))))
