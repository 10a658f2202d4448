"""Matrices of rational numbers read without a sympy number per entry.

sympy holds a matrix whose entries are all integers or rationals over the domain ZZ or QQ, and every
``todok``, ``has``, ``xreplace`` or ``applyfunc`` of it converts each entry to a sympy number anew: a
320-link pendulum's exact M has 102,400 of them, and the stages that only ask whether it holds a symbol,
or want it in floats, walked it a dozen times. :func:`rational_rows` reads such a matrix's entries as
Python numbers once; anything else gets None and takes the general way.

Rational functions of symbols over Q (:func:`is_rational_function`) are shown nonzero by their value at one
fixed point (:func:`nonzero_rational_function`), without a simplification.
"""

from __future__ import annotations

from typing import Any


def rational_rows(matrix: Any) -> dict | None:
    """{i: {j: entry}} of the nonzero entries as Python integers or rationals, when sympy holds the matrix
    as one of rational numbers (its domain ZZ or QQ); else None.

    >>> import sympy as sp
    >>> rows = rational_rows(sp.Matrix([[2, 0], [0, sp.Rational(1, 3)]]))
    >>> {i: {j: str(x) for j, x in row.items()} for i, row in rows.items()}
    {0: {0: '2'}, 1: {1: '1/3'}}
    >>> rational_rows(sp.Matrix([[sp.Symbol("k")]])) is None
    True
    """
    if not is_rational(matrix):
        return None
    return dict(matrix._rep.to_sdm())  # sympy's DomainMatrix behind a Matrix (to_DM() would convert it)


def is_rational(matrix: Any) -> bool:
    """Whether every entry of ``matrix`` is a rational number, known without reading the entries (see
    :func:`rational_rows`); False means only that the general way must look."""
    domain = getattr(getattr(matrix, "_rep", None), "domain", None)
    return domain is not None and bool(domain.is_ZZ or domain.is_QQ)


def as_float(x: Any) -> float:
    """A Python integer or rational (ZZ's or QQ's element) rounded once to a float, as ``float`` of the
    sympy number rounds it (the correctly rounded quotient).

    >>> as_float(2), as_float(__import__("fractions").Fraction(1, 3))
    (2.0, 0.3333333333333333)
    """
    return float(x) if isinstance(x, int) else int(x.numerator) / int(x.denominator)


def rational_array(matrix: Any) -> Any:
    """``matrix`` in floats, each entry rounded once, when sympy holds it as one of rational numbers (see
    :func:`rational_rows`); else None.

    >>> import sympy as sp
    >>> rational_array(sp.Matrix([[2, 0], [0, sp.Rational(1, 3)]])).tolist()
    [[2.0, 0.0], [0.0, 0.3333333333333333]]
    """
    rows = rational_rows(matrix)
    if rows is None:
        return None
    import numpy as np

    integers = matrix._rep.domain.is_ZZ
    out = np.zeros(matrix.shape)
    for i, row in rows.items():
        entries = list(row.values())
        if integers and -_EXACT < min(entries) and max(entries) < _EXACT:
            out[i, list(row)] = entries  # integers below 2⁵³ become their floats exactly, in one numpy call
        else:
            out[i, list(row)] = [as_float(x) for x in entries]
    return out


_EXACT = 2**53  # every integer of smaller magnitude is a float exactly


def floats_exact(values: dict | None, *matrices: Any) -> bool:
    """Whether every entry of the sympy ``matrices`` with the values is a rational number that a float holds
    exactly (an integer below 2⁵³, a dyadic fraction): then their float arrays are the matrices themselves,
    with no rounding of the entries to bound. False wherever that is not sure (a symbol, a float, 1/10).

    >>> import sympy as sp
    >>> k = sp.Symbol("k")
    >>> floats_exact({k: 10**11}, sp.Matrix([[k, 0], [0, sp.Rational(1, 4)]]))
    True
    >>> floats_exact({k: sp.Rational(1, 10)}, sp.Matrix([[k]]))
    False
    """
    from fractions import Fraction

    import sympy as sp

    def exact(x: Fraction) -> bool:
        den = x.denominator
        return den & (den - 1) == 0 and abs(x.numerator) < _EXACT * den and Fraction(float(x)) == x

    for matrix in matrices:
        if (rows := rational_rows(matrix)) is not None:
            if not all(
                exact(Fraction(int(x.numerator), int(x.denominator))) for row in rows.values() for x in row.values()
            ):
                return False
            continue
        for e in matrix.todok().values():
            number = e if e.is_Number or not values else sp.Add(e.xreplace(values))
            if not number.is_Rational or not exact(Fraction(int(number.p), int(number.q))):
                return False
    return True


def is_rational_function(expr: Any) -> bool:
    """Whether ``expr`` is built from symbols and rational numbers by sums, products and integer powers
    alone: a rational function over Q (no √2, no sin, no float).

    >>> import sympy as sp
    >>> x = sp.Symbol("x"); is_rational_function(x**2 / 3 - 1 / x), is_rational_function(x + sp.sqrt(2))
    (True, False)
    """
    import sympy as sp

    return all(
        node.is_Symbol or node.is_Rational or node.is_Add or node.is_Mul or (node.is_Pow and node.exp.is_Integer)
        for node in sp.preorder_traversal(expr)
    )


def nonzero_rational_function(expr: Any) -> bool:
    """Whether a rational function of symbols is shown not to be identically 0: it is a nonzero rational
    number at one point fixed by the expression alone (its i-th symbol in sympy's sort order at
    pᵢ₊₁/pᵢ, p the primes 2, 3, 5, ...). False says only that it was not shown (a zero there, a pole, or
    no rational function).

    >>> import sympy as sp
    >>> m, k = sp.symbols("m k", positive=True)
    >>> nonzero_rational_function(m * (1 - k / m) + k), nonzero_rational_function(m * (1 - k / m) + k - m)
    (True, False)
    """
    import sympy as sp

    if not is_rational_function(expr):
        return False
    symbols = sorted(expr.free_symbols, key=sp.default_sort_key)
    point = {s: sp.Rational(sp.prime(i + 2), sp.prime(i + 1)) for i, s in enumerate(symbols)}
    value = expr.xreplace(point)
    return bool(value.is_Rational and value != 0)
