"""A problem's parse tree read straight into numbers: the numeric route's reader, without sympy.

It reads a declared subset of the language, chosen by a rule on the parsed statements alone: ``parameters``
that all have values (or ``--set`` ones), ``coordinates`` (families ``x[1..N]`` too), ``point``, ``point
P[i]``, ``let``, ``mass m at`` a point or a scalar position, ``rotor I angle a``, ``spring k between a and b``
(with or without ``length``), ``spring k stretch s``, ``torsion k angle a``, ``gravity g`` (down, or ``along``
a name), ``constraint a = b`` and ``for`` loops of these; expressions of numbers, names, ``+ - * / ^``,
``pi``, ``O``, ``sin cos tan exp log sqrt``, indices, vectors and components. Anything else raises
:class:`OutsideSubset` with the reason and its line, and the caller keeps the general (sympy) route: this
reader never guesses what a statement it does not know means, and it validates nothing the general route
reports (units, dimensions, names), so an error is always the general route's to give.

Why it is over 400 lines: it is one job, reading the subset statement by statement (with the bound on how
far families and loops may expand beside the loops it bounds); its parts are used nowhere else.

Expressions become a small graph of tuples, shared where the text shares them (``P[i-1]``): ``("c", x)`` a
number, ``("q", j)`` coordinate j, ``("+", a, b)``, ``("*", a, b)``, ``("^", a, p)`` with a number p, and
``("f", name, a)``. Numbers are folded exactly (fractions) where the text is exact, as the general route's
rationals are.

>>> from vibcalc.errors import Source
>>> from vibcalc.lang.syntax import parse
>>> problem = read(parse(Source("s", "coordinates: x\\nparameters: k = 2\\nmass 1 at x\\nspring k stretch x")))
>>> (problem.coordinates, problem.springs[0][0])
(('x',), 2.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from vibcalc.errors import Source, Span, VibcalcError
from vibcalc.lang import nodes as syn
from vibcalc.lang.syntax import parse_expression

Expr = tuple  # a node of the numeric graph (the module's docstring)
Vector = tuple  # of Expr; () is the origin, which takes the dimension of what it meets

_FUNCTIONS = {"sin", "cos", "tan", "exp", "log", "sqrt"}
_STATEMENTS = {
    "parameters", "coordinates", "point", "point_item", "let", "mass", "rotor", "spring_between", "spring_stretch",
    "torsion", "gravity", "constraint", "for_loop",
}  # fmt: skip


EXPANSION_BOUND = 10_000  # family members and loop passes read at most: beyond, the general route (which bounds them)


class OutsideSubset(Exception):
    """What the numeric reader does not read, and where: the general route answers this problem."""

    def __init__(self, reason: str, span: Span | None = None):
        super().__init__(reason if span is None else f"line {span.line}: {reason}")
        self.reason = reason
        self.span = span


@dataclass(frozen=True)
class NumericProblem:
    """The problem in numbers: coordinates in order, each mass with its position (a vector or a scalar
    Expr), each spring's stiffness with its stretch, the gravity's g (None without gravity)."""

    title: str | None
    coordinates: tuple[str, ...]
    masses: tuple[tuple[float, Vector | Expr, bool], ...]  # (mass, position, whether a vector)
    springs: tuple[tuple[float, Expr], ...]  # (stiffness, stretch); torsion springs too
    gravity: float | None
    # what the numeric route's rule reads (vibcalc.numeric.freq): each parameter's value as given (exact where the
    # text is), the parameters no statement reads, each mass and g as given
    parameters: tuple[tuple[str, Fraction | float], ...] = ()
    unused: tuple[str, ...] = ()
    exact_masses: tuple[Fraction | float, ...] = ()
    exact_gravity: Fraction | float | None = None
    # what the linear rule reads (vibcalc.numeric.linear): each spring's stiffness as given, each rotor's
    # (inertia as given, angle), each constraint's (lhs, rhs; lhs 0 unless a coordinate's name as written),
    # the name gravity is ``along`` (None: down), and whether an exact 0 multiplied an expression of the
    # coordinates away (sympy keeps a parameter's product)
    exact_stiffness: tuple[Fraction | float, ...] = ()
    rotors: tuple[tuple[Fraction | float, Expr], ...] = ()
    constraints: tuple[tuple[Expr, Expr], ...] = ()
    gravity_along: str | None = None
    annihilated: bool = False


def constant(x: Fraction | float) -> Expr:
    return ("c", x)


def is_constant(e: Expr) -> bool:
    return e[0] == "c"


def value_of(e: Expr) -> float:
    """The number of a constant Expr (``OutsideSubset`` if it holds a coordinate)."""
    if not is_constant(e):
        raise OutsideSubset("a number was expected, not an expression of the coordinates")
    return float(e[1])


def add(a: Expr, b: Expr) -> Expr:
    if is_constant(a) and is_constant(b):
        return constant(a[1] + b[1])
    if is_constant(a) and a[1] == 0:
        return b
    if is_constant(b) and b[1] == 0:
        return a
    return ("+", a, b)


def mul(a: Expr, b: Expr) -> Expr:
    if is_constant(a) and is_constant(b):
        return constant(a[1] * b[1])
    for one, other in ((a, b), (b, a)):
        if is_constant(one) and one[1] == 1:
            return other
        if is_constant(one) and one[1] == 0:
            return constant(Fraction(0))
    return ("*", a, b)


def power(a: Expr, p: Expr) -> Expr:
    if not is_constant(p):
        raise OutsideSubset("a power whose exponent holds a coordinate")
    exponent = p[1]
    if is_constant(a):
        base = a[1]
        if isinstance(base, Fraction) and isinstance(exponent, Fraction) and exponent.denominator == 1:
            if base == 0 and exponent < 0:
                raise OutsideSubset("division by zero")
            return constant(base ** int(exponent))
        if base < 0 and float(exponent) != int(float(exponent)):
            raise OutsideSubset("a power that is not real")
        return constant(float(base) ** float(exponent))
    return ("^", a, float(exponent))


def function(name: str, a: Expr) -> Expr:
    if name == "sqrt":
        return power(a, constant(Fraction(1, 2)))
    if is_constant(a):
        x = float(a[1])
        if name == "sin" and a[1] == 0:
            return constant(Fraction(0))
        if name in ("cos", "exp") and a[1] == 0:
            return constant(Fraction(1))
        return constant({"sin": math.sin, "cos": math.cos, "tan": math.tan, "exp": math.exp, "log": math.log}[name](x))
    return ("f", name, a)


class _Reader:
    """Reads the statements in order into names (constants, coordinates, lets, points) and elements."""

    def __init__(self, program: syn.Program, overrides: dict[str, str]):
        self.program = program
        self.overrides = dict(overrides)
        self.names: dict[str, Any] = {}  # name -> Expr (numbers, coordinates, lets) or Vector (points)
        self.point_names: set[str] = set()
        self.families: dict[tuple[str, int], Any] = {}  # (family, index) -> coordinate Expr or point Vector
        self.coordinates: list[str] = []
        self.masses: list = []
        self.springs: list = []
        self.gravity: float | None = None
        self.parameters: list[tuple[str, Fraction | float]] = []
        self.read_names: set[str] = set()
        self.exact_masses: list[Fraction | float] = []
        self.exact_gravity: Fraction | float | None = None
        self.exact_stiffness: list[Fraction | float] = []
        self.rotors: list[tuple[Fraction | float, Expr]] = []
        self.constraints: list[tuple[Expr, Expr]] = []
        self.gravity_along: str | None = None
        self.annihilated = False
        self.expanded = 0  # family members and loop passes so far (at most EXPANSION_BOUND)

    # ---- statements ------------------------------------------------------------------------------

    def read(self) -> NumericProblem:
        for statement in self.program.statements:
            self.statement(statement)
        if self.overrides:
            name = next(iter(self.overrides))
            raise OutsideSubset(f"--set {name}: not a parameter read here")
        if not self.coordinates:
            raise OutsideSubset("no coordinates")
        unused = tuple(name for name, _ in self.parameters if name not in self.read_names)
        return NumericProblem(
            self.program.title,
            tuple(self.coordinates),
            tuple(self.masses),
            tuple(self.springs),
            self.gravity,
            tuple(self.parameters),
            unused,
            tuple(self.exact_masses),
            self.exact_gravity,
            tuple(self.exact_stiffness),
            tuple(self.rotors),
            tuple(self.constraints),
            self.gravity_along,
            self.annihilated,
        )

    def statement(self, st: syn.Statement) -> None:
        if st.kind not in _STATEMENTS:
            raise OutsideSubset(f"'{st.kind.replace('_', ' ')}' statements are read by the general route", st.span)
        if st.kind != "gravity" and getattr(st, "along", None) is not None:
            raise OutsideSubset("'along' is read by the general route", st.span)
        getattr(self, "_" + st.kind)(st)

    def _parameters(self, st: syn.Parameters) -> None:
        for binding in st.bindings:
            if binding.name in self.overrides:
                text = self.overrides.pop(binding.name)
                try:
                    node = parse_expression(text, Source(f"--set {binding.name}={text}", text))
                except VibcalcError:
                    raise OutsideSubset(f"--set {binding.name}: its value does not read", st.span) from None
            elif binding.value is None:
                raise OutsideSubset(f"the parameter {binding.name} has no value", binding.span)
            else:
                node = binding.value
            value = self.expr(node)
            if not is_constant(value):
                raise OutsideSubset(f"the parameter {binding.name} is not a number", binding.span)
            self.declare(binding.name, value, binding.span)
            self.parameters.append((binding.name, value[1]))

    def _coordinates(self, st: syn.Coordinates) -> None:
        for item in st.names:
            if isinstance(item, syn.Ranged):  # its equilibria outside the range are left out: the general route's
                raise OutsideSubset("a coordinate declared with a sign", item.span)
            if isinstance(item, syn.Family):
                first, last = self.whole(item.first), self.whole(item.last)
                self.expand(last - first + 1, st.span)
                for k in range(first, last + 1):
                    coordinate = self.coordinate(f"{item.id}{k}", item.span)
                    self.families[(item.id, k)] = coordinate
            else:
                self.coordinate(item.id, item.span)

    def coordinate(self, name: str, span: Span) -> Expr:
        q = ("q", len(self.coordinates))
        self.declare(name, q, span)
        self.coordinates.append(name)
        return q

    def _let(self, st: syn.Let) -> None:
        self.declare(st.name.id, self.value(st.expr), st.name.span)

    def _point(self, st: syn.Point) -> None:
        self.declare(st.name.id, self.vector(st.expr), st.name.span)
        self.point_names.add(st.name.id)

    def _point_item(self, st: syn.PointItem) -> None:
        key = (st.name.id, self.whole(st.index))
        if key in self.families or st.name.id in self.names:
            raise OutsideSubset("a point given twice", st.span)
        self.families[key] = self.vector(st.expr)

    def _mass(self, st: syn.Mass) -> None:
        given = self.value(st.mass)
        mass = value_of(given)
        at = self.value(st.at)
        self.exact_masses.append(given[1])
        self.masses.append((mass, at, _is_vector(at)))

    def _rotor(self, st: syn.Rotor) -> None:
        given = self.value(st.inertia)
        value_of(given)
        self.rotors.append((given[1], self.scalar(st.angle)))

    def _constraint(self, st: syn.Constraint) -> None:
        lhs, rhs = self.scalar(st.lhs), self.scalar(st.rhs)
        # a coordinate as written (``theta``, ``x[2]``): sympy's side is then that coordinate alone, while
        # ``p*theta`` with p = 1, or a let, may fold to it here and not there
        written = isinstance(st.lhs, syn.Index) or (isinstance(st.lhs, syn.Name) and st.lhs.id in self.coordinates)
        self.constraints.append((lhs if written else constant(Fraction(0)), rhs))

    def stiffness(self, node: syn.Node) -> float:
        given = self.value(node)
        k = value_of(given)
        self.exact_stiffness.append(given[1])
        return k

    def _spring_between(self, st: syn.SpringBetween) -> None:
        k = self.stiffness(st.stiffness)
        a, b = self.value(st.a), self.value(st.b)
        a_vector, b_vector = _is_vector(a), _is_vector(b)
        if a_vector != b_vector:
            raise OutsideSubset("a spring between a point and a scalar position", st.span)
        if a_vector:
            dim = max(len(a), len(b))
            diff = [add(y, mul(constant(Fraction(-1)), x)) for x, y in zip(_padded(a, dim), _padded(b, dim))]
            total: Expr = constant(Fraction(0))
            for d in diff:
                total = add(total, power(d, constant(Fraction(2))))
            length = power(total, constant(Fraction(1, 2)))
        else:
            length = add(b, mul(constant(Fraction(-1)), a))
        if st.length is not None:
            natural = self.value(st.length)
            if not is_constant(natural):
                raise OutsideSubset("a natural length that holds a coordinate", st.span)
        else:
            natural = constant(reference_value(length))
        self.springs.append((k, add(length, mul(constant(Fraction(-1)), natural))))

    def _spring_stretch(self, st: syn.SpringStretch) -> None:
        self.springs.append((self.stiffness(st.stiffness), self.scalar(st.stretch)))

    def _torsion(self, st: syn.Torsion) -> None:
        self.springs.append((self.stiffness(st.stiffness), self.scalar(st.angle)))

    def _gravity(self, st: syn.Gravity) -> None:
        if self.gravity is not None:
            raise OutsideSubset("gravity given twice", st.span)
        if st.along is not None:
            if not isinstance(st.along, syn.Name):
                raise OutsideSubset("'along' a direction that is not a name is read by the general route", st.span)
            self.gravity_along = st.along.id
        given = self.value(st.g)
        self.gravity = value_of(given)
        self.exact_gravity = given[1]

    def _for_loop(self, st: syn.ForLoop) -> None:
        first, last = self.whole(st.first), self.whole(st.last)
        self.expand(last - first + 1, st.span)
        if st.var.id in self.names:
            raise OutsideSubset("a loop variable that hides a name", st.span)
        for k in range(first, last + 1):
            self.names[st.var.id] = constant(Fraction(k))
            try:
                self.statement(st.body)
            finally:
                del self.names[st.var.id]

    def expand(self, count: int, span: Span) -> None:
        """Count ``count`` more members or passes; OutsideSubset past :data:`EXPANSION_BOUND`, before any is
        read, so that a hostile size costs nothing here (the general route gives its error)."""
        self.expanded += max(count, 0)
        if self.expanded > EXPANSION_BOUND:
            raise OutsideSubset(f"families and loops expand to more than {EXPANSION_BOUND} members", span)

    # ---- names and expressions -------------------------------------------------------------------

    def declare(self, name: str, value: Any, span: Span) -> None:
        if name in self.names or name in ("O", "pi", "t", "E"):
            raise OutsideSubset(f"the name {name} is given twice or reserved", span)
        self.names[name] = value

    def whole(self, node: syn.Node) -> int:
        e = self.expr(node)
        if not is_constant(e) or not isinstance(e[1], Fraction) or e[1].denominator != 1:
            raise OutsideSubset("a whole number was expected", node.span)
        return int(e[1])

    def scalar(self, node: syn.Node) -> Expr:
        e = self.value(node)
        if _is_vector(e):
            raise OutsideSubset("a vector where a scalar was expected", node.span)
        return e

    def vector(self, node: syn.Node) -> Vector:
        v = self.value(node)
        if not _is_vector(v):
            raise OutsideSubset("a scalar where a point was expected", node.span)
        return v

    def expr(self, node: syn.Node) -> Expr:
        return self.scalar(node)

    def value(self, node: syn.Node) -> Any:
        """An Expr, or a Vector (a tuple of Expr, () for the origin)."""
        if isinstance(node, syn.Number):
            try:
                return constant(Fraction(node.text))
            except ValueError:
                raise OutsideSubset("a number that does not read", node.span) from None
        if isinstance(node, syn.Name):
            if node.id == "pi":
                return constant(math.pi)
            if node.id == "O":
                return ()
            if node.id not in self.names:
                raise OutsideSubset(f"the name {node.id} is not known here", node.span)
            self.read_names.add(node.id)
            return self.names[node.id]
        if isinstance(node, syn.Index):
            key = (node.id, self.whole(node.index))
            if key not in self.families:
                raise OutsideSubset(f"{node.id}[{key[1]}] is not known here", node.span)
            return self.families[key]
        if isinstance(node, syn.Neg):
            return _scaled(self.value(node.operand), constant(Fraction(-1)))
        if isinstance(node, syn.BinOp):
            return self.binop(node)
        if isinstance(node, syn.Call):
            if node.func not in _FUNCTIONS or len(node.args) != 1:
                raise OutsideSubset(f"the function {node.func} is read by the general route", node.span)
            return function(node.func, self.scalar(node.args[0]))
        if isinstance(node, syn.Vector):
            if len(node.items) not in (2, 3):
                raise OutsideSubset("a vector of 2 or 3 components was expected", node.span)
            return tuple(self.scalar(item) for item in node.items)
        if isinstance(node, syn.Component):
            v = self.vector(node.operand)
            axis = {"x": 0, "y": 1, "z": 2}.get(node.axis)
            if axis is None:
                raise OutsideSubset(f"the component .{node.axis}", node.span)
            return v[axis] if axis < len(v) else constant(Fraction(0))
        raise OutsideSubset(f"{type(node).__name__} is read by the general route", node.span)

    def binop(self, node: syn.BinOp) -> Any:
        a, b = self.value(node.left), self.value(node.right)
        if (node.op in "*/" and _zeros(a) and _variable(b)) or (node.op == "*" and _zeros(b) and _variable(a)):
            self.annihilated = True
        if node.op in "+-":
            if node.op == "-":
                b = _scaled(b, constant(Fraction(-1)))
            if _is_vector(a) and _is_vector(b):
                dim = max(len(a), len(b))
                return tuple(add(x, y) for x, y in zip(_padded(a, dim), _padded(b, dim)))
            if _is_vector(a) or _is_vector(b):
                raise OutsideSubset("a vector and a scalar added", node.span)
            return add(a, b)
        if node.op == "*":
            if _is_vector(a) and _is_vector(b):
                raise OutsideSubset("two vectors multiplied", node.span)
            if _is_vector(a):
                return _scaled(a, b)
            return _scaled(b, a)
        if _is_vector(b):
            raise OutsideSubset("a division by a vector", node.span)
        if node.op == "/":
            if is_constant(b) and b[1] == 0:
                raise OutsideSubset("a division by zero", node.span)
            return _scaled(a, power(b, constant(Fraction(-1))))
        if node.op == "^":
            if _is_vector(a):
                raise OutsideSubset("a power of a vector", node.span)
            return power(a, b)
        raise OutsideSubset(f"the operator {node.op}", node.span)


def _zeros(v: Any) -> bool:
    """Whether ``v`` is 0 or a vector with a 0 component: times an expression of the coordinates, that folds
    to 0 here, while sympy keeps a parameter's product (``p*x`` with p = 0) and with it the coordinate."""
    return any(is_constant(x) and x[1] == 0 for x in v) if _is_vector(v) else is_constant(v) and v[1] == 0


