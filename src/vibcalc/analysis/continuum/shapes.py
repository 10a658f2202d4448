"""The mode shapes of a continuous member as functions of position: for a uniform member with classical
ends the analytic shape (a beam's φ(x) = C₁ cosh βx + C₂ cos βx + C₃ sinh βx + C₄ sin βx, a string's,
rod's or shaft's C₁ cos(ωx/c) + C₂ sin(ωx/c), the constants the null vector of the end conditions at
the root), for a member that carries masses or springs the finite elements' shape (the eigenvector,
interpolated by the elements' own shape functions). Each shape is given two ways: largest |φ| = 1
(the largest value positive) and mass-normalised (∫ρA φ² dx + Σ Mᵢ φ(xᵢ)² + Σ Jᵢ φ'(xᵢ)² = 1), at stations along
the span, with its nodes (the interior zeros), and a finite-element shape's error bounds
(:mod:`~vibcalc.analysis.continuum.shape_bounds`).

Why it is over 400 lines: both routes to a shape (the frequency equation's null vector, the finite
elements' eigenvector with its rigid-body motions) share the normalisation, the peak and node searches
and the mass integral here, so that ``modes`` states one normalisation whichever method gave the mode.

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.continuum import analyse
>>> beam = load("beam b length 1 EI=1 rhoA=1 ends clamped free")
>>> shapes = member_shapes(analyse(beam.members[0], beam.values, 2))
>>> round(shapes.shapes[0].coefficients[2], 9), [round(x, 4) for x in shapes.shapes[1].nodes]
(-0.734095514, [0.7834])
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc.analysis.continuum import BEAM_MESHES, WAVE_MESHES, MemberAnalysis, fe
from vibcalc.analysis.continuum.exact import WAVE, beam_end
from vibcalc.analysis.continuum.fields import TINY, analytic_shape, elastic_shape
from vibcalc.analysis.continuum.shape_bounds import ShapeBounds, half_mesh, shape_bounds

STATIONS = 21  # the table's stations: x = 0, L/20, ..., L
CURVE = 201  # the points of a plotted shape
GRID = 4000  # the search grid of the largest |φ| and of the nodes (then refined to round-off)
STILL = 1e-18  # the member's share of a mode's vᵀMv below this: it is still in that mode (φ = 0)
EQUAL = 1e-6  # peaks of |φ| this close (relative) are equally large: the one nearest x = 0 is +1

BEAM_BASIS = ("cosh βx", "cos βx", "sinh βx", "sin βx")
WAVE_BASIS = ("cos(ωx/c)", "sin(ωx/c)")


@dataclass(frozen=True)
class Shape:
    """One mode's shape: ``values`` at the ``stations`` with the largest |φ| over the span 1 (and
    positive), ``mass_normalised`` = ``scale``·values, the interior ``nodes`` (zeros, in x), the
    analytic constants (``coefficients`` of :data:`BEAM_BASIS` or :data:`WAVE_BASIS`, the first
    nonzero one 1; None for finite elements and rigid-body modes) and the plotted ``curve``."""

    index: int
    kind: str  # "rigid-body" or "oscillatory"
    omega: float
    method: str  # EXACT, ELEMENTS or RIGID
    values: tuple[float, ...]
    mass_normalised: tuple[float, ...]
    scale: float
    nodes: tuple[float, ...]
    coefficients: tuple[float, ...] | None
    curve: tuple[float, ...]
    words: str = ""  # a rigid-body mode: what it is (translation, rotation about a point)
    lumped: tuple[float, ...] = ()  # beside lumped elements: their coordinates' amplitudes, in the scale of values
    lumped_mass_normalised: tuple[float, ...] = ()  # and in the scale of mass_normalised
    # a Timoshenko beam's section rotation ψ, scaled with the deflection (values and curve are w); None otherwise
    rotation: tuple[float, ...] | None = None
    rotation_mass_normalised: tuple[float, ...] | None = None
    rotation_curve: tuple[float, ...] | None = None
    label: str = ""  # a Timoshenko beam's branch (as freq labels the roots), or ""
    bounds: ShapeBounds | None = None  # a finite-element shape's error bound per number; None: to round-off


@dataclass(frozen=True)
class MemberShapes:
    """The shapes of the modes of :class:`~vibcalc.analysis.continuum.MemberAnalysis` ``analysis``, at
    ``stations`` (x along the member) and along ``curve_x`` (for a plot)."""

    analysis: MemberAnalysis
    stations: tuple[float, ...]
    curve_x: tuple[float, ...]
    shapes: tuple[Shape, ...]
    formula: str  # the analytic form, or how the finite elements' shapes are drawn
    basis: tuple[str, ...]  # the names of the coefficients (empty for finite elements)
    coordinates: tuple[str, ...] = ()  # the lumped coordinates beside the member (each Shape's ``lumped``)


def member_shapes(analysis: MemberAnalysis) -> MemberShapes:
    """The mode shapes of every mode of ``analysis``: analytic where the frequency equation gave the
    frequency, the finest mesh's eigenvector otherwise, each of its numbers with its error bound
    (:class:`~vibcalc.analysis.continuum.shape_bounds.ShapeBounds`, from the same shapes on half the
    elements); an ArithmeticError, never a wrong shape, where a shape is not one (a repeated root, or end
    conditions that are not singular at the root)."""
    from dataclasses import replace

    found = _shapes_of(analysis)
    table = analysis.convergence
    if analysis.equation is not None or table is None or len(table.elements) < 2:
        return found
    half = _shapes_of(half_mesh(analysis))
    bounded = tuple(
        replace(s, bounds=shape_bounds(s, h, table.order, table.elements[-1], found.stations[-1]))
        for s, h in zip(found.shapes, half.shapes, strict=True)
    )
    return replace(found, shapes=bounded)


def _shapes_of(analysis: MemberAnalysis) -> MemberShapes:
    """:func:`member_shapes` without the bounds."""
    import numpy as np

    member = analysis.member
    values = dict(analysis.values)
    length = values["L"]
    if analysis.profile is not None:  # tapered: the properties along x
        stiffness, mass = analysis.profile
    else:
        stiffness, mass = (values[name] for name, _ in member.properties)
    stations = np.array([length * i / (STATIONS - 1) for i in range(STATIONS)])  # 0.15, not 0.15000000000000002
    curve_x = np.array([length * i / (CURVE - 1) for i in range(CURVE)])
    beam = member.kind not in WAVE
    rows: list[tuple[Any, Callable, tuple[float, ...] | None, float, str]] = []  # (mode, φ, constants, ∫ρAφ², words)
    lumped: list[tuple[Any, float]] = []  # beside lumped elements: (their amplitudes, the member's share of vᵀMv)
    basis: tuple[str, ...] = ()
    rigid_modes = [md for md in analysis.modes if md.kind == "rigid-body"]
    if analysis.equation is not None:
        inner = integral(mass, length)
        elastic = analysis.equation.form == "elastic"  # elastic ends: the carried masses join the integral
        if elastic and rigid_modes:
            raise ArithmeticError("the rigid-body shapes of a member with an end mass are not built yet")
        for md, (f, words) in zip(rigid_modes, _rigid_exact(analysis, mass, length), strict=False):
            rows.append((md, f, None, inner(f, f), words))
        flexible = analysis.modes[len(rigid_modes) :]
        for md, (_, root, _) in zip(flexible, analysis.roots, strict=True):
            if elastic:
                f, coefficients = elastic_shape(analysis.equation, root, length)
                point = sum(  # the carried masses' M φ², a beam's discs' J φ'²
                    v * float(f(p, 1 if k == "disc" and beam else 0)) ** 2
                    for k, v, p in analysis.carried
                    if k != "spring"
                )
            else:
                f, coefficients = analytic_shape(member.kind, member.ends, root, length)
                point = 0.0
            rows.append((md, f, coefficients, inner(f, f) + point, ""))
        formula = (
            "φ(x) = C₁ cosh βx + C₂ cos βx + C₃ sinh βx + C₄ sin βx, β = x_n/L"
            if beam
            else "φ(x) = C₁ cos(ωx/c) + C₂ sin(ωx/c)"
        )
        basis = BEAM_BASIS if beam else WAVE_BASIS
    elif analysis.coupling is not None:  # the coupled system's eigenvectors: the member's part and the lumped
        from vibcalc.analysis.continuum.coupled_shapes import coupled_vectors

        found = coupled_vectors(analysis, stiffness, mass)
        for i, md in enumerate(analysis.modes):
            f = _interpolant(found.model, found.member[:, i])
            rows.append((md, f, None, found.norms[i], found.words[i]))
            lumped.append((found.lumped[:, i], found.shares[i]))
        assert analysis.convergence is not None
        formula = (
            f"the coupled finite-element model's eigenvector ({analysis.convergence.elements[-1]} "
            f"{analysis.convergence.element} elements and the lumped coordinates), the member's part interpolated "
            "by the elements' shape functions"
        )
    else:
        table = analysis.convergence  # None when only rigid-body modes were asked for: the finest mesh then
        finest = table.elements[-1] if table is not None else (WAVE_MESHES if member.kind in WAVE else BEAM_MESHES)[-1]
        element = table.element if table is not None else ("linear" if member.kind in WAVE else "Hermite cubic")
        model = fe.assemble(member.kind, length, stiffness, mass, member.ends, analysis.carried, finest)
        whole = full_mass(model)
        for md, (vector, words) in zip(analysis.modes, element_vectors(model, analysis), strict=True):
            rows.append((md, _interpolant(model, vector), None, float(vector @ (whole @ vector)), words))
        formula = (
            f"the finite elements' eigenvector ({finest} {element} elements), "
            "interpolated by the elements' shape functions"
        )
    shapes = tuple(
        _shape(md, analysis.methods[md.index - 1], f, c, norm, words, stations, curve_x, length, *extra)
        for (md, f, c, norm, words), extra in zip(rows, lumped or [(None, 1.0)] * len(rows), strict=True)
    )
    coordinates = analysis.coupling.coordinates if analysis.coupling is not None else ()
    return MemberShapes(
        analysis,
        tuple(float(s) for s in stations),
        tuple(float(s) for s in curve_x),
        shapes,
        formula,
        basis,
        coordinates,
    )


def _shape(md, method, f, coefficients, norm, words, stations, curve_x, length, lumped=None, share=1.0) -> Shape:
    """Normalise f (and the lumped amplitudes beside it, in the same scale) both ways and find its nodes;
    where the member is still in the mode (its share of vᵀMv round-off), the largest lumped amplitude is 1."""
    import numpy as np

    nodes: tuple[float, ...] = ()
    if lumped is not None and share < STILL:
        peak = float(lumped[int(np.argmax(np.abs(lumped)))])
        f = _still
    else:
        _, peak = largest(f, length)
        nodes = nodes_of(f, length)
    unit = 1.0 / peak  # f·unit has its largest |φ| = 1, positive
    scale = abs(peak) / math.sqrt(norm)  # mass-normalised = scale · (f·unit)
    values = np.asarray(f(stations)) * unit
    values[np.abs(values) < TINY] = 0.0  # round-off of an exact zero (a held end, a node at a station)
    amplitudes = () if lumped is None else tuple(_clean(float(v) * unit) for v in lumped)
    return Shape(
        md.index,
        md.kind,
        md.omega,
        method,
        tuple(float(v) + 0.0 for v in values),  # + 0.0: no −0 in a table
        tuple(float(v) * scale + 0.0 for v in values),
        scale,
        nodes,
        None if coefficients is None else tuple(float(c) for c in coefficients),
        tuple(float(v) + 0.0 for v in np.asarray(f(curve_x)) * unit),
        words,
        amplitudes,
        tuple(v * scale + 0.0 for v in amplitudes),
    )


def _clean(value: float) -> float:
    """A lumped amplitude without the round-off of an exact zero, and without −0."""
    return 0.0 if abs(value) < TINY else value + 0.0


def _still(s):
    """The member's φ in a mode it takes no part in."""
    import numpy as np

    return np.zeros_like(np.asarray(s, dtype=float))


