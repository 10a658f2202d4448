"""Mode shapes drawn as the mechanism itself (``vibcalc modes --plot``).

The places of the file — its points, the positions of its masses and bodies, the ends of its springs,
dampers and cables — are evaluated at the analysed equilibrium and at the equilibrium displaced along each
mode, q = q₀ + a·φ (the full positions, not their linearization, so a rod keeps its length). Links: springs
as zigzags, dampers dashed, cables and rods as lines, where a rod joins two places whose distance no
coordinate changes (a pendulum's bob and its pivot, two points of one body); a place's pivot is the part of
its position that no coordinate moves. ``a`` is chosen so that the largest displacement is a sixth of the
drawing's size, and each panel says it.

A body that rolls without slipping (:mod:`vibcalc.tracks`) is a disc of its radius on its track, a circle
about its centre's pivot (not a pendulum's rod) or a line. 3-D bodies under velocity constraints (a bicycle):
:mod:`vibcalc.drawing3d`.

A system whose coordinates are scalars (``mass m at x``) has no geometry to
draw: each mode is a bar chart, one bar per coordinate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.support import floats_for_numpy, lambdify_numeric, numeric_modules
from vibcalc.errors import VibcalcError
from vibcalc.figure import Animation, Figure, MovingPanel, Panel, Series
from vibcalc.tracks import Rolling, discs_at_rest, discs_moved, rolling_track

SHARE = 1 / 6  # the largest displacement drawn, as a share of the drawing's size
RIGID = 1e-9  # relative change of a distance below which two places are rigidly linked


@dataclass(frozen=True)
class Place:
    """A position of the mechanism: its label and its components as numeric functions of q."""

    label: str
    functions: tuple  # one callable of q per component
    fixed: bool


def _real_shape(state: Any, n: int) -> Any:
    """The displacement part of a (possibly complex) mode state, turned so its largest entry is real."""
    import numpy as np

    shape = np.asarray(state, dtype=complex)[:n]
    big = int(np.argmax(np.abs(shape)))
    if abs(shape[big]) == 0:
        return np.zeros(n)
    phase = abs(shape[big]) / shape[big]
    return np.real(shape * phase)


class _Geometry:
    def __init__(self, analysis: Any):
        self.analysis = analysis
        self.mech = analysis.mech
        self.problem: m.Problem = analysis.problem
        t = self.mech.t
        self.q = list(analysis.forms.q)
        self.positions = dict(zip(self.mech.q, self.q))
        self.values = dict(self.problem.values)
        self.values[t] = sp.Integer(0)  # a prescribed motion is drawn at t = 0
        dimension = self.problem.dimension or 2
        self.axes = (0, 1) if dimension == 2 else (0, 2)  # 3-D: the side view (x, z)
        self.places: dict[tuple, Place] = {}
        self.links: list[tuple[str, tuple, tuple]] = []  # (style, key a, key b)
        self.anchors: list[tuple[tuple, tuple]] = []  # (pivot key, moving place key)
        self.bodies: list[tuple[m.Body, tuple]] = []  # (body, the place of its centre)
        self.rolling: list[Rolling] = []  # the bodies that roll on a track

    def pointer(self, body: m.Body, length: float) -> tuple:
        """A place on the body at ``length`` from its centre along its angle: it shows the body turn."""
        assert isinstance(body.position, m.Vec)
        cx, cy = body.position.components[:2]
        angle = body.angle
        key = self.key(m.Vec((cx + length * sp.cos(angle), cy + length * sp.sin(angle))))
        assert key is not None
        return key

    def numeric(self, expr: Any) -> Any:
        expr = self.mech.substitute(expr)
        if not isinstance(expr, sp.Basic):  # a plain number (no sympify: tests/test_syntax.py bans it)
            expr = sp.Integer(expr) if isinstance(expr, int) else sp.Float(expr)
        expr = expr.xreplace(self.positions).xreplace(self.values)
        return floats_for_numpy(expr.doit() if expr.has(sp.Derivative) else expr)

    def key(self, position: Any) -> tuple | None:
        """The place of a position (a Vec), added once; None for a scalar position."""
        if not isinstance(position, m.Vec):
            return None
        components = tuple(position.components) or (0, 0)
        if len(components) not in (2, 3):
            return None
        picked = tuple(self.numeric(components[i]) if i < len(components) else sp.Integer(0) for i in self.axes)
        key = tuple(sp.srepr(c) for c in picked)
        if key not in self.places:
            fixed = not any(c.free_symbols & set(self.q) for c in picked)
            functions = tuple(lambdify_numeric([self.q], c, modules=numeric_modules()) for c in picked)
            self.places[key] = Place("", functions, fixed)
            self._anchor(key, picked)
        return key

    def _anchor(self, key: tuple, picked: tuple) -> None:
        """The pivot of a moving place: its position's part that no coordinate moves, if it is a rod away."""
        if self.places[key].fixed:
            return
        base = []
        for c in picked:
            terms = sp.Add.make_args(sp.expand(c))
            base.append(sp.Add(*[term for term in terms if not term.free_symbols & set(self.q)]))
        base_key = tuple(sp.srepr(c) for c in base)
        if base_key not in self.places:
            functions = tuple(lambdify_numeric([self.q], c, modules=numeric_modules()) for c in base)
            self.places[base_key] = Place("pivot", functions, True)
        self.anchors.append((base_key, key))

    def at(self, key: tuple, q: Any) -> tuple[float, float]:
        x, y = (float(f(q)) for f in self.places[key].functions)
        return x, y


