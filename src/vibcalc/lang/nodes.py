"""The syntax tree: one frozen dataclass per expression form and per statement.

Statements follow lark's ``ast_utils`` pattern: every public subclass of
:class:`_Statement` is a rule of ``grammar.lark`` (``SpringBetween`` is the
rule ``spring_between``), and :func:`vibcalc.lang.syntax.transformer` builds
them with no per-rule code. Nothing here knows sympy or physics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from lark import ast_utils

from vibcalc.errors import Source, Span

# --------------------------------------------------------------------------
# Expressions (built by the transformer's own methods: they fold tokens)
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Node:
    span: Span


@dataclass(frozen=True)
class Ident:
    """A name as written (Greek letters spelled out) and where it stands."""

    id: str
    span: Span


@dataclass(frozen=True)
class Number(Node):
    text: str


@dataclass(frozen=True)
class Name(Node):
    id: str


@dataclass(frozen=True)
class BinOp(Node):
    op: str  # one of + - * / ^
    left: Node
    right: Node


@dataclass(frozen=True)
class Neg(Node):
    operand: Node


@dataclass(frozen=True)
class Call(Node):
    func: str
    func_span: Span
    args: tuple[Node, ...]


@dataclass(frozen=True)
class Vector(Node):
    items: tuple[Node, ...]


@dataclass(frozen=True)
class Derivative(Node):
    operand: Node
    order: int


@dataclass(frozen=True)
class Component(Node):
    operand: Node
    axis: str
    axis_span: Span


@dataclass(frozen=True)
class Index(Node):
    """``x[i]``: one member of an indexed family (coordinates or points)."""

    id: str
    id_span: Span
    index: Node


@dataclass(frozen=True)
class UnitName(Node):
    """One unit as written after a value: ``kN``, ``deg``."""

    id: str


@dataclass(frozen=True)
class UnitPower(Node):
    """``m^2``, ``s^-1``, ``(m/s)^2``: a unit to a whole power."""

    base: Node
    exponent: int


@dataclass(frozen=True)
class UnitProduct(Node):
    """``kg*m``, ``N/m``: units multiplied or divided (``op`` is ``*`` or ``/``)."""

    op: str
    left: Node
    right: Node


@dataclass(frozen=True)
class WithUnit(Node):
    """A value and its unit: ``1.2 kN/m`` (in parameters, about and ``--set`` only)."""

    value: Node
    unit: Node


@dataclass(frozen=True)
class Family:
    """``x[1..N]`` in a ``coordinates:`` list: the names x1 … xN."""

    id: str
    span: Span
    first: Node
    last: Node


@dataclass(frozen=True)
class Binding:
    """``name = expr`` (or a bare name) in parameters and about lists."""

    name: str
    span: Span
    value: Node | None


@dataclass(frozen=True)
class Option:
    """A trailing ``length L`` or ``along v`` of a spring, damper or gravity."""

    key: str
    value: Node


# --------------------------------------------------------------------------
# Statements: one class per rule of the grammar
# --------------------------------------------------------------------------


class _Statement(ast_utils.Ast, ast_utils.WithMeta):
    """One line of the problem file; ``span`` covers the statement."""

    span: Span
    options: ClassVar[tuple[str, ...]] = ()

    @property
    def kind(self) -> str:
        """The rule name, e.g. ``spring_between``."""
        return ast_utils.camel_to_snake(type(self).__name__)

    @classmethod
    def from_children(cls, span: Span, children: list):
        """Positional children, then any trailing :class:`Option` by its key."""
        fixed = [c for c in children if not isinstance(c, Option)]
        given: dict[str, Node] = {}
        for child in children:
            if isinstance(child, Option):
                if child.key in given:
                    from vibcalc.errors import ParseError

                    raise ParseError(f"'{child.key}' is given twice", child.value.span, code="E105")
                given[child.key] = child.value
        return cls(span, *fixed, **given)  # type: ignore[call-arg]


class _ListStatement(_Statement, ast_utils.AsList):
    """A statement whose operands are one list (of names or bindings)."""


@dataclass(frozen=True)
class Coordinates(_ListStatement):
    span: Span
    names: list[Ident | Family]

    @classmethod
    def from_children(cls, span, children):
        return cls(span, children[0])


@dataclass(frozen=True)
class Parameters(_ListStatement):
    span: Span
    bindings: list[Binding]

    @classmethod
    def from_children(cls, span, children):
        return cls(span, list(children))


@dataclass(frozen=True)
class About(Parameters):
    pass


@dataclass(frozen=True)
class Steady(Coordinates):
    """``steady phi``: φ is cyclic, analysed about a steady motion through its conserved momentum."""


@dataclass(frozen=True)
class Let(_Statement):
    span: Span
    name: Ident
    expr: Node


@dataclass(frozen=True)
class Point(Let):
    pass


@dataclass(frozen=True)
class Mass(_Statement):
    span: Span
    mass: Node
    at: Node


@dataclass(frozen=True)
class Body(_Statement):
    span: Span
    mass: Node
    inertia: Node
    at: Node
    angle: Node


@dataclass(frozen=True)
class Rotor(_Statement):
    span: Span
    inertia: Node
    angle: Node


@dataclass(frozen=True)
class SpringBetween(_Statement):
    span: Span
    stiffness: Node
    a: Node
    b: Node
    length: Node | None = None
    along: Node | None = None


@dataclass(frozen=True)
class SpringStretch(_Statement):
    span: Span
    stiffness: Node
    stretch: Node


@dataclass(frozen=True)
class Torsion(_Statement):
    span: Span
    stiffness: Node
    angle: Node


@dataclass(frozen=True)
class DamperBetween(_Statement):
    span: Span
    coefficient: Node
    a: Node
    b: Node
    along: Node | None = None


@dataclass(frozen=True)
class DamperRate(_Statement):
    span: Span
    coefficient: Node
    rate: Node


@dataclass(frozen=True)
class Cable(_Statement):
    span: Span
    tension: Node
    a: Node
    b: Node


@dataclass(frozen=True)
class Gravity(_Statement):
    span: Span
    g: Node
    along: Node | None = None


@dataclass(frozen=True)
class Kinetic(_Statement):
    span: Span
    expr: Node


@dataclass(frozen=True)
class Potential(Kinetic):
    pass


@dataclass(frozen=True)
class Force(_Statement):
    span: Span
    amplitude: Node
    on: Ident


@dataclass(frozen=True)
class ForceAt(_Statement):
    span: Span
    force: Node
    at: Node
    along: Node | None = None


@dataclass(frozen=True)
class Moment(_Statement):
    span: Span
    moment: Node
    on: Node


@dataclass(frozen=True)
class Constraint(_Statement):
    span: Span
    lhs: Node
    rhs: Node


@dataclass(frozen=True)
class PointItem(_Statement):
    """``point P[i] = expr``: one member of a family of points."""

    span: Span
    name: Ident
    index: Node
    expr: Node


@dataclass(frozen=True)
class ForLoop(_Statement):
    """``for i in a..b: statement``: the statement once for each whole number i from a to b."""

    span: Span
    var: Ident
    first: Node
    last: Node
    body: _Statement


Statement = _Statement


@dataclass
class Program:
    source: Source
    title: str | None
    title_span: Span | None
    statements: list[_Statement]


STATEMENT_KEYWORDS = (
    "title",
    "coordinates",
    "parameters",
    "let",
    "point",
    "mass",
    "body",
    "rotor",
    "spring",
    "torsion",
    "damper",
    "cable",
    "gravity",
    "kinetic",
    "potential",
    "force",
    "moment",
    "constraint",
    "about",
    "steady",
    "for",
)
