"""The dependent coordinates' amplitudes in a mode of a system with velocity constraints.

The linearization about a steady motion is in the independent coordinates; the others (a rolling disc's
contact point, a bicycle's yaw and pitch) follow from the linearized constraints, P δq + R δq̇ = 0 over
every coordinate (the position constraints' rows Φ_q with R = 0; the velocity constraints' A(q) q̇ = 0 as
R = A, P = ∂(A q̇*)/∂q at the steady rates q̇*). In a mode δq = φ e^(λt), so

    (P_D + λ R_D) φ_D = −(P_I + λ R_I) φ_I,

which gives each dependent entry φ_D that the solution fixes: for λ ≠ 0 usually every one; at λ = 0 (a
free direction) the velocity constraints say nothing about the positions (x, y or the heading of a steady
motion may be shifted: a steady motion too), so there only the position constraints' rows are used, and an
entry they do not fix stays NaN (null, unknown), never 0.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.numeric.mode_numbers import signed_magnitudes

_TOLERANCE = 1e-9  # relative: a singular value, a residual, a null-space component below it is zero
_ROUND_OFF = 1e-12  # a dependent entry below this (relative to the largest) is a zero one rounded


def kinematic_modes(modes: list, rows: tuple[sp.Matrix, sp.Matrix], dependent: tuple[int, ...], values: dict) -> list:
    """``modes`` with the entries at ``dependent`` (NaN in their shapes) computed from the linearized
    constraints ``rows`` = (P, R) (the module's docstring) where the mode's eigenvalue fixes them."""
    import numpy as np

    P, R = kinematic_numbers(rows, values)
    return [_with_dependent(md, P, R, list(dependent), np) for md in modes]


def kinematic_numbers(rows: tuple[sp.Matrix, sp.Matrix], values: dict) -> tuple[Any, Any]:
    """(P, R) of the linearized constraints in numbers (numpy), the parameters' ``values`` put in."""
    return _numbers(rows[0], values), _numbers(rows[1], values)


def _numbers(matrix: sp.Matrix, values: dict) -> Any:
    import numpy as np

    out = np.zeros(matrix.shape, dtype=float)
    for (i, j), e in matrix.todok().items():
        out[i, j] = float(sp.N(sp.Add(e).xreplace(values)))
    return out


def _with_dependent(md, P, R, dependent: list[int], np) -> Any:
    if md.shape is None or not md.eigenvalues or not dependent or P.shape[0] == 0:
        return md
    s = 0j if md.kind == "rigid-body" else complex(md.eigenvalues[0])
    shape = np.asarray(md.shape, dtype=float)
    phases = np.zeros(len(shape)) if md.shape_phase_deg is None else np.asarray(md.shape_phase_deg, dtype=float)
    phi = shape * np.exp(1j * np.radians(np.nan_to_num(phases)))
    known = [i for i in range(len(shape)) if i not in dependent]
    if not np.all(np.isfinite(phi[known])):
        return md
    if s == 0:  # a free direction: only the position constraints' rows (R = 0) speak of positions
        kept = [k for k in range(P.shape[0]) if not np.any(R[k])]
        P, R = P[kept], R[kept]
    S = P[:, dependent] + s * R[:, dependent]
    rhs = -(P[:, known] + s * R[:, known]) @ phi[known]
    found = _determined(S, rhs, np)
    if found is None:
        return md
    values, fixed = found
    full = phi.copy()
    largest = max([1.0, *(abs(z) for k, z in enumerate(values) if fixed[k])])
    for k, i in enumerate(dependent):
        z = values[k] if abs(values[k]) > _ROUND_OFF * largest else 0j  # round-off of a zero entry
        full[i] = z if fixed[k] else complex(math.nan, math.nan)
    real = md.shape_phase_deg is None and all(abs(z.imag) <= _TOLERANCE * max(1.0, abs(z)) for z in values)
    if real:
        new_shape = [float(full[i].real) if i in dependent else float(shape[i]) for i in range(len(shape))]
        return replace(md, shape=new_shape)
    magnitudes, degrees = signed_magnitudes(full)
    new_shape = [float(magnitudes[i]) if i in dependent else float(shape[i]) for i in range(len(shape))]
    new_phases = [float(degrees[i]) if i in dependent else float(phases[i]) for i in range(len(shape))]
    return replace(md, shape=new_shape, shape_phase_deg=new_phases)


def _determined(S, rhs, np) -> tuple[Any, list[bool]] | None:
    """The least-squares solution of S x = rhs and which of its entries the equations fix (the null space of
    S has no component there); None when the equations have no solution (a residual)."""
    scale = max(1.0, float(np.max(np.abs(S)))) if S.size else 1.0
    x, *_ = np.linalg.lstsq(S, rhs, rcond=None)
    if float(np.linalg.norm(S @ x - rhs)) > _TOLERANCE * max(1.0, float(np.linalg.norm(rhs)), scale):
        return None
    _, sv, Vh = np.linalg.svd(S)
    rank = int(np.sum(sv > _TOLERANCE * scale))
    null = Vh[rank:].conj().T  # columns: the directions S leaves free
    fixed = [bool(null.shape[1] == 0 or float(np.max(np.abs(null[k]))) <= _TOLERANCE) for k in range(S.shape[1])]
    return x, fixed


def linearized_rows(A: sp.Matrix, rates: list, qs: list, point: dict) -> tuple[sp.Matrix, sp.Matrix]:
    """The velocity constraints A(q) q̇ = 0 linearized about the steady rates q̇* at ``point``: (P, R) with
    P δq + R δq̇ = 0, P = ∂(A q̇*)/∂q and R = A there (the rates held, the coordinates varied)."""
    steady = sp.Matrix(rates)
    P = (A * steady).jacobian(qs).xreplace(point) if A.rows else sp.zeros(0, len(qs))
    return P.applyfunc(sp.expand), A.xreplace(point)
