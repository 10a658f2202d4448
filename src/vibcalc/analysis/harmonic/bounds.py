"""The error bounds of the harmonic balance's numbers: what the truncation to H harmonics leaves.

Every point is solved again with 2H harmonics (on their own samples, from the H-harmonic coefficients with
zeros above H) at the same Ω, and every fold refined again with 2H; the change of a number is about its
error at H (the truncation's error falls geometrically for a smooth nonlinearity: the forced Duffing
oscillator's up fold changes by 7.2e-8 from 5 to 10 harmonics, its error at 5 is 7.2e-8), and the bound is
twice that change, plus the solves' own round-off (:data:`FLOOR` of the number's scale). The Floquet
multipliers are compared with those of the 2H motion on twice the Runge–Kutta steps, so the bound counts
the integration's error too. Where the 2H balance does not converge the bound is infinite: the number is
not known, and is printed "-".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.harmonic.balance import Balance, balance
from vibcalc.analysis.harmonic.continuation import Branch, fold, solve_at
from vibcalc.analysis.harmonic.floquet import STEPS, multipliers

FLOOR = 1e-10  # the solves' round-off and Newton tolerance, relative to the number's scale


@dataclass(frozen=True)
class PointBounds:
    """Per point the bounds of the numbers the balance gives ([coordinate][point] like the numbers)."""

    amplitude: tuple[tuple[float, ...], ...]  # the first harmonic's
    phase: tuple[tuple[float, ...], ...]  # degrees
    peak: tuple[tuple[float, ...], ...]  # max |q(t) − q₀|, its sampling too
    resonant: tuple[tuple[float, ...], ...]  # the resonating harmonic's (Ω/ν, νΩ; primary: Ω)
    coefficients: tuple[tuple[tuple[float, ...], ...], ...]  # [point][coordinate]: c₀, c₁, s₁, …
    multiplier: tuple[float, ...]


def doubled(hb: Balance) -> Balance:
    """The balance of the same motion with twice the harmonics."""
    return balance(hb.motion, 2 * hb.harmonics, hb.order)


def padded(z: Any, n: int, harmonics: int) -> Any:
    """The coefficients ``z`` of H harmonics as those of ``harmonics`` (> H), the new ones zero.

    >>> padded([1.0, 2.0, 3.0], 1, 2).tolist()
    [1.0, 2.0, 3.0, 0.0, 0.0]
    """
    import numpy as np

    Z = np.reshape(z, (n, -1))
    out = np.zeros((n, 2 * harmonics + 1))
    out[:, : Z.shape[1]] = Z
    return out.ravel()


def fold_again(
    hb2: Balance, before: Any, after: Any, omegas: tuple[float, float], up: bool, scales: tuple[float, float, float]
) -> tuple[float, Any]:
    """The fold of the 2H balance between the H-harmonic points ``before`` and ``after`` around it (Ω, z)."""
    n, H2 = hb2.motion.n, hb2.harmonics
    sign = 1.0 if up else -1.0
    branch = Branch((padded(before, n, H2), padded(after, n, H2)), omegas, (sign, -sign))
    return fold(hb2, branch, 0, scales)


def solved_again(hb2: Balance, z: Any, omega: float, scales: tuple[float, float, float]) -> Any | None:
    """The 2H-harmonic response at ``omega`` nearest the H-harmonic ``z``; None where Newton fails."""
    return solve_at(hb2, padded(z, hb2.motion.n, hb2.harmonics), omega, scales)


def _bound(here: Any, there: Any, scale: float) -> Any:
    import numpy as np

    return 2 * np.abs(np.asarray(here) - np.asarray(there)) + FLOOR * scale


def point_bounds(
    hb: Balance, hb2: Balance, zs: Any, again: list, omega: Any, q0: Any, largest: Any, resonant: int
) -> PointBounds:
    """The bounds of every point's numbers from its 2H solution ``again[k]`` (None: not found, infinite)."""
    import numpy as np

    from vibcalc.analysis.harmonic.balance import basis

    n, H = hb.motion.n, hb.harmonics
    m = 2 * H + 1
    fine = 4 * hb.samples
    E, E2 = basis(H, fine), basis(hb2.harmonics, fine)
    inf = math.inf
    amp: list = []
    lag: list = []
    peak: list = []
    res: list = []
    coef: list = []
    found = [k for k, z2 in enumerate(again) if z2 is not None]
    mu2 = np.full(len(zs), np.nan)
    if found:
        lin = [hb2.linearized(again[k], float(omega[k]), 4 * STEPS) for k in found]
        mass, damping, stiffness = (np.array([x[i] for x in lin]) for i in range(3))
        mu2[found] = np.abs(multipliers(mass, damping, stiffness, omega[found] / hb.order)[:, 0])
    for k, (z, z2) in enumerate(zip(zs, again)):
        Z = np.reshape(z, (n, m))
        scale = float(np.max(np.abs(Z))) or 1.0
        if z2 is None:
            for unknown in (amp, lag, peak, res):
                unknown.append([inf] * n)
            coef.append([[inf] * m] * n)
            continue
        Z2 = np.reshape(z2, (n, -1))
        amp.append(_bound(np.hypot(Z[:, 1], Z[:, 2]), np.hypot(Z2[:, 1], Z2[:, 2]), scale))
        turn = np.angle((Z[:, 1] + 1j * Z[:, 2]) / (Z2[:, 1] + 1j * Z2[:, 2]))
        lag.append(np.degrees(2 * np.abs(turn) + FLOOR * scale / np.maximum(np.hypot(Z[:, 1], Z[:, 2]), 1e-300)))
        c, s = 2 * resonant - 1, 2 * resonant
        res.append(_bound(np.hypot(Z[:, c], Z[:, s]), np.hypot(Z2[:, c], Z2[:, s]), scale))
        _, q, _, _ = hb.motion_at(z, float(omega[k]), E)
        _, q2, _, a2 = hb2.motion_at(z2, float(omega[k]), E2)
        top = np.max(np.abs(q - q0[:, None]), axis=1)
        top2 = np.max(np.abs(q2 - q0[:, None]), axis=1)
        # the largest sample lies within half a sample of the true maximum: below it by at most max|q''| h²/8
        between = np.max(np.abs(a2), axis=1) * (2 * math.pi * hb.order / float(omega[k]) / fine) ** 2 / 8
        peak.append(_bound(top, top2, scale) + between)
        coef.append(_bound(Z, Z2[:, :m], scale))
    multiplier = tuple(
        float(2 * abs(largest[k] - mu2[k]) + FLOOR) if math.isfinite(mu2[k]) else inf for k in range(len(zs))
    )

    def rows(x: list) -> tuple[tuple[float, ...], ...]:
        return tuple(tuple(float(p[j]) for p in x) for j in range(n))

    return PointBounds(
        rows(amp),
        rows(lag),
        rows(peak),
        rows(res),
        tuple(tuple(tuple(float(e) for e in row) for row in c) for c in coef),
        multiplier,
    )
