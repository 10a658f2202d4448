"""Mode shapes drawn as the mechanism: the drawn places are the file's positions at q₀ + a·φ.

The truths are independent of vibcalc: the mode shapes from scipy's eigh on
M and K written by hand, the positions from the pendulum's geometry."""

import math
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import load
from scipy.linalg import eigh

from vibcalc.answers import shapes_analysed
from vibcalc.drawing import modes_figure

DOUBLE = """coordinates: theta1, theta2
parameters: m = 1, l = 1.5, g = 9.81
point P1 = (l*sin(theta1), -l*cos(theta1))
point P2 = P1 + (l*sin(theta2), -l*cos(theta2))
mass m at P1
mass m at P2
gravity g
"""


def _figure(text):
    answer, analysis = shapes_analysed(load(text))
    return answer, modes_figure(analysis, answer.title)


def _scale(panel) -> float:
    return float(re.search(r"q₀ \+ ([0-9.e+-]+)·φ", panel.title).group(1))


def test_double_pendulum_is_drawn_displaced_along_each_mode():
    l, g = 1.5, 9.81
    M = np.array([[2.0, 1.0], [1.0, 1.0]]) * l * l
    K = np.array([[2.0, 0.0], [0.0, 1.0]]) * g * l
    omega2, shapes = eigh(K, M)
    _, figure = _figure(DOUBLE)
    assert len(figure.panels) == 2
    for panel, w2, phi in zip(figure.panels, omega2, shapes.T):
        assert panel.equal_aspect
        assert f"ω = {math.sqrt(w2):.6g} rad/s" in panel.title
        phi = phi / phi[np.argmax(np.abs(phi))]
        a = _scale(panel)
        rods = [s for s in panel.series if s.style == "line"]
        assert len(rods) == 2  # O–P1 and P1–P2, nothing else (P2 is not at a fixed distance from O)
        places = next(s for s in panel.series if s.label == "places")
        drawn = sorted(zip(places.x, places.y), key=lambda p: p[1], reverse=True)
        for sign in (1, -1):  # the mode's sign is a convention
            t1, t2 = sign * a * phi
            p1 = (l * math.sin(t1), -l * math.cos(t1))
            p2 = (p1[0] + l * math.sin(t2), p1[1] - l * math.cos(t2))
            if math.isclose(drawn[0][0], p1[0], abs_tol=1e-3 * l):
                break
        assert drawn[0] == pytest.approx(p1, rel=2e-3, abs=1e-3)
        assert drawn[1] == pytest.approx(p2, rel=2e-3, abs=1e-3)
        for rod in rods:  # rods keep their length: the positions are exact, not linearized
            assert math.hypot(rod.x[1] - rod.x[0], rod.y[1] - rod.y[0]) == pytest.approx(l, rel=1e-9)
        moved = max(math.hypot(x - x0, y - y0) for (x, y), (x0, y0) in zip(drawn, [(0, -l), (0, -2 * l)]))
        assert moved == pytest.approx(2 * l / 6, rel=1e-2)  # the largest displacement: a sixth of the drawing


def test_equilibrium_is_drawn_beside_the_displaced_mechanism():
    _, figure = _figure(DOUBLE)
    rest = [s for s in figure.panels[0].series if s.style == "dashed"]
    ends = {(round(x, 9), round(y, 9)) for s in rest for x, y in zip(s.x, s.y)}
    assert ends == {(0.0, 0.0), (0.0, -1.5), (0.0, -3.0)}


def test_coupled_pendulums_have_their_spring_and_their_own_pivots():
    text = """coordinates: theta1, theta2
parameters: m = 1, l = 1, g = 9.81, k = 5, d = 0.5
point P1 = (l*sin(theta1), -l*cos(theta1))
point P2 = (d + l*sin(theta2), -l*cos(theta2))
mass m at P1
mass m at P2
spring k between P1 and P2 length d
gravity g
"""
    _, figure = _figure(text)
    panel = figure.panels[1]
    springs = [s for s in panel.series if s.style == "spring"]
    rods = [s for s in panel.series if s.style == "line"]
    assert len(springs) == 1 and len(rods) == 2
    pivots = sorted((round(s.x[0], 12), round(s.y[0], 12)) for s in rods)
    assert pivots == [(0.0, 0.0), (0.5, 0.0)]
    bobs = {(round(s.x[1], 12), round(s.y[1], 12)) for s in rods}
    assert {(round(x, 12), round(y, 12)) for x, y in zip(springs[0].x, springs[0].y)} == bobs


