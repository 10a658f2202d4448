"""Bounds on the numbers of the modes beyond the symmetric undamped eigenproblem: how far each eigenvalue of
the state matrix (or of M⁻¹K with K ≠ Kᵀ) can lie from the exact one — a simple one's by its condition
number, a double one's (critical damping, a flutter load) by the Jordan-chain constant — and an overdamped
mode's ζ from both its roots'."""

from __future__ import annotations

import math

_EPS = 2.220446049250313e-16


def state_perturbation(M, A) -> float:
    """A bound on the change of A = [[0, I], [−M⁻¹K, −M⁻¹C]] that stands for every rounding behind its
    eigenvalues: LAPACK's backward error (ε‖A‖_F: the LAPACK Users' Guide's approximate error bound for the
    nonsymmetric eigenproblem), the rounding of A's entries (ε‖A‖_F again) and M⁻¹'s (n·ε·κ(M) relative)."""
    import numpy as np

    n = M.shape[0]
    condition = float(np.linalg.cond(M))
    lower = float(np.linalg.norm(A[n:]))
    return _EPS * (2 * float(np.linalg.norm(A)) + n * (condition if np.isfinite(condition) else 1e300) * lower)


def eigenvalue_bounds(A, vectors, perturbation: float):
    """A bound on |s − the exact s| of each eigenvalue of A (columns ``vectors`` its right eigenvectors):
    twice the first-order one, κ(s)·‖E‖ with κ(s) = ‖y‖‖x‖/|yᴴx| (the rows of V⁻¹ are the left
    eigenvectors y, so yᴴx = 1) and ‖E‖ ≤ ``perturbation``; inf where V is singular (a defective root).
    It holds while the bound stays well below the distance to the next eigenvalue (:func:`resolved`).

    >>> import numpy as np
    >>> A = np.array([[0.0, 1.0], [-100.0, -2.0]]); s, V = np.linalg.eig(A)
    >>> [f"{b:.1e}" for b in eigenvalue_bounds(A, V, 1e-13)]  # κ ≈ 5 for s = −1 ± i√99
    ['1.0e-12', '1.0e-12']
    """
    import numpy as np

    try:
        left = np.linalg.inv(vectors)
    except np.linalg.LinAlgError:
        return np.full(vectors.shape[1], np.inf)
    with np.errstate(over="ignore", invalid="ignore"):  # a defective root's row of V⁻¹ overflows: κ = inf
        condition = np.linalg.norm(left, axis=1) * np.linalg.norm(vectors, axis=0)
        out = 2 * condition * perturbation
    return np.where(np.isfinite(out), out, np.inf)


def double_root_bound(A, roots, pair: tuple[int, int], perturbation: float) -> float:
    """A bound on how far each exact eigenvalue of the two that ``pair`` (indices into A's eigenvalues
    ``roots``) stand for lies from the nearer of the two computed ones: a double root split by rounding (a
    critically damped mode, two frequencies meeting at a flutter load), where :func:`eigenvalue_bounds`
    (∝ 1/split) does not hold. ``perturbation`` bounds ‖E‖, the change of A standing for the roundings.

    The derivation. Order the Schur form A = Z T Zᴴ so that the pair comes first, T = [[B, T₁₂], [0, T₂₂]]
    (B 2 × 2), and block-diagonalise with R solving B R − R T₂₂ = −T₁₂: A X = X diag(B, T₂₂) with
    X = Z [[I, R], [0, I]], whose first two rows of X⁻¹ are Y = [I, −R] Zᴴ, ‖Y‖ = √(1 + ‖R‖²) (Stewart's
    block condition number; Y = Zᴴ, ‖Y‖ = 1, when A is 2 × 2). To first order in E the pair of A + E is that
    of B + F, F = Y E Z[:, :2], ‖F‖ ≤ η = ‖Y‖‖E‖ (exactly when A is 2 × 2). B is upper triangular,
    [[b₁, t], [0, b₂]]; t is the Jordan-chain constant (for b₁ = b₂ the chain x₂ = e₂/t and the left vector
    y = t·e₂ give ‖y‖‖x₁‖ = |t|). An eigenvalue μ of B + F has σ_min(μ − B) ≤ η, and σ_min(μ − B) =
    |det(μ − B)|/σ_max(μ − B) ≥ d₁d₂/(d₁ + d₂ + |t|), dᵢ = |μ − bᵢ|. With d = min dᵢ and g = |b₁ − b₂|
    (d₁d₂ ≥ d², d₁ + d₂ ≤ 2d + g): d² ≤ η(2d + g + |t|), so

        d ≤ η + √(η² + η(g + |t|)),

    the √ of the perturbation times the Jordan-chain constant as g → 0. It is returned with η doubled (the
    pair's coupling to the rest of A is second order, as :func:`eigenvalue_bounds` doubles its first-order
    bound) and B's own rounding added; inf where the pair cannot be split off the rest.

    >>> import numpy as np
    >>> A = np.array([[0.0, 1.0], [-100.0, -20.0]])  # c = 2√(km): s = −10 twice, |t| = 101
    >>> f"{double_root_bound(A, np.linalg.eigvals(A), (0, 1), 7e-14):.1e}"  # ≈ √((2·7e-14 + 4ε·101) · 101)
    '4.8e-06'
    """
    import numpy as np
    from scipy.linalg import schur, solve_sylvester

    j, k = pair
    center = (roots[j] + roots[k]) / 2
    near = max(abs(roots[j] - center), abs(roots[k] - center))
    others = [abs(r - center) for i, r in enumerate(roots) if i not in (j, k)]
    radius = (near + min(others)) / 2 if others else np.inf
    if not near < radius:
        return float("inf")
    T, Z, inside = schur(A.astype(complex), output="complex", sort=lambda x: abs(x - center) < radius)
    if inside != 2:
        return float("inf")
    B = T[:2, :2]
    R = solve_sylvester(B, -T[2:, 2:], -T[:2, 2:]) if len(T) > 2 else np.zeros((2, 0))
    coupling = float(np.sqrt(1 + np.linalg.norm(R, 2) ** 2)) if R.size else 1.0
    size = float(np.linalg.norm(B))
    eta = 2 * coupling * perturbation + 4 * _EPS * size
    if not np.isfinite(eta):
        return float("inf")
    g, t = float(abs(B[0, 0] - B[1, 1])), float(abs(B[0, 1]))
    return eta + float(np.sqrt(eta**2 + eta * (g + t)))


