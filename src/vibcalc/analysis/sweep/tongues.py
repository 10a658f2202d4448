"""The tongues' boundaries of a Floquet sweep, refined between grid points of different stability.

All boundaries of the grid at once: by regula falsi (Illinois) on det(Φ − I) or det(Φ + I) where one of them
changes sign (a multiplier through +1 or −1, the boundaries of the Mathieu tongues), otherwise by bisection on the
stability itself (a combination resonance, two multipliers meeting off the real axis). Each line is integrated
with the fixed steps its two grid points settled at.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from vibcalc.analysis.sweep.monodromy import FloquetChunk, compiled, fixed_steps, floquet_chunk, periods, unstable
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc.analysis.sweep.coefficients import PeriodicSystem


def _signed(chunk: FloquetChunk, sign: int) -> np.ndarray:
    """det(Φ − sign·I) per point: zero where a multiplier passes through sign (±1)."""
    import numpy as np

    n2 = chunk.monodromy.shape[1]
    return np.linalg.det(chunk.monodromy - sign * np.eye(n2))


def tongue_boundaries(
    system: PeriodicSystem,
    lines: list[tuple[np.ndarray, int, float, float, int]],
    deadline: Deadline | None = None,
) -> list[tuple[float, str]]:
    """Where the stability changes between a and b on each line (fixed parameters, the index of the moving one,
    a, b, the fixed steps both ends settled at, 0 if one was integrated alone): by regula falsi on det(Φ ∓ I)
    when one changes sign, else by bisection on the stability; all lines at once, each with its ends' steps.
    Returns (value, how) per line, how "multiplier +1", "multiplier −1" or "multipliers meet"."""
    import numpy as np

    if not lines:
        return []
    num = compiled(system)
    base = np.array([line[0] for line in lines], dtype=float)
    axis = np.array([line[1] for line in lines])
    lo = np.array([line[2] for line in lines], dtype=float)
    hi = np.array([line[3] for line in lines], dtype=float)
    settled = np.array([line[4] for line in lines], dtype=np.int64)
    rows = np.arange(len(lines))

    def at(x: np.ndarray, which: np.ndarray) -> FloquetChunk:
        if deadline is not None:
            deadline.check()
        p = base[which].copy()
        p[np.arange(which.size), axis[which]] = x
        N = settled[which]
        alone = N == 0
        if np.all(alone):
            return floquet_chunk(system, p, deadline)
        T = periods(system, p)
        Phi = np.empty((p.shape[0], 2 * num.n, 2 * num.n))
        Phi[~alone] = fixed_steps(num, p[~alone], T[~alone], N[~alone])
        if np.any(alone):
            Phi[alone] = floquet_chunk(system, p[alone], deadline).monodromy
        mu = np.linalg.eigvals(Phi)
        return FloquetChunk(T, mu, Phi, N)

    ends_a, ends_b = at(lo, rows), at(hi, rows)
    ua = unstable(ends_a)
    how = np.array(["multipliers meet"] * len(lines), dtype=object)
    fa = np.full(len(lines), np.nan)
    fb = np.full(len(lines), np.nan)
    sign = np.zeros(len(lines), dtype=int)
    for s, label in ((1, "multiplier +1"), (-1, "multiplier −1")):
        da, db = _signed(ends_a, s), _signed(ends_b, s)
        pick = (sign == 0) & (np.sign(da) * np.sign(db) < 0)
        sign[pick], how[pick], fa[pick], fb[pick] = s, label, da[pick], db[pick]
    a, b = lo.copy(), hi.copy()
    side = np.zeros(len(lines), dtype=int)  # Illinois: which end was kept last time
    for _ in range(200):
        width = np.abs(b - a) > 1e-13 * np.maximum(1.0, np.maximum(np.abs(a), np.abs(b)))
        live = np.nonzero(width)[0]
        if not live.size:
            break
        smooth = live[sign[live] != 0]
        rough = live[sign[live] == 0]
        x = np.empty(len(lines))
        with np.errstate(all="ignore"):
            x[smooth] = b[smooth] - fb[smooth] * (b[smooth] - a[smooth]) / (fb[smooth] - fa[smooth])
        x[rough] = (a[rough] + b[rough]) / 2
        bad = ~((np.minimum(a, b) < x) & (x < np.maximum(a, b)))
        x[bad] = (a[bad] + b[bad]) / 2
        c = at(x[live], live)
        if smooth.size:
            k = np.searchsorted(live, smooth)
            fx = np.empty(len(lines))
            for s in (1, -1):
                mine = sign[smooth] == s
                if np.any(mine):
                    fx[smooth[mine]] = _signed(c, s)[k[mine]]
            for i in smooth:
                if fx[i] == 0:
                    a[i] = b[i] = x[i]
                elif np.sign(fx[i]) == np.sign(fb[i]):
                    b[i], fb[i] = x[i], fx[i]
                    if side[i] == 1:
                        fa[i] /= 2
                    side[i] = 1
                else:
                    a[i], fa[i] = x[i], fx[i]
                    if side[i] == -1:
                        fb[i] /= 2
                    side[i] = -1
        if rough.size:
            k = np.searchsorted(live, rough)
            ux = unstable(c)[k]
            same = ux == ua[rough]
            a[rough[same]] = x[rough[same]]
            b[rough[~same]] = x[rough[~same]]
    return [(float((a[i] + b[i]) / 2), str(how[i])) for i in range(len(lines))]
