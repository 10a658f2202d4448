"""The run's limits: :class:`Limits` on symbolic work (measures of the input, never time) and the
:class:`Deadline`, a safety net on the run's CPU time.

Whether a closed form is found depends only on the problem and the options, never on the machine's
speed, its load or what ran before in the process: each risky symbolic step (``solve``, ``simplify``,
``roots``, ``rank``, ``nullspace``, ``det``, ``factor``, ``trigsimp``...) is tried or not by a
deterministic measure of what it is given (``sympy.count_ops`` of the expressions, a matrix's size, a
count of solves: :class:`Limits`, through :meth:`Deadline.attempt_within`), and a step that is tried runs
to its end. :meth:`Deadline.attempt` returns ``(result, ok)``; on ``ok`` false (the step was over its
limit, or sympy raised ``NotImplementedError``, ``RecursionError``, a ``PolynomialError``...) the caller
falls back to numbers, or to the unsimplified expression, and says so in a note.

The run's time (``--timeout``, 60 s by default) is only a safety net, and it is CPU time
(:func:`cpu_seconds`: all the process's threads, and the child processes it starts), so a busy machine
does not reach it sooner: the same problem passes it or not at load 0 and at load 15. A wall-time
backstop of :data:`BACKSTOP` times the budget ends a run that is stopped, swapped out or starved of CPU.
When either passes, during a step or between stages, :class:`DeadlineExpired` ends the run with the error
E301, never with a different answer; its message names the step that ran (:meth:`Deadline.step`) and the
CPU seconds used. :meth:`Deadline.run` puts a whole run under its time (the CLI's parse, answer and
rendering; every question of :mod:`vibcalc.answers`), so no step escapes it, a guarded one or not (an
``expand`` of a 100-link pendulum's T once ran 130 s past ``--timeout 5``); an attempt inside it is
stopped by the run's own alarm. How a step is stopped at the run's end:

* In the main thread on POSIX, with ``setitimer``/``SIGALRM``: ``ITIMER_REAL`` paced by the CPU clock,
  armed for the CPU seconds left over the CPUs the process may use, and waiting on when an alarm finds
  time left (``ITIMER_PROF`` counts neither the workers nor a stopped process, leaves the backstop without
  a timer, and is the timer profilers and watchdogs take). The alarm raises
  :class:`DeadlineExpired`, which derives from ``BaseException`` so no ``except Exception`` inside sympy
  swallows it. A caller's own timer is honoured: it fires at its own time (during the step if it is due
  first) and is re-armed with what is left of it afterwards. Once the run's time is up the alarm repeats
  every few milliseconds until the step has exited. An alarm that lands in a finalizer (``__del__``, a
  ``gc.callbacks`` function, ``weakref.finalize``), where Python would print the exception and drop it,
  raises nothing there: the next alarm, a few milliseconds later, stops the step outside it. Where the
  handler cannot tell (a plain weakref callback), the dropped expiry is kept out of
  ``sys.unraisablehook`` and the repeat stops the step all the same. Nor does it raise while an expiry is
  being handled (an ``except`` or ``finally`` on the way out): what says the expiry for people is not
  replaced by a bare one. A whole run's alarm repeats after a raise only every :data:`RUN_REPEAT`, in case
  something swallowed the expiry: once it is on its way out, the error that names the step reaches the top.
* Elsewhere (a worker thread, or a system without ``SIGALRM`` but with ``fork``), the step runs in a
  forked child process whose CPU counts (:mod:`vibcalc.runtime.forked_step`).
* Without either (Windows off the main thread) the step runs unbounded, and the run's end is checked
  after it: the answer is the same, only the safety net is coarser.

The CPU clock is the process's (:mod:`vibcalc.runtime.cpu_clock`): a program that runs several analyses
at once in its threads gives each the CPU of all of them (the CLI runs one).

Why it is over 400 lines: one mechanism, the limit on the run's time, whose parts only make sense together:
the budget and its backstop, the steps an expiry names, the nested alarm that keeps a caller's timer.

>>> Deadline(5.0).attempt(sum, [1, 2, 3])
(6, True)
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from vibcalc.records import frozen_record
from vibcalc.runtime.cpu_clock import cpu_seconds, cpus
from vibcalc.runtime.forked_step import in_child
from vibcalc.runtime.landing import in_catch_all, in_finalizer

DEFAULT_SECONDS = 60.0  # the whole run, seconds of CPU
MAX_SECONDS = 86400.0  # the largest --timeout
BACKSTOP = 10.0  # the wall-time backstop: this many times the CPU budget


@frozen_record
class Limits:
    """How much symbolic work a step of each kind is given, as measures of its input (never time).

    A step over its limit is not tried: the caller goes on in numbers (or keeps the expression as it
    is). The limits sit well above what every bundled problem needs (docs/format.md, "Limits", has the
    measured largest) and low enough that a step under them ends in about a second; a step under its
    limit that still runs past the run's time ends the run with E301 (the safety net).

    >>> Limits().simplify_ops
    150
    """

    simplify_ops: int = 150  # one simplify, trigsimp or factor: sympy.count_ops of the expression
    matrix_ops: int = 400  # one rank, nullspace, det, rref or LU solve: count_ops of all the entries
    matrix_size: int = 12  # ... and at most this many rows with symbols in them
    numeric_matrix_size: int = 100  # ... or this many rows of numbers alone (exact rationals)
    solve_ops: int = 120  # one sympy.solve of static equations: count_ops of all the equations
    solves: int = 8  # sympy.solve calls for the closed forms of the equilibria found in numbers, all told
    roots_ops: int = 400  # the characteristic polynomial det(K − ω²M): count_ops of K and M
    shapes: int = 12  # closed-form mode shapes, when the modes also have numbers
    tidy_ops: int = 300  # one coefficient of the working tidied by trigsimp
    tidy_total_ops: int = 3000  # all the coefficients of one expression of the working, together

    def none(self) -> Limits:
        """Every limit at zero: no symbolic step is tried (for tests of the fallbacks).

        >>> Limits().none().solves
        0
        """
        return Limits(**{name: 0 for name in self.__dataclass_fields__})


class DeadlineExpired(BaseException):
    """The run's time is up.

    A ``BaseException``, like ``KeyboardInterrupt``, so that ``except
    Exception`` in library code does not swallow it. :meth:`Deadline.attempt`
    and :meth:`Deadline.check` raise it; the run ends with the error E301.
    """


class _StepExpired(DeadlineExpired):
    def __init__(self, token: object, message: str = "the symbolic step ran out of time"):
        super().__init__(message)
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


BEYOND_LIMITS = "beyond the limits of symbolic work"  # the reason of a step not tried (Limits)
REPEAT = 0.005  # seconds between repeated alarms once the run's time is up
RUN_REPEAT = 0.25  # a whole run's alarm, after it raised: again only if the expiry was swallowed
MIN_WAIT = 1e-3  # the shortest wait for the run's end: the CPU clock passes it by at most this times the CPUs


class Deadline:
    """The limits of one run: ``limits`` on each symbolic step, ``seconds`` of CPU time in all
    (:func:`cpu_seconds` from now), and :data:`BACKSTOP` times as many seconds of wall time.

    ``clock`` (the CPU clock) and ``wall`` are injectable for tests.

    >>> d = Deadline(60.0)
    >>> d.remaining() > 59
    True
    """

    def __init__(
        self,
        seconds: float = DEFAULT_SECONDS,
        limits: Limits | None = None,
        clock: Callable[[], float] = cpu_seconds,
        wall: Callable[[], float] = time.monotonic,
    ):
        self.seconds = seconds
        self.limits = limits or Limits()
        self._clock, self._wall, self._start = clock, wall, clock()
        self._end = self._start + seconds
        self._wall_end = wall() + BACKSTOP * seconds
        self._steps: list[str] = []  # what runs now, outermost first (:meth:`step`)
        self._running_in: int | None = None  # the thread whose whole run is under this deadline's alarm
        self._alarm: _Alarm | None = None  # that alarm

    def used(self) -> float:
        """CPU seconds used since the run began."""
        return self._clock() - self._start

    def remaining(self) -> float:
        """CPU seconds left of the run (0 or less once it is over, its wall-time backstop included)."""
        left = self._end - self._clock()
        return left if self._wall() < self._wall_end else min(left, 0.0)

    def wake_in(self) -> float:
        """Wall seconds within which the run cannot end: its CPU seconds left over the CPUs the process may
        use, or the backstop's wall seconds left, whichever is first."""
        return min(max(self._end - self._clock(), 0.0) / cpus(), self._wall_end - self._wall())

    @property
    def expired(self) -> bool:
        """Whether the run's time is up."""
        return self.remaining() <= 0

    @contextmanager
    def step(self, words: str) -> Iterator[None]:
        """The block is ``words`` (the field's words for a step: "the search for the equilibria"), for an
        expiry inside it to name; steps nest, and the innermost is named."""
        self._steps.append(words)
        try:
            yield
        finally:
            self._steps.pop()

    def expiry(self, step: str | None = None) -> DeadlineExpired:
        """The expiry to raise now, naming ``step`` (else the step that runs): see :meth:`expiry_text`."""
        if self._alarm is not None and self._running_in == threading.get_ident():
            self._alarm.hold()  # the expiry is on its way out: the run's alarm does not replace it
        return DeadlineExpired(self.expiry_text(step))

    def expiry_text(self, step: str | None = None) -> str:
        """What an expiry says: the budget, the step (``step``, else the innermost of :meth:`step`), the CPU
        seconds used; or that the wall-time backstop passed first.

        >>> Deadline(5.0, clock=lambda: 0.0).expiry_text("the modes")
        'the analysis ran out of its time budget of 5 s of CPU (--timeout) in the modes, after 0 s of CPU'
        """
        steps = list(self._steps)  # a copy: the backstop's watcher thread reads it while the run goes on
        where = step or (steps[-1] if steps else "")
        inside = f" in {where}" if where else ""
        used = max(self.used(), 0.0)
        if used < self.seconds and self._wall() >= self._wall_end:
            return (
                f"the analysis passed its wall-time backstop of {BACKSTOP * self.seconds:g} s "
                f"({BACKSTOP:g} × --timeout){inside} with only {used:.3g} s of its {self.seconds:g} s of CPU used: "
                "the process was stopped, swapped out or starved of CPU"
            )
        return (
            f"the analysis ran out of its time budget of {self.seconds:g} s of CPU (--timeout){inside}, "
            f"after {used:.3g} s of CPU"
        )

    def more_time(self) -> str:
        """What to give for more time, for an expiry's hint: ten times the budget, at most the largest.

        >>> Deadline(5.0).more_time()
        'give a larger --timeout (--timeout 50)'
        """
        more = min(10 * self.seconds, MAX_SECONDS)
        return f"give a larger --timeout (--timeout {more:g})" if more > self.seconds else "give less to analyse"

    def check(self) -> None:
        """Raise :class:`DeadlineExpired` if the run's time is up."""
        if self.expired:
            raise self.expiry()

    def attempt(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Outcome:
        """Run ``fn(*args, **kwargs)`` to its end: ``(result, True)``, or ``(None, False)`` when sympy
        raised (``.reason`` says what). Raises :class:`DeadlineExpired` if the run's time passes first.

        >>> Deadline(5.0).attempt(int, "x").reason
        "sympy raised ValueError: invalid literal for int() with base 10: 'x'"
        """
        left = self.remaining()
        if left <= 0:
            raise self.expiry()
        if self._running_in == threading.get_ident():  # inside run(): its alarm stops the step
            outcome = _unbounded(fn, args, kwargs)
        elif _can_alarm():
            outcome = _with_alarm(self, fn, args, kwargs)
        elif hasattr(os, "fork"):
            outcome = _in_child(self, fn, args, kwargs)
        else:
            outcome = _unbounded(fn, args, kwargs)
            self.check()
        if outcome is _RUN_OVER:
            raise self.expiry()
        return outcome

    def run(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """``fn(*args, **kwargs)`` all under the run's time: past it, wherever ``fn`` is (an attempt or not),
        :class:`DeadlineExpired` ends it; all else ``fn`` raises passes through. A run inside a run of the
        same deadline is the outer one. Off the main thread the attempts are bounded on their own and the
        run's end is checked after ``fn``.

        >>> Deadline(5.0).run(sum, [1, 2, 3])
        6
        """
        if self._running_in == threading.get_ident():
            return fn(*args, **kwargs)
        self.check()
        if not _can_alarm():
            value = fn(*args, **kwargs)
            self.check()
            return value
        alarm = _Alarm(self.remaining, sys._getframe(), grace=RUN_REPEAT, describe=self.expiry_text, wake=self.wake_in)
        self._running_in, self._alarm = threading.get_ident(), alarm
        try:
            try:
                alarm.arm()
                return fn(*args, **kwargs)
            finally:
                alarm.done = True
                alarm.restore()
        except _StepExpired as exc:
            alarm.restore()  # again, in case the alarm interrupted the first
            if exc.token is not alarm.token:
                raise
            raise DeadlineExpired(str(exc)) from None
        except BaseException:
            alarm.restore()
            raise
        finally:
            self._running_in, self._alarm = None, None

    def attempt_within(self, size: int, limit: int, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Outcome:
        """:meth:`attempt`, when the step's measure ``size`` is at most ``limit`` (one of :class:`Limits`);
        else ``(None, False)`` with the reason :data:`BEYOND_LIMITS`, without trying.

        >>> Deadline(5.0).attempt_within(3, 2, sum, [1, 2]).reason
        'beyond the limits of symbolic work'
        """
        if size > limit:
            return Outcome(None, False, BEYOND_LIMITS)
        return self.attempt(fn, *args, **kwargs)


def unlimited() -> Deadline:
    """A deadline for callers that set none: the default limits and time from now."""
    return Deadline()


_RUN_OVER = Outcome(None, False, "the run's time is up")
_can_alarm = lambda: hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()  # noqa: E731


def _unbounded(fn: Callable[..., Any], args: tuple, kwargs: dict) -> Outcome:
    try:
        return Outcome(fn(*args, **kwargs), True)
    except Exception as exc:  # sympy gave up on this step: the caller uses numbers
        return _failure(exc)


# ---- main thread: SIGALRM -----------------------------------------------------------------


def _failure(exc: BaseException) -> Outcome:
    name = type(exc).__name__
    text = str(exc).strip().splitlines()[0][:120] if str(exc).strip() else ""
    return Outcome(None, False, f"sympy raised {name}" + (f": {text}" if text else ""))


def _handling_expiry() -> bool:
    """Whether an expiry is being handled (an ``except``/``finally`` on its way out): it is being said there."""
    handled = sys.exc_info()[1]
    for _ in range(8):
        if handled is None:
            return False
        if isinstance(handled, DeadlineExpired):
            return True
        handled = handled.__context__
    return False


class _Alarm:
    """One armed step: our handler, the caller's handler and timer to restore."""

    def __init__(
        self,
        remaining: Callable[[], float],
        home: Any = None,
        grace: float = REPEAT,
        describe: Callable[[], str] = lambda: "the symbolic step ran out of time",
        wake: Callable[[], float] | None = None,
    ):
        self.token = object()
        self.home = home  # the frame of the attempt: the step runs below it
        self.remaining = remaining  # seconds left of the run, on the deadline's own clock
        self.wake = wake or remaining  # wall seconds within which the run cannot end
        self.grace = grace  # seconds from a raised expiry to the next, should it have been swallowed
        self.describe = describe  # what the expiry says, when it is raised (the step that runs then)
        self.unraisable_hook: Any = None
        self.done = False  # the step has returned or raised: the handler does nothing more
        self.restored = False
        self.caller_fired = False
        self.caller_exception: BaseException | None = None
        self.caller_end: float | None = None
        self.caller_interval = 0.0
        self.previous: Any = None

    def arm(self) -> None:
        now = time.monotonic()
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
        """Arm the real-time timer for the first of: the earliest the run can end, the caller's timer.

        After that, it repeats every few ms until the step exits (an alarm may land in a finalizer)."""
        wait = self.wake()  # the CPU seconds left over the CPUs: the CPU clock cannot pass them sooner
        if self.caller_end is not None and not self.caller_fired:
            wait = min(wait, self.caller_end - now)
        signal.setitimer(signal.ITIMER_REAL, max(wait, MIN_WAIT), REPEAT)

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
        if self.remaining() <= 0:
            if in_finalizer(frame, self.home) or _handling_expiry() or in_catch_all(frame):
                return  # raised here it would be dropped, swallowed or replace the error said: the repeat comes back
            self.hold()
            raise _StepExpired(self.token, self.describe())
        self._next(now)  # early on the deadline's clock (the CPU clock of a busy machine): wait on

    def hold(self) -> None:  # an expiry is on its way out: the next alarm after ``grace`` (if it is swallowed)
        if self.grace > REPEAT and not self.done:
            signal.setitimer(signal.ITIMER_REAL, self.grace, REPEAT)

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


def _with_alarm(deadline: Deadline, fn: Callable[..., Any], args: tuple, kwargs: dict) -> Outcome:
    alarm = _Alarm(deadline.remaining, sys._getframe(), wake=deadline.wake_in)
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
        return _RUN_OVER
    except Exception as exc:  # sympy gave up on this step (RecursionError included): the caller uses numbers
        alarm.restore()
        if exc is alarm.caller_exception:
            raise
        return _failure(exc)
    except BaseException:
        alarm.restore()
        raise


# ---- a worker thread: a forked child ---------------------------------------------------------


def _in_child(deadline: Deadline, fn: Callable[..., Any], args: tuple, kwargs: dict) -> Outcome:
    kind, *said = in_child(lambda: deadline.expired, lambda: max(deadline.wake_in(), MIN_WAIT), fn, args, kwargs)
    if kind == "ok":
        return Outcome(said[0], True)
    if kind == "over":
        return _RUN_OVER
    if kind == "lost":
        return Outcome(None, False, "the step's result could not be brought back from its worker process")
    return Outcome(None, False, f"sympy raised {said[0]}" + (f": {said[1]}" if said[1] else ""))
