"""Finite elements of a uniform member: linear elements for a string, rod or shaft (one displacement a
node), Hermite cubic elements for a beam (deflection and slope a node), with the point masses, discs
(a beam's: a rotary inertia on the slope) and springs it carries at nodes. The matrices are sparse
(scipy.sparse, banded: never a dense n × n); the lowest modes come from shift-invert Lanczos
(scipy.sparse.linalg.eigsh) and their count is proved by Sylvester's law of inertia: the negative
pivots of LDLᵀ = K − σM count the eigenvalues below σ (the Sturm-sequence check), so no mode is skipped.

K is also kept factored, K = Rᵀ diag(d) R, one row of R an element's strain (its element matrix's
eigenvectors without the rigid motions, the slopes in units of h) or a carried spring: each λ is then
refined as the Rayleigh quotient Σ d (Rφ)² / φᵀMφ (:func:`rayleigh`). The shift-invert solve of the
assembled K keeps λ₁ only to about ε·λ_max (at 128 beam elements ω₁ was 7e-10 high and, beside a lumped
spring-mass, 7e-9 low); the quotient, a sum of positive strains, is exact to ε·N² and, for a vector
with error δ, second order in δ, so the meshes converge as h⁴ down to the last digits.

>>> model = assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), 64)
>>> [round(w, 5) for w in lowest(model, 2).omegas]
[3.51602, 22.03449]
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum.exact import WAVE, beam_end, wave_end

# a rigid-body mode's computed λ is round-off: below this fraction of the first flexible mode's λ
RIGID_BELOW = 1e-6


@dataclass(frozen=True)
class Model:
    """The assembled member: K and M (scipy.sparse CSC, the held degrees of freedom removed), the band
    half-width, the number of elements, λ's scale (EI/(ρA L⁴) or c²/L²), the node positions and the
    indices of the degrees of freedom kept (of ``per`` a node: the displacement, and a beam's slope)."""

    stiffness: Any
    mass: Any
    band: int
    elements: int
    scale: float
    nodes: tuple[float, ...] = ()
    free: tuple[int, ...] = ()
    per: int = 1
    strain: Any = None  # R (sparse, a row a strain) with K = Rᵀ diag(weights) R; None: not factored
    weights: Any = None


@dataclass(frozen=True)
class Eigen:
    """The lowest eigenvalues λ = ω² (rigid-body ones set to 0) and the proved count below ``sigma``."""

    eigenvalues: tuple[float, ...]
    rigid: int
    sigma: float
    below: int

    @property
    def omegas(self) -> list[float]:
        """ω = √λ [rad/s]."""
        return [math.sqrt(max(lam, 0.0)) for lam in self.eigenvalues]


def _nodes(length: float, breaks: list[float], elements: int) -> list[float]:
    """Node positions: ``elements`` in all, spread over the spans between the attachments' positions."""
    cuts = sorted({0.0, length, *(b for b in breaks if 0 < b < length)})
    out = [0.0]
    for a, b in zip(cuts, cuts[1:], strict=False):
        n = max(1, round(elements * (b - a) / length))
        out += [a + (b - a) * (i + 1) / n for i in range(n)]
    return out


GAUSS_POINTS = 6  # Gauss–Legendre points an element for a tapered member: exact for a cubic's products
# with a property of degree 5 (stiffness) and 5 (mass: N Nᵀ is degree 6)


def assemble(
    kind: str,
    length: float,
    stiffness: float | Callable,
    mass: float | Callable,
    ends: tuple[str, str],
    attachments: tuple[tuple[str, float, float], ...],
    elements: int,
    shear: tuple[float | Callable, float | Callable] | None = None,
) -> Model:
    """K and M of ``elements`` elements (more where attachments' positions split the span).

    ``attachments``: (kind, value, position) — a mass or disc adds to M, a spring to K, at the node there
    (a beam's disc on the slope degree of freedom, a Timoshenko beam's on the rotation ψ).
    ``stiffness`` and ``mass`` are numbers (a uniform member) or vectorised functions of x (a tapered
    one: each element's matrices by :data:`GAUSS_POINTS`-point Gauss–Legendre quadrature). ``shear``
    (κGA, ρI) makes a beam's elements Timoshenko's (:func:`~vibcalc.analysis.continuum.timoshenko.elements`:
    the slope degree of freedom is then the rotation ψ of the section)."""
    import numpy as np
    from scipy import sparse

    x = np.array(_nodes(length, [p for _, _, p in attachments], elements))
    h = np.diff(x)
    ne = len(h)
    per = 1 if kind in WAVE else 2
    size = per * (ne + 1)
    rows, cols, kv, mv = [], [], [], []
    H = h[:, None, None]  # every element's matrices at once: (elements, 2·per, 2·per)
    if shear is not None:
        from vibcalc.analysis.continuum.timoshenko import elements as timoshenko_elements

        tapered = any(callable(v) for v in (stiffness, mass, *shear))
        ei, rhoa, kga, rhoi = _all_callable(tapered, stiffness, mass, *shear)
        ke, me = timoshenko_elements(h, ei, rhoa, kga, rhoi, x[:-1] if tapered else None)
    elif callable(stiffness) or callable(mass):
        ke, me = _tapered(per, x, h, stiffness, mass)
    elif per == 1:
        ke = stiffness / H * np.array([[1.0, -1.0], [-1.0, 1.0]])
        me = mass * H / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
    else:
        # Hermite cubics: the entries are c·h^p, with the powers p of h in the matrix below
        powers = np.array([[0, 1, 0, 1], [1, 2, 1, 2], [0, 1, 0, 1], [1, 2, 1, 2]])
        k0 = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], dtype=float)
        m0 = np.array([[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], dtype=float)
        ke = stiffness * k0 * H ** (powers - 3)
        me = mass / 420 * m0 * H ** (powers + 1)
    width = 2 * per
    dofs = per * np.arange(ne)[:, None] + np.arange(width)[None, :]  # (elements, width)
    rows.append(np.repeat(dofs, width, axis=1).ravel())
    cols.append(np.tile(dofs, (1, width)).ravel())
    kv.append(ke.reshape(ne, -1).ravel())
    mv.append(me.reshape(ne, -1).ravel())
    for what, value, position in attachments:
        node = int(np.argmin(np.abs(x - position)))
        dof = per * node + (1 if what == "disc" and per == 2 else 0)  # a beam's disc: J on the slope (ψ)
        rows.append(np.array([dof]))
        cols.append(np.array([dof]))
        kv.append(np.array([value if what == "spring" else 0.0]))
        mv.append(np.array([0.0 if what == "spring" else value]))
    r, c = np.concatenate(rows), np.concatenate(cols)
    R, d = _strains(ke, dofs, h, per, attachments, x, size)
    K = sparse.coo_matrix((np.concatenate(kv), (r, c)), shape=(size, size)).tocsc()
    M = sparse.coo_matrix((np.concatenate(mv), (r, c)), shape=(size, size)).tocsc()
    held = _held(kind, ends, per, ne)
    keep = np.setdiff1d(np.arange(size), np.array(sorted(held), dtype=int))
    K, M, R = K[keep][:, keep], M[keep][:, keep], R[:, keep]
    k_mean, m_mean = (_mean(p, length) for p in (stiffness, mass))
    scale = k_mean / (m_mean * length**2) if per == 1 else k_mean / (m_mean * length**4)
    nodes, free = tuple(float(v) for v in x), tuple(int(i) for i in keep)
    return Model(K.tocsc(), M.tocsc(), 2 * per - 1, ne, scale, nodes, free, per, R.tocsr(), d)


def _strains(ke, dofs, h, per: int, attachments, x, size: int):
    """K factored as Rᵀ diag(d) R: each element's matrix (slopes scaled by h, so its entries are of one
    size) by its eigenvectors, the ``per`` rigid motions (eigenvalues of round-off size) dropped; a
    carried spring's row the displacement at its node."""
    import numpy as np
    from scipy import sparse

    ne, width = dofs.shape
    t = np.ones((ne, width)) if per == 1 else np.stack([np.ones(ne), h, np.ones(ne), h], axis=1)
    mu, vecs = np.linalg.eigh(ke / (t[:, :, None] * t[:, None, :]))  # ascending: the rigid motions first
    mu, vecs = mu[:, per:], vecs[:, :, per:]  # (elements, strains), (elements, width, strains)
    strains = width - per
    entries = vecs * t[:, :, None]  # a row applied to the unscaled degrees of freedom
    rows = np.repeat(np.arange(ne * strains).reshape(ne, strains)[:, None, :], width, axis=1)
    cols = np.repeat(dofs[:, :, None], strains, axis=2)
    r, c, v, d = [rows.ravel()], [cols.ravel()], [entries.ravel()], [mu.ravel()]
    count = ne * strains
    for what, value, position in attachments:
        if what == "spring" and value:
            r.append(np.array([count]))
            c.append(np.array([per * int(np.argmin(np.abs(x - position)))]))
            v.append(np.array([1.0]))
            d.append(np.array([value]))
            count += 1
    R = sparse.coo_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(count, size))
    return R.tocsc(), np.concatenate(d)


