"""Mode shapes of a system of 3-D bodies under velocity constraints, drawn in a fixed projection
(``vibcalc modes --plot`` of a bicycle, a rolling disc).

The places drawn are the file's points, the centres of its 3-D bodies and each rolling disc's contact
point P = G − r ĉ; two places are joined by a rod where their distance is the same at every configuration
(two points of one body: the bicycle's rear contact → rear hub → steer axis S → front hub → front contact,
and each body's centre of mass); each rolling disc is the circle of its radius about its centre, in the
plane perpendicular to its axis (a column of its frame's R). A place at ground components (x, y, z) is
drawn at (u, v) = (x cos A + y sin A, −x sin A sin E + y cos A sin E + z cos E), A = 30°, E = 20°: the view
from the side (−y) turned 30° about z and raised 20° (an orthographic projection); the ground plane z = 0
is the grey outline. Each mode is drawn at rest (dashed) and at q = q₀ + a·Re φ, the mode's real part at
phase 0 with every coordinate (the dependent ones from the constraints), a chosen so that the largest
angle of a frame's rotations is 0.3 rad (the full positions at that q, not their linearization). A mode
with s = 0 leaves dependent amplitudes free (null): it is left out, and the figure's title says so
(its second line).
"""

from __future__ import annotations

import math
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.analysis.support import floats_for_numpy, lambdify_numeric, numeric_modules
from vibcalc.drawing import mode_title
from vibcalc.errors import VibcalcError
from vibcalc.figure import Figure, Panel, Series

AZIMUTH = math.radians(30.0)  # the view turned about z from the side view (−y)
ELEVATION = math.radians(20.0)  # and raised above the ground plane
LARGEST_ANGLE = 0.3  # [rad]: the largest frame angle of a displaced drawing
RIGID = 1e-9  # relative change of a distance below which two places are one body's
_CIRCLE = 48  # segments of a drawn wheel


def projected(point: Any) -> tuple[float, float]:
    """The drawing's (u, v) of a point at ground components (x, y, z).

    >>> projected((0.0, 0.0, 1.0))
    (0.0, 0.9396926207859084)
    """
    x, y, z = (float(c) for c in point)
    u = x * math.cos(AZIMUTH) + y * math.sin(AZIMUTH)
    v = (-x * math.sin(AZIMUTH) + y * math.cos(AZIMUTH)) * math.sin(ELEVATION) + z * math.cos(ELEVATION)
    return u, v


def drawn_in_3d(problem: m.Problem) -> bool:
    """Whether the modes of ``problem`` are drawn by this module (a system with velocity constraints)."""
    return bool(problem.velocity_constraints)


class _Bodies:
    """The places and wheels of the problem as numeric functions of every coordinate q."""

    def __init__(self, analysis: Any):
        problem = analysis.problem
        # plain stand-ins for q(t) (not analysis.forms: it would build the symbolic T a numeric steady motion skips)
        self.q = [sp.Dummy(str(name)) for name in analysis.coordinate_names]
        self.replace = dict(zip(analysis.mech.q, self.q))
        self.values = dict(problem.values)
        self.places: list[tuple[str, Any]] = []  # (label, q ↦ (x, y, z))
        for point in problem.points:
            self._place(point.name, point.position.components)
        for element in problem.elements:
            if isinstance(element, m.RigidBody):
                self._place("G", element.position.components)
        self.wheels: list[tuple[Any, Any, Any]] = []  # q ↦ centre, q ↦ R (3×3), (axis index, radius)
        for constraint in problem.velocity_constraints:
            if constraint.wheel is None:
                continue
            frame, axis, radius, centre = constraint.wheel
            index = rotations.AXIS_INDEX[axis]
            R = rotations.orientation(frame)
            a = R[:, index]
            up = sp.Matrix([0, 0, 1]) - a[2] * a
            contact = sp.Matrix(centre) - radius * up / sp.sqrt(1 - a[2] ** 2)
            self._place("contact", tuple(contact))
            self.wheels.append((self._function(list(centre)), self._function(R), (index, float(self._number(radius)))))

    def _number(self, expr: Any) -> Any:
        if not isinstance(expr, sp.Basic):  # a plain number (no sympify: tests/test_syntax.py bans it)
            expr = sp.Integer(expr) if isinstance(expr, int) else sp.Float(expr)
        return floats_for_numpy(expr.xreplace(self.replace).xreplace(self.values))

    def _function(self, exprs: Any):
        matrix = sp.Matrix(exprs).applyfunc(self._number)
        return lambdify_numeric([self.q], matrix, modules=numeric_modules())

    def _place(self, label: str, components: tuple) -> None:
        if len(components) != 3:
            return
        self.places.append((label, self._function(list(components))))

    def at(self, q: Any) -> list[tuple[float, ...]]:
        """Every place's ground components at the coordinates q."""
        import numpy as np

        return [tuple(float(c) for c in np.ravel(f(q))) for _, f in self.places]

    def rods(self, q0: Any) -> list[tuple[int, int]]:
        """Pairs of places at a distance no coordinate changes (one body's)."""
        import numpy as np

        rng = np.random.default_rng(0)
        trials = [self.at(q0 + 0.3 * rng.standard_normal(len(q0))) for _ in range(3)] + [self.at(q0)]
        same = [i for i in range(len(self.places)) if any(all(t[i] == t[k] for t in trials) for k in range(i))]
        pairs = []
        for i in range(len(self.places)):
            for j in range(i + 1, len(self.places)):
                if i in same or j in same:  # a body's centre that is a point too: one place
                    continue
                distances = [math.dist(points[i], points[j]) for points in trials]
                if max(distances) > 0 and max(distances) - min(distances) <= RIGID * max(distances):
                    pairs.append((i, j))
        return pairs

    def circles(self, q: Any) -> list[list[tuple[float, ...]]]:
        """Each rolling wheel's rim at q: its radius about its centre, perpendicular to its axis."""
        import numpy as np

        rims = []
        for centre, orientation, (index, radius) in self.wheels:
            G = np.ravel(centre(q))
            R = np.asarray(orientation(q), dtype=float)
            u, w = (R[:, k] for k in range(3) if k != index)
            angles = np.linspace(0.0, 2 * math.pi, _CIRCLE + 1)
            rims.append([tuple(G + radius * (math.cos(t) * u + math.sin(t) * w)) for t in angles])
        return rims