def largest(f: Callable, length: float) -> tuple[float, float]:
    """Where |f| is largest over [0, L] and f's value there (signed): each local maximum of |f| on a
    grid, refined by a bounded search; of those equally large (to 1e-6: a finite-element shape is good to
    about 1e-7), the one nearest x = 0."""
    import numpy as np
    from scipy.optimize import minimize_scalar

    grid = np.linspace(0.0, length, GRID + 1)
    v = np.abs(np.asarray(f(grid)))
    peaks = [i for i in range(GRID + 1) if (i == 0 or v[i] >= v[i - 1]) and (i == GRID or v[i] >= v[i + 1])]
    # a plateau (a rigid-body translation: every grid point a peak) is one peak, its largest point: 4000
    # bounded searches of a flat line took seconds
    runs: list[list[int]] = []
    for i in peaks:
        if runs and runs[-1][-1] == i - 1:
            runs[-1].append(i)
        else:
            runs.append([i])
    peaks = [max(run, key=lambda j: v[j]) for run in runs]
    found: list[tuple[float, float]] = []
    for i in peaks:
        at, value = float(grid[i]), float(f(np.array([grid[i]]))[0])
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, GRID)]
        best = minimize_scalar(
            lambda s: -abs(float(f(np.array([s]))[0])),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-13 * length},
        )
        refined = float(f(np.array([best.x]))[0])
        found.append((float(best.x), refined) if abs(refined) > abs(value) else (at, value))
    top = max(abs(value) for _, value in found)
    at, value = next((at, value) for at, value in found if abs(value) >= top * (1 - EQUAL))
    return at, math.copysign(top, value)  # the largest |φ|, with the sign of the peak nearest x = 0


