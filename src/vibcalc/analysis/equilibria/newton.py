"""Equilibria in numbers: multi-start Newton with deflation on the static equations with the problem's values.

The starts are the ``about`` point, zero, half-turns of the angles and a fixed
spread scaled to the parameters, then half-turns of the other coordinates inside
sin/cos and each root mirrored through the origin; deflation from the reference
start finds the roots the plain starts miss. A coordinate no equation holds (a
free cart) is set to the start's value on every root; roots that differ by whole
turns and place every point alike are one equilibrium
(:func:`~vibcalc.analysis.equilibria.configuration.same_configuration`). The search stops at :data:`EQUILIBRIA_LIMIT`
equilibria (an N-link pendulum has 2^N; the report says so). Newton is
MINPACK's hybrid method, called as ``scipy.optimize.root`` would call it but
without importing ``scipy.optimize`` (:func:`_minpack`). A root is snapped to exact values where a
coordinate is 0, the start's value or a multiple of π/2. The sweep reuses
:func:`numeric_system`, :func:`initial_multipliers` and :func:`solve_from`
for warm-started solves point by point: keep their signatures.

Why it is over 400 lines: it is one search, from its starts to the list of distinct
roots, and MINPACK's loader (which spares the import of scipy.optimize) is the part
only this search uses.
"""

from __future__ import annotations

import math
from dataclasses import field
from typing import Any

import sympy as sp

from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.configuration import same_configuration
from vibcalc.analysis.equilibria.problem import Equilibrium, EquilibriumContext, multipliers_at
from vibcalc.numeric.multistart import (
    EQUILIBRIA_LIMIT,
    initial_multipliers,
    is_number,
    residual,
    roots_from,
    solve_from,
    spread,
    wrapped,
)
from vibcalc.records import record

__all__ = ["EQUILIBRIA_LIMIT", "initial_multipliers", "solve_from"]  # the sweep's (and search's) names from here


@record
class NumericStatics:
    """The static equations with the problem's values, as numpy functions of u = (q, λ)."""

    ctx: EquilibriumContext
    f: Any
    jac: Any
    angles: list  # indices of the angle coordinates in u
    n: int  # number of coordinates
    candidates: dict = field(default_factory=dict)  # start -> per coordinate, the exact values a root snaps to
    free: list = field(default_factory=list)  # indices of the coordinates no static equation holds (cyclic)
    geometry: Any = None  # q -> every point, stretch and orientation in numbers (built when first needed)
    turning: list = field(default_factory=list)  # indices of the coordinates inside sin/cos that are not angles

    def residual(self, u: Any) -> float:
        return residual(self.f, u)

    def wrapped(self, u: Any) -> Any:
        return wrapped(self.angles, u)


def numeric_system(ctx: EquilibriumContext) -> NumericStatics:
    """The static equations with the problem's values and their sparse Jacobian as numpy functions (a stacked
    program where it pays, else lambdified: :func:`~vibcalc.analysis.stacked.point_function`)."""
    from vibcalc.analysis.forms import sparse_derivatives
    from vibcalc.analysis.stacked import point_function

    forms = ctx.forms
    unknowns = list(forms.q) + list(forms.lam)
    # the generated code sees only internal names: a coordinate named 'arctan' must not shadow numpy's
    internal = internal_symbols(len(unknowns))
    renamed = dict(zip(unknowns, internal))
    equations = [
        e.xreplace(forms.values).xreplace(renamed) for e in list(forms.gradient) + list(forms.constraint_functions)
    ]
    # a stacked program where it pays (a rule on the equations alone): lambdify's printing was most of
    # this function for a big pendulum; the program does the same IEEE operations, and the small systems,
    # where it does not pay, keep lambdify's code
    f = point_function(internal, [su.numeric_ready(e) for e in equations], where_it_pays=True)
    # the Jacobian from its nonzero entries (each equation differentiated only by the unknowns it holds: the
    # same entries as the dense jacobian), each distinct entry generated once
    index = {u: j for j, u in enumerate(internal)}
    distinct: dict = {}
    places: list[tuple[int, int, int]] = []
    for i, e in enumerate(equations):
        for j, d in sparse_derivatives(e, index).items():
            places.append((i, j, distinct.setdefault(d, len(distinct))))
    entries = point_function(internal, [su.numeric_ready(d) for d in distinct], where_it_pays=True)
    shape = (len(equations), len(internal))

    def jac(u: Any) -> Any:
        import numpy as np

        values = entries(u)
        out = np.zeros(shape)
        for i, j, k in places:
            out[i, j] = values[k]
        return out

    # membership in a set: the tuple's scan compared symbols N²/2 times (a 320-link pendulum: 51,000)
    angle_set = set(forms.angle_coordinates)
    angles = [i for i, q in enumerate(forms.q) if q in angle_set]
    held = {j for _, j, _ in places}
    free = [j for j in range(len(forms.q)) if j not in held]
    trig = set().union(*(e.atoms(sp.sin, sp.cos) for e in equations)) if equations else set()
    inside = set().union(*(f.free_symbols for f in trig)) if trig else set()
    wrapped = set(angles)
    turning = [i for i, u in enumerate(internal[: len(forms.q)]) if u in inside and i not in wrapped]
    return NumericStatics(ctx, f, jac, angles, len(forms.q), free=free, turning=turning)


def internal_symbols(count: int) -> list:
    """The unknowns' names in generated code, which no problem file can shadow ('arctan' as a coordinate).

    Dummies for a few unknowns, as always (the generated code, and so every root to its last bit, stays
    the same); for many, plain symbols with a leading underscore, which no problem file can name:
    lambdify renames each Dummy argument by a substitution through all the expressions, N² work."""
    if count <= 16:
        return [sp.Dummy(f"u{i}") for i in range(count)]
    return [sp.Symbol(f"_newton_u{i}") for i in range(count)]


