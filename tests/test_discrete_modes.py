"""The mode vectors of the discretised model ``response``, ``simulate`` and ``verify`` share
(analysis/continuum/discrete.py), against the exact eigenvectors of the same finite-element model.

The truth is independent of vibcalc's code: a uniform pinned-pinned beam of N Hermite cubics has the exact
eigenvectors wᵢ = a sin(kxᵢ), θᵢ = b cos(kxᵢ), k = nπ/L (n = 0…N; the element matrices' rows at a node act
on them as a 2×2 symbol, and an end's rows are half an inner node's), (a, b) from that 2×2 problem solved
in mpmath at 30 digits; a fixed-fixed string's linear elements have wᵢ = sin(nπxᵢ/L) (K and M tridiagonal
Toeplitz). ``eigh(K, M)``'s vectors were 5e-9 off the beam's lowest (ε·λ_max/|λ₂ − λ₁|) and moved with the
BLAS thread count.
"""

from __future__ import annotations

import os
import subprocess
import sys

import mpmath as mp
import numpy as np
import pytest
from conftest import load

from vibcalc.analysis.continuum import analyse
from vibcalc.analysis.continuum.discrete import discretised


def pinned_beam_modes(N: int, EI: float, rhoA: float, L: float) -> list[tuple[mp.mpf, mp.mpf, mp.mpf, int]]:
    """(λ, a, b, n) of every mode of N Hermite elements, pinned at both ends: the 2×2 symbol of the element
    matrices (EI/h³)[12 6h −12 6h; …] and (ρAh/420)[156 22h 54 −13h; …] on wᵢ = a sin kxᵢ, θᵢ = b cos kxᵢ."""
    mp.mp.dps = 30
    h = mp.mpf(L) / N
    out = []
    for n in range(N + 1):
        c, s = mp.cos(n * mp.pi * h / L), mp.sin(n * mp.pi * h / L)
        K = mp.matrix([[24 * (1 - c) / h**3, -12 * s / h**2], [-12 * s / h**2, (8 + 4 * c) / h]]) * EI
        M = mp.matrix([[312 + 108 * c, 26 * h * s], [26 * h * s, (8 - 6 * c) * h**2]]) * (rhoA * h / 420)
        if n in (0, N):  # sin kxᵢ = 0 at every node: θ alone
            out.append((K[1, 1] / M[1, 1], mp.mpf(0), mp.mpf(1), n))
            continue
        A = M[0, 0] * M[1, 1] - M[0, 1] ** 2
        B = -(K[0, 0] * M[1, 1] + K[1, 1] * M[0, 0] - 2 * K[0, 1] * M[0, 1])
        C = K[0, 0] * K[1, 1] - K[0, 1] ** 2
        for lam in ((-B - mp.sqrt(B * B - 4 * A * C)) / (2 * A), (-B + mp.sqrt(B * B - 4 * A * C)) / (2 * A)):
            out.append((lam, -(K[0, 1] - lam * M[0, 1]), K[0, 0] - lam * M[0, 0], n))
    return sorted(out, key=lambda p: p[0])


def _worst(vectors, truths, mass) -> list[float]:
    """Each vector's largest difference from its truth (mass-normalised, same sign), relative to its largest entry."""
    out = []
    for j, exact in enumerate(truths):
        exact = exact / np.sqrt(exact @ (mass @ exact))
        v = vectors[:, j] * np.sign(vectors[:, j] @ (mass @ exact))
        out.append(float(np.max(np.abs(v - exact)) / np.max(np.abs(exact))))
    return out


