"""Symbolic steps within the run's :class:`~vibcalc.runtime.deadline.Limits`: the measure (``sympy.count_ops``)
and the attempts that apply it to a simplification and to a matrix step. What a step is given decides
whether it is tried, never how long it takes, so the answers are the same on any machine."""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.lang.left_as_is import plain_monomial
from vibcalc.runtime.deadline import Deadline, Outcome


def ops(*items: Any) -> int:
    """``sympy.count_ops`` of expressions, matrices and lists of them, all together: the measure of
    most :class:`~vibcalc.runtime.deadline.Limits`.

    >>> x = sp.Symbol("x"); ops(x + 1, sp.Matrix([x * 2, 3]))
    2
    """
    total = 0
    for item in items:
        if isinstance(item, (list, tuple, sp.MatrixBase)):
            total += ops(*item)
        elif isinstance(item, sp.Basic):
            total += int(sp.count_ops(item))
    return total


def attempt_on_matrix(deadline: Deadline, matrix: sp.MatrixBase, fn: Any, *args: Any, **kwargs: Any) -> Outcome:
    """``deadline.attempt(fn, ...)`` of a rank, nullspace, det, rref or LU solve of ``matrix``, when it is
    within ``Limits.matrix_ops`` operations and ``Limits.matrix_size`` rows (``numeric_matrix_size`` for
    numbers alone); else not tried."""
    limits = deadline.limits
    rows = limits.numeric_matrix_size if not matrix.free_symbols else limits.matrix_size
    size = ops(matrix) if max(matrix.shape, default=0) <= rows else limits.matrix_ops + 1
    return deadline.attempt_within(size, limits.matrix_ops, fn, *args, **kwargs)


def attempt_simplify(deadline: Deadline, expr: Any, fn: Any = sp.simplify) -> Outcome:
    """``deadline.attempt(fn, expr)`` when ``expr`` is within ``Limits.simplify_ops`` (else not tried).

    A simplification that finished is kept (:func:`remembered`, :func:`remember`) and given again for the same
    simplifier and expression within the limit: a simplifier is a function of its expression alone, and the
    stages ask for the same ones again (a Mathieu file's stiffness k(1 + ε cos Ωt) in each equilibrium test).
    ``sympy.simplify`` itself is :func:`plain_simplify`, the same result.

    >>> x = sp.Symbol("x"); attempt_simplify(Deadline(), sp.sin(x)**2 + sp.cos(x)**2)
    (1, True)
    """
    size = ops(expr)
    if size > deadline.limits.simplify_ops:
        return deadline.attempt_within(size, deadline.limits.simplify_ops, fn, expr)  # not tried: its reason
    key = simplified_key(fn, expr)
    if key is not None and key in SIMPLIFIED:
        return Outcome(SIMPLIFIED[key], True)
    outcome = deadline.attempt(plain_simplify if fn is sp.simplify else fn, expr)
    if outcome.ok and key is not None:
        remember(key, outcome.value)
    return outcome


def plain_simplify(expr: Any) -> Any:
    """``sympy.simplify(expr)``; a rational times symbols to integer powers (−g·m/R, 3a²m/2) is its own
    simplification (:func:`~vibcalc.lang.left_as_is.plain_monomial`), returned without simplify's 5-15 ms.

    >>> m, R = sp.symbols("m R"); plain_simplify(-3 * m / R), plain_simplify(m / (m * R + m))
    (-3*m/R, 1/(R + 1))
    """
    return expr if plain_monomial(expr) else sp.simplify(expr)


SIMPLIFIED: dict = {}  # (simplifier, expression) -> its result, for every simplification that finished
SIMPLIFIED_SIZE = 2048


def remember(key: tuple, value: Any) -> None:
    """Keep a finished simplification under ``key`` (:func:`simplified_key`), the oldest dropped past the size."""
    if len(SIMPLIFIED) >= SIMPLIFIED_SIZE:
        del SIMPLIFIED[next(iter(SIMPLIFIED))]
    SIMPLIFIED[key] = value


def simplified_key(fn: Any, expr: Any) -> tuple | None:
    """The memo's key: a named function itself; a lambda by its code, when it holds no values (no
    closure, no defaults); None (not kept) otherwise.

    >>> simplified_key(sp.simplify, sp.Symbol("x"))[1], simplified_key(sp.simplify, 3)
    (x, None)
    """
    if not isinstance(expr, sp.Basic):
        return None
    if getattr(fn, "__name__", "") != "<lambda>":
        return (fn, expr)
    if getattr(fn, "__closure__", None) is None and not getattr(fn, "__defaults__", None):
        return (fn.__code__, expr)
    return None
