"""Check my answer: a student's natural frequencies (and T, V) against vibcalc's.

``vibcalc freq FILE --expect 'sqrt(k/(m + I_c/a^2))'`` compares each answer
with the modes: numerically at the file's values (when every symbol of the
answer has one) and at random values of the parameters (of the sign their
assumptions give), then symbolically (the difference simplified to 0 within
the run's deadline). An answer is

* **right** when it is proved equal to a mode's closed form, or — if sympy
  cannot decide within its share — agrees with it at every random point
  (said so: "not proved"), or, for a plain number (``--expect 14.14``), when
  it is vibcalc's frequency rounded to the digits written;
* **wrong** when it disagrees with every mode at some point;
* **not decided** otherwise (no closed form and no values to compare at).

``--expect-T`` and ``--expect-V`` compare the energies the same way (V up to
an additive constant, which leaves the equations of motion unchanged), and
the result names the first step — T, V, then the frequencies — where the
student's working and vibcalc's part. The answers are read by the problem
language (:mod:`vibcalc.lang.answer`), never by ``sympify``.

Why it is over 400 lines: it is one job, the verdicts of every kind of answer (a number, a formula
against a closed form, a formula against vibcalc's numbers at other values, T and V) and the random
points they share; the answers' reading is in :mod:`vibcalc.lang.answer`.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import UsageError, codes
from vibcalc.lang.answer import Answer, read_answer
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

SAMPLES = 6  # random points at which an answer and vibcalc's closed form must agree
AGREEMENT = 1e-9  # relative difference of two exact forms evaluated at the same point
NUMERIC_AGREEMENT = 1e-7  # an exact answer against vibcalc's float frequency (eigenvalues of M⁻¹K)
SEED = 20261213  # the random points are the same on every run: the verdict does not flicker

RIGHT, WRONG, UNDECIDED = "right", "wrong", "not decided"


@dataclass(frozen=True)
class FrequencyCheck:
    """One ``--expect`` answer against the modes."""

    answer: Answer
    mode: int | None  # the mode it equals, or the one it was shown against
    closed_form: Any  # vibcalc's ω of that mode (sympy) or None
    omega: float | None  # vibcalc's ω there [rad/s]
    value: float | None  # the answer at the file's values [rad/s]
    verdict: str  # right, wrong, not decided
    how: str  # how it was decided, in words
    matched_by: int | None = None  # it equals ``mode``, which this earlier answer (1-based) already matched


@dataclass(frozen=True)
class EnergyCheck:
    """``--expect-T`` or ``--expect-V`` against vibcalc's T or V in the generalized coordinates."""

    quantity: str  # T or V
    answer: Answer
    vibcalc: Any  # sympy, in q(t)
    verdict: str
    how: str


@dataclass(frozen=True)
class Expectation:
    """Every answer checked, the first step where the working parts, and the verdict."""

    frequencies: tuple[FrequencyCheck, ...]
    energies: tuple[EnergyCheck, ...]
    unanswered: tuple[int, ...]  # modes no answer was matched with
    first_difference: str  # "" when nothing differs
    passed: bool  # every answer right (exit 0)
    summary: str = field(default="")


# ---- numbers at random points ------------------------------------------------------------------


def _sample(symbol: sp.Symbol, rng: random.Random) -> sp.Rational:
    """A random exact value of the symbol's sign: log-uniform in [0.2, 5] for a positive one."""
    magnitude = sp.Rational(round(math.exp(rng.uniform(math.log(0.2), math.log(5.0))) * 10**6), 10**6)
    if symbol.is_negative:
        return -magnitude
    if symbol.is_positive or symbol.is_nonnegative:
        return magnitude
    return magnitude if rng.random() < 0.5 else -magnitude


def _number(expr, point: dict) -> complex | None:
    """``expr`` at ``point`` as a complex number, None where it is undefined or not a number."""
    try:
        value = complex(sp.N(expr.xreplace(point), 30))
    except (TypeError, ValueError, ZeroDivisionError):
        return None
    if not all(math.isfinite(part) for part in (value.real, value.imag)):
        return None
    return value


