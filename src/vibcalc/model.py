"""The model of a vibrating system: plain typed data holding sympy expressions.

The model says what the system is made of — coordinates, parameters, points
and elements — exactly as the problem file states it. It derives nothing:
energies, constraints and equations are the job of :mod:`vibcalc.mechanics`.

Generalized coordinates are sympy functions of time ``t`` (as
``sympy.physics.mechanics.dynamicsymbols`` makes them), parameters are
positive symbols.

Why it is over 400 lines: it is the one catalogue of what a problem file can hold (each element kind,
3-D frames and bodies, continuous members), each a short dataclass with no logic; split, every reader
of the model would import several modules to see one problem.
"""

from __future__ import annotations

from dataclasses import field
from fractions import Fraction
from typing import Any

from vibcalc.errors import ProblemWarning, Source, Span
from vibcalc.records import frozen_record, record

Expr = Any  # a sympy expression; kept loose so this module imports no sympy


@frozen_record
class Dimension:
    """Exponents of mass, length and time (and of the angle, dimensionless in SI but kept for messages)."""

    mass: Fraction = Fraction(0)
    length: Fraction = Fraction(0)
    time: Fraction = Fraction(0)
    angle: Fraction = Fraction(0)

    def __mul__(self, other: Dimension) -> Dimension:
        return Dimension(
            self.mass + other.mass, self.length + other.length, self.time + other.time, self.angle + other.angle
        )

    def __truediv__(self, other: Dimension) -> Dimension:
        return self * other**-1

    def __pow__(self, power) -> Dimension:
        p = Fraction(power)
        return Dimension(self.mass * p, self.length * p, self.time * p, self.angle * p)

    def same(self, other: Dimension) -> bool:
        """Equal in SI (an angle is dimensionless: rad·m is m)."""
        return (self.mass, self.length, self.time) == (other.mass, other.length, other.time)

    @property
    def dimensionless(self) -> bool:
        return self.same(NONE)

    def si(self) -> str:
        """The SI unit, by its name where it has a common one (N/m, J, W)."""
        if self.dimensionless:
            return "rad" if self.angle else "1 (dimensionless)"
        named = _NAMED.get((self.mass, self.length, self.time))
        if named and self.angle:
            named = "N*m" if named == "J" else named
            return f"{named}/rad" if self.angle < 0 else f"{named}*rad"
        if named:
            return named
        up = [(s, e) for s, e in (("kg", self.mass), ("m", self.length), ("s", self.time)) if e > 0]
        down = [(s, -e) for s, e in (("kg", self.mass), ("m", self.length), ("s", self.time)) if e < 0]

        def word(items):
            return "*".join(s if e == 1 else f"{s}^{e}" for s, e in items)

        if self.angle == 1:
            up.insert(0, ("rad", Fraction(1)))
        elif self.angle == -1:
            down.append(("rad", Fraction(1)))
        if not up:
            return "1/" + (word(down) if len(down) == 1 else f"({word(down)})")
        return word(up) + ("" if not down else "/" + (word(down) if len(down) == 1 else f"({word(down)})"))

    def describe(self) -> str:
        """In words where the field has one: 'a length', 'an angle', 'an energy'."""
        if self.dimensionless:
            return "an angle" if self.angle else "dimensionless"
        plain = Dimension(self.mass, self.length, self.time)  # an angle's radians say nothing here
        word = _WORDS.get((self.mass, self.length, self.time))
        return f"{word} ({plain.si()})" if word else f"in {plain.si()}"


NONE = Dimension()
MASS = Dimension(mass=Fraction(1))
LENGTH = Dimension(length=Fraction(1))
DURATION = Dimension(time=Fraction(1))
ANGLE = Dimension(angle=Fraction(1))
ENERGY = MASS * LENGTH**2 / DURATION**2
POWER = ENERGY / DURATION

_F = Fraction
_NAMED = {
    (_F(1), _F(1), _F(-2)): "N",
    (_F(1), _F(2), _F(-2)): "J",
    (_F(1), _F(2), _F(-3)): "W",
    (_F(1), _F(0), _F(-2)): "N/m",
    (_F(1), _F(0), _F(-1)): "N*s/m",
    (_F(1), _F(-1), _F(-2)): "Pa",
}
_WORDS = {
    (_F(1), _F(0), _F(0)): "a mass",
    (_F(0), _F(1), _F(0)): "a length",
    (_F(0), _F(0), _F(1)): "a time",
    (_F(1), _F(1), _F(-2)): "a force",
    (_F(1), _F(2), _F(-2)): "an energy",
    (_F(1), _F(2), _F(-3)): "a power",
    (_F(1), _F(0), _F(-2)): "a stiffness",
    (_F(1), _F(2), _F(0)): "a moment of inertia",
    (_F(0), _F(1), _F(-2)): "an acceleration",
    (_F(0), _F(1), _F(-1)): "a speed",
    (_F(0), _F(0), _F(-1)): "a rate",
}


