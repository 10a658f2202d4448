"""The Python API: the commands of the CLI as functions and result objects.

>>> import vibcalc
>>> p = vibcalc.parse("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x", name="spring")
>>> p.freq().frequencies
(2.0,)

A :class:`Problem` keeps the text of a problem file; every command builds it
afresh with the values given (``set=``, ``about=``) and runs as one run with
its own deadline (``timeout`` seconds), so a problem can be analysed from any
thread and with many sets of values. Results are frozen dataclasses; their
``to_dict()`` is exactly the CLI's JSON object (docs/json.md). In a notebook
they show as HTML tables, and the working as LaTeX.

Errors are :class:`~vibcalc.errors.VibcalcError` (or its subclasses
``ParseError``, ``ModelError``, ``PhysicsError``, ``UsageError``), each naming
the problem's file and carrying a stable ``code``.

Why it is over 400 lines: it is the whole public Python surface in one place
(what ``import vibcalc`` offers), and a fifth of it is the notebook view of
the results (``_repr_html_``, ``_repr_latex_``), which belongs to the result
objects it draws.
"""

from __future__ import annotations

import html
import math
import numbers
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from vibcalc.errors import ParseError, Source, UsageError, VibcalcError
from vibcalc.runtime.deadline import DEFAULT_SECONDS

__all__ = ["Problem", "Result", "Mode", "Matrices", "load", "parse"]

Values = Mapping[str, "str | int | float"]
UNITS = ("rad/s", "hz", "rpm")


def _value_text(option: str, name: str, value: object) -> str:
    """A value handed to ``set=``/``about=`` as the problem language's text (parsed by the language, never eval'd)."""
    if isinstance(value, bool) or not isinstance(value, str | numbers.Real):
        raise UsageError(
            f"{option}[{name!r}]: expected a number or a string of the problem language, got {type(value).__name__}",
            code="E403",
        )
    if isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return str(int(value))
    number = float(value)
    if not math.isfinite(number):
        raise UsageError(f"{option}[{name!r}]: must be a finite number, got {number}", code="E403")
    return repr(number)


def _texts(option: str, values: Values | None) -> dict[str, str]:
    return {str(name): _value_text(option, str(name), value) for name, value in (values or {}).items()}


@dataclass(frozen=True)
class Mode:
    """One mode of vibration: ω in rad/s, f in Hz, ζ, and the shape (largest component 1)."""

    index: int
    kind: str  # oscillatory, rigid-body, unstable, overdamped
    omega_rad_s: float | None
    f_hz: float | None
    period_s: float | None
    zeta: float | None
    omega_d_rad_s: float | None
    growth_rate_per_s: float | None
    shape: tuple[float, ...] | None
    shape_mass_normalised: tuple[float, ...] | None
    closed_form: Any = None  # sympy expression of ω, or None
    omega_squared: Any = None  # sympy expression of ω², or None


