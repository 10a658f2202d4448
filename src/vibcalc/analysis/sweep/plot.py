"""The figure of a sweep: ω against the swept parameter (a Campbell diagram for a rotation rate)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from vibcalc.analysis.sweep.crossings import Crossing, grid_lines, order_label
from vibcalc.figure import Band, Figure, Marker, Panel, Series

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc.analysis.sweep.result import SweepResult


def sweep_figure(result: SweepResult) -> Figure:
    """ω against the (first, or rotation-rate) parameter for every mode; unstable ranges as bands,
    the Campbell lines ω = nΩ dashed, the refined points as markers. On a 2-D grid, one curve per
    mode at the first value of the other parameter."""
    names = result.parameters
    axis = names.index(result.campbell) if result.campbell else 0
    rows = grid_lines(list(result.axes), result.grid, axis)[0]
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
            Series(order_label(n, names[axis]), tuple(map(float, x)), tuple(float(n * v) for v in x), "dashed")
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
            markers.append(Marker(c.value, f"{c.kind} ({c.how}{', Hopf onset' if c.hopf else ''})"))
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
