"""The exact steady state of a cantilever carrying a spring-mass at its tip with a modal damping ratio ζ on
every mode of the combined system: the meaning of a member's ``zeta=`` beside lumped elements (docs/format.md:
each mode of the coupled model gets the ratio ζ), taken to the continuum. Nothing here imports vibcalc.

The undamped modes are exact: the uniform Euler–Bernoulli beam (EI, ρA, L), clamped at 0, free at L, with the
mass m on a spring k joined to its tip, φ'''' = β⁴φ, β⁴ = ρAω²/EI, φ(0) = φ'(0) = φ''(L) = 0,
EI φ'''(L) = −k(z − φ(L)), −mω²z = −k(z − φ(L)); the shape in the bounded basis cos βx, sin βx, e^{−βx},
e^{−β(L−x)} (no cosh βL to cancel), the frequency equation its 4×4 determinant with the last row times
(k − mω²) (no pole), each root refined in mpmath. Each mode is mass-normalised, ∫ρAφ² dx + m z² = 1
(Gauss–Legendre, exact for these shapes to round-off). The response to a force F̂ cos Ωt at x = a is the modal
series with the static correction for the modes past the last one kept,

    X̂(x) = Σₙ φₙ(x)φₙ(a)F̂/(ωₙ² − Ω² + 2iζωₙΩ) + [G(x, a) − Σₙ φₙ(x)φₙ(a)/ωₙ²] F̂,

G the static flexibility (the cantilever's; the spring-mass carries no static load, so z = w(L)); what is left
out is Σ_{n>N} φₙ(x)φₙ(a)(Ω² − 2iζωₙΩ)/(ωₙ²(ωₙ² − Ω² + 2iζωₙΩ)), below :func:`tail`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mpmath as mp
import numpy as np


@dataclass(frozen=True)
class Modes:
    omega: np.ndarray  # ωₙ (rad/s)
    coefficients: np.ndarray  # (modes, 4): φ = c₀ cos βx + c₁ sin βx + c₂ e^{−βx} + c₃ e^{−β(L−x)}
    beta: np.ndarray
    z: np.ndarray  # the carried mass's amplitude in each mode
    length: float

    def shapes(self, xs) -> np.ndarray:
        """φₙ at each x of ``xs``: (len xs, modes)."""
        x = np.asarray(xs, dtype=float)[:, None]
        b, c = self.beta[None, :], self.coefficients
        return (
            c[:, 0] * np.cos(b * x)
            + c[:, 1] * np.sin(b * x)
            + c[:, 2] * np.exp(-b * x)
            + c[:, 3] * np.exp(-b * (self.length - x))
        )


def _rows(b, L, EI, m, k, w2):
    """The end conditions' 4×4 matrix on (cos βx, sin βx, e^{−βx}, e^{−β(L−x)})."""

    def d(x, n):  # the n-th derivative of the basis at x
        c, s = mp.cos(b * x), mp.sin(b * x)
        trig = [(c, s), (-s, c), (-c, -s), (s, -c)][n]
        return [b**n * trig[0], b**n * trig[1], (-b) ** n * mp.exp(-b * x), b**n * mp.exp(-b * (L - x))]

    tip = [(k - m * w2) * EI * t3 + k * m * w2 * t0 for t3, t0 in zip(d(L, 3), d(L, 0))]
    return mp.matrix([d(0, 0), d(0, 1), d(L, 2), tip])


