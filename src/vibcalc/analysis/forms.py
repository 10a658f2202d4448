"""The energies at rest: T, V, D, Q and the constraints in plain symbols, and the static equations.

Coordinates are plain real symbols here (``x`` for ``x(t)``) and velocities
internal symbols (``_v_x``), so that the equilibrium and the
small-oscillation matrices come from ordinary derivatives of the quadratic
forms. :func:`static_forms` returns them as one plain :class:`StaticForms`.
"""

from __future__ import annotations

import weakref
from functools import cached_property
from typing import Any

import sympy as sp

from vibcalc.analysis.rewrite import holds, holds_kind, shared_xreplace
from vibcalc.analysis.support import trig_time
from vibcalc.errors import Source, VibcalcError
from vibcalc.mechanics import Mechanics
from vibcalc.mechanics.constraints import multiplier_names
from vibcalc.mechanics.derivatives import sparse_derivatives
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline


@frozen_record
class StaticForms:
    """The system written in plain symbols, ready for statics and linearization."""

    q: tuple  # the generalized coordinates as real symbols
    v: tuple  # their velocities as internal symbols
    lam: tuple  # one multiplier per implicit constraint
    t: sp.Symbol
    values: dict  # the problem's parameter values
    symbolic: bool  # False: the parameter values are substituted from the start
    inertial: tuple  # (weight, components r(q, t)) per inertial part
    kinetic_user: sp.Expr  # the written-out kinetic terms
    T0: sp.Expr  # the velocity-free part of T (steady rotation)
    linear_b: tuple  # coefficients of the part of T linear in the velocities
    potential: sp.Expr  # V
    dissipation: sp.Expr  # D
    static_loads: tuple  # Q0(q): the constant part of each generalized force
    forces: tuple  # the full Q(q, v), for the linear terms
    constraint_functions: tuple  # g(q) = 0
    gradient: tuple  # ∂V_eff/∂q − Q0 − Σ λ ∂g/∂q
    hessian: sp.Matrix  # ∂(gradient)/∂q
    angle_coordinates: tuple  # coordinates inside sin or cos of the static equations
    excitation: bool  # some force depends on time explicitly (left out of the free vibration)
    jacobians: tuple = ()  # per inertial part, per component: {coordinate index: ∂r/∂q} (only the nonzero ones)

    @property
    def effective_potential(self) -> sp.Expr:
        """V_eff = V − T₀."""
        return self.potential - self.T0

    @property
    def names(self) -> list[str]:
        """The generalized coordinates by name."""
        return [str(q) for q in self.q]


class _Static:
    """Rewrites expressions of q(t) in plain symbols."""

    def __init__(self, mech: Mechanics, q: tuple, v: tuple, symbolic: bool):
        self._mech, self._v = mech, v
        self.position = dict(zip(mech.q, q))
        self.values = mech.problem.values if not symbolic else None
        self.source: Source | None = mech.problem.source
        # per map (velocities, positions, values): every subexpression replaced so far, for the next expressions
        self._replaced: tuple[dict, dict, dict] = ({}, {}, {})
        self._without_derivative: set = set()  # the subexpressions found without a q̇(t) or q̈(t)

    @cached_property
    def velocity(self) -> dict:
        """q̇(t) → its plain symbol, built once per problem, when first needed."""
        return dict(zip(self._mech.qd, self._v))

    @cached_property
    def _positions_and_values(self) -> dict:
        return {**self.position, **(self.values or {})}

    def __call__(self, expr: Any) -> Any:
        if not hasattr(expr, "xreplace"):
            if isinstance(expr, int):
                return sp.Integer(expr)
            return sp.Float(expr) if isinstance(expr, float) else expr
        # an expression without q̇(t) needs no velocity map (building it differentiates every coordinate)
        by_velocity, by_position, by_value = self._replaced
        plain = self._without_derivative  # the points share their terms: each walked once, not once a point
        out = shared_xreplace(expr, self.velocity, by_velocity) if holds_kind(expr, sp.Derivative, plain) else expr
        if self.values:  # q(t) → q and the values in one pass (no value holds a q(t), no q is a parameter)
            out = shared_xreplace(out, self._positions_and_values, by_value)
        else:
            out = shared_xreplace(out, self.position, by_position)
        if holds_kind(out, sp.Derivative, plain):
            raise VibcalcError(
                "accelerations or higher derivatives appear in an energy or force",
                hint="energies may contain coordinates and their first derivatives only",
                source=self.source,
            )
        return out


