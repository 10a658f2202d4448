"""The syntax tree: one frozen dataclass per expression form and per statement.

Statements follow lark's ``ast_utils`` pattern: every public subclass of
:class:`_Statement` is a rule of ``grammar.lark`` (``SpringBetween`` is the
rule ``spring_between``), and :func:`vibcalc.lang.syntax.transformer` builds
them with no per-rule code. Nothing here knows sympy or physics.

Why it is over 400 lines: one class per expression form and per rule of the grammar
(43 of them), read together, and the decorator (:func:`node`) that makes them frozen
dataclasses without ``dataclass``'s start-up cost.
"""

from __future__ import annotations

import dataclasses
import re
from operator import attrgetter
from typing import Any, ClassVar, TypeVar, dataclass_transform

from vibcalc.errors import Source, Span, codes


# lark's ast_utils markers (that module imports the whole lark package): a statement class is an Ast,
# built from one list (AsList) or from its children, with the tree's positions (WithMeta)
class Ast:
    """A class :func:`vibcalc.lang.syntax.transformer` makes a rule of (lark's ``ast_utils.Ast``)."""


class AsList:
    """Built from the rule's children as one list (lark's ``ast_utils.AsList``)."""


class WithMeta:
    """Built with the tree's positions (lark's ``ast_utils.WithMeta``)."""


def camel_to_snake(name: str) -> str:
    """``SpringBetween`` → ``spring_between`` (lark's ``ast_utils.camel_to_snake``)."""
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


_C = TypeVar("_C", bound=type)


@dataclass_transform(frozen_default=True)
def node(cls: _C) -> _C:
    """``@dataclass(frozen=True)`` for the syntax tree, without its per-class cost.

    ``dataclass`` compiles six methods per class from source (≈ 0.25 ms each: 15–25 ms of every run's start
    for these 43 classes). Here the same methods are shared and read the field names from the class:
    the same constructor (positional or keyword, the same defaults), ``==`` and ``hash`` over the fields
    in order, the same ``repr``, ``FrozenInstanceError`` on assignment, real ``dataclasses.Field``
    objects (``fields``, ``replace`` and ``is_dataclass`` work) and the docstring ``dataclass`` would give
    (tests/test_nodes.py compares every class with the real ``dataclass``).
    """
    fields: dict[str, dataclasses.Field] = {}
    for base in reversed(cls.__mro__[1:]):
        fields.update(base.__dict__.get("__dataclass_fields__", {}))
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if isinstance(annotation, str) and annotation.startswith(("ClassVar", "typing.ClassVar")):
            continue
        default = cls.__dict__.get(name, dataclasses.MISSING)
        f: dataclasses.Field = dataclasses.field(default=default)
        f.name, f.type = name, annotation
        f.kw_only = False  # type: ignore[assignment]  # as dataclass sets it
        f._field_type = dataclasses._FIELD  # type: ignore[attr-defined]  # what dataclasses.fields() selects
        fields[name] = f
    names = tuple(fields)
    cls.__dataclass_fields__ = fields  # type: ignore[attr-defined]
    cls._node_names = names  # type: ignore[attr-defined]
    cls._node_defaults = {  # type: ignore[attr-defined]
        n: f.default for n, f in fields.items() if f.default is not dataclasses.MISSING
    }
    get = attrgetter(*names)
    cls._node_values = get if len(names) > 1 else staticmethod(lambda obj: (get(obj),))  # type: ignore[attr-defined]
    cls.__match_args__ = names  # type: ignore[attr-defined, misc]
    for method in (_init, _repr, _eq, _hash, _setattr, _delattr):
        setattr(cls, method.__name__, method)
    if cls.__dict__.get("__doc__") is None:
        cls.__doc__ = cls.__name__ + _signature(fields)
    return cls


def _signature(fields: dict[str, dataclasses.Field]) -> str:
    """``(span: 'Span', text: 'str')``: the text ``dataclass`` takes from ``inspect.signature``."""
    parts = [
        f"{n}: {f.type!r}" + ("" if f.default is dataclasses.MISSING else f" = {f.default!r}")
        for n, f in fields.items()
    ]
    return "(" + ", ".join(parts) + ")"


def _init(self, *args: Any, **kwargs: Any) -> None:
    names = self._node_names
    setter = object.__setattr__
    if len(args) > len(names):
        raise TypeError(
            f"{type(self).__qualname__}.__init__() takes {len(names) + 1} positional arguments"
            f" but {len(args) + 1} were given"
        )
    for name, value in zip(names, args):
        setter(self, name, value)
    if len(args) == len(names) and not kwargs:
        return
    for name in names[: len(args)]:
        if name in kwargs:
            raise TypeError(f"{type(self).__qualname__}.__init__() got multiple values for argument '{name}'")
    defaults = self._node_defaults
    missing = []
    for name in names[len(args) :]:
        if name in kwargs:
            setter(self, name, kwargs.pop(name))
        elif name in defaults:
            setter(self, name, defaults[name])
        else:
            missing.append(name)
    if kwargs:
        raise TypeError(
            f"{type(self).__qualname__}.__init__() got an unexpected keyword argument '{next(iter(kwargs))}'"
        )
    if missing:
        raise TypeError(
            f"{type(self).__qualname__}.__init__() missing {len(missing)} required argument(s): "
            + ", ".join(f"'{n}'" for n in missing)
        )


_init.__name__ = "__init__"


def _repr(self) -> str:
    inner = ", ".join(f"{n}={getattr(self, n)!r}" for n in self._node_names)
    return f"{type(self).__qualname__}({inner})"


_repr.__name__ = "__repr__"


def _eq(self, other: Any) -> Any:
    if other.__class__ is self.__class__:
        return self._node_values(self) == self._node_values(other)
    return NotImplemented


_eq.__name__ = "__eq__"


def _hash(self) -> int:
    return hash(self._node_values(self))


_hash.__name__ = "__hash__"


def _setattr(self, name: str, value: Any) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")


_setattr.__name__ = "__setattr__"


def _delattr(self, name: str) -> None:
    raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")


_delattr.__name__ = "__delattr__"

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
    names: list[Ident | Family]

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
)