def nodes_of(f: Callable, length: float) -> tuple[float, ...]:
    """The interior zeros of f (where it changes sign; a sign change at a grid point is one there)."""
    import numpy as np
    from scipy.optimize import brentq

    grid = np.linspace(0.0, length, GRID + 1)
    v = np.asarray(f(grid))
    floor = TINY * float(np.max(np.abs(v)))
    out: list[float] = []
    i = 1
    while i < GRID:  # interior points only: an end held at zero is not a node
        if abs(v[i]) <= floor:
            if v[i - 1] * v[i + 1] < 0:
                out.append(float(grid[i]))
            i += 1
            continue
        if i + 1 < GRID and abs(v[i + 1]) > floor and v[i] * v[i + 1] < 0:
            out.append(float(brentq(lambda s: float(f(np.array([s]))[0]), grid[i], grid[i + 1], xtol=1e-15)))
        i += 1
    return tuple(out)


def integral(mass: float, length: float) -> Callable:
    """∫₀ᴸ ρA f g dx by Gauss–Legendre (64 panels of 12 points: exact to round-off for these shapes)."""
    import numpy as np

    t, w = np.polynomial.legendre.leggauss(12)
    edges = np.linspace(0.0, length, 65)
    h = np.diff(edges)
    points = (edges[:-1, None] + (t[None, :] + 1) * h[:, None] / 2).ravel()
    weights = (w[None, :] * h[:, None] / 2).ravel()

    def inner(f: Callable, g: Callable) -> float:
        return float(mass * np.sum(weights * np.asarray(f(points)) * np.asarray(g(points))))

    return inner