def resolved(split: float, bound: float) -> bool:
    """Two roots ``split`` apart are two (not one double root split by rounding) when each one's bound is
    below a quarter of their distance: a perturbation within the bounds cannot make them meet. A double root
    −ω (critical damping) is defective, its eigenvectors parallel, and its bound is never that small."""
    return 4 * bound < split


def circulatory_bounds(M, B, lam, vectors):
    """Bounds on |λ − the exact λ| of the eigenvalues ``lam`` of B = M⁻¹K (K ≠ Kᵀ): :func:`eigenvalue_bounds`
    with ‖E‖ the roundings of B (LAPACK's backward error, B's entries and M⁻¹'s, as :func:`state_perturbation`);
    for a λ closer to another than four times its bound (two frequencies near the flutter load, where they
    meet), :func:`double_root_bound` of the two plus their split. Non-normal B: κ(λ) can be large."""
    import numpy as np

    condition = float(np.linalg.cond(M))
    size = float(np.linalg.norm(B))
    perturbation = _EPS * size * (2 + M.shape[0] * (condition if np.isfinite(condition) else 1e300))
    bounds = eigenvalue_bounds(B, vectors, perturbation)
    out = bounds.copy()
    for j in range(len(lam)):
        gaps = np.abs(lam - lam[j])
        gaps[j] = np.inf
        k = int(np.argmin(gaps))
        if len(lam) > 1 and not resolved(float(gaps[k]), max(float(bounds[j]), float(bounds[k]))):
            out[j] = double_root_bound(B, lam, (j, k), perturbation) + float(gaps[k])
    return out


def overdamped_zeta_bound(zeta: float, roots: list[float], errors: list[float | None]) -> float | None:
    """A bound on |ζ − the exact ζ| of an overdamped mode from its two real roots sᵢ < 0 and their bounds eᵢ.

    ζ = −(s₁ + s₂)/(2√(s₁s₂)) = cosh(½ ln r), r = s₁/s₂: it grows with |ln r| alone. The exact roots lie in
    [sᵢ − eᵢ, sᵢ + eᵢ], so ln r between ln((|s₁| − e₁)/(|s₂| + e₂)) and ln((|s₁| + e₁)/(|s₂| − e₂)), and the
    exact ζ between cosh of the smaller |½ ln r| over that interval (1 if it holds r = 1) and cosh of the
    larger; the bound is the farther of the two from ``zeta`` (the number printed), with ζ's rounding. None
    where a root's bound is unknown or reaches zero. Near ζ = 1 it is far below the roots' bounds (ζ − 1
    is of second order in ln r).

    >>> f"{overdamped_zeta_bound(1.25, [-5.0, -20.0], [1e-12, 1e-12]):.1e}"  # c = 25, k = 100, m = 1
    '9.5e-14'
    """
    if any(e is None or not math.isfinite(e) for e in errors):
        return None
    (a, b), (ea, eb) = (abs(r) for r in roots), (float(e) for e in errors)  # type: ignore[arg-type]
    if not (ea < a and eb < b):
        return None
    low, high = math.log((a - ea) / (b + eb)) / 2, math.log((a + ea) / (b - eb)) / 2
    near = 0.0 if low <= 0 <= high else min(abs(low), abs(high))
    far = max(abs(low), abs(high))
    return max(abs(math.cosh(near) - zeta), abs(math.cosh(far) - zeta)) + 4 * _EPS * zeta
