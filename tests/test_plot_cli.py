"""``vibcalc simulate`` and ``--plot`` on the command line: streams, exit codes, files.

The numbers themselves are checked against independent truths in
test_time_response.py and test_drawing.py; here the shell: what goes to
stdout and stderr, when, and in which form."""

from __future__ import annotations

import json
import math
import sys
import xml.etree.ElementTree as ET
from importlib import resources

import jsonschema
import pytest
from conftest import PROBLEMS_DIR
from test_environment import _pty_env, fake, invoke, run_in_pty

from vibcalc.cli import app

PENDULUM = str(PROBLEMS_DIR / "simple-pendulum.txt")
DOUBLE = str(PROBLEMS_DIR / "double-pendulum.txt")
CHAIN = str(PROBLEMS_DIR / "two-mass-three-springs.txt")
SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))


def _rows(stdout: str, table: str = "time-response") -> list[list[float]]:
    lines = stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"# {table} "))
    rows = []
    for line in lines[start + 1 :]:
        if line.startswith("#"):
            break
        rows.append([float(x) for x in line.split()])
    return rows


def test_simulate_prints_t_and_every_coordinate(runner):
    result = runner.invoke(app, ["simulate", PENDULUM, "--until", "2", "--every", "0.5", "--initial", "theta=1.5"])
    assert result.exit_code == 0, result.stderr
    rows = _rows(result.stdout)
    assert [row[0] for row in rows] == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert rows[0][1] == 1.5
    # the large swing is slower than the small one (period 2.0 s): at t = 2 it has not come back
    assert rows[-1][1] < 1.4
    assert "energy drift" in result.stdout and "\x1b[" not in result.stdout


def test_simulate_json_validates_and_reads_stdin(runner):
    text = open(DOUBLE, encoding="utf-8").read()
    result = runner.invoke(app, ["simulate", "-", "--until", "1", "--every", "0.25", "--json"], input=text)
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    jsonschema.validate(data, SCHEMA)
    simulation = data["simulation"]
    assert data["command"] == "simulate" and data["file"] == "<stdin>"
    assert simulation["times_s"] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert len(simulation["positions"]) == 5 and len(simulation["positions"][0]) == 2
    assert simulation["conservative"] is True and simulation["energy_drift"] < 1e-9


@pytest.mark.parametrize(
    "args",
    [
        ["--until", "0"],
        ["--until", "nan"],
        ["--every", "-1"],
        ["--amplitude", "0"],
        ["--until", "1000", "--every", "0.0001"],  # ten million rows
        ["--initial", "phi=1"],  # not a coordinate
        ["--initial", "theta=1+"],  # numbers only
        ["--plot", "picture.gif"],
    ],
)
def test_wrong_usage_exits_2_with_nothing_on_stdout(runner, args):
    result = runner.invoke(app, ["simulate", PENDULUM, *args])
    assert result.exit_code == 2, result.stdout + result.stderr
    assert result.stdout == ""
    assert "Traceback" not in result.stderr


def test_freq_has_no_picture(runner):
    result = runner.invoke(app, ["freq", PENDULUM, "--plot", "term"])
    assert result.exit_code == 2


def test_modes_plot_file_leaves_the_results_unchanged(runner, tmp_path):
    plain = runner.invoke(app, ["modes", DOUBLE])
    target = tmp_path / "modes.svg"
    drawn = runner.invoke(app, ["modes", DOUBLE, "--plot", str(target)])
    assert drawn.exit_code == 0, drawn.stderr
    assert drawn.stdout == plain.stdout
    root = ET.parse(target).getroot()
    assert root.tag.endswith("svg")


def test_simulate_plot_png(runner, tmp_path):
    from matplotlib.image import imread

    target = tmp_path / "motion.png"
    result = runner.invoke(app, ["simulate", DOUBLE, "--until", "1", "--plot", str(target)])
    assert result.exit_code == 0, result.stderr
    height, width = imread(target).shape[:2]
    assert (width, height) == (700, 680)  # two panels of 7 × 3.4 inches at 100 dpi


