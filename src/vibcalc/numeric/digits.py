"""A number with the digits its error bound supports, and the ``-q`` line of a frequency: plain Python, no
sympy and no numpy, so that every route (the general one and the numeric one, :mod:`vibcalc.numeric.freq`)
prints a frequency by the same rule. The document's tables, the renderers and ``-q`` import these.

>>> quiet_number(_Mode("oscillatory", 2.0, 1e-15), "rad/s")
'2.00000000000'
"""

from __future__ import annotations

import math
from typing import Any


class Shown(float):
    """A table's number rounded to the significant digits its error bound supports, so every renderer
    prints all of them, trailing zeros too: 15.68317000 says ten digits are right, 15.68317 only seven.
    A float otherwise (JSON writes the value).

    >>> x = Shown(15.68317, 10)
    >>> (x + 0, x.digits)
    (15.68317, 10)
    """

    digits: int

    def __new__(cls, value: float, digits: int) -> Shown:
        self = super().__new__(cls, value)
        self.digits = digits
        return self

    def __reduce__(self) -> tuple[Any, ...]:  # pickled across processes (runtime.parallel) with its digits
        return (Shown, (float(self), self.digits))


def shown_digits(omega: float, error: float, most: int = 10) -> int:
    """The significant digits of ω that its error bound supports: the last one's unit at least ten
    times the error (at most ``most``: 10, the tables' digits; -q's 12), and fewer while ω ± error round apart there (a
    value near a rounding boundary: the limit could round either way).

    >>> shown_digits(7.4469784952, 2.0e-9)
    8
    >>> shown_digits(269.3500884, 0.004)  # 269.4, but the limit may be 269.348: only 269 is sure
    3
    """
    if error <= 0 or omega <= 0:
        return most
    unit = 10 ** math.ceil(math.log10(10 * error))
    digits = max(1, min(most, math.floor(math.log10(omega)) - round(math.log10(unit)) + 1))
    while digits > 1 and f"{omega - error:.{digits}g}" != f"{omega + error:.{digits}g}":
        digits -= 1
    return digits


def rounded(value, error: float, most: int = 10):
    """``value`` rounded to the digits its error bound supports (:func:`shown_digits`), None (unknown: "-")
    where not even its first digit is; anything but a nonzero finite float as it is.

    The number is :class:`Shown`: it carries its digits, and the tables print all of them.

    >>> rounded(1.23456789, 1e-6), rounded(180.0, 50.0), rounded(15.683170001, 1e-9).digits
    (1.23457, None, 10)
    """
    if not isinstance(value, float) or not math.isfinite(value) or value == 0.0:
        return value
    if not math.isfinite(error) or 10 * error > 10 ** math.floor(math.log10(abs(value))):
        return None
    digits = shown_digits(abs(value), error, most)
    return Shown(float(f"{value:.{digits}g}"), digits)


def in_unit(omega: float | None, unit: str) -> float | None:
    """Convert a circular frequency ω [rad/s] to the chosen unit.

    >>> in_unit(2 * math.pi, "hz")
    1.0
    """
    if omega is None:
        return None
    if unit == "hz":
        return omega / (2 * math.pi)
    if unit == "rpm":
        return omega * 60 / (2 * math.pi)
    return omega


def number(value: float | None, digits: int = 6) -> str:
    """A number to ``digits`` significant digits; a :class:`Shown` one to the digits its
    bound supports (no more than ``digits``), trailing zeros kept, so the digits shown are the digits known.

    >>> number(15.68317, 10), number(Shown(15.68317, 10), 10), number(Shown(250.0, 2), 10), number(Shown(250.0, 3), 10)
    ('15.68317', '15.68317000', '2.5e+02', '250')
    """
    if value is None:
        return "-"
    if value == 0:
        return "0"
    if isinstance(value, Shown):
        text = f"{value:#.{min(digits, value.digits)}g}"
        return text[:-1] if text.endswith(".") else text.replace(".e", "e")
    return f"{value:.{digits}g}"


def quiet_number(mode: Any, unit: str, bound: float | None = None) -> str | None:
    """``-q``'s line of one mode: its frequency in the unit (|s| of a damped pair) to the digits its bound
    supports where it has one (its own ``omega_error``, else ``bound``: a member's finite-element ω's, by its
    convergence table), unsigned; a mode that does not oscillate its real eigenvalue s, always signed:
    ``+σ`` an unstable one (divergence, e^(σt) grows), ``-|s|`` a real decaying root; nan without a value.
    None for a mode known only in closed form (the caller writes it).

    >>> quiet_number(_Mode("unstable", None, None, growth_rate=2.0), "rad/s")
    '+2.0'
    """
    value = in_unit(mode.omega, unit)
    error = getattr(mode, "eigenvalue_error", None)  # a real root's bound: its digits
    if value is None and mode.kind == "unstable" and mode.growth_rate is not None:
        return signed(in_unit(mode.growth_rate, unit) or 0.0, in_unit(error, unit))
    if value is None and len(mode.eigenvalues) == 1:  # a real root s < 0 (overdamped): s itself
        return signed(-(in_unit(abs(mode.eigenvalues[0].real), unit) or 0.0), in_unit(error, unit))
    if value is None and any(
        getattr(mode, name, None) is not None for name in ("closed_form", "growth_rate_closed_form")
    ):
        return None
    if value is None:
        return "nan"
    omega_error = getattr(mode, "omega_error", None)
    if omega_error is None:
        omega_error = bound
    if mode.omega and omega_error is not None:  # the digits its bound supports
        shown = rounded(value, in_unit(omega_error, unit) or 0.0, most=12)
        return "nan" if shown is None else number(shown, 12)  # its digits, trailing zeros too
    return repr(float(f"{value:.12g}"))


def signed(rate: float, error: float | None = None) -> str:
    """A real eigenvalue s as ``-q`` writes it: with its sign always, so that no line of a mode that does not
    oscillate reads as a frequency; to 12 digits, or to those its bound ``error`` supports (trailing zeros
    too), nan where not even the first is.

    >>> signed(1.5), signed(-0.25), signed(-0.4586187348508908, 1.2e-14), signed(-0.999683822230, 2e-10)
    ('+1.5', '-0.25', '-0.458618734851', '-0.99968382')
    """
    if error is None or rate == 0:
        shown = repr(float(f"{rate:.12g}"))
    else:
        bounded = rounded(rate, error, most=12)
        if bounded is None:
            return "nan"
        shown = number(bounded, 12)
    return ("+" if rate >= 0 else "") + shown


class _Mode:  # the doctest's mode
    def __init__(self, kind: str, omega: float | None, omega_error: float | None, growth_rate: float | None = None):
        self.kind, self.omega, self.omega_error, self.growth_rate, self.eigenvalues = (
            kind,
            omega,
            omega_error,
            growth_rate,
            (),
        )