def rayleigh(strain, weights, mass, vectors):
    """Each column φ's Rayleigh quotient Σ d (Rφ)² / φᵀMφ, K = Rᵀ diag(d) R (``strain`` R, ``weights`` d).

    >>> import numpy as np; from scipy import sparse
    >>> float(rayleigh(sparse.csr_matrix([[1.0, -1.0]]), np.array([2.0]), sparse.eye(2), np.array([[1.0], [-1.0]]))[0])
    4.0
    """
    import numpy as np

    stretches = strain @ vectors
    energy = np.einsum("ij,ij->j", stretches, weights[:, None] * stretches)
    return energy / np.einsum("ij,ij->j", vectors, mass @ vectors)


def _mean(value: float | Callable, length: float) -> float:
    """A property's mean over the span (a number for a uniform one): λ's scale."""
    import numpy as np

    if not callable(value):
        return value
    x = np.linspace(0.0, length, 201)
    return float(np.mean(np.broadcast_to(value(x), x.shape)))


def _all_callable(tapered: bool, *properties) -> tuple:
    """The properties as they are (a uniform member's numbers), or each a vectorised function of x when any
    one varies (a constant as one that returns it everywhere)."""
    import numpy as np

    if not tapered:
        return tuple(float(p) for p in properties)
    return tuple(p if callable(p) else (lambda s, v=float(p): np.full(np.shape(s), v)) for p in properties)


