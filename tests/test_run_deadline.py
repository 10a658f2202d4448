"""--timeout bounds the whole run, from parse to answer (issue 27, point 1).

Before, the deadline's alarm was armed only inside each guarded step (``Deadline.attempt``): sympy's
``expand`` of T in mechanics/tidy.py, the derivatives of a 3000-mass chain's V and anything else between
the steps ran on past it (``derive`` of a 100-link pendulum under ``--timeout 5``: 138 s; of 60 links: 70 s;
a 3000-mass chain under ``--timeout 30``: 71 s). Now the file's whole run is under its one deadline
(``Deadline.run``), and a call of compiled code that the alarm cannot interrupt (numpy's SVD of that chain's
3000 × 3000 K takes seconds) is ended by the console script's backstop 0.75 s past it.

Each case would run for a minute or more; under ``--timeout 2`` (seconds of CPU) it ends with E301, exit 1,
nothing on stdout and no traceback. ``PATIENCE`` is a hang guard, not a measurement (bench/deadline.py
measures how far past its limit a run ends).

The budget is CPU time, so a run that is stopped or starved of CPU for longer than its ``--timeout`` gives
the same answer as one that is not; only the wall-time backstop (``BACKSTOP`` times the budget) ends it.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import time

import pytest
from conftest import PROBLEMS_DIR, ROOT

from vibcalc.runtime.deadline import BACKSTOP

PATIENCE = 600  # seconds of wall time: a hang guard only (a run of 5 CPU s took 45 s and more at load 13)
CPU_BOUND = 20  # CPU seconds of a whole process: start-up, 2 s of budget and the backstop's grace, far below
# the old runs' 70 s and more
N_LINK = str(PROBLEMS_DIR / "n-link-pendulum.txt")
CHAIN = str(PROBLEMS_DIR / "spring-chain-loop.txt")


def _vibcalc(*args: str, input: str | None = None) -> subprocess.CompletedProcess:
    """The run, with ``cpu``: the CPU seconds of its process (user and system, from the kernel's count)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", *args],
        capture_output=True,
        text=True,
        input=input,
        cwd=ROOT,
        timeout=PATIENCE,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    done.cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime  # type: ignore[attr-defined]
    return done


def _ended_in_time(done: subprocess.CompletedProcess, shown: str, budget: str = "2") -> None:
    assert done.returncode == 1, done.stderr
    assert (
        f"{shown}: error: the analysis ran out of its time budget of {budget} s of CPU (--timeout) in " in done.stderr
    )
    assert " s of CPU [E301]" in done.stderr
    assert f"hint: give a larger --timeout (--timeout {10 * float(budget):g})" in done.stderr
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
    done = _vibcalc(command, problem, "--set", f"N={n}", "--timeout", "2")
    _ended_in_time(done, problem)
    assert done.cpu < CPU_BOUND, done.cpu


def test_the_expiry_is_one_json_line_under_json():
    done = _vibcalc("derive", N_LINK, "--set", "N=100", "--timeout", "2", "--json")
    assert done.returncode == 1 and done.stdout == ""
    [line] = done.stderr.splitlines()
    error = json.loads(line)["error"]
    assert error["code"] == "E301" and "time budget of 2 s of CPU" in error["message"]


# A step stuck in compiled code: the alarm can only run its handler between bytecodes, so here it is kept
# out altogether (SIGALRM blocked), as a LAPACK call that runs for minutes keeps it out; the step spends
# CPU (0.5 s, past the budget of 0.2 s) and then waits, as a stuck call might.
STUCK = """
import signal, sys, time
from vibcalc import cli
from vibcalc.cli import running

def stuck(job, text, name, overrides, about):
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
    end = time.process_time() + 0.5
    while time.process_time() < end:
        pass
    time.sleep(120)

running._compute = stuck
sys.argv = ["vibcalc", "freq", "-", "--timeout", "0.2"]
sys.exit(cli.main())
"""


@pytest.mark.skipif(not hasattr(signal, "pthread_sigmask"), reason="POSIX signal masks")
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
    _ended_in_time(done, "<stdin>", "0.2")


def test_a_run_within_its_time_is_not_touched_by_the_backstop():
    # the watcher ends with the answer: the answer is written whole, exit 0 (ω = √(k/m) = 2 by hand)
    done = _vibcalc("freq", "-", "-q", "--timeout", "30", input="coordinates: x\nmass 1 at x\nspring 4 stretch x\n")
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) == pytest.approx(2.0)


# A run stopped (SIGSTOP) as it starts its work, for ``seconds`` of wall time, then let go on (SIGCONT): a
# stopped process is the extreme of one starved of CPU by a busy machine, and it makes the test exact.
STOPPED = """
import os, signal, sys
from vibcalc import cli
from vibcalc.cli import running

compute = running._compute

def stopped(*args):
    os.kill(os.getpid(), signal.SIGSTOP)  # the file's deadline has begun: the parent lets it go on later
    return compute(*args)

running._compute = stopped
sys.argv = ["vibcalc", *sys.argv[1:]]
sys.exit(cli.main())
"""
PULLEY = str(PROBLEMS_DIR / "pulley.txt")


def _stopped_for(seconds: float, *args: str) -> subprocess.CompletedProcess:
    """``vibcalc ARGS`` stopped for ``seconds`` of wall time once its file's deadline has begun."""
    child = subprocess.Popen(
        [sys.executable, "-c", STOPPED, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT
    )
    try:
        _, status = os.waitpid(child.pid, os.WUNTRACED)  # returns when the child has stopped itself
        assert os.WIFSTOPPED(status), status
        time.sleep(seconds)
        os.kill(child.pid, signal.SIGCONT)
        out, err = child.communicate(timeout=PATIENCE)
    finally:
        child.kill()
    return subprocess.CompletedProcess(child.args, child.wait(), out, err)


@pytest.mark.skipif(not hasattr(signal, "SIGSTOP"), reason="POSIX job control")
def test_a_run_stopped_longer_than_its_timeout_gives_the_same_answer():
    # the run needs about 1 s of CPU (the lazy imports with it). --timeout 3 and a stop of 4 s: a budget of
    # wall time ended this run with E301; of CPU the answer is the one the run gives untouched (and
    # ω = √(k/(m + I_c/a²)) = √(800/4) by hand, pulley.txt's values)
    idle = _vibcalc("freq", PULLEY, "-q", "--timeout", "3")
    stopped = _stopped_for(4.0, "freq", PULLEY, "-q", "--timeout", "3")
    assert idle.returncode == 0 and stopped.returncode == 0, stopped.stderr
    assert stopped.stdout == idle.stdout
    assert float(idle.stdout.split()[0]) == pytest.approx(200**0.5, rel=1e-9)


@pytest.mark.skipif(not hasattr(signal, "SIGSTOP"), reason="POSIX job control")
def test_a_run_stopped_past_its_backstop_ends_with_the_backstops_error():
    budget = 0.1  # the backstop: BACKSTOP × 0.1 s of wall time, passed by the stop
    done = _stopped_for(BACKSTOP * budget + 0.5, "freq", PULLEY, "-q", "--timeout", str(budget))
    assert done.returncode == 1 and done.stdout == "", done.stderr
    assert f"error: the analysis passed its wall-time backstop of {BACKSTOP * budget:g} s" in done.stderr
    assert "the process was stopped, swapped out or starved of CPU [E301]" in done.stderr
    assert "Traceback" not in done.stderr
