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

The core is split by job; this module is the driver (:func:`sweep`, :class:`SweepResult`) and keeps the one
import path everyone uses: :mod:`~vibcalc.analysis.sweep.grid` (the ranges, their checks, the grid),
:mod:`~vibcalc.analysis.sweep.build` (the system in symbols, lambdified), :mod:`~vibcalc.analysis.sweep.numbers`
(the stacked evaluation, the equilibrium along the grid), :mod:`~vibcalc.analysis.sweep.crossings` (the
refined stability changes and critical speeds), :mod:`~vibcalc.analysis.sweep.floquet` (coefficients
periodic in t: Floquet over the grid, a Strutt diagram; with :mod:`~vibcalc.analysis.sweep.coefficients`,
:mod:`~vibcalc.analysis.sweep.monodromy` and :mod:`~vibcalc.analysis.sweep.tongues`),
:mod:`~vibcalc.analysis.sweep.result`
(:class:`SweepResult`) and :mod:`~vibcalc.analysis.sweep.plot` (the figure).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from vibcalc.analysis.sweep.build import SweepSystem, build_system, is_rotation_rate, numeric
from vibcalc.analysis.sweep.coefficients import PeriodicSystem
from vibcalc.analysis.sweep.crossings import Crossing, refined_crossings
from vibcalc.analysis.sweep.floquet import floquet_sweep
from vibcalc.analysis.sweep.grid import MAX_POINTS, Axis, check_grid, grid_points, load_swept, parse_axis
from vibcalc.analysis.sweep.monodromy import floquet_grid
from vibcalc.analysis.sweep.numbers import (
    CHUNK,
    ZERO,
    Chunk,
    Mapper,
    equilibria,
    evaluate_chunk,
    evaluate_grid,
    stable_points,
)
from vibcalc.analysis.sweep.plot import sweep_figure
from vibcalc.analysis.sweep.result import DEFAULT_ORDERS, FloquetGrid, SweepResult
from vibcalc.errors import UsageError
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc import model as m

__all__ = [
    "Axis",
    "CHUNK",
    "Chunk",
    "Crossing",
    "DEFAULT_ORDERS",
    "FloquetGrid",
    "MAX_POINTS",
    "Mapper",
    "PeriodicSystem",
    "SweepResult",
    "SweepSystem",
    "ZERO",
    "build_system",
    "check_grid",
    "equilibria",
    "evaluate_chunk",
    "evaluate_grid",
    "floquet_grid",
    "grid_points",
    "is_rotation_rate",
    "load_swept",
    "numeric",
    "parse_axis",
    "sweep",
    "sweep_figure",
]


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
    import numpy as np

    check_grid(axes)
    system = build_system(base, axes, deadline)
    if isinstance(system, PeriodicSystem):
        return floquet_sweep(base, axes, system, campbell, mapper, deadline)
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
    stable = stable_points(chunk)
    crossings, growing = refined_crossings(system, axes, ps, qs, moving, chunk, stable, rate, orders)
    if growing:
        where = ", ".join(dict.fromkeys(f"{x:.6g}" for x in growing))
        notes.append(
            f"|s| = n·{rate} also at {rate} = {where}, for a pair that grows or flutters: not critical speeds, "
            "since |s| is not a frequency of oscillation there"
        )
    if not system.undamped:
        notes.append("ω is |s|, the modulus of each eigenvalue pair s of the state-space form; ζ = −Re s/|s|")
        if bool(np.any(np.isnan(chunk.omega) & (chunk.growth <= 0))):
            notes.append(_real_roots_note(system))
        if system.lossless and bool(np.any(np.isnan(chunk.zeta) & ~np.isnan(chunk.omega))):
            notes.append(
                "nothing dissipates (the rolling constraints do no work): where a pair has no ζ it is one of a "
                "flutter pair s = ±a ± ib, and the system is unstable there"
            )
    return SweepResult(
        problem=base.name,
        coordinates=system.coordinates,
        axes=tuple(axes),
        grid=ps,
        equilibrium=qs,
        omega=chunk.omega,
        zeta=chunk.zeta,
        growth=chunk.growth,
        roots=chunk.roots,
        eigenvalue_errors=chunk.error,
        stable=stable,
        crossings=tuple(crossings),
        undamped=system.undamped,
        moving_equilibrium=moving,
        campbell=rate,
        orders=tuple(orders) if rate else (),
        notes=tuple(notes),
    )


def _real_roots_note(system: SweepSystem) -> str:
    """What a column of two real roots is: ``overdamped`` only where something dissipates (freq's rule,
    :func:`~vibcalc.analysis.modal.state_space.nothing_dissipates`); otherwise a divergence pair ±a."""
    what = (
        "a divergence pair ±a or a free direction's zeros, since nothing dissipates"
        if system.lossless
        else "overdamped, or with several degrees of freedom roots of different modes"
    )
    return (
        f"where a column has no ω, its eigenvalues are two real roots s (no oscillation: {what}): s_a the "
        "larger, s_b the other, each a motion e^(s·t) (τ = −1/s where s < 0); the growth column shows the "
        "larger when it is positive"
    )
