"""Draw a :class:`~vibcalc.figure.Figure`: a PNG/SVG/PDF file (matplotlib) or the terminal (uniplot).

The figure holds the numbers; this module only draws them. matplotlib and
uniplot are imported inside the functions that draw, never by ``vibcalc
--help`` or a command run without ``--plot``.

Targets:

- ``NAME.png``, ``NAME.svg``, ``NAME.pdf``: matplotlib with the Agg canvas (no
  display needed), written to a temporary file beside the target and renamed
  over it only once complete, so a failure never leaves half a file.
- ``term``: the same curves as text, for the terminal. :func:`draw` writes the
  text to the stream it is given; the CLI passes stdout when stdout is a
  terminal (after the results) and stderr otherwise, so a pipe's data are never
  mixed with a picture. Colour (ANSI) only when ``color`` is true, which the
  CLI sets only for a terminal without NO_COLOR; without colour the series are
  told apart by ASCII marks (``+``, ``x``, ``o``...).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import IO, Any

from vibcalc.errors import UsageError, codes
from vibcalc.figure import Figure, Panel, Series
from vibcalc.render.files import write_atomically

TERM = "term"
FILE_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
TERM_WIDTH = 72  # characters of a terminal plot's frame (at most; the CLI passes the terminal's width)
TERM_HEIGHT = 14
SPRING_COILS = 6
PANEL_SIZE = (7.0, 3.4)  # inches per panel (width, height)
DPI = 100


def plot_kind(target: str) -> str:
    """``"term"`` or the file format (``"png"``, ``"svg"``, ``"pdf"``) of a ``--plot`` target.

    Anything else is a usage error (exit 2), raised before any work is done."""
    if target == TERM:
        return TERM
    suffix = Path(target).suffix.lower()
    if suffix in FILE_FORMATS and Path(target).name[: -len(suffix)]:
        return FILE_FORMATS[suffix]
    raise UsageError(
        f"--plot: cannot draw to {target!r}",
        hint="give a file name ending in .png, .svg or .pdf, or 'term' for the terminal",
        code=codes.PLOT_TARGET,
    )


def draw(
    figure: Figure,
    target: str,
    *,
    stream: IO[str] | None = None,
    color: bool = False,
    width: int | None = None,
) -> str:
    """Draw ``figure`` to ``target`` (see :func:`plot_kind`); returns the file written, or the terminal text.

    For ``term`` the text is written to ``stream`` when one is given."""
    kind = plot_kind(target)
    if kind == TERM:
        text = terminal_text(figure, color=color, width=width)
        if stream is not None:
            stream.write(text)
            stream.flush()
        return text
    write_file(figure, Path(target), kind)
    return target


# --------------------------------------------------------------------- files


def spring_zigzag(x0: float, y0: float, x1: float, y1: float, coils: int = SPRING_COILS) -> tuple[list, list]:
    """The points of a zigzag spring from (x0, y0) to (x1, y1): straight leads, then ``coils`` teeth.

    Its first and last points are the two ends exactly (the figure's numbers)."""
    dx, dy = x1 - x0, y1 - y0
    length = math.hypot(dx, dy)
    if length == 0.0:
        return [x0, x1], [y0, y1]
    ux, uy = dx / length, dy / length  # along the spring
    nx, ny = -uy, ux  # across it
    amplitude = 0.08 * length
    lead = 0.15
    fractions = [0.0, lead]
    offsets = [0.0, 0.0]
    teeth = 2 * coils
    for i in range(teeth):
        fractions.append(lead + (1 - 2 * lead) * (i + 0.5) / teeth)
        offsets.append(amplitude if i % 2 == 0 else -amplitude)
    fractions += [1 - lead, 1.0]
    offsets += [0.0, 0.0]
    xs = [x0 + f * dx + o * nx for f, o in zip(fractions, offsets)]
    ys = [y0 + f * dy + o * ny for f, o in zip(fractions, offsets)]
    xs[-1], ys[-1] = x1, y1
    return xs, ys


def _spring_path(series: Series) -> tuple[list, list]:
    """A spring series drawn as zigzags between consecutive points (NaN between pieces)."""
    xs: list = []
    ys: list = []
    for i in range(len(series.x) - 1):
        zx, zy = spring_zigzag(series.x[i], series.y[i], series.x[i + 1], series.y[i + 1])
        if xs:
            xs.append(math.nan)
            ys.append(math.nan)
        xs += zx
        ys += zy
    return xs, ys


def _draw_series(ax: Any, series: Series, index: int) -> None:
    label = series.label or None
    common: dict[str, Any] = {"label": label, "gid": f"series{index}"}
    if series.color:
        common["color"] = series.color
    if series.style == "line":
        ax.plot(series.x, series.y, "-", **common)
    elif series.style == "dashed":
        ax.plot(series.x, series.y, "--", **common)
    elif series.style == "points":
        ax.plot(series.x, series.y, "o", markersize=4, **common)
    elif series.style == "spring":
        xs, ys = _spring_path(series)
        ax.plot(xs, ys, "-", linewidth=1.0, **common)
    elif series.style == "bar":
        ax.bar(series.x, series.y, **common)


def _line_labels(markers) -> list[tuple[float, str]]:
    """The labels of the vertical lines in increasing x, one per place: lines within 1 % of each other in x
    (the resonances of every coordinate near one natural frequency) share one label, "resonance x, xa"."""
    places: list[tuple[float, list[str]]] = []
    for marker in sorted((m for m in markers if m.y is None), key=lambda m: m.x):
        if places and math.isclose(places[-1][0], marker.x, rel_tol=0.01):
            places[-1][1].append(marker.label)
        else:
            places.append((marker.x, [marker.label]))
    out = []
    for x, labels in places:
        first, _, _ = labels[0].partition(" ")
        if len(labels) > 1 and all(label.startswith(first + " ") for label in labels):
            out.append((x, first + " " + ", ".join(label[len(first) + 1 :] for label in labels)))
        else:
            out.append((x, ", ".join(dict.fromkeys(labels))))
    return out


LABEL_GAP = 2.0  # points between a vertical line and its label, and between two labels in a row
LABEL_ROW = 10.0  # points from one row of line labels to the next (8-point text)


def label_rows(spans: list[tuple[float, float]], right: float, gap: float) -> list[tuple[int, bool]]:
    """Where each line's label goes: ``spans`` are (x of its line, the label's width) in increasing x, in
    one unit; each label takes the first row (0 at the top) where it clears every label already there by
    ``gap``, on the right of its line, or on the left where it would pass ``right`` (the axes' edge).
    (row, on the left) per label.

    >>> label_rows([(0, 5), (1, 5), (10, 5), (98, 5)], right=100, gap=1)
    [(0, False), (1, False), (0, False), (0, True)]
    """
    rows: list[list[tuple[float, float]]] = []
    out = []
    for x, width in spans:
        left = x + gap + width > right
        start, stop = (x - gap - width, x - gap) if left else (x + gap, x + gap + width)
        row = next(
            (k for k, taken in enumerate(rows) if all(stop + gap <= a or start >= b + gap for a, b in taken)),
            len(rows),
        )
        if row == len(rows):
            rows.append([])
        rows[row].append((start, stop))
        out.append((row, left))
    return out


def place_line_labels(ax: Any) -> None:
    """Put the vertical lines' labels of ``ax`` (drawn by :func:`draw_panel`) in rows and sides so that no
    two overlap and none passes the axes' right edge (:func:`label_rows`), measured on the axes as they
    are now: call it again after the figure's layout has settled."""
    texts = [t for t in ax.texts if t.get_gid() == "line-label"]
    if not texts:
        return
    figure = ax.figure
    renderer = figure.canvas.get_renderer()
    scale = figure.dpi / 72.0  # pixels per point
    xs = [float(ax.transData.transform((t.xy[0], 1.0))[0]) for t in texts]
    widths = [t.get_window_extent(renderer).width for t in texts]
    edge = float(ax.get_window_extent(renderer).x1)
    for text, (row, left) in zip(texts, label_rows(list(zip(xs, widths)), edge, LABEL_GAP * scale), strict=True):
        text.set_horizontalalignment("right" if left else "left")
        text.xyann = (-LABEL_GAP if left else LABEL_GAP, -LABEL_GAP - LABEL_ROW * row)


def draw_panel(ax: Any, panel: Panel) -> None:
    """One panel on matplotlib axes, as every file picture draws it (its series, bands, markers, labels)."""
    for index, series in enumerate(panel.series):
        _draw_series(ax, series, index)
    seen: set[str] = set()
    for band in panel.bands:
        label = band.label if band.label not in seen else None
        seen.add(band.label)
        ax.axvspan(band.start, band.stop, color="tab:red", alpha=0.15, label=label, gid="band")
    for marker in panel.markers:
        if marker.y is None:
            ax.axvline(marker.x, color="0.4", linestyle=":", linewidth=1.0, gid="marker")
        else:
            ax.plot([marker.x], [marker.y], "k.", gid="marker")
            ax.annotate(marker.label, (marker.x, marker.y), xytext=(3, 3), textcoords="offset points", fontsize=8)
    for x, label in _line_labels(panel.markers):
        ax.annotate(
            label,
            (x, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(LABEL_GAP, -LABEL_GAP),
            textcoords="offset points",
            va="top",
            fontsize=8,
            gid="line-label",
        ).set_in_layout(False)  # inside the axes: the layout is the panel's, the labels are placed on it
    if panel.logx:
        ax.set_xscale("log")
    if panel.logy:
        ax.set_yscale("log")
    if panel.xticks:
        ax.set_xticks([x for x, _ in panel.xticks], [name for _, name in panel.xticks])
    if panel.equal_aspect:
        ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(panel.title, fontsize=10)
    ax.set_xlabel(panel.xlabel)
    ax.set_ylabel(panel.ylabel)
    ax.grid(True, which="major", alpha=0.3)
    if any(s.label for s in panel.series) or panel.bands:
        ax.legend(fontsize=8, loc="best")
    place_line_labels(ax)


def matplotlib_figure(figure: Figure) -> Any:
    """The figure as a :class:`matplotlib.figure.Figure` on an Agg canvas (not saved; tests inspect it).

    No pyplot: nothing global, no display, no backend to choose."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure as MplFigure

    count = max(1, len(figure.panels))
    mpl = MplFigure(figsize=(PANEL_SIZE[0], PANEL_SIZE[1] * count), dpi=DPI, layout="constrained")
    FigureCanvasAgg(mpl)
    axes = mpl.subplots(count, 1, squeeze=False)[:, 0]
    for ax, panel in zip(axes, figure.panels):
        draw_panel(ax, panel)
    if figure.title:
        mpl.suptitle(figure.title, fontsize=11)
    mpl.draw_without_rendering()  # the constrained layout settles the axes: the line labels go on them
    for ax in axes:
        place_line_labels(ax)
    return mpl


def write_file(figure: Figure, path: Path, fmt: str) -> None:
    """Save the figure to ``path`` in ``fmt``, atomically: a temporary file beside it, renamed when complete."""
    from matplotlib import rc_context

    mpl = matplotlib_figure(figure)

    def write(handle: int, _: str) -> None:
        with os.fdopen(handle, "wb") as out, rc_context({"svg.hashsalt": "vibcalc"}):
            extra = {"pil_kwargs": {"optimize": True}} if fmt == "png" else {}
            mpl.savefig(out, format=fmt, metadata=_metadata(fmt), **extra)

    write_atomically(path, "--plot", write)


def _metadata(fmt: str) -> dict:
    # No creation date or software version in the files, so a regenerated
    # picture (docs/make_pictures.py) changes only when the drawing does.
    if fmt == "png":
        return {"Software": None}
    if fmt == "svg":
        return {"Date": None, "Creator": None}
    return {"CreationDate": None, "Producer": None, "Creator": None}


# ------------------------------------------------------------------ terminal


def _term_series(series: Series) -> tuple[list, list]:
    if series.style == "spring":
        xs: list = []
        ys: list = []
        for i in range(len(series.x) - 1):
            zx, zy = spring_zigzag(series.x[i], series.y[i], series.x[i + 1], series.y[i + 1])
            xs += zx
            ys += zy
        return xs, ys
    return list(series.x), list(series.y)


def _finite(values) -> bool:
    return all(isinstance(v, int | float) and math.isfinite(v) for v in values)


def _bar_text(panel: Panel, width: int) -> str:
    """Bars as text: one line per bar, its length proportional to the value."""
    lines = [panel.title, ""]
    names = dict(panel.xticks)
    bars = [(s.label, names.get(x, f"{x:g}"), y) for s in panel.series if s.style == "bar" for x, y in zip(s.x, s.y)]
    biggest = max((abs(y) for _, _, y in bars), default=0.0) or 1.0
    room = max(10, width - 32)
    for label, x, y in bars:
        length = round(room * abs(y) / biggest)
        bar = ("-" if y < 0 else "#") * length
        name = f"{label} {x}" if label else x
        lines.append(f"  {name[:14]:<14} {y:>12.5g} {bar}")
    return "\n".join(lines) + "\n"


ASCII_MARKS = ("+", "x", "o", "*", "#", "=", "%", "@", "~", "&")
TERM_COLORS = ("blue", "magenta", "green", "yellow", "cyan", "red")


def _panel_text(panel: Panel, color: bool, width: int) -> str:
    from uniplot import plot_to_string

    if any(s.style == "bar" for s in panel.series):
        return _bar_text(panel, width)
    xs: list[list[float]] = []
    ys: list[list[float]] = []
    lines: list[bool] = []
    groups: list[int] = []  # series drawn alike (a mechanism's rods, its springs) share a mark or colour
    names: dict[tuple, int] = {}
    legend: list[str] = []
    for series in panel.series:
        x, y = _term_series(series)
        keep = [
            (a, b) for a, b in zip(x, y) if _finite((a, b)) and (not panel.logx or a > 0) and (not panel.logy or b > 0)
        ]
        if not keep:
            continue
        kind = (series.style, series.color) if series.color else (series.style, series.color, series.label, len(xs))
        if kind not in names:
            names[kind] = len(names)
            legend.append(series.label or f"series {len(legend) + 1}")
        elif series.label and legend[names[kind]].startswith("series "):
            legend[names[kind]] = series.label
        xs.append([a for a, _ in keep])
        ys.append([b for _, b in keep])
        lines.append(series.style != "points")
        groups.append(names[kind])
    if not xs:
        return f"{panel.title}\n  (nothing to draw)\n"
    gridlines = [m.x for m in panel.markers if m.y is None and math.isfinite(m.x)]
    gridlines += [edge for band in panel.bands for edge in (band.start, band.stop) if math.isfinite(edge)]
    if panel.logx:
        gridlines = [g for g in gridlines if g > 0]
    options: dict[str, Any] = {
        "title": panel.title,
        "lines": lines,
        "width": max(20, width - 12),
        "height": TERM_HEIGHT,
        "x_as_log": panel.logx,
        "y_as_log": panel.logy,
        "x_gridlines": gridlines if (gridlines or panel.logx) else [0.0],
    }
    if panel.logy:
        options["y_gridlines"] = []
    if color:
        options["color"] = [TERM_COLORS[g % len(TERM_COLORS)] for g in groups]
        keys = [TERM_COLORS[g % len(TERM_COLORS)] for g in range(len(legend))]
    else:
        # Without colour, series are told apart by their mark only.
        options["color"] = False
        options["character_set"] = "ascii"
        options["force_ascii_characters"] = [ASCII_MARKS[g % len(ASCII_MARKS)] for g in groups]
        keys = [ASCII_MARKS[g % len(ASCII_MARKS)] for g in range(len(legend))]
    text = plot_to_string(ys, xs, **options)
    notes = ["  " + "   ".join(f"{key} {label}" for key, label in zip(keys, legend))] if len(xs) > 1 else []
    notes += [f"  {panel.xlabel} → {panel.ylabel}"]
    notes += [f"  │ {m.label} at {m.x:.6g}" for m in panel.markers if m.y is None]
    notes += [f"  • {m.label} at ({m.x:.6g}, {m.y:.6g})" for m in panel.markers if m.y is not None]
    notes += [f"  ░ {b.label}: {b.start:.6g} to {b.stop:.6g}" for b in panel.bands]
    return text.rstrip("\n") + "\n" + "\n".join(notes) + "\n"


def terminal_text(figure: Figure, *, color: bool = False, width: int | None = None) -> str:
    """The figure as text for a terminal: one uniplot frame per panel (bars as text lines).

    ANSI colour codes only when ``color`` is true."""
    width = min(width or TERM_WIDTH, 160)
    parts = [figure.title, ""] if figure.title else []
    for panel in figure.panels:
        parts.append(_panel_text(panel, color, width))
    return "\n".join(parts)
