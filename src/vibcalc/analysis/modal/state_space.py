"""Modes beyond the symmetric undamped eigenproblem, in numbers: circulatory forces (K ≠ Kᵀ: divergence and
flutter from the eigenvalues of M⁻¹K) and damped or gyroscopic systems (the first-order state-space form).

Every eigenvalue s of the state matrix belongs to exactly one mode (``ModeNumbers.eigenvalues``): a complex
pair s, s̄ is one mode with ω = |s|, ζ = −Re(s)/|s| and ω_d = |Im(s)| (so ω_d = ω√(1 − ζ²)); a real s is a
mode of its own (``overdamped`` for s < 0, time constant −1/s; ``unstable`` for s > 0, growth rate s);
without damping (C gyroscopic alone, or circulatory K, or nothing dissipating though C has a symmetric part:
``lossless``) a pair off the imaginary axis is one of a flutter pair s = ±a ± ib: ``flutter`` (a > 0 grows)
and ``flutter-decaying`` (its mirror), neither with a ζ; and a real s = −a < 0 whose mirror +a is a root too
is the decaying member of a divergence pair (``divergence-decaying``), never ``overdamped``;
s = 0 is a rigid-body mode, one for each free direction (K v = 0) with the zeros that belong to it."""

from __future__ import annotations

from typing import Any

from vibcalc.analysis.modal.root_bounds import (
    circulatory_bounds,
    double_root_bound,
    eigenvalue_bounds,
    overdamped_zeta_bound,
    resolved,
    state_perturbation,
)
from vibcalc.numeric.eigen import omega_bound, real_w2_mode
from vibcalc.numeric.mode_numbers import (
    ROUND_OFF_ZETA,
    ZERO_TOLERANCE,
    ModeNumbers,
    complex_shape,
    mode_order,
    real_state,
    unit_largest,
    w2_scale,
)

FLUTTER_DECAYING = "flutter-decaying"  # the decaying member s = −a ± ib of a flutter pair without damping
DIVERGENCE_DECAYING = "divergence-decaying"  # the decaying member s = −a of a divergence pair ±a without damping


def circulatory_modes(M, K) -> list[ModeNumbers]:
    """M q̈ + K q = 0 with K ≠ Kᵀ: the eigenvalues λ = ω² of M⁻¹K.

    A real λ > 0 is an oscillation, λ < 0 a divergence; a complex pair λ, λ̄
    gives s = ±a ± ib: one growing oscillation (flutter, s = a ± ib) and its decaying partner
    (``flutter-decaying``, s = −a ± ib); neither has a damping ratio (nothing dissipates).
    """
    import numpy as np

    B = np.linalg.solve(M, K)
    lam, vectors = np.linalg.eig(B)
    errors = circulatory_bounds(M, B, lam, vectors)
    scale = max(w2_scale(M, K), float(np.max(np.abs(lam))))
    tol = ZERO_TOLERANCE * scale
    complex_tol = 1e-9 * scale  # Im λ below this: a real λ (a double root splits by √ε)
    out: list[ModeNumbers] = []
    used = np.zeros(len(lam), dtype=bool)
    for j in range(len(lam)):
        if used[j]:
            continue
        used[j] = True
        value = lam[j]
        if abs(value.imag) > complex_tol:
            k = int(np.argmin(np.abs(lam - np.conj(value)) + used * 1e300))
            used[k] = True
            s = np.sqrt(-complex(value))  # one root of s² = −λ
            a, b = abs(s.real), abs(s.imag)
            modulus = float(abs(s))
            error = omega_bound(modulus**2, float(errors[j]))  # |δs| = |δλ|/|√λ' + √λ| (s = √−λ)
            vector = vectors[:, j]
            grow = s if s.real > 0 else -s  # ±s belong to this eigenvector (±s̄ to its conjugate)
            for growing in (True, False):  # no damping: the pair's ζ = ∓a/|s| would read as damping
                root = grow if growing else -grow
                mode = ModeNumbers(
                    "flutter" if growing else FLUTTER_DECAYING,
                    modulus,
                    zeta=None,
                    omega_d=float(b),
                    growth_rate=float(a) if growing else None,
                    modulus=modulus,
                    eigenvalues=_pair(complex(root)),
                )
                mode.omega_error = mode.eigenvalue_error = error
                mode.shape = unit_largest(vector)
                mode.shape_complex = complex_shape(vector)
                state = np.concatenate([vector, root * vector])
                mode.initial_state = real_state(state, len(vector))
                out.append(mode)
            continue
        mode = real_w2_mode(float(value.real), tol)
        if mode.kind != "rigid-body":  # ω = √λ, or σ = √−λ of a divergence
            mode.omega_error = mode.eigenvalue_error = omega_bound(abs(float(value.real)), float(errors[j]))
            if mode.omega is None:
                mode.omega_error = None
        mode.shape = unit_largest(vectors[:, j].real)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    out.sort(key=mode_order)
    return out


