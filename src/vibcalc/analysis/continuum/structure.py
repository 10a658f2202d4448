"""Several continuous members in one file, coupled through the lumped elements at their points (a spring
between b1(L) and b2(L), a coordinate joined to each): every member is discretised by its own finite
elements (a node at each of its points), and the lumped M, K (over the lumped coordinates q, then every
member's points p) are added on the shared degrees of freedom, as for one member
(:mod:`~vibcalc.analysis.continuum.coupled`):

    K = diag(K₁, K₂, …, 0) + Eᵀ K_l E,    M = diag(M₁, M₂, …, M_q) ,

E picking (q, p) from the whole vector. The lowest modes come from shift-invert Lanczos and their count is
proved by Sylvester's law of inertia applied block-wise (Haynsworth): with the points and the lumped
coordinates ordered last, the rest of K − σM is block-diagonal, one banded block a member (its LDLᵀ's
negative pivots), and the Schur complement on the points and coordinates is a few dense rows.

A structure that can move without strain (a rigid-body mode) is refused at the member's line; no
frequency equation is built for several members (the numbers are the finite elements').

>>> from vibcalc.lang.build import load
>>> p = load("parameters: k = 2\\nrod a length 1 EA=1 rhoA=1 ends fixed free\\n"
...          "rod b length 1 EA=1 rhoA=1 ends fixed free\\nspring k stretch a(1) - b(1)")
>>> [round(md.omega, 5) for md in analyse_structure(p, 2).modes]
[1.5708, 2.57043]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.analysis.continuum import (
    BEAM_MESHES,
    DEFAULT_MODES,
    ELEMENTS,
    WAVE_MESHES,
    Convergence,
    fe,
)
from vibcalc.analysis.continuum.exact import WAVE, member_motions
from vibcalc.analysis.modal.modes import Mode
from vibcalc.errors import PhysicsError, codes


@dataclass(frozen=True)
class Part:
    """One member of the structure in numbers: its length, stiffness and mass per length (numbers, or a
    tapered member's functions of x), what it carries (kind, value, position) and its points' positions."""

    member: m.Member
    length: float
    stiffness: Any
    mass: Any
    carried: tuple[tuple[str, float, float], ...]
    values: tuple[tuple[str, float], ...]  # L and the two properties (a tapered one's at both ends)
    tapered: bool = False


@dataclass(frozen=True)
class StructureAnalysis:
    """What :func:`analyse_structure` found: the members (:class:`Part`), the lumped coupling
    (:class:`~vibcalc.analysis.continuum.coupled.Coupling`: its coordinates, every member's points and the
    lumped M, K), the modes (all by finite elements), the convergence table and the finest mesh's proved
    count (σ, eigenvalues below it)."""

    parts: tuple[Part, ...]
    coupling: Any
    modes: tuple[Mode, ...]
    convergence: Convergence
    sturm: tuple[float, int]
    elements: tuple[int, ...]  # each member's elements on the finest mesh
    owners: tuple[int, ...]  # each point's member (an index into parts)

    rigid = 0  # a structure with rigid-body modes is refused

    @property
    def methods(self) -> tuple[str, ...]:
        """The method of each mode (finite elements, all of them)."""
        return tuple(ELEMENTS for _ in self.modes)


@dataclass(frozen=True)
class Assembled:
    """The structure's K and M (sparse: each member's kept dofs in turn, then the lumped coordinates), each
    member's own :class:`~vibcalc.analysis.continuum.fe.Model` and where its dofs start, the points' and
    coordinates' indices (``tail``: the Schur block of the count), the Lanczos shift's scale, and K
    factored (``strain`` R, ``weights`` d: K = Rᵀ diag(d) R) for :func:`~vibcalc.analysis.continuum.fe.rayleigh`."""

    stiffness: Any
    mass: Any
    models: tuple[Any, ...]
    offsets: tuple[int, ...]
    tail: tuple[int, ...]
    scale: float
    strain: Any
    weights: Any


def _refuse(problem: m.Problem, message: str, span, hint: str) -> PhysicsError:
    return PhysicsError(message, span, hint=hint, source=problem.source, code=codes.PHYSICS)


def _check(problem: m.Problem) -> None:
    """Refuse, at its line, what the structure's finite elements do not model yet."""
    for member in problem.members:
        if member.shear:
            raise _refuse(
                problem,
                f"a Timoshenko beam among several members is not supported yet ('{member.name}')",
                member.span,
                "without kGA and rhoI the beam is Euler–Bernoulli, which several members may be",
            )
        if member.forces or member.damping:
            raise _refuse(
                problem,
                f"forces and damping on a member among several are not supported yet ('{member.name}')",
                member.span,
                "'vibcalc freq' of several members gives the undamped free vibration: leave the forces and damping out",
            )
    joined = {p.member for p in problem.member_points}
    for member in problem.members:
        if member.name not in joined:
            raise _refuse(
                problem,
                f"the {member.kind} '{member.name}' is not joined to the other members",
                member.span,
                f"join it by a spring at one of its points ('spring k stretch {member.name}(L) - ...'), or "
                "analyse it in a file of its own",
            )
    for element in problem.elements:
        if isinstance(element, m.Damper | m.Force):
            raise _refuse(
                problem,
                "dampers and forces beside several members are not supported yet",
                element.span,
                "'vibcalc freq' of several members gives the undamped free vibration: leave them out",
            )


