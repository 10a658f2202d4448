"""The stacked evaluation of a sweep: ω, ζ and the growth rate of every mode at many grid points at once.

A chunk of the grid is evaluated as stacked numpy arrays ((points, n, n) matrices, one ``eigh``/``eig``
call per chunk). :func:`evaluate_chunk` is a pure function of (:class:`SweepSystem`, chunk of the grid),
so a caller may map it over processes or a cluster (:func:`evaluate_grid`); the results are the same
numbers. When the equilibrium the analysis chose at the first grid point satisfies the static equations
at every grid point it is kept; otherwise :func:`equilibria` follows it point by point by Newton's
method, each point starting from the one before.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc.analysis.sweep.build import Lambdified, SweepSystem, numeric
from vibcalc.errors import PhysicsError

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np


#: Points per chunk of the vectorized evaluation (and per task with --jobs/--dask).
CHUNK = 20_000


#: Relative size below which an eigenvalue's real part (or ω²) is zero.
ZERO = 1e-9


@dataclass(frozen=True)
class Chunk:
    """The numbers of a chunk of grid points (rows) for each mode (columns)."""

    omega: np.ndarray  # ω [rad/s]: √λ undamped, |s| damped; NaN where no pair oscillates (real roots)
    zeta: np.ndarray  # ζ = −Re s/|s|
    growth: np.ndarray  # the largest real part of the mode's eigenvalues [1/s] (> 0: unstable)
    omega_squared: np.ndarray  # λ of K φ = λ M φ (undamped systems; NaN otherwise)
    roots: np.ndarray  # (points, modes, 2): a column's two real eigenvalues s, the larger first; NaN for a pair
    error: np.ndarray  # (points, modes): a bound on |s − the exact s| of the column's eigenvalues (freq's), inf unknown


def _eigen(system: SweepSystem, M: np.ndarray, D: np.ndarray, K: np.ndarray, raw: bool = False) -> Chunk:
    """The modes from stacked matrices; ``raw``: without rounding tiny real parts to zero (for root finding)."""
    import numpy as np

    count, n = M.shape[0], M.shape[1]
    if n == 0:
        empty = np.zeros((count, 0))
        return Chunk(empty, empty, empty, empty, np.zeros((count, 0, 2)), empty)
    try:
        L = np.linalg.cholesky((M + np.swapaxes(M, 1, 2)) / 2)
    except np.linalg.LinAlgError:
        raise PhysicsError(
            "the mass matrix is not positive definite at some grid point: some coordinate has no inertia there"
        ) from None
    if system.undamped:
        Linv = np.linalg.inv(L)
        A = Linv @ K @ np.swapaxes(Linv, 1, 2)
        lam = np.linalg.eigvalsh((A + np.swapaxes(A, 1, 2)) / 2)
        scale = np.maximum(np.max(np.abs(lam), axis=1, keepdims=True), 1e-300)
        lam = np.where(np.abs(lam) <= ZERO * 1e-2 * scale, 0.0, lam)
        with np.errstate(invalid="ignore"):
            omega = np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)
        growth = np.where(lam < 0, np.sqrt(np.abs(lam)), 0.0)
        roots = np.where((lam < 0)[..., None], np.stack([growth, -growth], axis=-1), np.nan)  # s = ±σ
        error = _symmetric_bounds(L, Linv, A, lam)
        return Chunk(omega, np.where(np.isnan(omega), np.nan, 0.0), growth, lam, roots, error)
    from vibcalc.analysis.modal.state_space import nothing_dissipates

    Minv = np.linalg.inv(M)
    A = np.zeros((count, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -Minv @ K
    A[:, n:, n:] = -Minv @ D
    if raw:  # root finding asks for the numbers alone
        s = np.linalg.eigvals(A).astype(complex)
        bounds = np.full(s.shape, np.inf)
    else:
        s, bounds = _state_bounds(M, Minv, A)
    scale = np.maximum(np.max(np.abs(s), axis=1, keepdims=True), 1e-300)
    is_complex = np.abs(s.imag) > ZERO * scale
    order = np.lexsort((s.real, np.abs(s.imag), np.abs(s), is_complex), axis=-1)
    s = np.take_along_axis(s, order, axis=1)
    bounds = np.take_along_axis(bounds, order, axis=1)
    error = np.maximum(bounds[:, 0::2], bounds[:, 1::2])  # a column's two eigenvalues: the larger bound
    a, b = s[:, 0::2], s[:, 1::2]
    with np.errstate(invalid="ignore", divide="ignore"):
        omega = np.sqrt(np.abs(a) * np.abs(b))
        zeta = np.where(omega > 0, -(a.real + b.real) / (2 * np.where(omega > 0, omega, 1.0)), 0.0)
    growth = np.maximum(a.real, b.real)
    if not raw:
        growth = np.where(np.abs(growth) <= ZERO * scale, 0.0, growth)
    zeta = np.where(np.abs(zeta) <= ZERO, 0.0, zeta)
    # where nothing dissipates (freq's rule) a pair off the axis is a flutter pair: its ζ would read as damping
    quiet = nothing_dissipates(D)[:, None]  # C skew: the roots are mirrored, s beside −s̄
    if system.lossless:  # rolling constraints promise no mirror: a pair is a flutter pair where −s̄ is a root
        reach = 2 * np.maximum(error, 1e-9 * np.abs(a))
        quiet = quiet | (np.min(np.abs(s[:, None, :] + np.conj(a)[:, :, None]), axis=2) <= reach)
    zeta = np.where(quiet & (zeta != 0), np.nan, zeta)
    real_pair = ~np.take_along_axis(is_complex, order, axis=1)[:, 0::2]
    # a column of two real roots does not oscillate: √(s₁s₂) and −(s₁+s₂)/(2√(s₁s₂)) are no frequency and no
    # damping ratio of a motion (overdamped, ζ > 1, or a divergence; with several degrees of freedom the roots
    # need not even be one mode's). It has the two roots instead, as freq lists them; its growth is the larger
    # root (the stability is decided by it). A double root s = −ω (critical damping) is a real pair too
    omega = np.where(real_pair, np.nan, omega)
    zeta = np.where(real_pair, np.nan, zeta)
    both = np.stack([np.maximum(a.real, b.real), np.minimum(a.real, b.real)], axis=-1)
    if not raw:  # a free direction's roots are 0, by freq's rule: never round-off printed as a rate
        both = _zeroed(A, both, real_pair, scale)
        growth = np.where(real_pair, both[..., 0], growth)
    roots = np.where(real_pair[..., None], both, np.nan)
    rank = np.argsort(np.where(np.isnan(omega), -1.0, omega), axis=1, kind="stable")
    pick = lambda x: np.take_along_axis(x, rank, axis=1)  # noqa: E731
    roots = np.take_along_axis(roots, rank[..., None], axis=1)
    return Chunk(pick(omega), pick(zeta), pick(growth), np.full((count, n), np.nan), roots, pick(error))


def _symmetric_bounds(L: np.ndarray, Linv: np.ndarray, A: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Bounds on |s − the exact s| (s = ±i√λ, or ±√−λ) of the eigenvalues λ of A = L⁻¹KL⁻ᵀ (M = LLᵀ) at every
    point: :func:`~vibcalc.analysis.modal.root_bounds.eigenvalue_bounds`'s 2κ‖E‖ with κ = 1 (A symmetric) and
    ‖E‖ :func:`~vibcalc.analysis.modal.root_bounds.state_perturbation`'s ε(2‖A‖ + n·κ(M)‖A‖), κ(M) ≤
    ‖L‖²‖L⁻¹‖² (Frobenius: from what is at hand, never below κ₂); then to s as freq's ``omega_bound``, with
    the square root's rounding; inf where λ is within its bound of 0."""
    import numpy as np

    n = A.shape[1]
    eps = float(np.finfo(float).eps)
    size = np.linalg.norm(A, axis=(1, 2))
    condition = (np.linalg.norm(L, axis=(1, 2)) * np.linalg.norm(Linv, axis=(1, 2))) ** 2
    e = (2 * eps * size * (2 + n * condition))[:, None]
    a = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = e / (np.sqrt(a) + np.sqrt(np.maximum(a - e, 0.0))) + 2 * eps * np.sqrt(a)
    return np.where(a - e > 0, out, np.inf)


