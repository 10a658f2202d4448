"""Issue 14's bounds on a run, through the console script: memory (--max-memory), the deadline, -q."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import pytest
from conftest import ROOT

# A command whose analysis really asks for 2 GiB, under a 1 GiB limit: the allocation fails
# with MemoryError inside the run, which must end as a clean error (exit 1), not a traceback.
GREEDY = """
import sys
from vibcalc import cli
from vibcalc.cli import running

def greedy(job, text, name, overrides, about):
    block = bytearray(2 * 1024**3)
    return block

running._compute = greedy
sys.argv = ["vibcalc", "freq", "-", "--max-memory", "1024"]
sys.exit(cli.main())
"""

SPRING = "coordinates: x\nparameters: m = 2, k = 8\nmass m at x\nspring k stretch x\n"


def _python(code: str, input: str, *args: str):
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        input=input,
        capture_output=True,
        text=True,
        env=os.environ.copy(),
        cwd=ROOT,
        timeout=300,
    )


@pytest.mark.skipif(not hasattr(os, "fork") or sys.platform == "darwin", reason="RLIMIT_AS is a Linux limit")
def test_running_out_of_memory_is_a_clean_error():
    done = _python(GREEDY, SPRING)
    assert done.returncode == 1, done.stderr
    assert done.stdout == ""
    assert "out of memory" in done.stderr and "[E303]" in done.stderr and "1024 MiB" in done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr


def test_the_memory_limit_leaves_room_for_an_ordinary_run():
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "-", "-q", "--max-memory", "512"],
        input=SPRING,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) == pytest.approx(2.0)  # sqrt(k/m) = sqrt(8/2)


@pytest.mark.parametrize(
    "text, expected",
    [
        # V = -2 x^2, m = 1: x'' = 4 x, so x grows as e^(2t); -q prints the real eigenvalue s = +2 with its sign
        # written (omega^2 = -s^2), so that it reads neither as a frequency nor as a decay
        ("coordinates: x\nmass 1 at x\npotential -2*x^2\n", "+2.0"),
        ("coordinates: x\nparameters: m, a\nmass m at x\npotential -a*x^2\n", "+sqrt(2*a/m)"),
    ],
)
def test_quiet_prints_a_signed_number_for_an_unstable_mode(text, expected):
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "-", "-q"], input=text, capture_output=True, text=True, cwd=ROOT
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == [expected]
    assert "unstable" not in done.stdout


@pytest.mark.parametrize("c, kind", [(4, "critically-damped"), (4.02, "overdamped"), (3.98, "oscillatory")])
def test_critical_damping_is_its_own_word(c, kind):
    # m = 1, k = 4: zeta = c / (2 sqrt(k m)) = c / 4 by hand, so c = 4 is zeta = 1 exactly
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "-", "--format", "plain"],
        input=f"coordinates: x\nmass 1 at x\nspring 4 stretch x\ndamper {c} rate x'\n",
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    rows = [line.split() for line in done.stdout.splitlines() if not line.startswith("#")]
    if kind == "overdamped":  # two real roots s = (−c ± √(c² − 16))/2, each its own row with its s
        roots = sorted([(-c + math.sqrt(c * c - 16)) / 2, (-c - math.sqrt(c * c - 16)) / 2], key=abs)
        assert [row[1] for row in rows] == [kind, kind]
        assert [float(row[8]) for row in rows] == pytest.approx(roots, rel=1e-9)
        return
    [row] = rows
    assert row[1] == kind
    assert float(row[5]) == pytest.approx(c / 4, abs=1e-9)
    if kind == "critically-damped":
        assert "ζ > 1" not in done.stdout and "critically damped (ζ = 1)" in done.stdout


@pytest.mark.parametrize(
    "text, message",
    [
        ("coordinates: x\nmass -1 at x\nspring 4 stretch x\n", "a mass must be positive, and -1 is negative"),
        ("coordinates: x\nparameters: m, k\nmass -m at x\nspring k stretch x\n", "-m is negative"),
        # sqrt(-m) with m > 0 is i*sqrt(m): no mass, though the old run called the system oscillatory
        ("coordinates: x\nparameters: m, k\nmass sqrt(-m) at x\nspring k stretch x\n", "is not a real number"),
        ("coordinates: x\nkinetic -x'^2/2\nspring 4 stretch x\n", "the kinetic energy is negative"),
        # at r = 0 the angle moves no mass, though everywhere else it does: the coordinates, not the model
        (
            "coordinates: r, theta\nmass 1 at (r*cos(theta), r*sin(theta))\nspring 4 stretch r\n",
            "a coordinate singularity at the equilibrium",
        ),
    ],
)
def test_inertia_that_is_not_positive_is_named(text, message):
    from vibcalc import answers
    from vibcalc.errors import VibcalcError
    from vibcalc.lang.build import load

    with pytest.raises(VibcalcError) as caught:
        answers.frequencies(load(text))
    assert message in caught.value.message
    assert "no inertia" not in caught.value.message


def test_a_mass_of_undecided_sign_is_said():
    from vibcalc.lang.build import load

    problem = load("coordinates: x\nparameters: a, b, k\nmass a - b at x\nspring k stretch x\n")
    assert [w.code for w in problem.warnings] == ["W203"]


def _nested(depth: int) -> str:
    x = "x"
    for _ in range(depth):
        x = f"sin(cos({x}))"
    return f"coordinates: x\nparameters: m, k\nmass m at x\npotential k*{x}\n"


def test_symbolic_work_too_big_for_the_limits_goes_on_without_it():
    # potential sin(cos(...(x)...)) with symbolic m, k: sympy's solve of its statics once ran until --timeout 3
    # ended the run (E301); the equations are now over the solve limit (a measure, not a time), so the search
    # starts at x = 0, where every derivative holds sin(0): an equilibrium, and its frequency in closed form
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "-", "--json"],
        input=_nested(12),
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    import json

    result = json.loads(done.stdout)
    assert result["equilibria"][0]["values"]["x"]["value"] == 0.0
    assert any("beyond the limits of symbolic work" in note for note in result["notes"]), result["notes"]


def test_a_run_whose_time_passes_says_which_step_and_what_to_do():
    # the run's time as a safety net, on an injected clock that passes 1 s at each reading: the run ends
    # with E301 in a stage it names, with the hint for symbols (no numbers to go on)
    import itertools

    from conftest import load

    from vibcalc import answers
    from vibcalc.errors import PhysicsError
    from vibcalc.runtime.deadline import Deadline

    ticks = itertools.count()
    with pytest.raises(PhysicsError) as info:
        answers.frequencies(load(_nested(2)), deadline=Deadline(3, clock=lambda: float(next(ticks))))
    text = info.value.format()
    assert "[E301]" in text and "ran out of its time budget of 3 s of CPU (--timeout) in the " in text
    assert "hint: give the parameters values" in text
    assert "Traceback" not in text


# numpy's RuntimeWarning from inside the analysis (as lambdified code raises it on a bad trial point)
WARNING = """
import sys
import numpy as np
from vibcalc import cli
from vibcalc.cli import running

real = running._compute

def noisy(*args):
    np.log(np.array([-1.0]))  # RuntimeWarning: invalid value encountered in log
    return real(*args)

running._compute = noisy
sys.argv = ["vibcalc", "freq", "-", "-q"]
sys.exit(cli.main())
"""


def test_numpy_runtime_warnings_do_not_reach_stderr():
    done = _python(WARNING, SPRING)
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) == pytest.approx(2.0)
    assert "RuntimeWarning" not in done.stderr and "np.log" not in done.stderr
