"""The sweep's progress bar: every finished chunk of the grid moves it, on a terminal's stderr only,
and the numbers are the same with it as without it (serial and over processes)."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from test_environment import ROOT, _pty_env, run_in_pty

from vibcalc.analysis.sweep import Axis, build_system, evaluate_grid, grid_points, load_swept
from vibcalc.runtime.parallel import process_mapper, serial_mapper

TWO_DOF = """\
coordinates: x1, x2
parameters: m1 = 1, m2 = 2, k1 = 100, k2 = 50
mass m1 at x1
mass m2 at x2
spring k1 stretch x1
spring k2 stretch x2 - x1
"""


def _grid(points: int):
    axes = [Axis("k2", tuple(np.linspace(0, 200, points)))]
    system = build_system(load_swept(TWO_DOF, "t", {}, {}, axes), axes)
    ps = grid_points(axes)
    qs = np.tile(np.array(system.equilibrium), (ps.shape[0], 1))
    return system, qs, ps


def _same(a, b) -> None:
    for name in ("omega", "zeta", "growth", "omega_squared"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name


def test_serial_progress_counts_every_chunk_and_changes_no_number():
    system, qs, ps = _grid(50_001)  # three chunks of the grid
    told: list[float] = []
    _same(evaluate_grid(system, qs, ps), evaluate_grid(system, qs, ps, serial_mapper(told.append)))
    assert told == [0.0, 1 / 3, 2 / 3, 1.0]


def test_process_progress_counts_every_chunk_and_keeps_the_order():
    system, qs, ps = _grid(50_001)
    told: list[float] = []
    _same(evaluate_grid(system, qs, ps), evaluate_grid(system, qs, ps, process_mapper(2, told.append)))
    assert told == [0.0, 1 / 3, 2 / 3, 1.0]  # counted as they finish, in any order: the shares only grow


def test_dask_progress_counts_every_chunk_and_keeps_the_order():
    from distributed import LocalCluster

    from vibcalc.runtime.parallel import dask_mapper

    system, qs, ps = _grid(50_001)
    told: list[float] = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = evaluate_grid(system, qs, ps, dask_mapper(cluster.scheduler_address, progress=told.append))
    _same(evaluate_grid(system, qs, ps), remote)
    assert told == [0.0, 1 / 3, 2 / 3, 1.0]


def test_a_mapper_without_progress_is_unchanged():
    system, qs, ps = _grid(30_000)
    _same(evaluate_grid(system, qs, ps), evaluate_grid(system, qs, ps, serial_mapper()))
    _same(evaluate_grid(system, qs, ps), evaluate_grid(system, qs, ps, process_mapper(2)))


# ---- on a real terminal ------------------------------------------------------------------------------

EAGER = (
    "import sys, vibcalc.runtime.progress as p; p.DELAY_SECONDS = 0; "
    "sys.argv = ['vibcalc'] + sys.argv[1:]; from vibcalc.cli import main; sys.exit(main())"
)
SWEEP = ["sweep", str(PROBLEMS_DIR / "two-mass-three-springs.txt"), "k=10:100:10", "--format", "tsv"]


@pytest.mark.parametrize("args", [[], ["--jobs", "2"]])
def test_progress_bar_on_a_terminal(args):
    code, out = run_in_pty([sys.executable, "-c", EAGER, *SWEEP, *args], _pty_env())
    assert code == 0, out
    assert "sweeping" in out and "%" in out  # the bar ran
    assert "k\tomega1" in out.replace("\r", "")


@pytest.mark.parametrize("extra, args", [({"NO_COLOR": "1"}, []), ({}, ["--no-color"]), ({"TERM": "dumb"}, [])])
def test_no_progress_bar_without_colour(extra, args):
    code, out = run_in_pty([sys.executable, "-c", EAGER, *SWEEP, *args], _pty_env(**extra))
    assert code == 0, out
    assert "sweeping" not in out and "\x1b[" not in out
    assert "k\tomega1" in out.replace("\r", "")


def test_no_progress_bar_when_stderr_is_a_pipe():
    import pty

    master, slave = pty.openpty()
    done = subprocess.run(
        [sys.executable, "-c", EAGER, *SWEEP],
        stdout=slave,
        stderr=subprocess.PIPE,
        env=_pty_env(),
        cwd=ROOT,
        timeout=300,
    )
    os.close(slave)
    os.close(master)
    assert done.returncode == 0
    assert b"sweeping" not in done.stderr and b"\x1b[" not in done.stderr
