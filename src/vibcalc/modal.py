"""Numeric modal analysis of M q'' + C q' + K q = 0 (numpy/scipy).

Undamped symmetric systems use the generalized symmetric eigenproblem
K φ = ω² M φ, reduced with the Cholesky factor M = L Lᵀ to the standard
problem (L⁻¹ K L⁻ᵀ) ψ = ω² ψ, φ = L⁻ᵀ ψ — what LAPACK's sygvd (behind
``scipy.linalg.eigh(K, M)``) does, here in numpy so that ``freq`` need not
import scipy (0.2 s); the shapes come out mass-normalised. With damping
or gyroscopic terms the first-order (state-space) form is solved; each mode
gets ω_n = |s|, ζ = −Re(s)/|s| and ω_d = |Im(s)|.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ZERO_TOLERANCE = 1e-9


@dataclass
class ModeNumbers:
    kind: str  # oscillatory, rigid-body, unstable, overdamped
    omega: float | None
    zeta: float | None = None
    omega_d: float | None = None
    growth_rate: float | None = None
    shape: np.ndarray | None = None
    shape_mass_normalised: np.ndarray | None = None
    # a real initial state (q, q') that excites this mode alone
    initial_state: np.ndarray | None = None


def _unit_largest(vector: np.ndarray) -> np.ndarray:
    vector = np.asarray(vector)
    if np.iscomplexobj(vector):
        k = int(np.argmax(np.abs(vector)))
        vector = vector / vector[k]
        vector = vector.real
    k = int(np.argmax(np.abs(vector)))
    if vector[k] == 0:
        return vector
    out = vector / vector[k]
    out[np.abs(out) < 1e-12] = 0.0
    return out


def _check_mass(M: np.ndarray) -> None:
    if M.size == 0:
        return
    eig = np.linalg.eigvalsh((M + M.T) / 2)
    scale = max(1.0, float(np.max(np.abs(eig))))
    if np.min(eig) <= 1e-12 * scale:
        raise ValueError("the mass matrix is singular: some coordinate has no inertia")


def modal_analysis(M, K, C=None) -> list[ModeNumbers]:
    """Modes sorted by natural frequency (unstable ones first, by growth)."""
    M = np.atleast_2d(np.asarray(M, dtype=float))
    K = np.atleast_2d(np.asarray(K, dtype=float))
    n = M.shape[0]
    if n == 0:
        return []
    _check_mass(M)
    if C is None or not np.any(C):
        return _undamped(M, K)
    return _state_space(M, K, np.atleast_2d(np.asarray(C, dtype=float)))


def symmetric_generalized_eigh(K, M):
    """Eigenvalues (ascending) and M-orthonormal eigenvectors of K φ = λ M φ."""
    L = np.linalg.cholesky((M + M.T) / 2)
    Linv = np.linalg.inv(L)
    A = Linv @ ((K + K.T) / 2) @ Linv.T
    w2, psi = np.linalg.eigh((A + A.T) / 2)
    return w2, Linv.T @ psi


def _undamped(M, K) -> list[ModeNumbers]:
    symmetric = np.allclose(K, K.T, rtol=1e-10, atol=1e-12 * max(1.0, np.max(np.abs(K))))
    if symmetric:
        w2, vectors = symmetric_generalized_eigh(K, M)
    else:
        w2, vectors = np.linalg.eig(np.linalg.solve(M, K))
        order = np.argsort(w2.real)
        w2, vectors = w2[order].real, vectors[:, order].real
    scale = max(1.0, float(np.max(np.abs(w2))))
    out = []
    for j, value in enumerate(w2):
        vector = vectors[:, j]
        mass_norm = vector / np.sqrt(abs(vector @ M @ vector))
        if abs(value) <= ZERO_TOLERANCE * scale:
            mode = ModeNumbers("rigid-body", 0.0)
        elif value < 0:
            mode = ModeNumbers("unstable", None, growth_rate=float(np.sqrt(-value)))
        else:
            mode = ModeNumbers("oscillatory", float(np.sqrt(value)), zeta=None)
        mode.shape = _unit_largest(vector)
        mode.shape_mass_normalised = mass_norm * (1 if mass_norm @ mode.shape >= 0 else -1)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    return out


def _real_state(vector: np.ndarray, n: int) -> np.ndarray:
    """Re(v e^{iα}) with α chosen so the largest displacement is real and 1:
    starting there excites one complex mode pair and nothing else."""
    k = int(np.argmax(np.abs(vector[:n])))
    scaled = vector / vector[k]
    return scaled.real


def _state_space(M, K, C) -> list[ModeNumbers]:
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s, vectors = np.linalg.eig(A)
    scale = max(1.0, float(np.max(np.abs(s))))
    tol = 1e-9 * scale
    used = np.zeros(len(s), dtype=bool)
    out: list[ModeNumbers] = []
    # underdamped pairs: complex conjugates, take Im > 0
    for j in np.argsort(np.abs(s)):
        if used[j] or s[j].imag <= tol:
            continue
        k = int(np.argmin(np.abs(s - np.conj(s[j])) + used * 1e300))
        used[j] = used[k] = True
        wn = abs(s[j])
        zeta = -s[j].real / wn
        kind = "unstable" if s[j].real > tol else "oscillatory"
        mode = ModeNumbers(kind, float(wn), zeta=float(zeta), omega_d=float(abs(s[j].imag)))
        if kind == "unstable":
            mode.growth_rate = float(s[j].real)
        mode.shape = _unit_largest(vectors[:n, j])
        mode.initial_state = _real_state(vectors[:, j], n)
        out.append(mode)
    rest = [j for j in range(len(s)) if not used[j] and abs(s[j].imag) <= tol]
    rest.sort(key=lambda j: abs(s[j].real))
    # real roots pair into overdamped (or rigid-body, or unstable) modes
    while rest:
        j = rest.pop(0)
        k = rest.pop(0) if rest else None
        s1 = s[j].real
        s2 = s[k].real if k is not None else 0.0
        shape = _unit_largest(vectors[:n, k if k is not None and abs(s1) <= tol else j])
        if abs(s1) <= tol:
            mode = ModeNumbers("rigid-body", 0.0)
        elif s1 > tol or s2 > tol:
            mode = ModeNumbers("unstable", None, growth_rate=float(max(s1, s2)))
        else:
            wn = float(np.sqrt(s1 * s2))
            mode = ModeNumbers("overdamped", wn, zeta=float(-(s1 + s2) / (2 * wn)))
        mode.shape = shape
        mode.initial_state = np.concatenate([shape, np.zeros_like(shape)])
        out.append(mode)
    out.sort(key=lambda md: (md.kind != "unstable", md.omega if md.omega is not None else 0.0))
    return out[:n]
