"""One time budget per run: :class:`Deadline`.

A run (one command on one problem) creates a ``Deadline`` and passes it down
to every stage. Each risky symbolic step (``solve``, ``simplify``, ``roots``,
``rank``, ``nullspace``, ``det``, ``factor``, ``trigsimp``...) goes through
:meth:`Deadline.attempt`, which gives it a share of the time (never more than
is left of the run) and returns ``(result, ok)``; on ``ok`` false the caller
falls back to numbers, or to the unsimplified expression, and says so in a
note. Any exception sympy raises inside the step (``NotImplementedError``,
``RecursionError``, a ``PolynomialError``...) counts as a failed attempt too,
never as an internal error.

How the limit is enforced:

* A step's share is **CPU time** (``time.process_time``), so that the answers
  do not depend on how busy the machine is; it is also stopped after
  ``WALL_FACTOR`` times its share in wall time, and never runs past the end
  of the run (wall time). Neither counts the pauses of Python's cyclic
  garbage collector (:func:`work_time`): how long one takes depends on every
  object the process holds, not on the step (a test process or a notebook
  holding a large heap pauses up to 0.3 s, as long as a whole short share).
* In the main thread on POSIX, with ``setitimer``/``SIGALRM``. The alarm
  raises :class:`DeadlineExpired`, which derives from ``BaseException`` so no
  ``except Exception`` inside sympy swallows it. A caller's own timer is
  honoured: it fires at its own time (during the step if it is due first) and
  is re-armed with what is left of it afterwards. Once the step's time is up
  the alarm repeats every few milliseconds until the step has exited. An
  alarm that lands in a finalizer (``__del__``, a ``gc.callbacks`` function,
  ``weakref.finalize``), where Python would print the exception and drop it,
  raises nothing there: the next alarm, a few milliseconds later, stops the
  step outside it. Where the handler cannot tell (a plain weakref callback),
  the dropped expiry is kept out of ``sys.unraisablehook`` and the repeat
  stops the step all the same.
* Elsewhere (a worker thread, or a system without ``SIGALRM`` but with
  ``fork``), the step runs in a forked child process; the parent waits at
  most the step's share, kills the child if it overruns, and unpickles the
  result otherwise. A result that cannot be pickled counts as a failure.
* Without either (Windows off the main thread) the step is not run: the
  attempt fails at once and the caller goes straight to numbers.

Why it is over 400 lines: it is one mechanism, the limit on a step's time,
whose parts only make sense together: the clocks that leave out the
collector's pauses, the nested alarm that keeps a caller's timer and steps
out of finalizers, and the forked child that stands in for it off the main
thread.

>>> Deadline(5.0).attempt(sum, [1, 2, 3], share=1.0)
(6, True)
"""

from __future__ import annotations

import gc
import os
import pickle
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any
from weakref import finalize as weakref_finalize

DEFAULT_SECONDS = 60.0  # the whole run


@dataclass(frozen=True)
class Shares:
    """Seconds one symbolic step of each kind may take (each capped by what is left of the run)."""

    solve: float = 4.0  # sympy.solve for the equilibria or the multipliers
    roots: float = 4.0  # the characteristic polynomial and its roots
    simplify: float = 2.0  # one simplify, rank, nullspace or det
    tidy: float = 3.0  # tidying one expression of the working, all its coefficients together

    def scaled(self, factor: float) -> Shares:
        """Every share times ``factor`` (a short budget for tests).

        >>> Shares().scaled(0.5).solve
        2.0
        """
        return Shares(self.solve * factor, self.roots * factor, self.simplify * factor, self.tidy * factor)


class DeadlineExpired(BaseException):
    """The time of a step (or of the whole run) is up.

    A ``BaseException``, like ``KeyboardInterrupt``, so that ``except
    Exception`` in library code does not swallow it. :meth:`Deadline.attempt`
    catches its own; :meth:`Deadline.check` raises it when the run is over.
    """


class _StepExpired(DeadlineExpired):
    def __init__(self, token: object):
        super().__init__("the symbolic step ran out of time")
        self.token = token


