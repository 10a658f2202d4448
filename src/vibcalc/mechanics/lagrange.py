"""Lagrange's equations d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q + Σλ ∂g/∂q, in full nonlinear form."""

from __future__ import annotations

from typing import Any, Protocol

import sympy as sp
from sympy.core.function import AppliedUndef

from vibcalc.mechanics.constraints import Reduction
from vibcalc.mechanics.derivatives import term_derivative
from vibcalc.mechanics.polynomials import Atoms, NotPolynomial
from vibcalc.mechanics.tidy import tidy as _tidy
from vibcalc.mechanics.tidy import tidy_polynomial
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline


class GeneralizedSystem(Protocol):
    """What Lagrange's equations read of a system in its generalized coordinates: a
    :class:`~vibcalc.mechanics.energies.Mechanics`."""

    @property
    def t(self) -> Any: ...
    @property
    def q(self) -> list: ...
    @property
    def qd(self) -> list: ...
    @property
    def multipliers(self) -> list: ...
    @property
    def reduction(self) -> Reduction: ...
    @property
    def deadline(self) -> Deadline: ...


class Totals(Protocol):
    """What Lagrange's equations read of a system's totals: :class:`~vibcalc.mechanics.energies.Energies`."""

    @property
    def lagrangian(self) -> sp.Expr: ...
    @property
    def dissipation(self) -> sp.Expr: ...
    @property
    def generalized_forces(self) -> tuple: ...


@frozen_record
class LagrangeEquation:
    """The equation of one generalized coordinate and the derivatives it is made of."""

    coordinate: str
    dL_dqdot: sp.Expr  # ∂L/∂q̇
    ddt_dL_dqdot: sp.Expr  # d/dt(∂L/∂q̇)
    dL_dq: sp.Expr  # ∂L/∂q
    equation: sp.Eq
    dD_dqdot: sp.Expr | None = None  # ∂D/∂q̇ (0 when D does not hold q̇); None without dissipation (D = 0)


@frozen_record
class LagrangesEquations:
    """Lagrange's equations of a system, one per generalized coordinate."""

    per_coordinate: tuple[LagrangeEquation, ...]
    multipliers: tuple  # λ(t), one per implicit constraint

    @property
    def equations(self) -> list[sp.Eq]:
        """The equations, one per generalized coordinate."""
        return [e.equation for e in self.per_coordinate]


