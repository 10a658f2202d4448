"""Parameter sweeps: ω, ζ and the growth rate of every mode as one or two parameters vary.

M(p), C(p), G(p), K(p) are built **once** in symbols — in the generalized
coordinates q and the swept parameters p, every other parameter at its value —
and lambdified; a grid is then evaluated as stacked numpy arrays
((points, n, n) matrices, one ``eigh``/``eig`` call per chunk). When the
equilibrium the analysis chose at the first grid point satisfies the static
equations at every grid point it is kept; otherwise it is followed point by
point by Newton's method, each point starting from the one before.

Where the system changes stability between two neighbouring grid points the
change is refined by root finding (``scipy.optimize.brentq``) on the
lambdified functions: det K for a divergence (ω² through zero), the largest
real part of the eigenvalues for damped flutter, and bisection on
"some eigenvalue has a positive real part" where that part only grows from
zero (flutter of an undamped gyroscopic or circulatory system). When a
rotation rate is swept, the critical speeds where a mode's ω meets nΩ are
refined the same way (Campbell diagram).

The per-chunk evaluation :func:`evaluate_chunk` is a pure function of
(:class:`SweepSystem`, chunk of the grid), so a caller may map it over
processes or a cluster; the results are the same numbers.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.deadline import Deadline
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.figure import Band, Figure, Marker, Panel, Series

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc import model as m

#: The most grid points one sweep evaluates (all axes together).
MAX_POINTS = 1_000_000
#: Points per chunk of the vectorized evaluation (and per task with --jobs/--dask).
CHUNK = 20_000
#: ω = nΩ lines of a Campbell diagram, by default.
DEFAULT_ORDERS = (1, 2)
#: Relative size below which an eigenvalue's real part (or ω²) is zero.
ZERO = 1e-9


# ---- the grid ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Axis:
    """One swept parameter and its values."""

    name: str
    values: tuple[float, ...]
    log: bool = False


def _number(text: str, what: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(
            f"sweep {spec}: {what} {text!r} is not a number",
            hint="write name=start:stop:step or name=start:stop:Nn (N points), e.g. k=100:1000:50 or k=1:1e3:61n",
        ) from None
    if not math.isfinite(value):
        raise UsageError(f"sweep {spec}: {what} must be finite, got {text!r}")
    return value


def parse_axis(spec: str, log: bool = False) -> Axis:
    """``name=start:stop:step``, ``name=start:stop:Nn`` (N points) or ``name=start:stop`` (101 points).

    With ``log`` the points are spaced evenly in log(value) (the count form only,
    start and stop > 0). A step form includes ``stop`` when it lands on it.

    >>> parse_axis("k=100:200:50").values
    (100.0, 150.0, 200.0)
    >>> parse_axis("w=1:100:3n", log=True).values
    (1.0, 10.0, 100.0)
    """
    import numpy as np

    name, eq, rng = spec.partition("=")
    name = name.strip()
    if not eq or not name.isidentifier():
        raise UsageError(
            f"sweep: expected name=start:stop:step, got {spec!r}",
            hint="e.g. k=100:1000:50 (a step) or k=100:1000:19n (19 points)",
        )
    parts = rng.split(":")
    if len(parts) not in (2, 3):
        raise UsageError(
            f"sweep {spec}: expected start:stop:step or start:stop:Nn after '='",
            hint="e.g. k=100:1000:50 (a step) or k=100:1000:19n (19 points)",
        )
    start = _number(parts[0], "the start", spec)
    stop = _number(parts[1], "the stop", spec)
    if stop <= start:
        raise UsageError(f"sweep {spec}: the stop must be greater than the start")
    third = parts[2].strip() if len(parts) == 3 else "101n"
    if third.endswith("n"):
        try:
            count = int(third[:-1])
        except ValueError:
            raise UsageError(f"sweep {spec}: {third!r} is not a count of points (like 50n)") from None
        if count < 2:
            raise UsageError(f"sweep {spec}: at least 2 points are needed, got {count}")
        if count > MAX_POINTS:
            raise UsageError(f"sweep {spec}: {count} points is more than the cap of {MAX_POINTS}")
        if log:
            if start <= 0:
                raise UsageError(f"sweep {spec}: --log needs a start above 0")
            values = np.geomspace(start, stop, count)
        else:
            values = np.linspace(start, stop, count)
    else:
        if log:
            raise UsageError(
                f"sweep {spec}: --log needs a count of points, not a step",
                hint=f"e.g. {name}={parts[0]}:{parts[1]}:50n",
            )
        step = _number(third, "the step", spec)
        if step <= 0:
            raise UsageError(f"sweep {spec}: the step must be positive")
        count = math.floor((stop - start) / step * (1 + 1e-12)) + 1
        if count > MAX_POINTS:
            raise UsageError(f"sweep {spec}: {count} points is more than the cap of {MAX_POINTS}")
        if count < 2:
            raise UsageError(f"sweep {spec}: the step is larger than the range")
        values = start + step * np.arange(count, dtype=float)
    return Axis(name, tuple(float(v) for v in values), log)


def check_grid(axes: list[Axis]) -> None:
    """One or two distinct parameters, at most :data:`MAX_POINTS` points in all."""
    if not axes:
        raise UsageError("sweep: give a parameter range, e.g. k=100:1000:50")
    if len(axes) > 2:
        raise UsageError("sweep: at most two parameters at once")
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise UsageError(f"sweep: '{names[0]}' is swept twice")
    total = math.prod(len(a.values) for a in axes)
    if total > MAX_POINTS:
        raise UsageError(
            f"sweep: {total} grid points is more than the cap of {MAX_POINTS}",
            hint="use a coarser step or fewer points",
        )


def load_swept(
    text: str, name: str, overrides: dict[str, str] | None, about: dict[str, str] | None, axes: list[Axis]
) -> m.Problem:
    """The problem with the swept parameters at their first grid value (``--set`` for the others).

    Refuses a swept parameter that another parameter's value is computed from
    (``k = 4*m`` while sweeping ``m``): the file's values are numbers once read,
    so ``k`` would stay at the file's number instead of following ``m``.
    """
    from vibcalc.lang.build import load

    overrides = dict(overrides or {})
    for axis in axes:
        if axis.name in overrides:
            raise UsageError(f"--set {axis.name}=...: '{axis.name}' is swept; give it one or the other")
    plain = load(text, name, overrides, about)
    known = {p.name for p in plain.parameters}
    for axis in axes:
        if axis.name not in known:
            import difflib

            close = difflib.get_close_matches(axis.name, sorted(known), n=1)
            raise UsageError(
                f"sweep {axis.name}=...: '{axis.name}' is not a parameter of {plain.source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its parameters are: " + (", ".join(known) or "none"),
                code="E401",
            )
    first = load(text, name, {**overrides, **{a.name: repr(float(a.values[0])) for a in axes}}, about)
    last = load(text, name, {**overrides, **{a.name: repr(float(a.values[-1])) for a in axes}}, about)
    swept = {a.name for a in axes}
    for before, after in zip(first.parameters, last.parameters):
        if before.name not in swept and before.value != after.value:
            raise PhysicsError(
                f"the value of '{before.name}' is computed from a swept parameter in the file: "
                f"the sweep would keep '{before.name}' at one number instead of letting it follow",
                before.span,
                hint=f"write '{before.name}' without a value and its expression where it is used, "
                f"or sweep '{before.name}' too",
                source=first.source,
            )
    if len(first.coordinates) != len(last.coordinates) or len(first.elements) != len(last.elements):
        raise PhysicsError(
            "the swept parameter changes the model itself (a loop bound or a count)",
            hint="sweep a parameter that is a physical value",
            source=first.source,
        )
    return first


# ---- the system in symbols ---------------------------------------------------------------------


@dataclass(frozen=True)
class SweepSystem:
    """M, C, G, K and the static equations in the coordinates and the swept parameters (picklable)."""

    coordinates: tuple[str, ...]
    parameters: tuple[str, ...]
    q: tuple  # plain symbols
    p: tuple  # plain symbols of the swept parameters
    mass: sp.Matrix
    damping: sp.Matrix
    gyroscopic: sp.Matrix
    stiffness: sp.Matrix
    gradient: tuple  # the static equations' left side
    hessian: sp.Matrix  # their Jacobian in q
    equilibrium: tuple[float, ...]  # the equilibrium chosen at the first grid point
    undamped: bool  # C = G = 0 and K symmetric: eigh on (K, M)
    key: str = ""  # a digest of the expressions (a cache key for the lambdified functions)


def _digest(*parts: Any) -> str:
    return hashlib.sha256("\x00".join(sp.srepr(p) for p in parts).encode()).hexdigest()


def _without_values(problem: m.Problem, names: list[str]) -> m.Problem:
    """The problem with the swept parameters left as symbols."""
    import copy

    out = copy.copy(problem)
    out.parameters = [replace(p, value=None) if p.name in names else p for p in problem.parameters]
    return out


def build_system(base: m.Problem, axes: list[Axis], deadline: Deadline | None = None) -> SweepSystem:
    """The symbolic system of a sweep from ``base``: the problem with every parameter at a value,
    the swept ones at their first grid value (that is where the equilibrium is chosen)."""
    from vibcalc.analysis import Analysis
    from vibcalc.analysis.forms import static_forms
    from vibcalc.analysis.linearize import (
        circulatory_at,
        damping_matrix_at,
        gyroscopic_matrix_at,
        mass_matrix_at,
        potential_stiffness_at,
    )
    from vibcalc.analysis.support import trig_time
    from vibcalc.mechanics import Mechanics

    deadline = deadline or Deadline()
    source = base.source
    names = [a.name for a in axes]
    known = {p.name: p for p in base.parameters}
    for name in names:
        if name not in known:
            import difflib

            close = difflib.get_close_matches(name, list(known), n=1)
            raise UsageError(
                f"sweep {name}=...: '{name}' is not a parameter of {source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its parameters are: " + (", ".join(known) or "none"),
                code="E401",
            )
    missing = [p.name for p in base.parameters if p.value is None]
    if missing:
        raise PhysicsError(
            f"a sweep needs every other parameter to have a value; '{missing[0]}' has none",
            hint=f"give it one in the file or with --set {missing[0]}=...",
            source=source,
        )
    if base.steady:
        raise PhysicsError("a sweep about a steady motion ('steady') is not supported yet", source=source)

    mech = Mechanics(base, deadline)
    analysis = Analysis(mech, deadline=deadline)
    _ = analysis.linearization  # the refusals of the analysis itself (periodic coefficients, driven dampers...)
    if analysis.forms.lam:
        raise PhysicsError(
            "a sweep of a system with implicit constraints is not supported yet",
            hint="write the constraints explicitly, solved for one coordinate",
            source=source,
        )
    if analysis.condensation is not None:
        raise PhysicsError(
            "a sweep of a system with coordinates without inertia (a singular mass matrix) is not supported yet",
            source=source,
        )
    chosen = analysis.search.chosen
    q_base = {str(k): float(sp.N(v.xreplace(base.values))) for k, v in chosen.values.items()}

    free = _without_values(base, names)
    smech = Mechanics(free, deadline)
    forms = static_forms(smech, False, deadline)
    p = tuple(next(par.symbol for par in free.parameters if par.name == name) for name in names)
    # plain real symbols for p, like the coordinates (the model's parameter symbols are already plain)
    t = forms.t

    def steady(matrix: sp.Matrix) -> sp.Matrix:
        return matrix.applyfunc(lambda e: trig_time(e, t, deadline))

    point: dict = {}
    M = mass_matrix_at(forms, point, deadline)
    C = damping_matrix_at(forms, point, deadline)
    G = gyroscopic_matrix_at(forms, point, deadline)
    K = steady(potential_stiffness_at(forms, point) + circulatory_at(forms, point))
    gradient = tuple(trig_time(g, t, deadline) for g in forms.gradient)
    H = steady(forms.hessian)
    for what, matrix in (("mass", M), ("damping", C), ("gyroscopic", G), ("stiffness", K), ("static", H)):
        if matrix.has(t):
            raise PhysicsError(
                f"the {what} matrix depends on time for some value of the swept parameters",
                hint="a sweep needs steady coefficients (constant rotation, no pulsating support)",
                source=source,
            )
    allowed = set(forms.q) | set(p)
    for matrix in (M, C, G, K, H, sp.Matrix(gradient)):
        extra = matrix.free_symbols - allowed
        if extra:
            raise PhysicsError(
                f"the linearized system still holds {', '.join(sorted(map(str, extra)))} after the values are put in",
                source=source,
            )
    undamped = all(e == 0 for e in C.values()) and all(e == 0 for e in G.values()) and _symmetric(K)
    eq = tuple(q_base.get(str(qi), 0.0) for qi in forms.q)
    return SweepSystem(
        coordinates=tuple(forms.names),
        parameters=tuple(names),
        q=tuple(forms.q),
        p=p,
        mass=M,
        damping=C,
        gyroscopic=G,
        stiffness=K,
        gradient=gradient,
        hessian=H,
        equilibrium=eq,
        undamped=undamped,
        key=_digest(M, C, G, K, sp.Matrix(gradient), sp.Tuple(*p)),
    )


def _symmetric(K: sp.Matrix) -> bool:
    n = K.shape[0]
    return all(sp.expand(K[i, j] - K[j, i]) == 0 for i in range(n) for j in range(i + 1, n))


# ---- numbers -----------------------------------------------------------------------------------


class _Numeric:
    """The lambdified system: stacked matrices at many (q, p) points at once."""

    def __init__(self, system: SweepSystem):
        args = (*system.q, *system.p)
        self.n = len(system.q)
        self.system = system
        self.matrices = [
            self._compile(args, X) for X in (system.mass, system.damping + system.gyroscopic, system.stiffness)
        ]
        self.hess = self._compile(args, system.hessian)
        grad = sp.Matrix(system.gradient)
        self.grad = self._compile(args, grad)

    @staticmethod
    def _compile(args: tuple, X: sp.Matrix) -> tuple:
        entries = [(i, j, X[i, j]) for i in range(X.shape[0]) for j in range(X.shape[1]) if X[i, j] != 0]
        fn = sp.lambdify(args, [e for _, _, e in entries], modules="numpy", cse=True) if entries else None
        return X.shape, [(i, j) for i, j, _ in entries], fn

    @staticmethod
    def stack(compiled: tuple, cols: list, count: int) -> np.ndarray:
        import numpy as np

        shape, where, fn = compiled
        out = np.zeros((count, *shape))
        if fn is not None:
            with np.errstate(all="ignore"):
                for (i, j), value in zip(where, fn(*cols)):
                    out[:, i, j] = value
        return out

    def columns(self, qs: np.ndarray, ps: np.ndarray) -> list:
        return [qs[:, i] for i in range(qs.shape[1])] + [ps[:, i] for i in range(ps.shape[1])]

    def at(self, qs: np.ndarray, ps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        cols = self.columns(qs, ps)
        count = ps.shape[0]
        M, D, K = (self.stack(c, cols, count) for c in self.matrices)
        return M, D, K


_COMPILED: dict[str, _Numeric] = {}


def numeric(system: SweepSystem) -> _Numeric:
    """The lambdified system, compiled once per process (keyed by the expressions' digest)."""
    found = _COMPILED.get(system.key)
    if found is None:
        if len(_COMPILED) >= 8:
            _COMPILED.clear()
        found = _COMPILED[system.key] = _Numeric(system)
    return found


@dataclass(frozen=True)
class Chunk:
    """The numbers of a chunk of grid points (rows) for each mode (columns)."""

    omega: np.ndarray  # ω [rad/s]: √λ undamped, |s| damped; NaN for a divergence (no oscillation)
    zeta: np.ndarray  # ζ = −Re s/|s|
    growth: np.ndarray  # the largest real part of the mode's eigenvalues [1/s] (> 0: unstable)
    omega_squared: np.ndarray  # λ of K φ = λ M φ (undamped systems; NaN otherwise)


def _eigen(system: SweepSystem, M: np.ndarray, D: np.ndarray, K: np.ndarray, raw: bool = False) -> Chunk:
    """The modes from stacked matrices; ``raw``: without rounding tiny real parts to zero (for root finding)."""
    import numpy as np

    count, n = M.shape[0], M.shape[1]
    if n == 0:
        empty = np.zeros((count, 0))
        return Chunk(empty, empty, empty, empty)
    try:
        L = np.linalg.cholesky((M + np.swapaxes(M, 1, 2)) / 2)
    except np.linalg.LinAlgError:
        raise PhysicsError(
            "the mass matrix is not positive definite at some grid point: some coordinate has no inertia there"
        ) from None
    if system.undamped:
        Linv = np.linalg.inv(L)
        A = Linv @ K @ np.swapaxes(Linv, 1, 2)
        lam = np.linalg.eigvalsh((A + np.swapaxes(A, 1, 2)) / 2)
        scale = np.maximum(np.max(np.abs(lam), axis=1, keepdims=True), 1e-300)
        lam = np.where(np.abs(lam) <= ZERO * 1e-2 * scale, 0.0, lam)
        with np.errstate(invalid="ignore"):
            omega = np.where(lam >= 0, np.sqrt(np.abs(lam)), np.nan)
        growth = np.where(lam < 0, np.sqrt(np.abs(lam)), 0.0)
        return Chunk(omega, np.where(np.isnan(omega), np.nan, 0.0), growth, lam)
    Minv = np.linalg.inv(M)
    A = np.zeros((count, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -Minv @ K
    A[:, n:, n:] = -Minv @ D
    s = np.linalg.eigvals(A).astype(complex)
    scale = np.maximum(np.max(np.abs(s), axis=1, keepdims=True), 1e-300)
    is_complex = np.abs(s.imag) > ZERO * scale
    order = np.lexsort((s.real, np.abs(s.imag), np.abs(s), is_complex), axis=-1)
    s = np.take_along_axis(s, order, axis=1)
    a, b = s[:, 0::2], s[:, 1::2]
    with np.errstate(invalid="ignore", divide="ignore"):
        omega = np.sqrt(np.abs(a) * np.abs(b))
        zeta = np.where(omega > 0, -(a.real + b.real) / (2 * np.where(omega > 0, omega, 1.0)), 0.0)
    growth = np.maximum(a.real, b.real)
    if not raw:
        growth = np.where(np.abs(growth) <= ZERO * scale, 0.0, growth)
    zeta = np.where(np.abs(zeta) <= ZERO, 0.0, zeta)
    divergent = (
        (np.minimum(a.real, b.real) < -ZERO * scale)
        & (growth > 0)
        & ~np.take_along_axis(is_complex, order, axis=1)[:, 0::2]
    )
    omega = np.where(divergent, np.nan, omega)
    zeta = np.where(divergent, np.nan, zeta)
    rank = np.argsort(np.where(np.isnan(omega), -1.0, omega), axis=1, kind="stable")
    pick = lambda x: np.take_along_axis(x, rank, axis=1)  # noqa: E731
    return Chunk(pick(omega), pick(zeta), pick(growth), np.full((count, n), np.nan))


def evaluate_chunk(system: SweepSystem, qs: np.ndarray, ps: np.ndarray, raw: bool = False) -> Chunk:
    """ω, ζ and the growth rate of every mode at the grid points ``ps`` (rows), the equilibrium at ``qs``.

    A pure function of its arguments: the same numbers in any process.
    """
    num = numeric(system)
    M, D, K = num.at(qs, ps)
    return _eigen(system, M, D, K, raw)


# ---- the equilibrium along the grid --------------------------------------------------------------


def _newton(num: _Numeric, q0: np.ndarray, p: np.ndarray) -> np.ndarray | None:
    import numpy as np

    q = q0.astype(float).copy()
    pp = p.reshape(1, -1)
    for _ in range(60):
        qq = q.reshape(1, -1)
        cols = num.columns(qq, pp)
        r = num.stack(num.grad, cols, 1)[0, :, 0]
        H = num.stack(num.hess, cols, 1)[0]
        try:
            dq = np.linalg.solve(H, -r)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(dq)):
            return None
        q += dq
        if np.max(np.abs(dq)) <= 1e-13 * (1 + np.max(np.abs(q))):
            return q
    return q if np.max(np.abs(dq)) <= 1e-9 * (1 + np.max(np.abs(q))) else None


def _residual(num: _Numeric, qs: np.ndarray, ps: np.ndarray) -> tuple[float, float]:
    """max |∇V| at the points, and the size it is compared with (|H| (1 + |q|))."""
    import numpy as np

    cols = num.columns(qs, ps)
    r = num.stack(num.grad, cols, ps.shape[0])
    H = num.stack(num.hess, cols, ps.shape[0])
    size = float(np.nanmax(np.abs(H))) if H.size else 0.0
    return float(np.nanmax(np.abs(r))) if r.size else 0.0, size * (1 + float(np.max(np.abs(qs), initial=0.0)))


def equilibria(system: SweepSystem, ps: np.ndarray, names: tuple[str, ...]) -> tuple[np.ndarray, bool]:
    """The equilibrium at every grid point (rows of ``ps``, in an order where neighbours follow each
    other), and whether it moves with the parameters."""
    import numpy as np

    num = numeric(system)
    q0 = np.array(system.equilibrium, dtype=float)
    qs = np.tile(q0, (ps.shape[0], 1))
    if not system.q:
        return qs, False
    worst, size = _residual(num, qs, ps)
    if worst <= 1e-10 * max(size, 1e-300):
        return qs, False
    q = q0
    for i in range(ps.shape[0]):
        found = _newton(num, q, ps[i])
        if found is None:
            at = ", ".join(f"{n} = {v:g}" for n, v in zip(names, ps[i]))
            raise PhysicsError(
                f"the equilibrium could not be followed to {at}: it moves with the swept parameters "
                "and Newton's method lost it there",
                hint="sweep a smaller range, or start the range where the equilibrium is known ('about')",
            )
        qs[i] = q = found
    return qs, True


# ---- the result --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Crossing:
    """A point where the stability changes or a mode meets an engine order, refined by root finding."""

    kind: str  # "unstable" (stability lost), "stable" (regained), "critical speed"
    parameter: str
    value: float
    how: str  # "divergence" (ω² through 0), "flutter", or "ω = nΩ"
    fixed: tuple[tuple[str, float], ...] = ()  # the other swept parameter's value on a 2-D grid
    mode: int | None = None  # the mode (1-based, by ω) of a critical speed
    order: int | None = None  # n of ω = nΩ
    omega: float | None = None  # ω there [rad/s]


@dataclass(frozen=True)
class SweepResult:
    """A sweep's grid and numbers (rows: grid points, the first parameter varying fastest)."""

    problem: str
    coordinates: tuple[str, ...]
    axes: tuple[Axis, ...]
    grid: np.ndarray  # (points, parameters)
    equilibrium: np.ndarray  # (points, coordinates)
    omega: np.ndarray  # (points, modes)
    zeta: np.ndarray
    growth: np.ndarray
    stable: np.ndarray  # (points,) bool
    crossings: tuple[Crossing, ...]
    undamped: bool
    moving_equilibrium: bool
    campbell: str | None = None  # the rotation rate of a Campbell diagram
    orders: tuple[int, ...] = DEFAULT_ORDERS
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    @property
    def modes(self) -> int:
        return int(self.omega.shape[1])


def grid_points(axes: list[Axis] | tuple[Axis, ...]) -> np.ndarray:
    """(points, parameters): the first axis varying fastest; on two axes the first runs back and forth
    (neighbouring rows are neighbouring points, for following the equilibrium)."""
    import numpy as np

    first = np.array(axes[0].values)
    if len(axes) == 1:
        return first.reshape(-1, 1)
    rows = []
    for j, v in enumerate(axes[1].values):
        line = first if j % 2 == 0 else first[::-1]
        rows.append(np.column_stack([line, np.full(len(line), v)]))
    return np.vstack(rows)


def is_rotation_rate(problem: m.Problem, system: SweepSystem, name: str) -> bool:
    """Whether ``name`` is a rotation rate: it multiplies the time inside a prescribed motion
    (``cos(Omega*t)``), or the gyroscopic matrix depends on it and the mass matrix does not."""
    symbol = next((s for s, n in zip(system.p, system.parameters) if n == name), None)
    if symbol is None:
        return False
    if system.gyroscopic.has(symbol) and not system.mass.has(symbol):  # a mass in G (2mΩ) is in M too
        return True
    t = problem.time

    def exprs(obj: Any, depth: int = 0) -> Any:
        if isinstance(obj, sp.Basic):
            yield obj
        elif depth < 6 and isinstance(obj, (list, tuple)):
            for item in obj:
                yield from exprs(item, depth + 1)
        elif depth < 6 and hasattr(obj, "__dataclass_fields__"):
            for name_ in obj.__dataclass_fields__:
                yield from exprs(getattr(obj, name_), depth + 1)

    for e in exprs([*problem.points, *problem.elements]):
        for f in sp.preorder_traversal(e):
            if isinstance(f, (sp.sin, sp.cos)) and f.args[0].has(t) and f.args[0].has(symbol):
                return True
    return False


Mapper = Any  # callable(fn, list of (qs, ps)) -> list of Chunk, in order


def _serial(fn: Any, tasks: list) -> list:
    return [fn(*task) for task in tasks]


def evaluate_grid(system: SweepSystem, qs: np.ndarray, ps: np.ndarray, mapper: Mapper | None = None) -> Chunk:
    """Every grid point, chunk by chunk, through ``mapper`` (serial by default)."""
    import numpy as np

    tasks = [(system, qs[i : i + CHUNK], ps[i : i + CHUNK]) for i in range(0, ps.shape[0], CHUNK)]
    chunks = (mapper or _serial)(evaluate_chunk, tasks)
    return Chunk(*(np.vstack([getattr(c, f) for c in chunks]) for f in ("omega", "zeta", "growth", "omega_squared")))


def sweep(
    base: m.Problem,
    axes: list[Axis],
    *,
    campbell: str | None | bool = None,
    orders: tuple[int, ...] = DEFAULT_ORDERS,
    mapper: Mapper | None = None,
    deadline: Deadline | None = None,
) -> SweepResult:
    """The sweep of ``base`` (every parameter at a value, the swept ones at their first grid value).

    ``campbell``: the rotation rate's name, False for none, None to decide (:func:`is_rotation_rate`).
    """
    check_grid(axes)
    system = build_system(base, axes, deadline)
    ps = grid_points(axes)
    qs, moving = equilibria(system, ps, system.parameters)
    chunk = evaluate_grid(system, qs, ps, mapper)
    notes: list[str] = []
    if moving:
        notes.append("the equilibrium moves with the swept parameters: it was followed point by point (Newton)")
    rate: str | None
    if campbell is False:
        rate = None
    elif isinstance(campbell, str):
        if campbell not in system.parameters:
            raise UsageError(f"--campbell {campbell}: '{campbell}' is not a swept parameter")
        rate = campbell
    else:
        rate = next((a.name for a in axes if is_rotation_rate(base, system, a.name)), None)
    stable = _stable(chunk)
    crossings = _crossings(system, axes, ps, qs, moving, chunk, stable, rate, orders)
    if not system.undamped:
        notes.append("ω is |s|, the modulus of each eigenvalue pair s of the state-space form; ζ = −Re s/|s|")
    return SweepResult(
        problem=base.name,
        coordinates=system.coordinates,
        axes=tuple(axes),
        grid=ps,
        equilibrium=qs,
        omega=chunk.omega,
        zeta=chunk.zeta,
        growth=chunk.growth,
        stable=stable,
        crossings=tuple(crossings),
        undamped=system.undamped,
        moving_equilibrium=moving,
        campbell=rate,
        orders=tuple(orders) if rate else (),
        notes=tuple(notes),
    )


def _stable(chunk: Chunk) -> np.ndarray:
    import numpy as np

    if chunk.growth.shape[1] == 0:
        return np.ones(chunk.growth.shape[0], dtype=bool)
    return ~np.any(chunk.growth > 0, axis=1)


# ---- refinement ----------------------------------------------------------------------------------


class _Line:
    """The system along one grid line: one parameter varies, the other is fixed."""

    def __init__(self, system: SweepSystem, axis: int, fixed: np.ndarray, moving: bool):
        self.system = system
        self.num = numeric(system)
        self.axis = axis
        self.fixed = fixed
        self.moving = moving

    def point(self, x: float, q_near: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        import numpy as np

        p = self.fixed.copy()
        p[self.axis] = x
        q = q_near
        if self.moving:
            found = _newton(self.num, q_near, p)
            q = found if found is not None else np.full_like(q_near, np.nan)
        return q.reshape(1, -1), p.reshape(1, -1)

    def chunk(self, x: float, q_near: np.ndarray, raw: bool = False) -> Chunk:
        return evaluate_chunk(self.system, *self.point(x, q_near), raw=raw)

    def det_k(self, x: float, q_near: np.ndarray) -> float:
        import numpy as np

        qs, ps = self.point(x, q_near)
        M, _, K = self.num.at(qs, ps)
        return float(np.linalg.det(np.linalg.solve(M[0], K[0])))


def _root(f: Any, a: float, b: float, fa: float, fb: float) -> float | None:
    from scipy.optimize import brentq

    if not (math.isfinite(fa) and math.isfinite(fb)) or fa * fb > 0:
        return None
    if fa == 0:
        return a
    if fb == 0:
        return b
    return float(brentq(f, a, b, xtol=1e-14 * max(1.0, abs(a), abs(b)), rtol=1e-15, maxiter=200))


def _bisect(unstable: Any, a: float, b: float) -> float:
    """Where ``unstable`` flips between a (its value there) and b, to 1e-13 relative."""
    ua = unstable(a)
    for _ in range(200):
        if abs(b - a) <= 1e-13 * max(1.0, abs(a), abs(b)):
            break
        mid = (a + b) / 2
        if unstable(mid) == ua:
            a = mid
        else:
            b = mid
    return (a + b) / 2


def _lines(axes: list[Axis], ps: np.ndarray, axis: int) -> list[np.ndarray]:
    """The row indices of each grid line along ``axis`` (in increasing parameter order)."""
    import numpy as np

    if len(axes) == 1:
        return [np.arange(ps.shape[0])]
    other = 1 - axis
    out = []
    for v in axes[other].values:
        rows = np.nonzero(ps[:, other] == v)[0]
        rows = rows[np.argsort(ps[rows, axis], kind="stable")]
        out.append(rows)
    return out


def _crossings(
    system: SweepSystem,
    axes: list[Axis],
    ps: np.ndarray,
    qs: np.ndarray,
    moving: bool,
    chunk: Chunk,
    stable: np.ndarray,
    rate: str | None,
    orders: tuple[int, ...],
) -> list[Crossing]:
    import numpy as np

    names = [a.name for a in axes]
    axis = names.index(rate) if rate else 0
    out: list[Crossing] = []
    for rows in _lines(axes, ps, axis):
        fixed_p = ps[rows[0]].copy()
        line = _Line(system, axis, fixed_p, moving)
        fixed = tuple((names[k], float(fixed_p[k])) for k in range(len(names)) if k != axis)
        xs = ps[rows, axis]
        for i in range(len(rows) - 1):
            r0, r1 = rows[i], rows[i + 1]
            if stable[r0] == stable[r1]:
                continue
            a, b = float(xs[i]), float(xs[i + 1])
            q_near = qs[r0]
            value, how = _refine_stability(line, a, b, q_near)
            out.append(Crossing("stable" if stable[r1] else "unstable", names[axis], value, how, fixed))
        if rate is None:
            continue
        for mode in range(chunk.omega.shape[1]):
            w = chunk.omega[rows, mode]
            for n in orders:
                g = w - n * xs
                for i in range(len(rows) - 1):
                    if not (np.isfinite(g[i]) and np.isfinite(g[i + 1])) or g[i] * g[i + 1] > 0 or g[i] == 0 and i > 0:
                        continue
                    a, b = float(xs[i]), float(xs[i + 1])
                    q_near = qs[rows[i]]

                    def f(x: float, mode: int = mode, n: int = n, q_near: Any = q_near, line: _Line = line) -> float:
                        return float(line.chunk(x, q_near).omega[0, mode] - n * x)

                    x = _root(f, a, b, float(g[i]), float(g[i + 1]))
                    if x is None or x == 0:
                        continue
                    out.append(
                        Crossing(
                            "critical speed", names[axis], x, _order_label(n, names[axis]), fixed, mode + 1, n, n * x
                        )
                    )
    # per line of the other parameter: the stability changes, then the critical speeds, each in increasing order
    out.sort(key=lambda c: (c.fixed, c.kind == "critical speed", c.value))
    return out


def _refine_stability(line: _Line, a: float, b: float, q_near: np.ndarray) -> tuple[float, str]:
    """Where the stability changes between a and b, and how (divergence or flutter)."""
    import numpy as np

    ca, cb = line.chunk(a, q_near), line.chunk(b, q_near)
    unstable_end = ca if np.any(ca.growth > 0) else cb
    # a divergence: an unstable mode without a frequency (a real eigenvalue through zero)
    how = "divergence" if np.any((unstable_end.growth > 0) & np.isnan(unstable_end.omega)) else "flutter"
    da, db = line.det_k(a, q_near), line.det_k(b, q_near)
    if how == "divergence" and math.isfinite(da) and math.isfinite(db) and da * db < 0:
        x = _root(lambda x: line.det_k(x, q_near), a, b, da, db)
        if x is not None:
            return x, how

    def largest(x: float) -> float:
        return float(np.max(line.chunk(x, q_near, raw=True).growth))

    # raw real parts against a threshold far below the grid's. With damping, round-off is ~1e-16 of
    # the scale and the real part crosses zero linearly: 1e-13 places the crossing to ~1e-13. Without
    # damping the real part grows from zero as a square root where two frequencies meet (a nearly
    # defective eigenvalue, whose round-off is larger, ~1e-13): 1e-10 costs nothing there.
    threshold = 1e-13 if any(e != 0 for e in line.system.damping.values()) else 1e-10

    def unstable(x: float) -> bool:
        c = line.chunk(x, q_near, raw=True)
        scale = max(float(np.nanmax(np.abs(c.omega), initial=0.0)), float(np.max(np.abs(c.growth), initial=0.0)))
        return bool(np.max(c.growth) > threshold * max(scale, 1e-300))

    ga, gb = largest(a), largest(b)
    # brentq only where the stable end clearly decays (damping): an undamped system's real parts are
    # round-off (±1e-16) on the stable side, and their sign changes there are no root
    scale = max(float(np.nanmax(np.abs(ca.omega), initial=0.0)), float(np.nanmax(np.abs(cb.omega), initial=0.0)))
    decays = min(ga, gb) < -ZERO * max(scale, 1e-300)
    if decays and (ga < 0 < gb or gb < 0 < ga):
        x = _root(largest, a, b, ga, gb)
        if x is not None:
            return x, how
    return _bisect(unstable, a, b), how


# ---- the figure --------------------------------------------------------------------------------


def sweep_figure(result: SweepResult) -> Figure:
    """ω against the (first, or rotation-rate) parameter for every mode; unstable ranges as bands,
    the Campbell lines ω = nΩ dashed, the refined points as markers. On a 2-D grid, one curve per
    mode at the first value of the other parameter."""
    names = result.parameters
    axis = names.index(result.campbell) if result.campbell else 0
    rows = _lines(list(result.axes), result.grid, axis)[0]
    x = result.grid[rows, axis]
    fixed = ""
    if len(names) == 2:
        other = 1 - axis
        fixed = f" ({names[other]} = {result.grid[rows[0], other]:g})"
    series = []
    for mode in range(result.modes):
        y = result.omega[rows, mode]
        series.append(Series(f"mode {mode + 1}", tuple(map(float, x)), tuple(map(float, y))))
    for n in result.orders:
        series.append(
            Series(_order_label(n, names[axis]), tuple(map(float, x)), tuple(float(n * v) for v in x), "dashed")
        )
    bands = []
    stable = result.stable[rows]
    edges = [c.value for c in result.crossings if c.kind != "critical speed" and _on(c, result, rows, axis)]
    start = float(x[0]) if not stable[0] else None
    for edge in sorted(edges):
        if start is None:
            start = edge
        else:
            bands.append(Band(start, edge, "unstable"))
            start = None
    if start is not None:
        bands.append(Band(start, float(x[-1]), "unstable"))
    markers = []
    for c in result.crossings:
        if not _on(c, result, rows, axis):
            continue
        if c.kind == "critical speed":
            markers.append(Marker(c.value, f"critical speed {c.value:.6g} (mode {c.mode}, n = {c.order})", c.omega))
        else:
            markers.append(Marker(c.value, f"{c.kind} ({c.how})"))
    title = f"{result.problem}: {'Campbell diagram' if result.campbell else 'ω against ' + names[axis]}{fixed}"
    panel = Panel(
        title=title,
        xlabel=names[axis],
        ylabel="ω [rad/s]",
        series=tuple(series),
        logx=result.axes[axis].log,
        bands=tuple(bands),
        markers=tuple(markers),
    )
    return Figure(result.problem, (panel,))


def _on(c: Crossing, result: SweepResult, rows: np.ndarray, axis: int) -> bool:
    if not c.fixed:
        return True
    other = 1 - axis
    return all(float(result.grid[rows[0], other]) == v for _, v in c.fixed)


def _order_label(n: int, rate: str) -> str:
    return f"ω = {rate}" if n == 1 else f"ω = {n}·{rate}"