def _rest(analysis: Any, names: list[str]) -> Any:
    """q₀: the steady motion's configuration (the position constraints solved), the free coordinates at 0."""
    import numpy as np

    numeric = getattr(analysis.constrained, "numeric", None)
    if numeric is not None:
        return np.array([float(v) for v in numeric.reference])
    values = {str(k): v for k, v in analysis.search.chosen.values.items()}
    return np.array([float(sp.N(values.get(n, sp.Integer(0)).xreplace(analysis.problem.values))) for n in names])


def _series(bodies: _Bodies, q: Any, pairs: list, style: str, colour: str, label: str) -> list[Series]:
    points = [projected(p) for p in bodies.at(q)]
    out = []
    for k, (i, j) in enumerate(pairs):
        (u1, v1), (u2, v2) = points[i], points[j]
        out.append(Series(label if k == 0 else "", (u1, u2), (v1, v2), style, colour))
    for rim in bodies.circles(q):
        uv = [projected(p) for p in rim]
        out.append(Series("", tuple(u for u, _ in uv), tuple(v for _, v in uv), style, colour))
    return out


def _ground(points: list) -> Series:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    margin = 0.25 * max(max(xs) - min(xs), max(ys) - min(ys), 1e-3)
    x0, x1, y0, y1 = min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin
    corners = [(x0, y0, 0.0), (x1, y0, 0.0), (x1, y1, 0.0), (x0, y1, 0.0), (x0, y0, 0.0)]
    uv = [projected(c) for c in corners]
    return Series("ground z = 0", tuple(u for u, _ in uv), tuple(v for _, v in uv), "line", "0.7")


def modes_figure_3d(analysis: Any, title: str) -> Figure:
    """Each mode of ``analysis`` (a system with velocity constraints) as its bodies at rest (dashed) and
    displaced along the mode's real part, in the module's projection; ``title``: the problem's."""
    import numpy as np

    missing = [p.name for p in analysis.problem.parameters if p.value is None]
    if missing:
        raise VibcalcError(
            "a picture of the modes needs a value for every parameter; missing: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set " + " ".join(f"{n}=..." for n in missing),
            source=analysis.problem.source,
        )
    names = list(analysis.coordinate_names)
    bodies = _Bodies(analysis)
    q0 = _rest(analysis, names)
    pairs = bodies.rods(q0)
    angles = {str(a) for frame in analysis.problem.frames for a in frame.angles if isinstance(a, sp.Basic)}
    angle_index = [k for k, q in enumerate(analysis.mech.q) if str(q) in angles or names[k] in angles]
    rest = bodies.at(q0) + [p for rim in bodies.circles(q0) for p in rim]
    panels, left_out = [], []
    for md in analysis.modes:
        if md.shape is None:
            continue
        shape = np.asarray(md.shape, dtype=float)
        if np.isnan(shape).any():  # s = 0: the dependent coordinates' amplitudes are free
            free = ", ".join(n for n, s in zip(names, shape) if math.isnan(s))
            left_out.append(f"mode {md.index} (s = 0: {free} free)")
            continue
        phases = np.zeros(len(shape)) if md.shape_phase_deg is None else np.radians(md.shape_phase_deg)
        real = shape * np.cos(phases)  # Re φ at phase 0, φₖ = shapeₖ·e^(i·phaseₖ)
        largest = max((abs(real[k]) for k in angle_index), default=0.0)
        if largest == 0.0:
            left_out.append(f"mode {md.index} (turns no frame)")
            continue
        a = LARGEST_ANGLE / largest
        moved = q0 + a * real
        series = [_ground(rest + bodies.at(moved) + [p for rim in bodies.circles(moved) for p in rim])]
        series += _series(bodies, q0, pairs, "dashed", "0.5", "at rest")
        series += _series(bodies, moved, pairs, "line", "C0", f"q₀ + {a:.3g}·Re φ")
        phase = " at phase 0 (Re φ)" if md.shape_phase_deg is not None else ""
        panels.append(
            Panel(
                f"{mode_title(md)}, drawn at q = q₀ + {a:.3g}·φ{phase}",
                "u [m]: the side view (from −y) turned 30° about z",
                "v [m]: raised 20°",
                tuple(series),
                equal_aspect=True,
            )
        )
    heading = f"mode shapes: {title}"
    if left_out:
        heading += "\nnot drawn: " + "; ".join(left_out)
    if not panels:
        raise VibcalcError("no mode shapes to draw: " + "; ".join(left_out), source=analysis.problem.source)
    return Figure(heading, tuple(panels))