def inertia_holds(forms: StaticForms, symbol: Any) -> bool:
    """Whether a weight or a component of an inertial part holds ``symbol`` (m(t), a point moving with t),
    each subexpression the points share walked once (:func:`~vibcalc.analysis.rewrite.holds`)."""
    without: set = set()
    return any(hasattr(e, "has") and holds(e, symbol, without) for w, comps in forms.inertial for e in (w, *comps))


def mass_matrix(forms: StaticForms, point: dict) -> Any:
    """M = Σ w JᵀJ + ∂²T_user/∂q̇∂q̇ at ``point``, assembled from the sparse Jacobians.

    Each entry is summed once from its contributions, in the order the inertial parts come.
    """
    n = len(forms.q)
    rows = []
    # each distinct Jacobian entry at the point once, with whether it is 0 and whether rational (a pendulum's
    # l cos θⱼ is in N − j + 1 rows)
    at: dict = {}
    rational = forms.kinetic_user == 0
    for (weight, _), jacobian in zip(forms.inertial, forms.jacobians):
        for row in jacobian:
            kept = []
            for i, r in row.items():
                found = at.get(r)
                if found is None:
                    value = r.xreplace(point)
                    found = at[r] = (value, value != 0, bool(value.is_Rational))
                if found[1]:
                    kept.append((i, found[0]))
                    rational = rational and found[2]
            rows.append((weight, kept))
            rational = rational and bool(weight.is_Rational)
    if rational:
        return exact_mass_matrix(n, rows)
    entries: dict[tuple[int, int], list] = {}
    for weight, nz in rows:
        for i, ri in nz:
            for j, rj in nz:
                entries.setdefault((i, j), []).append(weight * ri * rj)
    for i, j, entry in user_mass_entries(forms):
        entries.setdefault((i, j), []).append(entry.xreplace(point))
    M = sp.zeros(n, n)
    for (i, j), terms in entries.items():
        M[i, j] = sp.Add(*terms)
    return M


def user_mass_entries(forms) -> list[tuple[int, int, sp.Expr]]:
    """(i, j, ∂²T_user/∂q̇ᵢ∂q̇ⱼ at q̇ = 0) for every nonzero entry of a user kinetic energy's mass matrix."""
    if forms.kinetic_user == 0:
        return []
    zero_v = {v: sp.Integer(0) for v in forms.v}
    out = []
    for i, vi in enumerate(forms.v):
        dTi = forms.kinetic_user.diff(vi)
        for j, vj in enumerate(forms.v):
            if dTi.has(vj):
                out.append((i, j, dTi.diff(vj).xreplace(zero_v)))
    return out


