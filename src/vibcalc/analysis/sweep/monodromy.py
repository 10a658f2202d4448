"""The monodromy matrices of a Floquet sweep, a whole chunk of grid points at once.

The monodromy matrix Φ(T) of x' = A(t) x over one period is integrated in the scaled time τ = t/T (a swept
excitation frequency, a period that changes from point to point, is one integration too) with fixed steps of
the 8th-order Dormand–Prince tableau: each point starts from a step count set by its own fastest rate over the
period and doubles it until Φ(T) of N and 2N steps agree to :data:`AGREEMENT`, so the numbers of a point do not
depend on the other points of its chunk (``--jobs`` gives the same numbers). A point whose rate makes the system
stiff over a period, or that does not settle, is integrated alone by :func:`vibcalc.analysis.periodic.monodromy`
(Radau), as ``freq`` does. The stability is the one ``freq`` reports (:func:`unstable`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc.analysis.support import lambdify_numeric, numpy_modules
from vibcalc.analysis.sweep.build import compile_matrix, stack_matrix
from vibcalc.errors import PhysicsError
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc.analysis.sweep.coefficients import PeriodicSystem

#: Points per chunk of the grid (and per task with --jobs/--dask).
CHUNK = 2_000

#: Φ(T) of N and 2N steps agree to this, relative to max(1, |Φ|), or the steps are doubled.
AGREEMENT = 1e-11

#: The first step count: the fastest rate over the period times T, over this (at least :data:`FEWEST` steps).
STEP_SIZE = 0.5
FEWEST = 16
MOST = 1 << 15  # a point that has not settled by then is integrated alone (adaptive, as freq)


class _Numeric:
    """The lambdified system: A(t) for many points at once, the rates and the residual."""

    def __init__(self, system: PeriodicSystem):
        args = (system.t, *system.p)
        self.n = system.size
        self.parts = [compile_matrix(args, X) for X in (system.mass, system.damping, system.stiffness)]
        self.varies = [X.has(system.t) for X in (system.mass, system.damping, system.stiffness)]
        self.residual = compile_matrix(args, system.residual)
        self.rates = lambdify_numeric(system.p, list(system.rates), modules=numpy_modules()) if system.rates else None

    def state_matrix(self, t: np.ndarray, ps: np.ndarray) -> np.ndarray:
        """A(t) = [[0, I], [−M⁻¹K, −M⁻¹C]] at the times t (one per point) and the points ps."""
        return self.stepper(ps)(t)

    def stepper(self, ps: np.ndarray) -> Any:
        """A function of the times t (one per point) giving A(t) at the points ps; the parts of M, C and K that
        do not depend on t are evaluated once."""
        import numpy as np

        count, n = ps.shape[0], self.n
        pcols = [ps[:, i] for i in range(ps.shape[1])]
        fixed = [None if varies else stack_matrix(c, [np.zeros(count), *pcols], count) for c, varies in
                 zip(self.parts, self.varies)]  # fmt: skip
        solve: Any = np.linalg.solve
        if fixed[0] is not None:  # M constant: M⁻¹ once
            inverse = np.linalg.inv(fixed[0])
            solve = lambda _M, X: inverse @ X  # noqa: E731
        top = np.zeros((count, n, 2 * n))
        top[:, :, n:] = np.eye(n)

        def at(t: np.ndarray) -> np.ndarray:
            cols = [t, *pcols]
            M, C, K = (f if f is not None else stack_matrix(c, cols, count) for f, c in zip(fixed, self.parts))
            return np.concatenate([top, -solve(M, np.concatenate([K, C], axis=2))], axis=1)

        return at

    def residual_at(self, t: np.ndarray, ps: np.ndarray) -> np.ndarray:
        cols = [t] + [ps[:, i] for i in range(ps.shape[1])]
        return stack_matrix(self.residual, cols, ps.shape[0])[:, :, 0]

    def rate_values(self, ps: np.ndarray) -> np.ndarray:
        import numpy as np

        if self.rates is None:
            return np.zeros((ps.shape[0], 0))
        cols = [ps[:, i] for i in range(ps.shape[1])]
        with np.errstate(all="ignore"):
            out = [np.broadcast_to(np.asarray(v, dtype=float), (ps.shape[0],)) for v in self.rates(*cols)]
        return np.column_stack(out)


_COMPILED: dict[str, _Numeric] = {}


def compiled(system: PeriodicSystem) -> _Numeric:
    """The lambdified system, compiled once per process (keyed by the expressions' digest)."""
    found = _COMPILED.get(system.key)
    if found is None:
        if len(_COMPILED) >= 8:
            _COMPILED.clear()
        found = _COMPILED[system.key] = _Numeric(system)
    return found


def _where(system: PeriodicSystem, p: np.ndarray) -> str:
    return ", ".join(f"{n} = {v:g}" for n, v in zip(system.parameters, p))


def periods(system: PeriodicSystem, ps: np.ndarray) -> np.ndarray:
    """The common period T of the coefficients at each grid point (refusing where there is none)."""
    import numpy as np

    from vibcalc.analysis.periodic import common_period

    rates = np.abs(compiled(system).rate_values(ps))
    out = np.empty(ps.shape[0])
    cache: dict[tuple, float | None] = {}
    for i in range(ps.shape[0]):
        row = tuple(float(w) for w in rates[i])
        if row not in cache:
            ok = bool(row) and all(math.isfinite(w) and w > 0 for w in row)
            cache[row] = common_period(list(row)) if ok else None
        period = cache[row]
        if period is None:
            raise PhysicsError(
                f"at {_where(system, ps[i])} the coefficients have no common period "
                + ("(a rate of t is zero there)" if any(w == 0 for w in row) else "(incommensurate rates)"),
                system.line,
                hint="a Floquet sweep needs the coefficients periodic at every grid point: start the range of a "
                "swept excitation frequency above zero, and keep its rates in whole-number ratios",
            )
        out[i] = period
    return out


def check_equilibrium(system: PeriodicSystem, ps: np.ndarray, T: np.ndarray) -> None:
    """Refuse when the equilibrium does not rest at every t at some grid point (it moves with the parameters)."""
    import numpy as np

    from vibcalc.analysis.periodic import SAMPLE_TIMES

    num = compiled(system)
    for fraction in (0.0, *(s / 5.0 for s in SAMPLE_TIMES[1:])):
        r = num.residual_at(T * (fraction % 1.0), ps)
        A = num.state_matrix(T * (fraction % 1.0), ps)
        scale = 1 + np.max(np.abs(A), axis=(1, 2))
        bad = np.nonzero(~(np.max(np.abs(r), axis=1, initial=0.0) <= 1e-9 * scale))[0]
        if bad.size:
            raise PhysicsError(
                f"at {_where(system, ps[bad[0]])} the system does not rest at the equilibrium of the first grid "
                "point at every t: a Floquet sweep keeps the equilibrium fixed",
                system.line,
                hint="sweep parameters that change the coefficients, not the rest position",
            )


@dataclass(frozen=True)
class FloquetChunk:
    """The Floquet numbers of a chunk of grid points (rows)."""

    period: np.ndarray  # T [s]
    multipliers: np.ndarray  # (points, 2n) complex, largest |μ| first
    monodromy: np.ndarray  # (points, 2n, 2n)
    steps: np.ndarray  # the fixed steps each point settled at (0: integrated alone, adaptively)


_TABLEAU: list = []


def _tableau() -> tuple:
    """a, b, c of the 8th-order Dormand–Prince method (scipy's DOP853 coefficients)."""
    if not _TABLEAU:
        import numpy as np
        from scipy.integrate import DOP853 as k

        s = k.n_stages
        _TABLEAU.append((np.asarray(k.A[:s, :s]), np.asarray(k.B), np.asarray(k.C[:s])))
    return _TABLEAU[0]


#: Points × steps whose step matrices are built at once (memory: 12 stages of (2n)² doubles each).
BLOCK = 1 << 15


def fixed_steps(num: _Numeric, ps: np.ndarray, T: np.ndarray, N: np.ndarray) -> np.ndarray:
    """Φ(T) of each point by N[i] fixed steps of the 8th-order tableau (N a power of 2; ``num``: :func:`compiled`).

    The equations are linear, so one step is a matrix R_k = the step taken from the identity, which depends only
    on A(t) inside that step: every R_k of every point is built at once, and Φ(T) = R_{N−1} ⋯ R_1 R_0 is the
    product, taken pairwise."""
    import numpy as np

    a, b, c = _tableau()
    n2 = 2 * num.n
    out = np.empty((ps.shape[0], n2, n2))
    eye = np.eye(n2)
    for steps in np.unique(N):
        steps = int(steps)
        rows = np.nonzero(N == steps)[0]
        h = 1.0 / steps
        per = max(1, BLOCK // steps)
        for start in range(0, rows.size, per):
            some = rows[start : start + per]
            P = np.repeat(ps[some], steps, axis=0)
            TT = np.repeat(T[some], steps)
            k = np.tile(np.arange(steps, dtype=float), some.size)
            A_at = num.stepper(P)
            scale = (h * TT)[:, None, None]
            stages: list = []
            R = np.broadcast_to(eye, (P.shape[0], n2, n2)).copy()
            for i in range(len(c)):
                Y = eye
                for j in range(i):
                    if a[i, j] != 0:
                        Y = Y + a[i, j] * stages[j]
                stage = (A_at(TT * (k + c[i]) * h) * scale) @ Y  # h·T·A(t)·Y
                stages.append(stage)
                if b[i] != 0:
                    R += b[i] * stage
            R = R.reshape(some.size, steps, n2, n2)
            while R.shape[1] > 1:
                R = R[:, 1::2] @ R[:, 0::2]
            out[some] = R[:, 0]
    return out


def _fastest(num: _Numeric, ps: np.ndarray, T: np.ndarray) -> np.ndarray:
    """max |eig A(t)| over 16 sample times of the period, per point."""
    import numpy as np

    rho = np.zeros(ps.shape[0])
    for s in np.linspace(0.0, 1.0, 16, endpoint=False):
        with np.errstate(all="ignore"):
            rho = np.maximum(rho, np.max(np.abs(np.linalg.eigvals(num.state_matrix(T * s, ps))), axis=1))
    return rho


def floquet_chunk(system: PeriodicSystem, ps: np.ndarray, deadline: Deadline | None = None) -> FloquetChunk:
    """Φ(T), its multipliers and the period at each grid point ``ps`` (rows); a pure function of each point."""
    import numpy as np

    from vibcalc.analysis.periodic import STIFF, monodromy

    num = compiled(system)
    T = periods(system, ps)
    count, n2 = ps.shape[0], 2 * system.size
    rho = _fastest(num, ps, T) * T
    stiff = ~(rho <= STIFF)
    first = np.maximum(FEWEST, 2 ** np.ceil(np.log2(np.maximum(rho, 1.0) / STEP_SIZE))).astype(np.int64)
    Phi = np.full((count, n2, n2), np.nan)
    steps = np.zeros(count, dtype=np.int64)
    todo = np.nonzero(~stiff)[0]
    N = first[todo]
    coarse = fixed_steps(num, ps[todo], T[todo], N)
    while todo.size:
        if deadline is not None:
            deadline.check()
        fine = fixed_steps(num, ps[todo], T[todo], 2 * N)
        size = np.maximum(1.0, np.max(np.abs(fine), axis=(1, 2)))
        settled = np.max(np.abs(fine - coarse), axis=(1, 2)) <= AGREEMENT * size
        Phi[todo[settled]] = fine[settled]
        steps[todo[settled]] = 2 * N[settled]
        keep = ~settled & (2 * N < MOST)
        stiff[todo[~settled & ~keep]] = True  # not settled by MOST steps: alone, adaptive
        todo, N, coarse = todo[keep], 2 * N[keep], fine[keep]
    for i in np.nonzero(stiff)[0]:
        values = dict(zip(system.p, (float(v) for v in ps[i])))
        M, C, K = (X.xreplace(values) for X in (system.mass, system.damping, system.stiffness))
        Phi[i] = monodromy(M, C, K, system.t, float(T[i]), deadline)
    mu = np.linalg.eigvals(Phi)
    order = np.argsort(-np.abs(mu), axis=1, kind="stable")
    return FloquetChunk(T, np.take_along_axis(mu, order, axis=1), Phi, steps)


def floquet_grid(system: PeriodicSystem, ps: np.ndarray, mapper: Any = None, deadline: Deadline | None = None) -> Any:
    """Every grid point, chunk by chunk, through ``mapper`` (serial by default)."""
    import numpy as np

    tasks = [(system, ps[i : i + CHUNK]) for i in range(0, ps.shape[0], CHUNK)]
    if mapper is None:
        chunks = [floquet_chunk(s, p, deadline) for s, p in tasks]
    else:
        chunks = mapper(floquet_chunk, tasks)
    return FloquetChunk(
        *(np.concatenate([getattr(c, f) for c in chunks]) for f in ("period", "multipliers", "monodromy", "steps"))
    )


def unstable(chunk: FloquetChunk) -> np.ndarray:
    """Whether some multiplier of each point has |μ| > 1 + MULTIPLIER_TOLERANCE (as ``freq`` decides)."""
    import numpy as np

    from vibcalc.analysis.periodic import MULTIPLIER_TOLERANCE

    return np.max(np.abs(chunk.multipliers), axis=1) > 1 + MULTIPLIER_TOLERANCE


def growth_rates(chunk: FloquetChunk) -> np.ndarray:
    """The largest real part of the characteristic exponents ln(μ)/T [1/s] per point."""
    import numpy as np

    with np.errstate(divide="ignore"):
        return np.log(np.max(np.abs(chunk.multipliers), axis=1)) / chunk.period
