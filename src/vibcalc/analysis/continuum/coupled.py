"""A continuous member beside lumped elements, coupled through one Lagrangian: the lumped masses, rotors
and springs give T and V in the lumped coordinates q and the member's points p = b(a) (their
displacements, a shaft's twist); the member is discretised by finite elements (a node at each point a),
and the lumped system's M, K (T = ½ q̇ᵀ M q̇, V = ½ [q; p]ᵀ K [q; p], constant: the lumped part must be
linear) are added to the elements' on the shared degrees of freedom:

    K = [K_e + Pᵀ K_pp P   Pᵀ K_pq]     M = [M_e   0  ]
        [K_qp P            K_qq   ],        [0     M_q],

P picking each point's displacement from the elements' degrees of freedom. The lowest modes come from
shift-invert Lanczos; their count is proved by Sylvester's law of inertia applied block-wise
(Haynsworth): the negative eigenvalues of K − σM are those of its banded element block A (its
LDLᵀ's negative pivots) plus those of the Schur complement S = A_qq − A_qe A⁻¹ A_eq (a few lumped rows).

Why it is over 400 lines: the lumped side's matrices, the checks that refuse what they cannot hold (each
at its line) and the block-wise count are one model that ``freq``, ``modes``, ``response``, ``simulate``
and several members (:mod:`~vibcalc.analysis.continuum.structure`) share.

>>> from vibcalc.lang.build import load
>>> p = load("coordinates: z\\nparameters: m = 1, k = 10\\nbeam b length 1 EI=1 rhoA=1 ends clamped free\\n"
...          "mass m at z\\nspring k stretch z - b(1)")
>>> [round(md.omega, 4) for md in analyse_coupled(p, 2).modes]
[1.4194, 7.447]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.continuum import (
    BEAM_MESHES,
    DEFAULT_MODES,
    ELEMENTS,
    RIGID,
    WAVE_MESHES,
    Convergence,
    MemberAnalysis,
    analyse,
    fe,
    member_number,
)
from vibcalc.analysis.continuum.exact import WAVE, member_motions
from vibcalc.analysis.continuum.lumped import harmonic_forces
from vibcalc.analysis.modal.modes import Mode
from vibcalc.errors import PhysicsError, codes


@dataclass(frozen=True)
class Coupling:
    """The lumped system beside the member: its coordinates and the member's points (names, positions in
    numbers), T and V as written (in q, q̇ and the points), and its constant M (coordinates only: a point
    of the member has no lumped mass), K and the dampers' C over the coordinates then the points."""

    coordinates: tuple[str, ...]
    points: tuple[tuple[str, float], ...]  # (b(a), a)
    kinetic: Any  # sympy T
    potential: Any  # sympy V
    mass: tuple[tuple[float, ...], ...]
    stiffness: tuple[tuple[float, ...], ...]
    length: float  # the member's, in numbers
    damping: tuple[tuple[float, ...], ...] = ()  # the lumped dampers' C over coordinates, points (empty: none)
    forces: tuple[complex, ...] = ()  # F̂ on each coordinate of its harmonic forces F̂ e^{iΩt} (empty: none)
    frequency: Any = None  # their frequency symbol w
    force_span: Any = None  # the first lumped force's line
    force_lines: tuple[str, ...] = ()  # the lumped forces as written
    damper_span: Any = None  # the first lumped damper's line
    damper_lines: tuple[str, ...] = ()  # the lumped dampers as written
    dissipation: Any = 0  # sympy D (Rayleigh's dissipation function) of the lumped dampers, in q̇ and ṗ
    generalized: tuple[Any, ...] = ()  # sympy Q of the lumped forces on each coordinate (empty: no force)


def analyse_problem(problem: m.Problem, count: int | None = None, convergence: bool = False) -> MemberAnalysis:
    """The problem's member alone (:func:`~vibcalc.analysis.continuum.analyse`), or coupled to the lumped
    elements beside it (:func:`analyse_coupled`)."""
    one_member(problem)
    if problem.coordinates:
        return analyse_coupled(problem, count)
    return analyse(problem.members[0], problem.values, count, problem.source, convergence)


def one_member(problem: m.Problem) -> None:
    """Refuse a second member at its line: this analysis is one member's (the answer would leave the
    others out); several are :mod:`~vibcalc.analysis.continuum.structure`'s."""
    if len(problem.members) > 1:
        second = problem.members[1]
        raise _refuse(
            problem,
            f"this question analyses one continuous member a file yet; the {second.kind} '{second.name}' is a "
            "second one",
            second.span,
            "'vibcalc freq' and 'vibcalc derive' take several members coupled by lumped elements",
        )