def _collect(geometry: _Geometry) -> None:
    problem = geometry.problem
    for point in problem.points:
        key = geometry.key(point.position)
        if key is not None and not geometry.places[key].label:
            geometry.places[key] = Place(point.name, geometry.places[key].functions, geometry.places[key].fixed)
    for element in problem.elements:
        if isinstance(element, (m.Mass, m.Body)):
            key = geometry.key(element.position)
            if isinstance(element, m.Body) and key is not None and geometry.axes == (0, 1):
                geometry.bodies.append((element, key))
        elif isinstance(element, m.Spring) and element.a is not None and element.b is not None:
            a, b = geometry.key(element.a), geometry.key(element.b)
            if a is not None and b is not None:
                geometry.links.append(("spring", a, b))
        elif isinstance(element, m.Damper) and element.a is not None and element.b is not None:
            a, b = geometry.key(element.a), geometry.key(element.b)
            if a is not None and b is not None:
                geometry.links.append(("damper", a, b))
        elif isinstance(element, m.Cable):
            a, b = geometry.key(element.a), geometry.key(element.b)
            if a is not None and b is not None:
                geometry.links.append(("cable", a, b))


def _rods(geometry: _Geometry, q_eq: Any) -> None:
    """Pairs of places at a distance no coordinate changes (one of them moving): rods and bodies."""
    import numpy as np

    rng = np.random.default_rng(0)
    trials = [q_eq] + [q_eq + 0.3 * rng.standard_normal(len(q_eq)) for _ in range(3)]
    keys = list(geometry.places)
    candidates = [(a, b) for i, a in enumerate(keys) for b in keys[i + 1 :]]
    linked = {frozenset((a, b)) for _, a, b in geometry.links}
    for a, b in candidates:
        if geometry.places[a].fixed and geometry.places[b].fixed:
            continue
        if frozenset((a, b)) in linked:
            continue
        if geometry.places[a].label == "pivot" or geometry.places[b].label == "pivot":
            if (a, b) not in geometry.anchors and (b, a) not in geometry.anchors:
                continue
        distances = []
        for q in trials:
            try:
                (xa, ya), (xb, yb) = geometry.at(a, q), geometry.at(b, q)
            except (TypeError, ValueError, ZeroDivisionError):
                break
            distances.append(math.hypot(xa - xb, ya - yb))
        else:
            size = max(distances)
            if size > 0 and max(distances) - min(distances) <= RIGID * size:
                first, second = (b, a) if geometry.places[b].fixed else (a, b)  # a rod from its pivot
                geometry.links.append(("rod", first, second))
                linked.add(frozenset((a, b)))


