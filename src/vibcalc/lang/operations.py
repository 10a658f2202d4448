"""sympy's ``count_ops`` number, counted without making sympy symbols for the operations (the size limits of
the working's simplifications and of the rolling rows' tidy)."""

from __future__ import annotations

from typing import Any

import sympy as sp


def count_operations(expr: Any, above: int | None = None) -> int:
    """``sympy.count_ops(expr)``, the same number, without its symbols: sympy's walk over ``expr``, step for
    step, adds up each operation's count where sympy makes a symbol for it (``ADD``, ``SIN``, ``2*MUL``) and then
    adds those up as a sympy sum (a 20-link pendulum's coefficients: half of count_ops' time). Anything but
    an expression (a relation, a matrix, a list) is sympy's own count. With ``above``, the walk stops once the
    count passes it (the count only grows): a number over ``above`` then, not the whole count (whether a
    bicycle's 2,499-operation row is over 400).

    >>> x, y = sp.symbols("x y")
    >>> count_operations(sp.sin(x) - 2 * y / 3), sp.count_ops(sp.sin(x) - 2 * y / 3)
    (4, 4)
    >>> count_operations(sp.sin(x) - 2 * y / 3, above=2) > 2
    True
    """
    from sympy.core.function import _coeff_isneg
    from sympy.core.operations import LatticeOp
    from sympy.simplify.radsimp import fraction

    if not isinstance(expr, sp.Expr) or expr.is_Relational:
        return int(sp.count_ops(expr))
    one, exp1, minus_one = sp.S.One, sp.S.Exp1, sp.S.NegativeOne
    counted = (sp.Derivative, sp.Integral, sp.Sum)
    total = 0
    args = [expr]
    while args:  # sympy's count_ops, with 1 where it appends a symbol (SUB − ADD: 0)
        if above is not None and total > above:
            break
        a = args.pop()
        if a.is_Rational:
            if a is not one:
                total += (a.p < 0) + (a.q != 1)
                continue
        elif a.is_Mul or a.is_MatMul:
            if _coeff_isneg(a):
                total += 1
                a = a.as_two_terms()[1] if a.args[0] is minus_one else -a
            n, d = fraction(a)
            if n.is_Integer:
                total += 1 + bool(n < 0)
                args.append(d)
                continue
            if d is not one:
                if not d.is_Integer:
                    args.append(d)
                total += 1
                args.append(n)
                continue
        elif a.is_Add or a.is_MatAdd:
            terms = list(a.args)
            negative = 0
            for i, term in enumerate(terms):
                if _coeff_isneg(term):
                    negative += 1
                    args.append(-term)
                else:
                    args.append(term)
                total += i > 0
            total += negative == len(terms)
            continue
        if a.is_Pow and a.exp is minus_one:
            total += 1
            args.append(a.base)
            continue
        if a == exp1:
            total += 1
            continue
        if a.is_Pow and a.base == exp1:
            total += 1
            args.append(a.exp)
            continue
        if a.is_Mul or isinstance(a, LatticeOp):
            total += len(a.args) - 1
        elif a.args and (a.is_Pow or a.is_Function or isinstance(a, counted)):
            total += 1
        if not a.is_Symbol:
            args.extend(a.args)
    return total