def _tapered(per: int, x, h, stiffness, mass):
    """Every element's K and M by Gauss–Legendre quadrature of the properties along it."""
    import numpy as np

    t, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    s = (t + 1) / 2  # on [0, 1]
    points = x[:-1, None] + h[:, None] * s[None, :]  # (elements, points)

    def along(value):
        return np.broadcast_to(value(points) if callable(value) else value, points.shape).astype(float)

    k, m = along(stiffness), along(mass)
    H = h[:, None]
    if per == 1:
        N = np.stack([1 - s, s])  # (2, points)
        dN = np.array([[-1.0], [1.0]]) * np.ones_like(s)  # times 1/h
        ke = np.einsum("ep,ip,jp,p->eij", k / H, dN, dN, w / 2)
        me = np.einsum("ep,ip,jp,p->eij", m * H, N, N, w / 2)
        return ke, me
    # Hermite cubics in ξ = s: the deflection functions and their second ξ-derivatives, slopes times h
    N = np.stack([1 - 3 * s**2 + 2 * s**3, s - 2 * s**2 + s**3, 3 * s**2 - 2 * s**3, s**3 - s**2])
    B = np.stack([-6 + 12 * s, -4 + 6 * s, 6 - 12 * s, 6 * s - 2])
    scale_n = np.stack([np.ones_like(H), H, np.ones_like(H), H], axis=1)  # (elements, 4, 1)
    Ne = N[None, :, :] * scale_n  # (elements, 4, points)
    Be = B[None, :, :] * scale_n / H[:, :, None] ** 2
    ke = np.einsum("ep,eip,ejp,p->eij", k * H, Be, Be, w / 2)
    me = np.einsum("ep,eip,ejp,p->eij", m * H, Ne, Ne, w / 2)
    return ke, me