def test_a_pinned_beams_mode_vectors_are_the_exact_ones_of_its_elements():
    N, EI, rhoA, L = 128, 2.0, 3.0, 1.5
    p = load(f"beam b length {L} EI={EI} rhoA={rhoA} ends pinned pinned")
    d = discretised(analyse(p.members[0], p.values), [], N)
    modes = pinned_beam_modes(N, EI, rhoA, L)
    assert d.size == len(modes) == 2 * N
    x = np.array(d.model.nodes)
    free = list(d.model.free)

    def vector(a, b, n):
        k = n * np.pi / L
        w, theta = float(a) * np.sin(k * x), float(b) * np.cos(k * x)
        return np.array([w[f // 2] if f % 2 == 0 else theta[f // 2] for f in free])

    truths = [vector(a, b, n) for _, a, b, n in modes]
    lam = np.array([float(p[0]) for p in modes])
    assert d.omegas**2 == pytest.approx(lam, rel=2e-11)  # the Rayleigh quotients: ε·N²
    errors = _worst(d.vectors, truths, d.model.mass)
    # λ spans 10¹⁰: the lowest modes were 5e-9 off (eigh(K, M)); now 4e-14, the middle ones 2e-11
    assert max(errors[:10]) < 1e-12
    assert max(errors) < 1e-10


def test_a_strings_mode_vectors_are_sines():
    N = 512
    p = load("string s length 2 T=3 rho=5 ends fixed fixed")
    d = discretised(analyse(p.members[0], p.values), [], N)
    x = np.array(d.model.nodes)[1:-1]
    assert d.size == N - 1
    truths = [np.sin(n * np.pi * x / 2.0) for n in range(1, N)]
    assert max(_worst(d.vectors, truths, d.model.mass)) < 1e-11


SNAPSHOT = """import sys, numpy as np
from vibcalc.lang.build import load
from vibcalc.analysis.continuum.coupled import analyse_problem
from vibcalc.analysis.continuum.discrete import discretised
d = discretised(analyse_problem(load(open(sys.argv[1]).read())), [0.5], 128)
np.save(sys.argv[2], d.vectors)
"""


@pytest.mark.parametrize("problem", ["problems/cantilever-tmd.txt", "problems/free-free-beam.txt"])
def test_the_mode_vectors_do_not_depend_on_the_blas_thread_count(problem, tmp_path):
    """The output is a function of the input: eigh(K, M)'s vectors moved by 1e-7 between one and two BLAS
    threads (the tuned-mass damper's); the refined vectors agree to round-off."""
    saved = []
    for threads in ("1", "2"):
        env = dict(os.environ, OPENBLAS_NUM_THREADS=threads, OMP_NUM_THREADS=threads)
        path = tmp_path / f"{threads}.npy"
        run = subprocess.run(
            [sys.executable, "-c", SNAPSHOT, problem, str(path)], capture_output=True, text=True, env=env
        )
        assert run.returncode == 0, run.stderr
        saved.append(np.load(path))
    one, two = saved
    change = np.max(np.abs(one - two), axis=0) / np.max(np.abs(one), axis=0)  # each mode's
    assert np.max(change[:5]) < 1e-12  # the low modes, which carry the motion
    assert np.max(change) < 1e-9


TWIN = """coordinates: z1, z2
parameters: EI = 1, rhoA = 1, L = 1, m = 0.01, k = 0.01
beam b length L EI=EI rhoA=rhoA ends pinned pinned
mass m at z1
mass m at z2
spring k stretch z1 - b(L/4)
spring k stretch z2 - b(3*L/4)
"""


def test_two_mirrored_absorbers_modes_are_symmetric_and_antisymmetric():
    """Two equal absorbers at L/4 and 3L/4 of a pinned beam, tuned far below its first mode: their two modes lie
    close together (the beam adds a little flexibility to each), and by the mirror symmetry each is in phase
    (z₁ = z₂) or in antiphase (z₁ = −z₂), the in-phase one lower (it bends the beam's softer first mode).
    eigh(K, M)'s vectors mixed the pair: `simulate`'s mode-1 start had z₂ = 0.717 z₁."""
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.lang.build import load as load_problem

    d = discretised(analyse_problem(load_problem(TWIN)), [0.25, 0.75], 128)
    n = d.size
    z1, z2 = d.vectors[n - 2], d.vectors[n - 1]  # the lumped coordinates come last
    low = [j for j in range(n) if abs(z1[j]) + abs(z2[j]) > 0.5 * np.max(np.abs(d.vectors[:, j]))]
    assert len(low) == 2  # the absorbers' two modes, the beam's barely moving
    (a, b) = low
    assert z2[a] == pytest.approx(z1[a], rel=1e-9) and z2[b] == pytest.approx(-z1[b], rel=1e-9)
    assert d.omegas[a] < d.omegas[b] < 1.0  # both below the uncoupled sqrt(k/m) = 1