def _close(a: complex, b: complex, tolerance: float) -> bool:
    return abs(a - b) <= tolerance * max(abs(a), abs(b), 1e-300)


def _plain(expr, t: sp.Symbol) -> tuple[Any, list]:
    """``expr`` with every q(t), q̇(t) and t replaced by a plain symbol, and those symbols."""
    derivatives = sorted(expr.atoms(sp.Derivative), key=lambda d: -d.derivative_count)
    table: dict = {}
    for i, d in enumerate(derivatives):
        table[d] = sp.Dummy(f"v{i}", real=True)
    out = expr.xreplace(table)
    functions = out.atoms(sp.core.function.AppliedUndef)
    more = {f: sp.Dummy(f"q{i}", real=True) for i, f in enumerate(sorted(functions, key=str))}
    out = out.xreplace(more)
    moving = list(table.values()) + list(more.values())
    if out.has(t):
        time = sp.Dummy("t", real=True)
        out = out.xreplace({t: time})
        moving.append(time)
    return out, moving


def _agree_at_random(a, b, rng: random.Random, moving=(), constant_offset: bool = False) -> bool | None:
    """Whether ``a`` and ``b`` agree at random points (True/False), None with too few defined points.

    With ``constant_offset`` they may differ by a constant: a − b must be the
    same at every point that shares the parameters' values."""
    symbols = sorted((a.free_symbols | b.free_symbols) - set(moving), key=str)
    defined = 0
    for _ in range(SAMPLES):
        point = {s: _sample(s, rng) for s in symbols}
        if constant_offset:
            first = {v: sp.Rational(rng.randint(-900, 900), 1000) for v in moving}
            second = {v: sp.Rational(rng.randint(-900, 900), 1000) for v in moving}
            d1 = _number(a - b, {**point, **first})
            d2 = _number(a - b, {**point, **second})
            scale = [_number(a, {**point, **first}), _number(b, {**point, **first})]
            if d1 is None or d2 is None or None in scale:
                continue
            defined += 1
            size = max(abs(s) for s in scale if s is not None)
            if abs(d1 - d2) > AGREEMENT * max(size, 1e-300) and abs(d1 - d2) > 1e-12:
                return False
            continue
        point.update({v: sp.Rational(rng.randint(-900, 900), 1000) for v in moving})
        x, y = _number(a, point), _number(b, point)
        if x is None or y is None:
            continue
        defined += 1
        if not _close(x, y, AGREEMENT) and abs(x - y) > 1e-12:
            return False
    return True if defined >= SAMPLES // 2 else None


def _simplify(deadline: Deadline, expr: Any) -> Any:
    """``sympy.simplify(expr)`` as an outcome, when ``expr`` is within the simplify limit (else not tried)."""
    return deadline.attempt_within(sp.count_ops(expr), deadline.limits.simplify_ops, sp.simplify, expr)


def _proved_equal(a, b, deadline: Deadline) -> bool:
    """sympy shows a − b = 0 by one simplification within its limit."""
    difference = a - b
    if difference == 0:
        return True
    result, ok = _simplify(deadline, difference)
    if ok and result == 0:
        return True
    # √ of a positive expression: compare the squares (both are ω ≥ 0)
    result, ok = _simplify(deadline, a**2 - b**2)
    return bool(ok and result == 0 and (a.is_nonnegative and b.is_nonnegative))


# ---- frequencies -------------------------------------------------------------------------------


def _omega_closed_form(mode) -> Any:
    """ω of a mode in closed form, or None: an unstable mode's is i·σ (ω² = −σ²), the ω an answer is."""
    sigma = getattr(mode, "growth_rate_closed_form", None)  # a member's modes have none
    return sp.Mul(sp.I, sigma, evaluate=False) if mode.kind == "unstable" and sigma is not None else mode.closed_form


