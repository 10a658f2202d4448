"""A lumped system's resonances and anti-resonances located to full precision, each with an error bound.

An extremum of |Xⱼ|(ω) is a root of the slope g(ω) = d|Xⱼ|²/dω = 2 Re(X̄ⱼ X′ⱼ), from the analytic
derivative X′ = Z⁻¹(F̂′ − Z′X), Z = K − ω²M + iω(C + G), Z′ = −2ωM + i(C + G). The slope is sampled on
the grid and at each natural frequency (so a peak between grid points beside its mode is not lost); each
sign change is bracketed and solved by Brent's method, then solved again from a bracket made of the root's
own leading digits, so that the number does not depend on the grid that found it.

The bounds: the solve's round-off and the matrices' rounding, ε‖Z⁻¹‖(‖K‖ + ω²‖M‖ + ω‖C‖)‖X‖ (times 10n),
carried into g; the root lies within (|g| + δg)/|g′| (twice that) of the computed ω; the amplitude within
its round-off plus how far that ω error moves it; the lag within δX/|Xⱼ| + |dφ/dω|·δω. An amplitude
within its bound of 0 is 0, and has no phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.brent import brentq

EPS = 2.220446049250313e-16
SAFETY = 2.0  # the ω bound's slack over (|g| + δg)/|g′| (g′ from a difference, the curvature between)


@dataclass(frozen=True)
class Located:
    """One refined extremum of |Xⱼ| and the bounds of its numbers (phase None: a coordinate at rest)."""

    omega: float  # rad/s
    omega_error: float
    amplitude: float
    amplitude_error: float
    phase: float | None  # degrees, the lag −arg Xⱼ
    phase_error: float | None
    maximum: bool  # a resonance (else an anti-resonance)


@dataclass(frozen=True)
class Jet:
    """X̂ and dX̂/dω at the frequencies ``omega`` ((len ω, n) complex each), and, when asked, each one's
    round-off bound."""

    omega: Any
    X: Any
    dX: Any
    error: Any = None  # (len ω,): a bound on each entry's error in X
    slope_error: Any = None  # (len ω,): the same for dX


def jet(system: Any, omega: Any, bounds: bool = False) -> Jet:
    """X̂, X̂′ (and their round-off bounds) at each frequency of ``omega`` (a :class:`ForcedSystem`); NaN
    at a frequency where Z is singular (an undamped ω_n)."""
    import numpy as np

    w = np.atleast_1d(np.asarray(omega, dtype=float))
    M, C, K, N = system.mass, system.damping, system.stiffness, system.basis
    Z = K[None] - w[:, None, None] ** 2 * M[None] + 1j * w[:, None, None] * C[None]
    dZ = -2 * w[:, None, None] * M[None] + 1j * C[None]
    F = system.forcing(w) @ N
    dF = system.forcing_slope(w) @ N
    try:
        u = np.linalg.solve(Z, F[:, :, None])[:, :, 0]
        du = np.linalg.solve(Z, (dF - np.einsum("kij,kj->ki", dZ, u))[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:  # one at a time: a singular Z leaves NaN at that ω alone
        u, du = np.full(F.shape, np.nan, dtype=complex), np.full(F.shape, np.nan, dtype=complex)
        for k in range(len(w)):
            try:
                u[k] = np.linalg.solve(Z[k], F[k])
                du[k] = np.linalg.solve(Z[k], dF[k] - dZ[k] @ u[k])
            except np.linalg.LinAlgError:
                continue
    if not bounds:
        return Jet(w, u @ N.T, du @ N.T)
    with np.errstate(divide="ignore"):
        inverse = 1.0 / np.linalg.svd(Z, compute_uv=False)[:, -1]  # ‖Z⁻¹‖₂
    size = np.linalg.norm(K) + w**2 * np.linalg.norm(M) + w * np.linalg.norm(C)
    turn = 2 * w * np.linalg.norm(M) + np.linalg.norm(C)  # ‖Z′‖
    n = 10.0 * max(1, len(K))
    norm_u, norm_du = np.linalg.norm(u, axis=1), np.linalg.norm(du, axis=1)
    error = n * EPS * inverse * (size * norm_u + np.linalg.norm(F, axis=1))
    slope_error = n * EPS * inverse * (size * norm_du + np.linalg.norm(dF, axis=1) + turn * norm_u)
    slope_error = slope_error + inverse * turn * error
    spread = float(np.linalg.norm(N, 2))  # X = N u
    return Jet(w, u @ N.T, du @ N.T, spread * error, spread * slope_error)


def slope(j: int, at: Jet) -> Any:
    """g = d|Xⱼ|²/dω at each of the jet's frequencies."""
    import numpy as np

    return 2 * np.real(np.conj(at.X[:, j]) * at.dX[:, j])


