"""The model of a vibrating system: plain typed data holding sympy expressions.

The model says what the system is made of — coordinates, parameters, points
and elements — exactly as the problem file states it. It derives nothing:
energies, constraints and equations are the job of :mod:`vibcalc.mechanics`.

Generalized coordinates are sympy functions of time ``t`` (as
``sympy.physics.mechanics.dynamicsymbols`` makes them), parameters are
positive symbols.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from vibcalc.errors import ProblemWarning, Source, Span

Expr = Any  # a sympy expression; kept loose so this module imports no sympy


@dataclass(frozen=True)
class Vec:
    """A position or direction. Empty components mean the origin ``O``."""

    components: tuple

    @property
    def dimension(self) -> int | None:
        """The number of components."""
        return len(self.components) or None


Position = Vec | Expr  # a point, or a scalar position along one line


@dataclass
class Coordinate:
    """A coordinate q(t) of the problem."""

    name: str
    symbol: Expr  # q(t)
    span: Span


@dataclass
class Parameter:
    """A named constant, with its value when given."""

    name: str
    symbol: Expr
    value: Expr | None
    span: Span


@dataclass
class Point:
    """A named position."""

    name: str
    position: Vec
    span: Span


@dataclass
class Element:
    """Base of every element; ``text`` is the source line, for the working."""

    span: Span
    text: str


@dataclass
class Mass(Element):
    """A point mass m at a position."""

    mass: Expr
    position: Position


@dataclass
class Body(Element):
    """A rigid body: mass at a position, inertia about an angle."""

    mass: Expr
    inertia: Expr
    position: Position
    angle: Expr


@dataclass
class Rotor(Element):
    """A rotating inertia I about an angle."""

    inertia: Expr
    angle: Expr


@dataclass
class Spring(Element):
    """Either between two points (with optional natural length and fixed
    direction) or with its stretch given directly."""

    stiffness: Expr
    a: Position | None = None
    b: Position | None = None
    natural_length: Expr | None = None
    along: Vec | None = None
    stretch: Expr | None = None


@dataclass
class Torsion(Element):
    """A torsion spring k_t on an angle."""

    stiffness: Expr
    angle: Expr


@dataclass
class Damper(Element):
    """A viscous damper c."""

    coefficient: Expr
    a: Position | None = None
    b: Position | None = None
    along: Vec | None = None
    rate: Expr | None = None


@dataclass
class Cable(Element):
    """An inextensible cable under constant tension."""

    tension: Expr
    a: Position
    b: Position


@dataclass
class Gravity(Element):
    """``direction`` acts on points; ``line_axis`` (a coordinate) says that
    scalar positions are measured downward along lines parallel to it."""

    g: Expr
    direction: Vec | None = None
    line_axis: Expr | None = None


@dataclass
class EnergyTerm(Element):
    """A term of T or V written out in the file."""

    kind: str  # "kinetic" or "potential"
    expr: Expr


@dataclass
class Force(Element):
    """A generalized force on a coordinate."""

    amplitude: Expr
    coordinate: Coordinate


@dataclass
class PointForce(Element):
    """A force vector acting at a point (virtual work F · ∂P/∂q).

    ``follower``: the direction is given by the configuration (``along`` an
    expression of the coordinates), so it turns with the body."""

    force: Vec | Expr  # components F(q, t); a scalar along a line
    point: Position
    follower: bool = False


@dataclass
class Moment(Element):
    """A moment M turning an angle (virtual work M δφ)."""

    moment: Expr
    angle: Expr


@dataclass
class Constraint:
    """A holonomic constraint lhs = rhs."""

    lhs: Expr
    rhs: Expr
    span: Span
    text: str


@dataclass
class Problem:
    """Everything a problem file says, validated."""

    source: Source
    title: str | None
    time: Expr
    coordinates: list[Coordinate]
    parameters: list[Parameter]
    points: list[Point]
    elements: list[Element]
    constraints: list[Constraint]
    about: dict[str, Expr]
    about_span: Span | None = None
    dimension: int | None = None
    warnings: list[ProblemWarning] = field(default_factory=list)
    steady: tuple[str, ...] = ()  # cyclic coordinates of a steady motion ('steady phi')
    steady_span: Span | None = None

    @property
    def name(self) -> str:
        """The problem's title, or its file name."""
        return self.title or self.source.name

    def coordinate(self, name: str) -> Coordinate | None:
        """The coordinate of that name, if any."""
        return next((c for c in self.coordinates if c.name == name), None)

    @property
    def values(self) -> dict:
        """Parameter symbol → value, for the parameters that have one."""
        return {p.symbol: p.value for p in self.parameters if p.value is not None}

    @property
    def fully_numeric(self) -> bool:
        """Whether every parameter has a value."""
        return all(p.value is not None for p in self.parameters)

    def elements_of(self, kind: type) -> list:
        """The elements of one kind."""
        return [e for e in self.elements if isinstance(e, kind)]

    @property
    def degrees_of_freedom(self) -> int:
        """s = n − m: coordinates less constraints."""
        return len(self.coordinates) - len(self.constraints)