@dataclass(frozen=True)
class Matrices:
    """M, C, G, K of the linearised equations about the equilibrium, as sympy matrices,
    over ``coordinates``; :meth:`arrays` gives them as numpy arrays."""

    coordinates: tuple[str, ...]
    mass: Any
    stiffness: Any
    damping: Any
    gyroscopic: Any
    _values: Mapping[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def arrays(self) -> dict[str, Any]:
        """``{"mass": ndarray, ...}``: the matrices in numbers (a matrix that needs a
        parameter without a value is None). The numbers are the JSON output's."""
        import numpy as np

        return {
            name: None if entry is None or entry["value"] is None else np.array(entry["value"], dtype=float)
            for name, entry in self._values.items()
        }


@dataclass(frozen=True)
class Result:
    """What one command found. ``to_dict()`` is the CLI's JSON object for it."""

    command: str
    file: str
    title: str
    coordinates: tuple[str, ...]
    generalized_coordinates: tuple[str, ...]
    dof: int
    parameters: Mapping[str, Any]  # name -> sympy value or None
    modes: tuple[Mode, ...] = ()
    matrices: Matrices | None = None
    equations: tuple = ()  # sympy Eq in q(t) (derive)
    passed: bool | None = None  # verify: did every mode agree with the simulation?
    response: Any = None  # response: analysis.response.Response (omega, amplitude, phase, peaks, forcing...)
    sweep: Any = None  # sweep: analysis.sweep.SweepResult (grid, omega, zeta, growth, stable, crossings...)
    time_response: Any = None  # simulate: time_response.TimeResponse (times, positions, velocities, energy...)
    notes: tuple[str, ...] = ()
    warnings: tuple[VibcalcError, ...] = ()
    report: Any = field(default=None, repr=False, compare=False)
    mode_selection: tuple[int, int] | None = None  # modes=N: (N, how many modes there are in all)

    @property
    def frequencies(self) -> tuple[float | None, ...]:
        """ω of each mode in rad/s (None where a mode has no frequency)."""
        return tuple(mode.omega_rad_s for mode in self.modes)

    @property
    def frequencies_hz(self) -> tuple[float | None, ...]:
        """f = ω/2π of each mode in Hz."""
        return tuple(mode.f_hz for mode in self.modes)

    def to_dict(self, unit: str = "rad/s") -> dict:
        """The JSON object of this result (schema in docs/json.md); ``unit`` is ``--unit``'s."""
        from vibcalc.render import RenderOptions
        from vibcalc.render.json import report_dict

        if unit not in UNITS:
            raise UsageError(f"unit: expected one of {', '.join(UNITS)}, got {unit!r}", code="E403")
        return report_dict(self.report, RenderOptions(unit=unit))

    # ---- notebook display --------------------------------------------------------------

    def _repr_html_(self) -> str:
        return _html(self.to_dict())

    def _repr_latex_(self) -> str | None:
        return _latex(self.to_dict())


def _number(value: float | None) -> str:
    return "–" if value is None else f"{value:.6g}"


def _html(data: dict) -> str:
    """An HTML summary: the problem, the modes, the matrices (for notebooks)."""
    e = html.escape
    parts = [
        f"<div class='vibcalc'><p><b>{e(data['title'])}</b> ({e(data['file'])}, {e(data['command'])}): "
        f"{data['dof']} degree{'s' if data['dof'] != 1 else ''} of freedom in "
        f"{e(', '.join(data['generalized_coordinates']) or '–')}</p>"
    ]
    if data.get("modes"):
        rows = "".join(
            f"<tr><td>{m['index']}</td><td>{e(m['kind'])}</td><td>{_number(m['omega_rad_s'])}</td>"
            f"<td>{_number(m['f_hz'])}</td><td>{_number(m['zeta'])}</td>"
            f"<td>{_inline(m['closed_form'])}</td></tr>"
            for m in data["modes"]
        )
        parts.append(
            "<table><thead><tr><th>mode</th><th>kind</th><th>ω [rad/s]</th><th>f [Hz]</th><th>ζ</th>"
            f"<th>closed form</th></tr></thead><tbody>{rows}</tbody></table>"
        )
    verification = data.get("verification")
    if verification:
        rows = "".join(
            f"<tr><td>{c['index']}</td><td>{e(c['quantity'])}</td><td>{_number(c['predicted'])}</td>"
            f"<td>{_number(c['simulated'])}</td><td>{_number(c['relative_error'])}</td>"
            f"<td>{'–' if c['passed'] is None else ('yes' if c['passed'] else 'NO')}</td></tr>"
            for c in verification["modes"]
        )
        parts.append(
            "<table><thead><tr><th>mode</th><th>quantity</th><th>predicted</th><th>simulated</th>"
            f"<th>relative error</th><th>passed</th></tr></thead><tbody>{rows}</tbody></table>"
        )
    for warning in data["warnings"]:
        parts.append(f"<p>warning: {e(warning['message'])}</p>")
    parts.append("</div>")
    return "".join(parts)


def _inline(expression: dict | None) -> str:
    return "" if expression is None else "\\(" + html.escape(expression["latex"]) + "\\)"


def _latex(data: dict) -> str | None:
    """The equations, matrices and working as display math (for notebooks)."""
    lines: list[str] = []
    for equation in data.get("equations", []):
        lines.append(equation["latex"])
    matrices = data.get("matrices")
    if matrices:
        for name, symbol in (("mass", "M"), ("damping", "C"), ("gyroscopic", "G"), ("stiffness", "K")):
            lines.append(f"{symbol} = {matrices[name]['latex']}")
    for mode in data.get("modes", []):
        if mode["closed_form"]:
            lines.append(f"\\omega_{{{mode['index']}}} = {mode['closed_form']['latex']}")

    def formulas(formula) -> list[str]:
        if isinstance(formula, list):
            return [line for item in formula for line in formulas(item)]
        label = formula.get("label_latex")
        return [f"{label} = {formula['latex']}" if label else formula["latex"]]

    for step in data.get("steps", []):
        lines.append(f"\\text{{{_latex_text(step['title'])}}}")
        lines.extend(formulas(step["formula"]))
    if not lines:
        return None
    return "$$\\begin{aligned}" + " \\\\ ".join(f"& {line}" for line in lines) + "\\end{aligned}$$"


def _latex_text(text: str) -> str:
    specials = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&", "#": r"\#", "_": r"\_"}
    specials |= {"%": r"\%", "^": r"\^{}", "~": r"\~{}"}
    return "".join(specials.get(char, char) for char in text)


def _mode(mode) -> Mode:
    return Mode(
        index=mode.index,
        kind=mode.kind,
        omega_rad_s=_finite(mode.omega),
        f_hz=_finite(mode.frequency_hz),
        period_s=_finite(mode.period),
        zeta=_finite(mode.zeta),
        omega_d_rad_s=_finite(mode.omega_d),
        growth_rate_per_s=_finite(mode.growth_rate),
        shape=None if mode.shape is None else tuple(float(x) for x in mode.shape),
        shape_mass_normalised=None
        if mode.shape_mass_normalised is None
        else tuple(float(x) for x in mode.shape_mass_normalised),
        closed_form=mode.closed_form,
        omega_squared=mode.omega_squared,
    )


def _finite(value) -> float | None:
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None


def _result(report) -> Result:
    matrices = None
    if report.mass_matrix is not None:
        from vibcalc.render import RenderOptions
        from vibcalc.render.json import report_dict

        numbers_ = report_dict(report, RenderOptions())["matrices"]
        matrices = Matrices(
            coordinates=tuple(report.matrix_coordinates),
            mass=report.mass_matrix,
            stiffness=report.stiffness_matrix,
            damping=report.damping_matrix,
            gyroscopic=report.gyroscopic_matrix,
            _values={name: numbers_[name] for name in ("mass", "stiffness", "damping", "gyroscopic")},
        )
    return Result(
        command=report.command,
        file=report.file,
        title=report.title,
        coordinates=tuple(report.coordinates),
        generalized_coordinates=tuple(report.generalized),
        dof=report.dof,
        parameters=dict(report.parameters),
        modes=tuple(_mode(mode) for mode in report.modes),
        matrices=matrices,
        equations=tuple(report.equations),
        passed=report.passed,
        response=report.response,
        sweep=report.sweep,
        time_response=report.time_response,
        notes=tuple(report.notes),
        warnings=tuple(report.warnings),
        report=report,
        mode_selection=getattr(report, "mode_selection", None),
    )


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
                exc.code = "E300"
            raise exc.with_source(Source(self.name, self.text)) from None

    def _report(self, command: str, values: Values | None, about: Values | None, run: Callable[[Any], Any]) -> Result:
        problem = self._problem if values is None and about is None else self._build(values, about)
        return _result(self._run(lambda: run(problem)))

    def check(self, set: Values | None = None, timeout: float = DEFAULT_SECONDS) -> Result:
        """Validate the problem and summarise it: coordinates, parameters, degrees of freedom."""
        from vibcalc import report as core

        return self._report("check", set, None, lambda p: core.check(p, timeout=_seconds(timeout)))

    def freq(
        self,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        modes: int | None = None,
    ) -> Result:
        """The equilibrium, M/C/G/K there and the natural frequencies (``vibcalc freq``); ``modes=N``:
        only the N lowest modes (``--modes N``: growing ones first, then by frequency)."""
        from vibcalc import report as core

        count = core.check_mode_count(modes)
        return self._report("freq", set, about, lambda p: core.frequencies(p, timeout=_seconds(timeout), modes=count))

    def modes(
        self,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
        modes: int | None = None,
    ) -> Result:
        """Like :meth:`freq`, for the mode shapes (``vibcalc modes``)."""
        from vibcalc import report as core

        count = core.check_mode_count(modes)
        return self._report("modes", set, about, lambda p: core.mode_shapes(p, timeout=_seconds(timeout), modes=count))

    def derive(
        self,
        steps: bool = False,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
    ) -> Result:
        """Lagrange's equations; with ``steps`` the whole working (``vibcalc derive --show-steps``)."""
        from vibcalc import report as core

        return self._report(
            "derive", set, about, lambda p: core.derivation(p, show_steps=steps, timeout=_seconds(timeout))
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
        from vibcalc.verify import verification

        _check_range("amplitude", amplitude, 0, math.inf)
        _check_range("periods", periods, 2.0, 200.0, closed=True)
        _check_range("tolerance", tolerance, 0, 1)
        return self._report(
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
        points: int = 400,
        set: Values | None = None,
        about: Values | None = None,
        timeout: float = DEFAULT_SECONDS,
    ) -> Result:
        """The steady state under the file's harmonic excitation, swept over its frequency (``vibcalc
        response``): ``start``/``stop`` are ``--from``/``--to`` in rad/s (default: a decade around the natural
        frequencies), ``points`` log-spaced frequencies (10 to 100000); ``.response`` holds the curves."""
        from vibcalc import report as core

        for name, value in (("start", start), ("stop", stop)):
            if value is not None:
                _check_range(name, value, 0, math.inf)
        if start is not None and stop is not None and start >= stop:
            raise UsageError(f"start {start:g} must be below stop {stop:g}", code="E403")
        if isinstance(points, bool) or not isinstance(points, numbers.Integral) or not 10 <= points <= 100_000:
            raise UsageError(f"points: must be a whole number from 10 to 100000, got {points!r}", code="E403")
        return self._report(
            "response",
            set,
            about,
            lambda p: core.forced_response(p, start=start, stop=stop, points=int(points), timeout=_seconds(timeout)),
        )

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
        from vibcalc import report as core
        from vibcalc.analysis.sweep import check_grid, load_swept, parse_axis

        if not ranges or not all(isinstance(text, str) for text in ranges):
            raise UsageError('sweep: give one or two ranges as text, like "k=100:1000:50"', code="E403")
        if not all(isinstance(n, numbers.Integral) and not isinstance(n, bool) and 1 <= n <= 100 for n in orders):
            raise UsageError(f"orders: each a whole number from 1 to 100, got {orders!r}", code="E403")
        if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, numbers.Integral) or jobs < 1):
            raise UsageError(f"jobs: must be a whole number from 1, got {jobs!r}", code="E403")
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

        return _result(self._run(run))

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
        """The full nonlinear equations integrated from a start, with the file's forces (``vibcalc simulate``).

        ``until`` and ``every`` in s (defaults: 20 periods of the slowest mode, about 200 rows);
        ``initial`` like ``--initial``: ``{"theta1": 0.2, "theta1'": 0}`` (a coordinate, or with ' its
        velocity; numbers); without it the equilibrium displaced along the first mode by ``amplitude``.
        ``.time_response`` holds the table and the energy drift."""
        from vibcalc.time_response import time_response

        if until is not None:
            _check_range("until", until, 0, math.inf)
            if until > 1e6:  # the CLI's bound on the simulated time
                raise UsageError(f"until: must be at most 1e+06 s, got {until!r}", code="E403")
        if every is not None:
            _check_range("every", every, 0, math.inf)
        _check_range("amplitude", amplitude, 0, math.inf)
        starts = tuple(f"{name}={_value_text('initial', str(name), value)}" for name, value in (initial or {}).items())
        seconds = _seconds(timeout)
        return self._report(
            "simulate",
            set,
            about,
            lambda p: time_response(p, until=until, every=every, initial=starts, amplitude=amplitude, timeout=seconds),
        )


def _check_range(name: str, value: float, low: float, high: float, closed: bool = False) -> None:
    ok = isinstance(value, numbers.Real) and math.isfinite(value)
    ok = ok and ((low <= value <= high) if closed else (low < value < high))
    if not ok:
        bounds = (
            f"from {low:g} to {high:g}"
            if closed
            else f"above {low:g}" + ("" if high == math.inf else f" and below {high:g}")
        )
        raise UsageError(f"{name}: must be {bounds}, got {value!r}", code="E403")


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
        raise ParseError("no such file", source=Source(name, ""), code="E109") from None
    except IsADirectoryError:
        raise ParseError("is a directory, not a problem file", source=Source(name, ""), code="E109") from None
    except OSError as exc:
        raise ParseError(exc.strerror or "cannot be read", source=Source(name, ""), code="E109") from None
    return Problem(text, name)
