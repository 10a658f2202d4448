"""The Python API: the commands of the CLI as functions and result objects.

>>> import vibcalc
>>> p = vibcalc.parse("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x", name="spring")
>>> p.freq().frequencies
array([2.])

A :class:`Problem` keeps the text of a problem file; every command builds it
afresh with the values given (``set=``, ``about=``) and runs as one run with
its own deadline (``timeout`` seconds), so a problem can be analysed from any
thread and with many sets of values. A :class:`Result` is a frozen view of the
command's answer (:mod:`vibcalc.answers`, its ``answer``): sequences of numbers
are numpy arrays, and ``to_dict()`` is exactly the CLI's JSON object
(docs/json.md). In a notebook results show as HTML tables, and the working as LaTeX.

Why it is over 400 lines: it is the CLI's command list once more, one method per command (ten of them),
each checking its options as the command line does and naming them as it does; splitting it would put
the methods of one class in several files.

Errors are :class:`~vibcalc.errors.VibcalcError` (or its subclasses
``ParseError``, ``ModelError``, ``PhysicsError``, ``UsageError``), each naming
the problem's file and carrying a stable ``code``.
"""

from __future__ import annotations

import math
import numbers
import os
from collections.abc import Callable, Mapping
from typing import Any

from vibcalc.errors import ParseError, Source, UsageError, VibcalcError, codes
from vibcalc.result import Matrices, Mode, Result
from vibcalc.runtime.deadline import DEFAULT_SECONDS

__all__ = ["Problem", "Result", "Mode", "Matrices", "load", "parse"]

Values = Mapping[str, "str | int | float"]
UNITS = ("rad/s", "hz", "rpm")


def _value_text(option: str, name: str, value: object) -> str:
    """A value handed to ``set=``/``about=`` as the problem language's text (parsed by the language, never eval'd)."""
    if isinstance(value, bool) or not isinstance(value, str | numbers.Real):
        raise UsageError(
            f"{option}[{name!r}]: expected a number or a string of the problem language, got {type(value).__name__}",
            code=codes.BAD_VALUE,
        )
    if isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return str(int(value))
    number = float(value)
    if not math.isfinite(number):
        raise UsageError(f"{option}[{name!r}]: must be a finite number, got {number}", code=codes.BAD_VALUE)
    return repr(number)


def _texts(option: str, values: Values | None) -> dict[str, str]:
    return {str(name): _value_text(option, str(name), value) for name, value in (values or {}).items()}


