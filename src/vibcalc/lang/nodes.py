"""The syntax tree: one frozen dataclass per expression form and per statement.

Statements follow lark's ``ast_utils`` pattern: every public subclass of
:class:`_Statement` is a rule of ``grammar.lark`` (``SpringBetween`` is the
rule ``spring_between``), and :func:`vibcalc.lang.syntax.transformer` builds
them with no per-rule code. Nothing here knows sympy or physics.

Why it is over 400 lines: one class per expression form and per rule of the grammar
(43 of them, and lang/velocity_nodes.py's), read together; the decorator that makes them frozen dataclasses without
``dataclass``'s start-up cost is :func:`vibcalc.lang.frozen.node`.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from vibcalc.errors import Source, Span, codes
from vibcalc.lang.frozen import AsList, Ast, WithMeta, camel_to_snake, node

# --------------------------------------------------------------------------
# Expressions (built by the transformer's own methods: they fold tokens)
# --------------------------------------------------------------------------


@node
class Node:
    span: Span


@node
class Ident:
    """A name as written (Greek letters spelled out) and where it stands."""

    id: str
    span: Span


@node
class Number(Node):
    text: str


@node
class Name(Node):
    id: str


@node
class BinOp(Node):
    op: str  # one of + - * / ^
    left: Node
    right: Node


@node
class Neg(Node):
    operand: Node


@node
class Call(Node):
    func: str
    func_span: Span
    args: tuple[Node, ...]


@node
class Vector(Node):
    items: tuple[Node, ...]


@node
class Derivative(Node):
    operand: Node
    order: int


@node
class Component(Node):
    operand: Node
    axis: str
    axis_span: Span


@node
class Index(Node):
    """``x[i]``: one member of an indexed family (coordinates or points)."""

    id: str
    id_span: Span
    index: Node


@node
class UnitName(Node):
    """One unit as written after a value: ``kN``, ``deg``."""

    id: str


@node
class UnitPower(Node):
    """``m^2``, ``s^-1``, ``(m/s)^2``: a unit to a whole power."""

    base: Node
    exponent: int


@node
class UnitProduct(Node):
    """``kg*m``, ``N/m``: units multiplied or divided (``op`` is ``*`` or ``/``)."""

    op: str
    left: Node
    right: Node


@node
class WithUnit(Node):
    """A value and its unit: ``1.2 kN/m`` (in parameters, about and ``--set`` only)."""

    value: Node
    unit: Node


@node
class Family:
    """``x[1..N]`` in a ``coordinates:`` list: the names x1 … xN."""

    id: str
    span: Span
    first: Node
    last: Node


@node
class Ranged:
    """``r > 0`` in a ``coordinates:`` list: a coordinate and the side of a number it stays on."""

    id: str
    span: Span  # the whole item, name to bound
    id_span: Span
    relation: str  # one of > >= < <= (≥ and ≤ as written are read as >= and <=)
    bound: Node


@node
class Binding:
    """``name = expr`` (or a bare name) in parameters and about lists."""

    name: str
    span: Span
    value: Node | None


@node
class Option:
    """A trailing ``length L`` or ``along v`` of a spring, damper or gravity."""

    key: str
    value: Node


# --------------------------------------------------------------------------
# Statements: one class per rule of the grammar
# --------------------------------------------------------------------------


class _Statement(Ast, WithMeta):
    """One line of the problem file; ``span`` covers the statement."""

    span: Span
    options: ClassVar[tuple[str, ...]] = ()

    @property
    def kind(self) -> str:
        """The rule name, e.g. ``spring_between``."""
        return camel_to_snake(type(self).__name__)

    @classmethod
    def from_children(cls, span: Span, children: list):
        """Positional children, then any trailing :class:`Option` by its key."""
        fixed = [c for c in children if not isinstance(c, Option)]
        given: dict[str, Node] = {}
        for child in children:
            if isinstance(child, Option):
                if child.key in given:
                    from vibcalc.errors import ParseError

                    raise ParseError(f"'{child.key}' is given twice", child.value.span, code=codes.OPTION_TWICE)
                given[child.key] = child.value
        return cls(span, *fixed, **given)  # type: ignore[call-arg]


class _ListStatement(_Statement, AsList):
    """A statement whose operands are one list (of names or bindings)."""


@node
class Coordinates(_ListStatement):
    span: Span
    names: list[Ident | Family | Ranged]

    @classmethod
    def from_children(cls, span, children):
        return cls(span, children[0])


@node
class Parameters(_ListStatement):
    span: Span
    bindings: list[Binding]

    @classmethod
    def from_children(cls, span, children):
        return cls(span, list(children))


@node
class About(Parameters):
    pass


@node
class Steady(Coordinates):
    """``steady phi``: φ is cyclic, analysed about a steady motion through its conserved momentum."""


@node
class Let(_Statement):
    span: Span
    name: Ident
    expr: Node


@node
class Point(Let):
    pass


@node
class Mass(_Statement):
    span: Span
    mass: Node
    at: Node


@node
class Body(_Statement):
    span: Span
    mass: Node
    inertia: Node
    at: Node
    angle: Node


@node
class Rotor(_Statement):
    span: Span
    inertia: Node
    angle: Node


@node
class SpringBetween(_Statement):
    span: Span
    stiffness: Node
    a: Node
    b: Node
    length: Node | None = None
    along: Node | None = None


@node
class SpringStretch(_Statement):
    span: Span
    stiffness: Node
    stretch: Node


@node
class Torsion(_Statement):
    span: Span
    stiffness: Node
    angle: Node


@node
class DamperBetween(_Statement):
    span: Span
    coefficient: Node
    a: Node
    b: Node
    along: Node | None = None


@node
class DamperRate(_Statement):
    span: Span
    coefficient: Node
    rate: Node


@node
class Cable(_Statement):
    span: Span
    tension: Node
    a: Node
    b: Node


@node
class Gravity(_Statement):
    span: Span
    g: Node
    along: Node | None = None


@node
class Kinetic(_Statement):
    span: Span
    expr: Node


@node
class Potential(Kinetic):
    pass


@node
class Force(_Statement):
    span: Span
    amplitude: Node
    on: Ident


@node
class ForceAt(_Statement):
    span: Span
    force: Node
    at: Node
    along: Node | None = None


@node
class Moment(_Statement):
    span: Span
    moment: Node
    on: Node


@node
class Constraint(_Statement):
    span: Span
    lhs: Node
    rhs: Node


@node
class PointItem(_Statement):
    """``point P[i] = expr``: one member of a family of points."""

    span: Span
    name: Ident
    index: Node
    expr: Node


@node
class ForLoop(_Statement):
    """``for i in a..b: statement``: the statement once for each whole number i from a to b."""

    span: Span
    var: Ident
    first: Node
    last: Node
    body: _Statement


@node
class Attachment:
    """``mass M at L`` after a member's ``with``: what the member carries, and where along it."""

    kind: Ident
    value: Node
    at: Node


