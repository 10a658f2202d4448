"""The discretised model a member's ``response``, ``simulate`` and ``verify`` share: K and M of its finite
elements with a node at each station (beside lumped elements the coupled model of
:func:`~vibcalc.analysis.continuum.coupled.system`, the member's kept dofs then the lumped coordinates, the
model ``freq`` uses), *all* its modes (λ ascending, Φ mass-normalised: ΦᵀMΦ = I; the low ones from the
flexibility form, refined, the rest dense: :func:`_modes`; the rigid-body ones made definite: a translation,
then a rotation about the centre of mass) and the one read-out of where each station's displacement is.

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.continuum.coupled import analyse_problem
>>> p = load("coordinates: z\\nparameters: m = 1, k = 10\\nbeam b length 1 EI=1 rhoA=1 ends clamped free\\n"
...          "mass m at z\\nspring k stretch z - b(1)")
>>> d = discretised(analyse_problem(p), [0.5, 1.0], 64)
>>> [round(float(w), 4) for w in d.omegas[:2]], d.lumped, d.rows([1.0])[-1] == d.size - 1
([1.4194, 7.447], 1, True)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum import MemberAnalysis, member_model, member_properties


@dataclass(frozen=True)
class Discretised:
    """The model (a :class:`~vibcalc.analysis.continuum.fe.Model` whose K, M are the whole system's: beside
    lumped elements the member's kept dofs, then ``lumped`` coordinates), its modes (ωₙ ascending, Φ
    mass-normalised) and the rigid-body modes' count."""

    model: Any
    omegas: Any
    vectors: Any
    rigid: int
    lumped: int = 0  # the lumped coordinates after the member's dofs
    own: Any = None  # beside lumped elements: the member's own model (its elements' K, M alone)
    dampers: Any = None  # beside lumped elements: the lumped dampers' C on the system's dofs (None: none)

    def damping(self, alpha: float = 0.0, beta: float = 0.0) -> Any:
        """The viscous C (sparse) of Rayleigh's ``alpha``, ``beta`` on the member's own elements (αM + βK of
        its elements alone: the lumped mass and springs are not the member's) plus the lumped dampers'."""
        from scipy import sparse

        own = alpha * self.elements.mass + beta * self.elements.stiffness
        C = sparse.block_diag([own, sparse.csr_matrix((self.lumped, self.lumped))]) if self.lumped else own
        return (C + self.dampers if self.dampers is not None else C).tocsc()

    @property
    def elements(self) -> Any:
        """The member's own finite-element model: its elements' K and M (without the lumped elements')."""
        return self.own if self.own is not None else self.model

    @property
    def size(self) -> int:
        """The system's degrees of freedom."""
        return int(self.model.stiffness.shape[0])

    def dof(self, x: float) -> int:
        """The system's index of the member's displacement at x (-1: held by an end)."""
        import numpy as np

        nodes = np.array(self.model.nodes)
        position = {int(d): i for i, d in enumerate(self.model.free)}
        return position.get(self.model.per * int(np.argmin(np.abs(nodes - x))), -1)

    def rotation(self, x: float) -> int:
        """The system's index of a beam's slope at x (a Timoshenko beam's section rotation ψ; -1: held, or a
        string, rod or shaft)."""
        import numpy as np

        if self.model.per != 2:
            return -1
        nodes = np.array(self.model.nodes)
        position = {int(d): i for i, d in enumerate(self.model.free)}
        return position.get(2 * int(np.argmin(np.abs(nodes - x))) + 1, -1)

    def rows(self, points) -> list[int]:
        """The read-out: the index of each point's displacement, then each lumped coordinate's."""
        return [self.dof(x) for x in points] + list(range(self.size - self.lumped, self.size))

    def displacements(self) -> Any:
        """The indices that are displacements (not a beam's slopes): the member's, then the lumped coordinates."""
        import numpy as np

        own = [i for i, d in enumerate(self.model.free) if d % self.model.per == 0]
        return np.array(own + list(range(self.size - self.lumped, self.size)), dtype=int)