def _against_mode(
    answer: Answer,
    mode,
    values: dict,
    deadline: Deadline,
    rng: random.Random,
    error: float = 0.0,
    numbers_at: NumbersAt | None = None,
) -> tuple[str, str]:
    """(verdict, how) of one answer against one mode; ``error``: how far vibcalc's ω may be from the
    true one (a finite-element mode's estimate; 0 for an exact one); ``numbers_at``: vibcalc's ω of every
    mode at other values of the parameters (:func:`numbers_at`), for a mode without a closed form."""
    expr = answer.expr
    value = _number(expr, values) if not (expr.free_symbols - set(values)) else None
    omega = mode.omega
    if answer.half_unit is not None:  # a number as written: vibcalc's ω rounded to its digits
        if omega is None:
            return UNDECIDED, "vibcalc has no number for this mode (give the parameters values)"
        off, half = abs(float(expr) - omega), answer.half_unit * (1 + 1e-9)
        if error and half - error < off <= half + error:  # the true ω may round either way
            return UNDECIDED, (
                f"agrees within the discretisation bound (ω = {omega:.10g} ± {error:.2g}, finite elements); "
                f"the limit may or may not round to {answer.text}"
            )
        if off <= half:
            return RIGHT, f"ω = {omega:.10g} rounds to {answer.text}" + (f" (± {error:.2g})" if error else "")
        return WRONG, f"ω = {omega:.10g}, which does not round to {answer.text}"
    if error and value is not None and omega is not None:  # a finite-element ω has no closed form
        if abs(value.imag) > NUMERIC_AGREEMENT * abs(value) or abs(value.real - omega) > error + 1e-7 * omega:
            return WRONG, f"at the file's values it is {_shown(value)}, vibcalc's ω = {omega:.10g} ± {error:.2g}"
        if not expr.free_symbols:  # a number: the file's values are all there is to compare at
            return RIGHT, f"equal at the file's values within the finite elements' error ({omega:.10g} ± {error:.2g})"
        return _against_numbers(expr, numbers_at, values, rng)  # one point proves nothing: at others too
    if value is not None and omega is not None and mode.kind != "unstable":
        if abs(value.imag) > NUMERIC_AGREEMENT * abs(value) or not _close(value.real, omega, NUMERIC_AGREEMENT):
            return WRONG, f"at the file's values it is {_shown(value)}, vibcalc's ω = {omega:.10g}"
    closed = _omega_closed_form(mode)
    if not expr.free_symbols:  # an exact number (sqrt(200)): only vibcalc's number can be compared with it
        if value is not None and omega is not None and mode.kind != "unstable":
            return RIGHT, f"equal to vibcalc's ω = {omega:.10g}"
        if closed is not None and not closed.free_symbols:
            agree = _agree_at_random(expr, closed, rng)
            return (RIGHT, "equal to vibcalc's closed form") if agree else (WRONG, "differs from vibcalc's closed form")
        return UNDECIDED, "a number cannot be compared with a closed form whose parameters have no values"
    if closed is None:
        if value is not None and omega is not None:  # one point proves nothing: vibcalc's numbers at others
            return _against_numbers(expr, numbers_at, values, rng)
        return UNDECIDED, "vibcalc has no closed form for this mode and there are no values to compare at"
    agree = _agree_at_random(expr, closed, rng)
    if agree is False:
        return WRONG, "differs from vibcalc's closed form at random values of the parameters"
    if _proved_equal(expr, closed, deadline):
        return RIGHT, "equal: the difference simplifies to 0"
    if agree:
        return RIGHT, f"equal at {SAMPLES} random points (not proved: simplification did not finish)"
    return UNDECIDED, "neither the simplification nor the random points decided it"


def _near(symbol: sp.Symbol, values: dict, rng: random.Random) -> sp.Rational:
    """A random exact value within a factor 1.25 of the file's (where it has a nonzero one: a formula that holds
    only on part of the parameters' range, such as a sleeping top's, is defined there), else :func:`_sample`."""
    value = values.get(symbol)
    if value is None or not getattr(value, "is_Rational", False) or value == 0:
        return _sample(symbol, rng)
    factor = sp.Rational(round(math.exp(rng.uniform(math.log(0.8), math.log(1.25))) * 10**6), 10**6)
    return value * factor


