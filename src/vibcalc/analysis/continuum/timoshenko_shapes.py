"""The mode shapes of a Timoshenko beam: two fields, the deflection w(x) and the section rotation ψ(x).

Where the frequency equation gave the frequency, the fields are analytic: a pinned–pinned beam's closed
form w = sin(nπx/L), ψ = C cos(nπx/L), C = (k² − ρAω²/κGA)/k, k = nπ/L (the cut-off mode n = 0: w = 0,
ψ uniform), other ends the null vector of the 4 × 4 end conditions at the root
(:func:`~vibcalc.analysis.continuum.timoshenko.end_conditions`), proved one shape by its singular values.
Where the finite elements gave it (a beam carrying masses or springs) the finest mesh's eigenvector,
interpolated by the interdependent element's own w and ψ functions. A rigid-body mode is w = c₀ + c₁x,
ψ = c₁. Normalised as Euler–Bernoulli shapes are (largest |w| = 1, ψ scaled with it; where w ≡ 0, the
largest |ψ| = 1) and by the whole mass, ∫(ρA w² + ρI ψ²) dx + Σ Mᵢ w(xᵢ)² = 1.

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.continuum import analyse
>>> beam = load("beam b length 1 EI=1 rhoA=1 kGA=100 rhoI=0.01 ends pinned pinned")
>>> first = timoshenko_shapes(analyse(beam.members[0], beam.values, 1)).shapes[0]
>>> first.values[10], first.label
(1.0, 'bending, n = 1')
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from vibcalc.analysis.continuum import BEAM_MESHES, MemberAnalysis, fe, timoshenko_properties
from vibcalc.analysis.continuum.fields import TINY, end_null_vector
from vibcalc.analysis.continuum.shapes import (
    CURVE,
    STATIONS,
    MemberShapes,
    Shape,
    element_vectors,
    full_mass,
    integral,
    largest,
    nodes_of,
    rigid_motions,
)
from vibcalc.analysis.continuum.timoshenko import end_conditions, fields, interpolation, phis

EXACT_FORMULA = (
    "w(x), ψ(x): the null vector of the four end conditions at the root in cos βx, sin βx and e^(−αx), "
    "e^(α(x−L)) below ω_c (cos α'x, sin α'x above)"
)
PINNED_FORMULA = "w = sin(nπx/L), ψ = C cos(nπx/L), C = (k² − ρAω²/κGA)/k, k = nπ/L (n = 0: w = 0, ψ = 1)"


def timoshenko_shapes(analysis: MemberAnalysis) -> MemberShapes:
    """The w and ψ of every mode of a Timoshenko beam's ``analysis``; an ArithmeticError, never a wrong shape,
    where a mode is not one shape (a repeated root)."""
    import numpy as np

    length, EI, rhoA, kGA, rhoI = timoshenko_properties(analysis)  # numbers, or a tapered beam's functions
    stations = np.array([length * i / (STATIONS - 1) for i in range(STATIONS)])
    curve_x = np.array([length * i / (CURVE - 1) for i in range(CURVE)])
    rows: list[tuple[Any, Callable, Callable, float, str, str]] = []  # (mode, w, ψ, the mass norm, words, label)
    equation: Any = analysis.equation  # a TimoshenkoEquation (its labels and pinned–pinned branches)
    if equation is not None:
        on_w, on_psi = integral(rhoA, length), integral(rhoI, length)

        def inner(p, q) -> float:
            return on_w(_line(p), _line(q)) + rhoI * length * p[1] * q[1]

        rigid = [md for md in analysis.modes if md.kind == "rigid-body"]
        for md, (p, words) in zip(rigid, rigid_motions(analysis, length, inner), strict=False):
            rows.append((md, _line(p), _line((p[1], 0.0)), inner(p, p), words, ""))
        flexible = analysis.modes[len(rigid) :]
        for i, md in enumerate(flexible):
            assert md.omega is not None
            if equation.pinned:
                n, branch = equation.pinned[i]
                w, psi = _pinned(n, branch, md.omega, length, rhoA, kGA)
            else:
                A = end_conditions(md.omega, analysis.member.ends, length, EI, rhoA, kGA, rhoI)
                scale = np.max(np.abs(A), axis=0)
                constants = np.array(end_null_vector(A / scale, analysis.member.ends, md.omega)) / scale
                w, psi = fields(md.omega, constants, length, EI, rhoA, kGA, rhoI)
            rows.append((md, w, psi, on_w(w, w) + on_psi(psi, psi), "", equation.labels[i]))
        formula = PINNED_FORMULA if equation.pinned else EXACT_FORMULA
    else:
        table = analysis.convergence  # None when only rigid-body modes were asked for: the finest mesh then
        finest = table.elements[-1] if table is not None else BEAM_MESHES[-1]
        member = analysis.member
        model = fe.assemble("beam", length, EI, rhoA, member.ends, analysis.carried, finest, (kGA, rhoI))
        whole = full_mass(model)
        for md, (vector, words) in zip(analysis.modes, element_vectors(model, analysis), strict=True):
            w, psi = _interpolants(model, vector, EI, kGA)
            rows.append((md, w, psi, float(vector @ (whole @ vector)), words, ""))
        formula = (
            f"the finite elements' eigenvector ({model.elements} Timoshenko (interdependent) elements), "
            "interpolated by the elements' own w and ψ functions"
        )
    shapes = tuple(
        _shape(md, analysis.methods[md.index - 1], w, psi, norm, words, label, stations, curve_x, length)
        for md, w, psi, norm, words, label in rows
    )
    return MemberShapes(
        analysis, tuple(float(s) for s in stations), tuple(float(s) for s in curve_x), shapes, formula, ()
    )


def _line(p: tuple[float, float]) -> Callable:
    import numpy as np

    return lambda s: p[0] + p[1] * np.asarray(s, dtype=float)


def _pinned(n: int, branch: str, omega: float, length: float, rhoA: float, kGA: float) -> tuple[Callable, Callable]:
    """A pinned–pinned mode's w and ψ in closed form (n, its branch, from the frequency equation)."""
    import numpy as np

    if branch == "cutoff":
        return (lambda s: np.zeros_like(np.asarray(s, dtype=float))), (
            lambda s: np.ones_like(np.asarray(s, dtype=float))
        )
    k = n * math.pi / length
    ratio = k - rhoA * omega * omega / (kGA * k)  # κGA(w'' − ψ') + ρAω² w = 0
    return (lambda s: np.sin(k * np.asarray(s, dtype=float))), (
        lambda s: ratio * np.cos(k * np.asarray(s, dtype=float))
    )


