"""The run's limits: :class:`Limits` on symbolic work (measures of the input, never time) and the
:class:`Deadline`, a wall-clock safety net.

Whether a closed form is found depends only on the problem and the options, never on the machine's
speed, its load or what ran before in the process: each risky symbolic step (``solve``, ``simplify``,
``roots``, ``rank``, ``nullspace``, ``det``, ``factor``, ``trigsimp``...) is tried or not by a
deterministic measure of what it is given (``sympy.count_ops`` of the expressions, a matrix's size, a
count of solves: :class:`Limits`, through :meth:`Deadline.attempt_within`), and a step that is tried runs
to its end. :meth:`Deadline.attempt` returns ``(result, ok)``; on ``ok`` false (the step was over its
limit, or sympy raised ``NotImplementedError``, ``RecursionError``, a ``PolynomialError``...) the caller
falls back to numbers, or to the unsimplified expression, and says so in a note.

The run's time (``--timeout``, 60 s by default) is only a safety net: when it passes, during a step or
between stages, :class:`DeadlineExpired` ends the run with the error E301, never with a different answer.
:meth:`Deadline.run` puts a whole run under its time (the CLI's parse, answer and rendering; every question
of :mod:`vibcalc.answers`), so no step escapes it, a guarded one or not (an ``expand`` of a 100-link
pendulum's T once ran 130 s past ``--timeout 5``); an attempt inside it is stopped by the run's own alarm.
How a step is stopped at the run's end:

* In the main thread on POSIX, with ``setitimer``/``SIGALRM``. The alarm raises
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
  forked child process; the parent waits at most what is left of the run, kills the child if it
  overruns, and unpickles the result otherwise. A result that cannot be pickled counts as a failure.
* Without either (Windows off the main thread) the step runs unbounded, and the run's end is checked
  after it: the answer is the same, only the safety net is coarser.

Why it is over 400 lines: it is one mechanism, the limit on the run's time, whose parts only make sense
together: the nested alarm that keeps a caller's timer and steps out of finalizers, and the forked child
that stands in for it off the main thread.

>>> Deadline(5.0).attempt(sum, [1, 2, 3])
(6, True)
"""

from __future__ import annotations

import os
import pickle
import signal
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

from vibcalc.records import frozen_record
from vibcalc.runtime.landing import in_catch_all, in_finalizer

DEFAULT_SECONDS = 60.0  # the whole run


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


class Deadline:
    """The limits of one run: ``limits`` on each symbolic step, ``seconds`` of wall time in all.

    ``clock`` is injectable for tests.

    >>> d = Deadline(60.0)
    >>> d.remaining() > 59
    True
    """

    def __init__(
        self,
        seconds: float = DEFAULT_SECONDS,
        limits: Limits | None = None,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.seconds = seconds
        self.limits = limits or Limits()
        self._clock = clock
        self._end = clock() + seconds
        self._running_in: int | None = None  # the thread whose whole run is under this deadline's alarm
        self._alarm: _Alarm | None = None  # that alarm

    def remaining(self) -> float:
        """Seconds left of the run (negative once it is over)."""
        return self._end - self._clock()

    @property
    def expired(self) -> bool:
        """Whether the run's time is up."""
        return self.remaining() <= 0

    def _expired(self) -> DeadlineExpired:
        if self._alarm is not None and self._running_in == threading.get_ident():
            self._alarm.hold()  # the expiry is on its way out: the run's alarm does not replace it
        return DeadlineExpired(self.expiry_message)

    @property
    def expiry_message(self) -> str:
        """What an expiry of this deadline says.

        >>> Deadline(5.0).expiry_message
        'the analysis took longer than its time budget of 5 s'
        """
        return f"the analysis took longer than its time budget of {self.seconds:g} s"

    def check(self) -> None:
        """Raise :class:`DeadlineExpired` if the run's time is up."""
        if self.expired:
            raise self._expired()

    def attempt(self, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Outcome:
        """Run ``fn(*args, **kwargs)`` to its end: ``(result, True)``, or ``(None, False)`` when sympy
        raised (``.reason`` says what). Raises :class:`DeadlineExpired` if the run's time passes first.

        >>> Deadline(5.0).attempt(int, "x").reason
        "sympy raised ValueError: invalid literal for int() with base 10: 'x'"
        """
        left = self.remaining()
        if left <= 0:
            raise self._expired()
        if self._running_in == threading.get_ident():  # inside run(): its alarm stops the step
            outcome = _unbounded(fn, args, kwargs)
        elif _can_alarm():
            outcome = _with_alarm(self.remaining, fn, args, kwargs)
        elif hasattr(os, "fork"):
            outcome = _in_child(left, fn, args, kwargs)
        else:
            outcome = _unbounded(fn, args, kwargs)
            self.check()
        if outcome is _RUN_OVER:
            raise self._expired()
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
        message = self.expiry_message
        alarm = _Alarm(self.remaining, sys._getframe(), grace=RUN_REPEAT, message=message)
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
            raise DeadlineExpired(message) from None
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
        message: str = "the symbolic step ran out of time",
    ):
        self.token = object()
        self.home = home  # the frame of the attempt: the step runs below it
        self.remaining = remaining  # seconds left of the run, on the deadline's own clock
        self.grace = grace  # seconds from a raised expiry to the next, should it have been swallowed
        self.message = message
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
        """Arm the real-time timer for the first of: the run's end, the caller's timer.

        After that, it repeats every few ms until the step exits (an alarm may land in a finalizer)."""
        wait = self.remaining()  # a second of the deadline's clock is taken as one of wall time, at least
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
        if self.remaining() <= 0:
            if in_finalizer(frame, self.home) or _handling_expiry() or in_catch_all(frame):
                return  # raised here it would be dropped, swallowed or replace the error said: the repeat comes back
            self.hold()
            raise _StepExpired(self.token, self.message)
        self._next(now)  # early on the deadline's clock (a CPU clock on a busy machine): wait on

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


def _with_alarm(remaining: Callable[[], float], fn: Callable[..., Any], args: tuple, kwargs: dict) -> Outcome:
    alarm = _Alarm(remaining, sys._getframe())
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
                    return _RUN_OVER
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