def _held(kind: str, ends: tuple[str, str], per: int, ne: int) -> set[int]:
    """The degrees of freedom the ends hold (removed)."""
    held: set[int] = set()
    for end, node in zip(ends, (0, ne), strict=True):
        if per == 1:
            if wave_end(end) == "held":
                held.add(node)
            continue
        condition = beam_end(end)
        if condition in ("clamped", "pinned"):
            held.add(2 * node)
        if condition in ("clamped", "sliding"):
            held.add(2 * node + 1)
    return held


def negative_pivots(model: Model, sigma: float) -> int:
    """How many eigenvalues of K φ = λ M φ lie below σ: the negative pivots of the banded LDLᵀ of
    K − σM (Sylvester's law of inertia; σ is moved off an eigenvalue by the caller)."""
    A = (model.stiffness - sigma * model.mass).tocoo()
    n, p = A.shape[0], model.band
    # the lower band of A, row by row: band[j][i] = A[j + i, j] (plain floats: the loop is O(n·p²) scalar work)
    band = [[0.0] * (p + 1) for _ in range(n)]
    for r, c, v in zip(A.row.tolist(), A.col.tolist(), A.data.tolist(), strict=True):
        if r >= c:
            band[c][r - c] += v
    d = [0.0] * n
    L = [[0.0] * (p + 1) for _ in range(n)]  # L[j][i] = l_{j+i, j}
    negative = 0
    for j in range(n):
        ks = range(max(0, j - p), j)
        dj = band[j][0] - sum(L[k][j - k] ** 2 * d[k] for k in ks)
        d[j] = dj
        negative += dj < 0
        for i in range(1, min(p, n - 1 - j) + 1):
            r = j + i
            s = sum(L[k][r - k] * L[k][j - k] * d[k] for k in ks if r - k <= p)
            L[j][i] = (band[j][i] - s) / dj
    return negative


def rigid_modes(kind: str, ends: tuple[str, str], length: float, springs: tuple[float, ...]) -> int:
    """How many rigid-body modes the member has: the motions without strain (u = c for a string, rod or
    shaft; w = c₀ + c₁x for a beam) that the ends and the springs (at ``springs``) leave free.

    >>> rigid_modes("beam", ("free", "free"), 1.0, ())
    2
    """
    import numpy as np

    if kind in WAVE:
        held = any(wave_end(e) == "held" for e in ends) or bool(springs)
        return 0 if held else 1
    rows = []
    for end, at in zip(ends, (0.0, length), strict=True):
        condition = beam_end(end)
        if condition in ("clamped", "pinned"):
            rows.append([1.0, at])
        if condition in ("clamped", "sliding"):
            rows.append([0.0, 1.0])
    rows += [[1.0, p] for p in springs]
    return 2 - (int(np.linalg.matrix_rank(np.array(rows))) if rows else 0)


def lowest(model: Model, count: int, rigid: int = 0, prove: bool = True) -> Eigen:
    """The ``count`` lowest modes, proved to be the lowest by the count of eigenvalues below a shift
    midway to the next one (an ArithmeticError, never a skipped mode, when the counts disagree).
    The first ``rigid`` (:func:`rigid_modes`) are the rigid-body ones: λ = 0, checked to be round-off.
    ``prove=False`` skips the count (a coarse mesh of a convergence table: ``below`` is then -1)."""
    import numpy as np
    from scipy.sparse.linalg import eigsh

    n = model.stiffness.shape[0]
    want = min(count + 1, n - 1)
    # shift-invert about a negative σ: K − σM is positive definite even with rigid-body modes
    # ARPACK's own start vector is random, new on every call: the last digits would change from run to
    # run. A fixed generic one (seeded, never ones: that is orthogonal to every antisymmetric mode)
    start = np.random.default_rng(20261223).standard_normal(n)
    values, vecs = eigsh(model.stiffness, k=want, M=model.mass, sigma=-model.scale, which="LM", v0=start)
    values = refined(values, vecs, model.strain, model.weights, model.mass, RIGID_BELOW * model.scale)
    got = values[: min(count, len(values))]
    upper = values[len(got)] if len(values) > len(got) else got[-1] * 2 + model.scale
    sigma = 0.5 * (got[-1] + upper)
    below = negative_pivots(model, sigma) if prove else -1
    if prove and below != len(got):
        raise ArithmeticError(f"the Sturm count below {sigma:g} is {below}, not {len(got)}: a mode was missed")
    if rigid and len(values) > rigid and not all(abs(v) < RIGID_BELOW * values[rigid] for v in values[:rigid]):
        raise ArithmeticError(f"the {rigid} rigid-body modes are not at ω = 0: {values[:rigid]}")
    cleaned = tuple(0.0 if i < rigid else float(v) for i, v in enumerate(got))
    return Eigen(cleaned, rigid, float(sigma), below)