class Outcome(tuple):
    """``(result, ok)`` of an attempt; ``reason`` says why it failed ("" when ok)."""

    reason: str

    def __new__(cls, value: Any, ok: bool, reason: str = "") -> Outcome:
        self = super().__new__(cls, (value, ok))
        self.reason = reason
        return self

    @property
    def value(self) -> Any:
        """The result (None on failure)."""
        return self[0]

    @property
    def ok(self) -> bool:
        """Whether the step finished."""
        return bool(self[1])


TIMED_OUT = "ran out of time"
REPEAT = 0.005  # seconds between repeated alarms once a step's time is up
# A share is CPU time, so that a busy machine does not change the answers; a step that waits
# (or shares the CPU with many others) is stopped after this many times its share in wall time.
WALL_FACTOR = 3.0


class _CollectorTime:
    """CPU and wall seconds the cyclic garbage collector has paused this process for (a ``gc.callbacks``
    entry, installed by the first :func:`work_time`)."""

    def __init__(self) -> None:
        self.cpu = 0.0
        self.wall = 0.0
        self._start = (0.0, 0.0)

    def __call__(self, phase: str, info: dict) -> None:
        if phase == "start":
            self._start = (time.process_time(), time.monotonic())
        else:
            cpu, wall = self._start
            self.cpu += time.process_time() - cpu
            self.wall += time.monotonic() - wall


_COLLECTOR = _CollectorTime()


def _count_collections() -> None:
    if _COLLECTOR not in gc.callbacks:
        gc.callbacks.append(_COLLECTOR)


def work_time() -> float:
    """CPU seconds of this process, less the garbage collector's pauses: what a share measures.

    >>> a = work_time(); _ = sum(range(10**5)); work_time() >= a
    True
    """
    _count_collections()
    return time.process_time() - _COLLECTOR.cpu


def _wall_work_time() -> float:
    """Wall seconds (monotonic), less the garbage collector's pauses."""
    return time.monotonic() - _COLLECTOR.wall


