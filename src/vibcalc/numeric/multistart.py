"""Equilibria in numbers, the part that needs no sympy: the starts' spread, MINPACK's hybrid method with
deflation, and the list of distinct roots the starts reach.

:mod:`vibcalc.analysis.equilibria.newton` builds a problem's static equations from sympy and calls these;
the numeric route (:mod:`vibcalc.numeric.freq`) calls them on the reader's ∇V and ∇²V, so both search
alike: the same starts, the same calls, the same roots kept. ``system`` is any object with ``f(u)``,
``jac(u)``, ``n``, ``angles``, ``free``, ``turning``, ``residual(u)`` and ``wrapped(u)``
(:class:`~vibcalc.analysis.equilibria.newton.NumericStatics`).

>>> [round(float(x), 12) for x in wrapped([0], [7.0, 7.0])]
[0.71681469282, 7.0]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any


def residual(f: Callable[[Any], Any], u: Any) -> float:
    """max |f(u)|, inf where an entry is not finite (0 for no equations)."""
    import numpy as np

    with np.errstate(all="ignore"):
        r = np.asarray(f(u), dtype=float).ravel()
    if not r.size:
        return 0.0
    return float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else math.inf


def wrapped(angles: Sequence[int], u: Any) -> Any:
    """``u`` with the entries ``angles`` wrapped into (−π, π]."""
    import numpy as np

    u = np.array(u, dtype=float)
    for i in angles:
        u[i] = math.remainder(u[i], 2 * math.pi)
        if u[i] <= -math.pi + 1e-12:
            u[i] += 2 * math.pi
    return u


def spread(system: Any, first: Any, magnitudes: set) -> list:
    """The starting points from the reference one ``first`` (the coordinates' floats): it, zero, half-turns
    of its angles, a fixed spread scaled to ``magnitudes`` (the parameters' nonzero |values|), half-turns of
    the coordinates inside sin/cos that are not angles."""
    import itertools

    import numpy as np

    n = system.n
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
    magnitudes = {1.0} | set(magnitudes)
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


def initial_multipliers(system: Any, q0: Any, m: int) -> Any:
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


def solve_from(system: Any, u0: Any, found: list) -> Any | None:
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


def roots_from(system: Any, starts: list, m: int, same: Callable[[Any, Any], bool]) -> list:
    """Every equilibrium the ``starts`` reach (``m`` multipliers after the coordinates), wrapped, without
    repeats (``same(r, w)``: two roots that are one configuration), up to :data:`EQUILIBRIA_LIMIT`."""
    import numpy as np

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
            if same(r, w):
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