def test_scalar_coordinates_get_a_bar_chart_of_each_shape():
    text = """coordinates: x1, x2, x3
parameters: m = 1, k = 100
mass m at x1
mass 2*m at x2
mass m at x3
spring k stretch x1
spring k stretch x2 - x1
spring k stretch x3 - x2
spring k stretch x3
"""
    M = np.diag([1.0, 2.0, 1.0])
    K = 100 * np.array([[2.0, -1, 0], [-1, 2, -1], [0, -1, 2]])
    omega2, shapes = eigh(K, M)
    report, figure = _figure(text)
    assert len(figure.panels) == 3
    for panel, w2, phi in zip(figure.panels, omega2, shapes.T):
        (bars,) = panel.series
        assert bars.style == "bar"
        assert [name for _, name in panel.xticks] == ["x1", "x2", "x3"]
        phi = phi / phi[np.argmax(np.abs(phi))]
        assert f"{math.sqrt(w2):.6g}" in panel.title
        assert np.allclose(bars.y, phi, atol=1e-9) or np.allclose(bars.y, -phi, atol=1e-9)


def test_symbolic_parameters_are_refused_with_the_names():
    from vibcalc.errors import VibcalcError

    answer, analysis = shapes_analysed(load(DOUBLE.replace("l = 1.5", "l")))
    with pytest.raises(VibcalcError, match="missing: l"):
        modes_figure(analysis, answer.title)


def test_periodic_coefficients_have_no_shapes_to_draw():
    from conftest import PROBLEMS

    from vibcalc.errors import VibcalcError

    answer, analysis = shapes_analysed(load(next(p for p in PROBLEMS if p.stem == "kapitza-stable")))
    with pytest.raises(VibcalcError, match="no mode shapes to draw: its coefficients vary periodically"):
        modes_figure(analysis, answer.title)


def test_the_animation_moves_each_place_through_one_cycle_of_its_mode():
    """Frame k of the double pendulum's animation puts P1, P2 at q = a·φ·cos(2πk/N), φ from numpy's eigh of the
    hand-built M, K (a real mode: every place in phase), with rods of length l in every frame."""
    from vibcalc.drawing import FRAMES, modes_animation

    l, g = 1.5, 9.81
    M = np.array([[2.0, 1.0], [1.0, 1.0]]) * l * l
    K = np.array([[2.0, 0.0], [0.0, 1.0]]) * g * l
    _, shapes = eigh(K, M)
    answer, analysis = shapes_analysed(load(DOUBLE))
    animation = modes_animation(analysis, answer.title)
    assert len(animation.panels) == 2
    for panel, phi in zip(animation.panels, shapes.T):
        phi = phi / phi[np.argmax(np.abs(phi))]
        a = _scale(panel)
        assert len(panel.frames) == FRAMES
        assert all(s.color == "0.7" for s in panel.still)  # the equilibrium, unmoved
        sign = None
        for k, frame in enumerate(panel.frames):
            places = next(s for s in frame if s.label == "places")
            drawn = sorted(zip(places.x, places.y), key=lambda p: p[1], reverse=True)
            for trial in (1, -1) if sign is None else (sign,):  # the mode's sign is a convention
                t1, t2 = trial * a * phi * math.cos(2 * math.pi * k / FRAMES)
                p1 = (l * math.sin(t1), -l * math.cos(t1))
                p2 = (p1[0] + l * math.sin(t2), p1[1] - l * math.cos(t2))
                if drawn[0] == pytest.approx(p1, rel=2e-3, abs=1e-3):
                    sign = trial
                    break
            assert drawn[0] == pytest.approx(p1, rel=2e-3, abs=1e-3), k
            assert drawn[1] == pytest.approx(p2, rel=2e-3, abs=1e-3), k
            for rod in (s for s in frame if s.style == "line"):
                assert math.hypot(rod.x[1] - rod.x[0], rod.y[1] - rod.y[0]) == pytest.approx(l, rel=1e-9)


# ---- a body rolling without slipping: the disc on its track (issue 25, point 6) -----------------------------
ROOT = Path(__file__).resolve().parents[1] / "problems"