def _rigid_exact(analysis: MemberAnalysis, mass: float, length: float) -> list[tuple[Callable, str]]:
    """A uniform member's rigid-body modes as functions of x."""
    inner = integral(mass, length)
    return [(_poly(p), words) for p, words in rigid_motions(analysis, length, lambda p, q: inner(_poly(p), _poly(q)))]


def _poly(p: tuple[float, float]) -> Callable:
    import numpy as np

    return lambda s: p[0] + p[1] * np.asarray(s, dtype=float)


def rigid_motions(analysis: MemberAnalysis, length: float, inner: Callable) -> list[tuple[tuple[float, float], str]]:
    """The rigid-body motions w = c₀ + c₁x the ends and springs leave free, as (c₀, c₁), made orthogonal
    in the mass ``inner`` product by Gram–Schmidt (a translation first, then a rotation about the
    centre of mass, or the rotation about the one point held), with what each is in words."""
    import numpy as np

    member = analysis.member
    if not analysis.rigid:
        return []
    if member.kind in WAVE:
        return [((1.0, 0.0), "the member moving as a whole")]
    rows = []
    for end, at in zip(member.ends, (0.0, length), strict=True):
        condition = beam_end(end)
        if condition in ("clamped", "pinned"):
            rows.append([1.0, at])
        if condition in ("clamped", "sliding"):
            rows.append([0.0, 1.0])
    rows += [[1.0, p] for kind, _, p in analysis.carried if kind == "spring"]
    candidates: list[tuple[float, float]] = [(1.0, 0.0), (0.0, 1.0)]
    if rows:
        _, singular, vh = np.linalg.svd(np.array(rows))
        rank = int(np.sum(singular > 1e-12 * singular[0]))
        candidates = [(float(vh[i][0]), float(vh[i][1])) for i in range(rank, 2)]
    if len(candidates) != analysis.rigid:
        raise ArithmeticError(f"{len(candidates)} rigid motions, not {analysis.rigid}")
    basis: list[tuple[float, float]] = []
    for p in candidates:
        for q in basis:
            r = inner(p, q) / inner(q, q)
            p = (p[0] - r * q[0], p[1] - r * q[1])
        basis.append(p)
    out = []
    for p in basis:
        if abs(p[1]) * length < TINY * abs(p[0]):
            out.append(((p[0], 0.0), "translation"))
        else:
            out.append((p, f"rotation about x = {-p[0] / p[1]:.6g}"))
    return out


