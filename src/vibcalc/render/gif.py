"""A moving picture as a looping GIF (``modes --animate FILE.gif``): matplotlib's PillowWriter (Pillow is
matplotlib's own requirement), each frame drawn as :mod:`vibcalc.render.plot` draws a panel."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from vibcalc.figure import Panel, Series
from vibcalc.render.files import write_atomically
from vibcalc.render.plot import DPI, PANEL_SIZE, draw_panel


def _limits(series: list[Series], bars: bool) -> tuple[tuple[float, float], tuple[float, float]]:
    """The axes' range over every frame (so that the picture does not jump), with a margin."""
    xs = [x for s in series for x in s.x if math.isfinite(x)]
    ys = [y for s in series for y in s.y if math.isfinite(y)]
    if bars:
        xs += [min(xs, default=0.0) - 0.5, max(xs, default=0.0) + 0.5]
        ys.append(0.0)
    x0, x1 = (min(xs), max(xs)) if xs else (-1.0, 1.0)
    y0, y1 = (min(ys), max(ys)) if ys else (-1.0, 1.0)
    pad = 0.08 * (max(x1 - x0, y1 - y0) or 1.0)
    return (x0 - pad, x1 + pad), (y0 - pad, y1 + pad)


def write_gif(animation: Any, path: Path) -> None:
    """An :class:`~vibcalc.figure.Animation` as a looping GIF (matplotlib's PillowWriter, one picture a frame,
    each panel drawn as ``--plot`` draws it, on fixed axes), written whole or not at all."""
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure as MplFigure

    count = max(1, len(animation.panels))
    mpl = MplFigure(figsize=(PANEL_SIZE[0], PANEL_SIZE[1] * 1.4 * count), dpi=DPI, layout="constrained")
    FigureCanvasAgg(mpl)
    axes = mpl.subplots(count, 1, squeeze=False)[:, 0]
    frames = max((len(p.frames) for p in animation.panels), default=0)
    limits = [
        _limits([*p.still, *(s for f in p.frames for s in f)], any(s.style == "bar" for s in p.frames[0]))
        for p in animation.panels
    ]

    def write(handle: int, temporary: str) -> None:
        os.close(handle)  # PillowWriter writes by name
        writer = PillowWriter(fps=frames / animation.seconds if frames else 1)
        with writer.saving(mpl, temporary, DPI):
            for k in range(frames):
                for ax, panel, (xlim, ylim) in zip(axes, animation.panels, limits):
                    ax.clear()
                    still = Panel(
                        panel.title,
                        panel.xlabel,
                        panel.ylabel,
                        (*panel.still, *panel.frames[k]),
                        xticks=panel.xticks,
                    )
                    draw_panel(ax, still)
                    if panel.equal_aspect:
                        ax.set_aspect("equal", adjustable="box")
                    ax.set_xlim(*xlim)
                    ax.set_ylim(*ylim)
                if animation.title:
                    mpl.suptitle(animation.title, fontsize=11)
                writer.grab_frame()

    write_atomically(path, "--animate", write, suffix=".part.gif")
