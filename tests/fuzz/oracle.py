"""The independent check of ``freq``: M and K from the T and V the generator
wrote down (its own sympy, not vibcalc's mechanics), evaluated at the
equilibrium vibcalc reports, which must make our ∇V vanish; then numpy's
generalized eigenvalues of (K, M) against vibcalc's ω² (directions without
inertia condensed statically first, as "massless" modes).
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

GRADIENT_RTOL = 1e-6
EIGEN_RTOL = 1e-5


def _numbers(matrix) -> np.ndarray | None:
    try:
        out = np.array(matrix.evalf(30).tolist(), dtype=complex)
    except (TypeError, ValueError):
        return None
    if not np.all(np.isfinite(out)) or np.max(np.abs(out.imag), initial=0) > 1e-12:
        return None
    return out.real


def compare(generated, freq: dict) -> str | None:
    """None when vibcalc's answer agrees with ours (or ours is undefined there); else what differs."""
    q, qd = generated.symbols()
    names = [n for n, _ in generated.coordinates]
    eq = freq.get("equilibrium") or {}
    values = eq.get("values", {})
    if sorted(values) != sorted(names):
        return f"equilibrium names {sorted(values)} are not the coordinates {sorted(names)}"
    point = {}
    for name, s in zip(names, q):
        v = values[name].get("value")
        if v is None:
            return f"equilibrium {name} has no number"
        point[s] = sp.Float(v, 30)
    # 1. the reported point is an equilibrium of our V
    V = generated.potential
    for s in q:
        terms = [sp.diff(term, s) for term in sp.Add.make_args(V)]
        try:
            parts = [complex(t.xreplace(point).evalf(30)) for t in terms]
        except (TypeError, ValueError):
            return None  # our V is not differentiable there (abs at its kink): nothing to compare
        if any(not np.isfinite(p) for p in parts):
            return None
        total = sum(parts)
        scale = sum(abs(p) for p in parts) + 1e-12
        if abs(total) > GRADIENT_RTOL * max(scale, 1.0):
            return f"∂V/∂{s} = {total.real:.6g} at the reported equilibrium {values}"
    # 2. the frequencies are the generalized eigenvalues of K and M there
    M = _numbers(sp.hessian(generated.kinetic, qd).xreplace(point))
    K = _numbers(sp.hessian(V, q).xreplace(point))
    if M is None or K is None:
        return None
    w, basis = np.linalg.eigh(M)
    if w.max() <= 1e-9:
        return None  # nothing moves any mass: no frequency to compare
    massive = w > 1e-9 * w.max()
    R, Z = basis[:, massive], basis[:, ~massive]
    # directions without inertia are condensed statically (springs in series):
    # K_red = K_aa - K_ab K_bb⁻¹ K_ba in the basis of M's range (a) and null space (b)
    Kaa, Kab, Kbb = R.T @ K @ R, R.T @ K @ Z, Z.T @ K @ Z
    if Z.shape[1]:
        if np.linalg.cond(Kbb) > 1e10:
            return None  # a massless direction no spring holds: not ours to judge here
        Kaa = Kaa - Kab @ np.linalg.solve(Kbb, Kab.T)
    Maa = R.T @ M @ R
    L = np.linalg.cholesky((Maa + Maa.T) / 2)
    Li = np.linalg.inv(L)
    ours = np.sort(np.linalg.eigvalsh(Li @ ((Kaa + Kaa.T) / 2) @ Li.T))
    w = np.linalg.eigvalsh(Maa)
    theirs = []
    massless = 0
    for mode in freq.get("modes", []):
        kind = mode["kind"]
        if kind == "oscillatory":
            theirs.append(mode["omega_rad_s"] ** 2)
        elif kind == "rigid-body":
            theirs.append(0.0)
        elif kind == "unstable":
            if mode.get("growth_rate_per_s") is None:
                return f"an unstable mode without a growth rate: {mode}"
            theirs.append(-(mode["growth_rate_per_s"] ** 2))
        elif kind == "massless":
            massless += 1
        else:
            return f"a {kind} mode in an undamped system"
    if massless != Z.shape[1]:
        return f"{massless} massless modes, but M has {Z.shape[1]} directions without inertia"
    theirs = np.sort(np.array(theirs, dtype=float))
    if len(theirs) != len(ours):
        return f"{len(theirs)} modes, expected {len(ours)}"
    # a floor for systems whose K vanishes (rigid-body modes): 1e-10 of the largest entry of M⁻¹K's scale
    scale = max(float(np.max(np.abs(ours))), 1e-10 * float(np.max(np.abs(K))) / float(np.min(w)), 1e-12)
    if not np.allclose(theirs, ours, rtol=EIGEN_RTOL, atol=EIGEN_RTOL * scale):
        return f"ω² = {theirs.tolist()}, numpy's eigenvalues of (K, M) are {ours.tolist()}"
    if any(math.isnan(x) for x in theirs):
        return "NaN frequency"
    return None