def _part(member: m.Member, problem: m.Problem) -> Part:
    from vibcalc.analysis.continuum.coupled import in_numbers

    length, stiffness, mass, numbers, _, carried = in_numbers(member, problem.values, problem.source)
    return Part(member, length, stiffness, mass, carried, numbers, member.tapered)


def _owners(problem: m.Problem, parts: tuple[Part, ...]) -> list[int]:
    """The index of the member each point (in the coupling's order) is on."""
    names = [p.member.name for p in parts]
    return [names.index(pt.member) for pt in problem.member_points]


def check_held(problem: m.Problem, parts: tuple[Part, ...], coupling) -> None:
    """Refuse a structure that moves without strain: a rigid motion of its members (what their ends and
    carried springs allow) with the lumped coordinates, such that the lumped V is 0 too (the null space
    of Bᵀ K_l B, B taking (q, the motions' amplitudes) to (q, p)), at the line of a member that moves."""
    import numpy as np

    nq, npoints = len(coupling.coordinates), len(coupling.points)
    motions = [member_motions(p.member.kind, p.member.ends, p.carried, p.length) for p in parts]
    starts = np.cumsum([0] + [mo.shape[1] for mo in motions])
    B = np.zeros((nq + npoints, nq + int(starts[-1])))
    B[:nq, :nq] = np.eye(nq)
    owners = _owners(problem, parts)
    for j, ((_, a), i) in enumerate(zip(coupling.points, owners, strict=True)):
        part = parts[i]
        at = np.array([1.0] if part.member.kind in WAVE else [1.0, a / part.length])
        B[nq + j, nq + starts[i] : nq + starts[i + 1]] = at @ motions[i]
    K = np.array(coupling.stiffness).reshape(nq + npoints, nq + npoints)
    G = B.T @ K @ B
    if G.size == 0:
        return
    scale = max(float(np.max(np.abs(K))) if K.size else 0.0, 1e-300)
    values, vectors = np.linalg.eigh((G + G.T) / 2)
    null = vectors[:, np.abs(values) < 1e-10 * scale]
    if not null.shape[1]:
        return
    moving = np.abs(null).max(axis=1) > 1e-8
    for i, part in enumerate(parts):
        if np.any(moving[nq + starts[i] : nq + starts[i + 1]]):
            member = part.member
            raise _refuse(
                problem,
                f"rigid-body modes: nothing holds the {member.kind} '{member.name}' (it can move without strain "
                "with the members and coordinates joined to it)",
                member.span,
                "hold an end ('ends fixed free', 'ends clamped free'), or join it by a spring to a held member "
                "or the ground; several members with rigid-body modes are not supported yet",
            )
    coordinate = problem.coordinates[int(np.argmax(moving[:nq]))]
    raise _refuse(
        problem,
        f"rigid-body modes: nothing holds the coordinate '{coordinate.name}'",
        coordinate.span,
        "join it by a spring to a member or the ground; several members with rigid-body modes are not supported yet",
    )


