"""Drawing a Figure: valid files, the plotted data equal to the figure's numbers, the terminal text.

No pixel comparisons: the files are checked for being complete and readable,
the matplotlib axes for holding exactly the figure's numbers."""

import math
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.errors import UsageError, WriteError
from vibcalc.figure import Band, Figure, Marker, Panel, Series
from vibcalc.render import plot
from vibcalc.render.plot import draw, matplotlib_figure, plot_kind, spring_zigzag, terminal_text

W = tuple(float(w) for w in np.logspace(0, 2, 50))
AMPLITUDE = tuple(float(1 / abs(100 - w * w + 0.5j * w)) for w in W)


def bode() -> Figure:
    return Figure(
        "Bode",
        (
            Panel(
                "amplitude",
                "ω [rad/s]",
                "|X/F| [m/N]",
                (Series("x", W, AMPLITUDE), Series("2x", W, tuple(2 * a for a in AMPLITUDE), style="dashed")),
                logx=True,
                logy=True,
                bands=(Band(20.0, 40.0, "unstable"),),
                markers=(Marker(10.0, "ω₁"), Marker(20.0, "peak", 0.01)),
            ),
            Panel(
                "mechanism",
                "x [m]",
                "y [m]",
                (
                    Series("k", (0.0, 1.0), (0.0, 0.0), style="spring"),
                    Series("rod", (1.0, 1.5), (0.0, -1.0)),
                    Series("m", (1.5,), (-1.0,), style="points"),
                ),
                equal_aspect=True,
            ),
            Panel(
                "mode 1",
                "coordinate",
                "amplitude",
                (Series("mode 1", (0.0, 1.0, 2.0), (0.5, -1.0, 0.2), style="bar"),),
                xticks=((0.0, "x"), (1.0, "θ"), (2.0, "y")),
            ),
        ),
    )


def _lines(ax):
    return {line.get_gid(): line for line in ax.get_lines() if line.get_gid()}


def test_plotted_curves_are_the_figures_numbers():
    mpl = matplotlib_figure(bode())
    bode_ax, mech_ax, bar_ax = mpl.axes
    lines = _lines(bode_ax)
    assert tuple(lines["series0"].get_xdata()) == W
    assert tuple(lines["series0"].get_ydata()) == AMPLITUDE
    assert tuple(lines["series1"].get_ydata()) == tuple(2 * a for a in AMPLITUDE)
    assert lines["series1"].get_linestyle() == "--"
    assert bode_ax.get_xscale() == "log" and bode_ax.get_yscale() == "log"
    assert bode_ax.get_xlabel() == "ω [rad/s]" and bode_ax.get_ylabel() == "|X/F| [m/N]"
    markers = [line for line in bode_ax.get_lines() if line.get_gid() == "marker"]
    assert [tuple(m.get_xdata()) for m in markers] == [(10.0, 10.0), (20.0,)]
    assert tuple(markers[1].get_ydata()) == (0.01,)
    bands = [p for p in bode_ax.patches if p.get_gid() == "band"]
    assert len(bands) == 1
    band = bands[0]
    if hasattr(band, "get_width"):  # a Rectangle since matplotlib 3.9
        x0, x1 = band.get_x(), band.get_x() + band.get_width()
    else:
        x0, x1 = band.get_xy()[0][0], band.get_xy()[2][0]
    assert (min(x0, x1), max(x0, x1)) == (20.0, 40.0)


def test_mechanism_is_drawn_to_scale_with_springs_as_zigzags():
    mech_ax = matplotlib_figure(bode()).axes[1]
    assert mech_ax.get_aspect() == 1.0
    lines = _lines(mech_ax)
    spring = lines["series0"]
    xs, ys = list(spring.get_xdata()), list(spring.get_ydata())
    assert (xs[0], ys[0]) == (0.0, 0.0) and (xs[-1], ys[-1]) == (1.0, 0.0)  # the spring's ends, exactly
    assert len(xs) > 10 and max(abs(y) for y in ys) > 0  # teeth across the line
    assert tuple(lines["series1"].get_xdata()) == (1.0, 1.5)
    assert lines["series2"].get_marker() == "o"


