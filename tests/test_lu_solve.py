"""analysis.linear.lu.lu_solve: sympy's LUsolve step for step, without importing sympy.combinatorics."""

from __future__ import annotations

import random
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from vibcalc.analysis.linear.lu import lu_solve


def _pivoting(n: int, seed: int) -> sp.Matrix:
    """An invertible integer matrix whose LU decomposition needs row swaps (zeros on the diagonal)."""
    rng = random.Random(seed)
    while True:
        A = sp.Matrix(n, n, lambda i, j: 0 if i == j else rng.randint(-5, 5))
        if A.det() != 0:
            return A


@pytest.mark.parametrize("n", [1, 2, 3, 5, 7])
def test_same_as_sympys_lu_solve_and_as_numpys_solve(n):
    for seed in range(4):
        A = _pivoting(n, seed) if n > 1 else sp.Matrix([[3]])
        b = sp.Matrix(n, 2, lambda i, j: sp.Rational(i + 1, j + 2))
        ours = lu_solve(A, b)
        assert ours == A.LUsolve(b)  # the same expressions, entry for entry
        # the independent truth: numpy's LAPACK solve of the same numbers
        numbers = np.linalg.solve(np.array(A.tolist(), dtype=float), np.array(b.tolist(), dtype=float))
        assert np.allclose(np.array(ours.tolist(), dtype=float), numbers, rtol=1e-12, atol=1e-12)


def test_symbolic_entries_are_the_same_expressions():
    k, c, m = sp.symbols("k c m", positive=True)
    A = sp.Matrix([[0, k, 1], [k, 2 * k, -k], [c, 0, m]])
    b = sp.Matrix([1, m * 9.81, -c])
    assert lu_solve(A, b) == A.LUsolve(b)
    assert sp.simplify(A * lu_solve(A, b) - b) == sp.zeros(3, 1)


def test_a_singular_matrix_is_refused_as_by_sympy():
    A = sp.Matrix([[1, 2], [2, 4]])
    b = sp.Matrix([1, 1])
    with pytest.raises(sp.matrices.exceptions.NonInvertibleMatrixError):
        A.LUsolve(b)
    with pytest.raises(sp.matrices.exceptions.NonInvertibleMatrixError):
        lu_solve(A, b)


def test_it_does_not_import_sympy_combinatorics():
    code = (
        "import sys, sympy as sp\n"
        "from vibcalc.analysis.linear.lu import lu_solve\n"
        "lu_solve(sp.Matrix([[0, 2], [3, 0]]), sp.Matrix([4, 6]))\n"
        "print('sympy.combinatorics' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.stdout.strip() == "False", done.stderr
