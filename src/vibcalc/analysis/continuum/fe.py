"""Finite elements of a uniform member: linear elements for a string, rod or shaft (one displacement a
node), Hermite cubic elements for a beam (deflection and slope a node), with the point masses, discs
and springs it carries at nodes. The matrices are sparse (scipy.sparse, banded: never a dense n × n);
the lowest modes come from shift-invert Lanczos (scipy.sparse.linalg.eigsh) and their count is proved
by Sylvester's law of inertia: the negative pivots of LDLᵀ = K − σM count the eigenvalues below σ
(the Sturm-sequence check), so no mode is skipped.

>>> model = assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), 64)
>>> [round(w, 5) for w in lowest(model, 2).omegas]
[3.51602, 22.03449]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum.exact import WAVE, beam_end, wave_end

# a rigid-body mode's computed λ is round-off: below this fraction of the first flexible mode's λ
RIGID_BELOW = 1e-6


@dataclass(frozen=True)
class Model:
    """The assembled member: K and M (scipy.sparse CSC, the held degrees of freedom removed), the band
    half-width, the number of elements and λ's scale (EI/(ρA L⁴) or c²/L²)."""

    stiffness: Any
    mass: Any
    band: int
    elements: int
    scale: float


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


def assemble(
    kind: str,
    length: float,
    stiffness: float,
    mass: float,
    ends: tuple[str, str],
    attachments: tuple[tuple[str, float, float], ...],
    elements: int,
) -> Model:
    """K and M of ``elements`` elements (more where attachments' positions split the span).

    ``attachments``: (kind, value, position) — a mass or disc adds to M, a spring to K, at the node there."""
    import numpy as np
    from scipy import sparse

    x = np.array(_nodes(length, [p for _, _, p in attachments], elements))
    h = np.diff(x)
    ne = len(h)
    per = 1 if kind in WAVE else 2
    size = per * (ne + 1)
    rows, cols, kv, mv = [], [], [], []
    for e, he in enumerate(h):
        if per == 1:
            ke = stiffness / he * np.array([[1.0, -1.0], [-1.0, 1.0]])
            me = mass * he / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
        else:
            ke = (
                stiffness
                / he**3
                * np.array(
                    [
                        [12, 6 * he, -12, 6 * he],
                        [6 * he, 4 * he**2, -6 * he, 2 * he**2],
                        [-12, -6 * he, 12, -6 * he],
                        [6 * he, 2 * he**2, -6 * he, 4 * he**2],
                    ]
                )
            )
            me = (
                mass
                * he
                / 420
                * np.array(
                    [
                        [156, 22 * he, 54, -13 * he],
                        [22 * he, 4 * he**2, 13 * he, -3 * he**2],
                        [54, 13 * he, 156, -22 * he],
                        [-13 * he, -3 * he**2, -22 * he, 4 * he**2],
                    ]
                )
            )
        dofs = np.arange(per * e, per * e + 2 * per)
        rows.append(np.repeat(dofs, 2 * per))
        cols.append(np.tile(dofs, 2 * per))
        kv.append(ke.ravel())
        mv.append(me.ravel())
    for what, value, position in attachments:
        node = int(np.argmin(np.abs(x - position)))
        rows.append(np.array([per * node]))
        cols.append(np.array([per * node]))
        kv.append(np.array([value if what == "spring" else 0.0]))
        mv.append(np.array([0.0 if what == "spring" else value]))
    r, c = np.concatenate(rows), np.concatenate(cols)
    K = sparse.coo_matrix((np.concatenate(kv), (r, c)), shape=(size, size)).tocsc()
    M = sparse.coo_matrix((np.concatenate(mv), (r, c)), shape=(size, size)).tocsc()
    held = _held(kind, ends, per, ne)
    keep = np.array([i for i in range(size) if i not in held])
    K, M = K[keep][:, keep], M[keep][:, keep]
    scale = stiffness / (mass * length**2) if per == 1 else stiffness / (mass * length**4)
    return Model(K.tocsc(), M.tocsc(), 2 * per - 1, ne, scale)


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
    import numpy as np

    A = (model.stiffness - sigma * model.mass).tocsr()
    n, p = A.shape[0], model.band
    # lower band of A: band[i, j] = A[j + i, j]
    band = np.zeros((p + 1, n))
    coo = A.tocoo()
    low = coo.row >= coo.col
    band[coo.row[low] - coo.col[low], coo.col[low]] = coo.data[low]
    d = np.zeros(n)
    L = np.zeros((p + 1, n))  # L[i, j] = l_{j+i, j}
    negative = 0
    for j in range(n):
        k0 = max(0, j - p)
        ks = np.arange(k0, j)
        dj = band[0, j] - np.sum(L[j - ks, ks] ** 2 * d[ks])
        d[j] = dj
        if dj < 0:
            negative += 1
        for i in range(1, min(p, n - 1 - j) + 1):
            r = j + i
            kk = ks[ks >= r - p]
            s = np.sum(L[r - kk, kk] * L[j - kk, kk] * d[kk])
            L[i, j] = (band[i, j] - s) / dj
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


def lowest(model: Model, count: int, rigid: int = 0) -> Eigen:
    """The ``count`` lowest modes, proved to be the lowest by the count of eigenvalues below a shift
    midway to the next one (an ArithmeticError, never a skipped mode, when the counts disagree).
    The first ``rigid`` (:func:`rigid_modes`) are the rigid-body ones: λ = 0, checked to be round-off."""
    import numpy as np
    from scipy.sparse.linalg import eigsh

    n = model.stiffness.shape[0]
    want = min(count + 1, n - 1)
    # shift-invert about a negative σ: K − σM is positive definite even with rigid-body modes
    values = eigsh(model.stiffness, k=want, M=model.mass, sigma=-model.scale, which="LM", return_eigenvectors=False)
    values = np.sort(values)
    got = values[: min(count, len(values))]
    upper = values[len(got)] if len(values) > len(got) else got[-1] * 2 + model.scale
    sigma = 0.5 * (got[-1] + upper)
    below = negative_pivots(model, sigma)
    if below != len(got):
        raise ArithmeticError(f"the Sturm count below {sigma:g} is {below}, not {len(got)}: a mode was missed")
    if rigid and len(values) > rigid and not all(abs(v) < RIGID_BELOW * values[rigid] for v in values[:rigid]):
        raise ArithmeticError(f"the {rigid} rigid-body modes are not at ω = 0: {values[:rigid]}")
    cleaned = tuple(0.0 if i < rigid else float(v) for i, v in enumerate(got))
    return Eigen(cleaned, rigid, float(sigma), below)
