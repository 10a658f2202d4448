"""A body rolling without slipping, found from its motion, and its track drawn (for ``modes --plot``).

A planar body rolls without slipping when every motion the coordinates allow turns it about one point,
its contact, at a fixed distance r from its centre c: p = c + J·ċ/α̇ (J a quarter turn, α its angle),
and that point moves over the ground (a body turning about a fixed point is a pendulum). The contacts
trace the track: a circle about a fixed pivot of c when they keep their distance to it (a disc inside or
on a circular track), else a straight line (a floor). The numbers come from the drawing's own numeric
positions (:mod:`vibcalc.drawing`), so a rolling disc is told from its motion, not from its words.

>>> import numpy as np
>>> track = rolling_track(lambda q: (q[0], 0.5), lambda q: -q[0] / 0.5, [np.array([0.0]), np.array([0.3])], [])
>>> round(track.disc_radius, 9), track.pivot, [round(v, 9) for v in track.direction]
(0.5, None, [1.0, 0.0])
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from vibcalc.figure import Series

Point = tuple[float, float]
STEP = 1e-6  # the central difference of the velocities
SMALL = 1e-9  # a velocity or a turning rate below this is none
AGREE = 1e-5  # relative: two contacts, radii or distances that agree
CIRCLE_POINTS = 72  # the polygon a circle is drawn as


@dataclass(frozen=True)
class Track:
    """What a rolling body rolls on: the body's ``disc_radius``, and a circle (``pivot``: the index of the
    fixed place it is about, ``radius``) or a line (``pivot`` None: through ``through`` along ``direction``)."""

    disc_radius: float
    pivot: int | None = None
    radius: float = 0.0
    through: Point = (0.0, 0.0)
    direction: Point = (1.0, 0.0)


@dataclass(frozen=True)
class Rolling:
    """A body of a drawing that rolls: the drawing's key of its centre's place, of the fixed place its track
    is a circle about (None: a line), and its :class:`Track`."""

    place: Any
    pivot: Any
    track: Track


def _contact(centre_at: Callable, angle_at: Callable, q: Any) -> Point | None:
    """The offset p − c of the one point every allowed motion turns the body about at q; None when a
    motion translates it or two motions turn it about different points."""
    import numpy as np

    found: list[Point] = []
    for j in range(len(q)):
        step = np.zeros(len(q))
        step[j] = STEP
        (xa, ya), (xb, yb) = centre_at(q + step), centre_at(q - step)
        vx, vy = (xa - xb) / (2 * STEP), (ya - yb) / (2 * STEP)
        turn = (float(angle_at(q + step)) - float(angle_at(q - step))) / (2 * STEP)
        if math.hypot(vx, vy) < SMALL and abs(turn) < SMALL:
            continue  # this coordinate does not move the body
        if abs(turn) < SMALL:
            return None  # a translation: no rolling
        found.append((-vy / turn, vx / turn))
    if not found or any(math.dist(d, found[0]) > AGREE * (1 + math.hypot(*found[0])) for d in found):
        return None
    return found[0]


def rolling_track(
    centre_at: Callable[[Any], Point],
    angle_at: Callable[[Any], float],
    trials: Sequence[Any],
    pivots: Sequence[Callable],
) -> Track | None:
    """The track of a body with centre ``centre_at(q)`` and angle ``angle_at(q)`` when it rolls without
    slipping at every configuration of ``trials``; ``pivots``: the fixed places its centre may turn about
    (``pivot_at(q)``). None: it does not roll."""
    contacts: list[Point] = []
    radii: list[float] = []
    for q in trials:
        try:
            offset = _contact(centre_at, angle_at, q)
            c = centre_at(q)
        except (TypeError, ValueError, ZeroDivisionError):
            return None
        if offset is None:
            return None
        radii.append(float(math.hypot(*offset)))
        contacts.append((float(c[0] + offset[0]), float(c[1] + offset[1])))
    r = radii[0]
    if r < SMALL or max(radii) - min(radii) > AGREE * r:
        return None
    first = contacts[0]
    far = max(contacts, key=lambda p: math.dist(p, first))
    if math.dist(far, first) < 1e-6 * r:
        return None  # the contact stays put: a pivot, not a track
    for index, pivot_at in enumerate(pivots):
        distances = [math.dist(pivot_at(q), p) for q, p in zip(trials, contacts)]
        if max(distances) - min(distances) <= AGREE * max(distances):
            return Track(r, index, distances[0])
    length = math.dist(far, first)
    direction = ((far[0] - first[0]) / length, (far[1] - first[1]) / length)
    off_line = [abs((p[0] - first[0]) * direction[1] - (p[1] - first[1]) * direction[0]) for p in contacts]
    if max(off_line) > AGREE * r:
        return None
    return Track(r, None, 0.0, first, direction)


def circle(centre: Point, radius: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The circle about ``centre`` as a closed polygon of :data:`CIRCLE_POINTS` sides: (x, y)."""
    (cx, cy) = centre
    turns = [2 * math.pi * k / CIRCLE_POINTS for k in range(CIRCLE_POINTS + 1)]
    return tuple(cx + radius * math.cos(a) for a in turns), tuple(cy + radius * math.sin(a) for a in turns)


def track_series(track: Track, pivot: Point | None, beside: Point, size: float, color: str) -> Series:
    """The track drawn: its circle about ``pivot`` (where the pivot is at rest), or its line from a drawing's
    ``size`` before the point beside the disc at rest (``beside``, its centre) to one after."""
    if track.pivot is not None:
        assert pivot is not None
        x, y = circle(pivot, track.radius)
        return Series("track", x, y, "line", color)
    (px, py), (dx, dy) = track.through, track.direction
    along = (beside[0] - px) * dx + (beside[1] - py) * dy
    reach = size + 2 * track.disc_radius
    ends = (along - reach, along + reach)
    return Series("track", tuple(px + t * dx for t in ends), tuple(py + t * dy for t in ends), "line", color)


def discs_at_rest(rolling: Sequence[Rolling], at_rest: dict, size: float, track: str, rest: str) -> list[Series]:
    """Each rolling body's track (colour ``track``) and its disc at rest (dashed, colour ``rest``), from the
    places at rest (key → point); ``size``: the drawing's."""
    out = []
    for r in rolling:
        out.append(track_series(r.track, None if r.pivot is None else at_rest[r.pivot], at_rest[r.place], size, track))
    for r in rolling:
        x, y = circle(at_rest[r.place], r.track.disc_radius)
        out.append(Series("", x, y, "dashed", rest))
    return out


def discs_moved(rolling: Sequence[Rolling], displaced: dict, color: str) -> list[Series]:
    """Each rolling body's disc where the places are ``displaced`` (key → point), the first labelled."""
    out = []
    for i, r in enumerate(rolling):
        x, y = circle(displaced[r.place], r.track.disc_radius)
        out.append(Series("" if i else "disc", x, y, "line", color))
    return out