def _rolling(geometry: _Geometry, body: m.Body, centre: tuple, q_eq: Any) -> Rolling | None:
    """The body's rolling (:func:`vibcalc.tracks.rolling_track`) at q₀ and about it; None: it does not roll."""
    import numpy as np

    angle = lambdify_numeric([geometry.q], geometry.numeric(body.angle), modules=numeric_modules())
    rng = np.random.default_rng(1)
    trials = [q_eq] + [q_eq + 0.2 * rng.standard_normal(len(q_eq)) for _ in range(3)]
    pivots = [pivot for pivot, moving in geometry.anchors if moving == centre]
    around = [lambda q, key=key: geometry.at(key, q) for key in pivots]
    track = rolling_track(lambda q: geometry.at(centre, q), lambda q: float(angle(q)), trials, around)
    if track is None:
        return None
    return Rolling(centre, None if track.pivot is None else pivots[track.pivot], track)


def _scalar_figure(analysis: Any, title: str) -> Figure:
    names = list(analysis.coordinate_names)
    panels = []
    for md in analysis.modes:
        if md.shape is None:
            continue
        values = _real_shape(md.shape, len(names))
        panels.append(
            Panel(
                mode_title(md),
                "coordinate",
                "shape (largest component 1)",
                (
                    Series(
                        f"mode {md.index}", tuple(float(i) for i in range(len(names))), tuple(map(float, values)), "bar"
                    ),
                ),
                xticks=tuple((float(i), name) for i, name in enumerate(names)),
            )
        )
    return Figure(title, tuple(panels))


def mode_title(md: Any) -> str:
    """A panel's title for a mode: its index and kind, its frequency or growth rate where it has one."""
    if md.omega is not None and md.kind == "oscillatory":
        return f"mode {md.index}: ω = {md.omega:.6g} rad/s"
    if md.growth_rate is not None and md.kind in ("unstable", "flutter"):
        return f"mode {md.index} ({md.kind}): growth rate {md.growth_rate:.6g} 1/s"
    return f"mode {md.index} ({md.kind})"


def modes_figure(analysis: Any, title: str) -> Figure:
    """Each mode of the analysis as the mechanism displaced along it (a bar chart per coordinate
    without geometry); ``title``: the problem's."""
    figure = _modes_figure(analysis, f"mode shapes: {title}")
    if not figure.panels:
        why = (
            "its coefficients vary periodically (Floquet multipliers, no modes)"
            if analysis.floquet is not None
            else "no mode has a shape"
        )
        raise VibcalcError(f"no mode shapes to draw: {why}", source=analysis.problem.source)
    return figure