def _pair(s: complex) -> tuple[complex, complex]:
    """s and s̄, the one with Im s > 0 first."""
    upper = complex(s.real, abs(s.imag))
    return (upper, upper.conjugate())


def state_space_modes(M, K, C, lossless: bool = False) -> list[ModeNumbers]:
    """The modes of the first-order form x' = A x, A = [[0, I], [−M⁻¹K, −M⁻¹C]]: one a complex pair, one a
    real eigenvalue, one a free direction (see the module's docstring); every eigenvalue of A in one of them.
    ``lossless``: nothing dissipates though C may have a symmetric part (a rolling constraint's velocity
    terms). The tolerances are relative to the fastest rate max |s|."""
    import numpy as np

    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s, vectors = np.linalg.eig(A)
    perturbation = state_perturbation(M, A)
    bounds = eigenvalue_bounds(A, vectors, perturbation)
    undamped = bool(nothing_dissipates(C, lossless))
    skew = bool(nothing_dissipates(C))  # C gyroscopic alone: s and −s̄ are roots together (Hamiltonian)
    scale = float(np.max(np.abs(s)))
    tol = ZERO_TOLERANCE * scale
    used = np.zeros(len(s), dtype=bool)
    out: list[ModeNumbers] = []
    # complex pairs: take Im > 0
    for j in np.argsort(np.abs(s)):
        if used[j] or s[j].imag <= 1e-9 * scale:
            continue
        k = int(np.argmin(np.abs(s - np.conj(s[j])) + used * 1e300))
        used[j] = used[k] = True
        wn = float(abs(s[j]))
        zeta = float(-s[j].real / wn)
        if abs(zeta) <= ROUND_OFF_ZETA:
            zeta = 0.0  # round-off: the mode neither grows nor decays
        kind = "flutter" if zeta < 0 else "oscillatory"
        bound = float(bounds[j])
        # without damping s and −s̄ come in pairs, one grows; a rolling system's lossless terms promise no such
        # mirror (a bicycle's weave decays, nothing growing beside it): there the mirror must be a root
        flutter_pair = undamped and zeta != 0.0 and (skew or _mirrored_pair(s, int(j), bound))
        if flutter_pair:
            kind = "flutter" if zeta < 0 else FLUTTER_DECAYING
        if kind == "oscillatory" and not resolved(2 * abs(s[j].imag), bound):  # a double real root split
            reach = double_root_bound(A, s, (int(j), k), perturbation)
            out.append(_critical(wn, vectors[:n, j].real, 2 * abs(s[j].imag) + reach))
            continue
        mode = ModeNumbers(kind, wn, zeta=None if flutter_pair else zeta, omega_d=float(abs(s[j].imag)), modulus=wn)
        mode.omega_error = mode.eigenvalue_error = bound
        mode.eigenvalues = _pair(complex(-zeta * wn, abs(s[j].imag)) if zeta == 0.0 else complex(s[j]))
        if kind == "flutter":
            mode.growth_rate = float(s[j].real)
        mode.shape = unit_largest(vectors[:n, j])
        mode.shape_complex = complex_shape(vectors[:n, j])
        mode.initial_state = real_state(vectors[:, j], n)
        out.append(mode)
    real = sorted((j for j in range(len(s)) if not used[j]), key=lambda j: s[j].real)
    zeros = zero_roots(A, [complex(s[j]) for j in real], tol, scale)
    out += _free_directions(A, n, len(zeros))
    rest = [j for i, j in enumerate(real) if i not in zeros]
    # each real root is a mode of its own, but for a double root −ω split by rounding (critical damping)
    i = 0
    while i < len(rest):
        j = rest[i]
        s1 = float(s[j].real)
        if i + 1 < len(rest) and s1 < 0 and s[rest[i + 1]].real < 0:
            s2 = float(s[rest[i + 1]].real)
            wn = float(np.sqrt(s1 * s2))
            if not resolved(abs(s1 - s2), max(float(bounds[j]), float(bounds[rest[i + 1]]))):
                reach = double_root_bound(A, s, (j, rest[i + 1]), perturbation)
                out.append(_critical(wn, vectors[:n, j].real, abs(s1 - s2) + reach))
                i += 2
                continue
        shape = unit_largest(vectors[:n, j].real)
        if s1 > 0:
            mode = ModeNumbers("unstable", None, growth_rate=s1, modulus=s1)
        elif undamped and _mirrored(s1, [float(s[r].real) for r in rest], float(bounds[j])):
            mode = ModeNumbers(DIVERGENCE_DECAYING, None, modulus=-s1)  # its partner +a grows: nothing damps it
        else:
            mode = ModeNumbers("overdamped", None, modulus=-s1)
        mode.eigenvalues = (complex(s1),)
        mode.eigenvalue_error = float(bounds[j])
        mode.shape = shape
        mode.initial_state = np.concatenate([shape, s1 * shape])  # (q, s q): this root alone
        out.append(mode)
        i += 1
    out.sort(key=mode_order)
    return out


