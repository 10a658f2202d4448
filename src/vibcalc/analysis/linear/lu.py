"""An exact linear solve, ``A.LUsolve(rhs)`` step for step, without importing ``sympy.combinatorics``."""

from __future__ import annotations

import sympy as sp


def lu_solve(A: sp.Matrix, rhs: sp.Matrix) -> sp.Matrix:
    """``A.LUsolve(rhs)``, step for step, without ``sympy.combinatorics``.

    sympy's ``LUsolve`` applies the decomposition's row swaps to ``rhs`` through ``Matrix.permute_rows``,
    which imports ``sympy.combinatorics`` (≈ 20 ms, the only use of it in a 1-DOF run) to build a
    ``Permutation``; here the same swaps are applied one after the other, the same row exchanges, so the
    result is the same expression for expression (``tests/test_lu_solve.py``).

    >>> lu_solve(sp.Matrix([[0, 2], [3, 0]]), sp.Matrix([4, 6])).T
    Matrix([[2, 2]])
    """
    from sympy.matrices.exceptions import NonInvertibleMatrixError, ShapeError
    from sympy.matrices.utilities import _get_intermediate_simp, _iszero

    if rhs.rows != A.rows:
        raise ShapeError("``M`` and ``rhs`` must have the same number of rows.")
    m, n = A.rows, A.cols
    if m < n:
        raise NotImplementedError("Underdetermined systems not supported.")
    try:
        LU, swaps = A.LUdecomposition_Simple(iszerofunc=_iszero, rankcheck=True)
    except ValueError:
        raise NonInvertibleMatrixError("Matrix det == 0; not invertible.") from None
    dps = _get_intermediate_simp()
    b = rhs.as_mutable()
    for i, j in swaps:
        b.row_swap(i, j)
    for i in range(m):  # forward substitution, all diagonal entries scaled to 1
        for j in range(min(i, n)):
            scale = LU[i, j]
            b.zip_row_op(i, j, lambda x, y, scale=scale: dps(x - scale * y))
    if m > n:  # an overdetermined system: consistent or refused
        for i in range(n, m):
            for j in range(b.cols):
                if not _iszero(b[i, j]):
                    raise ValueError("The system is inconsistent.")
        b = b[0:n, :]
    for i in range(n - 1, -1, -1):  # backward substitution
        for j in range(i + 1, n):
            scale = LU[i, j]
            b.zip_row_op(i, j, lambda x, y, scale=scale: dps(x - scale * y))
        scale = LU[i, i]
        b.row_op(i, lambda x, _, scale=scale: dps(scale**-1 * x))
    return rhs.__class__(b)