def _number(value) -> str:
    """3/10 as 0.3 (a value converted from a unit is a decimal), π/6 as pi/6."""
    if value.is_Rational and not value.is_Integer:
        return f"{float(value):.15g}"
    return str(value)


@frozen_record
class Vec:
    """A position or direction. Empty components mean the origin ``O``."""

    components: tuple

    @property
    def dimension(self) -> int | None:
        """The number of components."""
        return len(self.components) or None


Position = Vec | Expr  # a point, or a scalar position along one line


@frozen_record
class CoordinateRange:
    """The side of a number a coordinate is declared to stay on: ``r > 0`` in the coordinates line.

    >>> from sympy import Integer
    >>> CoordinateRange("r", ">", Integer(0), Span(1, 14, 19)).text
    'r > 0'
    """

    name: str
    relation: str  # > >= < <=
    bound: Expr  # a real number (sympy), free of symbols
    span: Span  # the declaration as written

    @property
    def text(self) -> str:
        return f"{self.name} {self.relation} {_number(self.bound)}"

    @property
    def assumptions(self) -> dict[str, bool]:
        """sympy's sign for the coordinate: ``r > 0`` (or r > 1, r ≥ 2) positive, so that √(r²) = |r| = r;
        r ≥ 0 nonnegative; r < 0 negative; r > −1 only real."""
        bound, relation = self.bound, self.relation
        if relation in (">", ">=") and (bound.is_positive or (relation == ">" and bound.is_zero)):
            return {"positive": True}
        if relation == ">=" and bound.is_zero:
            return {"nonnegative": True}
        if relation in ("<", "<=") and (bound.is_negative or (relation == "<" and bound.is_zero)):
            return {"negative": True}
        if relation == "<=" and bound.is_zero:
            return {"nonpositive": True}
        return {"real": True}


@record
class Coordinate:
    """A coordinate q(t) of the problem; ``range`` the side of a number it is declared to stay on, if any
    (then q(t) carries sympy's sign: positive for ``r > 0``, so that √(r²) = r)."""

    name: str
    symbol: Expr  # q(t)
    span: Span
    range: CoordinateRange | None = None

    @property
    def assumptions(self) -> dict[str, bool]:
        """sympy's sign of q(t) and of its plain symbol in the statics: its range's, or none."""
        return self.range.assumptions if self.range is not None else {}


@record
class Parameter:
    """A named constant, with its value when given."""

    name: str
    symbol: Expr
    value: Expr | None
    span: Span
    dimension: Dimension | None = None  # from the unit its value was written with (None: no unit)
    written: str | None = None  # that unit as written (kN/m); the value is in SI units


@record
class Point:
    """A named position."""

    name: str
    position: Vec
    span: Span


@record
class Element:
    """Base of every element; ``text`` is the source line, for the working."""

    span: Span
    text: str


@record
class Mass(Element):
    """A point mass m at a position."""

    mass: Expr
    position: Position


@record
class Body(Element):
    """A rigid body: mass at a position, inertia about an angle."""

    mass: Expr
    inertia: Expr
    position: Position
    angle: Expr


@record
class Frame:
    """A frame of axes turned from its parent (the ground when None) by body-fixed rotations, in order:
    ``(("x", alpha), ("y", beta))`` turns about x by α, then about the new y by β."""

    name: str
    rotations: tuple  # ((axis, angle), ...), axis one of x, y, z
    parent: Frame | None
    span: Span
    spans: tuple = ()  # where each rotation is written

    @property
    def angles(self) -> tuple:
        """The angles of the chain's rotations, the ground's child first."""
        return (self.parent.angles if self.parent else ()) + tuple(angle for _, angle in self.rotations)


@record
class RigidBody(Element):
    """A 3-D rigid body: mass at its centre G, axes ``frame``, inertia about G in those axes.

    ``inertia`` is the 3×3 tensor about G as rows; ``written`` the tensor as the file gives it, about the
    point ``about`` (the parallel-axis shift I_G = I_P − m(|d|²E − d dᵀ), d = G − P in the body's
    axes, is ``offset``)."""

    mass: Expr
    position: Vec  # G, ground components
    frame: Frame
    inertia: tuple  # rows of I_G (body axes)
    written: tuple | None = None  # rows of the tensor as written, about ``about``
    about: str | None = None  # the point it is written about (None: about G)
    offset: tuple | None = None  # d = G − P in the body's axes


