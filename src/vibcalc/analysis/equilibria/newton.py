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
from vibcalc.records import record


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
        import numpy as np

        with np.errstate(all="ignore"):
            r = np.asarray(self.f(u), dtype=float).ravel()
        if not r.size:
            return 0.0
        return float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else math.inf

    def wrapped(self, u: Any) -> Any:
        import numpy as np

        u = np.array(u, dtype=float)
        for i in self.angles:
            u[i] = math.remainder(u[i], 2 * math.pi)
            if u[i] <= -math.pi + 1e-12:
                u[i] += 2 * math.pi
        return u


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
    """The starting points: the reference one, half-turns of its angles, zero, and a spread scaled to the problem."""
    import itertools

    import numpy as np

    forms = ctx.forms
    n = system.n
    first = np.array([float(sp.N(start[q].xreplace(forms.values))) for q in forms.q], dtype=float)
    points = [first, np.zeros(n)]
    # half-turns of the angles: every combination for a few angles, single ones and all at once for many
    flips = (
        [c for k in range(1, len(system.angles) + 1) for c in itertools.combinations(system.angles, k)]
        if len(system.angles) <= 4
        else [(a,) for a in system.angles] + [tuple(system.angles)]
    )
    for chosen in flips:
        for base in (first, np.zeros(n)):
            p = base.copy()
            p[list(chosen)] += math.pi
            points.append(p)
    magnitudes = {1.0} | {abs(float(v)) for v in forms.values.values() if is_number(v) and float(v) != 0}
    magnitudes |= {abs(x) for x in first if x != 0}
    scales = sorted(m for m in magnitudes if m <= 1e300)  # a spread of ±1e308 overflows (and means nothing)
    rng = np.random.default_rng(20260)  # fixed: the same starts on every run
    for scale in scales[:8]:
        for _ in range(6):
            p = rng.uniform(-scale, scale, n)
            for i in system.angles:
                p[i] = rng.uniform(-math.pi, math.pi)
            points.append(first + p if scale == 1.0 else p)
    # half-turns of the coordinates inside sin/cos that are not wrapped as angles (a spring at the joint of
    # a double pendulum turns with a - b): after the others, so the roots those find keep their order
    turning = system.turning
    flips = (
        [c for k in range(1, len(turning) + 1) for c in itertools.combinations(turning, k)]
        if len(turning) <= 4
        else [(a,) for a in turning] + [tuple(turning)]
    )
    for chosen in flips:
        p = first.copy()
        p[list(chosen)] += math.pi
        points.append(p)
    return points


def is_number(v: Any) -> bool:
    """Whether ``v`` is a finite real number."""
    try:
        float(v)
    except (TypeError, ValueError):
        return False
    return math.isfinite(float(v))


def initial_multipliers(system: NumericStatics, q0: Any, m: int) -> Any:
    """λ minimising the static residual at q0 (the equations are linear in λ)."""
    import numpy as np

    u = np.concatenate([q0, np.zeros(m)])
    if not m:
        return u
    with np.errstate(all="ignore"):
        r = np.asarray(system.f(u), dtype=float).ravel()[: system.n]
        J = np.asarray(system.jac(u), dtype=float)[: system.n, system.n :]
    if np.all(np.isfinite(r)) and np.all(np.isfinite(J)):
        u[system.n :] = np.linalg.lstsq(J, -r, rcond=None)[0]
    return u


_MINPACK: list = []