def _against_numbers(expr, numbers_at, values: dict, rng: random.Random) -> tuple[str, str]:
    """(verdict, how) of an answer that equals a mode's ω at the file's values, where vibcalc has no closed
    form: at random values of the parameters near the file's it must equal one of vibcalc's numeric ω there
    too (a formula off by m/2 agrees wherever m = 2, and nowhere else); two analytic functions that agree on
    an open set agree on the whole of its connected domain."""
    if numbers_at is None:
        return UNDECIDED, (
            "equal at the file's values only: vibcalc has no closed form, and its numbers are for these values "
            "alone (an equilibrium found in numbers, or no parameters), so a formula cannot be checked elsewhere"
        )
    symbols = sorted(expr.free_symbols | numbers_at.symbols, key=str)
    defined = 0
    for _ in range(numbers_at.samples):
        point = {s: _near(s, values, rng) for s in symbols}
        value, omegas = _number(expr, point), numbers_at.at(point)
        if value is None or omegas is None or abs(value.imag) > NUMERIC_AGREEMENT * abs(value):
            continue  # undefined there, or not an oscillation there
        defined += 1
        if not any(abs(value.real - w) <= e + NUMERIC_AGREEMENT * max(abs(value.real), w) for w, e in omegas):
            at = ", ".join(f"{s} = {float(v):.6g}" for s, v in point.items())
            shown = ", ".join(f"{w:.10g}" + (f" ± {e:.2g}" if e else "") for w, e in omegas) or "none"
            return WRONG, f"equal at the file's values, but at {at} it is {_shown(value)}; vibcalc's ω there: {shown}"
    if defined >= (numbers_at.samples + 1) // 2:
        return RIGHT, (
            f"equal to vibcalc's numbers at the file's values and at {defined} random values of the parameters "
            "(not proved: vibcalc has no closed form)"
        )
    return UNDECIDED, "equal at the file's values, but undefined at most random values of the parameters"


@dataclass(frozen=True)
class NumbersAt:
    """vibcalc's ω of every mode at other values of the parameters: ``at(point)`` gives each mode's
    (ω, how far it may be from the true ω), None where vibcalc has no answer there; ``symbols``: the
    parameters it needs; ``samples``: at how many random points an answer is compared (each costs a solve)."""

    symbols: frozenset
    at: Callable[[dict], list[tuple[float, float]] | None]
    samples: int = SAMPLES


def numbers_at(analysis: Analysis) -> NumbersAt | None:
    """vibcalc's numeric ω of every mode at other values of the parameters — the linearization in symbols
    with those values, solved again — or None where the linearization holds the file's numbers (an
    equilibrium found numerically or from a start, any number in the matrices) or no parameter at all."""
    from vibcalc.analysis import support as su
    from vibcalc.errors import VibcalcError

    try:
        if analysis.search.chosen.how not in ("symbolic", "steady"):  # found at the file's values: valid there only
            return None
        lin = analysis.reduced
    except VibcalcError:
        return None
    matrices = (lin.mass_matrix, lin.stiffness_matrix, lin.damping_matrix, lin.gyroscopic_matrix)
    symbols = set().union(*(X.free_symbols for X in matrices))
    if not symbols or not symbols <= set(analysis.problem.values) or any(X.has(sp.Float) for X in matrices):
        return None

    def at(point: dict) -> list[tuple[float, float]] | None:
        import numpy as np

        from vibcalc.analysis.modal.modes import modal_analysis

        try:
            M, K, C, G = (su.to_numpy(X, point) for X in matrices)
            if not all(np.all(np.isfinite(X)) for X in (M, K, C, G)):
                return None
            found = modal_analysis(M, K, C + G if lin.damped else None)
        except (VibcalcError, ValueError, TypeError, ZeroDivisionError, np.linalg.LinAlgError):
            return None
        return [(md.omega, 0.0) for md in found if md.omega]

    return NumbersAt(frozenset(symbols), at)


def _shown(value: complex) -> str:
    return f"{value.real:.10g}" if value.imag == 0 else f"{value.real:.6g}{value.imag:+.6g}i"