def _refuse(problem: m.Problem, message: str, span, hint: str) -> PhysicsError:
    return PhysicsError(message, span, hint=hint, source=problem.source, code=codes.PHYSICS)


def lumped_matrices(problem: m.Problem, several: bool = False) -> Coupling:
    """T and V of the lumped elements in the coordinates and the member's points, and their constant M, K;
    an element whose energy is not quadratic with constant coefficients is refused at its line (the
    small-oscillation expansion about an equilibrium beside a member is not built yet). ``several``: the
    points are on several members (:mod:`~vibcalc.analysis.continuum.structure`), and a spring may join two."""
    import dataclasses

    import numpy as np

    from vibcalc.mechanics.energies import Mechanics, energies

    member = problem.members[0]
    t = problem.time
    extra = [m.Coordinate(str(p.symbol.func), p.symbol, p.span) for p in problem.member_points]
    lumped = dataclasses.replace(problem, coordinates=[*problem.coordinates, *extra], members=(), member_points=())
    mech = Mechanics(lumped)
    point_set = {p.symbol for p in problem.member_points}
    q = [c for c in mech.q if c not in point_set]
    p = [pt.symbol for pt in problem.member_points]
    positions = [sp.Symbol(f"_q{i}") for i in range(len(q) + len(p))]
    speeds = [sp.Symbol(f"_v{i}") for i in range(len(q) + len(p))]
    values = problem.values
    swap = {f.diff(t): v for f, v in zip(q + p, speeds, strict=True)}
    place = {f: s for f, s in zip(q + p, positions, strict=True)}

    def plain(expr):
        return expr.subs(swap).subs(place).xreplace(values)

    def quadratic(expr, variables, element, what: str) -> None:
        plain_expr = plain(expr)
        others = plain_expr.free_symbols - set(variables)
        stray = others & (set(positions) | set(speeds) | {t})
        degree = None
        if not stray and not others:
            try:
                degree = sp.Poly(sp.expand(plain_expr), *variables).total_degree() if variables else 0
            except sp.PolynomialError:
                degree = None
        if others - stray:
            names = ", ".join(sorted(str(s) for s in others - stray))
            raise _refuse(problem, f"{what} needs a value for {names}", element.span, "give the parameters values")
        if degree is None or degree > 2:
            raise _refuse(
                problem,
                f"beside the {member.kind} '{member.name}' the lumped elements must be linear: {what} is not "
                "quadratic with constant coefficients (not supported yet)",
                element.span,
                "vibcalc couples a member to linear lumped elements (masses, rotors and springs whose stretch "
                "is linear in the coordinates and the member's points); a pendulum beside a member is not built yet",
            )

    for part in mech.inertial_parts:
        for c in part.components:
            quadratic(c, positions, part.element, f"the position of '{part.element.text}'")
    joins = (
        (
            mech.potential_terms,
            positions,
            "potential energy",
            "spring",
            "put a spring to the ground on the member's line",
        ),
        (mech.dissipation_terms, speeds, "dissipation", "damper", "damp the member itself (alpha=, beta= on its line)"),
    )
    for terms, variables, what, kind, instead in joins:
        for term in terms:
            quadratic(term.expr, variables, term.element, f"the {what} of '{term.element.text}'")
            if not several and len(term.expr.atoms(sp.core.function.AppliedUndef) & point_set) > 1:  # a wider band
                raise _refuse(
                    problem,
                    f"a {kind} between two points of the {member.kind} '{member.name}' is not supported yet",
                    term.element.span,
                    f"join each point to a coordinate, or {instead}",
                )
    totals = energies(mech)
    T, V = totals.kinetic_energy, totals.potential_energy
    Tn, Vn, Dn = plain(T), plain(V), plain(mech.dissipation)
    n = len(q) + len(p)
    M = np.array([[float(sp.diff(Tn, speeds[i], speeds[j])) for j in range(n)] for i in range(n)])
    K = np.array([[float(sp.diff(Vn, positions[i], positions[j])) for j in range(n)] for i in range(n)])
    C = np.array([[float(sp.diff(Dn, speeds[i], speeds[j])) for j in range(n)] for i in range(n)])
    forces, frequency, force_span = harmonic_forces(problem, mech, q, swap, place)
    if np.any(M[len(q) :, :] != 0):
        raise _refuse(problem, "a point of the member carries lumped mass", member.span, "put it on the member's line")
    mq = M[: len(q), : len(q)]
    if len(q) and float(np.linalg.eigvalsh(mq)[0]) <= 1e-12 * max(1.0, float(np.max(np.abs(mq)))):
        coordinate = problem.coordinates[0]
        raise _refuse(
            problem,
            "the lumped coordinates' mass matrix is singular beside a member: a coordinate without mass "
            "(not supported yet)",
            coordinate.span,
            "give every lumped coordinate a mass or an inertia",
        )
    at = [member_number(pt.position, values, "a position", member, problem.source) for pt in problem.member_points]
    return Coupling(
        tuple(str(c.func) for c in q),
        tuple((str(pt.symbol.func), a) for pt, a in zip(problem.member_points, at, strict=True)),
        T,
        V,
        tuple(tuple(float(v) for v in row) for row in mq),
        tuple(tuple(float(v) for v in row) for row in K),
        member_number(member.length, values, "the length", member, problem.source),
        tuple(tuple(float(v) for v in row) for row in C) if np.any(C) else (),
        forces,
        frequency,
        force_span,
        tuple(e.text for e in problem.elements if isinstance(e, m.Force)),
        next((e.span for e in problem.elements if isinstance(e, m.Damper)), None),
        tuple(e.text for e in problem.elements if isinstance(e, m.Damper)),
        mech.dissipation,
        tuple(mech.generalized_forces[: len(q)]) if forces else (),
    )


