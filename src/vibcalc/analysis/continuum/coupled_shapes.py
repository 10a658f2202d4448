"""The modes of a member coupled to lumped elements as vectors: the finest mesh's eigenvectors of the
coupled K, M (:func:`~vibcalc.analysis.continuum.coupled.system`), split into the member's nodal vector
(interpolated along the span by :mod:`~vibcalc.analysis.continuum.shapes`) and the lumped coordinates'
amplitudes in the same mode. Rigid-body modes are the null space of the coupled stiffness
(:func:`~vibcalc.analysis.continuum.coupled.rigid_motions`), made definite as a lone member's are: a
translation first, then a rotation about the centre of mass (of the whole system), then the lumped
coordinates' own motions, each orthogonal to those before it in the coupled mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum import MemberAnalysis, fe
from vibcalc.analysis.continuum.coupled import rigid_motions, system
from vibcalc.analysis.continuum.exact import WAVE

SAME = 1e-8  # eigenvalues this close (relative) are one repeated eigenvalue: its vectors are not unique


@dataclass(frozen=True)
class CoupledVectors:
    """Each mode of the coupled system (columns): the member's nodal vector on every degree of freedom of
    ``model``'s nodes (the held ones 0), the lumped coordinates' amplitudes, vᵀMv of the whole system
    (``norms``), the member's share of it (``shares``), and a rigid-body mode's words."""

    model: fe.Model
    member: Any  # (per·nodes, modes)
    lumped: Any  # (coordinates, modes)
    norms: tuple[float, ...]
    shares: tuple[float, ...]
    words: tuple[str, ...]


def coupled_vectors(analysis: MemberAnalysis, stiffness: Any, mass: Any) -> CoupledVectors:
    """The vectors of every mode of the coupled ``analysis`` on its convergence table's finest mesh; an
    ArithmeticError where a vector is not one mode's (a repeated frequency) or not the mode listed."""
    import numpy as np
    from scipy.sparse.linalg import eigsh, splu

    member, coupling = analysis.member, analysis.coupling
    assert coupling is not None and analysis.convergence is not None  # a coupled analysis has its table
    length = dict(analysis.values)["L"]
    built = system(
        member.kind, length, stiffness, mass, member.ends, analysis.carried, coupling, analysis.convergence.elements[-1]
    )
    K, M = built.stiffness, built.mass
    n = K.shape[0]
    count = len(analysis.modes)
    start = np.random.default_rng(20261223).standard_normal(n)
    values, vecs = eigsh(K, k=min(count + 1, n - 1), M=M, sigma=-built.scale, which="LM", v0=start)
    order = np.argsort(values)
    values, vecs = values[order], vecs[:, order]
    rigid = analysis.rigid
    pairs = rigid_columns(analysis, built, length)[: min(rigid, count)]
    columns: list[Any] = [c for c, _ in pairs]
    words: list[str] = [w for _, w in pairs]
    for i, md in enumerate(analysis.modes):
        if md.kind == "rigid-body":
            continue
        assert md.omega is not None
        lam = md.omega**2
        if abs(values[i] - lam) > SAME * lam:
            raise ArithmeticError(f"mode {md.index}: the eigenvector's λ {values[i]} is not ω² = {lam}")
        if any(abs(values[j] - lam) < SAME * lam for j in (i - 1, i + 1) if 0 <= j < len(values)):
            raise ArithmeticError(f"mode {md.index}: a repeated frequency, its shape is not unique")
        shifted = splu((K - lam * (1 - 1e-7) * M).tocsc())  # one step of inverse iteration: round-off
        v = shifted.solve(M @ vecs[:, i])
        # then Newton's steps with K as strains: the assembled K alone keeps a vector to ε·λ_max/gap
        # (mode 1's z/b(L) of the spring-mass cantilever 4.5e-9 off k/(k − mω²) at 128 elements)
        v = fe.refined_vectors(K, M, built.strain, built.weights, (v / math.sqrt(float(v @ (M @ v))))[:, None])[:, 0]
        columns.append(v)
        words.append("")
    V = np.array(columns).T.reshape(n, len(columns))
    model = built.model
    ne = built.elements
    full = np.zeros((model.per * len(model.nodes), V.shape[1]))
    full[np.array(model.free, dtype=int), :] = V[:ne]
    norms = [float(V[:, j] @ (M @ V[:, j])) for j in range(V.shape[1])]
    own = M[:ne, :ne]
    shares = [float(V[:ne, j] @ (own @ V[:ne, j])) / norms[j] for j in range(V.shape[1])]
    return CoupledVectors(model, full, V[ne:], tuple(norms), tuple(shares), tuple(words))