def _variable(v: Any) -> bool:
    """Whether ``v`` (an Expr or a Vector) holds a coordinate."""
    return any(not is_constant(x) for x in v) if _is_vector(v) else not is_constant(v)


def _is_vector(v: Any) -> bool:
    return isinstance(v, tuple) and (not v or isinstance(v[0], tuple))


def _padded(v: Vector, dim: int) -> Vector:
    return tuple(v) + (constant(Fraction(0)),) * (dim - len(v))


def _scaled(v: Any, c: Expr) -> Any:
    if _is_vector(v):
        return tuple(mul(c, x) for x in v)
    return mul(c, v)


def held(e: Expr) -> set[int]:
    """The coordinates the graph of ``e`` holds (sympy's expression of the same text holds these or fewer:
    it may cancel ``x - x``; the reader's folding drops one only where an exact 0 multiplies it).

    >>> sorted(held(("+", ("q", 2), ("^", ("q", 0), 2.0))))
    [0, 2]
    """
    kind = e[0]
    if kind == "q":
        return {e[1]}
    if kind in ("+", "*"):
        return held(e[1]) | held(e[2])
    if kind in ("^", "f"):
        return held(e[1] if kind == "^" else e[2])
    return set()


def reference_value(e: Expr) -> float | Fraction:
    """``e`` with every coordinate 0 (the reference configuration a spring's natural length is taken in)."""
    kind = e[0]
    if kind == "c":
        return e[1]
    if kind == "q":
        return Fraction(0)
    if kind == "+":
        return reference_value(e[1]) + reference_value(e[2])
    if kind == "*":
        return reference_value(e[1]) * reference_value(e[2])
    if kind == "^":
        return value_of(power(constant(reference_value(e[1])), constant(e[2])))
    return value_of(function(e[1], constant(reference_value(e[2]))))


def read(program: syn.Program, overrides: dict[str, str] | None = None) -> NumericProblem:
    """The problem in numbers, or :class:`OutsideSubset` (the general route answers it)."""
    return _Reader(program, overrides or {}).read()