def _minpack() -> Any:
    """MINPACK's compiled hybrd/hybrj, the routines behind ``scipy.optimize.root(method="hybr")``.

    Importing ``scipy.optimize`` costs about 0.26 s of CPU and 45 MB (it loads scipy.linalg, sparse,
    special, linprog...) for two Fortran-derived routines: the extension module is loaded from its file
    alone (11 ms), as scipy's own wrapper would call it; the package is imported only if that fails.
    """
    if _MINPACK:
        return _MINPACK[0]
    module: Any = None
    try:
        import importlib.machinery
        import importlib.util
        import os

        import scipy

        folder = os.path.join(os.path.dirname(scipy.__file__), "optimize")
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = os.path.join(folder, "_minpack" + suffix)
            if os.path.exists(path):
                spec = importlib.util.spec_from_file_location("scipy.optimize._minpack", path)
                if spec is not None and spec.loader is not None:
                    candidate = importlib.util.module_from_spec(spec)
                    spec.loader.exec_module(candidate)
                    if hasattr(candidate, "_hybrd") and hasattr(candidate, "_hybrj"):
                        module = candidate
                break
    except (ImportError, OSError, AttributeError):
        module = None
    if module is None:
        try:
            from scipy.optimize import _minpack as module  # type: ignore[no-redef]
        except ImportError:
            module = None
    if module is None or not (hasattr(module, "_hybrd") and hasattr(module, "_hybrj")):
        module = _PublicRoot()  # a scipy without these private routines: its public API, the same method
    _MINPACK.append(module)
    return module


class _PublicRoot:
    """``scipy.optimize.root(method="hybr")`` behind the private routines' calls, for a scipy that no longer
    has them where :func:`_minpack` looks: the same MINPACK method through the public API, 0.26 s dearer."""

    @staticmethod
    def _hybrd(f: Any, x0: Any, args: tuple, full: int, xtol: float, maxfev: int, ml: int, mu: int, eps: float,
               factor: float, diag: Any) -> tuple:  # fmt: skip
        from scipy.optimize import root

        options = {"xtol": xtol, "maxfev": maxfev, "eps": eps, "factor": factor}
        return (root(f, x0, args=args, method="hybr", options=options).x,)

    @staticmethod
    def _hybrj(f: Any, jac: Any, x0: Any, args: tuple, full: int, col_deriv: int, xtol: float, maxfev: int,
               factor: float, diag: Any) -> tuple:  # fmt: skip
        from scipy.optimize import root

        options = {"xtol": xtol, "maxfev": maxfev, "factor": factor, "col_deriv": bool(col_deriv)}
        return (root(f, x0, args=args, jac=jac, method="hybr", options=options).x,)


def _hybr(f: Any, u0: Any, tol: float, jac: Any = None) -> Any:
    """The root ``scipy.optimize.root(f, u0, jac=jac, method="hybr", tol=tol).x`` gives (the same call
    to MINPACK's modified Powell method, with scipy's defaults: factor 100, no scaling)."""
    import numpy as np

    x0 = np.asarray(u0, dtype=float).flatten()
    n = len(x0)
    if jac is None:
        return _minpack()._hybrd(f, x0, (), 1, tol, 200 * (n + 1), -10, -10, np.finfo(float).eps, 100, None)[0]
    return _minpack()._hybrj(f, jac, x0, (), 1, 0, tol, 100 * (n + 1), 100, None)[0]


def solve_from(system: NumericStatics, u0: Any, found: list) -> Any | None:
    """Newton (MINPACK's hybrid method) from u0, deflated away from the roots already found."""
    import numpy as np

    def f(u: Any) -> Any:
        with np.errstate(all="ignore"):
            r = np.asarray(system.f(u), dtype=float).ravel()
        for known in found:
            r = r * (1.0 / float(np.sum((system.wrapped(u) - known) ** 2) + 1e-300) + 1.0)
        return r

    def residual(x: Any) -> Any:
        return np.asarray(system.f(x), dtype=float).ravel()

    def jacobian(x: Any) -> Any:
        return np.asarray(system.jac(x), dtype=float)

    try:
        with np.errstate(all="ignore"):
            u = _hybr(f, u0, 1e-13) if found else _hybr(f, u0, 1e-13, jacobian)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(u)):
        return None
    # polish without deflation
    try:
        with np.errstate(all="ignore"):
            polished = _hybr(residual, u, 1e-14, jacobian)
        if np.all(np.isfinite(polished)) and system.residual(polished) <= system.residual(u):
            u = polished
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        pass
    return u