def exact_mass_matrix(n: int, rows: list) -> sp.Matrix:
    """Σ w JᵀJ in exact rational arithmetic (the same numbers as the sums of sympy Rationals), as
    sparse matrix products: an N-link pendulum's M has N³/3 contributions."""
    from math import lcm

    from sympy.polys.domains import QQ, ZZ

    # over the integers (one common denominator, divided out at the end): the same rationals, and Python
    # integers multiply far faster than the rationals of QQ
    used = [(w, nz) for w, nz in rows if nz]
    scale = lcm(1, *(int(r.q) for _, nz in used for _, r in nz))
    weight_scale = lcm(1, *(int(w.q) for w, _ in used))
    J = {k: {i: ZZ(int(r.p) * (scale // int(r.q))) for i, r in nz} for k, (_, nz) in enumerate(used)}
    WJ: dict = {}
    for k, (w, _) in enumerate(used):
        wk = ZZ(int(w.p) * (weight_scale // int(w.q)))
        WJ[k] = {i: wk * v for i, v in J[k].items()} if wk else {}
    shape = (len(used), n)
    product = _integer_gram(WJ, J, shape)
    denominator = scale * scale * weight_scale
    if denominator == 1:
        return product.to_Matrix()
    return (product.convert_to(QQ) * QQ(1, denominator)).to_Matrix()


# the most entries (rows × coordinates) of the Jacobian that _integer_gram multiplies as dense floats (32 MB)
DENSE_GRAM_ENTRIES = 4_000_000


def _integer_gram(WJ: dict, J: dict, shape: tuple[int, int]) -> Any:
    """(WJ)ᵀ J of two integer matrices (dicts of rows), as a sparse DomainMatrix over ZZ.

    An N-link pendulum's Jacobian is half full, and sympy's sparse product of it costs N³/3 Python
    multiplications (2.5 s of a 160-link profile). When every product and every partial sum is an integer
    below 2⁵³, a float product is exact in any order (and with fused multiply-adds): then BLAS multiplies,
    with the same integers as the result. A sparse or a big Jacobian (a rule of the system alone: its
    fill and size) keeps sympy's sparse product.
    """
    from sympy.polys.domains import ZZ
    from sympy.polys.matrices import DomainMatrix

    rows, n = shape
    filled = sum(map(len, J.values()))
    largest_wj = max((abs(v) for r in WJ.values() for v in r.values()), default=0)
    largest_j = max((abs(v) for r in J.values() for v in r.values()), default=0)
    if rows * n > DENSE_GRAM_ENTRIES or 8 * filled < rows * n or rows * largest_wj * largest_j >= 2**53:
        return DomainMatrix(WJ, shape, ZZ).transpose() * DomainMatrix(J, shape, ZZ)
    import numpy as np

    def dense(rows_: dict) -> Any:  # every entry below 2⁵³: each integer becomes its float exactly
        out = np.zeros(shape)
        for k, row in rows_.items():
            if row:
                out[k, list(row)] = list(row.values())  # a row in one numpy call, no Python object an entry
        return out

    product = dense(WJ).T @ dense(J)
    # the integers read back whole (exact below 2⁵³), row by row in order: the nonzero entries as before
    whole = ZZ.dtype is int  # ZZ's elements are Python's integers (no gmpy): the integers as they come
    dok: dict = {}
    for i, row in enumerate(product.astype(np.int64).tolist()):
        entries = {j: v for j, v in enumerate(row) if v} if whole else {j: ZZ(v) for j, v in enumerate(row) if v}
        if entries:
            dok[i] = entries
    return DomainMatrix(dok, (n, n), ZZ)


_REWRITERS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def static_symbols(mech: Mechanics) -> tuple[tuple, tuple]:
    """The generalized coordinates and velocities as plain real symbols (a coordinate declared ``r > 0``
    positive)."""
    generalized = mech.reduction.generalized
    return (
        tuple(sp.Symbol(c.name, **{"real": True, **c.assumptions}) for c in generalized),
        tuple(sp.Symbol(f"_v_{c.name}", real=True) for c in generalized),
    )


def to_static(mech: Mechanics, expr: Any, symbolic: bool = True) -> Any:
    """``expr`` of q(t) in the plain symbols of :func:`static_forms`."""
    # one rewriter per problem: building it differentiates every coordinate, once per call adds up to n²
    rewriters = _REWRITERS.setdefault(mech, {})
    if symbolic not in rewriters:
        q, v = static_symbols(mech)
        rewriters[symbolic] = _Static(mech, q, v, symbolic)
    return rewriters[symbolic](expr)


def periodic_coordinates(q: Any, gradient: Any) -> tuple:
    """The coordinates the static equations are 2π-periodic in: each appears only inside sin or cos,
    as a whole multiple (θ, 2θ, θ₁ − θ₂). Only those are angles whose values may be wrapped by 2π:
    β in sin(β) + β² is not one (wrapping it would move a root off the equations)."""
    trig = set().union(*(g.atoms(sp.sin, sp.cos) for g in gradient)) if gradient else set()
    stand_ins = {f: sp.Dummy() for f in trig}
    rest = set().union(*(g.xreplace(stand_ins).free_symbols for g in gradient)) if gradient else set()
    # each sin or cos by the coordinates it holds, found once (asking every one of them for every coordinate
    # grew as N² for an N-link pendulum's 2N of them)
    holding: dict = {}
    for f in trig:
        for s_ in f.atoms(sp.Symbol):  # what f.has(q) finds, bound symbols too
            holding.setdefault(s_, []).append(f)
    out = []
    for qi in q:
        inside = holding.get(qi, [])
        if not inside or qi in rest:
            continue
        slopes = [f.args[0].diff(qi) for f in inside]
        if all(slope.is_integer for slope in slopes):
            out.append(qi)
    return tuple(out)


def static_forms(mech: Mechanics, symbolic: bool, deadline: Deadline) -> StaticForms:
    """T, V, D, Q and the constraints in plain symbols; the static equations and their Hessian.

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.runtime.deadline import Deadline
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k, F\\nmass m at x\\nspring k stretch x\\nforce F on x"))
    >>> static_forms(mech, True, Deadline()).gradient
    (-F + k*x,)
    """
    q, v = static_symbols(mech)
    static = _Static(mech, q, v, symbolic)
    t = mech.t
    problem = mech.problem
    inertial = tuple((static(part.weight), tuple(static(c) for c in part.components)) for part in mech.inertial_parts)
    kinetic_user = sp.Add(*[static(term.expr) for term in mech.kinetic_terms])

    # T0 (the part of T without velocities) and b (coefficients of the linear part)
    T0 = sp.Integer(0)
    b = [sp.Integer(0)] * len(q)
    zero_v = {vi: 0 for vi in v}
    timeless: set = set()  # the subexpressions found without t (the points share their links' terms)
    for weight, comps in inertial:
        rates = [c.diff(t) if holds(c, t, timeless) else sp.Integer(0) for c in comps]
        if any(r != 0 for r in rates):
            T0 += weight * sum(r**2 for r in rates) / 2
            for i, qi in enumerate(q):
                b[i] += weight * sum(c.diff(qi) * r for c, r in zip(comps, rates) if c.has(qi))
    if kinetic_user != 0:
        T0 += kinetic_user.xreplace(zero_v)
        for i, vi in enumerate(v):
            b[i] += kinetic_user.diff(vi).xreplace(zero_v)
    T0 = trig_time(T0, t, deadline)
    b = [trig_time(x, t, deadline) for x in b]

    potential = static(mech.potential_energy)

    # static loads Q0(q), and the full Q(q, v) for the linear terms
    static_loads = []
    full = []
    excitation = False
    for f in mech.generalized_forces:
        f = static(f)
        full.append(f)
        at_rest = f.xreplace(zero_v)
        constant_part = sp.Add(*[a for a in sp.Add.make_args(sp.expand(at_rest)) if not a.has(t)])
        if sp.expand(at_rest - constant_part) != 0:
            excitation = True
        static_loads.append(constant_part)

    constraint_functions = []
    for g, constraint in mech.reduction.implicit:
        gs = static(g)
        if gs.has(t):
            raise VibcalcError(
                "an implicit constraint that moves with time is not supported",
                constraint.span,
                hint="write it explicitly, solved for one coordinate",
                source=problem.source,
            )
        constraint_functions.append(gs)
    lam = tuple(sp.Symbol(name) for name in multiplier_names(problem, len(constraint_functions)))

    # static equations ∂V_eff/∂q − Q0 − Σ λ ∂g/∂q, and their Hessian: each term is differentiated only by
    # the coordinates it contains (a chain's or a pendulum's terms hold one or two), never the whole sum by all
    V_eff = potential - T0
    index = {qi: i for i, qi in enumerate(q)}
    gradient_parts = sparse_derivatives(V_eff, index)
    gradient = []
    for i, qi in enumerate(q):
        gi = gradient_parts.get(i, sp.Integer(0)) - static_loads[i]
        for lam_j, g in zip(lam, constraint_functions):
            gi -= lam_j * g.diff(qi)
        gradient.append(gi)
    n = len(q)
    H = sp.zeros(n, n)
    for i, gi in enumerate(gradient):
        for j, entry in sparse_derivatives(gi, index).items():
            H[i, j] = entry
    angles = periodic_coordinates(q, gradient)
    known: dict = {}  # the points' terms recur in the points below them: each derivative taken once
    jacobians = tuple(tuple(sparse_derivatives(c, index, known) for c in comps) for _, comps in inertial)
    return StaticForms(
        q=q,
        v=v,
        lam=lam,
        t=t,
        values=problem.values,
        symbolic=symbolic,
        inertial=inertial,
        kinetic_user=kinetic_user,
        T0=T0,
        linear_b=tuple(b),
        potential=potential,
        dissipation=static(mech.dissipation),
        static_loads=tuple(static_loads),
        forces=tuple(full),
        constraint_functions=tuple(constraint_functions),
        gradient=tuple(gradient),
        hessian=H,
        angle_coordinates=angles,
        excitation=excitation,
        jacobians=jacobians,
    )
