"""Derivatives of sympy expressions the way sympy's ``diff`` takes them, without its generic machinery.

A 10-link pendulum's potential, gradient and Lagrange's equations are thousands of small derivatives;
``Derivative.__new__``'s checks and assumption queries cost more than the rules themselves.
"""

from __future__ import annotations

from typing import Any

import sympy as sp


def sparse_derivatives(expr: Any, index: dict) -> dict[int, Any]:
    """{i: ∂expr/∂q_i} for the coordinates (``index``: symbol → i) that appear in ``expr``.

    Each term of the sum is differentiated only by the coordinates it contains: the same sums
    ``expr.diff(q_i)`` gives (sympy differentiates an Add term by term), at a cost that grows with the
    number of terms times the coordinates each holds instead of the terms times all coordinates.

    >>> x, y = sp.symbols("x y")
    >>> sparse_derivatives(x**2 + x*y + 3, {x: 0, y: 1})
    {0: 2*x + y, 1: x}
    """
    if not hasattr(expr, "free_symbols"):
        return {}
    parts: dict[int, list] = {}
    for term in sp.Add.make_args(expr):
        free = term.free_symbols
        finite = is_finite_term(term)
        for symbol in free:
            i = index.get(symbol)
            if i is not None:
                parts.setdefault(i, []).append(derivative(term, symbol, {}, finite))
    out = {i: sp.Add(*terms) for i, terms in sorted(parts.items())}
    return {i: d for i, d in out.items() if d != 0}


def is_finite_term(term: Any) -> bool:
    """Whether no factor of ``term`` can be infinite: then a factor free of the variable makes its
    Leibniz term 0 (sympy's Mul only asks whether another factor is infinite)."""
    return all(x.is_finite for x in term.free_symbols) and not term.has(sp.oo, -sp.oo, sp.zoo, sp.nan)


def term_derivative(term: Any, s: Any) -> Any:
    """``term.diff(s)`` by :func:`derivative`, the same expression."""
    return derivative(term, s, {}, is_finite_term(term))


def derivative(expr: Any, s: Any, memo: dict | None = None, finite: bool = False) -> Any:
    """``expr.diff(s)``, the same expression, without sympy's generic machinery (``Derivative.__new__``'s
    checks and its final ``is_zero`` query cost ~2 ms a term): sympy's own rules for Add, Mul, Pow and
    sin/cos, applied in its order through the same constructors; anything else goes to ``diff``. With
    ``finite`` (no factor can be infinite) the products with a zero factor are left out of the sums."""
    if memo is None:
        memo = {}
    if s not in expr.free_symbols:
        return sp.S.Zero
    if expr == s:
        return sp.S.One
    done = memo.get(expr)
    if done is not None:
        return done
    if isinstance(expr, sp.Add):
        out = sp.Add(*[derivative(a, s, memo, finite) for a in expr.args])
    elif isinstance(expr, sp.Mul):
        # Mul._eval_derivative_n_times with n = 1: Leibniz, factor by factor in order
        args = expr.args
        terms = []
        for i, factor in enumerate(args):
            d = derivative(factor, s, memo, finite)
            if d is sp.S.Zero and finite:
                continue
            terms.append(sp.Mul(*[d if j == i else a for j, a in enumerate(args)]))
        out = sp.Add(*terms)
    elif isinstance(expr, sp.Pow) and expr.exp.is_Number:
        # Pow._eval_derivative with a constant exponent: the 0*log(base) term vanishes
        out = expr * (derivative(expr.base, s, memo, finite) * expr.exp / expr.base)
    elif isinstance(expr, (sp.sin, sp.cos)):
        da = derivative(expr.args[0], s, memo, finite)
        out = sp.S.Zero if da.is_zero else sp.Add(expr.fdiff(1) * da)
    else:
        out = expr.diff(s)
    memo[expr] = out
    return out