@record
class Rotor(Element):
    """A rotating inertia I about an angle."""

    inertia: Expr
    angle: Expr


@record
class Spring(Element):
    """Either between two points (with optional natural length and fixed
    direction) or with its stretch given directly."""

    stiffness: Expr
    a: Position | None = None
    b: Position | None = None
    natural_length: Expr | None = None
    along: Vec | None = None
    stretch: Expr | None = None


@record
class Torsion(Element):
    """A torsion spring k_t on an angle."""

    stiffness: Expr
    angle: Expr


@record
class Damper(Element):
    """A viscous damper c."""

    coefficient: Expr
    a: Position | None = None
    b: Position | None = None
    along: Vec | None = None
    rate: Expr | None = None


@record
class Cable(Element):
    """An inextensible cable under constant tension."""

    tension: Expr
    a: Position
    b: Position


@record
class Gravity(Element):
    """``direction`` acts on points; ``line_axis`` (a coordinate) says that
    scalar positions are measured downward along lines parallel to it."""

    g: Expr
    direction: Vec | None = None
    line_axis: Expr | None = None

    def reaches(self, dimension: int) -> bool:
        """Whether its direction lies in a space of ``dimension`` (along z, no point in the plane)."""
        return self.direction is None or not any(c != 0 for c in self.direction.components[dimension:])


@record
class EnergyTerm(Element):
    """A term of T or V written out in the file."""

    kind: str  # "kinetic" or "potential"
    expr: Expr


@record
class Force(Element):
    """A generalized force on a coordinate."""

    amplitude: Expr
    coordinate: Coordinate


@record
class PointForce(Element):
    """A force vector acting at a point (virtual work F · ∂P/∂q).

    ``follower``: the direction is given by the configuration (``along`` an
    expression of the coordinates), so it turns with the body."""

    force: Vec | Expr  # components F(q, t); a scalar along a line
    point: Position
    follower: bool = False


@record
class Moment(Element):
    """A moment M turning an angle (virtual work M δφ)."""

    moment: Expr
    angle: Expr


@record
class Constraint:
    """A holonomic constraint lhs = rhs."""

    lhs: Expr
    rhs: Expr
    span: Span
    text: str


@record
class VelocityConstraint:
    """A velocity (nonholonomic) constraint: each row, linear in the velocities q'(t) and free of
    accelerations, vanishes along every motion. ``kind`` is ``rolling`` (a disc on the ground: the contact
    point's two horizontal velocities), ``knife`` (no velocity across the blade) or ``velocity`` (written)."""

    kind: str
    rows: tuple  # expressions in q(t), q'(t), each = 0
    labels: tuple  # what each row says ("v_P · x", ...)
    span: Span
    text: str
    wheel: tuple | None = None  # a rolling disc's (frame, axis, radius, centre components): for its drawing


MEMBER_PROPERTIES = {"string": ("T", "rho"), "rod": ("EA", "rhoA"), "shaft": ("GJ", "rhoJ"), "beam": ("EI", "rhoA")}
"""Each continuous member's two properties: its stiffness (tension, EA, GJ, EI), then its mass per length."""
END_CONDITIONS = ("clamped", "fixed", "pinned", "sliding", "free")
"""The boundary conditions a member's end may have, by name (fixed is clamped)."""
ATTACHMENTS = {
    "string": ("mass", "spring", "force"),
    "rod": ("mass", "spring", "force"),
    "shaft": ("disc", "spring", "torque"),
    "beam": ("mass", "disc", "spring", "force"),
}
"""What each member may carry at a point (``with mass M at L``); a ``disc`` is a rotary inertia (a
shaft's on the twist, a beam's on the slope w' or a Timoshenko beam's section rotation ψ); a ``force``
(a shaft's ``torque``) ``F0*cos(w*t)`` is harmonic excitation there, for ``vibcalc response``."""
EXCITING = ("force", "torque")
"""The attachments that are excitation, not part of the free vibration."""
TIMOSHENKO = ("kGA", "rhoI")
"""A Timoshenko beam's two further properties (both or neither): the shear stiffness κGA and the rotary
inertia per length ρI."""
MEMBER_DAMPING = ("zeta", "alpha", "beta")
"""A member's optional damping properties: the modal damping ratio ζ of every mode, and Rayleigh's
C = αM + βK (ζₙ = ζ + α/(2ωₙ) + βωₙ/2)."""


