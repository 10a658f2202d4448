"""The refined points of a sweep: where the stability changes, and the critical speeds of a Campbell diagram.

Where the system changes stability between two neighbouring grid points the change is refined by root
finding (``scipy.optimize.brentq``) on the lambdified functions: det K for a divergence (ω² through zero),
the largest real part of the eigenvalues for damped flutter, and bisection on "some eigenvalue has a
positive real part" where that part only grows from zero (flutter of an undamped gyroscopic or circulatory
system). When a rotation rate is swept, the critical speeds where a mode's ω meets nΩ are refined the
same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from vibcalc.analysis.sweep.build import SweepSystem, numeric
from vibcalc.analysis.sweep.grid import Axis
from vibcalc.analysis.sweep.numbers import ZERO, Chunk, evaluate_chunk, newton_point

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np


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
    omega: float | None = None  # ω there [rad/s] (a critical speed's, or the pair's at a Hopf onset)
    hopf: bool = False  # a complex pair crossing Re s = 0 transversally (damped): a Hopf onset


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
            found = newton_point(self.num, q_near, p)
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


def grid_lines(axes: list[Axis], ps: np.ndarray, axis: int) -> list[np.ndarray]:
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


def refined_crossings(
    system: SweepSystem,
    axes: list[Axis],
    ps: np.ndarray,
    qs: np.ndarray,
    moving: bool,
    chunk: Chunk,
    stable: np.ndarray,
    rate: str | None,
    orders: tuple[int, ...],
) -> tuple[list[Crossing], list[float]]:
    """The stability changes between neighbouring grid points and (with ``rate``) the critical speeds, refined;
    and the rates where ω = |s| meets nΩ for a pair that grows, or (no damping) a flutter pair off the
    imaginary axis: not critical speeds, since |s| is no frequency of oscillation there."""
    import numpy as np

    names = [a.name for a in axes]
    axis = names.index(rate) if rate else 0
    out: list[Crossing] = []
    growing: list[float] = []
    undamped = _nothing_dissipates(system)  # then a pair off the imaginary axis is a flutter pair
    for rows in grid_lines(axes, ps, axis):
        fixed_p = ps[rows[0]].copy()
        line = _Line(system, axis, fixed_p, moving)
        fixed = tuple((names[k], float(fixed_p[k])) for k in range(len(names)) if k != axis)
        xs = ps[rows, axis]
        # the neighbours whose stability differs, found at once (a loop over a million pairs took 1.3 s)
        for i in np.flatnonzero(stable[rows[:-1]] != stable[rows[1:]]).tolist():
            r0, r1 = rows[i], rows[i + 1]
            a, b = float(xs[i]), float(xs[i + 1])
            q_near = qs[r0]
            value, how, omega = _refine_stability(line, a, b, q_near)
            kind = "stable" if stable[r1] else "unstable"
            out.append(Crossing(kind, names[axis], value, how, fixed, omega=omega, hopf=omega is not None))
        if rate is None:
            continue
        for mode in range(chunk.omega.shape[1]):
            w = chunk.omega[rows, mode]
            for n in orders:
                g = w - n * xs
                left, right = g[:-1], g[1:]
                with np.errstate(invalid="ignore", over="ignore"):
                    signs_meet = ~(left * right > 0) & ~((left == 0) & (np.arange(len(left)) > 0))
                for i in np.flatnonzero(np.isfinite(left) & np.isfinite(right) & signs_meet).tolist():
                    a, b = float(xs[i]), float(xs[i + 1])
                    q_near = qs[rows[i]]

                    def f(x: float, mode: int = mode, n: int = n, q_near: Any = q_near, line: _Line = line) -> float:
                        return float(line.chunk(x, q_near).omega[0, mode] - n * x)

                    x = _root(f, a, b, float(g[i]), float(g[i + 1]))
                    if x is None or x == 0:
                        continue
                    sigma = float(line.chunk(x, q_near).growth[0, mode])
                    if sigma > 0 or (sigma != 0 and undamped):
                        growing.append(x)  # a growing pair, or a flutter pair without damping: |s| is no frequency
                        continue
                    out.append(
                        Crossing(
                            "critical speed", names[axis], x, order_label(n, names[axis]), fixed, mode + 1, n, n * x
                        )
                    )
    # per line of the other parameter: the stability changes, then the critical speeds, each in increasing order
    out.sort(key=lambda c: (c.fixed, c.kind == "critical speed", c.value))
    return out, sorted(set(growing))


def _nothing_dissipates(system: SweepSystem) -> bool:
    """Whether the sweep's system has no damping matrix at all: then a pair off the imaginary axis is a flutter
    pair (its roots mirrored). A lossless one (rolling constraints) is not: a bicycle's weave crosses as a Hopf
    onset, nothing mirrored beside it."""
    return bool(system.damping.is_zero_matrix)  # lossless rolling terms promise no mirror of the roots


_LOWEST: dict[str, Any] = {}


def _lowest_coefficient(line: _Line) -> Any:
    """The lowest coefficient in s of det(s²M + s(C + G) + K) that is not identically zero, as a function of
    the line's parameter (None: more than 4 coordinates, or matrices that depend on the coordinates).
    Its sign change is a real eigenvalue through zero, found to round-off even where rigid modes make
    det K vanish everywhere and the eigenvalues near zero carry round-off of ~1e-7 (a Jordan block)."""
    import numpy as np
    import sympy as sp

    from vibcalc.analysis.support import lambdify_numeric

    system = line.system
    matrices = (system.mass, system.damping, system.gyroscopic, system.stiffness)
    if system.mass.shape[0] > 4 or any(X.free_symbols - set(system.p) for X in matrices):
        return None
    key = system.key
    if key not in _LOWEST:
        s = sp.Dummy("s")
        P = s**2 * system.mass + s * (system.damping + system.gyroscopic) + system.stiffness
        polynomial = sp.Poly(sp.expand(P.det(method="berkowitz")), s)
        terms = [sp.expand(c) for c in reversed(polynomial.all_coeffs())]
        first = next((c for c in terms if c != 0), None)
        if len(_LOWEST) >= 8:
            _LOWEST.clear()
        _LOWEST[key] = None if first is None else lambdify_numeric(system.p, first)
    fn = _LOWEST[key]
    if fn is None:
        return None

    def at(x: float) -> float:
        p = line.fixed.copy()
        p[line.axis] = x
        with np.errstate(all="ignore"):
            return float(fn(*p))

    return at


def _hopf_frequency(line: _Line, x: float, q_near: np.ndarray) -> float | None:
    """ω = |Im s| of the pair on the imaginary axis at x (None: the crossing eigenvalue is real there)."""
    import numpy as np

    c = line.chunk(x, q_near, raw=True)
    mode = int(np.argmax(c.growth[0]))
    omega = float(c.omega[0, mode])
    return omega if math.isfinite(omega) and omega > 0 else None


def _refine_stability(line: _Line, a: float, b: float, q_near: np.ndarray) -> tuple[float, str, float | None]:
    """Where the stability changes between a and b, how (divergence or flutter), and the pair's ω there when
    it is a Hopf onset: a complex pair of a damped system crossing Re s = 0 (an undamped system's flutter,
    two frequencies meeting on the imaginary axis, is not one)."""
    import numpy as np

    ca, cb = line.chunk(a, q_near), line.chunk(b, q_near)
    unstable_end = ca if np.any(ca.growth > 0) else cb
    # a divergence: an unstable mode without a frequency (a real eigenvalue through zero)
    how = "divergence" if np.any((unstable_end.growth > 0) & np.isnan(unstable_end.omega)) else "flutter"
    da, db = line.det_k(a, q_near), line.det_k(b, q_near)
    if how == "divergence" and math.isfinite(da) and math.isfinite(db) and da * db < 0:
        x = _root(lambda x: line.det_k(x, q_near), a, b, da, db)
        if x is not None:
            return x, how, None
    if how == "divergence" and da == 0 and db == 0 and not line.moving:
        # rigid modes (det K ≡ 0): the real root through zero is where the lowest coefficient of
        # det(s²M + s(C + G) + K) that does not vanish identically changes sign
        lowest = _lowest_coefficient(line)
        if lowest is not None:
            x = _root(lowest, a, b, lowest(a), lowest(b))
            if x is not None:
                return x, how, None

    def largest(x: float) -> float:
        return float(np.max(line.chunk(x, q_near, raw=True).growth))

    # raw real parts against a threshold far below the grid's. With damping, round-off is ~1e-16 of
    # the scale and the real part crosses zero linearly: 1e-13 places the crossing to ~1e-13. Without
    # damping the real part grows from zero as a square root where two frequencies meet (a nearly
    # defective eigenvalue, whose round-off is larger, ~1e-13): 1e-10 costs nothing there.
    damped = not _nothing_dissipates(line.system)
    threshold = 1e-13 if damped else 1e-10

    def found(x: float) -> tuple[float, str, float | None]:
        return x, how, _hopf_frequency(line, x, q_near) if how == "flutter" and damped else None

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
            return found(x)
    return found(_bisect(unstable, a, b))


def order_label(n: int, rate: str) -> str:
    """The label of the Campbell line ω = n·rate."""
    return f"ω = {rate}" if n == 1 else f"ω = {n}·{rate}"