def nothing_dissipates(C, lossless: bool = False):
    """Whether nothing dissipates in M q̈ + C q̇ + K q = 0: C is gyroscopic alone (skew), or ``lossless`` (a
    rolling constraint's symmetric velocity terms do no work). Then a pair off the imaginary axis is a
    flutter pair (no ζ) and a real pair ±a a divergence pair, never ``overdamped``: freq's rule, and the
    sweep's, point by point (C stacked, (points, n, n): one answer per point).

    >>> import numpy as np
    >>> bool(nothing_dissipates(np.array([[0.0, 2.0], [-2.0, 0.0]]))), bool(nothing_dissipates(np.eye(2)))
    (True, False)
    """
    import numpy as np

    C = np.asarray(C)
    return lossless | ~np.any(C + np.swapaxes(C, -1, -2), axis=(-2, -1))


def _mirrored_pair(s, j: int, bound: float) -> bool:
    """Whether −s̄ⱼ is a root too (within ``bound`` and rounding): −a ± ib beside a ± ib, a flutter pair.

    >>> import numpy as np
    >>> both, alone = np.array([-1 + 2j, -1 - 2j, 1 + 2j, 1 - 2j]), np.array([-1 + 2j, -1 - 2j])
    >>> _mirrored_pair(both, 0, 1e-15), _mirrored_pair(alone, 0, 1e-15)
    (True, False)
    """
    import numpy as np

    reach = max(bound, 1e-9 * abs(s[j]))
    return bool(np.min(np.abs(s + np.conj(s[j]))) <= 2 * reach)


def _mirrored(root: float, roots: list[float], bound: float) -> bool:
    """Whether −``root`` is among the real ``roots`` (within ``bound`` and rounding): a divergence pair ±a.

    >>> _mirrored(-0.5, [0.5, -0.5], 1e-15), _mirrored(-0.5, [-0.5, -2.0], 1e-15)
    (True, False)
    """
    reach = max(bound, 1e-9 * abs(root))
    return any(abs(other + root) <= 2 * reach for other in roots if other > 0)


def _critical(wn: float, vector, error: float) -> ModeNumbers:
    """The critically damped mode (ζ = 1 within rounding): the double root s = −ω_n, known to ``error``
    (the split the rounding left, which −ω_n lies within, and :func:`double_root_bound`)."""
    import numpy as np

    mode = ModeNumbers("critically-damped", wn, zeta=1.0, modulus=wn, eigenvalues=(complex(-wn), complex(-wn)))
    mode.omega_error = mode.eigenvalue_error = error
    mode.shape = unit_largest(vector)
    mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
    return mode


def _nullity(A) -> tuple[int, Any]:
    """dim null(A) (singular values below 1e-9 of the largest) and A's right singular vectors."""
    import numpy as np

    _, sigma, vh = np.linalg.svd(A)
    top = float(sigma[0]) if len(sigma) else 0.0
    return int(np.sum(sigma <= 1e-9 * top)) if top > 0 else len(sigma), vh


def zero_roots(A, roots: list[complex], tol: float, scale: float) -> list[int]:
    """Which of the real ``roots`` are s = 0: those within ``tol``, and — as many as the free directions
    can hold, two each — those a rounding has moved off zero (a double zero splits by √ε). ``freq``'s rule,
    and the sweep's (:mod:`vibcalc.analysis.sweep.numbers`)."""
    near = sorted((i for i, r in enumerate(roots) if abs(r) <= 1e-7 * scale), key=lambda i: abs(roots[i]))
    if not near:
        return []
    free, _ = _nullity(A)
    exact = [i for i in near if abs(roots[i]) <= tol]
    return near[: max(len(exact), min(len(near), 2 * free))]