def lagranges_equations(mech: GeneralizedSystem, energies: Totals, tidied: bool = True) -> LagrangesEquations:
    """d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q + Σλ ∂g/∂q for each generalized coordinate, tidied (unless
    ``tidied`` is False: the same equations, as the derivatives give them).

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.mechanics import Mechanics
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x"))
    >>> mech.equations_of_motion
    [Eq(k*x(t) + m*Derivative(x(t), (t, 2)), 0)]
    """
    L = energies.lagrangian
    D = energies.dissipation
    t = mech.t
    per_coordinate = []
    deadline = mech.deadline
    tidy = _tidy if tidied else _as_it_is

    def bounded(fn, done: int):
        """A derivative within what is left of the run (one of a 15-link chain takes seconds)."""
        outcome = deadline.attempt(fn)
        if outcome.ok:
            return outcome.value
        return fn()  # sympy's own failure: let it show as it did before

    accelerations = [q.diff(t, 2) for q in mech.q]
    ring = _PolynomialLagrangian.of(L, mech.q, t) if tidied else None
    plain = _PlainLagrangian.of(L, mech.q, mech.qd, t) if ring is None else None
    for i, (q, qd) in enumerate(zip(mech.q, mech.qd)):
        with deadline.step(f"Lagrange's equations ({i} of {len(mech.q)} coordinates done)"):  # an expiry names it
            done = None
            if ring is not None:
                try:
                    done = ring.derivatives(q, qd, lambda fn, i=i: bounded(fn, i), deadline)
                except NotPolynomial:
                    ring = None
                    plain = _PlainLagrangian.of(L, mech.q, mech.qd, t)
            if plain is not None and done is None:
                # d/dt of the tidied ∂L/∂q̇, as before: the same expression the working shows is differentiated
                try:
                    dL_dqd = tidy(plain.back(bounded(lambda i=i, p=plain: p.by_velocity(i), i)), deadline)
                    rate = bounded(lambda d=dL_dqd, p=plain: p.rate(p.forward(d)), i)
                    by_coordinate = bounded(lambda i=i, p=plain: p.by_coordinate(i), i)
                    done = dL_dqd, tidy(plain.back(rate), deadline), tidy(plain.back(by_coordinate), deadline)
                except _NotPlain:
                    plain = None
            if done is not None:
                dL_dqd, ddt, dL_dq = done
            else:
                dL_dqd = tidy(bounded(lambda qd=qd: L.diff(qd), i), deadline)
                ddt = tidy(bounded(lambda d=dL_dqd: d.diff(t), i), deadline)
                dL_dq = tidy(bounded(lambda q=q: L.diff(q), i), deadline)
            lhs = ddt - dL_dq
            dD = None
            if D != 0:
                dD = tidy(D.diff(qd), mech.deadline)
                if dD != 0:
                    lhs += dD
            rhs_terms = []
            for lam, (g, _) in zip(mech.multipliers, mech.reduction.implicit):
                coefficient = tidy(g.diff(q), mech.deadline)
                if coefficient != 0:
                    rhs_terms.append(lam * coefficient)
            rhs = energies.generalized_forces[i] + sp.Add(*rhs_terms)
            # untidied, the equation is for numbers: Eq's own check whether the sides are equal is not needed
            lhs, rhs = tidy(lhs, mech.deadline), tidy(rhs, mech.deadline)
            # the coordinate's own q̈ first: the one whose coefficient is a polynomial in a chain (the order
            # does not change the answer, only how many coefficients are looked at)
            own_first = [accelerations[i], *accelerations[:i], *accelerations[i + 1 :]]
            equation = sp.Eq(lhs, rhs, evaluate=tidied and not undecided(lhs, rhs, own_first))
            per_coordinate.append(LagrangeEquation(q.func.__name__, dL_dqd, ddt, dL_dq, equation, dD))
    return LagrangesEquations(tuple(per_coordinate), tuple(mech.multipliers))


def _as_it_is(expr, deadline=None):
    return expr


def undecided(lhs: Any, rhs: Any, accelerations: list) -> bool:
    """Whether ``lhs = rhs`` is neither always true nor never, seen without sympy's check (which asks the
    assumptions of every part of lhs − rhs: a 20-link pendulum's equations, a fifth of its ``derive``).

    It is when lhs holds a second derivative q̈ as c·q̈ beside terms free of it, rhs is free of it, and c is
    a nonzero polynomial in symbols and coordinates: q̈ is a derivative of an undefined function, a value
    free of every other (no assumptions), so the sides are equal for one value of it and differ for
    another, and sympy's evaluating ``Eq`` (sound) keeps the equation as it is: then ``Eq(lhs, rhs,
    evaluate=False)`` is the same object. Anything else (False) goes through sympy's check.

    >>> t = sp.Symbol("t"); m, k = sp.symbols("m k", positive=True); x = sp.Function("x")(t)
    >>> undecided(m * x.diff(t, 2) + k * x, sp.Integer(0), [x.diff(t, 2)])
    True
    >>> undecided(sp.sin(x) * x.diff(t, 2) + k * x, sp.Integer(0), [x.diff(t, 2)])
    False
    """
    if not (isinstance(lhs, sp.Add) and _without_own_equality(rhs)):
        return False
    for acceleration in accelerations:
        coefficients = []
        for term in lhs.args:
            factors = sp.Mul.make_args(term)
            if acceleration in factors:
                others = [f for f in factors if f != acceleration]
                if len(others) != len(factors) - 1 or any(f.has(acceleration) for f in others):
                    break  # q̈ to a power, or inside another factor
                coefficients.append(sp.Mul(*others))
            elif term.has(acceleration):
                break
        else:
            if coefficients and _nonzero_polynomial(sp.Add(*coefficients)) and not rhs.has(acceleration):
                return True
    return False