@dataclass(frozen=True)
class System:
    """The coupled system's K and M (sparse: the member's kept dofs, then the lumped coordinates), the band of
    the member's block, the Lanczos shift's scale, and the member's own :class:`~vibcalc.analysis.continuum.fe.Model`
    (its nodes and kept dofs), and K factored (``strain`` R, ``weights`` d: K = Rᵀ diag(d) R, the member's
    strains then the lumped K's eigenvectors on (q, p)) for :func:`~vibcalc.analysis.continuum.fe.rayleigh`."""

    stiffness: Any  # sparse, element dofs then lumped coordinates
    mass: Any
    elements: int  # element dofs (the rest are the lumped coordinates)
    band: int
    scale: float
    model: Any = None
    strain: Any = None
    weights: Any = None
    damping: Any = None  # the lumped dampers' C on the system's dofs (sparse; None: no damper)


def system(kind, length, stiffness, mass, ends, carried, coupling: Coupling, elements: int) -> System:
    """The member's ``elements`` elements (a node at each point) with the lumped M, K added on the shared dofs."""
    import numpy as np
    from scipy import sparse

    breaks = tuple(("spring", 0.0, a) for _, a in coupling.points)  # a zero spring puts a node there
    model = fe.assemble(kind, length, stiffness, mass, ends, carried + breaks, elements)
    ne = model.stiffness.shape[0]
    nq = len(coupling.coordinates)
    keep = {full: i for i, full in enumerate(model.free)}
    nodes = np.array(model.nodes)
    rows, cols = [], []  # E maps the whole vector to (q, p): q_i is dof ne + i, p_j an element dof or 0
    for i in range(nq):
        rows.append(i)
        cols.append(ne + i)
    for j, (_, a) in enumerate(coupling.points):
        full = model.per * int(np.argmin(np.abs(nodes - a)))
        if full in keep:  # a point the ends hold stays 0
            rows.append(nq + j)
            cols.append(keep[full])
    E = sparse.coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(nq + len(coupling.points), ne + nq)).tocsr()
    K_l = sparse.csr_matrix(np.array(coupling.stiffness))
    M_l = sparse.csr_matrix(np.pad(np.array(coupling.mass), ((0, len(coupling.points)), (0, len(coupling.points)))))
    K = sparse.block_diag([model.stiffness, sparse.csr_matrix((nq, nq))]) + E.T @ K_l @ E
    M = sparse.block_diag([model.mass, sparse.csr_matrix((nq, nq))]) + E.T @ M_l @ E
    A = K.tocsc()[:ne, :ne].tocoo()
    band = int(max(model.band, int(np.max(np.abs(A.row - A.col))) if A.nnz else 0))
    k_l = np.array(coupling.stiffness)
    m_l = np.array(coupling.mass)
    lumped_scale = float(np.max(np.abs(k_l))) / float(np.max(np.abs(m_l))) if nq and np.any(k_l) else 0.0
    # the shift of the Lanczos iteration: near the lowest λ (the softer of the member and the lumped system)
    scale = min(model.scale, lumped_scale) if lumped_scale > 0 else model.scale
    mu, vecs = np.linalg.eigh(k_l) if k_l.size else (np.zeros(0), np.zeros((0, 0)))
    kept = np.abs(mu) > 1e-13 * (float(np.max(np.abs(mu))) if mu.size else 0.0)  # its null space adds no energy
    R = sparse.vstack(
        [
            sparse.hstack([model.strain, sparse.csr_matrix((model.strain.shape[0], nq))]),
            sparse.csr_matrix(vecs[:, kept].T) @ E,
        ]
    )
    weights = np.concatenate([model.weights, mu[kept]])
    C = (E.T @ sparse.csr_matrix(np.array(coupling.damping)) @ E).tocsc() if coupling.damping else None
    return System(K.tocsc(), M.tocsc(), ne, band, scale, model, R.tocsr(), weights, C)