class Problem:
    """A problem file's text, checked for syntax; each command builds and analyses it.

    ``set`` gives parameters values (``{"k": 1200}``, or the language's text:
    ``{"l": "0.3*2"}``) and ``about`` the coordinates' starting values for the
    equilibrium search, like ``--set`` and ``--about``. ``timeout`` is the run's
    budget in seconds."""

    def __init__(self, text: str, name: str = "<string>") -> None:
        self.text = text
        self.name = name
        self._problem = self._build(None, None)  # a syntax or model error shows now, not at the first command

    def __repr__(self) -> str:
        return f"Problem({self.title!r}, name={self.name!r})"

    def _repr_html_(self) -> str:
        """In a notebook: the problem as ``vibcalc check --format html`` shows it (its summary, parameters
        and elements), through the same renderer."""
        from vibcalc import answers as core
        from vibcalc.notebook import html_view

        return html_view(self._run(lambda: core.check(self._problem)))

    @property
    def title(self) -> str:
        """The problem's title (its first comment line, else the file's name)."""
        return self._problem.name

    @property
    def coordinates(self) -> tuple[str, ...]:
        return tuple(c.name for c in self._problem.coordinates)

    @property
    def parameters(self) -> dict[str, Any]:
        """Parameter name → its value in the file (a sympy number) or None."""
        return {p.name: p.value for p in self._problem.parameters}

    def _build(self, values: Values | None, about: Values | None):
        from vibcalc.lang.build import load as build

        return self._run(lambda: build(self.text, self.name, _texts("set", values), _texts("about", about)))

    def _run(self, work: Callable[[], Any]) -> Any:
        try:
            return work()
        except VibcalcError as exc:
            if exc.code is None:  # the core's plain errors are physics errors (E3xx) until they say which
                exc.code = codes.PHYSICS
            raise exc.with_source(Source(self.name, self.text)) from None

    def _answer(self, command: str, values: Values | None, about: Values | None, run: Callable[[Any], Any]) -> Result:
        problem = self._problem if values is None and about is None else self._build(values, about)
        return Result(self._run(lambda: run(problem)))

    def check(self, set: Values | None = None, timeout: float = DEFAULT_SECONDS) -> Result:
        """Validate the problem and summarise it: coordinates, parameters, degrees of freedom."""
        from vibcalc import answers as core

        return self._answer("check", set, None, lambda p: core.check(p, timeout=_seconds(timeout)))

    def freq(
        self,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        modes: int | None = None,
    ) -> Result:
        """The equilibrium, M/C/G/K there and the natural frequencies (``vibcalc freq``); ``modes=N``:
        only the N lowest modes (``--modes N``: growing ones first, then by frequency)."""
        from vibcalc import answers as core

        count = core.check_mode_count(modes)
        return self._answer("freq", set, about, lambda p: core.frequencies(p, timeout=_seconds(timeout), modes=count))

    def modes(
        self,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        modes: int | None = None,
    ) -> Result:
        """Like :meth:`freq`, for the mode shapes (``vibcalc modes``)."""
        from vibcalc import answers as core

        count = core.check_mode_count(modes)
        return self._answer("modes", set, about, lambda p: core.mode_shapes(p, timeout=_seconds(timeout), modes=count))

    def derive(
        self,
        show_steps: bool = False,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        *,
        steps: bool | None = None,
    ) -> Result:
        """Lagrange's equations; with ``show_steps`` the whole working (``vibcalc derive --show-steps``;
        ``steps=`` is the same option's earlier name)."""
        from vibcalc import answers as core

        shown = _same_option("show_steps", show_steps, False, "steps", steps)
        return self._answer(
            "derive", set, about, lambda p: core.derivation(p, show_steps=shown, timeout=_seconds(timeout))
        )

    def verify(
        self,
        set: Values | None = None,
        about: Values | None = None,
        amplitude: float = 1e-3,
        periods: float = 20.0,
        tolerance: float = 1e-3,
        timeout: float = DEFAULT_SECONDS,
    ) -> Result:
        """Each predicted mode checked by integrating the nonlinear equations; ``.passed`` says if all agree."""
        from vibcalc.answers import verification

        _check_range("amplitude", amplitude, 0, math.inf)
        _check_range("periods", periods, 2.0, 200.0, closed=True)
        _check_range("tolerance", tolerance, 0, 1)
        return self._answer(
            "verify",
            set,
            about,
            lambda p: verification(
                p, amplitude=amplitude, periods=periods, tolerance=tolerance, timeout=_seconds(timeout)
            ),
        )

    def response(
        self,
        start: float | None = None,
        stop: float | None = None,
        points: int | None = None,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        *,
        from_: float | None = None,
        to: float | None = None,
        nonlinear: bool = False,
        harmonics: int | None = None,
        residual: float | None = None,
        show_steps: bool = False,
        steps: bool | None = None,
        subharmonic: int | None = None,
        superharmonic: int | None = None,
    ) -> Result:
        """The steady state under the file's harmonic excitation, swept over its frequency (``vibcalc
        response``; also called :meth:`forced_response`): ``from_``/``to`` (or ``start``/``stop``) are
        ``--from``/``--to`` in rad/s (default: a decade around the natural frequencies), ``points``
        log-spaced frequencies (10 to 100000, default 400); ``.response`` holds the curves. ``nonlinear=True``
        is ``--nonlinear``: harmonic balance with ``harmonics`` harmonics (default 5) and arc-length
        continuation over ``points`` (default 200), ``residual`` the largest accepted, ``show_steps`` (or
        ``steps``) the working, ``subharmonic``/``superharmonic`` ν the resonance of order ν
        (``--subharmonic``/``--superharmonic``); ``.nonlinear_response`` holds the curve, its folds and
        stability."""
        from vibcalc import answers as core

        start = _same_option("from_", from_, None, "start", start)
        stop = _same_option("to", to, None, "stop", stop)
        shown = _same_option("show_steps", show_steps, False, "steps", steps)
        for name, value in (("start", start), ("stop", stop)):
            if value is not None:
                _check_range(name, value, 0, math.inf)
        if start is not None and stop is not None and start >= stop:
            raise UsageError(f"start {start:g} must be below stop {stop:g}", code=codes.BAD_VALUE)
        count = points if points is not None else (200 if nonlinear else 400)
        if isinstance(count, bool) or not isinstance(count, numbers.Integral) or not 10 <= count <= 100_000:
            raise UsageError(f"points: must be a whole number from 10 to 100000, got {count!r}", code=codes.BAD_VALUE)
        seconds = _seconds(timeout)
        if nonlinear:
            return self._answer(
                "response",
                set,
                about,
                lambda p: core.nonlinear_forced_response(
                    p,
                    start=start,
                    stop=stop,
                    points=int(count),
                    harmonics=harmonics,
                    residual=residual,
                    show_steps=shown,
                    subharmonic=subharmonic,
                    superharmonic=superharmonic,
                    timeout=seconds,
                ),  # fmt: skip
            )
        resonance = subharmonic is not None or superharmonic is not None
        if harmonics is not None or residual is not None or shown or resonance:
            raise UsageError(
                "harmonics, residual, show_steps, subharmonic and superharmonic: only with nonlinear=True",
                code=codes.BAD_VALUE,
            )
        return self._answer(
            "response",
            set,
            about,
            lambda p: core.forced_response(p, start=start, stop=stop, points=int(count), timeout=seconds),
        )

    forced_response = response  # the name of the steady harmonic response in the vibration books and the core

    def sweep(
        self,
        *ranges: str,
        log: bool = False,
        campbell: str | bool | None = None,
        orders: tuple[int, ...] = (1, 2),
        jobs: int | None = None,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
    ) -> Result:
        """ω, ζ and the growth rate of every mode over a grid of one or two parameters (``vibcalc sweep``).

        ``ranges`` are the command line's, ``"k=100:1000:50"``, ``"m=1:2:5n"``; ``log`` spaces ``:Nn``
        points in log(value); ``campbell`` names the rotation rate (False: none; None: found);
        ``orders`` the n of the lines ω = nΩ; ``jobs`` local processes (same numbers). ``.sweep``
        holds the grid and the refined crossings."""
        from vibcalc import answers as core
        from vibcalc.analysis.sweep import check_grid, load_swept, parse_axis

        if not ranges or not all(isinstance(text, str) for text in ranges):
            raise UsageError('sweep: give one or two ranges as text, like "k=100:1000:50"', code=codes.BAD_VALUE)
        if not all(isinstance(n, numbers.Integral) and not isinstance(n, bool) and 1 <= n <= 100 for n in orders):
            raise UsageError(f"orders: each a whole number from 1 to 100, got {orders!r}", code=codes.BAD_VALUE)
        if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, numbers.Integral) or jobs < 1):
            raise UsageError(f"jobs: must be a whole number from 1, got {jobs!r}", code=codes.BAD_VALUE)
        seconds = _seconds(timeout)

        def run() -> Any:
            axes = [parse_axis(text, log) for text in ranges]
            check_grid(axes)
            problem = load_swept(self.text, self.name, _texts("set", set), _texts("about", about), axes)
            mapper = None
            if jobs is not None:
                from vibcalc.runtime.parallel import process_mapper

                mapper = process_mapper(int(jobs))
            return core.parameter_sweep(
                problem, axes, campbell=campbell, orders=tuple(int(n) for n in orders), mapper=mapper, timeout=seconds
            )

        return Result(self._run(run))

    def simulate(
        self,
        until: float | None = None,
        every: float | None = None,
        initial: Values | None = None,
        amplitude: float = 0.01,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
    ) -> Result:
        """The motion from a start, with the file's forces (``vibcalc simulate``: the full nonlinear equations
        integrated, or a member's modal solution).

        ``until`` and ``every`` in s (defaults: 20 periods of the slowest mode, about 200 rows);
        ``initial`` like ``--initial``: ``{"theta1": 0.2, "theta1'": 0}`` (a coordinate, or with ' its
        velocity; numbers); without it the equilibrium displaced along the first mode by ``amplitude``.
        ``.time_response`` holds the table and the energy drift."""
        from vibcalc.answers import simulation

        if until is not None:
            _check_range("until", until, 0, math.inf)
            if until > 1e6:  # the CLI's bound on the simulated time
                raise UsageError(f"until: must be at most 1e+06 s, got {until!r}", code=codes.BAD_VALUE)
        if every is not None:
            _check_range("every", every, 0, math.inf)
        _check_range("amplitude", amplitude, 0, math.inf)
        starts = tuple(f"{name}={_value_text('initial', str(name), value)}" for name, value in (initial or {}).items())
        seconds = _seconds(timeout)
        return self._answer(
            "simulate",
            set,
            about,
            lambda p: simulation(p, until=until, every=every, initial=starts, amplitude=amplitude, timeout=seconds),
        )

    def backbone(
        self,
        amplitude: float | Mapping[str, float] | None = None,
        up_to: float | None = None,
        points: int = 10,
        show_steps: bool = False,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        *,
        steps: bool | None = None,
    ) -> Result:
        """The free frequency against the amplitude (``vibcalc backbone``):
        ``amplitude`` one deviation at release (``0.5`` or ``{"theta": 0.5}``), else a table of ``points``
        amplitudes up to ``up_to``; ``show_steps`` (or ``steps``) the Lindstedt–Poincaré working.
        ``.backbone`` holds the first correction and the exact curve (analysis.backbone.Backbone); with
        several degrees of freedom the nonlinear normal modes (analysis.backbone.NormalModes, the amplitude
        ``{"x1": 0.5}``)."""
        from vibcalc import answers as core

        shown = _same_option("show_steps", show_steps, False, "steps", steps)
        given = dict(amplitude) if isinstance(amplitude, Mapping) else amplitude
        seconds = _seconds(timeout)
        return self._answer(
            "backbone",
            set,
            about,
            lambda p: core.backbone_curve(
                p, amplitude=given, up_to=up_to, points=points, show_steps=shown, timeout=seconds
            ),
        )

    def cycle(
        self,
        show_steps: bool = False,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        *,
        steps: bool | None = None,
    ) -> Result:
        """The limit cycle of a self-excited system with one degree of freedom (``vibcalc cycle``): ``.cycle``
        holds the amplitude, period, Floquet multipliers and stability found by shooting, and the averaging's
        first approximation (analysis.cycle.LimitCycle); ``show_steps`` (or ``steps``) the working."""
        from vibcalc import answers as core

        shown = _same_option("show_steps", show_steps, False, "steps", steps)
        seconds = _seconds(timeout)
        return self._answer(
            "cycle", set, about, lambda p: core.self_excited_oscillation(p, show_steps=shown, timeout=seconds)
        )


