"""The forced Duffing oscillator m x'' + c x' + k x + k₃x³ = F cos ωt without vibcalc: the first-harmonic
amplitudes (Nayfeh & Mook, Nonlinear Oscillations (1979), §4.1: the roots u = A² of a cubic, numpy), the
folds where their number changes, a solve_ivp run's settled first-harmonic amplitude, and the exact folds of
the periodic response (no harmonic truncation): shooting on the period map with its monodromy matrix."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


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


def _period_map(x0: float, v0: float, w: float, m: float, k: float, k3: float, c: float, F: float):
    """The state after one forcing period from (x, x') = (x0, v0) at t = 0, and the monodromy matrix
    (the variational equations integrated beside the motion)."""

    def rhs(t, y):
        x, v = y[0], y[1]
        jacobian = np.array([[0.0, 1.0], [-(k + 3 * k3 * x * x) / m, -c / m]])
        P = y[2:].reshape(2, 2)
        return np.concatenate(([v, (F * math.cos(w * t) - c * v - k * x - k3 * x**3) / m], (jacobian @ P).ravel()))

    solution = solve_ivp(rhs, (0, 2 * math.pi / w), [x0, v0, 1, 0, 0, 1], method="DOP853", rtol=1e-12, atol=1e-14)
    end = solution.y[:, -1]
    return end[:2], end[2:].reshape(2, 2)


def periodic_fold(w_guess: float, A_guess: float, m: float, k: float, k3: float, c: float, F: float) -> float:
    """The frequency of the periodic response's fold nearest (ω, A) = (w_guess, A_guess): the T-periodic orbit
    x(T) = x(0), x'(T) = x'(0) whose monodromy matrix Φ has det(Φ − I) = 0 (a multiplier +1, the turning
    point), solved by fsolve from the first-harmonic state at the guess."""
    return float(_periodic_fold_state(w_guess, A_guess, m, k, k3, c, F)[2])


def periodic_fold_amplitude(
    w_guess: float, A_guess: float, m: float, k: float, k3: float, c: float, F: float
) -> tuple[float, float]:
    """(ω, √(a₁² + b₁²)) at the periodic fold of :func:`periodic_fold`: the first harmonic of that orbit, the
    Fourier integrals over one period by the trapezoid rule on 4096 samples (spectrally exact for a periodic
    x(t)), the orbit from solve_ivp (DOP853, rtol 1e-13)."""
    x0, v0, w = _periodic_fold_state(w_guess, A_guess, m, k, k3, c, F)
    T = 2 * math.pi / w
    t = np.arange(4096) * T / 4096

    def rhs(s, y):
        return [y[1], (F * math.cos(w * s) - c * y[1] - k * y[0] - k3 * y[0] ** 3) / m]

    x = solve_ivp(rhs, (0, T), [x0, v0], method="DOP853", rtol=1e-13, atol=1e-14, t_eval=t).y[0]
    return float(w), float(math.hypot(2 * np.mean(x * np.cos(w * t)), 2 * np.mean(x * np.sin(w * t))))


def _periodic_fold_state(w_guess: float, A_guess: float, m: float, k: float, k3: float, c: float, F: float):
    """(x(0), x'(0), ω) of the periodic fold nearest the guess (see :func:`periodic_fold`)."""
    d = k - m * w_guess**2 + 0.75 * k3 * A_guess**2
    a, b = np.linalg.solve([[d, c * w_guess], [-c * w_guess, d]], [F, 0.0])  # x ≈ a cos ωt + b sin ωt

    def residual(u):
        x0, v0, w = u
        end, P = _period_map(x0, v0, w, m, k, k3, c, F)
        return [end[0] - x0, end[1] - v0, np.linalg.det(P - np.eye(2))]

    u, _, found, message = fsolve(residual, [a, b * w_guess, w_guess], full_output=True, xtol=1e-13)
    if found != 1 or max(abs(r) for r in residual(u)) > 1e-10:
        raise AssertionError(f"no periodic fold near {w_guess}: {message}")
    return u


def periodic_folds(m: float, k: float, k3: float, c: float, F: float, top: float = 3.0) -> list[float]:
    """Every fold of the periodic response below ``top``, each started from a first-harmonic fold (its merging
    pair of amplitudes), sorted."""
    out = []
    for w in folds(lambda w: len(amplitudes(w, m, k, k3, c, F)), np.linspace(0.3, top, 541)):
        inside = amplitudes(w + 1e-4, m, k, k3, c, F) if len(amplitudes(w + 1e-4, m, k, k3, c, F)) == 3 else None
        A = amplitudes(w - 1e-4, m, k, k3, c, F) if inside is None else inside
        # the two amplitudes that merge at the fold: the pair nearest each other on the three-state side
        pair = min(zip(A, A[1:]), key=lambda p: p[1] - p[0])
        out.append(periodic_fold(w, sum(pair) / 2, m, k, k3, c, F))
    return sorted(out)


def periodic_orbit(
    w: float, coefficients, m: float, k: float, k3: float, c: float, F: float, harmonics: int = 10
) -> tuple[float, float, list[float]]:
    """The exact T-periodic response at ω (no harmonic truncation): shooting, x(T) = x(0) and x'(T) = x'(0) by
    damped Newton on the period map and its monodromy matrix (solve_ivp DOP853, rtol 1e-12) from the state of
    the truncated motion
    ``coefficients`` (c₀, c₁, s₁, …, the motion c₀ + Σ cₕ cos hωt + sₕ sin hωt). Returns the first harmonic's
    amplitude √(c₁² + s₁²), its lag φ = atan2(s₁, c₁) in degrees, and the orbit's c₀, c₁, s₁, … up to
    ``harmonics``, the Fourier integrals by the trapezoid rule on 4096 samples (spectrally exact)."""
    u = np.array(
        [coefficients[0] + sum(coefficients[1::2]), w * sum(h * s for h, s in enumerate(coefficients[2::2], 1))]
    )
    end, P = _period_map(u[0], u[1], w, m, k, k3, c, F)
    gap = end - u
    for _ in range(60):  # damped Newton on x(T) − x(0) = 0 with the monodromy matrix: unstable orbits too
        if max(abs(gap)) < 1e-12:
            break
        step = np.linalg.solve(P - np.eye(2), gap)
        for halving in range(40):  # the step halved until the gap shrinks (a strongly unstable orbit)
            trial = u - step / 2**halving
            with np.errstate(all="ignore"):
                end, P = _period_map(trial[0], trial[1], w, m, k, k3, c, F)
            if np.all(np.isfinite(end)) and np.linalg.norm(end - trial) < np.linalg.norm(gap):
                break
        u, gap = trial, end - trial
    else:
        raise AssertionError(f"no periodic orbit at {w} near {coefficients[:3]}: off by {max(abs(gap)):.2e}")
    T = 2 * math.pi / w
    t = np.arange(4096) * T / 4096

    def rhs(s, y):
        return [y[1], (F * math.cos(w * s) - c * y[1] - k * y[0] - k3 * y[0] ** 3) / m]

    x = solve_ivp(rhs, (0, T), list(u), method="DOP853", rtol=1e-13, atol=1e-15, t_eval=t).y[0]
    out = [float(np.mean(x))]
    for h in range(1, harmonics + 1):
        out += [float(2 * np.mean(x * np.cos(h * w * t))), float(2 * np.mean(x * np.sin(h * w * t)))]
    return math.hypot(out[1], out[2]), math.degrees(math.atan2(out[2], out[1])), out


def balance_fold(
    w_guess: float, A_guess: float, phase_guess: float, m: float, k: float, k3: float, c: float, F: float, odd: int = 4
) -> tuple[float, float]:
    """The fold (ω, first-harmonic amplitude) of m x'' + c x' + k x + k3 x³ = F cos ωt by a harmonic balance
    of the odd harmonics 1, 3, …, 2·odd − 1 in mpmath at 25 digits, with the exact fold condition det ∂R/∂a = 0
    (the Jacobian in the coefficients at fixed ω, the cubic's part built analytically) solved with R = 0 by
    Newton (mpmath.findroot): independent of vibcalc's continuation, refinement and sampling. The Galerkin
    projections are exact: 16·odd samples a period keep the cubic's aliases above the balanced harmonics."""
    import mpmath as mp

    with mp.workdps(25):
        ks = [2 * i + 1 for i in range(odd)]
        M = 16 * odd
        th = [2 * mp.pi * j / M for j in range(M)]
        basis = [[mp.cos(h * t) for t in th] for h in ks], [[mp.sin(h * t) for t in th] for h in ks]

        def x_of(a):
            return [
                mp.fsum(a[2 * i] * basis[0][i][j] + a[2 * i + 1] * basis[1][i][j] for i in range(odd)) for j in range(M)
            ]

        def project(g):
            out = []
            for i in range(odd):
                out += [2 * mp.fsum(g[j] * basis[p][i][j] for j in range(M)) / M for p in (0, 1)]
            return out

        def residual(a, w):
            cubic = project([k3 * v**3 for v in x_of(a)])
            R = []
            for i, h in enumerate(ks):
                ca, sa = a[2 * i], a[2 * i + 1]
                R.append((k - m * (h * w) ** 2) * ca + c * h * w * sa + cubic[2 * i] - (F if h == 1 else 0))
                R.append((k - m * (h * w) ** 2) * sa - c * h * w * ca + cubic[2 * i + 1])
            return R

        def jacobian_det(a, w):
            square = [3 * k3 * v**2 for v in x_of(a)]
            J = mp.zeros(2 * odd, 2 * odd)
            for col in range(2 * odd):
                i, p = divmod(col, 2)
                column = project([square[j] * basis[p][i][j] for j in range(M)])
                h = ks[i]
                column[col] += k - m * (h * w) ** 2
                column[2 * i + 1 - p] += c * h * w if p else -c * h * w
                for r in range(2 * odd):
                    J[r, col] = column[r]
            return mp.det(J)

        w0 = mp.mpf(w_guess)
        start = [mp.mpf(0)] * (2 * odd)
        start[0], start[1] = A_guess * mp.cos(phase_guess), A_guess * mp.sin(phase_guess)
        a = list(mp.findroot(lambda *v: residual(list(v), w0), start, tol=mp.mpf(10) ** -22, maxsteps=60))
        found = list(
            mp.findroot(
                lambda *v: [*residual(list(v[:-1]), v[-1]), jacobian_det(list(v[:-1]), v[-1])],
                [*a, w0],
                tol=mp.mpf(10) ** -22,
                maxsteps=60,
            )
        )
        return float(found[-1]), float(mp.sqrt(found[0] ** 2 + found[1] ** 2))
