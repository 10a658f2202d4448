"""The sweep of a system whose coefficients are periodic in t: Floquet stability over the grid (a Strutt diagram).

:mod:`~vibcalc.analysis.sweep.coefficients` builds M(t, p), C(t, p) and K(t, p) about the equilibrium once in
symbols; :mod:`~vibcalc.analysis.sweep.monodromy` integrates the monodromy matrix Φ(T) of a whole chunk of grid
points at once, and :mod:`~vibcalc.analysis.sweep.tongues` refines the tongues' boundaries between grid points.
:func:`floquet_sweep` is the driver. The stability is the one ``freq`` reports: unstable when some multiplier has
|μ| > 1 + :data:`~vibcalc.analysis.periodic.MULTIPLIER_TOLERANCE`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from vibcalc.analysis.sweep.coefficients import PeriodicSystem
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc import model as m


def floquet_sweep(
    base: m.Problem,
    axes: list,
    system: PeriodicSystem,
    campbell: str | None | bool = None,
    mapper: Any = None,
    deadline: Deadline | None = None,
) -> Any:
    """The Floquet sweep of ``base`` over ``axes`` (a :class:`~vibcalc.analysis.sweep.result.SweepResult` whose
    ``floquet`` holds the period and multipliers of every grid point, and whose crossings are the tongues'
    boundaries)."""
    import numpy as np

    from vibcalc.analysis.sweep.crossings import Crossing, grid_lines
    from vibcalc.analysis.sweep.grid import grid_points
    from vibcalc.analysis.sweep.monodromy import check_equilibrium, floquet_grid, growth_rates, periods, unstable
    from vibcalc.analysis.sweep.result import FloquetGrid, SweepResult
    from vibcalc.analysis.sweep.tongues import tongue_boundaries
    from vibcalc.errors import UsageError

    if isinstance(campbell, str):
        raise UsageError(
            f"--campbell {campbell}: the coefficients are periodic in t; a Floquet sweep has no Campbell diagram",
            hint="leave out --campbell: the sweep gives the Floquet stability over the grid (a Strutt diagram)",
        )
    ps = grid_points(axes)
    check_equilibrium(system, ps, periods(system, ps))
    chunk = floquet_grid(system, ps, mapper, deadline)
    grows = unstable(chunk)
    stable = ~grows
    names = [a.name for a in axes]
    found = []
    for rows in grid_lines(axes, ps, 0):
        fixed = tuple((names[k], float(ps[rows[0], k])) for k in range(1, len(names)))
        for i in range(len(rows) - 1):
            r0, r1 = rows[i], rows[i + 1]
            if stable[r0] != stable[r1]:
                found.append((rows, i, fixed, "stable" if stable[r1] else "unstable"))
    lines = [
        (
            ps[rows[i]].copy(),
            0,
            float(ps[rows[i], 0]),
            float(ps[rows[i + 1], 0]),
            0
            if 0 in (chunk.steps[rows[i]], chunk.steps[rows[i + 1]])
            else int(max(chunk.steps[rows[i]], chunk.steps[rows[i + 1]])),
        )
        for rows, i, _, _ in found
    ]
    refined = tongue_boundaries(system, lines, deadline)
    crossings = tuple(
        Crossing(kind, names[0], value, how, fixed) for (_, _, fixed, kind), (value, how) in zip(found, refined)
    )
    count = ps.shape[0]
    damped = any(e != 0 for e in system.damping.values())
    notes = [
        "the coefficients are periodic in t: each grid point's stability is from its Floquet multipliers μ "
        "(the eigenvalues of the monodromy matrix over one period T; unstable when some |μ| > 1), "
        "the growth rate is ln(max |μ|)/T; between grid points the tongues' boundaries are refined"
    ]
    return SweepResult(
        problem=base.name,
        coordinates=system.coordinates,
        axes=tuple(axes),
        grid=ps,
        equilibrium=np.tile(np.array(system.equilibrium, dtype=float), (count, 1)),
        omega=np.zeros((count, 0)),
        zeta=np.zeros((count, 0)),
        growth=growth_rates(chunk).reshape(-1, 1),
        stable=stable,
        crossings=crossings,
        undamped=not damped,
        moving_equilibrium=False,
        campbell=None,
        orders=(),
        notes=tuple(notes),
        floquet=FloquetGrid(chunk.period, chunk.multipliers),
    )