def _without_own_equality(expr: Any) -> bool:
    """Whether sympy's ``Eq`` decides ``expr`` against an Add by the assumptions of their difference alone
    (no ``_eval_Eq``, no dispatched ``_eval_is_eq``: numbers, symbols, sums, products, powers, functions)."""
    if not isinstance(expr, sp.Expr) or expr is sp.nan or expr.is_Matrix:
        return False
    return expr.is_Rational or expr.is_Symbol or expr.is_Add or expr.is_Mul or expr.is_Pow or expr.is_Function


def _nonzero_polynomial(c: Any) -> bool:
    """Whether ``c`` is, as sympy has combined it, a nonzero polynomial in symbols and coordinates q(t)
    (each free to take many values): a nonzero rational, or a sum of distinct products of them and powers
    of them to positive integers (not zero at some values of them)."""
    return all(_monomial(term) for term in sp.Add.make_args(c)) and c != 0


def _monomial(term: Any) -> bool:
    for factor in sp.Mul.make_args(term):
        if factor.is_Rational:
            if factor == 0:
                return False
            continue
        base, exponent = factor.as_base_exp()
        if not (exponent.is_Integer and exponent > 0 and _free_variable(base)):
            return False
    return True


def _free_variable(atom: Any) -> bool:
    """A commutative symbol or a coordinate q(t) (an undefined function of symbols) that is not zero by
    its assumptions: free to take more than one value."""
    if not (atom.is_Symbol or isinstance(atom, AppliedUndef) and all(a.is_Symbol for a in atom.args)):
        return False
    return bool(atom.is_commutative) and atom.is_zero is not True


class _PolynomialLagrangian:
    """L as a polynomial in its atoms (:mod:`~vibcalc.mechanics.polynomials`): ∂L/∂q̇, d/dt of the tidied
    ∂L/∂q̇ and ∂L/∂q term by term in a dictionary of monomials, tidied from there.

    The same terms as the derivatives in plain symbols give once expanded (a polynomial's expanded form is
    one), so the same tidied equations; without a sympy object for each intermediate product, or the
    expand and the passes between q(t) and plain symbols (a 20-link pendulum: 2.5 s of 6).
    """

    def __init__(self, L: dict, atoms: Atoms) -> None:
        self.L, self.atoms = L, atoms

    @classmethod
    def of(cls, L: sp.Expr, q: list, t: sp.Symbol) -> _PolynomialLagrangian | None:
        """L as a polynomial, or None when it is not one (then the derivatives are taken as before)."""
        atoms = Atoms(tuple(q), t)
        try:
            return cls(atoms.polynomial(L), atoms)
        except NotPolynomial:
            return None

    def derivatives(self, q: Any, qd: Any, bounded: Any, deadline: Deadline) -> tuple:
        """∂L/∂q̇, d/dt ∂L/∂q̇ and ∂L/∂q of one coordinate, tidied (``bounded`` runs a derivative
        within the run's time)."""
        atoms = self.atoms
        dL_dqd = tidy_polynomial(bounded(lambda: atoms.partial(self.L, qd)), atoms, deadline)
        rate = bounded(lambda: atoms.rate(atoms.polynomial(dL_dqd)))
        by_coordinate = bounded(lambda: atoms.partial(self.L, q))
        return dL_dqd, tidy_polynomial(rate, atoms, deadline), tidy_polynomial(by_coordinate, atoms, deadline)


