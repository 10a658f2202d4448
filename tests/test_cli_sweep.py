"""vibcalc sweep on the command line: output, exit codes, stdin, --jobs, --dask, --help."""

from __future__ import annotations

import json
import subprocess
import sys
from importlib import resources

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR

from vibcalc.cli import app

SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
ONE_DOF = "coordinates: x\nparameters: m = 2, k = 8\nmass m at x\nspring k stretch x\n"
GYRO = str(PROBLEMS_DIR / "gyroscopic-stabilised.txt")


def test_sweep_from_stdin_plain(runner):
    result = runner.invoke(app, ["sweep", "-", "k=100:1000:50"], input=ONE_DOF)
    assert result.exit_code == 0, result.stderr
    rows = [line.split() for line in result.stdout.splitlines() if line and not line.startswith("#")]
    grid = [r for r in rows if len(r) == 4]  # k, ω1, σ1 (empty), stable
    assert [float(r[0]) for r in grid] == [100.0 + 50 * i for i in range(19)]
    assert [float(r[1]) for r in grid] == pytest.approx([np.sqrt((100 + 50 * i) / 2) for i in range(19)], rel=1e-9)


def test_sweep_json_validates_and_finds_the_instability(runner):
    result = runner.invoke(app, ["sweep", GYRO, "Omega=0:3:0.05", "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    jsonschema.validate(data, SCHEMA)
    assert data["command"] == "sweep"
    changes = [c for c in data["sweep"]["crossings"] if c["kind"] != "critical speed"]
    assert [round(c["value"], 9) for c in changes] == [1.0, round(2**0.5, 9)]


@pytest.mark.parametrize(
    "args, words",
    [
        (["k=1:2:0"], "the step must be positive"),
        (["k"], "expected name=start:stop:step"),
        (["kk=1:2:3n"], "did you mean 'k'"),
        (["k=1:2:3n", "m=1:2:3n", "k=2:3:3n"], "at most two parameters"),
        (["k=1:10:1", "--log"], "--log needs a count"),
        (["k=1:2:3n", "--jobs", "0"], "--jobs"),
        (["k=1:2:3n", "--jobs", "2", "--dask", "tcp://127.0.0.1:9"], "not both"),
        (["k=1:2:3n", "--orders", "0"], "--orders"),
    ],
)
def test_usage_errors_exit_2_with_nothing_on_stdout(runner, args, words):
    result = runner.invoke(app, ["sweep", "-", *args], input=ONE_DOF)
    assert result.exit_code == 2
    assert result.stdout == ""
    assert words in " ".join(result.stderr.split())


def test_a_physics_refusal_exits_1(runner):
    text = "coordinates: x\nparameters: m = 2, k = 4*m\nmass m at x\nspring k stretch x\n"
    result = runner.invoke(app, ["sweep", "-", "m=1:2:3n"], input=text)
    assert result.exit_code == 1 and result.stdout == ""
    assert "computed from a swept parameter" in result.stderr


def test_jobs_print_the_serial_output(runner):
    serial = runner.invoke(app, ["sweep", GYRO, "Omega=0:3:30001n", "--format", "tsv"])
    parallel = runner.invoke(app, ["sweep", GYRO, "Omega=0:3:30001n", "--format", "tsv", "--jobs", "2"])
    assert serial.exit_code == 0 and parallel.exit_code == 0
    assert serial.stdout == parallel.stdout


def test_sweep_help_has_an_example_and_imports_nothing_heavy():
    code = (
        "import sys\n"
        "sys.argv = ['vibcalc', 'sweep', '--help']\n"
        "from vibcalc.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('sympy', 'numpy', 'scipy', 'lark', 'distributed') if m in sys.modules]\n"
        "sys.stderr.write(repr(heavy))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.stderr.strip().endswith("[]")
    assert "vibcalc sweep problems/" in done.stdout and "1000000" in done.stdout


def test_plot_writes_the_sweep_figure(runner, tmp_path):
    from xml.etree import ElementTree

    target = tmp_path / "campbell.svg"
    result = runner.invoke(app, ["sweep", GYRO, "Omega=0:3:0.1", "--plot", str(target)])
    assert result.exit_code == 0, result.stderr
    root = ElementTree.parse(target).getroot()
    assert root.tag.endswith("svg")
    assert "critical speed" in result.stdout.replace("_", " ")


def test_plot_to_an_unknown_target_is_wrong_usage(runner):
    result = runner.invoke(app, ["sweep", "-", "k=1:2:3n", "--plot", "out.gif"], input=ONE_DOF)
    assert result.exit_code == 2 and result.stdout == ""