def _below(system: System, sigma: float) -> int:
    """Eigenvalues of K φ = λ M φ below σ: the negative pivots of the banded element block of K − σM plus
    the negative eigenvalues of its Schur complement on the lumped coordinates (Haynsworth's inertia
    additivity; Sylvester's law of inertia)."""
    import numpy as np
    from scipy.sparse.linalg import splu

    A = (system.stiffness - sigma * system.mass).tocsc()
    ne = system.elements
    A11 = A[:ne, :ne].tocsc()
    block = fe.Model(A11, A11 * 0.0, system.band, 0, 1.0)
    negative = fe.negative_pivots(block, 0.0)
    if A.shape[0] > ne:
        A12 = A[:ne, ne:].toarray()
        A22 = A[ne:, ne:].toarray()
        S = A22 - A12.T @ splu(A11).solve(A12)
        negative += int(np.sum(np.linalg.eigvalsh((S + S.T) / 2) < 0))
    return negative


def _rigid(kind: str, ends: tuple[str, str], carried, coupling: Coupling) -> int:
    """The number of :func:`rigid_motions`."""
    return rigid_motions(kind, ends, carried, coupling)[1].shape[1]


def rigid_motions(kind: str, ends: tuple[str, str], carried, coupling: Coupling) -> tuple[Any, Any]:
    """The motions without strain energy: a rigid motion of the member that its ends and carried springs
    allow (u = c; a beam's w = c₀ + c₁x), with lumped coordinates q, such that the lumped V is 0 too:
    the null space of Bᵀ K_l B, B taking (q, c) to (q, p), p the motion at the points. (K is positive
    semi-definite, so vᵀKv = 0 exactly on its null space; the member's part of v has no strain.)
    Returns the member's rigid motions (columns (c₀, c₁), or a wave member's (c,); c₁ multiplies x/L) and
    the null space (columns (q, the motions' amplitudes))."""
    import numpy as np

    motions = member_motions(kind, ends, carried, coupling.length)
    at = [[1.0] if kind in WAVE else [1.0, _unit(a, coupling)] for _, a in coupling.points]
    nq, npoints = len(coupling.coordinates), len(coupling.points)
    free_count = motions.shape[1]
    B = np.zeros((nq + npoints, nq + free_count))
    B[:nq, :nq] = np.eye(nq)
    if npoints and free_count:
        B[nq:, nq:] = np.array(at) @ motions
    K = np.array(coupling.stiffness)
    G = B.T @ K @ B
    if G.size == 0:
        return motions, np.zeros((0, 0))
    scale = max(float(np.max(np.abs(K))), 1e-300)
    values, vectors = np.linalg.eigh((G + G.T) / 2)
    return motions, vectors[:, np.abs(values) < 1e-10 * scale]


def _unit(position: float, coupling: Coupling) -> float:
    """A position as a fraction of the member's length (the rotation c₁ x then has the scale of c₀)."""
    return position / coupling.length