AROUND = 0.2  # each natural frequency's own samples reach ±20 % of it, ...
SAMPLES = 21  # ... this many, log-spaced (1.8 % apart): a peak beside its mode is found whatever the grid


def brackets(system: Any, omega: Any, natural: tuple[float, ...]) -> list[list[tuple[float, float, bool]]]:
    """Per coordinate, each [lo, hi] where the slope of |Xⱼ|² changes sign between neighbouring samples
    (the grid's, and :data:`SAMPLES` about each natural frequency inside it): (lo, hi, True) for a
    maximum, False for a minimum."""
    import numpy as np

    lo, hi = float(omega[0]), float(omega[-1])
    own = [x * np.geomspace(1 / (1 + AROUND), 1 + AROUND, SAMPLES) for x in natural if lo < x < hi]
    w = np.unique(np.concatenate([np.asarray(omega, dtype=float), *own]))
    w = w[(w >= lo) & (w <= hi)]
    at = jet(system, w)
    found: list[list[tuple[float, float, bool]]] = []
    for j in range(len(system.coordinates)):
        with np.errstate(all="ignore"):
            g = slope(j, at)
        change = np.isfinite(g[:-1]) & np.isfinite(g[1:]) & (g[:-1] != 0) & ((g[:-1] > 0) != (g[1:] > 0))
        found.append([(float(w[k]), float(w[k + 1]), bool(g[k] > 0)) for k in np.flatnonzero(change)])
    return found


def locate(system: Any, j: int, lo: float, hi: float, maximum: bool) -> Located:
    """The extremum of |Xⱼ| where its slope changes sign in [lo, hi] (a ``maximum`` or a minimum), to full
    precision, with its bounds."""
    g = _slope_at(system, j)
    first = brentq(g, lo, hi, 4 * EPS * hi, 4 * EPS)
    bound = _omega_error(system, j, first)
    # again from a bracket of the root's own leading digits (well wider than its bound): the grid is gone
    unit = 10.0 ** math.ceil(math.log10(max(1e4 * bound, 8 * EPS * first)))
    centre = round(first / unit) * unit
    a, b = max(lo, centre - unit), min(hi, centre + unit)
    root = brentq(g, a, b, 4 * EPS * b, 4 * EPS) if (g(a) > 0) != (g(b) > 0) else first
    return _bounded(system, j, root, maximum)


def _slope_at(system: Any, j: int):
    def g(w: float) -> float:
        return float(slope(j, jet(system, [w]))[0])

    return g


def _omega_error(system: Any, j: int, w: float) -> float:
    """A bound on |w − the root of g|: (|g(w)| + δg)/|g′(w)|, twice."""
    at = jet(system, [w, w * (1 - 1e-6), w * (1 + 1e-6)], bounds=True)
    g = slope(j, at)
    curvature = abs(float(g[2] - g[1])) / (2e-6 * w)
    x, dx = abs(complex(at.X[0, j])), abs(complex(at.dX[0, j]))
    e, de = float(at.error[0]), float(at.slope_error[0])
    noise = 2 * (x * de + dx * e + e * de)
    if curvature == 0.0:
        return math.inf
    return SAFETY * (abs(float(g[0])) + noise) / curvature + 2 * math.ulp(w)


def _bounded(system: Any, j: int, w: float, maximum: bool) -> Located:
    import numpy as np

    at = jet(system, [w, w * (1 - 1e-6), w * (1 + 1e-6)], bounds=True)
    g = slope(j, at)
    curvature = float(g[2] - g[1]) / (2e-6 * w)
    dw = _omega_error(system, j, w)
    X, dX = complex(at.X[0, j]), complex(at.dX[0, j])
    size, e = abs(X), float(at.error[0])
    # how far the ω error can move |Xⱼ|: the flat top's ½|A″|δω² (A″ = g′/2A), never more than |X′|δω
    moved = SAFETY * abs(dX) * dw
    if size > 0:
        moved = min(moved, SAFETY * (abs(curvature) / (4 * size) * dw**2 + abs(float(g[0])) / (2 * size) * dw))
    amplitude_error = e + moved
    if size <= amplitude_error:  # 0 within its bound: a coordinate at rest has no phase
        return Located(w, dw, 0.0, amplitude_error, None, None, maximum)
    lag = -math.degrees(math.atan2(X.imag, X.real))
    lag = 180.0 if lag <= -180.0 else lag + 0.0
    turning = abs(float(np.imag(dX / X)))  # |dφ/dω| in rad per rad/s
    phase_error = math.degrees(SAFETY * e / size + SAFETY * turning * dw) + 2 * math.ulp(lag)
    return Located(w, dw, size, amplitude_error, lag, phase_error, maximum)
