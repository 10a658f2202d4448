"""Modes beyond the symmetric undamped eigenproblem, in numbers: circulatory forces (K ≠ Kᵀ: divergence and
flutter from the eigenvalues of M⁻¹K) and damped or gyroscopic systems (the first-order state-space form; each
mode gets ω_n = |s|, ζ = −Re(s)/|s| and ω_d = |Im(s)|)."""

from __future__ import annotations

from vibcalc.analysis.modal.numbers import (
    CRITICAL,
    ROUND_OFF_ZETA,
    ZERO_TOLERANCE,
    ModeNumbers,
    mode_order,
    real_state,
    unit_largest,
    w2_scale,
)


def circulatory_modes(M, K) -> list[ModeNumbers]:
    """M q̈ + K q = 0 with K ≠ Kᵀ: the eigenvalues λ = ω² of M⁻¹K.

    A real λ > 0 is an oscillation, λ < 0 a divergence; a complex pair λ, λ̄
    gives s = ±a ± ib: one growing oscillation (flutter) and one decaying.
    """
    import numpy as np

    lam, vectors = np.linalg.eig(np.linalg.solve(M, K))
    scale = max(w2_scale(M, K), float(np.max(np.abs(lam))))
    tol = ZERO_TOLERANCE * scale
    complex_tol = 1e-9 * scale  # Im λ below this: a real λ (a double root splits by √ε)
    out: list[ModeNumbers] = []
    used = np.zeros(len(lam), dtype=bool)
    for j in range(len(lam)):
        if used[j]:
            continue
        used[j] = True
        value = lam[j]
        if abs(value.imag) > complex_tol:
            k = int(np.argmin(np.abs(lam - np.conj(value)) + used * 1e300))
            used[k] = True
            s = np.sqrt(-complex(value))  # one root of s² = −λ
            a, b = abs(s.real), abs(s.imag)
            modulus = float(abs(s))
            vector = vectors[:, j]
            grow = s if s.real > 0 else -s  # ±s belong to this eigenvector (±s̄ to its conjugate)
            for growing in (True, False):
                root = grow if growing else -grow
                mode = ModeNumbers(
                    "flutter" if growing else "oscillatory",
                    modulus,
                    zeta=float(-root.real / modulus),
                    omega_d=float(b),
                    growth_rate=float(a) if growing else None,
                    modulus=modulus,
                )
                mode.shape = unit_largest(vector)
                state = np.concatenate([vector, root * vector])
                mode.initial_state = real_state(state, len(vector))
                out.append(mode)
            continue
        w2 = float(value.real)
        vector = vectors[:, j].real
        if abs(w2) <= tol:
            mode = ModeNumbers("rigid-body", 0.0)
        elif w2 < 0:
            mode = ModeNumbers("unstable", None, growth_rate=float(np.sqrt(-w2)))
        else:
            mode = ModeNumbers("oscillatory", float(np.sqrt(w2)))
            mode.omega_n = mode.omega
        mode.shape = unit_largest(vector)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    out.sort(key=mode_order)
    return out


def state_space_modes(M, K, C) -> list[ModeNumbers]:
    """The first-order form, time scaled by the fastest rate so that the tolerances are relative."""
    import numpy as np

    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s, vectors = np.linalg.eig(A)
    scale = float(np.max(np.abs(s)))
    tol = ZERO_TOLERANCE * scale
    used = np.zeros(len(s), dtype=bool)
    out: list[ModeNumbers] = []
    # complex pairs: take Im > 0
    for j in np.argsort(np.abs(s)):
        if used[j] or s[j].imag <= 1e-9 * scale:
            continue
        k = int(np.argmin(np.abs(s - np.conj(s[j])) + used * 1e300))
        used[j] = used[k] = True
        wn = float(abs(s[j]))
        zeta = float(-s[j].real / wn)
        if abs(zeta) <= ROUND_OFF_ZETA:
            zeta = 0.0  # round-off: the mode neither grows nor decays
        kind = "flutter" if zeta < 0 else "oscillatory"
        if kind == "oscillatory" and abs(zeta - 1) <= CRITICAL:  # a double real root split by rounding
            mode = ModeNumbers("critically-damped", wn, zeta=1.0, modulus=wn)
            mode.shape = unit_largest(vectors[:n, j].real)
            mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
            out.append(mode)
            continue
        mode = ModeNumbers(kind, wn, zeta=zeta, omega_d=float(abs(s[j].imag)), modulus=wn)
        if kind == "flutter":
            mode.growth_rate = float(s[j].real)
        mode.shape = unit_largest(vectors[:n, j])
        mode.initial_state = real_state(vectors[:, j], n)
        out.append(mode)
    rest = [j for j in range(len(s)) if not used[j]]
    rest.sort(key=lambda j: abs(s[j].real))
    # real roots pair into overdamped (or rigid-body, or divergent) modes
    while rest:
        j = rest.pop(0)
        other = rest.pop(0) if rest else None
        s1 = s[j].real
        s2 = s[other].real if other is not None else 0.0
        # for s = 0 the shape is the null vector of K (the rigid-body motion itself)
        shape = unit_largest(vectors[:n, j].real)
        if abs(s1) <= tol:
            mode = ModeNumbers("rigid-body", 0.0)
        elif s1 > tol or s2 > tol:
            mode = ModeNumbers("unstable", None, growth_rate=float(max(s1, s2)))
            if s2 > s1 and other is not None:
                shape = unit_largest(vectors[:n, other].real)
        else:
            wn = float(np.sqrt(s1 * s2))
            zeta = float(-(s1 + s2) / (2 * wn))
            if abs(zeta - 1) <= CRITICAL:
                mode = ModeNumbers("critically-damped", wn, zeta=1.0, modulus=wn)
            else:
                mode = ModeNumbers("overdamped", wn, zeta=zeta, modulus=wn)
        mode.shape = shape
        mode.initial_state = np.concatenate([shape, np.zeros_like(shape)])
        out.append(mode)
    out.sort(key=mode_order)
    return out[:n]