def rigid_columns(analysis: MemberAnalysis, built, length: float) -> list[tuple[Any, str]]:
    """The rigid-body modes as vectors of the coupled system, with what each is in words: the null space
    of :func:`~vibcalc.analysis.continuum.coupled.rigid_motions` on the system's dofs, and in it, made
    M-orthogonal in this order: the member's translation, its rotation (a beam; each with the lumped
    coordinates that follow it), the member's other rigid motions, the lumped coordinates' motions alone."""
    import numpy as np

    if not analysis.rigid:
        return []
    member, coupling = analysis.member, analysis.coupling
    motions, null = rigid_motions(member.kind, member.ends, analysis.carried, coupling)
    model = built.model
    nq = len(coupling.coordinates)
    x = np.array(model.nodes)
    keep = np.array(model.free, dtype=int)

    def on_system(c, q):  # a member motion w = c₀ + c₁x/L with the lumped q, on the system's dofs
        if model.per == 1:
            nodal = np.full(len(x), c[0])
        else:
            nodal = np.zeros(2 * len(x))
            nodal[0::2], nodal[1::2] = c[0] + c[1] * x / length, c[1] / length
        return np.concatenate([nodal[keep], q])

    def motion(a):  # the member's (c₀, c₁) and the lumped q of the null-space coordinates a
        both = null @ a
        c = motions @ both[nq:] if motions.shape[1] else np.zeros(motions.shape[0])
        return c, both[:nq]

    Z = np.array([on_system(*motion(a)) for a in np.eye(null.shape[1])]).T  # (dofs, rigid)
    gram = Z.T @ (built.mass @ Z)
    C = np.array([motion(a)[0] for a in np.eye(null.shape[1])]).T  # the member's (c₀, c₁) of each null vector
    trials = []
    for target in np.eye(C.shape[0]):  # the translation, then a beam's rotation, where the system allows them
        a = np.linalg.lstsq(C, target, rcond=None)[0]
        if np.linalg.norm(C @ a - target) < 1e-9:
            trials.append(a)
    vh = np.linalg.svd(C)[2]
    trials += list(vh)  # the member's motions the system allows (first rank rows), then the lumped alone
    basis: list[Any] = []  # null-space coordinates, M-orthogonal
    for a in trials:
        size = math.sqrt(max(float(a @ gram @ a), 0.0))
        for b in basis:
            a = a - float(b @ gram @ a) / float(b @ gram @ b) * b
        if size and math.sqrt(max(float(a @ gram @ a), 0.0)) > 1e-6 * size:
            basis.append(a)
        if len(basis) == analysis.rigid:
            break
    if len(basis) != analysis.rigid:
        raise ArithmeticError(f"{len(basis)} rigid motions, not {analysis.rigid}")
    out = []
    for a in basis:
        c, _ = motion(a)
        out.append((Z @ a, _words(member.kind, c, length)))
    return out


def _words(kind: str, c, length: float) -> str:
    """A rigid-body motion of the member w = c₀ + c₁x/L in words."""
    big = max(abs(float(v)) for v in c) if len(c) else 0.0
    if big == 0.0:
        return "the lumped coordinates alone (the member still)"
    if kind in WAVE:
        return "the member moving as a whole"
    if abs(c[1]) < 1e-12 * big:
        return "translation"
    return f"rotation about x = {-c[0] * length / c[1]:.6g}"