def _same_option(name: str, value: Any, default: Any, other: str, given: Any) -> Any:
    """One option under two names (the CLI's and the API's earlier one): whichever is given; both, if they agree."""
    if given is None or (value is not default and value == given):
        return value
    if value is not default:
        raise UsageError(f"{name}= and {other}= are one option: give one of them", code=codes.BAD_VALUE)
    return given


def _check_range(name: str, value: float, low: float, high: float, closed: bool = False) -> None:
    ok = isinstance(value, numbers.Real) and math.isfinite(value)
    ok = ok and ((low <= value <= high) if closed else (low < value < high))
    if not ok:
        bounds = (
            f"from {low:g} to {high:g}"
            if closed
            else f"above {low:g}" + ("" if high == math.inf else f" and below {high:g}")
        )
        raise UsageError(f"{name}: must be {bounds}, got {value!r}", code=codes.BAD_VALUE)


def _seconds(timeout: float) -> float:
    _check_range("timeout", timeout, 0, 86400.0 + 1e-9)
    return float(timeout)


def parse(text: str, name: str = "<string>") -> Problem:
    """A :class:`Problem` from the text of a problem file; ``name`` is used in messages.

    Raises ``ParseError``/``ModelError`` (with file:line:col) for a file that is not a model."""
    return Problem(text, name)


def load(path: str | os.PathLike[str]) -> Problem:
    """A :class:`Problem` from a problem file (UTF-8, at most 10 MB)."""
    from vibcalc.lang.reading import read_bounded

    name = os.fspath(path)
    try:
        with open(name, "rb") as handle:
            text = read_bounded(handle, name)
    except VibcalcError as exc:
        raise exc.with_source(Source(name, "")) from None
    except FileNotFoundError:
        raise ParseError("no such file", source=Source(name, ""), code=codes.CANNOT_OPEN) from None
    except IsADirectoryError:
        raise ParseError(
            "is a directory, not a problem file", source=Source(name, ""), code=codes.CANNOT_OPEN
        ) from None
    except OSError as exc:
        raise ParseError(exc.strerror or "cannot be read", source=Source(name, ""), code=codes.CANNOT_OPEN) from None
    return Problem(text, name)