def _prepared(analysis: Any):
    """The mechanism at the equilibrium: (geometry, its moving places, q₀, each place at q₀, the drawing's
    size), or None for a system without geometry (scalar coordinates) or without modes."""
    import numpy as np

    missing = [p.name for p in analysis.problem.parameters if p.value is None]
    if missing:
        raise VibcalcError(
            "a picture of the modes needs a value for every parameter; missing: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set " + " ".join(f"{n}=..." for n in missing),
            source=analysis.problem.source,
        )
    geometry = _Geometry(analysis)
    _collect(geometry)
    moving = [key for key, place in geometry.places.items() if not place.fixed]
    if not moving or not analysis.modes:
        return None
    eq = analysis.search.chosen
    q_eq = np.array([float(sp.N(eq.values[q].xreplace(geometry.problem.values))) for q in geometry.q])
    at_rest = {key: geometry.at(key, q_eq) for key in geometry.places}
    xs = [p[0] for p in at_rest.values()]
    ys = [p[1] for p in at_rest.values()]
    size = max(max(xs) - min(xs), max(ys) - min(ys)) or 1.0
    for body, centre in geometry.bodies:
        rolling = _rolling(geometry, body, centre, q_eq)
        geometry.rolling += [] if rolling is None else [rolling]
        # a radius drawn on each body, so that its turning shows (a rolling disc's: to its rim)
        length = size / 5 if rolling is None else rolling.track.disc_radius
        geometry.links.append(("body", centre, geometry.pointer(body, sp.Float(length, 12))))
    _rods(geometry, q_eq)
    tracks = {frozenset((r.pivot, r.place)) for r in geometry.rolling if r.pivot is not None}
    # a disc in a circular track turns about the track's centre: no rod to it
    geometry.links = [link for link in geometry.links if not (link[0] == "rod" and frozenset(link[1:]) in tracks)]
    at_rest = {key: geometry.at(key, q_eq) for key in geometry.places}
    return geometry, moving, q_eq, at_rest, size


def _drawn_modes(analysis: Any, prepared) -> list[tuple[Any, Any, float]]:
    """Each mode that moves a place: (mode, its displacement state turned so its largest entry is real
    (complex for a damped or gyroscopic mode), the scale a of the drawing q = q₀ + a·φ)."""
    import numpy as np

    geometry, moving, q_eq, _, size = prepared
    n = len(geometry.q)
    out = []
    for md in analysis.modes:
        if md.initial_state is None:
            continue
        shape = _real_shape(md.initial_state, n)
        # the displacement of each place per unit of a, to first order (a small central difference)
        h = 1e-6
        rates = [
            math.dist(geometry.at(key, q_eq + h * shape), geometry.at(key, q_eq - h * shape)) / (2 * h)
            for key in moving
        ]
        fastest = max(rates, default=0.0)
        if fastest == 0.0:
            continue  # no place moves (a turning disc about its centre): nothing to draw for this mode
        if md.shape_phase_deg is not None:  # not in phase (a whirl): φ = shape·e^(i·phase), moving as Re(φ·e^(iθ))
            turned = np.asarray(md.shape, dtype=float) * np.exp(1j * np.radians(md.shape_phase_deg))
        else:
            turned = shape.astype(complex)
        out.append((md, turned, SHARE * size / fastest))
    return out


def _panel_title(md: Any, a: float) -> str:
    return f"{mode_title(md)}, drawn at q = q₀ + {a:.3g}·φ"


def _modes_figure(analysis: Any, title: str) -> Figure:
    prepared = _prepared(analysis)
    if prepared is None:
        return _scalar_figure(analysis, title)
    geometry, _, q_eq, at_rest, size = prepared
    panels = []
    for md, turned, a in _drawn_modes(analysis, prepared):
        shape = turned.real
        displaced = {key: geometry.at(key, q_eq + a * shape) for key in geometry.places}
        panels.append(
            Panel(
                _panel_title(md, a),
                "x",
                "y" if geometry.axes == (0, 1) else "z",
                _mechanism_series(geometry, at_rest, displaced, size),
                equal_aspect=True,
            )
        )
    if not panels:
        return _scalar_figure(analysis, title)
    return Figure(title, tuple(panels))


FRAMES = 24  # pictures of one cycle of an animated mode