def assemble(problem: m.Problem, parts: tuple[Part, ...], coupling, meshes: tuple[int, ...]) -> Assembled:
    """Each member's ``meshes[i]`` elements (a node at each of its points) with the lumped M, K added."""
    import numpy as np
    from scipy import sparse

    owners = _owners(problem, parts)
    models = []
    for i, (part, n) in enumerate(zip(parts, meshes, strict=True)):
        breaks = tuple(("spring", 0.0, a) for (_, a), o in zip(coupling.points, owners, strict=True) if o == i)
        member = part.member
        models.append(
            fe.assemble(member.kind, part.length, part.stiffness, part.mass, member.ends, part.carried + breaks, n)
        )
    sizes = [md.stiffness.shape[0] for md in models]
    offsets = tuple(int(v) for v in np.cumsum([0] + sizes[:-1]))
    ne = int(sum(sizes))
    nq = len(coupling.coordinates)
    rows, cols = list(range(nq)), [ne + i for i in range(nq)]
    for j, ((_, a), i) in enumerate(zip(coupling.points, owners, strict=True)):
        model = models[i]
        keep = {full: k for k, full in enumerate(model.free)}
        full = model.per * int(np.argmin(np.abs(np.array(model.nodes) - a)))
        if full in keep:  # a point an end holds stays 0
            rows.append(nq + j)
            cols.append(offsets[i] + keep[full])
    npoints = len(coupling.points)
    E = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(nq + npoints, ne + nq)).tocsr()
    k_l = np.array(coupling.stiffness).reshape(nq + npoints, nq + npoints)
    m_l = np.pad(np.array(coupling.mass).reshape(nq, nq), ((0, npoints), (0, npoints)))
    zero = sparse.csr_matrix((nq, nq))
    K = sparse.block_diag([*(md.stiffness for md in models), zero]) + E.T @ sparse.csr_matrix(k_l) @ E
    M = sparse.block_diag([*(md.mass for md in models), zero]) + E.T @ sparse.csr_matrix(m_l) @ E
    lumped = float(np.max(np.abs(k_l))) / float(np.max(np.abs(m_l))) if nq and np.any(k_l) else 0.0
    scale = min([md.scale for md in models] + ([lumped] if lumped > 0 else []))
    mu, vecs = np.linalg.eigh(k_l) if k_l.size else (np.zeros(0), np.zeros((0, 0)))
    kept = np.abs(mu) > 1e-13 * (float(np.max(np.abs(mu))) if mu.size else 0.0)
    strain = sparse.block_diag([md.strain for md in models])
    R = sparse.vstack(
        [
            sparse.hstack([strain, sparse.csr_matrix((strain.shape[0], nq))]),
            sparse.csr_matrix(vecs[:, kept].T) @ E,
        ]
    )
    weights = np.concatenate([*(md.weights for md in models), mu[kept]])
    tail = tuple(sorted(set(cols)))
    return Assembled(K.tocsc(), M.tocsc(), tuple(models), offsets, tail, scale, R.tocsr(), weights)


