"""Linearization about an equilibrium: M q̈ + (C + G) q̇ + K q = 0.

The matrices come straight from the quadratic forms at the equilibrium,
without deriving the nonlinear equations of motion — exact for small
oscillations and cheap:

* M = Σ w JᵀJ (J the Jacobian of each position) + ∂²T_user/∂q̇∂q̇;
* C = ∂²D/∂q̇∂q̇ − ∂Q/∂q̇;
* G = B − Bᵀ from the part of T linear in the velocities, B = ∂b/∂q;
* K = K_V + K_Q: the potential part K_V = ∂²(V_eff − λ·g)/∂q∂q,
  symmetric, and the circulatory part K_Q = −∂Q/∂q of position-dependent
  forces, which need not be. Both are kept apart in :class:`Linearization`
  so that a later stage can treat a non-symmetric K on its own.

With implicit constraints every matrix is projected onto the constraints'
tangent space, X → NᵀXN with N a basis of the null space of ∂g/∂q.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis.forms import StaticForms, mass_matrix
from vibcalc.analysis.rational import is_rational
from vibcalc.analysis.support import trig_time
from vibcalc.errors import Source, VibcalcError
from vibcalc.mechanics import Reduction
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline


@frozen_record
class PointMatrices:
    """M and K at one equilibrium in all generalized coordinates, and the tangent basis there."""

    tangent_basis: sp.Matrix | None  # N, or None without implicit constraints
    mass: sp.Matrix  # before projection
    potential_stiffness: sp.Matrix  # K_V, before projection
    circulatory: sp.Matrix  # K_Q, before projection
    stiffness: sp.Matrix  # K = K_V + K_Q, before projection

    def project(self, matrix: sp.Matrix) -> sp.Matrix:
        """NᵀXN on the tangent space (X itself without implicit constraints)."""
        N = self.tangent_basis
        return N.T * matrix * N if N is not None else matrix


@frozen_record
class Linearization:
    """The small-oscillation matrices at the chosen equilibrium (rows: ``coordinates``)."""

    coordinates: tuple[str, ...]  # the generalized coordinates, or u1, u2, ... on a tangent space
    mass_matrix: sp.Matrix
    damping_matrix: sp.Matrix
    gyroscopic_matrix: sp.Matrix
    stiffness_matrix: sp.Matrix  # K = K_V + K_Q
    potential_stiffness: sp.Matrix  # K_V = ∂²(V_eff − λ·g)/∂q∂q, symmetric
    circulatory: sp.Matrix  # K_Q = −∂Q/∂q
    tangent_basis: sp.Matrix | None
    with_multipliers: bool
    # the coordinates (indices) whose small motion the linearization does not give: those velocity
    # constraints make dependent (their rates follow, their amplitudes are not computed): no shape entry
    undetermined: tuple[int, ...] = ()
    # velocity constraints: their linearization over every coordinate, (P, R) with P δq + R δq̇ = 0 (the
    # position constraints' Φ_q rows with R = 0 beside them), from which a mode's dependent entries follow
    kinematics: tuple[sp.Matrix, sp.Matrix] | None = None
    # nothing dissipates though the damping matrix has a symmetric part (a velocity constraint's terms, not a
    # damper's): a real pair ±a is then a divergence pair, a complex pair off the axis a flutter pair
    lossless: bool = False

    @property
    def damped(self) -> bool:
        """Damping or gyroscopic coupling present."""
        # .values(): the nonzero entries only (a big system's matrices are mostly zeros)
        return any(e != 0 for e in self.damping_matrix.values()) or self.gyroscopic

    @property
    def gyroscopic(self) -> bool:
        """Gyroscopic coupling present (G ≠ 0)."""
        return any(e != 0 for e in self.gyroscopic_matrix.values())


def tangent_basis(
    forms: StaticForms, point: dict, reduction: Reduction, source: Source | None, deadline: Deadline
) -> sp.Matrix | None:
    """N: a basis of the directions the implicit constraints allow at ``point`` (None without them)."""
    if not forms.constraint_functions:
        return None
    A = sp.Matrix([[g.diff(q) for q in forms.q] for g in forms.constraint_functions]).xreplace(point)
    A = A.applyfunc(lambda e: _or(lim.attempt_simplify(deadline, e), e) if e.free_symbols else e)
    rank, ok = lim.attempt_on_matrix(deadline, A, lambda: A.rank(simplify=True))
    if not ok:
        raise VibcalcError(
            "the constraints' tangent space could not be found symbolically in time",
            hint="give the parameters values (in the file or with --set)",
            source=source,
        )
    if rank < len(forms.constraint_functions):
        lines = ", ".join(str(c.span.line) for _, c in reduction.implicit)
        raise VibcalcError(
            f"the constraints on lines {lines} are not independent at the equilibrium",
            hint="one of them is redundant there (their gradients are parallel)",
            source=source,
        )
    basis, ok = lim.attempt_on_matrix(deadline, A, lambda: A.nullspace(simplify=True))
    if not ok:
        raise VibcalcError(
            "the constraints' tangent space could not be found symbolically in time",
            hint="give the parameters values (in the file or with --set)",
            source=source,
        )
    return sp.Matrix.hstack(*basis) if basis else sp.zeros(len(forms.q), 0)


def _or(outcome: tuple, fallback: sp.Expr) -> sp.Expr:
    value, ok = outcome
    return value if ok else fallback


def _has_time(matrix: sp.Matrix, t: sp.Symbol) -> bool:
    """``matrix.has(t)``, answered at once for a matrix of numbers (a pendulum's exact M: no entry walked)."""
    return not is_rational(matrix) and matrix.has(t)


def _trig_time(matrix: sp.Matrix, forms: StaticForms, deadline: Deadline) -> sp.Matrix:
    """``trig_time`` of every entry (each entry that holds t: the others, a 320-link pendulum's 102,400
    integers, are left as they are without a call each)."""
    if is_rational(matrix):  # numbers alone (a pendulum's exact M): nothing holds t
        return matrix.copy()
    moving = {ij: e for ij, e in matrix.todok().items() if not e.is_Number and e.has(forms.t)}
    if not moving:
        return matrix.copy()
    out = matrix.copy()
    for (i, j), e in moving.items():
        out[i, j] = trig_time(e, forms.t, deadline)
    return out


def mass_matrix_at(forms: StaticForms, point: dict, deadline: Deadline) -> sp.Matrix:
    """M = Σ w JᵀJ + ∂²T_user/∂q̇∂q̇ at ``point``, in all generalized coordinates."""
    M = mass_matrix(forms, point)  # from the sparse Jacobians
    return _trig_time(M, forms, deadline)


def potential_stiffness_at(forms: StaticForms, point: dict) -> sp.Matrix:
    """K_V = ∂²(V_eff − λ·g)/∂q∂q at ``point`` (values and multipliers).

    The static equations' Hessian also holds −∂Q0/∂q (Q0 the forces at
    rest); that part is added back here, since the circulatory part K_Q
    counts every force's gradient once.
    """
    H = forms.hessian
    n = len(forms.q)
    loads = sp.zeros(n, n)
    for i, Q0 in enumerate(forms.static_loads):
        for j, qj in _held(Q0, forms.q):
            loads[i, j] = Q0.diff(qj)
    return (H + loads).applyfunc(sp.expand).xreplace(point) if loads.todok() else H.xreplace(point)


def _held(expr: Any, symbols: Any) -> list[tuple[int, Any]]:
    """(j, s) for the ``symbols`` that ``expr`` holds, in their order: a big system's entry holds one or two,
    and asking each entry about every symbol (n² questions) is what made large chains slow."""
    free = getattr(expr, "free_symbols", None)
    if not free:
        return []
    return [(j, s) for j, s in enumerate(symbols) if s in free and expr.has(s)]


def circulatory_at(forms: StaticForms, point: dict) -> sp.Matrix:
    """K_Q = −∂Q/∂q at rest at ``point``: the stiffness of position-dependent forces.

    The damping force Q_D = −∂D/∂q̇ counts too: under prescribed motion
    (a damper that stands still beside a turning shaft) D mixes q and q̇, and
    −∂Q_D/∂q = ∂²D/∂q̇∂q is a circulatory stiffness (the ±cΩ terms).
    """
    K = -_jacobian_at_rest(forms, forms.forces, forms.q, point)
    D = forms.dissipation
    if D != 0:
        K += _jacobian_at_rest(forms, [D.diff(vi) for vi in forms.v], forms.q, point)
    return K


def _jacobian_at_rest(forms: StaticForms, rows: Any, wrt: Any, point: dict) -> sp.Matrix:
    """∂row_i/∂w_j at rest (q̇ = 0) at ``point``; an entry a row does not hold is not differentiated."""
    J = sp.zeros(len(forms.q), len(wrt))
    zero_v = {v: sp.Integer(0) for v in forms.v}
    for i, row in enumerate(rows):
        for j, w in _held(row, wrt):
            J[i, j] = row.diff(w).xreplace(zero_v).xreplace(point)
    return J


def damping_at_rest(forms: StaticForms, point: dict, deadline: Deadline) -> list[sp.Expr]:
    """∂D/∂q̇ at rest at ``point``: the steady part of the damping force (zero unless a damper is driven)."""
    D = forms.dissipation
    if D == 0:
        return [sp.Integer(0)] * len(forms.q)
    zero_v = {v: sp.Integer(0) for v in forms.v}
    out = []
    for vi in forms.v:
        value = trig_time(sp.expand(D.diff(vi).xreplace(zero_v).xreplace(point)), forms.t, deadline)
        out.append(sp.Add(*[a for a in sp.Add.make_args(sp.expand(value)) if not a.has(forms.t)]))
    return out


def inexact(point: dict) -> bool:
    """Whether an equilibrium is known only in numbers (a float coordinate or multiplier)."""
    return any(getattr(value, "has", None) is not None and value.has(sp.Float) for value in point.values())


def in_numbers(matrix: sp.Matrix, forms: StaticForms, point: dict) -> sp.Matrix:
    """A matrix at a numeric equilibrium, with the parameters' values put in too.

    Half a formula (``0.454·F·l + 0.891·g·l·m``) would read as K's dependence on
    the parameters, which it is not: the equilibrium's numbers hold only for
    the file's values. At an exact equilibrium the matrix stays exact."""
    if not inexact(point) or not forms.values:
        return matrix
    return matrix.xreplace(forms.values).applyfunc(lambda e: e.evalf() if e.is_number and e != 0 else e)


def matrices_at(
    forms: StaticForms, values: dict, multipliers: dict, reduction: Reduction, source: Source | None, deadline: Deadline
) -> PointMatrices:
    """M and K (both parts) and the tangent basis at one equilibrium (numbers at a numeric one)."""
    point = {**values, **multipliers}
    K_V = in_numbers(potential_stiffness_at(forms, point), forms, point)
    K_Q = in_numbers(circulatory_at(forms, point), forms, point)
    K = _trig_time(K_V + K_Q, forms, deadline)
    N = tangent_basis(forms, values, reduction, source, deadline)
    return PointMatrices(N, in_numbers(mass_matrix_at(forms, values, deadline), forms, point), K_V, K_Q, K)


def damping_matrix_at(forms: StaticForms, point: dict, deadline: Deadline) -> sp.Matrix:
    """C = ∂²D/∂q̇∂q̇ − ∂Q/∂q̇ at ``point``, in all generalized coordinates."""
    D = forms.dissipation
    C = -_jacobian_at_rest(forms, forms.forces, forms.v, point)
    if D != 0:
        C = _jacobian_at_rest(forms, [D.diff(vi) for vi in forms.v], forms.v, point) + C
    return _trig_time(C, forms, deadline)


def gyroscopic_matrix_at(forms: StaticForms, point: dict, deadline: Deadline) -> sp.Matrix:
    """G = B − Bᵀ, B_ij = ∂b_i/∂q_j, from the part of T linear in the velocities."""
    n = len(forms.q)
    B = sp.zeros(n, n)
    for i, bi in enumerate(forms.linear_b):
        for j, qj in _held(bi, forms.q):
            B[i, j] = bi.diff(qj).xreplace(point)
    return (B - B.T).applyfunc(lambda e: trig_time(sp.expand(e), forms.t, deadline))


def without_vanishing_time_terms(matrix: sp.Matrix, t: sp.Symbol, parameters: dict) -> sp.Matrix:
    """``matrix`` with each term in t that the parameters' values make zero dropped (δ + ε cos t with
    ε = 0 is δ); the other terms stay as they are, in symbols.

    >>> d, e, t = sp.symbols("delta eps t")
    >>> without_vanishing_time_terms(sp.Matrix([[d + e * sp.cos(t)]]), t, {e: 0})
    Matrix([[delta]])
    """

    def entry(e: Any) -> Any:
        if not e.has(t):
            return e
        terms = sp.Add.make_args(sp.expand(e))
        kept = [term for term in terms if not term.has(t) or term.xreplace(parameters) != 0]
        return e if len(kept) == len(terms) else sp.Add(*kept)

    return matrix.applyfunc(entry)


def linearize(
    forms: StaticForms,
    values: dict,
    at: PointMatrices,
    source: Source | None,
    deadline: Deadline,
    parameters: dict | None = None,
) -> Linearization:
    """M, C, G and K at the equilibrium ``values`` (``at``: its M and K from the classification); the terms
    in t that the ``parameters``' values make zero are dropped (a parametric term switched off).

    Refuses when a matrix still depends on time (prescribed motion that is not steady).
    """
    project = at.project
    linearization = Linearization(
        coordinates=tuple(forms.names)
        if at.tangent_basis is None
        else tuple(f"u{j + 1}" for j in range(at.tangent_basis.shape[1])),
        mass_matrix=project(at.mass),
        damping_matrix=project(in_numbers(damping_matrix_at(forms, values, deadline), forms, values)),
        gyroscopic_matrix=project(in_numbers(gyroscopic_matrix_at(forms, values, deadline), forms, values)),
        stiffness_matrix=project(at.stiffness),
        potential_stiffness=project(at.potential_stiffness),
        circulatory=project(at.circulatory),
        tangent_basis=at.tangent_basis,
        with_multipliers=bool(forms.lam),
    )
    if parameters:  # the terms in t a parameter's value switches off (δ + ε cos t at ε = 0)
        names: tuple[str, ...] = ("mass_matrix", "damping_matrix", "gyroscopic_matrix", "stiffness_matrix")
        names += ("potential_stiffness", "circulatory")
        cleaned = {
            name: without_vanishing_time_terms(getattr(linearization, name), forms.t, parameters)
            for name in names
            if _has_time(getattr(linearization, name), forms.t)
        }
        linearization = replace(linearization, **cleaned) if cleaned else linearization
    if any(f != 0 for f in damping_at_rest(forms, values, deadline)):
        raise VibcalcError(
            "a damper pushes with a steady force at the equilibrium (it is driven by prescribed motion)",
            hint="the static equations leave that force out; such a system is not supported yet",
            source=source,
        )
    for name, matrix in (
        ("mass", linearization.mass_matrix),
        ("stiffness", linearization.stiffness_matrix),
        ("damping", linearization.damping_matrix),
        ("gyroscopic", linearization.gyroscopic_matrix),
    ):
        if _has_time(matrix, forms.t):
            raise VibcalcError(
                f"the linearized {name} matrix depends on time",
                hint="prescribed motion must be steady (e.g. constant rotation) for natural frequencies to exist",
                source=source,
            )
    return linearization