def refined(values, vecs, strain, weights, mass, floor: float):
    """The eigenvalues from the solve, sorted, each above ``floor`` (not a rigid-body one) replaced by its
    vector's :func:`rayleigh` quotient when K is factored (``strain`` not None)."""
    import numpy as np

    if strain is not None:
        quotient = rayleigh(strain, weights, mass, vecs)
        values = np.where(values > floor, quotient, values)
    return np.sort(values)


def vectors(model: Model, count: int) -> tuple[Any, Any]:
    """The ``count`` lowest eigenvalues λ and their eigenvectors (columns, one a mode, every degree of
    freedom of the nodes: the held ones 0), by the same shift-invert Lanczos as :func:`lowest`."""
    import numpy as np
    from scipy.sparse.linalg import eigsh

    n = model.stiffness.shape[0]
    want = min(count + 1, n - 1)
    start = np.random.default_rng(20261223).standard_normal(n)
    values, vecs = eigsh(model.stiffness, k=want, M=model.mass, sigma=-model.scale, which="LM", v0=start)
    order = np.argsort(values)[:count]
    values, vecs = values[order], vecs[:, order]
    from scipy.sparse.linalg import splu

    for j, lam in enumerate(values):  # one step of inverse iteration just below λ: the vector to round-off
        if lam > RIGID_BELOW * model.scale:
            shifted = splu((model.stiffness - lam * (1 - 1e-7) * model.mass).tocsc())
            v = shifted.solve(model.mass @ vecs[:, j])
            vecs[:, j] = v / math.sqrt(float(v @ (model.mass @ v)))
    full = np.zeros((model.per * len(model.nodes), len(values)))
    full[np.array(model.free, dtype=int), :] = vecs
    return values, full


def element_order(kind: str, shear: bool) -> int:
    """p of the element's error, falling as hᵖ: 4 for Hermite cubics, 2 for linear and Timoshenko elements."""
    return 2 if kind in WAVE or shear else 4


def element_name(kind: str, shear: bool) -> str:
    """The finite element of a member of this kind: linear, Hermite cubic, or Timoshenko's."""
    return "linear" if kind in WAVE else "Timoshenko (interdependent)" if shear else "Hermite cubic"


def refined_vectors(stiffness, mass, strain, weights, vectors) -> Any:
    """Mode vectors (columns) refined by Newton's step on (K − λM)φ = 0, φᵀMφ = 1 with the residual from K
    factored as strains (K = Rᵀ diag(d) R: Rφ loses ε·N² where Kφ assembled loses ε·λ_max/λₙ), twice."""
    import numpy as np
    from scipy import sparse
    from scipy.sparse.linalg import splu

    K, M = stiffness.tocsc(), mass.tocsc()
    out = np.array(vectors, dtype=float)
    for j in range(out.shape[1]):
        v = out[:, j]
        for _ in range(2):
            lam = float(rayleigh(strain, weights, M, v[:, None])[0])
            residual = strain.T @ (weights * (strain @ v)) - lam * (M @ v)
            Mv = (M @ v)[:, None]
            bordered = sparse.bmat([[K - lam * M, Mv], [Mv.T, None]], format="csc")
            step = splu(bordered).solve(np.append(-residual, 0.0))[:-1]
            v = v + step
            v = v / np.sqrt(float(v @ (M @ v)))
        out[:, j] = v
    return out
