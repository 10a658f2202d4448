"""Symbolic steps within the run's :class:`~vibcalc.runtime.deadline.Limits`: the measure (``sympy.count_ops``)
and the attempts that apply it to a simplification and to a matrix step. What a step is given decides
whether it is tried, never how long it takes, so the answers are the same on any machine."""

from __future__ import annotations

from typing import Any

import sympy as sp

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
    """``deadline.attempt(fn, expr)`` when ``expr`` is within ``Limits.simplify_ops`` (else not tried)."""
    return deadline.attempt_within(ops(expr), deadline.limits.simplify_ops, fn, expr)
