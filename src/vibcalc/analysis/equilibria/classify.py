"""Stability of an equilibrium: stable, unstable, neutral, conditional (on the parameters) or singular.

In numbers, from the real parts of the eigenvalues of M⁻¹K on the constraints'
tangent space, zero judged against the stiffest equilibrium of the problem; in
symbols, from the leading principal minors of K (Sylvester), with the condition
for stability written as a textbook does. An equilibrium where M is singular
because a part carries no inertia takes the word of the limit of a vanishing
mass there (K alone decides: :func:`~vibcalc.analysis.linear.condense.massless_limit`);
at a coordinate singularity (r = 0 of polar coordinates) it is "singular".
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.problem import Equilibrium, EquilibriumContext
from vibcalc.analysis.linear.condense import massless_limit, model_geometry
from vibcalc.analysis.linear.linearize import PointMatrices
from vibcalc.analysis.rational import is_rational, nonzero_rational_function
from vibcalc.analysis.signs import real_roots_positive
from vibcalc.analysis.stacked import point_function
from vibcalc.numeric.eigen import BANDED_FROM, banded_eigh


def tangent_eigenvalues(ctx: EquilibriumContext, at: PointMatrices) -> Any:
    """The real parts of the eigenvalues of M⁻¹K on the tangent space, in numbers (None with free symbols)."""
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if any(not is_rational(X) and X.xreplace(values).free_symbols for X in (K, M)):
        return None
    import numpy as np

    Kn = su.to_numpy(K, values)
    Mn = su.to_numpy(M, values)
    if not len(Kn):
        return np.array([])
    if not (np.all(np.isfinite(Kn)) and np.all(np.isfinite(Mn))):
        return None
    banded = _banded_spectrum(Kn, Mn)
    if banded is not None:
        return banded
    try:
        if np.linalg.cond(Mn) > 1e12:  # a massless coordinate: V alone decides (analysis.condense)
            raise np.linalg.LinAlgError
        return np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real
    except np.linalg.LinAlgError:
        return np.linalg.eigvalsh((Kn + Kn.T) / 2)


def _diagonal(Mn: Any) -> Any:
    """The diagonal of a big diagonal M (:data:`~vibcalc.numeric.eigen.BANDED_FROM` coordinates or
    more, a chain of point masses), else None."""
    import numpy as np

    if Mn.shape[0] < BANDED_FROM or np.count_nonzero(Mn - np.diag(np.diag(Mn))):
        return None
    return np.diag(Mn)


def _banded_spectrum(Kn: Any, Mn: Any) -> Any:
    """The eigenvalues of M⁻¹K for a big diagonal M > 0 and a symmetric banded K (a chain), from LAPACK's
    banded solver; None where :func:`tangent_eigenvalues`' dense solve is needed.

    M⁻¹K is similar to D^(-1/2) K D^(-1/2), symmetric with K's band: its eigenvalues are M⁻¹K's (real),
    without the dense O(n³) nonsymmetric solve (1.9 s of a 1000-mass chain's run). Only where the dense
    path would solve too: cond(M) = max d / min d ≤ 1e12 (the singular values of a diagonal matrix are
    |d|), else V alone decides there.
    """
    import numpy as np

    d = _diagonal(Mn)
    if d is None or np.min(d) <= 0 or float(np.max(d)) > 1e12 * float(np.min(d)) or not np.array_equal(Kn, Kn.T):
        return None
    banded = banded_eigh(Kn, Mn, values_only=True)
    return None if banded is None else banded[0]


def classify_equilibrium(
    ctx: EquilibriumContext, eq: Equilibrium, at: PointMatrices, lam: Any, scale: float
) -> Equilibrium:
    """``eq`` with its stability from M and K at ``at`` (``lam``: their eigenvalues, when known in numbers)."""
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if singular_mass(ctx, M):
        forms, mech = ctx.forms, ctx.mech
        point = {**eq.values, **eq.multipliers}
        word = massless_limit(
            forms, point, M, K, at.tangent_basis, values, lambda: model_geometry(mech, forms), ctx.deadline
        )
        return replace(eq, stability=word or "singular", numeric=numeric_values(eq, values))
    if lam is not None:
        return replace(eq, stability=_from_eigenvalues(eq, lam, scale), numeric=numeric_values(eq, values))
    signs = []
    minors = []
    existence: list = []  # the B > 0 of a minor positive once its √B is (where the equilibrium exists)
    for k in range(1, K.shape[0] + 1):
        minor, ok = lim.attempt_on_matrix(ctx.deadline, K[:k, :k], K[:k, :k].det)
        minors.append(minor if ok else None)
        simplified, ok = ctx.simplify(minor) if ok else (None, False)
        sign = simplified.is_positive if ok and simplified is not None else None
        if sign is None and ok and simplified is not None:
            rooted, bases = real_roots_positive(simplified)
            if bases and rooted.is_positive:
                sign = True
                existence.extend(b for b in bases if b not in existence)
        signs.append(sign)

    def last_simplified() -> Any:
        if not minors or minors[-1] is None:
            return None
        value, ok = ctx.simplify(minors[-1])
        return value if ok else None

    def negative(value: Any) -> bool:
        # √B of a real equilibrium's K is real: B ≥ 0 there (π − asin(M0/(m g l)) has −m g l √(1 − …))
        return bool(value.is_negative or real_roots_positive(value)[0].is_negative)

    def negative_diagonal() -> bool:
        for i in range(K.shape[0]):
            value, ok = ctx.simplify(K[i, i])
            if ok and negative(value):
                return True
        return False

    condition = None
    if all(s is True for s in signs) and not existence:
        stability = "stable"
    elif all(s is True for s in signs):  # stable wherever the equilibrium exists: say where that is
        condition = positive_conditions(ctx, existence)
        stability = "conditional" if condition is not None else "stable"
    elif minors and ((last := last_simplified()) is not None and negative(last) or negative_diagonal()):
        stability = "unstable"
    elif minors and last is not None and last == 0:
        stability = "neutral"
    elif M.is_diagonal() and all(m_.is_nonnegative for m_ in M.diagonal()) and None not in minors:
        # Sylvester: stable exactly when every leading minor of K is positive
        unproven = [mi for mi, sign in zip(minors, signs) if sign is not True]
        condition = positive_conditions(ctx, unproven + existence)
        stability = "conditional" if condition is not None else "unknown"
    else:
        stability = "unknown"
    return replace(eq, stability=stability, condition=condition)


def _from_eigenvalues(eq: Equilibrium, lam: Any, scale: float) -> str:
    """Stable, unstable or neutral from the real parts of the eigenvalues of M⁻¹K (zero relative to ``scale``)."""
    import numpy as np

    # a root found by numbers is accurate to ~√ε where it is degenerate: zero is wider there
    zero = (1e-6 if eq.how == "numeric" else 1e-9) * scale
    if np.any(lam < -zero):
        return "unstable"
    if np.any(np.abs(lam) <= zero):
        return "neutral"
    return "stable"


def positive_conditions(ctx: EquilibriumContext, exprs: list) -> Any:
    """``e > 0`` for each expression, written as a textbook does (k > m Ω², not k − m Ω² > 0)."""
    relations = []
    for e in exprs:
        relation = su.positive_relation(e, ctx.simplify)
        if relation is None or isinstance(relation, bool):
            return None
        relations.append(relation)
    if not relations:
        return None
    return relations[0] if len(relations) == 1 else sp.And(*relations, evaluate=False)


def numeric_values(eq: Equilibrium, values: dict) -> dict:
    """The coordinates of ``eq`` that are numbers at ``values``, as floats by name."""
    valued: dict = {}  # each distinct value once (a pendulum's 320 coordinates hold 0 and π)
    for v in eq.values.values():
        if v not in valued:
            valued[v] = v.xreplace(values)
    # a plain Symbol prints as its name: str() of each (the printer) costs more than the rest
    return {
        q.name if type(q) is sp.Symbol else str(q): float(valued[v])
        for q, v in eq.values.items()
        if not valued[v].free_symbols
    }


def singular_mass(ctx: EquilibriumContext, M: sp.Matrix) -> bool:
    """Whether M is singular at the equilibrium (a coordinate singularity: r = 0 of polar coordinates)."""
    if M.shape[0] == 0:
        return False
    values = ctx.forms.values
    # whether every entry is a number with the values (asked of the nonzero entries, not of a rebuilt n × n matrix)
    if is_rational(M) or not any(
        getattr(e.xreplace(values), "free_symbols", ()) for e in M.todok().values() if not e.is_Number
    ):
        import numpy as np

        Mn = su.to_numpy(M, values)
        if not np.all(np.isfinite(Mn)):
            return False
        scale = float(np.max(np.abs(Mn))) if Mn.size else 0.0
        if scale == 0.0:
            return True
        d = _diagonal(Mn)
        if d is not None:  # the singular values of a diagonal matrix are |d|: its rank without an SVD
            return bool(np.count_nonzero(np.abs(d / scale) > 1e-12) < Mn.shape[0])
        return bool(np.linalg.matrix_rank(Mn / scale, tol=1e-12) < Mn.shape[0])
    det, ok = lim.attempt_on_matrix(ctx.deadline, M, M.det)
    return bool(ok) and simplifies_to_zero(det, ctx.simplify)


def simplifies_to_zero(det: sp.Expr, simplify: Any) -> bool:
    """Whether ``simplify`` (an outcome's value and ok) makes ``det`` 0. A rational function of symbols
    that is a nonzero number at a point is not identically 0, and a simplification keeps its value: not
    asked of it (a spring pendulum's det M = m²(l0 + gm/k)²).

    >>> m, k = sp.symbols("m k", positive=True)
    >>> simplifies_to_zero(m**2 * (1 + k / m) ** 2, lambda e: (sp.simplify(e), True))
    False
    """
    if nonzero_rational_function(det):
        return False
    value, ok = simplify(det)
    return bool(ok and value == 0)


# ---- many equilibria in numbers -------------------------------------------------------------------


class PointNumbers:
    """M, K and the constraints' Jacobian in floats at any point of a problem whose parameters all have values.

    Every distinct nonzero entry is generated once, by one stacked program (an N-link pendulum's mass matrix
    has N³/3 contributions but 2N distinct Jacobian entries); each equilibrium then costs a numpy evaluation,
    not the exact rational matrices of :func:`~vibcalc.analysis.linear.linearize.matrices_at`. Used to classify
    the equilibria that are not analysed; the analysed one is classified from its exact matrices.
    """

    def __init__(self, ctx: EquilibriumContext) -> None:
        from vibcalc.analysis.equilibria.newton import internal_symbols
        from vibcalc.analysis.forms import user_mass_entries
        from vibcalc.analysis.linear.linearize import circulatory_at, potential_stiffness_at

        forms = ctx.forms
        values = forms.values
        self.n = len(forms.q)
        unknowns = list(forms.q) + list(forms.lam)
        internal = internal_symbols(len(unknowns))
        renamed = dict(zip(unknowns, internal))
        self.usable = True
        index: dict = {}
        seen: dict = {}
        exprs: list = []
        known = set(internal)

        def slot(expr: Any) -> int:
            k = seen.get(expr)
            if k is not None:
                return k
            e = expr.xreplace(values).xreplace(renamed) if values else expr.xreplace(renamed)
            if e.free_symbols - known:
                self.usable = False  # time or a symbol without a value: the exact path decides
            k = index.get(e)
            if k is None:
                k = index[e] = len(exprs)
                exprs.append(e)
            seen[expr] = k
            return k

        # M = Σ w JᵀJ (+ ∂²T_user/∂q̇∂q̇): one row of J per component of each inertial part
        self.rows: list[tuple[int, list[tuple[int, int]]]] = []
        for (weight, _), jacobian in zip(forms.inertial, forms.jacobians):
            for row in jacobian:
                if row:
                    self.rows.append((slot(weight), [(i, slot(r)) for i, r in row.items()]))
        self.user = [(i, j, slot(entry)) for i, j, entry in user_mass_entries(forms)]
        K = potential_stiffness_at(forms, {}) + circulatory_at(forms, {})
        self.stiffness = [(i, j, slot(e)) for (i, j), e in K.todok().items() if e != 0]
        self.constraints = [
            (r, j, slot(g.diff(q)))
            for r, g in enumerate(forms.constraint_functions)
            for j, q in enumerate(forms.q)
            if g.has(q)
        ]
        self.m = len(forms.constraint_functions)
        # the stacked program wherever it can write the entries: they only classify (see point_function)
        self.evaluate = point_function(internal, [su.numeric_ready(e) for e in exprs]) if self.usable else None
        self.forms = forms
        self.numbers: dict = {}

    def _number(self, value: Any) -> float:
        # the equilibria share their few exact values (0, π, ±π/2): each is evaluated once
        number = self.numbers.get(value)
        if number is None:
            exact = value if isinstance(value, sp.Basic) else sp.Float(value)
            number = self.numbers[value] = float(sp.N(exact.xreplace(self.forms.values)))
        return number

    def _places(self) -> tuple:
        """J's rows, columns and their entries' slots, and each row's weight slot, as index arrays (made
        once: a 320-link pendulum's J has 51,000 entries, filled at each of its 32 equilibria)."""
        if not hasattr(self, "_indices"):
            import numpy as np

            rows = [k for k, (_, entries) in enumerate(self.rows) for _ in entries]
            columns = [i for _, entries in self.rows for i, _ in entries]
            slots = [e for _, entries in self.rows for _, e in entries]
            weights = [wk for wk, _ in self.rows]
            self._indices = tuple(np.array(a, dtype=np.intp) for a in (rows, columns, slots, weights))
        return self._indices

    def spectrum(self, eq: Equilibrium) -> tuple[bool, Any] | None:
        """(M singular, the real parts of the eigenvalues of M⁻¹K on the tangent space) at ``eq``;
        None where the numbers cannot decide (not finite, dependent constraints): the exact path does."""
        import numpy as np

        if self.evaluate is None:
            return None
        forms = self.forms
        try:
            u = [self._number(eq.values[q]) for q in forms.q]
            u += [self._number(eq.multipliers[l_]) for l_ in forms.lam]
        except (TypeError, ValueError, KeyError):
            return None
        with np.errstate(all="ignore"):
            x = np.asarray(self.evaluate(u), dtype=float).ravel()
        if not np.all(np.isfinite(x)):
            return None
        n = self.n
        rows, columns, slots, weights = self._places()
        J = np.zeros((len(self.rows), n))
        J[rows, columns] = x[slots]  # every (row, column) once: the same numbers as entry by entry
        w = x[weights] if len(weights) else np.zeros(0)
        M = J.T @ (w[:, None] * J)
        for i, j, e in self.user:
            M[i, j] += x[e]
        K = np.zeros((n, n))
        for i, j, e in self.stiffness:
            K[i, j] = x[e]
        if self.m:
            A = np.zeros((self.m, n))
            for r, j, e in self.constraints:
                A[r, j] = x[e]
            _, s, vt = np.linalg.svd(A)
            rank = int(np.sum(s > 1e-10 * max(1.0, float(s.max()) if s.size else 0.0)))
            if rank < self.m:
                return None  # the exact path says which constraints are dependent
            N = vt[rank:].T
            M, K = N.T @ M @ N, N.T @ K @ N
        if not len(K):
            return False, np.array([])
        scale = float(np.max(np.abs(M)))
        if scale == 0.0:
            return True, None
        if np.array_equal(M, M.T):  # the singular values of a symmetric M are |its eigenvalues|: one solve
            sizes = np.abs(np.linalg.eigvalsh(M / scale))
            if np.sum(sizes > 1e-12) < M.shape[0]:
                return True, None
            if np.array_equal(K, K.T) and float(sizes.max()) <= 1e12 * float(sizes.min()):
                try:  # M = LLᵀ: M⁻¹K has the eigenvalues of the symmetric L⁻¹KL⁻ᵀ
                    L = np.linalg.cholesky(M)
                    A = np.linalg.solve(L, np.linalg.solve(L, K).T)
                    return False, np.linalg.eigvalsh((A + A.T) / 2)
                except np.linalg.LinAlgError:
                    pass
        elif np.linalg.matrix_rank(M / scale, tol=1e-12) < M.shape[0]:
            return True, None
        try:
            if np.linalg.cond(M) > 1e12:  # a massless coordinate: V alone decides (analysis.condense)
                raise np.linalg.LinAlgError
            return False, np.linalg.eigvals(np.linalg.solve(M, K)).real
        except np.linalg.LinAlgError:
            return False, np.linalg.eigvalsh((K + K.T) / 2)


def classify_by_numbers(ctx: EquilibriumContext, eq: Equilibrium, lam: Any, scale: float) -> Equilibrium:
    """``eq`` classified from its spectrum in floats (see :class:`PointNumbers`); M is not singular there
    (where it is, the exact path decides)."""
    values = ctx.forms.values
    return replace(eq, stability=_from_eigenvalues(eq, lam, scale), numeric=numeric_values(eq, values))
