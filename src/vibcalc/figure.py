"""Pictures as data: what a plot shows, built by the core, drawn by :mod:`vibcalc.render.plot`.

A :class:`Figure` holds numbers only (no matplotlib objects), so a test can
check that what is plotted equals what is printed, and every drawing back
end (a PNG/SVG/PDF file, the terminal) draws the same curves. The commands
build their figure from their results (Bode curves for ``response``, ω
against a parameter for ``sweep``, q(t) for ``simulate``, the mechanism
displaced along each mode for ``modes``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: How a series is drawn. "spring" is a zigzag between consecutive points (a
#: mechanism drawing); "bar" draws one bar per x.
STYLES = ("line", "dashed", "points", "bar", "spring")


@dataclass(frozen=True)
class Series:
    """One curve: ``y`` against ``x`` (same length), with its legend label."""

    label: str
    x: tuple[float, ...]
    y: tuple[float, ...]
    style: str = "line"
    color: str = ""  # for file drawings: a matplotlib colour ("0.7" is grey); "" the next of the cycle

    def __post_init__(self) -> None:
        if len(self.x) != len(self.y):
            raise ValueError(f"series {self.label!r}: {len(self.x)} x values but {len(self.y)} y values")
        if self.style not in STYLES:
            raise ValueError(f"series {self.label!r}: unknown style {self.style!r}")


@dataclass(frozen=True)
class Band:
    """A shaded range of x (e.g. where a mode is unstable), with its label."""

    start: float
    stop: float
    label: str


@dataclass(frozen=True)
class Marker:
    """A labelled vertical line at ``x`` (a resonance, a critical speed), or a point when ``y`` is given."""

    x: float
    label: str
    y: float | None = None


@dataclass(frozen=True)
class Panel:
    """One set of axes."""

    title: str
    xlabel: str
    ylabel: str
    series: tuple[Series, ...]
    logx: bool = False
    logy: bool = False
    equal_aspect: bool = False  # mechanism drawings: metres are metres both ways
    bands: tuple[Band, ...] = ()
    markers: tuple[Marker, ...] = ()
    xticks: tuple[tuple[float, str], ...] = ()  # named positions on x (a bar per coordinate); empty: numbers


@dataclass(frozen=True)
class Figure:
    """A titled picture of one or more panels stacked vertically."""

    title: str
    panels: tuple[Panel, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (lists and floats) for JSON and for tests."""
        return {
            "title": self.title,
            "panels": [
                {
                    "title": p.title,
                    "xlabel": p.xlabel,
                    "ylabel": p.ylabel,
                    "logx": p.logx,
                    "logy": p.logy,
                    "equal_aspect": p.equal_aspect,
                    "series": [
                        {"label": s.label, "style": s.style, "color": s.color, "x": list(s.x), "y": list(s.y)}
                        for s in p.series
                    ],
                    "bands": [{"start": b.start, "stop": b.stop, "label": b.label} for b in p.bands],
                    "markers": [{"x": m.x, "y": m.y, "label": m.label} for m in p.markers],
                    "xticks": [{"x": x, "label": name} for x, name in p.xticks],
                }
                for p in self.panels
            ],
        }


@dataclass(frozen=True)
class MovingPanel:
    """One set of axes whose series move: ``frames[k]`` is the picture at phase 2πk/len(frames) of one
    cycle, each frame the same series in the same order with the same number of points (only the numbers
    change); ``still`` is drawn under them unmoved (the equilibrium)."""

    title: str
    xlabel: str
    ylabel: str
    still: tuple[Series, ...]
    frames: tuple[tuple[Series, ...], ...]
    equal_aspect: bool = True
    xticks: tuple[tuple[float, str], ...] = ()


@dataclass(frozen=True)
class Animation:
    """A titled picture of moving panels, each repeating its cycle every ``seconds`` (a pace to watch, not
    the motion's own period)."""

    title: str
    panels: tuple[MovingPanel, ...] = field(default_factory=tuple)
    seconds: float = 2.0


@dataclass(frozen=True)
class Absent:
    """No picture, and why (a page that would show one says so instead)."""

    reason: str