def discretised(result: MemberAnalysis, points, elements: int) -> Discretised:
    """The ``elements``-element model of the analysed member (beside lumped elements: coupled to them), a
    node at each of ``points``, and all its modes."""
    import numpy as np

    lumped, built = 0, None
    if result.coupling is None:
        model = member_model(result, points, elements)  # a Timoshenko beam's own elements, never Hermite's
    else:
        from vibcalc.analysis.continuum.coupled import system

        member = result.member
        length, stiffness, mass = member_properties(result)
        split = tuple(("mass", 0.0, x) for x in sorted(set(points)))  # a node there
        carried = result.carried + split
        built = system(member.kind, length, stiffness, mass, member.ends, carried, result.coupling, elements)
        model = dataclasses.replace(built.model, stiffness=built.stiffness, mass=built.mass)
        lumped = len(result.coupling.coordinates)
    lam, vecs, low = _modes(model.stiffness.toarray(), model.mass.toarray(), result.rigid)
    strain, weights = (built.strain, built.weights) if built is not None else (model.strain, model.weights)
    if strain is not None:  # the low modes' vectors refined with K as strains (5e-9 → 4e-14 of a beam's)
        from vibcalc.analysis.continuum.fe import refined_vectors

        vecs[:, result.rigid : low] = refined_vectors(
            model.stiffness, model.mass, strain, weights, vecs[:, result.rigid : low]
        )
    if strain is not None:  # eigh keeps λ only to about ε·λ_max (ω₁ of 128 beam elements 2e-8 off): the
        # vectors' Rayleigh quotients with K factored as strains, as freq's (fe.rayleigh: exact to ε·N²)
        from vibcalc.analysis.continuum.fe import rayleigh

        lam[result.rigid :] = rayleigh(strain, weights, model.mass, vecs[:, result.rigid :])
    omegas = np.sqrt(np.clip(lam, 0.0, None))
    omegas[: result.rigid] = 0.0  # the rigid-body modes' λ is round-off
    if result.rigid:  # eigh's null vectors are an arbitrary mix: the translation and rotation about the centre
        rigid = _rigid_vectors(result, model, built)
        flexible = vecs[:, result.rigid :]  # their round-off along the rigid shapes removed: ΦᵀMΦ = I holds
        vecs[:, result.rigid :] = flexible - rigid @ (rigid.T @ (model.mass @ flexible))
        vecs[:, : result.rigid] = rigid
    own, dampers = (built.model, built.damping) if built is not None else (None, None)
    return Discretised(model, omegas, vecs, result.rigid, lumped, own, dampers)


def _rigid_vectors(result: MemberAnalysis, model, built) -> Any:
    """The rigid-body modes on the system's dofs (columns), mass-normalised and M-orthogonal."""
    import numpy as np

    if built is None:
        from vibcalc.analysis.continuum.shapes import rigid_body_vectors

        return rigid_body_vectors(model, result)
    from vibcalc.analysis.continuum.coupled_shapes import rigid_columns

    columns = [v for v, _ in rigid_columns(result, built, dict(result.values)["L"])]
    out = np.zeros((model.stiffness.shape[0], len(columns)))
    for j, v in enumerate(columns):
        out[:, j] = v / np.sqrt(float(v @ (model.mass @ v)))
    return out


def _modes(K, M, rigid: int) -> tuple[Any, Any, int]:
    """All the modes of K φ = λ M φ (λ ascending, ΦᵀMΦ = I), each vector from the better-conditioned form.

    ``eigh(K, M)`` keeps a vector only to about ε·λ_max/|λₙ − λₘ| (a beam's ω² spans 10¹⁰: its lowest modes
    5e-9 off, and off by a different amount with each BLAS thread count); the flexibility form
    M φ = μ (K + σM) φ, μ = 1/(λ + σ) (σ = 0, or the first flexible λ where rigid-body modes make K singular),
    keeps the low modes (3e-11 there) and loses the high ones. The modes below √(λ_first λ_max) (split at
    the widest gap near it) come from the flexibility form, the rest from ``eigh(K, M)``, made M-orthogonal
    to the low ones; each vector's first entry above 10⁻³ of its largest positive (eigh's signs, too, change
    with the threads).
    """
    import numpy as np
    from scipy.linalg import eigh

    lam, vecs = eigh(K, M)
    size = len(lam)
    first, top = float(lam[min(rigid, size - 1)]), float(lam[-1])
    if size - rigid < 2 or not first > 0.0 or top <= 0.0:
        return lam, vecs, rigid
    crossover = int(np.searchsorted(lam, np.sqrt(first * top)))
    window = range(max(rigid + 1, crossover - 4), min(size, crossover + 5))
    split = max(window, key=lambda j: lam[j] / lam[j - 1]) if len(window) else crossover
    sigma = first if rigid else 0.0
    mu, low = eigh(M, K + sigma * M, subset_by_index=[size - split, size - 1])
    low = low[:, ::-1] / np.sqrt(np.einsum("ij,ij->j", low, M @ low))[::-1]
    high = vecs[:, split:]
    high = high - low @ (low.T @ (M @ high))
    high = high / np.sqrt(np.einsum("ij,ij->j", high, M @ high))
    out = np.concatenate([low, high], axis=1)
    first_clear = np.argmax(np.abs(out) > 1e-3 * np.max(np.abs(out), axis=0), axis=0)  # never a tie of ends
    out *= np.where(out[first_clear, np.arange(size)] < 0, -1.0, 1.0)
    lam[:split] = 1.0 / mu[::-1] - sigma
    return lam, out, split