def _taken_match(
    answer: Answer, modes, taken: dict, values: dict, deadline: Deadline, rng: random.Random, errors, numbers=None
):
    """(mode, how) of the first mode an earlier answer already matched that this one is right against too,
    else None."""
    for mode in modes:
        if mode.index in taken:
            verdict, how = _against_mode(answer, mode, values, deadline, rng, errors.get(mode.index, 0.0), numbers)
            if verdict == RIGHT:
                return mode, how
    return None


def _frequencies(
    modes, values: dict, answers: list[Answer], deadline: Deadline, rng: random.Random, errors=None, numbers=None
):
    errors = errors or {}
    taken: dict[int, int] = {}  # mode index → the answer (1-based) that matched it
    checks = []
    for position, answer in enumerate(answers):
        found: tuple[Any, str, str] | None = None
        tried: list[tuple[Any, str, str]] = []
        for mode in modes:
            if mode.index in taken:
                continue
            verdict, how = _against_mode(answer, mode, values, deadline, rng, errors.get(mode.index, 0.0), numbers)
            tried.append((mode, verdict, how))
            if verdict == RIGHT:
                found = (mode, verdict, how)
                break
        matched_by = None
        if found is None:
            undecided = [t for t in tried if t[1] == UNDECIDED]
            same_place = [t for t in tried if t[0].index == position + 1]
            # a mode it equals at the file's values but not elsewhere says the most
            here = [t for t in tried if t[1] == WRONG and t[2].startswith("equal at the file's values, but")]
            found = undecided[0] if undecided else (here or same_place or tried or [(None, WRONG, "")])[0]
            rest = "the other modes" if taken else "the modes"
            if found[0] is not None and found[1] == WRONG and len(tried) > 1:
                found = (found[0], WRONG, f"equals none of {rest}; against mode {found[0].index}: {found[2]}")
            if found[1] == WRONG:  # the truth about an answer that repeats a mode already matched
                again = _taken_match(answer, modes, taken, values, deadline, rng, errors, numbers)
                if again is not None:
                    mode_taken, how_taken = again
                    matched_by = taken[mode_taken.index]
                    others = f"; {found[2]}" if found[0] is not None else ""
                    found = (
                        mode_taken,
                        WRONG,
                        f"it matches mode {mode_taken.index} ({how_taken}), which answer {matched_by} already "
                        f"matched: one answer a mode{others}",
                    )
        mode, verdict, how = found
        if mode is None:
            how = "the problem has no mode left to compare with"
        elif verdict == RIGHT:
            taken[mode.index] = position + 1
        value = None
        if not (answer.expr.free_symbols - set(values)):
            number = _number(answer.expr, values)
            value = None if number is None or number.imag != 0 else number.real
        checks.append(
            FrequencyCheck(
                answer,
                None if mode is None else mode.index,
                None if mode is None else _omega_closed_form(mode),
                None if mode is None else mode.omega,
                value,
                verdict,
                how,
                matched_by,
            )
        )
    shown = {c.mode for c in checks}
    return checks, tuple(md.index for md in modes if md.index not in taken and md.index not in shown)


# ---- energies ----------------------------------------------------------------------------------


def _energy(analysis: Analysis, answer: Answer, deadline: Deadline, rng: random.Random) -> EnergyCheck:
    mech = analysis.mech
    quantity = "T" if answer.option == "--expect-T" else "V"
    energies = mech.energies
    vibcalc = energies.kinetic_energy if quantity == "T" else energies.potential_energy
    if mech.reduction.implicit:
        how = (
            "not compared: coordinates tied by an implicit constraint (kept with a multiplier) can be written many ways"
        )
        return EnergyCheck(quantity, answer, vibcalc, UNDECIDED, how)
    student = mech.substitute(answer.expr)
    # one table of plain symbols for both, so that q(t) and q̇(t) are the same symbols in each
    both, moving = _plain(sp.Tuple(student, vibcalc), mech.t)
    a, b = both.args
    offset = quantity == "V"
    agree = _agree_at_random(a, b, rng, moving, constant_offset=offset)
    if agree is False:
        return EnergyCheck(quantity, answer, vibcalc, WRONG, "differs from vibcalc's at random values")
    difference, ok = _simplify(deadline, a - b)
    if ok and difference == 0:
        return EnergyCheck(quantity, answer, vibcalc, RIGHT, "equal: the difference simplifies to 0")
    if ok and offset and not (difference.free_symbols & set(moving)):
        how = f"equal up to the constant {sp.sstr(difference)}, which does not change the equations of motion"
        return EnergyCheck(quantity, answer, vibcalc, RIGHT, how)
    if agree:
        return EnergyCheck(
            quantity,
            answer,
            vibcalc,
            RIGHT,
            f"equal at {SAMPLES} random points (not proved: simplification did not finish)",
        )
    return EnergyCheck(
        quantity, answer, vibcalc, UNDECIDED, "neither the simplification nor the random points decided it"
    )


