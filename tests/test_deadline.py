"""The run's limits: a step is tried by its measure (Limits), never by time, and the run's end (the safety
net) holds in a thread, against `except Exception`, nested, through finalizers, and keeps a caller's timer.
The run's time is CPU time (its threads and its child processes), with a wall-time backstop; a slow step is
a busy loop of CPU, never a sleep. No test here passes or fails by how long something took."""

from __future__ import annotations

import signal
import threading
import time

import pytest

from vibcalc.runtime.deadline import BACKSTOP, BEYOND_LIMITS, Deadline, DeadlineExpired, Limits

posix_timer = pytest.mark.skipif(not hasattr(signal, "setitimer"), reason="needs setitimer")


def busy(seconds: float) -> None:
    """``seconds`` of this thread's CPU, in pure Python (the alarm can land anywhere in it)."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        sum(range(100))


def slow(seconds: float = 10.0, done: list | None = None) -> str:
    """A step that would take 10 s of CPU: only an interruption ends it sooner (``done`` records an end)."""
    busy(seconds)
    if done is not None:
        done.append(True)
    return "finished"


def stubborn(seconds: float = 10.0) -> str:
    """Library code that swallows every Exception."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        try:
            sum(range(1000))
        except Exception:  # noqa: BLE001 - the point of the test
            pass
    return "finished"


def on_cpu(seconds: float) -> Deadline:
    """A deadline of ``seconds`` of CPU whose wall-time backstop never passes: only the CPU budget ends it,
    however loaded the machine is."""
    return Deadline(seconds, wall=lambda: 0.0)


def test_a_fast_step_returns_its_result():
    assert Deadline(5).attempt(sorted, [3, 1, 2]) == ([1, 2, 3], True)


def test_a_step_runs_to_its_end_however_long_it_takes_within_the_run():
    # no share of time: a step the run has time for always finishes, on any machine
    done: list = []
    assert Deadline(60).attempt(slow, 0.1, done) == ("finished", True)
    assert done == [True]


def test_a_step_past_the_runs_end_ends_the_run_in_the_main_thread():
    done: list = []
    with pytest.raises(DeadlineExpired, match=r"time budget of 0.05 s of CPU \(--timeout\), after 0.0\d+ s of CPU"):
        on_cpu(0.05).attempt(slow, 10.0, done)
    assert done == []


def test_except_exception_does_not_swallow_the_expiry():
    assert issubclass(DeadlineExpired, BaseException) and not issubclass(DeadlineExpired, Exception)
    with pytest.raises(DeadlineExpired):
        Deadline(0.05).attempt(stubborn)


def test_the_run_ends_in_a_worker_thread_too():
    # off the main thread the step runs in a forked child: its CPU ends the run (the backstop never passes)
    results = {}

    def work():
        try:
            on_cpu(0.1).attempt(slow)
            results["slow"] = "finished"
        except DeadlineExpired as exc:
            results["slow"] = str(exc)
        results["fast"] = Deadline(5).attempt(sorted, [2, 1])

    thread = threading.Thread(target=work)
    thread.start()
    thread.join(120)
    assert results["fast"] == ([1, 2], True)
    assert results["slow"].startswith("the analysis ran out of its time budget of 0.1 s of CPU"), results


def test_sympy_results_come_back_from_a_worker_thread():
    import sympy as sp

    x = sp.Symbol("x")
    out = {}
    thread = threading.Thread(target=lambda: out.update(r=Deadline(5).attempt(sp.solve, x**2 - 4, x)))
    thread.start()
    thread.join(20)
    assert out["r"] == ([-2, 2], True)


@posix_timer
def test_nested_attempts_end_together_and_leave_no_alarm_behind():
    deadline = Deadline(0.1)
    reached = []

    def outer():
        deadline.attempt(slow)  # the run ends in here
        reached.append("after the inner step")  # never: the expiry goes through the outer step
        return slow()

    handler = signal.getsignal(signal.SIGALRM)
    with pytest.raises(DeadlineExpired):
        deadline.attempt(outer)
    assert reached == []
    assert signal.getsignal(signal.SIGALRM) == handler
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)

    # a shorter run inside a longer one (an API call inside a step): the inner run's end is its own
    with pytest.raises(DeadlineExpired, match="0.05 s"):
        Deadline(60).attempt(lambda: Deadline(0.05).attempt(slow))


class CallersAlarm(Exception):
    pass