def _lowest(system: System, count: int, rigid: int, prove: bool) -> tuple[list[float], float, int]:
    """The ``count`` lowest λ (rigid ones 0), proved by the count below a shift midway to the next."""
    import numpy as np
    from scipy.sparse.linalg import eigsh

    n = system.stiffness.shape[0]
    want = min(count + 1, n - 1)
    start = np.random.default_rng(20261223).standard_normal(n)
    K, M = system.stiffness, system.mass
    values, vecs = eigsh(K, k=want, M=M, sigma=-system.scale, which="LM", v0=start)
    values = fe.refined(values, vecs, system.strain, system.weights, M, fe.RIGID_BELOW * system.scale)
    got = values[: min(count, len(values))]
    upper = values[len(got)] if len(values) > len(got) else got[-1] * 2 + system.scale
    sigma = 0.5 * (got[-1] + upper)
    below = _below(system, sigma) if prove else -1
    if prove and below != len(got):
        raise ArithmeticError(f"the Sturm count below {sigma:g} is {below}, not {len(got)}: a mode was missed")
    if rigid and len(values) > rigid and not all(abs(v) < fe.RIGID_BELOW * values[rigid] for v in values[:rigid]):
        raise ArithmeticError(f"the {rigid} rigid-body modes are not at ω = 0: {values[:rigid]}")
    return [0.0 if i < rigid else float(v) for i, v in enumerate(got)], float(sigma), below


def in_numbers(member: m.Member, values: dict, source) -> tuple[float, Any, Any, tuple, Any, tuple]:
    """The member in numbers: its length, stiffness and mass per length (numbers, or a tapered member's
    functions of x), its values as listed (L and the two properties; a tapered one's at x = 0 and L), the
    tapered profile (or None) and what it carries (kind, value, position)."""
    stiffness: Any
    mass: Any
    length = member_number(member.length, values, "the length", member, source)
    (stiff_name, stiff_expr), (mass_name, mass_expr) = member.properties
    profile = None
    if member.tapered:
        from vibcalc.analysis.continuum import tapered

        profile = tapered.profiles(member, values, source)
        stiffness, mass = profile
        numbers = (("L", length),) + tuple(
            (f"{name}{at}", float(f(where)))
            for name, f in zip((stiff_name, mass_name), profile, strict=True)
            for at, where in (("(0)", 0.0), ("(L)", length))
        )
    else:
        stiffness = member_number(stiff_expr, values, stiff_name, member, source)
        mass = member_number(mass_expr, values, mass_name, member, source)
        numbers = (("L", length), (stiff_name, stiffness), (mass_name, mass))
    carried = tuple(
        (
            a.kind,
            member_number(a.value, values, f"the {a.kind}", member, source),
            member_number(a.position, values, "a position", member, source),
        )
        for a in member.carried
    )
    return length, stiffness, mass, numbers, profile, carried


def analyse_coupled(problem: m.Problem, count: int | None = None) -> MemberAnalysis:
    """The ``count`` lowest modes of the member and the lumped elements beside it, by finite elements
    with the convergence table (the finest mesh's count proved); ``coupling`` says what was joined."""
    count = DEFAULT_MODES if count is None else count
    one_member(problem)
    member = problem.members[0]
    values = problem.values
    source = problem.source
    coupling = lumped_matrices(problem)
    length, stiffness, mass, numbers, profile, carried = in_numbers(member, values, source)
    meshes = WAVE_MESHES if member.kind in WAVE else BEAM_MESHES
    rigid = _rigid(member.kind, member.ends, carried, coupling)
    flexible = max(count - rigid, 0)
    rows = []
    sigma, below = 0.0, -1
    for n in meshes:
        built = system(member.kind, length, stiffness, mass, member.ends, carried, coupling, n)
        lams, sigma, below = _lowest(built, rigid + flexible, rigid, prove=n == meshes[-1])
        rows.append(tuple(math.sqrt(max(v, 0.0)) for v in lams[rigid:]))
    element = "linear" if member.kind in WAVE else "Hermite cubic"
    table = Convergence(tuple(meshes), tuple(rows), 2 if member.kind in WAVE else 4, element)
    shown_rigid = min(rigid, count)
    modes: list[Mode] = [Mode(i + 1, "rigid-body", 0.0) for i in range(shown_rigid)]
    methods = [RIGID] * shown_rigid
    for omega in rows[-1]:
        modes.append(Mode(len(modes) + 1, "oscillatory", omega))
        methods.append(ELEMENTS)
    return MemberAnalysis(
        member,
        numbers,
        tuple(modes),
        tuple(methods),
        rigid,
        None,
        (),
        table,
        (sigma, below),
        carried,
        profile,
        None,
        coupling,
    )
