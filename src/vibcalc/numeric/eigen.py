"""The numeric symmetric eigenproblem K φ = ω² M φ of an undamped system: dense, or banded for long chains.

The Cholesky reduction M = L Lᵀ to (L⁻¹ K L⁻ᵀ) ψ = ω² ψ, φ = L⁻ᵀ ψ (what LAPACK's sygvd does, in numpy so
that ``freq`` need not import scipy); a diagonal M with a banded K (a chain of :data:`BANDED_FROM`
coordinates or more) goes to LAPACK's banded solver, and a cut solve finds the lowest ``count`` alone.

An eigenvalue from a symmetric solver is good to about eps·‖K‖ absolute: the lowest ω² of a long chain
(ω²_max/ω²_min ≈ 4·10⁶ at 1000 masses) kept only ~11 digits. A system given as springs, K = Sᵀ diag(k) S,
has its ω² refined by the Rayleigh quotient Σ k (Sφ)² / Σ m φ² (:func:`rayleigh_refined`): a sum of
positive terms, each stretch x_{i+1} − x_i a difference of nearby numbers (exact), so good to a few eps
relative; and its error from the vector's is the square of the solver's relative error (1e-11 → 1e-22).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from vibcalc.numeric.mode_numbers import ZERO_TOLERANCE, ModeNumbers, unit_largest, w2_scale

if TYPE_CHECKING:
    import numpy as np


def symmetric_generalized_eigh(K, M, count: int | None = None):
    """Eigenvalues (ascending) and M-orthonormal eigenvectors of K φ = λ M φ (the ``count`` lowest only:
    scipy's ``eigh`` with ``subset_by_index`` on the same reduced matrix)."""
    import numpy as np

    L = np.linalg.cholesky((M + M.T) / 2)
    Linv = np.linalg.inv(L)
    A = Linv @ ((K + K.T) / 2) @ Linv.T
    if count is None:
        w2, psi = np.linalg.eigh((A + A.T) / 2)
    else:
        from scipy.linalg import eigh

        w2, psi = eigh((A + A.T) / 2, subset_by_index=[0, count - 1])
    return w2, Linv.T @ psi


def largest_eigenvalue(K, M) -> float:
    """The largest λ of K φ = λ M φ alone (what a cut solve leaves out of the zero tolerance's scale)."""
    banded = banded_eigh(K, M, top=True)
    if banded is not None:
        return float(banded[0][-1])
    import numpy as np
    from scipy.linalg import eigh

    L = np.linalg.cholesky((M + M.T) / 2)
    Linv = np.linalg.inv(L)
    A = Linv @ ((K + K.T) / 2) @ Linv.T
    n = A.shape[0]
    return float(eigh((A + A.T) / 2, eigvals_only=True, subset_by_index=[n - 1, n - 1])[-1])


BANDED_FROM = 64  # below this many coordinates the dense solver is as quick and needs no scipy


def banded_eigh(K, M, count: int | None = None, top: bool = False, values_only: bool = False):
    """K φ = λ M φ for a diagonal M and a banded K (a chain), with LAPACK's banded solver; None otherwise.

    D^(-1/2) K D^(-1/2) keeps K's band; the eigenvectors come back M-orthonormal like
    :func:`symmetric_generalized_eigh`'s. A tridiagonal K goes to ``eigh_tridiagonal``. ``count``: the
    ``count`` lowest only (``select='i'``); ``top``: the largest eigenvalue alone, no vectors;
    ``values_only``: every eigenvalue, no vectors (``(values, None)``).
    """
    import numpy as np

    n = M.shape[0]
    if n < BANDED_FROM or np.count_nonzero(M - np.diag(np.diag(M))) or np.min(np.diag(M)) <= 0:
        return None
    rows, cols = np.nonzero(K)
    band = int(np.max(np.abs(rows - cols))) if len(rows) else 0
    if band > n // 8:
        return None
    scale = 1.0 / np.sqrt(np.diag(M))
    A = (K + K.T) / 2 * scale[:, None] * scale[None, :]
    bands = [np.diag(A, -d).copy() for d in range(max(band, 1) + 1)]
    return _solve_bands(bands, scale, count, top, values_only)


def _solve_bands(bands: list, scale, count: int | None, top: bool, values_only: bool):
    """:func:`banded_eigh`'s solve of D^(-1/2) K D^(-1/2), given as its diagonals (``bands[d]``: the
    entries (i + d, i)), with ``scale`` = D^(-1/2)."""
    import numpy as np
    from scipy.linalg import eig_banded, eigh_tridiagonal, eigvalsh_tridiagonal

    n, band = len(bands[0]), len(bands) - 1
    select = {} if count is None else {"select": "i", "select_range": (0, count - 1)}
    if top:
        select = {"select": "i", "select_range": (n - 1, n - 1)}
    if band <= 1:
        diagonal, off = bands[0], bands[1]
        if top or values_only:
            return eigvalsh_tridiagonal(diagonal, off, **select), None
        w2, psi = eigh_tridiagonal(diagonal, off, **select)
    else:
        lower = np.zeros((band + 1, n))
        for d in range(band + 1):
            lower[d, : n - d] = bands[d]
        if top or values_only:
            return eig_banded(lower, lower=True, eigvals_only=True, **select), None
        w2, psi = eig_banded(lower, lower=True, **select)
    return w2, scale[:, None] * psi


def sparse_banded_eigh(mass_diagonal, K, band: int, count: int | None = None, top: bool = False):
    """:func:`banded_eigh` of a diagonal M (its diagonal) and a sparse symmetric K (scipy.sparse) of
    bandwidth ``band``: the same diagonals, computed entry by entry as the dense one computes them, to
    the same solver, so the same numbers, without an n × n array."""
    import numpy as np

    n = len(mass_diagonal)
    scale = 1.0 / np.sqrt(mass_diagonal)
    bands = []
    for d in range(max(band, 1) + 1):
        below, above = K.diagonal(-d), K.diagonal(d)  # (i + d, i) and (i, i + d)
        bands.append((below + above) / 2 * scale[d:] * scale[: n - d])
    return _solve_bands(bands, scale, count, top, top)


def banded_lowest(mass_diagonal, K, band: int) -> float:
    """The lowest λ of K φ = λ M φ alone (diagonal M, sparse banded K)."""
    return float(sparse_banded_eigh(mass_diagonal, K, band, count=1, top=False)[0][0])


def rayleigh_refined(w2, vectors, mass_diagonal, springs, stiffness):
    """ω² of each column φ of ``vectors`` as its Rayleigh quotient Σ k (Sφ)² / Σ m φ² (``springs``: S, one
    row a spring's stretch coefficients; ``stiffness``: the springs' k), where that is positive; ``w2``'s
    value elsewhere.

    >>> import numpy as np; from scipy import sparse
    >>> float(rayleigh_refined(np.array([2.9]), np.array([[1.0], [1.0]]), np.ones(2),
    ...     sparse.csr_array(np.array([[1.0, 0.0], [-1.0, 1.0], [0.0, 1.0]])), np.array([3.0, 5.0, 3.0]))[0])
    3.0
    """
    import numpy as np

    stretches = springs @ vectors
    energy = np.einsum("ij,ij->j", stretches, stiffness[:, None] * stretches)
    kinetic = np.einsum("ij,ij->j", vectors, mass_diagonal[:, None] * vectors)
    quotient = energy / kinetic
    return np.where((w2 > 0) & (quotient > 0) & np.isfinite(quotient), quotient, w2)


def sparse_undamped_modes(
    mass_diagonal, K, band: int, count: int | None = None, springs=None, stiffness=None
) -> list[ModeNumbers]:
    """:func:`modal_analysis` of M q̈ + K q = 0 with a diagonal M and a sparse banded K, as the dense path
    computes it for a chain (the scaling of M to unit size, the cut solve, the zero tolerance's scale,
    the mass normalisation), in O(n · count) memory. With ``springs`` and ``stiffness`` (K = Sᵀ diag(k) S),
    ω² is refined by :func:`rayleigh_refined`."""
    import numpy as np

    n = len(mass_diagonal)
    if n == 0:
        return []
    mass_scale = float(np.max(np.abs(np.sort(mass_diagonal))))
    diagonal, K = mass_diagonal / mass_scale, K / mass_scale
    cut = count if count is not None and count < n and n >= BANDED_FROM else None
    w2, vectors = sparse_banded_eigh(diagonal, K, band, cut)
    if count is not None and cut is None:
        w2, vectors = w2[:count], vectors[:, :count]
    if cut is None:
        largest = float(np.max(np.abs(w2)))
    else:
        top = float(sparse_banded_eigh(diagonal, K, band, top=True)[0][-1])
        largest = max(float(np.max(np.abs(w2))), abs(top))
    coo = K.tocoo()
    ratios = float(np.max(np.abs(coo.data / diagonal[coo.row]))) if coo.nnz else 0.0
    scale = max(ratios, largest)
    if springs is not None and stiffness is not None:
        w2 = rayleigh_refined(w2, vectors, diagonal, springs, stiffness / mass_scale)
    # in the layout M @ vectors has (C order): einsum's order of summation, so its last bit, follows the layout
    masses = np.einsum("ij,ij->j", vectors, np.ascontiguousarray(diagonal[:, None] * vectors))
    from scipy import sparse

    refined = springs is not None and stiffness is not None
    bounds = eigenvalue_bounds(sparse.diags_array(diagonal), sparse.csr_array(K), w2, vectors, rayleigh=refined)
    out = []
    for j, value in enumerate(w2):
        vector = vectors[:, j]
        mass_norm = vector / np.sqrt(abs(masses[j]))
        mode = real_w2_mode(float(value), ZERO_TOLERANCE * scale)
        if mode.omega:
            mode.omega_error = omega_bound(float(value), float(bounds[j]))
        mode.shape = unit_largest(vector)
        mode.shape_mass_normalised = mass_norm * (1 if mass_norm @ mode.shape >= 0 else -1)
        mode.shape_mass_normalised = mode.shape_mass_normalised / np.sqrt(mass_scale)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    return out[:count] if count is not None else out


def eigenvalue_bounds(M, K, w2, vectors, rayleigh: bool = False, exact: bool = False):
    """A bound on |λ − λ̂| for each computed pair (λ̂ = ``w2[j]``, φ = ``vectors[:, j]``) of K φ = λ M φ
    (M, K numpy arrays or scipy.sparse; symmetric, M positive definite).

    The symmetric-definite pencil's residual bound: some λ lies within ‖r‖_M⁻¹ / ‖φ‖_M of λ̂, r = Kφ − λ̂Mφ
    (‖x‖²_M⁻¹ ≤ ‖x‖² / μ_min(M)), r computed in long double with its round-off γ(|K||φ| + |λ̂||M||φ|),
    γ = (n + 1)·the long double's eps, added (in double, r's round-off alone would be ~n·eps·‖K‖‖φ‖, far
    above the pair's own error); and the round-off of M and K's entries themselves (relative eps each, to
    first order): eps·(|φ|ᵀ|K||φ| + |λ̂||φ|ᵀ|M||φ|) / φᵀMφ. ``rayleigh``: λ̂ is φ's Rayleigh quotient
    (:func:`rayleigh_refined`), so Kato–Temple's ‖r‖²/gap (the gap to the neighbouring λ̂, less their
    bounds) plus (n + 2)·eps·λ̂ for its sums, where that is smaller.

    >>> import numpy as np
    >>> float(eigenvalue_bounds(np.eye(1), np.array([[4.0]]), np.array([4.0]), np.ones((1, 1)))[0]) < 1e-14
    True
    """
    import numpy as np

    eps = float(np.finfo(float).eps)
    V = np.asarray(vectors, dtype=float)
    n = V.shape[0]
    absolute = np.abs(V)
    wide = np.longdouble
    VL = V.astype(wide)
    residual = (K.astype(wide) @ VL - (M.astype(wide) @ VL) * w2.astype(wide)[None, :]).astype(float)
    MV = M @ V
    absM, absK = abs(M), abs(K)
    spread = absK @ absolute + (absM @ absolute) * np.abs(w2)[None, :]  # |K||φ| + |λ̂||M||φ|
    size = np.sqrt(np.abs(np.einsum("ij,ij->j", V, MV)))  # ‖φ‖_M
    data = np.zeros_like(size) if exact else eps * np.einsum("ij,ij->j", absolute, spread)
    lowest = _lowest_mass(M)
    wide_eps = float(np.finfo(wide).eps)
    r = (np.linalg.norm(residual, axis=0) + (n + 1) * wide_eps * np.linalg.norm(spread, axis=0)) / np.sqrt(lowest)
    bound = r / size + data / size**2
    if not rayleigh or len(w2) < 2:
        return bound
    others = np.full(len(w2), np.inf)
    lower, upper = w2[:-1] + bound[:-1], w2[1:] - bound[1:]
    others[1:] = np.minimum(others[1:], w2[1:] - lower)
    others[:-1] = np.minimum(others[:-1], upper - w2[:-1])
    others[-1] = 0.0  # the next λ above the last one found is not known: no gap
    temple = np.where(others > bound, (r / size) ** 2 / np.maximum(others - bound, 1e-300), np.inf)
    return np.minimum(bound, temple + (n + 2) * eps * np.abs(w2) + data / size**2)


def _lowest_mass(M) -> float:
    """The smallest eigenvalue of M (a diagonal one's smallest entry)."""
    import numpy as np

    if hasattr(M, "tocoo") or not np.count_nonzero(M - np.diag(np.diag(M))):
        return float(np.min(M.diagonal()))
    return float(np.linalg.eigvalsh((M + M.T) / 2)[0])


def omega_bound(w2: float, bound: float) -> float:
    """The bound on ω = √λ̂ from one on λ̂ (:func:`eigenvalue_bounds`), with the square root's round-off;
    inf where λ̂ − bound is not positive.

    >>> omega_bound(4.0, 4e-10) < 1.01e-10
    True
    """
    import math

    if not w2 - bound > 0:
        return math.inf
    omega = math.sqrt(w2)
    return omega - math.sqrt(w2 - bound) + 2 * 2.220446049250313e-16 * omega


def real_w2_mode(w2: float, tol: float) -> ModeNumbers:
    """The mode of a real root ω² of det(K − ω²M) = 0 with its eigenvalues s = ±√(−ω²): a rigid-body mode
    (|ω²| ≤ ``tol``: s = 0 twice), a divergence (ω² < 0: s = ±σ) or an oscillation (s = ±iω)."""
    import math

    if abs(w2) <= tol:
        return ModeNumbers("rigid-body", 0.0, eigenvalues=(0j, 0j))
    if w2 < 0:
        sigma = math.sqrt(-w2)
        return ModeNumbers("unstable", None, growth_rate=sigma, eigenvalues=(complex(sigma), complex(-sigma)))
    omega = math.sqrt(w2)
    return ModeNumbers("oscillatory", omega, omega_n=omega, eigenvalues=(complex(0, omega), complex(0, -omega)))


def undamped_modes(M, K, count: int | None = None, exact: bool = False) -> list[ModeNumbers]:
    """The modes of the symmetric (or, in M⁻¹K, non-symmetric) undamped problem, ascending in ω²; with
    ``count``, the lowest ``count`` (solved for alone from :data:`BANDED_FROM` coordinates on). ``exact``:
    M and K hold the problem's entries without rounding (:func:`eigenvalue_bounds`)."""
    import numpy as np

    n = M.shape[0]
    symmetric = np.allclose(K, K.T, rtol=1e-10, atol=1e-12 * max(1.0, np.max(np.abs(K))))
    # a cut solve pays only from BANDED_FROM coordinates on: below, the whole one (numpy, no scipy) is cut
    cut = count if count is not None and count < n and n >= BANDED_FROM and symmetric else None
    banded = banded_eigh(K, M, cut) if symmetric else None
    if banded is not None:
        w2, vectors = banded
    elif symmetric:
        w2, vectors = symmetric_generalized_eigh(K, M, cut)
    else:
        w2, vectors = np.linalg.eig(np.linalg.solve(M, K))
        order = np.argsort(w2.real)
        w2, vectors = w2[order].real, vectors[:, order].real
    if count is not None and cut is None:
        w2, vectors = w2[:count], vectors[:, :count]
    # the zero tolerance's scale is that of the whole problem, whether solved whole or cut
    largest = (
        float(np.max(np.abs(w2))) if cut is None else max(float(np.max(np.abs(w2))), abs(largest_eigenvalue(K, M)))
    )
    scale = max(w2_scale(M, K), largest)
    masses = np.einsum("ij,ij->j", vectors, M @ vectors)  # φᵀMφ of every mode at once
    bounds = eigenvalue_bounds(M, K, w2, vectors, exact=exact) if symmetric else None
    out = []
    for j, value in enumerate(w2):
        vector = vectors[:, j]
        mass_norm = vector / np.sqrt(abs(masses[j]))
        mode = real_w2_mode(float(value), ZERO_TOLERANCE * scale)
        if bounds is not None and mode.omega:
            mode.omega_error = omega_bound(float(value), float(bounds[j]))
        mode.shape = unit_largest(vector)
        mode.shape_mass_normalised = mass_norm * (1 if mass_norm @ mode.shape >= 0 else -1)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    return out


def _mass_eigenvalues(M: np.ndarray) -> np.ndarray:
    """The eigenvalues of the symmetric part of M, ascending; a diagonal M's are its diagonal (the
    same numbers LAPACK returns, without an n³ solve for a long chain)."""
    import numpy as np

    diagonal = np.diag(M)
    if not np.count_nonzero(M - np.diag(diagonal)):
        return np.sort(diagonal)
    return np.linalg.eigvalsh((M + M.T) / 2)


def _check_mass(M: np.ndarray) -> None:
    import numpy as np

    if M.size == 0:
        return
    eig = _mass_eigenvalues(M)
    top = float(np.max(np.abs(eig)))
    if top > 0 and np.min(eig) < -1e-12 * top:
        raise ValueError("the kinetic energy is negative for some motion: the mass matrix is not positive definite")
    if top == 0 or np.min(eig) <= 1e-12 * top:
        raise ValueError("the mass matrix is singular: some coordinate has no inertia")


def symmetric(K) -> bool:
    """Whether K is symmetric to 1e-12 of its largest entry."""
    import numpy as np

    top = float(np.max(np.abs(K))) if K.size else 0.0
    return bool(np.all(np.abs(K - K.T) <= 1e-12 * top))


def unit_mass(M, K, exact: bool = False):
    """M and K scaled to M of unit size (the answers do not change, the tolerances become relative), once M
    is checked positive definite (ValueError otherwise); ``exact`` stays true only for a scale of 2ⁿ. Returns
    (M, K, exact, the scale)."""
    import math

    import numpy as np

    _check_mass(M)
    mass_scale = float(np.max(np.abs(_mass_eigenvalues(M))))
    return M / mass_scale, K / mass_scale, exact and math.frexp(mass_scale)[0] == 0.5, mass_scale  # 2ⁿ: exact


__all__ = [
    "BANDED_FROM",
    "banded_eigh",
    "banded_lowest",
    "eigenvalue_bounds",
    "largest_eigenvalue",
    "omega_bound",
    "rayleigh_refined",
    "real_w2_mode",
    "sparse_banded_eigh",
    "sparse_undamped_modes",
    "symmetric",
    "symmetric_generalized_eigh",
    "undamped_modes",
    "unit_mass",
]