def _interpolants(model: fe.Model, vector, EI, kGA) -> tuple[Callable, Callable]:
    """The finite-element w and ψ of the nodal ``vector`` (w, ψ at each node), by the element's functions."""
    import numpy as np

    x = np.array(model.nodes)

    def along(s, field: int):
        s = np.asarray(s, dtype=float)
        e = np.clip(np.searchsorted(x, s, side="right") - 1, 0, len(x) - 2)
        h = x[e + 1] - x[e]
        N, _, G, _ = interpolation((s - x[e]) / h, h, phis(h, x[e], EI, kGA))
        functions = N if field == 0 else G
        q = [vector[2 * e], vector[2 * e + 1], vector[2 * e + 2], vector[2 * e + 3]]
        return sum(f * v for f, v in zip(functions, q, strict=True))

    return (lambda s: along(s, 0)), (lambda s: along(s, 1))


def _shape(md, method, w, psi, norm, words, label, stations, curve_x, length) -> Shape:
    """Normalise the pair (largest |w| = 1, or |ψ| where w ≡ 0; and by the mass) and find w's nodes."""
    import numpy as np

    grid = np.linspace(0.0, length, 401)
    flat = float(np.max(np.abs(w(grid)))) <= TINY * length * float(np.max(np.abs(psi(grid))))
    _, peak = largest(psi if flat else w, length)
    unit = 1.0 / peak
    scale = abs(peak) / math.sqrt(norm)

    def clean(v, floor: float) -> tuple[float, ...]:
        v = np.asarray(v, dtype=float) * unit
        v[np.abs(v) < floor] = 0.0  # round-off of an exact zero (a held end, a node at a station)
        return tuple(float(a) + 0.0 for a in v)

    big = float(np.max(np.abs(psi(grid)))) / abs(peak)
    values, rotation = clean(w(stations), TINY), clean(psi(stations), TINY * big)
    return Shape(
        md.index,
        md.kind,
        md.omega,
        method,
        values,
        tuple(v * scale + 0.0 for v in values),
        scale,
        () if flat else nodes_of(w, length),
        None,
        tuple(float(v) + 0.0 for v in np.asarray(w(curve_x)) * unit),
        words,
        rotation=rotation,
        rotation_mass_normalised=tuple(v * scale + 0.0 for v in rotation),
        rotation_curve=tuple(float(v) + 0.0 for v in np.asarray(psi(curve_x)) * unit),
        label=label,
    )
