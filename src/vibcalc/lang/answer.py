"""A student's answer (``--expect``, ``--expect-T``, ``--expect-V``) read as the problem language reads it.

The text is parsed with the language's own expression parser and evaluated
against the problem's names (its parameters and coordinates) by the same
whitelisting evaluator as the file — never ``sympify`` or ``eval`` — and an
error points into the option (``--expect sqrt(k/m:1:8: error: ...``).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from vibcalc import model as m
from vibcalc.errors import ParseError, Source, Span, codes
from vibcalc.lang import nodes as syn
from vibcalc.lang import syntax, units
from vibcalc.lang.overrides import reporting_against

FREQUENCY = "a natural frequency"
ENERGY = "an energy"


@dataclass(frozen=True)
class Answer:
    """The student's expression and, for a lone decimal number, half a unit of its last digit."""

    option: str  # --expect, --expect-T, --expect-V
    text: str
    expr: Any  # sympy expression of the problem's symbols (q(t) for an energy)
    half_unit: float | None = None  # 14.14 → 0.005: the rounding the student's number carries


def _half_unit(node) -> float | None:
    """Half a unit in the last written digit of a lone number literal (``14.14`` → 0.005), else None."""
    if isinstance(node, syn.Neg):
        node = node.operand
    if not isinstance(node, syn.Number):
        return None
    text = node.text.lower()
    mantissa, _, exponent = text.partition("e")
    decimals = len(mantissa.partition(".")[2])
    return float(Fraction(1, 2) * Fraction(10) ** (int(exponent or 0) - decimals))


def read_answer(problem: m.Problem, option: str, text: str) -> Answer:
    """Parse and evaluate ``text`` against ``problem``'s names.

    ``--expect`` takes a constant (parameters and numbers); ``--expect-T`` and
    ``--expect-V`` take an expression of the coordinates (and, for T, the
    velocities ``x'``).

    >>> from vibcalc.lang.build import load
    >>> p = load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x")
    >>> read_answer(p, "--expect", "sqrt(k/m)").expr
    sqrt(k)/sqrt(m)
    >>> read_answer(p, "--expect-T", "m*x'^2/2").expr
    m*Derivative(x(t), t)**2/2
    """
    from vibcalc.lang.build import Builder

    source = Source(f"{option} {text}", text)
    builder = Builder(syn.Program(source, None, None, []))
    for coordinate in problem.coordinates:
        builder.declare(coordinate.name, coordinate.span, "coordinate", coordinate.symbol)
    for parameter in problem.parameters:
        builder.declare(parameter.name, parameter.span, "parameter", parameter.symbol)
    with reporting_against(builder, source):
        node, quantity = units.split(syntax.parse_expression(text, source), source)
        if quantity is not None:
            _check_unit(option, quantity, source)
        if option == "--expect":
            value = builder.constant(node, FREQUENCY)
        else:
            value = builder.scalar(node, ENERGY, velocities=option == "--expect-T")
    half = _half_unit(node)
    if quantity is not None:  # "10 rad/s", "600 rpm", "2 kJ": the number in SI
        value = value * quantity.factor
        half = None if half is None else half * float(quantity.factor)
    return Answer(option, text, value, half)


# what each option's unit must measure: an angular rate (rad/s, rpm) or an energy (J, kJ, N*m)
_UNIT_OF = {
    "--expect": (m.Dimension(time=Fraction(-1), angle=Fraction(1)), "an angular rate such as rad/s or rpm"),
    "--expect-T": (m.Dimension(mass=Fraction(1), length=Fraction(2), time=Fraction(-2)), "an energy such as J"),
    "--expect-V": (m.Dimension(mass=Fraction(1), length=Fraction(2), time=Fraction(-2)), "an energy such as J"),
}


def _check_unit(option: str, quantity: units.Quantity, source: Source) -> None:
    """Refuse a unit that is not one of what ``option`` states (a frequency in J, an energy in rad/s)."""
    dimension, words = _UNIT_OF[option]
    angular = option != "--expect" or quantity.dimension.angle == dimension.angle
    if not (quantity.dimension.same(dimension) and angular):
        raise ParseError(
            f"{option} takes {words}; '{quantity.written}' is not one",
            Span(1, 1, len(source.text) + 1),
            source=source,
            hint="write the answer's number with a unit of what the option checks, or with no unit (SI)",
            code=codes.BAD_UNIT,
        )
