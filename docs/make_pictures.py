"""Regenerate the pictures of the README (docs/pictures/*.png) from the problem library.

    uv run python docs/make_pictures.py

Each picture is what the command line draws (``vibcalc modes FILE --plot F.png``,
``vibcalc simulate FILE ... --plot F.png``, ``vibcalc sweep FILE RANGE --plot F.png``,
``vibcalc response FILE --plot F.png``); the files carry no date, so they
change only when the drawing does.
"""

from __future__ import annotations

from pathlib import Path

from vibcalc.analysis.response import response_figure
from vibcalc.analysis.sweep import load_swept, parse_axis, sweep_figure
from vibcalc.drawing import modes_figure
from vibcalc.lang.build import load
from vibcalc.render.plot import draw
from vibcalc.answers import forced_response, parameter_sweep, shapes_analysed, simulation
from vibcalc.time_response import time_response_figure

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "pictures"


def _problem(name: str):
    path = ROOT / "problems" / f"{name}.txt"
    return load(path.read_text(encoding="utf-8"), f"problems/{name}.txt")


def main() -> None:
    OUT.mkdir(exist_ok=True)
    # vibcalc modes problems/coupled-pendulums.txt --plot docs/pictures/modes-coupled-pendulums.png
    answer, analysis = shapes_analysed(_problem("coupled-pendulums"))
    draw(modes_figure(analysis, answer.title), str(OUT / "modes-coupled-pendulums.png"))
    # vibcalc simulate problems/coupled-pendulums.txt --until 20 --initial theta1=0.2 --plot ...
    report = simulation(_problem("coupled-pendulums"), until=20.0, every=0.02, initial=("theta1=0.2",))
    figure = time_response_figure(report.time_response, f"time response: {report.title}")
    draw(figure, str(OUT / "simulate-coupled-pendulums.png"))
    # vibcalc sweep problems/gyroscopic-stabilised.txt Omega=0:3:0.01 --plot docs/pictures/sweep-gyroscopic.png
    axes = [parse_axis("Omega=0:3:0.01")]
    name = "problems/gyroscopic-stabilised.txt"
    text = (ROOT / name).read_text(encoding="utf-8")
    report = parameter_sweep(load_swept(text, name, {}, {}, axes), axes)
    draw(sweep_figure(report.sweep), str(OUT / "sweep-gyroscopic.png"))
    # vibcalc response problems/vibration-absorber.txt --plot docs/pictures/response-vibration-absorber.png
    report = forced_response(_problem("vibration-absorber"))
    draw(response_figure(report.response), str(OUT / "response-vibration-absorber.png"))
    for path in sorted(OUT.glob("*.png")):
        print(f"{path.relative_to(ROOT)}: {path.stat().st_size // 1024} KiB")


if __name__ == "__main__":
    main()
