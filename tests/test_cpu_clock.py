"""The run's CPU clock: every thread of the process, its child processes once they have ended, and on Linux
those still running. The truth each test holds it to is the other thread's or process's own clock."""

from __future__ import annotations

import os
import threading
import time

import pytest

from vibcalc.runtime.cpu_clock import cpu_seconds
from vibcalc.runtime.deadline import Deadline

linux_proc = pytest.mark.skipif(not os.path.exists("/proc/self/stat"), reason="a live child's CPU is read in /proc")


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
def test_the_cpu_clock_counts_a_child_process_once_it_has_ended():
    import multiprocessing

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    before = cpu_seconds()
    child = context.Process(target=_child_spending, args=(0.2, send))
    child.start()
    child_cpu = receive.recv()  # the child's own count
    child.join(60)
    assert child.exitcode == 0
    assert cpu_seconds() - before >= child_cpu >= 0.2


@linux_proc
def test_the_cpu_clock_counts_a_running_child_process():
    # a --jobs pool's worker still at work: its CPU is the run's before it ends (read in /proc on Linux)
    import multiprocessing

    context = multiprocessing.get_context("fork")
    receive, send = context.Pipe(duplex=False)
    stay = context.Event()
    before = cpu_seconds()
    child = context.Process(target=_child_spending, args=(0.2, send, stay))
    child.start()
    try:
        child_cpu = receive.recv()
        assert child.is_alive()
        assert cpu_seconds() - before >= child_cpu - 0.02 >= 0.18  # /proc counts in ticks of 10 ms
    finally:
        stay.set()
        child.join(60)