@node
class Member(_Statement):
    """``beam b length L EI=EI rhoA=rhoA ends clamped free``: a uniform continuous member, its
    properties by name, the boundary condition at each end by name, and what it carries (``with``)."""

    span: Span
    member: Ident  # string, rod, shaft, beam
    name: Ident
    length: Node
    properties: tuple[Binding, ...]
    ends: tuple[Ident, Ident]
    carries: tuple[Attachment, ...] = ()

    @classmethod
    def from_children(cls, span, children):
        kind, name, length, *rest = children
        carried = rest.pop() if rest and isinstance(rest[-1], list) else []
        carried = [] if carried is None else carried
        first, second = rest[-2], rest[-1]
        return cls(span, kind, name, length, tuple(rest[:-2]), (first, second), tuple(carried))


@node
class Rotation(Node):
    """``z psi`` in a ``frame`` line: a body-fixed rotation about an axis of the frame turned so far."""

    axis: Ident
    angle: Node


@node
class Frame(_Statement):
    """``frame F [in A] rotations z psi, x theta, z phi``: axes turned from the ground (or from A)."""

    span: Span
    name: Ident
    parent: Ident | None
    rotations: tuple

    @classmethod
    def from_children(cls, span, children):
        return cls(span, children[0], children[1], tuple(children[2:]))


@node
class RigidBody(_Statement):
    """``body m at G frame F inertia (I1, I2, I3) [about P]``: a 3-D rigid body."""

    span: Span
    mass: Node
    at: Node
    frame: Ident
    inertia: Node | None
    about: Node | None


@node
class SteadyRate(_Statement):
    """``steady phi' = w``: φ is cyclic and spins at the rate w (a sleeping top: the statics leave it free)."""

    span: Span
    name: Ident
    primes: str
    rate: Node

    @classmethod
    def from_children(cls, span, children):
        return cls(span, children[0], str(children[1]), children[2])


Statement = _Statement


@dataclasses.dataclass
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
    "string",
    "rod",
    "shaft",
    "beam",
    "frame",
    "rolling",
    "knife",
)
