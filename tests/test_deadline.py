"""The run's deadline: it holds in a thread, against `except Exception`, nested, and keeps a caller's timer."""

from __future__ import annotations

import signal
import threading
import time

import pytest

from vibcalc.runtime.deadline import Deadline, DeadlineExpired, Shares

posix_timer = pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs setitimer")


def slow(seconds: float = 3.0) -> str:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        time.sleep(0.001)
    return "finished"


def stubborn(seconds: float = 3.0) -> str:
    """Library code that swallows every Exception."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            time.sleep(0.001)
            sum(range(1000))
        except Exception:  # noqa: BLE001 - the point of the test
            pass
    return "finished"


def test_a_fast_step_returns_its_result():
    assert Deadline(5).attempt(sorted, [3, 1, 2], share=1.0) == ([1, 2, 3], True)


def test_a_slow_step_is_interrupted_in_the_main_thread():
    start = time.monotonic()
    outcome = Deadline(5).attempt(slow, share=0.05)
    assert outcome == (None, False) and "time" in outcome.reason
    assert time.monotonic() - start < 1.0


def test_except_exception_does_not_swallow_the_expiry():
    assert issubclass(DeadlineExpired, BaseException) and not issubclass(DeadlineExpired, Exception)
    start = time.monotonic()
    assert Deadline(5).attempt(stubborn, share=0.05) == (None, False)
    assert time.monotonic() - start < 1.0


def test_the_budget_holds_in_a_worker_thread():
    results = {}

    def work():
        start = time.monotonic()
        results["slow"] = Deadline(5).attempt(slow, share=0.1)
        results["slow_seconds"] = time.monotonic() - start
        results["fast"] = Deadline(5).attempt(sorted, [2, 1], share=5.0)

    thread = threading.Thread(target=work)
    thread.start()
    thread.join(10)
    assert results["slow"] == (None, False)
    assert results["slow_seconds"] < 1.5
    assert results["fast"] == ([1, 2], True)


def test_sympy_results_come_back_from_a_worker_thread():
    import sympy as sp

    x = sp.Symbol("x")
    out = {}
    thread = threading.Thread(target=lambda: out.update(r=Deadline(5).attempt(sp.solve, x**2 - 4, x, share=5.0)))
    thread.start()
    thread.join(20)
    assert out["r"] == ([-2, 2], True)


def test_nested_attempts_each_keep_their_limit():
    deadline = Deadline(10)

    def outer():
        inner = deadline.attempt(slow, share=0.05)  # the inner one expires first
        assert inner == (None, False)
        return slow(3.0)  # then the outer one must still expire

    start = time.monotonic()
    assert deadline.attempt(outer, share=0.3) == (None, False)
    assert time.monotonic() - start < 1.5

    def outer_short():
        return deadline.attempt(slow, share=5.0)  # inner asks more than the outer has

    start = time.monotonic()
    assert deadline.attempt(outer_short, share=0.1) == (None, False)
    assert time.monotonic() - start < 1.0


class CallersAlarm(Exception):
    pass


@posix_timer
def test_a_callers_timer_is_restored_and_not_delayed():
    fired = []

    def handler(signum, frame):
        fired.append(time.monotonic())
        raise CallersAlarm()

    previous = signal.signal(signal.SIGALRM, handler)
    try:
        # a quick step leaves the caller's timer running with what was left of it
        signal.setitimer(signal.ITIMER_REAL, 0.5)
        assert Deadline(5).attempt(sum, [1, 2], share=2.0) == (3, True)
        left, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 0.3 < left <= 0.5
        assert signal.getsignal(signal.SIGALRM) is handler
        signal.setitimer(signal.ITIMER_REAL, 0)
        # a caller's timer due during a long step fires at its own time
        start = time.monotonic()
        signal.setitimer(signal.ITIMER_REAL, 0.1)
        with pytest.raises(CallersAlarm):
            Deadline(5).attempt(slow, share=2.0)
        assert fired and fired[0] - start < 0.5
        assert signal.getsignal(signal.SIGALRM) is handler
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_an_exception_from_sympy_is_a_failed_attempt():
    def not_implemented():
        raise NotImplementedError("no algorithm for this")

    outcome = Deadline(5).attempt(not_implemented, share=1.0)
    assert outcome == (None, False)
    assert "NotImplementedError" in outcome.reason


def test_the_run_budget_caps_every_share():
    now = [0.0]
    deadline = Deadline(10, clock=lambda: now[0])
    now[0] = 11.0
    assert deadline.attempt(sum, [1], share=5.0) == (None, False)
    with pytest.raises(DeadlineExpired):
        deadline.check()


def _unraisables(step, share: float = 0.05):
    """Run ``step`` as an attempt; the outcome, its wall time, and what Python printed and dropped."""
    import sys

    dropped = []

    def ours(unraisable):
        dropped.append(unraisable.exc_type)

    hook, sys.unraisablehook = sys.unraisablehook, ours
    try:
        start = time.monotonic()
        outcome = Deadline(5).attempt(step, share=share)
        took = time.monotonic() - start
        assert sys.unraisablehook is ours, "the attempt did not give the hook back"
    finally:
        sys.unraisablehook = hook
    return outcome, took, dropped


@posix_timer
def test_an_alarm_in_a_finalizer_waits_for_it_and_still_stops_the_step():
    # the step's wall cap (3 x 0.05 s) passes while the finalizer sleeps: the alarm lands inside __del__,
    # where Python would print the exception and drop it (PytestUnraisableExceptionWarning in the suite)
    finished = []

    class Slow:
        def __del__(self):
            time.sleep(0.4)
            finished.append(True)

    def step():
        Slow()  # finalised at once, while the alarm is due
        return slow(3.0)

    outcome, took, dropped = _unraisables(step)
    assert outcome == (None, False)
    assert took < 1.0
    assert dropped == [], "the alarm was raised inside the finalizer and dropped"
    assert finished == [True], "the finalizer was interrupted"


@posix_timer
def test_an_alarm_in_a_gc_callback_waits_for_it_and_still_stops_the_step():
    import gc

    finished = []
    armed = [True]  # the first collection only: a loaded machine's step may trigger automatic ones too

    def callback(phase, info):  # as hypothesis's gc timer is
        if phase == "start" and armed:
            armed.clear()
            time.sleep(0.4)
            finished.append(True)

    def step():
        gc.collect()
        return slow(3.0)

    gc.callbacks.insert(0, callback)
    try:
        outcome, took, dropped = _unraisables(step)
    finally:
        gc.callbacks.remove(callback)
    assert outcome == (None, False)
    assert took < 2.5  # the step alone would take 3 s; the callback's 0.4 s and a loaded machine fit below
    assert dropped == []
    assert finished == [True]


@posix_timer
def test_an_alarm_in_a_weakref_callback_is_not_dropped_and_still_stops_the_step():
    import weakref

    class Thing:
        pass

    def step():
        thing = Thing()
        ref = weakref.ref(thing, lambda _: time.sleep(0.4))
        del thing  # the callback runs here; the alarm may land in it
        assert ref() is None
        return slow(3.0)

    outcome, took, dropped = _unraisables(step)
    assert outcome == (None, False)
    assert took < 1.0
    assert dropped == []


def test_shares_scale_for_short_budgets():
    assert Shares().scaled(0.001).solve == pytest.approx(0.004)


def _a_collection_longer_than(share: float):
    """A step that only has the cyclic garbage collector walk a large heap (as a test process or a notebook
    holds one), and the heap that makes that walk take longer than ``share`` of CPU time."""
    import gc

    heap = [[i] for i in range(400_000)]
    while True:
        start = time.process_time()
        gc.collect()
        if time.process_time() - start > 3 * share:
            return heap, gc.collect
        heap += [[i] for i in range(len(heap))]


@posix_timer
def test_a_pause_of_the_garbage_collector_does_not_use_up_a_share():
    heap, collect = _a_collection_longer_than(0.02)
    start = time.process_time()
    outcome = Deadline(30).attempt(collect, share=0.02)
    took = time.process_time() - start
    assert took > 0.02  # the pause alone took longer than the share
    assert outcome.ok, outcome.reason
    del heap


def test_a_pause_of_the_garbage_collector_does_not_use_up_the_closed_forms_budget():
    from vibcalc.analysis.equilibria.closed import ClosedFormBudget

    heap, collect = _a_collection_longer_than(0.02)
    budget = ClosedFormBudget(Deadline(30), 0.02)
    assert budget.attempt(collect).ok
    assert budget.left > 0.015  # the walk of the heap is not the closed forms' work
    del heap


@posix_timer
def test_the_run_still_ends_on_time_through_the_collectors_pauses():
    import gc

    def collecting():  # a third of its time or so in the collector's pauses
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            gc.collect()
            sum(range(200_000))
        return "finished"

    heap = [[i] for i in range(200_000)]
    start = time.monotonic()
    outcome = Deadline(0.3).attempt(collecting, share=5.0)
    assert outcome == (None, False)
    assert time.monotonic() - start < 1.5  # the run's end is wall time, pauses and all
    del heap
