"""Dense numpy beam models, the independent truth of the member tests: nothing here imports vibcalc.

- :func:`hermite_beam`: Euler–Bernoulli, n Hermite cubic elements (Przemieniecki's K and the consistent
  mass of Archer 1963), degrees of freedom w₀, w₀', w₁, w₁', …; the tests add their masses, springs and
  end conditions to the dense K and M it returns.
- :func:`timoshenko_beam`: Timoshenko (w and the section rotation ψ), n three-node Lagrange elements,
  quadratic w and ψ, the shear energy by 2-point Gauss quadrature (reduced: no shear locking), the
  bending energy and the mass by 3-point (exact); degrees of freedom w, ψ at nodes 0, ½, 1, 3/2, …, n.
  A formulation other than vibcalc's (cubic w and quadratic ψ of the interdependent-interpolation
  element): they agree only where both are right. Its properties may be functions of x (a tapered beam).
- :func:`tapered_hermite_cantilever`: a tapered Euler–Bernoulli cantilever's ω by Hermite elements with
  8-point Gauss quadrature.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh

_HERMITE_K = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], dtype=float)
_HERMITE_M = np.array([[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], dtype=float)


def hermite_beam(n: int, length: float = 1.0, EI: float = 1.0, rhoA: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Dense K and M (2(n + 1) square, nothing held) of a uniform Euler–Bernoulli beam of n equal
    Hermite elements."""
    h = length / n
    scale = np.array([1.0, h, 1.0, h])  # the slope rows and columns carry a factor h
    S = np.outer(scale, scale)
    ke = EI / h**3 * _HERMITE_K * S
    me = rhoA * h / 420 * _HERMITE_M * S
    size = 2 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        K[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += ke
        M[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += me
    return K, M


def timoshenko_beam(n: int, length: float, EI, rhoA, kGA, rhoI) -> tuple[np.ndarray, np.ndarray]:
    """Dense K and M (2(2n + 1) square, nothing held) of a Timoshenko beam of n quadratic elements; degree of
    freedom 2j is w and 2j + 1 is ψ at node j (x = j·L/(2n)). A property may be a function of x (a tapered
    beam): the bending energy and the mass then by 5-point Gauss quadrature, the shear still by 2 (reduced)."""
    h = length / n
    tapered = any(callable(p) for p in (EI, rhoA, kGA, rhoI))

    def at(p, x):
        return p(x) if callable(p) else p

    def shape(s):  # quadratic Lagrange on s ∈ [0, 1] (nodes 0, ½, 1) and d/dx
        N = np.array([2 * (s - 0.5) * (s - 1), -4 * s * (s - 1), 2 * s * (s - 0.5)])
        dN = np.array([4 * s - 3, -8 * s + 4, 4 * s - 1]) / h
        return N, dN

    def rule(points: int):
        t, w = np.polynomial.legendre.leggauss(points)
        return (t + 1) / 2, w / 2 * h

    w_dofs, psi_dofs = [0, 2, 4], [1, 3, 5]
    size = 2 * (2 * n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        ke, me = np.zeros((6, 6)), np.zeros((6, 6))
        for s, wt in zip(*rule(5 if tapered else 3), strict=True):
            x = (e + s) * h
            N, dN = shape(s)
            bend = np.zeros(6)
            bend[psi_dofs] = dN
            ke += at(EI, x) * wt * np.outer(bend, bend)
            w_row, psi_row = np.zeros(6), np.zeros(6)
            w_row[w_dofs], psi_row[psi_dofs] = N, N
            me += wt * (at(rhoA, x) * np.outer(w_row, w_row) + at(rhoI, x) * np.outer(psi_row, psi_row))
        for s, wt in zip(*rule(2), strict=True):
            N, dN = shape(s)
            gamma = np.zeros(6)  # w' − ψ
            gamma[w_dofs] = dN
            gamma[psi_dofs] = -N
            ke += at(kGA, (e + s) * h) * wt * np.outer(gamma, gamma)
        K[4 * e : 4 * e + 6, 4 * e : 4 * e + 6] += ke
        M[4 * e : 4 * e + 6, 4 * e : 4 * e + 6] += me
    return K, M


def tapered_hermite_cantilever(n: int, EI, rhoA, L=1.0) -> np.ndarray:
    """ω of a clamped-free Euler–Bernoulli beam with EI(x), ρA(x) by n Hermite elements, each integrated with
    8-point Gauss quadrature of the textbook shape functions (dense)."""
    t, w = np.polynomial.legendre.leggauss(8)
    h = L / n
    size = 2 * (n + 1)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        ke, me = np.zeros((4, 4)), np.zeros((4, 4))
        for ti, wi in zip(t, w, strict=True):
            s = (ti + 1) / 2
            x = e * h + s * h
            N = np.array([1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, h * (s**3 - s**2)])
            B = np.array([-6 + 12 * s, h * (-4 + 6 * s), 6 - 12 * s, h * (6 * s - 2)]) / h**2
            ke += EI(x) * np.outer(B, B) * wi * h / 2
            me += rhoA(x) * np.outer(N, N) * wi * h / 2
        K[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += ke
        M[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += me
    keep = list(range(2, size))
    return np.sqrt(eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True))


def held(ends: tuple[str, str], size: int) -> list[int]:
    """The degrees of freedom (w, then the slope or rotation, at each node) a beam's ends hold: clamped w and
    the rotation, pinned w, sliding the rotation, free none."""
    out = []
    for end, first in zip(ends, (0, size - 2), strict=True):
        if end in ("clamped", "pinned"):
            out.append(first)
        if end in ("clamped", "sliding"):
            out.append(first + 1)
    return out


def lowest(K: np.ndarray, M: np.ndarray, count: int) -> np.ndarray:
    """The ``count`` lowest ω of K φ = ω² M φ from the flexibility form (M φ = μ (K + M) φ, ω² = 1/μ − 1).
    ``eigh(K, M)`` keeps λ only to about ε·λ_max: at 200–300 Hermite elements its ω₁ moves by 1e-6 with the
    BLAS thread count; the largest μ is kept to ε of itself (the shift by M keeps free ends definite)."""
    mu = eigh(M, K + M, eigvals_only=True)[::-1][:count]
    return np.sqrt(np.clip(1.0 / mu - 1.0, 0, None))


def frequencies(K: np.ndarray, M: np.ndarray, ends: tuple[str, str], count: int) -> np.ndarray:
    """The ``count`` lowest ω of K, M with the ends' degrees of freedom held (rigid-body ones at 0), by
    :func:`lowest`."""
    keep = [i for i in range(K.shape[0]) if i not in held(ends, K.shape[0])]
    return lowest(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], count)


def cantilever_spring_mass(m: float, k: float):
    """The frequency equation of a cantilever (EI = ρA = L = 1) with a spring-mass at its tip in x = βL (ω = x²):
    the tip-mass equation with the mass m k/(k − m ω²) (Gürgöze 1996), multiplied through by (k − m ω²) and
    divided by cosh x (no poles, no overflow)."""

    def f(x):
        w2 = x**4
        return (k - m * w2) * (1 / math.cosh(x) + math.cos(x)) + m * k * x * (math.cos(x) * math.tanh(x) - math.sin(x))

    return f


def free_free_on_springs(k: float):
    """det of w''(0) = 0, EI w'''(0) = −k w(0), w''(L) = 0, EI w'''(L) = k w(L) (EI = L = 1), / cosh² x."""

    def f(b):
        def at(xi, d):
            ch, c, sh, s = math.cosh(b * xi), math.cos(b * xi), math.sinh(b * xi), math.sin(b * xi)
            return {0: [ch, c, sh, s], 2: [b**2 * ch, -(b**2) * c, b**2 * sh, -(b**2) * s],
                    3: [b**3 * sh, b**3 * s, b**3 * ch, -(b**3) * c]}[d]  # fmt: skip

        rows = [at(0, 2), [a + k * c for a, c in zip(at(0, 3), at(0, 0))], at(1, 2),
                [a - k * c for a, c in zip(at(1, 3), at(1, 0))]]  # fmt: skip
        return float(np.linalg.det(np.array(rows))) / math.cosh(b) ** 2

    return f