def element_vectors(model: fe.Model, analysis: MemberAnalysis) -> list[tuple[Any, str]]:
    """Each mode's nodal vector (every degree of freedom, the held ones 0) on ``model`` with what a rigid-body
    one is: the eigenvectors, checked to belong to the modes' ω² and to be simple (an ArithmeticError, never
    a wrong shape), and the rigid-body motions orthogonal in the mass."""
    lams, vecs = fe.vectors(model, len(analysis.modes) + 1)  # one more: a repeated last one is seen
    rigid = rigid_vectors(model, analysis)
    out = []
    for i, md in enumerate(analysis.modes):
        if md.kind == "rigid-body":
            out.append(rigid[i])
            continue
        assert md.omega is not None
        lam = md.omega**2
        if abs(lams[i] - lam) > 1e-8 * lam:
            raise ArithmeticError(f"mode {md.index}: the eigenvector's λ {lams[i]} is not ω² = {lam}")
        if any(abs(lams[j] - lam) < 1e-8 * lam for j in (i - 1, i + 1) if 0 <= j < len(lams)):
            raise ArithmeticError(f"mode {md.index}: a repeated frequency, its shape is not unique")
        vector = vecs[:, i]
        if model.strain is not None:  # Newton's steps with K as strains (inverse iteration keeps ε·λ_max/gap)
            import numpy as np

            free = np.array(model.free, dtype=int)
            vector = vector.copy()
            vector[free] = fe.refined_vectors(
                model.stiffness, model.mass, model.strain, model.weights, vector[free, None]
            )[:, 0]
        out.append((vector, ""))
    return out


def full_mass(model: fe.Model):
    """M on every degree of freedom of the nodes (the held ones' rows and columns zero)."""
    import numpy as np
    from scipy import sparse

    size = model.per * len(model.nodes)
    free = np.array(model.free, dtype=int)
    expand = sparse.csc_matrix((np.ones(len(free)), (free, np.arange(len(free)))), shape=(size, len(free)))
    return expand @ model.mass @ expand.T


def rigid_vectors(model: fe.Model, analysis: MemberAnalysis) -> list[tuple[Any, str]]:
    """The finite elements' rigid-body modes as nodal vectors (w = c₀ + c₁x and a beam's slope c₁),
    orthogonal in the finite elements' mass (which holds the carried masses)."""
    import numpy as np

    x = np.array(model.nodes)
    mass = full_mass(model)

    def vector(p):
        if model.per == 1:
            return p[0] + p[1] * x
        out = np.zeros(2 * len(x))
        out[0::2], out[1::2] = p[0] + p[1] * x, p[1]
        return out

    def inner(p, q) -> float:
        return float(vector(p) @ (mass @ vector(q)))

    return [(vector(p), words) for p, words in rigid_motions(analysis, float(x[-1]), inner)]


def rigid_body_vectors(model: fe.Model, analysis: MemberAnalysis) -> Any:
    """The finite-element ``model``'s rigid-body modes on its free degrees of freedom (columns), mass-normalised
    and orthogonal in its mass: a translation, then the rotation about the centre of mass (or about the one
    point held). ``simulate`` starts along these: an eigensolver's null vectors are any mix of them."""
    import numpy as np

    free = np.array(model.free, dtype=int)
    columns = [vector[free] for vector, _ in rigid_vectors(model, analysis)]
    out = np.zeros((len(free), len(columns)))
    for j, v in enumerate(columns):
        out[:, j] = v / np.sqrt(float(v @ (model.mass @ v)))
    return out


def _interpolant(model: fe.Model, vector) -> Callable:
    """The finite-element field of the nodal ``vector``: linear, or Hermite cubic (deflection and slope)."""
    import numpy as np

    x = np.array(model.nodes)

    def field(s):
        s = np.asarray(s, dtype=float)
        e = np.clip(np.searchsorted(x, s, side="right") - 1, 0, len(x) - 2)
        h = x[e + 1] - x[e]
        t = (s - x[e]) / h
        if model.per == 1:
            return vector[e] * (1 - t) + vector[e + 1] * t
        w0, r0, w1, r1 = vector[2 * e], vector[2 * e + 1], vector[2 * e + 2], vector[2 * e + 3]
        return (
            w0 * (1 - 3 * t**2 + 2 * t**3)
            + r0 * h * (t - 2 * t**2 + t**3)
            + w1 * (3 * t**2 - 2 * t**3)
            + r1 * h * (t**3 - t**2)
        )

    return field