def cantilever_spring_mass_modes(
    count: int, EI: float = 1.0, rhoA: float = 1.0, L: float = 1.0, m: float = 1.0, k: float = 10.0
) -> Modes:
    """The lowest ``count`` exact modes, mass-normalised, in order (a grid in βL fine beside the roots'
    spacing ≈ π, each sign change refined by mpmath's secant at 30 digits)."""
    mp.mp.dps = 30
    EI_, rhoA_, L_, m_, k_ = (mp.mpf(v) for v in (EI, rhoA, L, m, k))

    def det(x):  # x = βL
        b = mp.mpf(x) / L_
        w2 = b**4 * EI_ / rhoA_
        return mp.det(_rows(b, L_, EI_, m_, k_, w2)) / (1 + b**3) ** 2  # ~ bounded

    def sign(x: float) -> float:  # the determinant's sign in floats, each row scaled (the scan)
        b, w2 = x / L, (x / L) ** 4 * EI / rhoA
        A = np.array(_rows(mp.mpf(b), L_, EI_, m_, k_, mp.mpf(w2)).tolist(), dtype=float)
        return float(np.sign(np.linalg.det(A / np.max(np.abs(A), axis=1, keepdims=True))))

    roots: list = []
    step = 0.02  # the roots' spacing in βL is ≈ π past the first few
    x, f = 0.05, sign(0.05)
    while len(roots) < count:
        y = x + step
        g = sign(y)
        if f * g <= 0:
            roots.append(mp.findroot(det, (mp.mpf(x), mp.mpf(y)), solver="anderson"))
        x, f = y, g
    nodes, weights = np.polynomial.legendre.leggauss(24)
    panels = 4 * int(float(roots[-1])) + 64  # a quarter of a radian of βx each at most
    edges = np.linspace(0.0, L, panels + 1)
    xq = (0.5 * (edges[1:] - edges[:-1])[:, None] * (nodes[None, :] + 1) + edges[:-1, None]).ravel()
    wq = (0.5 * (edges[1:] - edges[:-1])[:, None] * weights[None, :]).ravel()
    coefficients, betas, omegas, zs = [], [], [], []
    for r in roots:
        b = r / L_
        w2 = b**4 * EI_ / rhoA_
        A = _rows(b, L_, EI_, m_, k_, w2)
        # the null vector: the cofactors of the row with the largest ones (the three others stand)
        best = None
        for drop in range(4):
            keep = [i for i in range(4) if i != drop]
            cof = [
                (-1) ** j * mp.det(mp.matrix([[A[i, c] for c in range(4) if c != j] for i in keep])) for j in range(4)
            ]
            size = max(abs(v) for v in cof)
            if best is None or size > best[0]:
                best = (size, cof)
        c = [v / best[0] for v in best[1]]
        tip = c[0] * mp.cos(b * L_) + c[1] * mp.sin(b * L_) + c[2] * mp.exp(-b * L_) + c[3]
        z = k_ * tip / (k_ - m_ * w2)
        cf = np.array([float(v) for v in c])
        bf = float(b)
        phi = (
            cf[0] * np.cos(bf * xq)
            + cf[1] * np.sin(bf * xq)
            + cf[2] * np.exp(-bf * xq)
            + cf[3] * np.exp(-bf * (L - xq))
        )
        norm = math.sqrt(rhoA * float(np.sum(wq * phi * phi)) + m * float(z) ** 2)
        coefficients.append(cf / norm)
        zs.append(float(z) / norm)
        betas.append(bf)
        omegas.append(float(mp.sqrt(w2)))
    return Modes(np.array(omegas), np.array(coefficients), np.array(betas), np.array(zs), L)


def static_flexibility(x: float, a: float, EI: float = 1.0) -> float:
    """The cantilever's deflection at x under a unit force at a (the spring-mass carries no static load)."""
    lo, hi = min(x, a), max(x, a)
    return lo**2 * (3 * hi - lo) / (6 * EI)


def response(modes: Modes, omega: float, xs, a: float, zeta: float, force: float = 1.0) -> np.ndarray:
    """X̂ at each x of ``xs``, then the carried mass's Z, under ``force``·cos Ωt at x = a (module docstring)."""
    at_a = modes.shapes([a])[0]
    rows = np.vstack([modes.shapes(xs), modes.z[None, :]])  # (points + 1, modes)
    w = modes.omega
    dynamic = rows @ (at_a / (w**2 - omega**2 + 2j * zeta * w * omega))
    static = rows @ (at_a / w**2)
    G = np.array([static_flexibility(x, a) for x in xs] + [static_flexibility(modes.length, a)])
    return force * (dynamic + G - static)


def tail(modes: Modes, omega: float, zeta: float, rhoA: float = 1.0) -> float:
    """A bound on what :func:`response` leaves out past the last mode, per unit force: |φₙ| at most 1.1 times
    the largest of the last ten kept (the cantilever's tend to 2/√(ρAL)), ωₙ ≥ ω_N (n − ½)²/(N − ½)²."""
    N, wN = len(modes.omega), float(modes.omega[-1])
    peak = 1.1 * float(np.max(np.abs(modes.shapes(np.linspace(0.0, modes.length, 4001))[:, -10:])))
    total = 0.0
    for n in range(N + 1, 40 * N):
        wn = wN * ((n - 0.5) / (N - 0.5)) ** 2
        total += (omega**2 + 2 * zeta * wn * omega) / (wn**2 * abs(wn**2 - omega**2))
    return peak**2 * total * 1.01
