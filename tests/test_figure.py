"""The picture data: checked shapes and a plain-data form for JSON and tests."""

import json

import pytest

from vibcalc.figure import Band, Figure, Marker, Panel, Series


def test_series_needs_as_many_x_as_y():
    with pytest.raises(ValueError, match="2 x values but 3 y values"):
        Series("q", (0.0, 1.0), (0.0, 1.0, 2.0))


def test_series_style_is_checked():
    with pytest.raises(ValueError, match="unknown style"):
        Series("q", (0.0,), (1.0,), style="wiggly")


def test_to_dict_is_plain_json_data():
    figure = Figure(
        "Bode",
        (
            Panel(
                "amplitude",
                "ω [rad/s]",
                "|X/F| [m/N]",
                (Series("x", (1.0, 2.0), (0.5, 0.25)),),
                logx=True,
                bands=(Band(1.0, 1.5, "unstable"),),
                markers=(Marker(1.2, "ω₁"),),
            ),
        ),
    )
    data = json.loads(json.dumps(figure.to_dict()))
    panel = data["panels"][0]
    assert panel["series"][0]["y"] == [0.5, 0.25]
    assert panel["logx"] is True and panel["logy"] is False
    assert panel["bands"] == [{"start": 1.0, "stop": 1.5, "label": "unstable"}]
    assert panel["markers"] == [{"x": 1.2, "y": None, "label": "ω₁"}]