class _PlainLagrangian:
    """L with q(t), q̇(t) written as plain symbols, differentiated term by term.

    sympy differentiates by q̇(t) or q(t) by substituting a dummy, and d/dt builds Derivative
    objects with assumption queries at every step; in plain symbols the same derivatives cost a
    fraction (a 10-link pendulum: 15 s of a profile go to Derivative objects), and each term is
    differentiated only by the coordinates it holds. d/dt f = Σ ∂f/∂q_j q̇_j + ∂f/∂q̇_j q̈_j + ∂f/∂t.
    """

    def __init__(self, L: sp.Expr, q: list, qd: list, t: sp.Symbol, Q: tuple, U: tuple, A: tuple):
        self.L, self.t, self.Q, self.U, self.A = L, t, Q, U, A
        self.coordinate_of = {s: i for i, s in enumerate(Q)}
        self.velocity_of = {s: i for i, s in enumerate(U)}
        self.forward_velocity = dict(zip(qd, U))
        self.forward_position = dict(zip(q, Q))
        self.back_map = {**dict(zip(Q, q)), **dict(zip(U, qd)), **{a: x.diff(t, 2) for a, x in zip(A, q)}}
        self.q = set(q)

    @classmethod
    def of(cls, L: sp.Expr, q: list, qd: list, t: sp.Symbol) -> _PlainLagrangian | None:
        """The plain form of L, or None when L holds anything else of t than q(t), q̇(t) and t itself
        (then the derivatives are taken as before)."""
        if not isinstance(L, sp.Expr):
            return None
        Q = tuple(sp.Dummy(f"q{i}") for i in range(len(q)))
        U = tuple(sp.Dummy(f"u{i}") for i in range(len(q)))
        A = tuple(sp.Dummy(f"a{i}") for i in range(len(q)))
        plain = L.xreplace(dict(zip(qd, U))).xreplace(dict(zip(q, Q)))
        if plain.has(sp.Derivative, sp.Subs) or plain.atoms(AppliedUndef):
            return None
        return cls(plain, q, qd, t, Q, U, A)

    def forward(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` of q(t), q̇(t) in the plain symbols."""
        out = expr.xreplace(self.forward_velocity).xreplace(self.forward_position)
        if out.has(sp.Derivative, sp.Subs) or out.atoms(AppliedUndef):
            raise _NotPlain
        return out

    def _by(self, expr: sp.Expr, symbol: sp.Symbol) -> sp.Expr:
        return sp.Add(*[term_derivative(term, symbol) for term in sp.Add.make_args(expr) if term.has(symbol)])

    def by_velocity(self, i: int) -> sp.Expr:
        """∂L/∂q̇_i in plain symbols."""
        return self._by(self.L, self.U[i])

    def by_coordinate(self, i: int) -> sp.Expr:
        """∂L/∂q_i in plain symbols."""
        return self._by(self.L, self.Q[i])

    def rate(self, expr: sp.Expr) -> sp.Expr:
        """d/dt of ``expr`` (plain symbols; q̈ as the acceleration symbols)."""
        parts = []
        for term in sp.Add.make_args(expr):
            for symbol in term.free_symbols:
                if symbol in self.coordinate_of:
                    parts.append(term_derivative(term, symbol) * self.U[self.coordinate_of[symbol]])
                elif symbol in self.velocity_of:
                    parts.append(term_derivative(term, symbol) * self.A[self.velocity_of[symbol]])
                elif symbol == self.t:
                    parts.append(term_derivative(term, symbol))
        return sp.Add(*parts)

    def back(self, expr: sp.Expr) -> sp.Expr:
        """``expr`` in q(t), q̇(t), q̈(t) again; a derivative sympy could not take in plain symbols
        (an unevaluated Derivative or Subs of a symbol) is taken again in q(t)."""
        out = expr.xreplace(self.back_map)
        if out.has(sp.Subs) or any(d.expr not in self.q for d in out.atoms(sp.Derivative)):
            raise _NotPlain
        return out


class _NotPlain(Exception):
    """A derivative in plain symbols left something unevaluated."""