@posix_timer
def test_a_callers_timer_is_restored_and_not_delayed():
    fired = []

    def handler(signum, frame):
        fired.append(True)
        raise CallersAlarm()

    previous = signal.signal(signal.SIGALRM, handler)
    try:
        # a quick step leaves the caller's timer running with what was left of it
        signal.setitimer(signal.ITIMER_REAL, 30.0)
        assert Deadline(5).attempt(sum, [1, 2]) == (3, True)
        left, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 0 < left <= 30.0
        assert signal.getsignal(signal.SIGALRM) is handler
        signal.setitimer(signal.ITIMER_REAL, 0)
        # a caller's timer due during a long step fires at its own time: during the step, not after it
        done: list = []
        signal.setitimer(signal.ITIMER_REAL, 0.1)
        with pytest.raises(CallersAlarm):
            Deadline(120).attempt(slow, 10.0, done)
        assert fired == [True] and done == []
        assert signal.getsignal(signal.SIGALRM) is handler
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_an_exception_from_sympy_is_a_failed_attempt():
    def not_implemented():
        raise NotImplementedError("no algorithm for this")

    outcome = Deadline(5).attempt(not_implemented)
    assert outcome == (None, False)
    assert "NotImplementedError" in outcome.reason


def test_a_run_whose_time_is_up_tries_no_step():
    now = [0.0]
    deadline = Deadline(10, clock=lambda: now[0])
    assert deadline.attempt(sum, [1]) == (1, True)
    now[0] = 11.0
    called = []
    with pytest.raises(DeadlineExpired):
        deadline.attempt(called.append, 1)
    assert called == []
    with pytest.raises(DeadlineExpired):
        deadline.check()


def test_a_step_over_its_limit_is_not_tried_and_one_at_it_is():
    called = []
    deadline = Deadline(5)
    over = deadline.attempt_within(11, 10, called.append, "over")
    assert over == (None, False) and over.reason == BEYOND_LIMITS
    assert deadline.attempt_within(10, 10, called.append, "at") == (None, True)
    assert called == ["at"]
    assert all(value == 0 for value in vars(Limits().none()).values())


def _unraisables(step):
    """Run ``step`` as an attempt in a run of 0.05 s: whether the run's end stopped it, and what Python
    printed and dropped."""
    import sys

    dropped = []

    def ours(unraisable):
        dropped.append(unraisable.exc_type)

    hook, sys.unraisablehook = sys.unraisablehook, ours
    try:
        try:
            Deadline(0.05).attempt(step)
            expired = False
        except DeadlineExpired:
            expired = True
        assert sys.unraisablehook is ours, "the attempt did not give the hook back"
    finally:
        sys.unraisablehook = hook
    return expired, dropped


@posix_timer
def test_an_alarm_in_a_finalizer_waits_for_it_and_still_stops_the_step():
    # the run's end passes while the finalizer works: the alarm lands inside __del__,
    # where Python would print the exception and drop it (PytestUnraisableExceptionWarning in the suite)
    finished = []

    class Slow:
        def __del__(self):
            busy(0.2)
            finished.append(True)

    def step():
        Slow()  # finalised at once, while the alarm is due
        return slow()

    expired, dropped = _unraisables(step)
    assert expired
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
            busy(0.2)
            finished.append(True)

    def step():
        gc.collect()
        return slow()

    gc.callbacks.insert(0, callback)
    try:
        expired, dropped = _unraisables(step)
    finally:
        gc.callbacks.remove(callback)
    assert expired
    assert dropped == []
    assert finished == [True]


@posix_timer
def test_an_alarm_in_a_weakref_callback_is_not_dropped_and_still_stops_the_step():
    import weakref

    class Thing:
        pass

    def step():
        thing = Thing()
        ref = weakref.ref(thing, lambda _: busy(0.2))
        del thing  # the callback runs here; the alarm may land in it
        assert ref() is None
        return slow()

    expired, dropped = _unraisables(step)
    assert expired
    assert dropped == []


def _large_heap():
    """A heap that makes each full collection walk a million objects (as a test process or a notebook
    holds one), and a step that is nothing but such a walk."""
    import gc

    return [[i] for i in range(1_000_000)], gc.collect


def test_a_pause_of_the_garbage_collector_does_not_change_a_step():
    heap, collect = _large_heap()
    outcome = Deadline(60).attempt(collect)
    assert outcome.ok, outcome.reason
    del heap


def test_a_pause_of_the_garbage_collector_does_not_use_up_the_closed_forms_budget():
    import gc

    import sympy as sp

    from vibcalc.analysis.equilibria.closed import ClosedFormBudget

    heap, _ = _large_heap()
    x = sp.Symbol("x")
    budget = ClosedFormBudget(Deadline(60))
    gc.collect()
    assert budget.solve(x**2 - 4, x) == ([-2, 2], True)
    gc.collect()
    assert budget.solve(x**2 - 4, x) == ([-2, 2], True)  # asked again: kept, not solved again
    assert budget.left == Limits().solves - 1  # a count of solves, whatever the collector did
    del heap