def test_bars_are_the_values_with_the_coordinates_names():
    bar_ax = matplotlib_figure(bode()).axes[2]
    heights = [p.get_height() for p in bar_ax.patches]
    assert heights == [0.5, -1.0, 0.2]
    assert [t.get_text() for t in bar_ax.get_xticklabels()] == ["x", "θ", "y"]


def test_zigzag_ends_at_its_points_and_stays_within_its_width():
    xs, ys = spring_zigzag(0.0, 0.0, 0.0, -2.0)
    assert (xs[0], ys[0], xs[-1], ys[-1]) == (0.0, 0.0, 0.0, -2.0)
    assert max(abs(x) for x in xs) == pytest.approx(0.16)  # 8 % of the length across
    assert all(-2.0 <= y <= 0.0 for y in ys)
    assert spring_zigzag(1.0, 1.0, 1.0, 1.0) == ([1.0, 1.0], [1.0, 1.0])


def test_png_is_written_and_readable(tmp_path):
    from matplotlib.image import imread

    target = tmp_path / "bode.png"
    assert draw(bode(), str(target)) == str(target)
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = imread(target)
    width, height = plot.PANEL_SIZE[0] * plot.DPI, plot.PANEL_SIZE[1] * plot.DPI * 3
    assert image.shape[1] == pytest.approx(width, abs=2) and image.shape[0] == pytest.approx(height, abs=2)
    assert oct(target.stat().st_mode & 0o777) != "0o600"  # an ordinary file, not mkstemp's private one
    assert [p.name for p in tmp_path.iterdir()] == ["bode.png"]  # no temporary left beside it


def test_svg_parses_and_pdf_starts_right(tmp_path):
    draw(bode(), str(tmp_path / "bode.svg"))
    root = ET.parse(tmp_path / "bode.svg").getroot()
    assert root.tag.endswith("svg")
    draw(bode(), str(tmp_path / "bode.PDF"))
    data = (tmp_path / "bode.PDF").read_bytes()
    assert data.startswith(b"%PDF") and data.rstrip().endswith(b"%%EOF")


def test_files_are_reproducible(tmp_path):
    draw(bode(), str(tmp_path / "a.svg"))
    draw(bode(), str(tmp_path / "b.svg"))
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()


@pytest.mark.parametrize("target", ["bode.jpg", "bode", "terminal", ".png", "out.txt"])
def test_unknown_target_is_a_usage_error(target):
    with pytest.raises(UsageError) as caught:
        plot_kind(target)
    assert caught.value.code == "E420"


def test_unwritable_target_is_a_write_error(tmp_path):
    with pytest.raises(WriteError) as caught:
        draw(bode(), str(tmp_path / "no" / "such" / "dir.png"))
    assert caught.value.code == "E502"


def test_failure_leaves_neither_a_file_nor_a_temporary(tmp_path, monkeypatch):
    target = tmp_path / "bode.png"
    target.write_bytes(b"old picture")

    def broken(self, *args, **kwargs):
        raise RuntimeError("disk on fire")

    from matplotlib.figure import Figure as MplFigure

    monkeypatch.setattr(MplFigure, "savefig", broken)
    with pytest.raises(RuntimeError):
        draw(bode(), str(target))
    assert target.read_bytes() == b"old picture"  # the old file untouched, not half replaced
    assert os.listdir(tmp_path) == ["bode.png"]


def test_terminal_text_draws_every_panel_without_ansi_unless_asked():
    text = terminal_text(bode(), color=False, width=80)
    assert "\x1b" not in text
    assert "amplitude" in text and "mechanism" in text and "mode 1" in text
    assert "ω₁ at 10" in text and "unstable: 20 to 40" in text
    # the bar panel: one line per coordinate with its value
    assert any(line.split()[:2] == ["mode", "1"] and "θ" in line and "-1" in line for line in text.splitlines())
    assert all(len(line) <= 80 for line in text.splitlines())
    assert "\x1b[" in terminal_text(bode(), color=True)


def test_terminal_draw_writes_to_the_stream_it_is_given():
    import io

    stream = io.StringIO()
    text = draw(bode(), "term", stream=stream)
    assert stream.getvalue() == text and "Bode" in text