def test_unwritable_picture_fails_before_the_results(runner, tmp_path):
    result = runner.invoke(app, ["modes", DOUBLE, "--plot", str(tmp_path / "missing" / "modes.png")])
    assert result.exit_code == 3
    assert result.stdout == ""
    assert "E502" in result.stderr and "cannot write" in result.stderr


def test_one_picture_file_for_one_problem(runner, tmp_path):
    result = runner.invoke(app, ["modes", DOUBLE, CHAIN, "--plot", str(tmp_path / "m.png")])
    assert result.exit_code == 2 and result.stdout == ""
    assert not (tmp_path / "m.png").exists()


def test_modes_without_values_cannot_be_drawn(runner, tmp_path):
    spring_pendulum = str(PROBLEMS_DIR / "spring-pendulum.txt")
    result = runner.invoke(app, ["modes", spring_pendulum, "--plot", str(tmp_path / "m.png")])
    assert result.exit_code == 1 and result.stdout == ""
    assert "needs a value for every parameter" in result.stderr


def test_terminal_picture_follows_the_results_on_a_terminal():
    code, out, err = invoke(["modes", CHAIN, "--plot", "term", "--no-color"], fake(tty=True, color=True))
    assert code == 0, err
    results, picture = out.split("mode shapes: Two masses and three springs")
    assert "natural frequencies" in results
    assert "x1" in picture and "x2" in picture and "\x1b[" not in out
    code, out, _ = invoke(["modes", CHAIN, "--plot", "term"], fake(tty=True, color=True))
    assert "\x1b[" in out.split("mode shapes: Two masses")[0]  # the coloured table; bars are text


def test_terminal_picture_goes_to_stderr_in_a_pipe_and_with_json():
    code, out, err = invoke(["simulate", PENDULUM, "--until", "1", "--plot", "term"], fake(tty=False))
    assert code == 0
    assert "┌" not in out and "time response: Simple pendulum" in err
    assert "\x1b[" not in err  # not a terminal: ASCII marks, no colour
    code, out, err = invoke(["simulate", PENDULUM, "--until", "1", "--plot", "term", "--json"], fake(tty=True))
    assert code == 0
    json.loads(out)  # stdout stays one JSON object
    assert "time response: Simple pendulum" in err


def test_terminal_colour_only_without_no_color():
    _, _, err = invoke(["simulate", PENDULUM, "--until", "1", "--plot", "term", "--json"], fake(tty=True, color=False))
    assert "┌" in err and "\x1b[" not in err
    _, _, err = invoke(["simulate", PENDULUM, "--until", "1", "--plot", "term", "--json"], fake(tty=True, color=True))
    assert "\x1b[" in err


# ---- the progress bar, on a real terminal ----------------------------------------------------------

EAGER = (
    "import sys, vibcalc.runtime.progress as p; p.DELAY_SECONDS = 0; "
    "sys.argv = ['vibcalc'] + sys.argv[1:]; from vibcalc.cli import main; sys.exit(main())"
)
LONG = ["simulate", DOUBLE, "--until", "30", "--every", "1", "--format", "plain"]


def test_progress_bar_on_a_terminal():
    code, out = run_in_pty([sys.executable, "-c", EAGER, *LONG], _pty_env())
    assert code == 0, out
    assert "simulating" in out and "%" in out  # the bar ran
    assert "# time-response t theta1 theta2" in out


@pytest.mark.parametrize("extra, args", [({"NO_COLOR": "1"}, []), ({}, ["--no-color"])])
def test_no_progress_bar_without_colour(extra, args):
    code, out = run_in_pty([sys.executable, "-c", EAGER, *LONG, *args], _pty_env(**extra))
    assert code == 0, out
    assert "simulating" not in out and "\x1b[" not in out
    assert math.isfinite(float(out.split("# time-response t theta1 theta2")[1].split()[1]))