@posix_timer
def test_the_run_still_ends_through_the_collectors_pauses():
    import gc

    def collecting():  # a third of its time or so in the collector's pauses
        end = time.thread_time() + 10.0
        while time.thread_time() < end:
            gc.collect()
            sum(range(200_000))
        return "finished"

    heap = [[i] for i in range(200_000)]
    with pytest.raises(DeadlineExpired):
        Deadline(0.3).attempt(collecting)
    del heap


@posix_timer
def test_the_runs_end_is_on_the_deadlines_own_clock():
    # a clock at half the speed of the wall's (a CPU clock shared with another process): the alarm that
    # comes at the wall's time finds time left on the run's clock, and waits on rather than ending it
    readings = []

    def half() -> float:
        readings.append(time.monotonic() / 2)
        return readings[-1]

    deadline = Deadline(0.1, clock=half)
    with pytest.raises(DeadlineExpired, match="time budget of 0.1 s of CPU"):
        deadline.attempt(slow)
    assert deadline.remaining() <= 0


# ---- the budget is CPU time, with a wall-time backstop ---------------------------------------------


@posix_timer
def test_a_step_that_waits_does_not_spend_the_cpu_budget():
    # 0.3 s of waiting (a process stopped, or starved of CPU by a busy machine) under 0.1 s of CPU: with a
    # budget of wall time this step ran out; of CPU it finishes, and used next to nothing of it
    deadline = Deadline(0.1)
    assert deadline.attempt(time.sleep, 0.3) == (None, True)
    assert deadline.run(time.sleep, 0.3) is None
    assert deadline.used() < 0.05 and not deadline.expired


@posix_timer
def test_the_wall_time_backstop_ends_a_run_that_only_waits():
    # nothing spends the 0.05 s of CPU: the backstop, BACKSTOP times as many seconds of wall time, ends it
    deadline = Deadline(0.05)
    started = time.monotonic()
    with pytest.raises(DeadlineExpired, match=f"wall-time backstop of {BACKSTOP * 0.05:g} s") as caught:
        deadline.run(time.sleep, 60)
    assert time.monotonic() - started >= BACKSTOP * 0.05
    assert "the process was stopped, swapped out or starved of CPU" in str(caught.value)


def test_the_backstop_is_the_budget_times_backstop_on_the_wall_clock():
    wall, cpu = [0.0], [0.0]
    deadline = Deadline(2, clock=lambda: cpu[0], wall=lambda: wall[0])
    wall[0], cpu[0] = BACKSTOP * 2 - 0.01, 0.5
    assert not deadline.expired and deadline.remaining() == pytest.approx(1.5)
    wall[0] = BACKSTOP * 2
    assert deadline.expired
    assert deadline.expiry_text() == (
        f"the analysis passed its wall-time backstop of {BACKSTOP * 2:g} s ({BACKSTOP:g} × --timeout) with only "
        "0.5 s of its 2 s of CPU used: the process was stopped, swapped out or starved of CPU"
    )


def test_an_expiry_names_the_innermost_step_and_the_cpu_seconds_used():
    cpu = [100.0]
    deadline = Deadline(3, clock=lambda: cpu[0], wall=lambda: 0.0)
    with deadline.step("the modes"), deadline.step("the closed forms of ω²"):
        cpu[0] = 103.25
        with pytest.raises(DeadlineExpired) as caught:
            deadline.check()
    assert str(caught.value) == (
        "the analysis ran out of its time budget of 3 s of CPU (--timeout) in the closed forms of ω², "
        "after 3.25 s of CPU"
    )
    assert (
        deadline.expiry_text()
        == "the analysis ran out of its time budget of 3 s of CPU (--timeout), after 3.25 s of CPU"
    )
    assert deadline.more_time() == "give a larger --timeout (--timeout 30)"


# ---- a whole run under its deadline (Deadline.run; issue 27, point 1) ------------------------------


@posix_timer
def test_a_whole_run_stops_outside_any_attempt_and_leaves_no_alarm_behind():
    # slow() is no attempt: before Deadline.run only the attempts were under the alarm, and plain code ran on
    done: list = []
    handler = signal.getsignal(signal.SIGALRM)
    with pytest.raises(DeadlineExpired, match="time budget of 0.05 s of CPU"):
        on_cpu(0.05).run(slow, 10.0, done)
    assert done == []
    assert signal.getsignal(signal.SIGALRM) == handler
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_a_whole_run_passes_its_result_and_its_errors_through():
    deadline = Deadline(5)
    assert deadline.run(sorted, [2, 1]) == [1, 2]
    with pytest.raises(ValueError):
        deadline.run(int, "x")  # not a failed step: the run's own error, untouched


