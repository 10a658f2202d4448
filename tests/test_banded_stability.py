"""The stability check of a big chain from LAPACK's banded solver (issue 26): a diagonal M of 64
coordinates or more and a symmetric banded K give the eigenvalues of M⁻¹K without the dense
nonsymmetric solve, and the same ones. The truths: numpy's dense eigenvalues of M⁻¹K built by hand (what
the general path computes), and the textbook spectrum of a fixed-fixed chain."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

from vibcalc.analysis.equilibria.classify import singular_mass, tangent_eigenvalues


def _chain(masses, k: float = 100.0):
    n = len(masses)
    K = np.diag(np.full(n, 2 * k)) - np.diag(np.full(n - 1, k), 1) - np.diag(np.full(n - 1, k), -1)
    return K, np.diag(np.asarray(masses, dtype=float))


def _ask(K, M):
    """tangent_eigenvalues for numeric matrices (a stand-in for the analysis' context and point)."""
    at = SimpleNamespace(stiffness=sp.Matrix(K.tolist()), mass=sp.Matrix(M.tolist()), project=lambda A: A)
    ctx = SimpleNamespace(forms=SimpleNamespace(values={}))
    return tangent_eigenvalues(ctx, at)


def _dense(K, M):
    return np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)


@pytest.mark.parametrize("n", [64, 100, 257])
def test_a_uniform_chain_has_the_textbook_spectrum(n):
    K, M = _chain([1.0] * n)
    lam = np.sort(_ask(K, M))
    j = np.arange(1, n + 1)
    textbook = 2 * 100.0 * (1 - np.cos(j * np.pi / (n + 1)))  # ω_j² of n equal masses between two walls
    assert np.allclose(lam, textbook, rtol=1e-10, atol=1e-10 * textbook.max())
    assert np.allclose(lam, _dense(K, M), rtol=1e-9, atol=1e-10 * textbook.max())


def test_unequal_masses_and_a_wider_band_match_the_dense_solve():
    rng = np.random.default_rng(7)
    n = 90
    K, M = _chain(rng.uniform(0.5, 3.0, n))
    K = K + np.diag(np.full(n - 2, -5.0), 2) + np.diag(np.full(n - 2, -5.0), -2) + np.eye(n) * 20
    lam = np.sort(_ask(K, M))
    assert np.allclose(lam, _dense(K, M), rtol=1e-9, atol=1e-9 * np.abs(lam).max())


def test_an_unstable_chain_keeps_its_negative_eigenvalue():
    K, M = _chain([2.0] * 70)
    K[0, 0] = -150.0  # a softening spring at one end
    lam = _ask(K, M)
    dense = _dense(K, M)
    assert np.min(lam) < 0
    assert np.allclose(np.sort(lam), dense, rtol=1e-9, atol=1e-9 * np.abs(dense).max())


@pytest.mark.parametrize("case", ["nonsymmetric", "small", "massless", "coupled mass"])
def test_where_the_banded_path_does_not_apply_the_dense_one_answers(case):
    n = 30 if case == "small" else 80
    K, M = _chain([1.0] * n)
    if case == "nonsymmetric":
        K[0, 1] = -90.0  # a circulatory force
    if case == "massless":
        M[3, 3] = 1e-14
    if case == "coupled mass":
        M[0, 1] = M[1, 0] = 0.1
    lam = np.sort(_ask(K, M))
    if case == "massless":  # cond(M) > 1e12: V alone decides, as before
        assert np.allclose(lam, np.linalg.eigvalsh(K), rtol=1e-12)
    else:
        assert np.allclose(lam, _dense(K, M), rtol=1e-12, atol=1e-12 * np.abs(lam).max())


@pytest.mark.parametrize("tiny", [0.0, 1e-13, 1e-11, 1.0])
def test_a_diagonal_mass_matrix_is_singular_as_its_svd_says(tiny):
    masses = np.linspace(1.0, 5.0, 80)
    masses[10] = tiny
    M = np.diag(masses)
    ctx = SimpleNamespace(forms=SimpleNamespace(values={}))
    scale = np.abs(M).max()
    expected = np.linalg.matrix_rank(M / scale, tol=1e-12) < len(M)
    assert singular_mass(ctx, sp.Matrix(M.tolist())) == expected
