"""Dormand and Prince's explicit Runge–Kutta method of order 8 (error estimators of orders 5 and 3, a
7th-order dense output), with the upward or downward crossings of a level by one component found on the
dense output: the steps, step-size control, first step and crossings of scipy's ``solve_ivp(...,
method="DOP853", events=...)``, written without ``scipy.integrate``.

Why it exists: importing ``scipy.integrate`` loads scipy.special, scipy.optimize and scipy.sparse.linalg
with it (≈ 0.4 s of CPU, a fifth of a 10-link pendulum's verify); verify's stacked integration of the
modes needs nothing of it but DOP853 and crossings of one coordinate, and the Floquet monodromy
(``analysis.periodic.monodromy``) DOP853 alone. The arithmetic is scipy's, operation
for operation (the same numpy calls on the same shapes, Brent's method as scipy's ``brentq``), so a run
takes the same steps and gives the same numbers; ``tests/test_dop853.py`` checks it against ``solve_ivp``
and against closed-form motions. The method's coefficients are read from scipy's own table
(``scipy/integrate/_ivp/dop853_coefficients.py``, plain numpy), not retyped.

Hairer, Nørsett and Wanner, *Solving Ordinary Differential Equations I*, §II.5 and §II.6.

>>> import numpy as np
>>> run = integrate(lambda t, y: np.array([y[1], -y[0]]), 4.0, np.array([0.0, 1.0]), 1e-10, 1e-12,
...                 [Crossing(0, 0.0, -1.0)])
>>> round(float(run.t_events[0][0]), 9)  # sin t falls through 0 at t = π
3.141592654
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from vibcalc.brent import brent

SAFETY = 0.9  # scipy's (rk.py): the asymptotic step times this
MIN_FACTOR = 0.2  # the most a step may shrink at once
MAX_FACTOR = 10.0  # and grow
ERROR_EXPONENT = -1 / 8  # the error estimator's order (7) plus one
TOO_SMALL_STEP = "Required step size is less than spacing between numbers."  # scipy's messages
REACHED_THE_END = "The solver successfully reached the end of the integration interval."


@dataclass(frozen=True)
class Crossing:
    """The times at which ``y[index]`` passes ``level`` upwards (``direction`` 1), downwards (−1) or
    either way (0), like a ``solve_ivp`` event ``y[index] - level`` with that direction."""

    index: int
    level: float
    direction: float = 0.0


@dataclass(frozen=True)
class Run:
    """An integration's outcome, named as ``solve_ivp``'s: status 0 reached the end, −1 failed (message);
    ``t_events[e]`` the times of crossing ``e``, ``y_events[e]`` the states there (one a row); ``y`` the
    state at the end; ``nfev`` the right-hand sides evaluated."""

    status: int
    message: str
    t_events: list[Any]
    y_events: list[Any]
    y: Any
    nfev: int


def _coefficients() -> Any:
    """scipy's table of the DOP853 coefficients, loaded as a plain module (it imports numpy alone), so
    that ``scipy.integrate``'s package is not imported; the package's module if the file is not there."""
    import importlib.util
    import sys
    from pathlib import Path

    name = "vibcalc._dop853_coefficients"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.find_spec("scipy")
    if spec is not None and spec.origin is not None:
        path = Path(spec.origin).parent / "integrate" / "_ivp" / "dop853_coefficients.py"
        if path.is_file():
            loaded = importlib.util.spec_from_file_location(name, path)
            if loaded is not None and loaded.loader is not None:
                module = importlib.util.module_from_spec(loaded)
                loaded.loader.exec_module(module)
                sys.modules[name] = module
                return module
    from scipy.integrate._ivp import dop853_coefficients

    return dop853_coefficients


def integrate(
    fun: Callable[[float, Any], Any],
    t_end: float,
    y0: Any,
    rtol: float,
    atol: Any,
    crossings: Sequence[Crossing] = (),
) -> Run:
    """``y' = fun(t, y)`` from ``y(0) = y0`` to ``t_end`` > 0, each step's error under ``atol`` +
    ``rtol``·|y| (a number or one per component), with the times of ``crossings``: what
    ``solve_ivp(fun, (0, t_end), y0, method="DOP853", rtol=rtol, atol=atol, events=...)`` gives."""
    import numpy as np

    c = _coefficients()
    stages = c.N_STAGES
    A, B, C = c.A[:stages, :stages], c.B, c.C[:stages]
    E3, E5, D = c.E3, c.E5, c.D
    A_extra, C_extra = c.A[stages + 1 :], c.C[stages + 1 :]
    nfev = 0

    def f(t: float, y: Any) -> Any:
        nonlocal nfev
        nfev += 1
        return np.asarray(fun(t, y), dtype=float)

    y = np.asarray(y0, dtype=float)
    n = y.size
    rtol = max(rtol, 100 * np.finfo(float).eps)  # as scipy's validate_tol raises a too small rtol
    atol = np.asarray(atol, dtype=float)
    t = 0.0
    fy = f(t, y)
    h_abs = _first_step(f, y, fy, t_end, rtol, atol)
    K = np.empty((c.N_STAGES_EXTENDED, n))
    index = np.array([e.index for e in crossings], dtype=int)
    level = np.array([e.level for e in crossings], dtype=float)
    direction = np.array([e.direction for e in crossings], dtype=float)
    t_events: list[list[float]] = [[] for _ in crossings]
    y_events: list[list[Any]] = [[] for _ in crossings]
    g = y[index] - level
    while True:
        if t == t_end:
            break
        step = _step(f, t, y, fy, h_abs, t_end, rtol, atol, A, B, C, E3, E5, K)
        if step is None:
            return Run(-1, TOO_SMALL_STEP, [np.array(x) for x in t_events], _stacked(y_events, n), y, nfev)
        t_old, y_old, f_old = t, y, fy
        t, y, fy, h_abs, h = step
        g_new = y[index] - level
        up, down = (g <= 0) & (g_new >= 0), (g >= 0) & (g_new <= 0)
        active = np.nonzero(up & (direction > 0) | down & (direction < 0) | (up | down) & (direction == 0))[0]
        if active.size:
            for s, (a, cs) in enumerate(zip(A_extra, C_extra), start=stages + 1):
                K[s] = f(t_old + cs * h, y_old + np.dot(K[:s].T, a[:s]) * h)
            delta_y = y - y_old
            F = np.empty((c.INTERPOLATOR_POWER, n))
            F[0] = delta_y
            F[1] = h * f_old - delta_y
            F[2] = 2 * delta_y - h * (fy + f_old)
            F[3:] = h * np.dot(D, K)
            for e in active:
                root = _crossing_time(F, y_old, t_old, h, int(index[e]), float(level[e]))
                t_events[e].append(root)
                y_events[e].append(_dense(F, y_old, t_old, h, root))
        g = g_new
        if t_end - t <= 0:
            break
    return Run(0, REACHED_THE_END, [np.array(x) for x in t_events], _stacked(y_events, n), y, nfev)


def _stacked(rows: list[list[Any]], n: int) -> list[Any]:
    import numpy as np

    return [np.array(r) if r else np.empty((0, n)) for r in rows]


def _first_step(f, y0, f0, t_end: float, rtol: float, atol) -> float:
    """Hairer's empirical first step (scipy's ``select_initial_step``, order 7)."""
    import numpy as np

    if y0.size == 0:
        return math.inf
    scale = atol + np.abs(y0) * rtol
    d0, d1 = _rms(y0 / scale), _rms(f0 / scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, t_end)
    f1 = f(0.0 + h0, y0 + h0 * 1.0 * f0)
    d2 = _rms((f1 - f0) / scale) / h0
    h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1 / 8)
    return min(100 * h0, h1, t_end, math.inf)


def _rms(x) -> float:
    import numpy as np

    return np.linalg.norm(x) / x.size**0.5


def _step(f, t, y, fy, h_abs, t_end, rtol, atol, A, B, C, E3, E5, K):
    """One accepted step from t (scipy's ``RungeKutta._step_impl``): (t, y, f, the next |h|, h taken),
    or None when the step would have to be smaller than the spacing of numbers at t."""
    import numpy as np

    min_step = 10 * np.abs(np.nextafter(t, np.inf) - t)
    h_abs = max(h_abs, min_step)
    rejected = False
    while True:
        if h_abs < min_step:
            return None
        t_new = t + h_abs
        if t_new - t_end > 0:
            t_new = t_end
        h = t_new - t
        h_abs = np.abs(h)
        K[0] = fy
        for s, (a, cs) in enumerate(zip(A[1:], C[1:]), start=1):
            K[s] = f(t + cs * h, y + np.dot(K[:s].T, a[:s]) * h)
        y_new = y + h * np.dot(K[: len(B)].T, B)
        f_new = f(t + h, y_new)
        K[len(B)] = f_new
        scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
        error = _error_norm(K[: len(B) + 1], h, scale, E3, E5)
        if error < 1:
            factor = MAX_FACTOR if error == 0 else min(MAX_FACTOR, SAFETY * error**ERROR_EXPONENT)
            if rejected:
                factor = min(1, factor)
            return t_new, y_new, f_new, h_abs * factor, h
        h_abs *= max(MIN_FACTOR, SAFETY * error**ERROR_EXPONENT)
        rejected = True


def _error_norm(K, h, scale, E3, E5) -> float:
    """DOP853's mix of its 5th- and 3rd-order error estimates, scaled (scipy's ``_estimate_error_norm``)."""
    import numpy as np

    err5 = np.dot(K.T, E5) / scale
    err3 = np.dot(K.T, E3) / scale
    err5_2 = np.linalg.norm(err5) ** 2
    err3_2 = np.linalg.norm(err3) ** 2
    if err5_2 == 0 and err3_2 == 0:
        return 0.0
    return np.abs(h) * err5_2 / np.sqrt((err5_2 + 0.01 * err3_2) * len(scale))


def _dense(F, y_old, t_old: float, h: float, t: float):
    """The dense output at t of the step from t_old (the whole state), as scipy's ``Dop853DenseOutput``."""
    import numpy as np

    x = (t - t_old) / h
    y = np.zeros_like(y_old)
    for i, row in enumerate(reversed(F)):
        y += row
        y *= x if i % 2 == 0 else 1 - x
    return y + y_old


def _component(F, y_old, t_old: float, h: float, k: int) -> Callable[[float], float]:
    """Component k of the dense output as a function of t (the same operations as :func:`_dense`)."""
    rows = [float(v) for v in F[::-1, k]]
    start = float(y_old[k])

    def value(t: float) -> float:
        x = (t - t_old) / h
        y = 0.0
        for i, r in enumerate(rows):
            y += r
            y *= x if i % 2 == 0 else 1 - x
        return y + start

    return value


def _crossing_time(F, y_old, t_old: float, h: float, k: int, level: float) -> float:
    """Where component k of the step's dense output meets ``level`` (scipy's tolerances: 4 ε)."""
    component = _component(F, y_old, t_old, h, k)
    eps = 2.220446049250313e-16
    return brent(lambda s: component(s) - level, t_old, t_old + h, 4 * eps, 4 * eps)