@frozen_record
class Attachment:
    """What a continuous member carries at a point of its span: a ``mass`` (a ``disc``'s inertia on a shaft)
    or a ``spring`` to the ground, acting on the member's displacement (a shaft's twist) there; a beam's
    ``disc`` is a rotary inertia J on its slope there (T += J/2 ẇ'(x)²)."""

    kind: str  # mass, disc, spring, force, torque
    value: Expr  # a force's amplitude F0 (of F0*cos(w*t); F0*sin(w*t) has sine True)
    position: Expr  # distance from the first end
    span: Span
    frequency: Expr | None = None  # a force's frequency symbol w, the one vibcalc response sweeps
    sine: bool = False


@frozen_record
class Member:
    """A continuous member (string, rod, shaft, beam): its length, its two properties by name
    (``T``/``rho``, ``EA``/``rhoA``, ``GJ``/``rhoJ``, ``EI``/``rhoA``; for a ``tapered`` one functions
    of the position, :data:`vibcalc.lang.members.POSITION`), the boundary condition at each end by
    name, and what it carries. :mod:`vibcalc.analysis.continuum` analyses it."""

    span: Span
    text: str
    kind: str  # string, rod, shaft, beam
    name: str
    length: Expr
    properties: tuple[tuple[str, Expr], ...]  # (name, value) in the kind's order: stiffness, then mass
    ends: tuple[str, str]  # the boundary conditions' names, as written
    attachments: tuple[Attachment, ...] = ()
    property_spans: tuple[Span, ...] = ()  # where each property's value is written (its errors point there)
    tapered: bool = False  # a property varies along the member (an expression of the position x)
    damping: tuple[tuple[str, Expr], ...] = ()  # (name, value) of the MEMBER_DAMPING properties given
    shear: tuple[tuple[str, Expr], ...] = ()  # a Timoshenko beam's (kGA, rhoI) by name; () Euler–Bernoulli
    shear_spans: tuple[Span, ...] = ()  # where kGA and rhoI are written

    @property
    def forces(self) -> tuple[Attachment, ...]:
        """The harmonic forces (a shaft's torques) on the span: excitation, for ``vibcalc response``."""
        return tuple(a for a in self.attachments if a.kind in EXCITING)

    @property
    def carried(self) -> tuple[Attachment, ...]:
        """What the member carries that is part of its free vibration: the masses, discs and springs."""
        return tuple(a for a in self.attachments if a.kind not in EXCITING)


@frozen_record
class MemberPoint:
    """A point of a continuous member named in a lumped element, ``b(a)``: the member's displacement (a
    shaft's twist) at x = ``position``, a function of time like a coordinate (``symbol``)."""

    member: str
    position: Expr
    symbol: Expr  # b(a)(t)
    span: Span


@record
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
    members: tuple[Member, ...] = ()  # continuous members (one a file; lumped elements join it at b(a))
    steady_rate: Expr | None = None  # the cyclic rate given (steady phi' = w): a spin the statics leave free
    frames: list[Frame] = field(default_factory=list)
    velocity_constraints: list[VelocityConstraint] = field(default_factory=list)
    member_points: tuple[MemberPoint, ...] = ()  # points of the member in lumped elements (b(a))

    @property
    def name(self) -> str:
        """The problem's title, or its file name."""
        return self.title or self.source.name

    @property
    def units(self) -> dict[str, str]:
        """The SI unit of each parameter whose value was written with a unit (its value is in it)."""
        return {p.name: p.dimension.si() for p in self.parameters if p.dimension is not None}

    def unit_notes(self) -> list[str]:
        """One line saying that values written with units are used in SI units."""
        converted = [
            f"{p.name} = {_number(p.value)} {p.dimension.si()}"
            + (f" (written in {p.written})" if p.written != p.dimension.si() else "")
            for p in self.parameters
            if p.dimension is not None and p.value is not None
        ]
        return ["values in SI units: " + ", ".join(converted)] if converted else []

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
        """s = n − m: coordinates less constraints (the configuration's degrees of freedom)."""
        return len(self.coordinates) - len(self.constraints)

    @property
    def motion_degrees_of_freedom(self) -> int:
        """s − r: the configuration's DOF less the velocity constraints' rows (the independent speeds)."""
        return self.degrees_of_freedom - sum(len(c.rows) for c in self.velocity_constraints)
