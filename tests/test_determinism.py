"""The same input gives the same output on any machine (issue 20, point 4): every bundled problem's
``freq --json`` is the same in a process of its own, in one process after all the others, and in a
process starved of CPU (pinned to one core with busy processes on it). No time limit decides a closed
form (deadline.Limits measure the input), so the three must agree byte for byte.

The default suite runs a subset that covers each kind of symbolic step (the hoop's equilibrium by
factors, solve of a system, mode shapes, the characteristic polynomial, trig of the time, Routh,
condensation); ``-m slow`` runs all 72 problems.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import PROBLEMS, ROOT

# one of each kind of symbolic step, and the problems whose closed forms once depended on the machine
SUBSET = [
    "rotating-hoop",  # -acos(g/(Ω²R)) by factors (it was 0.3 s of CPU "work time", 0.9 s of wall time)
    "cartesian-spring-pendulum",  # solve of the statics in x, y (likewise)
    "ziegler-follower",  # two closed-form mode shapes (they shared 1 s of CPU)
    "spherical-pendulum-steady",  # Routh, simplify and simplify_trig (2 s each)
    "units-two-masses",  # the characteristic polynomial of a 2-DOF system (4 s)
]

# runs every file named on the command line through the CLI's main in this one process, one after
# another, and prints {name: [exit code, stdout]} as JSON
IN_ONE_PROCESS = """
import contextlib, io, json, sys
from vibcalc.cli import main
out = {}
for path in sys.argv[1:]:
    buffer, talk = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(talk):
        code = main(["freq", "--json", path])
    out[path] = [code, buffer.getvalue()]
sys.__stdout__.write(json.dumps(out))
"""

BUSY = "while True: pass"


def _paths(names: list[str] | None) -> list[str]:
    paths = [str(p) for p in PROBLEMS if names is None or p.stem in names]
    assert names is None or len(paths) == len(names), "a subset name is not a bundled problem"
    return paths


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _alone(path: str) -> list:
    """``vibcalc freq --json`` in a process of its own (the console script)."""
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "--json", path], capture_output=True, text=True, env=_env(), cwd=ROOT
    )
    return [done.returncode, done.stdout]


def _one_process(paths: list[str], preexec=None) -> dict:
    """Every path through the CLI's main in one Python process (the API's way: no console script)."""
    done = subprocess.run(
        [sys.executable, "-c", IN_ONE_PROCESS, *paths],
        capture_output=True,
        text=True,
        env=_env(),
        cwd=ROOT,
        preexec_fn=preexec,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def _starved(paths: list[str]) -> dict:
    """:func:`_one_process` pinned to one core that three busy processes share with it (a quarter of a
    core at best, less on a loaded machine)."""
    if not hasattr(os, "sched_setaffinity"):
        pytest.skip("needs os.sched_setaffinity")
    core = min(os.sched_getaffinity(0))

    def pin() -> None:
        os.sched_setaffinity(0, {core})

    busy = [subprocess.Popen([sys.executable, "-c", BUSY], preexec_fn=pin) for _ in range(3)]
    try:
        return _one_process(paths, preexec=pin)
    finally:
        for process in busy:
            process.kill()
            process.wait()


def _same(names: list[str] | None) -> None:
    paths = _paths(names)
    alone = {path: _alone(path) for path in paths}
    together = _one_process(paths)
    starved = _starved(paths)
    for path in paths:
        code, text = alone[path]
        assert code == 0, f"{path}: exit {code}"
        json.loads(text)  # the output is JSON
        assert together[path] == [code, text], f"{path}: in one process after the others it differs"
        assert starved[path] == [code, text], f"{path}: with the CPU starved it differs"


def test_a_subset_gives_the_same_json_alone_together_and_starved():
    _same(SUBSET)


@pytest.mark.slow
def test_every_problem_gives_the_same_json_alone_together_and_starved():
    _same(None)