@posix_timer
def test_an_attempt_inside_a_run_is_stopped_by_the_runs_alarm_and_a_nested_run_is_the_outer_one():
    deadline = Deadline(0.1)
    reached = []

    def work():
        assert deadline.run(sum, [1, 2]) == 3  # the same deadline: no second alarm
        assert deadline.attempt(int, "x").ok is False  # a failed step is still a failure
        deadline.attempt(slow)  # the run ends in here
        reached.append("after the step")

    with pytest.raises(DeadlineExpired):
        deadline.run(work)
    assert reached == []
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


@posix_timer
def test_the_error_that_says_an_expiry_is_not_replaced_by_the_repeated_alarm():
    # a stage turns the expiry into its own words (as the analysis names the stage, or a simulation
    # its hint) and takes its time doing so: the repeating alarm does not replace them with a bare expiry
    class Said(Exception):
        pass

    def stage():
        try:
            slow()
        except DeadlineExpired:
            slow(0.1)  # longer than the repeat: alarms land here, inside the handling of the expiry
            raise Said("the search did not finish in time") from None

    with pytest.raises(Said, match="the search"):
        Deadline(0.05).run(stage)


def test_a_run_in_a_worker_thread_is_bounded_by_its_attempts_and_checked_after():
    out: dict = {}

    def work():
        deadline = Deadline(0.1)
        try:
            deadline.run(lambda: (deadline.attempt(slow), "on"))
            out["r"] = "finished"
        except DeadlineExpired:
            out["r"] = "expired"

    thread = threading.Thread(target=work)
    thread.start()
    thread.join(120)
    assert out == {"r": "expired"}


@posix_timer
def test_sympys_expand_of_a_big_kinetic_energy_stops_at_the_runs_end():
    """The remnant of issue 27's point 1: ``tidy`` (mechanics/tidy.py) expands T outside every attempt (a
    100-link pendulum's ran 130 s past --timeout 5). T of a 40-link pendulum, by hand: its expand alone
    takes seconds; under the run's deadline the expiry comes from inside tidy, at the run's end."""
    import sympy as sp

    from vibcalc.mechanics.tidy import tidy

    t = sp.Symbol("t")
    x = y = T = sp.Integer(0)
    for i in range(40):
        theta = sp.Function(f"theta{i}")(t)
        x, y = x + sp.sin(theta), y - sp.cos(theta)
        T += (x.diff(t) ** 2 + y.diff(t) ** 2) / 2
    deadline = Deadline(0.3)
    with pytest.raises(DeadlineExpired) as caught:
        deadline.run(tidy, T, deadline)
    where = caught.value.__context__  # the alarm's own expiry, raised where the run was
    frames = []
    tb = where.__traceback__ if where is not None else None
    while tb is not None:
        frames.append(tb.tb_frame.f_code.co_filename)
        tb = tb.tb_next
    assert any(f.endswith("tidy.py") for f in frames), frames


def _frame_of(function, *args):
    """The frame of ``function`` while it runs on ``args`` (caught by a profile hook at its call)."""
    import sys

    captured = {}

    def profile(frame, event, arg):
        if event == "call" and frame.f_code is function.__code__:
            captured["frame"] = frame

    sys.setprofile(profile)
    try:
        function(*args)
    finally:
        sys.setprofile(None)
    return captured["frame"]


def test_an_expiry_is_not_raised_inside_mpmaths_catch_all():
    # the sixth session's fuzz run, input 87119: an alarm that lands inside mpmath's from_float is caught by
    # its bare `except:` around math.frexp, which returns nan; a later comparison of that nan was an
    # internal error ("Invalid NaN comparison") instead of the deadline's E301
    import math
    import sys
    from unittest import mock

    from mpmath.libmp import libmpf

    from vibcalc.runtime import deadline as dl
    from vibcalc.runtime.landing import in_catch_all

    with mock.patch.object(libmpf.math, "frexp", side_effect=dl.DeadlineExpired("the alarm")):
        assert libmpf.from_float(0.5) == libmpf.fnan  # what mpmath does with an exception there
    assert math.frexp(0.5) == (0.5, 0)
    inside = _frame_of(libmpf.from_float, 0.5)
    assert in_catch_all(inside) and not in_catch_all(sys._getframe())
    alarm = dl._Alarm(lambda: -1.0)  # the run's time is up
    assert alarm.handler(signal.SIGALRM, inside) is None  # not raised there: the repeat comes back
    with pytest.raises(dl.DeadlineExpired):  # anywhere else it is raised
        alarm.handler(signal.SIGALRM, sys._getframe())