def _state_bounds(M: np.ndarray, Minv: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The eigenvalues of the state matrices A at every point and freq's bounds on them
    (:func:`~vibcalc.analysis.modal.root_bounds.eigenvalue_bounds` with
    :func:`~vibcalc.analysis.modal.root_bounds.state_perturbation`'s ‖E‖, κ₂(M) as there); a root
    closer to another (not a zero) than four times its bound (a double root split by rounding) gets freq's
    :func:`~vibcalc.analysis.modal.root_bounds.double_root_bound` plus the split, unless it is within
    1e-7 of the fastest rate of 0 (a free direction's zero, which freq's rule makes exactly 0)."""
    import numpy as np

    from vibcalc.analysis.modal.root_bounds import double_root_bound, eigenvalue_bounds

    n = M.shape[1]
    eps = float(np.finfo(float).eps)
    s, V = np.linalg.eig(A)
    s = s.astype(complex)
    mu = np.linalg.eigvalsh((M + np.swapaxes(M, 1, 2)) / 2)  # κ₂(M) = μ_max/μ_min, M positive definite
    with np.errstate(all="ignore"):
        condition = np.where(mu[:, 0] > 0, mu[:, -1] / mu[:, 0], 1e300)
    condition = np.where(np.isfinite(condition), condition, 1e300)
    perturbation = eps * (2 * np.linalg.norm(A, axis=(1, 2)) + n * condition * np.linalg.norm(A[:, n:], axis=(1, 2)))
    try:
        left = np.linalg.inv(V)
        with np.errstate(over="ignore", invalid="ignore"):
            bounds = 2 * np.linalg.norm(left, axis=2) * np.linalg.norm(V, axis=1) * perturbation[:, None]
    except np.linalg.LinAlgError:  # some point's V is singular: point by point, as freq
        bounds = np.stack([eigenvalue_bounds(A[k], V[k], float(perturbation[k])) for k in range(len(s))])
    bounds = np.where(np.isfinite(bounds), bounds, np.inf)
    scale = np.max(np.abs(s), axis=1, keepdims=True)
    zero = np.abs(s) <= 1e-7 * scale  # a free direction's zero, maybe: no partner of a double root
    gaps = np.abs(s[:, :, None] - s[:, None, :])
    gaps[:, np.arange(2 * n), np.arange(2 * n)] = np.inf
    gaps = np.where(zero[:, None, :], np.inf, gaps)
    nearest = np.argmin(gaps, axis=2)
    split = np.take_along_axis(gaps, nearest[..., None], axis=2)[..., 0]
    reach = np.maximum(bounds, np.take_along_axis(bounds, nearest, axis=1))
    unsure = ~(4 * reach < split) & ~zero & np.isfinite(split)
    for k, j in zip(*np.nonzero(unsure)):
        pair = (int(j), int(nearest[k, j]))
        bounds[k, j] = double_root_bound(A[k], s[k], pair, float(perturbation[k])) + float(split[k, j])
    return s, bounds


def _zeroed(A: np.ndarray, both: np.ndarray, real_pair: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """The real roots ``both`` (points, modes, 2) with those ``freq`` calls s = 0 set to 0
    (:func:`~vibcalc.analysis.modal.state_space.zero_roots`: within ZERO_TOLERANCE of the fastest rate, or a
    free direction's split by rounding); A's null space is asked only where a root is between the two."""
    import numpy as np

    from vibcalc.analysis.modal.state_space import zero_roots
    from vibcalc.numeric.mode_numbers import ZERO_TOLERANCE

    tol = ZERO_TOLERANCE * scale[..., None]  # (points, 1, 1)
    size = np.where(real_pair[..., None], np.abs(both), np.inf)
    both = np.where(size <= tol, 0.0, both)
    unsure = np.any((size > tol) & (size <= 1e-7 * scale[..., None]), axis=(1, 2))
    for k in np.flatnonzero(unsure):
        pairs = both[k][real_pair[k]]  # (pairs, 2)
        roots = [complex(s) for s in pairs.ravel()]
        for i in zero_roots(A[k], roots, float(tol[k, 0, 0]), float(scale[k, 0])):
            pairs.flat[i] = 0.0
        both[k][real_pair[k]] = pairs
    return both


def evaluate_chunk(system: SweepSystem, qs: np.ndarray, ps: np.ndarray, raw: bool = False) -> Chunk:
    """ω, ζ and the growth rate of every mode at the grid points ``ps`` (rows), the equilibrium at ``qs``.

    A pure function of its arguments: the same numbers in any process.
    """
    num = numeric(system)
    M, D, K = num.at(qs, ps)
    return _eigen(system, M, D, K, raw)


def newton_point(num: Lambdified, q0: np.ndarray, p: np.ndarray) -> np.ndarray | None:
    """The equilibrium at the parameters ``p`` by Newton's method from ``q0`` (None if it does not converge)."""
    import numpy as np

    q = q0.astype(float).copy()
    pp = p.reshape(1, -1)
    for _ in range(60):
        qq = q.reshape(1, -1)
        cols = num.columns(qq, pp)
        r = num.stack(num.grad, cols, 1)[0, :, 0]
        H = num.stack(num.hess, cols, 1)[0]
        try:
            dq = np.linalg.solve(H, -r)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(dq)):
            return None
        q += dq
        if np.max(np.abs(dq)) <= 1e-13 * (1 + np.max(np.abs(q))):
            return q
    return q if np.max(np.abs(dq)) <= 1e-9 * (1 + np.max(np.abs(q))) else None


def _residual(num: Lambdified, qs: np.ndarray, ps: np.ndarray) -> tuple[float, float]:
    """max |∇V| at the points, and the size it is compared with (|H| (1 + |q|))."""
    import numpy as np

    cols = num.columns(qs, ps)
    r = num.stack(num.grad, cols, ps.shape[0])
    H = num.stack(num.hess, cols, ps.shape[0])
    size = float(np.nanmax(np.abs(H))) if H.size else 0.0
    return float(np.nanmax(np.abs(r))) if r.size else 0.0, size * (1 + float(np.max(np.abs(qs), initial=0.0)))


def equilibria(system: SweepSystem, ps: np.ndarray, names: tuple[str, ...]) -> tuple[np.ndarray, bool]:
    """The equilibrium at every grid point (rows of ``ps``, in an order where neighbours follow each
    other), and whether it moves with the parameters."""
    import numpy as np

    num = numeric(system)
    q0 = np.array(system.equilibrium, dtype=float)
    qs = np.tile(q0, (ps.shape[0], 1))
    if not system.q:
        return qs, False
    worst, size = _residual(num, qs, ps)
    if worst <= 1e-10 * max(size, 1e-300):
        return qs, False
    q = q0
    for i in range(ps.shape[0]):
        found = newton_point(num, q, ps[i])
        if found is None:
            at = ", ".join(f"{n} = {v:g}" for n, v in zip(names, ps[i]))
            raise PhysicsError(
                f"the equilibrium could not be followed to {at}: it moves with the swept parameters "
                "and Newton's method lost it there",
                hint="sweep a smaller range, or start the range where the equilibrium is known ('about')",
            )
        qs[i] = q = found
    return qs, True


Mapper = Any  # callable(fn, list of (qs, ps)) -> list of Chunk, in order


def _serial(fn: Any, tasks: list) -> list:
    return [fn(*task) for task in tasks]


def evaluate_grid(system: SweepSystem, qs: np.ndarray, ps: np.ndarray, mapper: Mapper | None = None) -> Chunk:
    """Every grid point, chunk by chunk, through ``mapper`` (serial by default)."""
    import numpy as np

    tasks = [(system, qs[i : i + CHUNK], ps[i : i + CHUNK]) for i in range(0, ps.shape[0], CHUNK)]
    chunks = (mapper or _serial)(evaluate_chunk, tasks)
    fields = ("omega", "zeta", "growth", "omega_squared", "roots", "error")
    return Chunk(*(np.concatenate([getattr(c, f) for c in chunks]) for f in fields))


def stable_points(chunk: Chunk) -> np.ndarray:
    """Whether each grid point is stable: no mode grows."""
    import numpy as np

    if chunk.growth.shape[1] == 0:
        return np.ones(chunk.growth.shape[0], dtype=bool)
    return ~np.any(chunk.growth > 0, axis=1)
