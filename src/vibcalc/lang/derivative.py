"""d/dt of a position as sympy's ``diff`` writes it, node by node and without its per-node machinery."""

from __future__ import annotations

import sympy as sp

from vibcalc.lang.evaluate import TIME


def time_derivative(expr, t=TIME):
    """d/dt of a position made of sums, products, whole and other powers, sines and cosines of coordinates
    q(t), symbols and numbers: sympy's ``diff`` term for term (the same tree: each node's rule as sympy's
    ``_eval_derivative`` writes it, the product's as ``Mul._eval_derivative_n_times``), without sympy's
    per-node ``Derivative`` machinery (free symbols and a ``replace`` of the whole result at every node,
    which make a bicycle's front wheel centre cost 0.3 s). Any other node is given to sympy's ``diff``.

    >>> x = sp.Function("x")(TIME)
    >>> time_derivative(sp.Symbol("r") * sp.sin(x) ** 2)
    2*r*sin(x(t))*cos(x(t))*Derivative(x(t), t)
    """
    moving: dict = {}  # node -> whether t is among its free symbols
    done: dict = {}  # node -> its derivative (a pure function of the node)

    def has_t(e) -> bool:
        if e in moving:
            return moving[e]
        if e.is_Number:
            found = False
        elif e.is_Symbol:
            found = e == t
        elif isinstance(e, (sp.Add, sp.Mul, sp.Pow, sp.sin, sp.cos, sp.core.function.AppliedUndef)):
            found = any(has_t(a) for a in e.args)
        else:
            found = t in e.free_symbols
        moving[e] = found
        return found

    def d(e):
        if e in done:
            return done[e]
        if not has_t(e):
            result = sp.S.Zero  # Derivative's quick exit
        elif isinstance(e, sp.Add):  # Add._eval_derivative
            result = e.func(*[d(a) for a in e.args])
        elif isinstance(e, sp.Mul):  # Mul._eval_derivative_n_times, n = 1: the general Leibniz rule
            terms = []
            for kvals, c in multinomial_coefficients_iterator(len(e.args), 1):
                p = sp.Mul(*[d(arg) if k else arg for k, arg in zip(kvals, e.args)])
                terms.append(c * p)
            result = sp.Add(*terms)
        elif isinstance(e, sp.Pow):  # Pow._eval_derivative
            dbase, dexp = d(e.base), d(e.exp)
            result = e * (dexp * sp.log(e.base) + dbase * e.exp / e.base)
        elif isinstance(e, (sp.sin, sp.cos)):  # Function._eval_derivative, one argument
            da = d(e.args[0])
            result = sp.Add(*([] if da.is_zero else [e.fdiff(1) * da]))
        else:
            result = e.diff(t)  # a coordinate q(t) (its Derivative), t itself, any other node
        done[e] = result
        return result

    from sympy.ntheory.multinomial import multinomial_coefficients_iterator

    if not isinstance(expr, sp.Basic):  # a plain 0 or 1.5 among a position's components (never user text)
        expr = sp.Integer(expr) if isinstance(expr, int) else sp.Float(expr)
    return d(expr)