def test_terminal_skips_what_a_log_axis_cannot_show():
    figure = Figure("f", (Panel("p", "x", "y", (Series("s", (0.0, 1.0, 10.0), (1.0, math.nan, 2.0)),), logx=True),))
    text = terminal_text(figure)
    assert "p" in text and "nothing to draw" not in text
    empty = Figure("f", (Panel("p", "x", "y", (Series("s", (0.0,), (1.0,)),), logx=True),))
    assert "nothing to draw" in terminal_text(empty)


def test_close_vertical_lines_share_one_label_and_every_line_is_drawn():
    # the absorber's resonances: x and xa peak 0.3 % apart near each natural frequency
    markers = (
        Marker(17.0757, "resonance x"),
        Marker(23.3965, "resonance x"),
        Marker(17.1326, "resonance xa"),
        Marker(23.2887, "resonance xa"),
        Marker(50.0, "critical speed"),
        Marker(1.0, "peak", 0.5),
    )
    assert plot._line_labels(markers) == [
        (17.0757, "resonance x, xa"),
        (23.2887, "resonance xa, x"),
        (50.0, "critical speed"),
    ]
    figure = Figure("f", (Panel("p", "ω", "|X|", (Series("x", W, AMPLITUDE),), markers=markers),))
    ax = matplotlib_figure(figure).axes[0]
    lines = [line for line in ax.get_lines() if line.get_gid() == "marker"]
    assert sorted(line.get_xdata()[0] for line in lines) == sorted(m.x for m in markers)
    texts = [t.get_text() for t in ax.texts]
    assert texts == ["peak", "resonance x, xa", "resonance xa, x", "critical speed"]
    # the close labels sit on different rows
    rows = [t.xyann[1] for t in ax.texts[1:]]
    assert rows[0] != rows[1] and rows[0] == rows[2]


def test_line_labels_never_overlap_and_stay_inside_the_axes():
    # three resonances 5 % apart (each label wider than the gap on a 3-decade log axis), one at the right edge
    xs = (10.0, 10.5, 11.0, 11.6, 500.0, 990.0)
    markers = tuple(Marker(x, f"resonance x{i}") for i, x in enumerate(xs))
    w = tuple(float(v) for v in np.geomspace(1, 1000, 50))
    figure = Figure(
        "f", (Panel("p", "ω", "|X|", (Series("x", w, (1.0,) * 50),), logx=True, logy=True, markers=markers),)
    )
    mpl = matplotlib_figure(figure)
    mpl.draw_without_rendering()
    ax = mpl.axes[0]
    renderer = mpl.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.texts]
    assert len(boxes) == len(xs)
    frame = ax.get_window_extent(renderer)
    for i, a in enumerate(boxes):
        assert frame.x0 <= a.x0 and a.x1 <= frame.x1 and frame.y0 <= a.y0 and a.y1 <= frame.y1, ax.texts[i].get_text()
        for j in range(i + 1, len(boxes)):
            assert not a.overlaps(boxes[j]), (ax.texts[i].get_text(), ax.texts[j].get_text())
    # each label beside its own line: its near edge within a few points of the line's x
    for text, box, x in zip(ax.texts, boxes, xs, strict=True):
        line = ax.transData.transform((x, 1.0))[0]
        assert min(abs(box.x0 - line), abs(box.x1 - line)) <= 4 * mpl.dpi / 72, text.get_text()


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(st.floats(0, 100), st.floats(0.5, 30)), min_size=1, max_size=12),
    st.floats(0, 3),
)
def test_label_rows_put_no_two_labels_of_a_row_within_the_gap(spans, gap):
    spans = sorted(spans)
    right = 140.0
    placed = plot.label_rows(spans, right, gap)
    boxes = []
    for (x, width), (row, left) in zip(spans, placed, strict=True):
        start = x - gap - width if left else x + gap
        boxes.append((row, start, start + width))
        assert left == (x + gap + width > right)
    for i, (row, a, b) in enumerate(boxes):
        for other, c, d in boxes[i + 1 :]:
            if other == row:
                assert b + gap <= c or d + gap <= a