def modes_animation(analysis: Any, title: str, frames: int = FRAMES) -> Animation:
    """Each mode of the analysis moving: the mechanism at q = q₀ + a·Re(φ·e^(iθ)) for ``frames`` phases θ of
    one cycle (a damped or gyroscopic mode's complex φ moves its places out of phase), over the equilibrium
    drawn grey; a bar per coordinate without geometry. Frame 0 is :func:`modes_figure`'s drawing."""
    figure = modes_figure(analysis, title)  # the same refusals, and the still pictures' titles
    phases = [2 * math.pi * k / frames for k in range(frames)]
    prepared = _prepared(analysis)
    drawn = _drawn_modes(analysis, prepared) if prepared is not None else []
    if prepared is None or not drawn:
        return Animation(figure.title, tuple(_moving_bars(panel, phases) for panel in figure.panels))
    geometry, _, q_eq, at_rest, size = prepared
    panels = []
    for md, turned, a in drawn:
        moving_frames = []
        for theta in phases:
            shape = (turned * complex(math.cos(theta), math.sin(theta))).real
            displaced = {key: geometry.at(key, q_eq + a * shape) for key in geometry.places}
            moving_frames.append(_mechanism_series(geometry, at_rest, displaced, size))
        still = tuple(s for s in moving_frames[0] if s.color in STILL_COLORS)
        panels.append(
            MovingPanel(
                _panel_title(md, a),
                "x",
                "y" if geometry.axes == (0, 1) else "z",
                still,
                tuple(tuple(s for s in frame if s.color not in STILL_COLORS) for frame in moving_frames),
            )
        )
    return Animation(figure.title, tuple(panels))


def _moving_bars(panel: Panel, phases: list[float]) -> MovingPanel:
    """A bar chart of a mode's shape, the bars growing and shrinking as cos θ (a real shape's motion)."""
    frames = tuple(
        tuple(Series(s.label, s.x, tuple(y * math.cos(theta) for y in s.y), s.style, s.color) for s in panel.series)
        for theta in phases
    )
    return MovingPanel(panel.title, panel.xlabel, panel.ylabel, (), frames, equal_aspect=False, xticks=panel.xticks)


LINK_STYLES = {"spring": "spring", "damper": "dashed", "cable": "line", "rod": "line", "body": "line"}
LINK_COLORS = {"spring": "tab:blue", "damper": "tab:orange", "cable": "tab:green", "rod": "black", "body": "tab:purple"}
EQUILIBRIUM_COLOR = "0.7"
TRACK_COLOR = "0.25"  # a rolling body's track: fixed, drawn dark
DISC_COLOR = LINK_COLORS["body"]
STILL_COLORS = (EQUILIBRIUM_COLOR, TRACK_COLOR)  # what an animation draws once, not in every frame


def _mechanism_series(geometry: _Geometry, at_rest: dict, displaced: dict, size: float) -> tuple[Series, ...]:
    out = discs_at_rest(geometry.rolling, at_rest, size, TRACK_COLOR, EQUILIBRIUM_COLOR)
    for i, (_kind, a, b) in enumerate(geometry.links):
        (xa, ya), (xb, yb) = at_rest[a], at_rest[b]
        out.append(Series("equilibrium" if i == 0 else "", (xa, xb), (ya, yb), "dashed", EQUILIBRIUM_COLOR))
    labelled: set[str] = set()
    for kind, a, b in geometry.links:
        (xa, ya), (xb, yb) = displaced[a], displaced[b]
        label = "" if kind in labelled else kind
        out.append(Series(label, (xa, xb), (ya, yb), LINK_STYLES[kind], LINK_COLORS[kind]))
        labelled.add(kind)
    out += discs_moved(geometry.rolling, displaced, DISC_COLOR)
    named = [key for key, place in geometry.places.items() if place.label != "pivot" or not place.fixed]
    out.append(
        Series(
            "" if geometry.links else "equilibrium",
            tuple(at_rest[key][0] for key in named),
            tuple(at_rest[key][1] for key in named),
            "points",
            EQUILIBRIUM_COLOR,
        )
    )
    out.append(
        Series(
            "places",
            tuple(displaced[key][0] for key in named),
            tuple(displaced[key][1] for key in named),
            "points",
            "tab:red",
        )
    )
    return tuple(out)