# ---- the whole check ---------------------------------------------------------------------------

STEP_NAMES = {"T": "the kinetic energy T", "V": "the potential energy V"}


def check_answers(analysis: Analysis, answers: list[Answer], deadline: Deadline) -> Expectation:
    """Each answer against vibcalc's results, and the first step where they part."""
    rng = random.Random(SEED)
    energy_answers = sorted((a for a in answers if a.option != "--expect"), key=lambda a: a.option != "--expect-T")
    energies = tuple(_energy(analysis, a, deadline, rng) for a in energy_answers)
    frequency_answers = [a for a in answers if a.option == "--expect"]
    frequencies, unanswered = (
        _frequencies(
            analysis.modes, analysis.problem.values, frequency_answers, deadline, rng, numbers=numbers_at(analysis)
        )
        if frequency_answers
        else ([], ())
    )
    return _expectation(energies, frequencies, unanswered)


def check_member_answers(
    modes, values: dict, answers: list[Answer], errors: dict, deadline: Deadline, numbers: NumbersAt | None = None
) -> Expectation:
    """``--expect`` frequencies against a continuous member's ``modes``; ``errors``: mode index → the
    finite elements' error estimate (a number within it either way is not decided); ``numbers``: the
    member's ω at other values of the parameters, where a formula must agree too."""
    rng = random.Random(SEED)
    frequencies, unanswered = _frequencies(modes, values, answers, deadline, rng, errors, numbers)
    return _expectation((), frequencies, unanswered)


def _expectation(energies, frequencies, unanswered) -> Expectation:
    first = ""
    for e in energies:
        if e.verdict != RIGHT:
            first = STEP_NAMES[e.quantity]
            break
    if not first and any(f.verdict != RIGHT for f in frequencies):
        first = "the natural frequencies"
    verdicts = [c.verdict for c in (*energies, *frequencies)]
    passed = bool(verdicts) and all(v == RIGHT for v in verdicts)
    summary = _summary(energies, frequencies, first, passed)
    return Expectation(tuple(frequencies), energies, unanswered if frequencies else (), first, passed, summary)


def _summary(energies, frequencies, first: str, passed: bool) -> str:
    if passed:
        return "every answer agrees with vibcalc's"
    undecided = [c for c in (*energies, *frequencies) if c.verdict == UNDECIDED]
    wrong = [c for c in (*energies, *frequencies) if c.verdict == WRONG]
    if not wrong and undecided:
        return "some answers could not be decided (see the table)"
    right_energies = [e.quantity for e in energies if e.verdict == RIGHT]
    if first == "the natural frequencies" and len(right_energies) == 2:
        return (
            "T and V agree with vibcalc's; the difference comes after them: in Lagrange's equations, "
            "the equilibrium or the linearization"
        )
    return f"the first step that differs from vibcalc's: {first}"


def read_answers(problem: m.Problem, expect=(), expect_t=None, expect_v=None) -> list[Answer]:
    """The answers of ``--expect`` (repeatable: one a mode, any order), ``--expect-T``, ``--expect-V``."""
    answers = [read_answer(problem, "--expect", text) for text in expect]
    if expect_t is not None:
        answers.append(read_answer(problem, "--expect-T", expect_t))
    if expect_v is not None:
        answers.append(read_answer(problem, "--expect-V", expect_v))
    if not answers:
        raise UsageError("nothing to check", hint="give --expect, --expect-T or --expect-V", code=codes.USAGE)
    return answers
