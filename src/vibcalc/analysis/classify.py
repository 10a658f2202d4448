"""Stability of an equilibrium: stable, unstable, neutral, conditional (on the parameters) or singular.

In numbers, from the real parts of the eigenvalues of M⁻¹K on the constraints'
tangent space, zero judged against the stiffest equilibrium of the problem; in
symbols, from the leading principal minors of K (Sylvester), with the condition
for stability written as a textbook does. An equilibrium where M is singular is
a coordinate singularity (r = 0 of polar coordinates).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.analysis import support as su
from vibcalc.analysis.linearize import PointMatrices
from vibcalc.analysis.static_problem import Equilibrium, _Context


def _eigenvalues(ctx: _Context, at: PointMatrices) -> Any:
    """The real parts of the eigenvalues of M⁻¹K on the tangent space, in numbers (None with free symbols)."""
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if K.xreplace(values).free_symbols | M.xreplace(values).free_symbols:
        return None
    import numpy as np

    Kn = su.to_numpy(K, values)
    Mn = su.to_numpy(M, values)
    if not len(Kn):
        return np.array([])
    if not (np.all(np.isfinite(Kn)) and np.all(np.isfinite(Mn))):
        return None
    try:
        if np.linalg.cond(Mn) > 1e12:  # a massless coordinate: V alone decides (analysis.condense)
            raise np.linalg.LinAlgError
        return np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real
    except np.linalg.LinAlgError:
        return np.linalg.eigvalsh((Kn + Kn.T) / 2)


def _classify(ctx: _Context, eq: Equilibrium, at: PointMatrices, lam: Any, scale: float) -> Equilibrium:
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if _singular_mass(ctx, M):
        return replace(eq, stability="singular", numeric=_numbers(eq, values))
    if lam is not None:
        import numpy as np

        # a root found by numbers is accurate to ~√ε where it is degenerate: zero is wider there
        zero = (1e-6 if eq.how == "numeric" else 1e-9) * scale
        if np.any(lam < -zero):
            stability = "unstable"
        elif np.any(np.abs(lam) <= zero):
            stability = "neutral"
        else:
            stability = "stable"
        numeric = {
            str(q): float(v.xreplace(values)) for q, v in eq.values.items() if not v.xreplace(values).free_symbols
        }
        return replace(eq, stability=stability, numeric=numeric)
    share = ctx.deadline.shares.simplify
    signs = []
    minors = []
    for k in range(1, K.shape[0] + 1):
        minor, ok = ctx.deadline.attempt(K[:k, :k].det, share=share)
        minors.append(minor if ok else None)
        simplified, ok = ctx.simplify(minor) if ok else (None, False)
        signs.append(simplified.is_positive if ok and simplified is not None else None)

    def last_simplified() -> Any:
        if not minors or minors[-1] is None:
            return None
        value, ok = ctx.simplify(minors[-1])
        return value if ok else None

    def negative_diagonal() -> bool:
        for i in range(K.shape[0]):
            value, ok = ctx.simplify(K[i, i])
            if ok and value.is_negative:
                return True
        return False

    condition = None
    if all(s is True for s in signs):
        stability = "stable"
    elif minors and ((last := last_simplified()) is not None and last.is_negative or negative_diagonal()):
        stability = "unstable"
    elif minors and last is not None and last == 0:
        stability = "neutral"
    elif M.is_diagonal() and all(m_.is_nonnegative for m_ in M.diagonal()) and None not in minors:
        # Sylvester: stable exactly when every leading minor of K is positive
        condition = _positive(ctx, [mi for mi, sign in zip(minors, signs) if sign is not True])
        stability = "conditional" if condition is not None else "unknown"
    else:
        stability = "unknown"
    return replace(eq, stability=stability, condition=condition)


def _positive(ctx: _Context, exprs: list) -> Any:
    """``e > 0`` for each expression, written as a textbook does (k > m Ω², not k − m Ω² > 0)."""
    relations = []
    for e in exprs:
        e, ok = ctx.simplify(sp.factor(e))
        if not ok:
            return None
        # drop factors known positive (m, R², ...)
        kept = [f for f in sp.Mul.make_args(e) if not f.is_positive]
        e = sp.Mul(*kept)
        if e.is_number:
            return None
        e = sp.expand(e)
        terms = sp.Add.make_args(e)
        positive = sp.Add(*[t for t in terms if not t.could_extract_minus_sign()])
        negative = sp.Add(*[-t for t in terms if t.could_extract_minus_sign()])
        relations.append(sp.StrictGreaterThan(positive, negative, evaluate=False))
    if not relations:
        return None
    return relations[0] if len(relations) == 1 else sp.And(*relations, evaluate=False)


def _numbers(eq: Equilibrium, values: dict) -> dict:
    return {str(q): float(v.xreplace(values)) for q, v in eq.values.items() if not v.xreplace(values).free_symbols}


def _singular_mass(ctx: _Context, M: sp.Matrix) -> bool:
    """Whether M is singular at the equilibrium (a coordinate singularity: r = 0 of polar coordinates)."""
    if M.shape[0] == 0:
        return False
    values = ctx.forms.values
    numeric = M.xreplace(values)
    if not numeric.free_symbols:
        import numpy as np

        Mn = su.to_numpy(M, values)
        if not np.all(np.isfinite(Mn)):
            return False
        scale = float(np.max(np.abs(Mn))) if Mn.size else 0.0
        if scale == 0.0:
            return True
        return bool(np.linalg.matrix_rank(Mn / scale, tol=1e-12) < Mn.shape[0])
    det, ok = ctx.deadline.attempt(M.det, share=ctx.deadline.shares.simplify)
    if not ok:
        return False
    det, ok = ctx.simplify(det)
    return bool(ok and det == 0)