EQUILIBRIA_LIMIT = 32  # the numeric search stops at this many equilibria (an N-link pendulum has 2^N)


def numeric_roots(ctx: EquilibriumContext, system: NumericStatics, start: dict) -> list:
    """Every equilibrium the starts reach, wrapped, without repeats (a continuum only where it meets the start),
    up to :data:`EQUILIBRIA_LIMIT` of them: the search stops there (the reference start comes first)."""
    import numpy as np

    m = len(ctx.forms.lam)
    starts = starting_points(ctx, system, start)
    scale = max(
        [1.0] + [r for p in starts[:2] if math.isfinite(r := system.residual(initial_multipliers(system, p, m)))]
    )
    tolerance = 1e-9 * scale
    roots: list = []
    isolated: list[bool] = []

    # a coordinate no static equation holds (a free cart) makes every equilibrium a line along it: each is
    # kept where the line meets the reference start, and is isolated in the other unknowns
    held = [j for j in range(len(starts[0]) + m) if j not in system.free]

    def add(u: Any, from_reference: bool) -> None:
        if u is None:
            return
        w = system.wrapped(u)
        w[system.free] = starts[0][system.free]
        size = 1.0 + float(np.max(np.abs(w[: system.n]))) if system.n else 1.0
        residual = system.residual(u)
        if residual > tolerance:
            # stiff problems: round-off in F is of the order of |J| |u| ε, not of 1
            with np.errstate(all="ignore"):
                J0 = np.asarray(system.jac(u), dtype=float)
            if not (np.all(np.isfinite(J0)) and residual <= 1e-9 * float(np.abs(J0).max()) * size):
                return
        for r in roots:
            if float(np.max(np.abs(r[: system.n] - w[: system.n]))) <= 1e-7 * size:
                return
            if same_configuration(system, r, w):
                return  # the same configuration turned by whole turns: listed once
        with np.errstate(all="ignore"):
            J = np.asarray(system.jac(w), dtype=float)
        J = J[:, held]
        # nothing held (one coordinate V does not depend on): the point is isolated in no unknown at all
        single = not held or (bool(np.all(np.isfinite(J))) and _rank(J, 1e-9 * max(1.0, np.abs(J).max())) == len(held))
        if not single and not from_reference:
            return  # a point of a continuum of equilibria: only the one nearest the start is kept
        roots.append(w)
        isolated.append(single)

    for i, p in enumerate(starts):
        if len(roots) >= EQUILIBRIA_LIMIT:
            return roots
        u0 = initial_multipliers(system, p, m)
        add(u0 if system.residual(u0) <= tolerance else solve_from(system, u0, []), i == 0)
    # each root mirrored through the origin (a hanging link and the standing one, in Cartesian coordinates)
    for r in list(roots):
        if len(roots) >= EQUILIBRIA_LIMIT:
            return roots
        if np.any(r[: system.n]):
            u0 = initial_multipliers(system, -r[: system.n], m)
            add(u0 if system.residual(u0) <= tolerance else solve_from(system, u0, []), False)
    # deflation from the reference start: roots the plain starts did not reach
    first = initial_multipliers(system, starts[0], m)
    for _ in range(4):
        if len(roots) >= EQUILIBRIA_LIMIT:
            break
        before = len(roots)
        add(solve_from(system, first, [r for r in roots]), False)
        if len(roots) == before:
            break
    return roots


def _rank(J: Any, tol: float) -> int:
    """``numpy.linalg.matrix_rank(J, tol)``; of a square diagonal J (an N-link pendulum's Hessian) from
    its diagonal, whose magnitudes are its singular values, without the SVD (50 ms at 320 links, once a root)."""
    import numpy as np

    if J.shape[0] == J.shape[1] and not np.count_nonzero(J - np.diag(np.diag(J))):
        return int(np.count_nonzero(np.abs(np.diag(J)) > tol))
    return int(np.linalg.matrix_rank(J, tol=tol))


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
        return Equilibrium(values, lam, how="numeric")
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