def _free_directions(A, n: int, zeros: int) -> list[ModeNumbers]:
    """The rigid-body modes of the ``zeros`` eigenvalues s = 0 of A: one for each free direction — the
    null vectors (q, 0) of A, q with K q = 0 — each with its zeros (two for an undamped direction, one
    for a damped one, whose other root is real and negative)."""
    import numpy as np

    if not zeros:
        return []
    nullity, vh = _nullity(A)
    free = min(zeros, max(1, nullity))
    null = vh[vh.shape[0] - free :].conj().T[:n]  # the displacement parts of A's null vectors
    counts = [1] * free
    for extra in range(zeros - free):
        counts[extra % free] += 1
    out = []
    for m in range(free):
        mode = ModeNumbers("rigid-body", 0.0, eigenvalues=(0j,) * counts[m])
        mode.shape = unit_largest(null[:, m].real)
        mode.initial_state = np.concatenate([mode.shape, np.zeros_like(mode.shape)])
        out.append(mode)
    return out


def attach_undamped(damped: list[ModeNumbers], undamped: list[ModeNumbers], M, K, C) -> None:
    """The undamped system's numbers on the damped modes of M q̈ + C q̇ + K q = 0 (K and C symmetric): ω_n
    beside each damped pair, and ω_n and ζ on the two real roots of one overdamped mode."""
    _pair_undamped(damped, undamped)
    _overdamped_pairs(damped, undamped, M, K, C)


def _pair_undamped(damped: list[ModeNumbers], undamped: list[ModeNumbers]) -> None:
    """ω_n of the undamped system (det(K − ω²M) = 0) beside each damped pair, in the order of the
    frequencies, when there are as many pairs as undamped oscillations (otherwise the orders do not
    correspond and no mode gets one). It is the other problem's number, kept apart in ``omega_n``: the
    mode's own ω, ζ and ω_d are those of its eigenvalue (ω = |s|)."""
    if any(md.kind == "unstable" for md in undamped + damped):
        return
    pairs = sorted(
        (i for i, md in enumerate(damped) if len(md.eigenvalues) == 2 and md.kind != "rigid-body"),
        key=lambda i: damped[i].modulus or 0.0,
    )
    oscillations = sorted(u.omega or 0.0 for u in undamped if u.kind == "oscillatory")
    if len(pairs) != len(oscillations):
        return
    for i, omega in zip(pairs, oscillations):
        damped[i].omega_n = omega


def _overdamped_pairs(damped: list[ModeNumbers], undamped: list[ModeNumbers], M, K, C) -> None:
    """ω_n and ζ > 1 on the two real roots s = −ζω_n ± ω_n√(ζ² − 1) of one undamped mode, when the damping is
    classical (C M⁻¹K = K M⁻¹C: the undamped shapes uncouple C, and ζᵢ = φᵢᵀCφᵢ/(2ωᵢ) with φᵢ
    mass-normalised) and both roots are found among the real ones; otherwise a real root belongs to no one
    undamped mode and keeps no ζ. A repeated ωᵢ (its shapes are not unique) is left alone."""
    import numpy as np

    real = [i for i, md in enumerate(damped) if md.kind == "overdamped" and len(md.eigenvalues) == 1]
    if not real:
        return
    MK, MC = np.linalg.solve(M, K), np.linalg.solve(M, C)
    size = float(np.max(np.abs(C))) * float(np.max(np.abs(MK))) or 1.0
    if np.max(np.abs(C @ MK - K @ MC)) > 1e-9 * size:
        return
    scale = max(float(np.max(np.abs(md.eigenvalues))) for md in damped if md.eigenvalues)
    omegas = [u.omega or 0.0 for u in undamped]
    left = set(real)
    for j, u in enumerate(undamped):
        if u.kind != "oscillatory" or u.shape_mass_normalised is None or not u.omega:
            continue
        if any(k != j and abs(w - u.omega) <= 1e-9 * u.omega for k, w in enumerate(omegas)):
            continue
        phi, omega = u.shape_mass_normalised, u.omega
        zeta = float(phi @ C @ phi) / (2 * omega)
        if zeta <= 1:
            continue
        roots = (omega * (-zeta + np.sqrt(zeta**2 - 1)), omega * (-zeta - np.sqrt(zeta**2 - 1)))
        found = []
        for root in roots:
            near = [i for i in left if abs(damped[i].eigenvalues[0].real - root) <= 1e-7 * scale]
            if len(near) != 1:
                break
            found.append(near[0])
        if len(found) != 2 or found[0] == found[1]:
            continue
        error = overdamped_zeta_bound(
            float(zeta), [damped[i].eigenvalues[0].real for i in found], [damped[i].eigenvalue_error for i in found]
        )
        for i in found:
            damped[i].omega_n, damped[i].zeta, damped[i].zeta_error = float(omega), float(zeta), error
            left.discard(i)