def _rolling_figure(name):
    answer, analysis = shapes_analysed(load(ROOT / f"{name}.txt"))
    return answer, analysis, modes_figure(analysis, answer.title)


def _radii(series, centre):
    return [math.hypot(x - centre[0], y - centre[1]) for x, y in zip(series.x, series.y)]


def test_a_disc_in_a_circular_track_is_drawn_as_the_disc_in_its_track_not_a_pendulum():
    """disc-in-circular-track.txt (R = 0.5, r = 0.1): the track is the circle of radius R about the origin, the
    disc a circle of radius r about the displaced centre C = (R − r)(sin θ, −cos θ), touching the track from
    inside; no rod from the track's centre to C. The geometry is the problem's, by hand."""
    R, r = 0.5, 0.1
    _, _, figure = _rolling_figure("disc-in-circular-track")
    (panel,) = figure.panels
    track = next(s for s in panel.series if s.label == "track")
    assert _radii(track, (0.0, 0.0)) == pytest.approx([R] * len(track.x), abs=1e-12)
    disc = next(s for s in panel.series if s.label == "disc")
    cx, cy = (sum(disc.x[:-1]) / (len(disc.x) - 1), sum(disc.y[:-1]) / (len(disc.y) - 1))
    assert math.hypot(cx, cy) == pytest.approx(R - r, rel=1e-9)  # the centre on its circle of radius R − r
    assert _radii(disc, (cx, cy)) == pytest.approx([r] * len(disc.x), rel=1e-9)
    theta = math.atan2(cx, -cy)
    a = _scale(panel)
    assert abs(theta) == pytest.approx(a, rel=3e-3)  # q = q₀ + a·φ, φ = 1 (θ its only coordinate; a to 3 digits)
    assert max(_radii(disc, (0.0, 0.0))) == pytest.approx(R, rel=1e-3)  # it touches the track
    assert not [s for s in panel.series if s.label == "rod"]  # no pendulum
    # the radius drawn on the disc turns by φ = −(R − r)θ/r (rolling), from its start along +x
    body = next(s for s in panel.series if s.label == "body")
    turn = math.atan2(body.y[1] - body.y[0], body.x[1] - body.x[0])
    assert math.hypot(body.x[1] - body.x[0], body.y[1] - body.y[0]) == pytest.approx(r, rel=1e-9)
    assert turn == pytest.approx(-(R - r) * theta / r, rel=1e-6)


def test_the_disc_rolls_along_its_track_in_every_frame_of_the_animation():
    from vibcalc.drawing import modes_animation

    R, r = 0.5, 0.1
    answer, analysis, _ = _rolling_figure("disc-in-circular-track")
    (panel,) = modes_animation(analysis, answer.title).panels
    assert [s.label for s in panel.still if s.label == "track"] == ["track"]  # drawn once, not per frame
    for frame in panel.frames:
        disc = next(s for s in frame if s.label == "disc")
        cx, cy = (sum(disc.x[:-1]) / (len(disc.x) - 1), sum(disc.y[:-1]) / (len(disc.y) - 1))
        assert math.hypot(cx, cy) == pytest.approx(R - r, rel=1e-9)
        assert max(_radii(disc, (0.0, 0.0))) == pytest.approx(R, rel=1e-3)
        assert not [s for s in frame if s.label in ("rod", "track")]


def test_a_cylinder_rolling_on_the_floor_gets_the_floor_and_a_pendulum_keeps_its_rod():
    R = 0.2  # rolling-cylinder-spring.txt: radius R, centre at (x, R) rolling on y = 0
    _, _, figure = _rolling_figure("rolling-cylinder-spring")
    (panel,) = figure.panels
    floor = next(s for s in panel.series if s.label == "track")
    assert floor.y == pytest.approx((0.0, 0.0), abs=1e-9) and floor.x[0] < -R < R < floor.x[1]
    disc = next(s for s in panel.series if s.label == "disc")
    assert min(disc.y) == pytest.approx(0.0, abs=1e-9) and max(disc.y) == pytest.approx(2 * R, rel=1e-9)
    # a rod turning about its pivot is no rolling disc: its rod stays, no track, no disc
    _, _, figure = _rolling_figure("compound-pendulum")
    labels = {s.label for s in figure.panels[0].series}
    assert "rod" in labels and "track" not in labels and "disc" not in labels
