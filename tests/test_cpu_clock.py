"""The run's CPU clock: every thread of the process and the child processes started for its runs (a step's
forked child, a --jobs pool's workers), ended and, on Linux, still running; never a child that something else
in the process started. The truth each test holds it to is the other thread's or process's own clock."""

from __future__ import annotations

import os
import threading
import time

import pytest

from vibcalc.runtime.cpu_clock import cpu_seconds, forked_child, pool_of_run
from vibcalc.runtime.deadline import Deadline

linux_proc = pytest.mark.skipif(not os.path.exists("/proc/self/stat"), reason="a live child's CPU is read in /proc")


BUSY = "while time.process_time() < end:\n    sum(range(100))"  # a child's loop until its clock passes end


def busy(seconds: float) -> None:
    """``seconds`` of this thread's CPU, in pure Python."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        sum(range(100))


def test_the_cpu_clock_counts_every_thread_of_the_process():
    # 0.2 s of CPU in another thread: the run's clock moves by at least that (the thread's own clock says it)
    spent = {}

    def work():
        start = time.thread_time()
        busy(0.2)
        spent["cpu"] = time.thread_time() - start

    deadline = Deadline(60)
    thread = threading.Thread(target=work)
    thread.start()
    thread.join(60)
    assert deadline.used() >= spent["cpu"] >= 0.2


def _child_spending(seconds: float, report, stay=None) -> None:
    """A child process's work: ``seconds`` of its CPU, what its own clock says sent on ``report``, then (with
    ``stay``) alive until told to end."""
    busy(seconds)
    report.send(time.process_time())
    if stay is not None:
        stay.wait(60)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_the_cpu_clock_counts_a_pools_worker_once_it_has_ended():
    import multiprocessing

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    before = cpu_seconds()
    with pool_of_run():
        child = context.Process(target=_child_spending, args=(0.2, send))
        child.start()
        child_cpu = receive.recv()  # the child's own count
        child.join(60)
    assert child.exitcode == 0
    assert cpu_seconds() - before >= child_cpu - 0.02 >= 0.18  # os.times counts in ticks of 10 ms


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_the_cpu_clock_counts_a_forked_step_once_it_has_ended():
    receive, send = os.pipe()
    before = cpu_seconds()
    pid = os.fork()
    if pid == 0:  # the child: 0.2 s of CPU, then its own count to the parent
        busy(0.2)
        os.write(send, repr(time.process_time()).encode())
        os._exit(0)
    os.close(send)
    with forked_child(pid):
        child_cpu = float(os.read(receive, 64))
    os.close(receive)
    assert cpu_seconds() - before >= child_cpu >= 0.2


@pytest.mark.skipif(not hasattr(os, "waitid"), reason="needs waitid")
def test_a_child_that_the_run_did_not_start_does_not_count():
    """A program's own subprocess (a test runner's, a notebook's) that ended before the run and is reaped
    during it (as a garbage-collected Popen is): its CPU is not the run's. It once was, through os.times,
    and a run given 60 s of CPU ended with E301 after needing a few."""
    import subprocess
    import sys

    child = subprocess.Popen([sys.executable, "-c", f"import time\nend = time.process_time() + 0.5\n{BUSY}"])
    os.waitid(os.P_PID, child.pid, os.WEXITED | os.WNOWAIT)  # it has ended and is not reaped yet
    deadline = Deadline(60)
    child.wait()  # reaped while the run goes on
    assert deadline.used() < 0.25, deadline.used()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_multiprocessing_child_outside_a_pool_of_the_run_does_not_count():
    # the program's own worker, busy while the run goes on and ended within it: not the run's work
    import multiprocessing

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    deadline = Deadline(60)
    child = context.Process(target=_child_spending, args=(0.3, send))
    child.start()
    child_cpu = receive.recv()
    child.join(60)
    assert child_cpu >= 0.3 and deadline.used() < 0.2, deadline.used()


@linux_proc
def test_the_cpu_clock_counts_a_running_child_process():
    # a --jobs pool's worker still at work: its CPU is the run's before it ends (read in /proc on Linux)
    import multiprocessing

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    stay = context.Event()
    before = cpu_seconds()
    with pool_of_run():
        child = context.Process(target=_child_spending, args=(0.2, send, stay))
        child.start()
        try:
            child_cpu = receive.recv()
            assert child.is_alive()
            assert cpu_seconds() - before >= child_cpu - 0.02 >= 0.18  # /proc counts in ticks of 10 ms
        finally:
            stay.set()
            child.join(60)
