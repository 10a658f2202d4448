"""--timeout bounds the whole run, from parse to answer (issue 27, point 1).

Before, the deadline's alarm was armed only inside each guarded step (``Deadline.attempt``): sympy's
``expand`` of T in mechanics/tidy.py, the derivatives of a 3000-mass chain's V and anything else between
the steps ran on past it (``derive`` of a 100-link pendulum under ``--timeout 5``: 138 s; of 60 links: 70 s;
a 3000-mass chain under ``--timeout 30``: 71 s). Now the file's whole run is under its one deadline
(``Deadline.run``), and a call of compiled code that the alarm cannot interrupt (numpy's SVD of that chain's
3000 × 3000 K takes seconds) is ended by the console script's backstop 0.75 s past it.

Each case would run for a minute or more; under ``--timeout 2`` it ends with E301, exit 1, nothing on
stdout and no traceback. ``PATIENCE`` is a hang guard, not a measurement (bench/deadline.py measures how
far past its limit a run ends).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import PROBLEMS_DIR, ROOT

PATIENCE = 45  # seconds: far above a 2 s run on a loaded machine, below the old runs' 70 s and more
N_LINK = str(PROBLEMS_DIR / "n-link-pendulum.txt")
CHAIN = str(PROBLEMS_DIR / "spring-chain-loop.txt")


def _vibcalc(*args: str, input: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "vibcalc", *args],
        capture_output=True,
        text=True,
        input=input,
        cwd=ROOT,
        timeout=PATIENCE,
    )


def _ended_in_time(done: subprocess.CompletedProcess, shown: str) -> None:
    assert done.returncode == 1, done.stderr
    assert f"{shown}: error: the analysis took longer than its time budget of 2 s" in done.stderr
    assert "[E301]" in done.stderr and "hint: give a larger --timeout" in done.stderr
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr
    assert done.stdout == ""


@pytest.mark.parametrize(
    "command, problem, n",
    [
        ("derive", N_LINK, 100),  # in sympy's expand of T (mechanics/tidy.py)
        ("derive", N_LINK, 60),  # (freq of 60 links answers in about 2 s: no case for a 2 s limit)
        ("freq", CHAIN, 3000),  # in the derivatives of V, then numpy's SVD of K
    ],
)
def test_a_big_problem_ends_at_its_timeout(command, problem, n):
    _ended_in_time(_vibcalc(command, problem, "--set", f"N={n}", "--timeout", "2"), problem)


def test_the_expiry_is_one_json_line_under_json():
    done = _vibcalc("derive", N_LINK, "--set", "N=100", "--timeout", "2", "--json")
    assert done.returncode == 1 and done.stdout == ""
    [line] = done.stderr.splitlines()
    error = json.loads(line)["error"]
    assert error["code"] == "E301" and "time budget of 2 s" in error["message"]


# A step stuck in compiled code: the alarm can only run its handler between bytecodes, so here it is kept
# out altogether (SIGALRM blocked, then a long sleep), as a LAPACK call that runs for minutes keeps it out.
STUCK = """
import signal, sys, time
from vibcalc import cli
from vibcalc.cli import running

def stuck(job, text, name, overrides, about):
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
    time.sleep(120)

running._compute = stuck
sys.argv = ["vibcalc", "freq", "-", "--timeout", "2"]
sys.exit(cli.main())
"""


@pytest.mark.skipif(not hasattr(signal := __import__("signal"), "pthread_sigmask"), reason="POSIX signal masks")
def test_a_step_the_alarm_cannot_interrupt_is_ended_by_the_backstop():
    done = subprocess.run(
        [sys.executable, "-c", STUCK],
        input="coordinates: x\nmass 1 at x\nspring 4 stretch x\n",
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=PATIENCE,
        env={**os.environ},
    )
    _ended_in_time(done, "<stdin>")


def test_a_run_within_its_time_is_not_touched_by_the_backstop():
    # the watcher ends with the answer: the answer is written whole, exit 0 (ω = √(k/m) = 2 by hand)
    done = _vibcalc("freq", "-", "-q", "--timeout", "30", input="coordinates: x\nmass 1 at x\nspring 4 stretch x\n")
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) == pytest.approx(2.0)
