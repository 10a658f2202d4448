"""The bundled N-link pendulum's frequencies against hand-built numpy matrices (issue 26).

Equal point masses m on equal massless rods l, the i-th hanging from the (i−1)-th. At rest (every θ = 0)
the k-th mass moves with v_k = l Σ_{j≤k} θ̇ⱼ (horizontally), so T = ½ m l² Σ_k (Σ_{j≤k} θ̇ⱼ)² and
M_ij = m l² · #{k ≥ max(i, j)} = m l² (N − max(i, j) + 1); its height is −l Σ_{j≤k} cos θⱼ, so
V = −m g l Σ_j (N − j + 1) cos θⱼ and K = diag(m g l (N − j + 1)). The frequencies are the square roots of
the generalized eigenvalues of K φ = ω² M φ, solved here by scipy, independently of vibcalc's path.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from scipy.linalg import eigh

from vibcalc import api

PENDULUM = PROBLEMS_DIR / "n-link-pendulum.txt"


def _numpy_frequencies(n: int, m: float, l: float, g: float) -> np.ndarray:
    i = np.arange(1, n + 1)
    M = m * l**2 * (n - np.maximum.outer(i, i) + 1).astype(float)
    K = np.diag(m * g * l * (n - i + 1).astype(float))
    return np.sqrt(eigh(K, M, eigvals_only=True))


@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 12])
def test_small_pendulums_match_the_hand_built_matrices(n):
    values = {"N": n, "m": 1.3, "l": 0.7, "g": 9.81}
    result = api.load(PENDULUM).freq(set=values)
    expected = _numpy_frequencies(n, 1.3, 0.7, 9.81)
    assert np.sort(result.frequencies) == pytest.approx(expected, rel=1e-9)
    mass = np.array(result.to_dict()["matrices"]["mass"]["value"])
    i = np.arange(1, n + 1)
    assert mass == pytest.approx(1.3 * 0.7**2 * (n - np.maximum.outer(i, i) + 1), rel=1e-12)


def test_the_laguerre_zeros_of_the_bundled_four_links():
    # ω² = λ g / l with λ the zeros of the Laguerre polynomial L_4 (the file's own source)
    zeros = np.sort(np.polynomial.laguerre.lagroots([0, 0, 0, 0, 1]))
    result = api.load(PENDULUM).freq()
    assert np.sort(result.frequencies) == pytest.approx(np.sqrt(zeros * 9.81), rel=1e-9)


@pytest.mark.slow
def test_a_160_link_pendulum_matches_the_hand_built_matrices():
    result = api.load(PENDULUM).freq(set={"N": 160})
    expected = _numpy_frequencies(160, 1.0, 1.0, 9.81)
    assert np.sort(result.frequencies) == pytest.approx(expected, rel=1e-8)