def below(built: Assembled, sigma: float) -> int:
    """Eigenvalues of K φ = λ M φ below σ: with the points and coordinates (``tail``) last, the negative
    pivots of each member's banded block of K − σM plus the negative eigenvalues of the Schur complement
    on the tail (Haynsworth's inertia additivity; Sylvester's law of inertia)."""
    import numpy as np
    from scipy.sparse.linalg import splu

    A = (built.stiffness - sigma * built.mass).tocsc()
    tail = np.array(built.tail, dtype=int)
    body = np.setdiff1d(np.arange(A.shape[0]), tail)
    negative = 0
    for model, start in zip(built.models, built.offsets, strict=True):
        own = np.arange(start, start + model.stiffness.shape[0])
        own = own[np.isin(own, body)]
        block = A[own][:, own].tocsc()
        negative += fe.negative_pivots(fe.Model(block, block * 0.0, model.band, 0, 1.0), 0.0)
    if len(tail):
        A11 = A[body][:, body].tocsc()
        A12 = A[body][:, tail].toarray()
        A22 = A[tail][:, tail].toarray()
        S = A22 - A12.T @ splu(A11).solve(A12)
        negative += int(np.sum(np.linalg.eigvalsh((S + S.T) / 2) < 0))
    return negative


def lowest(built: Assembled, count: int, prove: bool) -> tuple[list[float], float, int]:
    """The ``count`` lowest λ, proved by the count below a shift midway to the next (an ArithmeticError,
    never a skipped mode, when the counts disagree)."""
    import numpy as np
    from scipy.sparse.linalg import eigsh

    n = built.stiffness.shape[0]
    want = min(count + 1, n - 1)
    start = np.random.default_rng(20261224).standard_normal(n)  # fixed: the same digits every run
    values, vecs = eigsh(built.stiffness, k=want, M=built.mass, sigma=-built.scale, which="LM", v0=start)
    values = fe.refined(values, vecs, built.strain, built.weights, built.mass, 0.0)
    got = values[: min(count, len(values))]
    upper = values[len(got)] if len(values) > len(got) else got[-1] * 2 + built.scale
    sigma = 0.5 * (got[-1] + upper)
    count_below = below(built, sigma) if prove else -1
    if prove and count_below != len(got):
        raise ArithmeticError(f"the Sturm count below {sigma:g} is {count_below}, not {len(got)}: a mode was missed")
    return [float(v) for v in got], float(sigma), count_below


def analyse_structure(problem: m.Problem, count: int | None = None) -> StructureAnalysis:
    """The ``count`` lowest modes of the problem's members coupled by its lumped elements, by finite
    elements with the convergence table (the finest mesh's count proved)."""
    from vibcalc.analysis.continuum.coupled import lumped_matrices

    count = DEFAULT_MODES if count is None else count
    _check(problem)
    parts = tuple(_part(member, problem) for member in problem.members)
    coupling = lumped_matrices(problem, several=True)
    check_held(problem, parts, coupling)
    beams = [p.member.kind not in WAVE for p in parts]
    levels = len(BEAM_MESHES)
    per_member = [BEAM_MESHES if beam else WAVE_MESHES[-levels:] for beam in beams]
    rows = []
    sigma, count_below = 0.0, -1
    for level in range(levels):
        built = assemble(problem, parts, coupling, tuple(meshes[level] for meshes in per_member))
        lams, sigma, count_below = lowest(built, count, prove=level == levels - 1)
        rows.append(tuple(math.sqrt(max(v, 0.0)) for v in lams))
    shown: tuple[int, ...]
    if all(beams):
        order, element, shown = 4, "Hermite cubic", BEAM_MESHES
    elif not any(beams):
        order, element, shown = 2, "linear", WAVE_MESHES[-levels:]
    else:  # the table's rows are the beams' meshes; the wave members' converge as h², the slower
        order, element, shown = 2, "Hermite cubic and linear", BEAM_MESHES
    table = Convergence(tuple(shown), tuple(rows), order, element)
    modes = tuple(Mode(i + 1, "oscillatory", omega) for i, omega in enumerate(rows[-1]))
    finest = tuple(meshes[-1] for meshes in per_member)
    owners = tuple(_owners(problem, parts))
    return StructureAnalysis(parts, coupling, modes, table, (sigma, count_below), finest, owners)