def starting_points(ctx: EquilibriumContext, system: NumericStatics, start: dict) -> list:
    """The starting points: the reference one, half-turns of its angles, zero, and a spread scaled to the problem
    (:func:`~vibcalc.numeric.multistart.spread`)."""
    import numpy as np

    forms = ctx.forms
    first = np.array([float(sp.N(start[q].xreplace(forms.values))) for q in forms.q], dtype=float)
    magnitudes = {abs(float(v)) for v in forms.values.values() if is_number(v) and float(v) != 0}
    return spread(system, first, magnitudes)


def numeric_roots(ctx: EquilibriumContext, system: NumericStatics, start: dict) -> list:
    """Every equilibrium the starts reach, wrapped, without repeats (a continuum only where it meets the start),
    up to :data:`EQUILIBRIA_LIMIT` of them: the search stops there (the reference start comes first)."""
    starts = starting_points(ctx, system, start)
    return roots_from(system, starts, len(ctx.forms.lam), lambda r, w: same_configuration(system, r, w))


def point_numbers(system: NumericStatics, eq: Equilibrium) -> Any | None:
    """The coordinates of ``eq`` in floats, wrapped like the numeric roots (None if some is complex or symbolic)."""
    import numpy as np

    forms = system.ctx.forms
    try:
        u = [complex(sp.N(eq.values[q].xreplace(forms.values))) for q in forms.q]
    except (TypeError, ValueError):
        return None
    if any(abs(x.imag) > 1e-9 * max(1.0, abs(x.real)) for x in u):
        return None
    return system.wrapped(np.array([x.real for x in u]))[: system.n]


def matching_equilibrium(system: NumericStatics, symbolic: list[Equilibrium], u: Any) -> Equilibrium | None:
    """The symbolic equilibrium at the numeric root ``u`` (to 1e-7 relative), or None."""
    import numpy as np

    target = u[: system.n]
    size = 1.0 + float(np.max(np.abs(target))) if system.n else 1.0
    for eq in symbolic:
        p = point_numbers(system, eq)
        if p is not None and float(np.max(np.abs(p - target))) <= 1e-7 * size:
            return eq
    return None


def root_errors(system: NumericStatics, u: Any) -> list[float]:
    """A bound on each entry of the float root ``u``: twice Newton's next correction J⁻¹f(u) (the root of
    the equations in floats is that far), plus four units in the last place of the entry (its own
    rounding and the equations'); inf where J is singular there."""
    import numpy as np

    x = np.asarray(u, dtype=float)
    with np.errstate(all="ignore"):
        f = np.asarray(system.f(x), dtype=float).ravel()
        J = np.atleast_2d(np.asarray(system.jac(x), dtype=float))
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(J))) or np.linalg.matrix_rank(J) < len(x):
        return [math.inf] * len(x)
    step = np.linalg.lstsq(J, f, rcond=None)[0]
    return [2 * abs(float(d)) + 4 * math.ulp(float(v)) for d, v in zip(step, x)]


def snap_root(ctx: EquilibriumContext, system: NumericStatics, u: Any, start: dict) -> Equilibrium:
    """The numeric root, with coordinates that are 0, the start's value or a multiple of π/2 made exact."""
    forms = ctx.forms
    values: dict = {}
    exact = True
    # the candidates and their numbers are the same for every root: found once per start
    key = tuple(start.items())
    candidates = system.candidates.get(key)
    if candidates is None:
        made: dict = {}  # the coordinates that share a start and a kind share their candidates
        angle_set = set(forms.angle_coordinates)
        candidates = system.candidates[key] = [
            made.get(kind) or made.setdefault(kind, _snap_candidates(forms, q, start[q]))
            for q in forms.q
            for kind in [(q in angle_set, start[q])]
        ]
    for i, q in enumerate(forms.q):
        x = float(u[i])
        for c, cx in candidates[i]:
            if abs(cx - x) <= 1e-9 * (1.0 + abs(x)):
                values[q] = c
                break
        else:
            values[q] = sp.Float(x, 15)
            exact = False
    if not exact:
        lam = {l_: sp.Float(float(x), 15) for l_, x in zip(forms.lam, u[system.n :])}
        errors = root_errors(system, u)
        bounds = {q: errors[i] for i, q in enumerate(forms.q) if isinstance(values[q], sp.Float)}
        bounds |= {l_: errors[system.n + j] for j, l_ in enumerate(forms.lam)}  # the multipliers' too
        return Equilibrium(values, lam, how="numeric", errors=bounds)
    if forms.lam:
        multipliers = multipliers_at(ctx, values)
        if multipliers is None:
            lam = {l_: sp.Float(float(x), 15) for l_, x in zip(forms.lam, u[system.n :])}
            return Equilibrium(values, lam, how="numeric")
        return Equilibrium(values, multipliers, how="start")
    return Equilibrium(values, {}, how="start")


def _snap_candidates(forms: Any, q: sp.Symbol, start: sp.Expr) -> list:
    """(exact value, its number) that a root's coordinate ``q`` is made: 0, the start's value, ±π/2, π."""
    candidates = [sp.Integer(0)]
    wrapped_start = start
    if q in forms.angle_coordinates and not wrapped_start.free_symbols:
        wrapped_start = su.wrap_angle(wrapped_start, forms.values)
    if not wrapped_start.xreplace(forms.values).free_symbols:
        candidates.append(wrapped_start)
    if q in forms.angle_coordinates:
        candidates += [sp.pi, sp.pi / 2, -sp.pi / 2]
    return [(c, float(sp.N(c.xreplace(forms.values)))) for c in candidates]