class Deadline:
    """The time budget of one run.

    ``seconds`` is the whole run's budget; ``shares`` the most one symbolic
    step of each kind may take. ``clock`` is injectable for tests.

    >>> d = Deadline(60.0)
    >>> d.remaining() > 59
    True
    """

    def __init__(
        self,
        seconds: float = DEFAULT_SECONDS,
        shares: Shares | None = None,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.seconds = seconds
        self.shares = shares or Shares()
        self._clock = clock
        self._end = clock() + seconds

    def remaining(self) -> float:
        """Seconds left of the run (negative once it is over)."""
        return self._end - self._clock()

    @property
    def expired(self) -> bool:
        """Whether the run's time is up."""
        return self.remaining() <= 0

    def check(self) -> None:
        """Raise :class:`DeadlineExpired` if the run's time is up."""
        if self.expired:
            raise DeadlineExpired(f"the analysis took longer than its time budget of {self.seconds:g} s")

    def attempt(self, fn: Callable[..., Any], *args: Any, share: float, **kwargs: Any) -> Outcome:
        """Run ``fn(*args, **kwargs)`` for at most ``share`` seconds of CPU time, ``WALL_FACTOR`` times
        that in wall time (neither counting the garbage collector's pauses), and no longer than the run
        has left.

        Returns ``(result, True)``, or ``(None, False)`` when the step ran out
        of time or sympy raised; ``.reason`` of the outcome says which.

        >>> import time
        >>> Deadline(5.0).attempt(time.sleep, 2, share=0.05)
        (None, False)
        """
        left = self.remaining()
        cpu = min(share, left)
        wall = min(WALL_FACTOR * share, left)
        if cpu <= 0 or wall <= 0:
            return Outcome(None, False, TIMED_OUT)
        if hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread():
            return _with_alarm(cpu, wall, left, fn, args, kwargs)
        if hasattr(os, "fork"):
            return _in_child(wall, fn, args, kwargs)
        return Outcome(None, False, "no way to bound the time of a step here")


def unlimited() -> Deadline:
    """A deadline for callers that set none: the default budget from now."""
    return Deadline()


# ---- main thread: SIGALRM -----------------------------------------------------------------


def _failure(exc: BaseException) -> Outcome:
    name = type(exc).__name__
    text = str(exc).strip().splitlines()[0][:120] if str(exc).strip() else ""
    return Outcome(None, False, f"sympy raised {name}" + (f": {text}" if text else ""))


def _code_of(fn: Any) -> Any:
    """The code a callback runs: a function's, a method's, or a callable object's ``__call__``."""
    for candidate in (fn, getattr(fn, "__func__", None), vars(type(fn)).get("__call__")):
        code = getattr(candidate, "__code__", None)
        if code is not None:
            return code
    return None


def _in_finalizer(frame: Any, home: Any) -> bool:
    """Whether ``frame`` runs inside a finalizer called from the step (between ``frame`` and ``home``,
    the attempt's own frame): an exception raised there would be printed and dropped, not stop the step."""
    finalizers = {_code_of(cb) for cb in gc.callbacks} | {_code_of(weakref_finalize.__call__)}
    while frame is not None and frame is not home:
        code = frame.f_code
        if code.co_name == "__del__" or code in finalizers:
            return True
        frame = frame.f_back
    return False


class _Alarm:
    """One armed step: our handler, the caller's handler and timer to restore."""

    def __init__(self, cpu_limit: float, wall_limit: float, run_left: float, home: Any = None):
        self.token = object()
        self.home = home  # the frame of the attempt: the step runs below it
        self.run_left = run_left  # what is left of the run, in wall time with the pauses
        self.unraisable_hook: Any = None
        self.cpu_limit = cpu_limit
        self.wall_limit = wall_limit
        self.done = False  # the step has returned or raised: the handler does nothing more
        self.restored = False
        self.caller_fired = False
        self.caller_exception: BaseException | None = None
        self.caller_end: float | None = None
        self.caller_interval = 0.0
        self.previous: Any = None
        self.end = 0.0  # in _wall_work_time
        self.run_end = 0.0  # in time.monotonic
        self.cpu_end = 0.0  # in work_time

    def arm(self) -> None:
        _count_collections()
        now = time.monotonic()
        self.end = _wall_work_time() + self.wall_limit
        self.run_end = now + self.run_left  # the run's own end is wall time, the collector's pauses included
        self.cpu_end = work_time() + self.cpu_limit
        self.previous = signal.getsignal(signal.SIGALRM)
        delay, interval = signal.getitimer(signal.ITIMER_REAL)
        self.caller_end = now + delay if delay > 0 else None
        self.caller_interval = interval
        self.unraisable_hook = sys.unraisablehook
        sys.unraisablehook = self.unraisable
        signal.signal(signal.SIGALRM, self.handler)
        self._next(now)

    def unraisable(self, unraisable: Any) -> None:
        """Python drops what a finalizer raises: an expiry dropped so is not news (the alarm repeats)."""
        if isinstance(unraisable.exc_value, _StepExpired):
            return
        self.unraisable_hook(unraisable)

    def _next(self, now: float) -> None:
        """Arm the real-time timer for the first of: the CPU share, the wall cap, the caller's timer.

        After that, it repeats every few ms until the step exits (an alarm may land in a finalizer)."""
        wait = min(self.end - _wall_work_time(), self.run_end - now, max(self.cpu_end - work_time(), 0.0))
        if self.caller_end is not None and not self.caller_fired:
            wait = min(wait, self.caller_end - now)
        signal.setitimer(signal.ITIMER_REAL, max(wait, 1e-4), REPEAT)

    def handler(self, signum: int, frame: Any) -> None:
        if self.done:
            return
        now = time.monotonic()
        if self.caller_end is not None and not self.caller_fired and now >= self.caller_end:
            # the caller's timer is due first: deliver it at its time
            self.caller_fired = True
            previous = self.previous
            if callable(previous):
                try:
                    previous(signum, frame)
                except BaseException as exc:
                    self.caller_exception = exc  # the caller's, to pass through untouched
                    raise
            elif previous == signal.SIG_DFL:
                self.restore()
                signal.raise_signal(signal.SIGALRM)
                return
            # the caller's handler may have armed its timer again (an outer step not yet over)
            delay, interval = signal.getitimer(signal.ITIMER_REAL)
            if delay > 0 or self.caller_interval > 0:
                self.caller_end = now + (delay if delay > 0 else self.caller_interval)
                self.caller_interval = interval if delay > 0 else self.caller_interval
                self.caller_fired = False
            self._next(time.monotonic())
            return
        if now >= self.run_end or _wall_work_time() >= self.end or work_time() >= self.cpu_end:
            if _in_finalizer(frame, self.home):
                return  # raised here it would be dropped: the repeat comes back after the finalizer
            raise _StepExpired(self.token)
        self._next(now)  # the step waited rather than computed: its CPU share is not used up yet

    def restore(self) -> None:
        self.done = True
        if self.restored:
            return
        self.restored = True
        signal.setitimer(signal.ITIMER_REAL, 0)
        if self.unraisable_hook is not None and sys.unraisablehook == self.unraisable:
            sys.unraisablehook = self.unraisable_hook
        if self.previous is not None:
            signal.signal(signal.SIGALRM, self.previous)
        if self.caller_end is not None:
            if self.caller_fired:
                if self.caller_interval > 0:  # a periodic timer goes on
                    signal.setitimer(signal.ITIMER_REAL, self.caller_interval, self.caller_interval)
            else:  # due now at the latest: not delayed by the step
                left = max(self.caller_end - time.monotonic(), 1e-6)
                signal.setitimer(signal.ITIMER_REAL, left, self.caller_interval)


def _with_alarm(
    cpu_limit: float, wall_limit: float, run_left: float, fn: Callable[..., Any], args: tuple, kwargs: dict
) -> Outcome:
    alarm = _Alarm(cpu_limit, wall_limit, run_left, sys._getframe())
    try:
        try:
            alarm.arm()
            value = fn(*args, **kwargs)
        finally:
            alarm.done = True
            alarm.restore()
        return Outcome(value, True)
    except _StepExpired as exc:
        alarm.restore()  # again, in case the alarm interrupted the first
        if exc.token is not alarm.token:
            raise
        return Outcome(None, False, TIMED_OUT)
    except Exception as exc:  # sympy gave up on this step (RecursionError included): the caller uses numbers
        alarm.restore()
        if exc is alarm.caller_exception:
            raise
        return _failure(exc)
    except BaseException:
        alarm.restore()
        raise


# ---- a worker thread: a forked child ---------------------------------------------------------


def _in_child(limit: float, fn: Callable[..., Any], args: tuple, kwargs: dict) -> Outcome:
    import select
    import warnings

    read_end, write_end = os.pipe()
    with warnings.catch_warnings():  # fork from a threaded process: the child only computes and exits
        warnings.simplefilter("ignore", DeprecationWarning)
        pid = os.fork()
    if pid == 0:  # the child
        os.close(read_end)
        try:
            try:
                payload = pickle.dumps(("ok", fn(*args, **kwargs)))
            except BaseException as exc:  # noqa: BLE001 - reported to the parent as a failure
                payload = pickle.dumps(("error", type(exc).__name__, str(exc)[:200]))
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
        finally:
            os._exit(0)
    os.close(write_end)
    chunks = []
    end = time.monotonic() + limit
    try:
        with os.fdopen(read_end, "rb") as pipe:
            while True:
                left = end - time.monotonic()
                if left <= 0:
                    return Outcome(None, False, TIMED_OUT)
                ready, _, _ = select.select([pipe], [], [], left)
                if not ready:
                    continue
                chunk = os.read(pipe.fileno(), 1 << 16)
                if not chunk:
                    break
                chunks.append(chunk)
    finally:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        os.waitpid(pid, 0)
    try:
        message = pickle.loads(b"".join(chunks))
    except Exception:  # the child died, or its result does not pickle
        return Outcome(None, False, "the step's result could not be brought back from its worker process")
    if message[0] == "ok":
        return Outcome(message[1], True)
    return Outcome(None, False, f"sympy raised {message[1]}" + (f": {message[2]}" if message[2] else ""))
