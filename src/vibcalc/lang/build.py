"""Build the :class:`~vibcalc.model.Problem` from the syntax tree.

Expressions are built from whitelisted sympy constructors only; user text is
never handed to ``sympify`` or ``eval``. Every name is resolved here, so a
mistake is reported at its exact place with a hint.
"""

from __future__ import annotations

import difflib
import math
from fractions import Fraction

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import ProblemWarning, Source, Span, VibcalcError
from vibcalc.lang import syntax as syn

TIME = sp.Symbol("t")
MAX_EXPONENT = 1000  # |n| in x^n
MAX_NUMBER_DIGITS = 60
MAX_RESULT_DIGITS = 2000  # a number^number may not grow past this

RESERVED = {"O": "the origin", "t": "time", "pi": "the number π"}


def _inertia(factor):
    return lambda mass, radius: factor * mass * radius**2


SCALAR_FUNCTIONS = {
    "sqrt": sp.sqrt,
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "asin": sp.asin,
    "acos": sp.acos,
    "atan": sp.atan,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "exp": sp.exp,
    "log": sp.log,
    "abs": sp.Abs,
}
TWO_ARGUMENT_FUNCTIONS = {
    "atan2": sp.atan2,
    # inertias from the tables: (mass, length or radius)
    "rod": _inertia(sp.Rational(1, 12)),
    "rod_end": _inertia(sp.Rational(1, 3)),
    "disc": _inertia(sp.Rational(1, 2)),
    "cylinder": _inertia(sp.Rational(1, 2)),
    "ring": _inertia(sp.Integer(1)),
    "sphere": _inertia(sp.Rational(2, 5)),
    "shell": _inertia(sp.Rational(2, 3)),
}
GEOMETRY_FUNCTIONS = {"dist": 2, "norm": 1, "dot": 2}
ALL_FUNCTIONS = set(SCALAR_FUNCTIONS) | set(TWO_ARGUMENT_FUNCTIONS) | set(GEOMETRY_FUNCTIONS)
AXES = {"x": 0, "y": 1, "z": 2}


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _describe(value) -> str:
    return "a point or vector" if isinstance(value, m.Vec) else "a number"


def parameter_symbol(name: str, value=None) -> sp.Symbol:
    """A parameter's symbol. Without a value it is taken as positive (masses,
    lengths, stiffnesses), which lets sympy simplify √(k²) to k; with a value,
    the sign of the value decides, so symbolic work stays true for it."""
    if value is None or value > 0:
        return sp.Symbol(name, positive=True)
    if value < 0:
        return sp.Symbol(name, negative=True)
    return sp.Symbol(name, real=True)


class _Entry:
    __slots__ = ("kind", "value", "span")

    def __init__(self, kind: str, value, span: Span):
        self.kind = kind  # coordinate, parameter, let, point
        self.value = value
        self.span = span


class Builder:
    def __init__(self, program: syn.Program, overrides: dict[str, str] | None = None,
                 about: dict[str, str] | None = None):
        self.program = program
        self.source = program.source
        self.names: dict[str, _Entry] = {}
        self.declared_later: dict[str, Span] = {}
        self.overrides = dict(overrides or {})
        self.about_overrides = dict(about or {})
        self.coordinates: list[m.Coordinate] = []
        self.parameters: list[m.Parameter] = []
        self.points: list[m.Point] = []
        self.elements: list[m.Element] = []
        self.constraints: list[m.Constraint] = []
        self.about: dict[str, sp.Expr] = {}
        self.about_span: Span | None = None
        self.dimension: int | None = None
        self.dimension_span: Span | None = None
        self.warnings: list[ProblemWarning] = []

    # ---------------------------------------------------------------- errors
    def error(self, message: str, span: Span | None, **kw) -> VibcalcError:
        return VibcalcError(message, span, source=self.source, **kw)

    def text(self, statement: syn.Statement) -> str:
        return self.source.line(statement.span.line).split("#")[0].strip()

    # ----------------------------------------------------------------- names
    def declare(self, name: str, span: Span, kind: str, value) -> None:
        if name in RESERVED:
            raise self.error(
                f"'{name}' is predefined ({RESERVED[name]}) and cannot be redefined",
                span,
                hint="choose another name",
            )
        if name in ALL_FUNCTIONS:
            raise self.error(
                f"'{name}' is the name of a function and cannot be redefined",
                span,
                hint="choose another name",
            )
        if name in self.names:
            first = self.names[name]
            raise self.error(
                f"'{name}' is declared twice",
                span,
                hint=f"it is already a {first.kind} on line {first.span.line}",
            )
        self.names[name] = _Entry(kind, value, span)

    def undefined(self, name: str, span: Span) -> VibcalcError:
        if name in self.declared_later:
            line = self.declared_later[name].line
            return self.error(
                f"'{name}' is used before it is defined",
                span,
                hint=f"it is defined on line {line}; move that line up",
            )
        candidates = list(self.names) + list(RESERVED)
        close = difflib.get_close_matches(name, candidates, n=1, cutoff=0.5)
        if close:
            hint = f"did you mean '{close[0]}'?"
        else:
            hint = "declare it in 'parameters:' or 'coordinates:', or define it with 'let' or 'point'"
        return self.error(f"undefined name '{name}'", span, hint=hint)

    # ----------------------------------------------------------- expressions
    def number(self, node: syn.Number):
        digits = node.text.lower().split("e")[0].replace(".", "").lstrip("0")
        exponent = int(node.text.lower().split("e")[1]) if "e" in node.text.lower() else 0
        if len(digits) > MAX_NUMBER_DIGITS or abs(exponent) > 300:
            raise self.error(
                "number is too large or too precise",
                node.span,
                hint=f"at most {MAX_NUMBER_DIGITS} digits and exponents up to e300",
            )
        value = Fraction(node.text)
        return sp.Rational(value.numerator, value.denominator)

    def expr(self, node):
        """Evaluate a syntax node to a sympy expression or a :class:`Vec`."""
        method = getattr(self, "_expr_" + type(node).__name__)
        return method(node)

    def _expr_Number(self, node):
        return self.number(node)

    def _expr_Name(self, node: syn.Name):
        name = node.id
        if name == "pi":
            return sp.pi
        if name == "t":
            return TIME
        if name == "O":
            return m.Vec(())
        entry = self.names.get(name)
        if entry is None:
            if name in ALL_FUNCTIONS:
                raise self.error(
                    f"'{name}' is a function and needs arguments",
                    node.span,
                    hint=f"write {name}(...)",
                )
            raise self.undefined(name, node.span)
        return entry.value

    def _expr_Vector(self, node: syn.Vector):
        items = []
        for item in node.items:
            value = self.expr(item)
            if isinstance(value, m.Vec):
                raise self.error(
                    "a component of a vector must be a number, not a point",
                    item.span,
                    hint="write points as (x, y) with scalar components",
                )
            items.append(value)
        if len(items) > 3:
            raise self.error(
                f"a point has 2 or 3 components, not {len(items)}", node.span
            )
        return m.Vec(tuple(items))

    def _expr_Neg(self, node: syn.Neg):
        value = self.expr(node.operand)
        if isinstance(value, m.Vec):
            return m.Vec(tuple(-c for c in value.components))
        return -value

    def _combine_vectors(self, node, left: m.Vec, right: m.Vec, sign: int) -> m.Vec:
        if not left.components:
            return right if sign > 0 else m.Vec(tuple(-c for c in right.components))
        if not right.components:
            return left
        if len(left.components) != len(right.components):
            raise self.error(
                f"cannot combine a {len(left.components)}-D and a {len(right.components)}-D vector",
                node.span,
                hint="all points of a problem are either 2-D or 3-D",
            )
        return m.Vec(tuple(a + sign * b for a, b in zip(left.components, right.components)))

    def _expr_BinOp(self, node: syn.BinOp):
        left = self.expr(node.left)
        right = self.expr(node.right)
        lvec, rvec = isinstance(left, m.Vec), isinstance(right, m.Vec)
        op = node.op
        if op in "+-":
            if lvec and rvec:
                return self._combine_vectors(node, left, right, 1 if op == "+" else -1)
            if lvec or rvec:
                raise self.error(
                    f"cannot {'add' if op == '+' else 'subtract'} {_describe(left)} and {_describe(right)}",
                    node.span,
                    hint="use P.x, P.y or P.z for a point's components",
                )
            return left + right if op == "+" else left - right
        if op == "*":
            if lvec and rvec:
                raise self.error(
                    "cannot multiply two vectors", node.span, hint="use dot(u, v)"
                )
            if lvec:
                return m.Vec(tuple(c * right for c in left.components))
            if rvec:
                return m.Vec(tuple(left * c for c in right.components))
            return left * right
        if op == "/":
            if rvec:
                raise self.error("cannot divide by a vector", node.right.span)
            if right == 0:
                raise self.error("division by zero", node.right.span)
            if lvec:
                return m.Vec(tuple(c / right for c in left.components))
            return left / right
        # power
        if lvec or rvec:
            raise self.error(
                "cannot raise a vector to a power, or by one",
                node.span,
                hint="use norm(v)^2 or dot(v, v)",
            )
        return self.power(node, left, right)

    def power(self, node: syn.BinOp, base, exponent):
        if exponent.is_number:
            value = complex(exponent.evalf(20))
            if abs(value) > MAX_EXPONENT:
                raise self.error(
                    f"exponent is too large (|exponent| ≤ {MAX_EXPONENT})",
                    node.right.span,
                    hint="vibcalc bounds powers so that an expression cannot hang it",
                )
            if base.is_number and base != 0:
                size = abs(value.real) * abs(math.log10(abs(complex(base.evalf(20)))) or 1)
                if size > MAX_RESULT_DIGITS:
                    raise self.error(
                        "this power is too large to compute", node.span,
                        hint=f"results are bounded to about 10^{MAX_RESULT_DIGITS}",
                    )
            if base == 0 and value.real < 0:
                raise self.error("division by zero (0 to a negative power)", node.span)
        return sp.Pow(base, exponent)

    def _expr_Call(self, node: syn.Call):
        name = node.func
        args = [self.expr(a) for a in node.args]
        wanted = (
            1 if name in SCALAR_FUNCTIONS
            else 2 if name in TWO_ARGUMENT_FUNCTIONS
            else GEOMETRY_FUNCTIONS.get(name)
        )
        if wanted is None:
            close = difflib.get_close_matches(name, sorted(ALL_FUNCTIONS), n=1, cutoff=0.5)
            if name in self.names:
                hint = "multiplication is written with '*': " + f"{name}*(...)"
            elif close:
                hint = f"did you mean '{close[0]}'?"
            else:
                hint = "functions: " + ", ".join(sorted(ALL_FUNCTIONS))
            raise self.error(f"unknown function '{name}'", node.func_span, hint=hint)
        if len(args) != wanted:
            raise self.error(
                f"{name}() takes {_plural(wanted, 'argument')}, not {len(args)}",
                node.span,
            )
        if name in GEOMETRY_FUNCTIONS:
            return self.geometry(node, name, args)
        for arg, arg_node in zip(args, node.args):
            if isinstance(arg, m.Vec):
                raise self.error(
                    f"{name}() takes numbers, not a point or vector",
                    arg_node.span,
                    hint="use norm(v) or dist(A, B) for lengths",
                )
        if name in SCALAR_FUNCTIONS:
            if name == "log" and args[0] == 0:
                raise self.error("log(0) is undefined", node.span)
            return SCALAR_FUNCTIONS[name](args[0])
        return TWO_ARGUMENT_FUNCTIONS[name](*args)

    def geometry(self, node: syn.Call, name: str, args):
        for arg, arg_node in zip(args, node.args):
            if not isinstance(arg, m.Vec):
                raise self.error(
                    f"{name}() takes points or vectors, not a number",
                    arg_node.span,
                    hint="a point is written (x, y) or named with 'point'",
                )
        if name == "norm":
            return sp.sqrt(sum(c**2 for c in args[0].components))
        if name == "dist":
            diff = self._combine_vectors(node, args[1], args[0], -1)
            return sp.sqrt(sum(c**2 for c in diff.components))
        a, b = args
        if not a.components or not b.components:
            return sp.Integer(0)
        if len(a.components) != len(b.components):
            raise self.error("dot() of vectors of different dimensions", node.span)
        return sum(x * y for x, y in zip(a.components, b.components))

    def _expr_Component(self, node: syn.Component):
        value = self.expr(node.operand)
        if not isinstance(value, m.Vec):
            raise self.error(
                f"'.{node.axis}' takes a point or vector, not a number", node.operand.span
            )
        if node.axis not in AXES:
            raise self.error(
                f"unknown component '.{node.axis}'",
                node.axis_span,
                hint="components are .x, .y and .z",
            )
        index = AXES[node.axis]
        if not value.components:
            return sp.Integer(0)
        if index >= len(value.components):
            raise self.error(
                f"a {len(value.components)}-D point has no '.{node.axis}' component",
                node.axis_span,
            )
        return value.components[index]

    def _expr_Derivative(self, node: syn.Derivative):
        value = self.expr(node.operand)
        parts = value.components if isinstance(value, m.Vec) else (value,)
        moving = any(
            p.has(TIME) for p in parts
        )
        if not moving:
            params = sorted({str(s) for p in parts for s in p.free_symbols})
            if params:
                raise self.error(
                    f"derivative of a parameter ('{params[0]}' is constant in time)",
                    node.span,
                    hint="only coordinates and expressions of them change with time",
                )
            raise self.error("derivative of a constant", node.span)
        if isinstance(value, m.Vec):
            return m.Vec(tuple(sp.diff(c, TIME, node.order) for c in value.components))
        return sp.diff(value, TIME, node.order)

    # ------------------------------------------------------ typed evaluation
    def scalar(self, node, what: str, *, velocities=False, coordinates=True, time=True):
        value = self.expr(node)
        if isinstance(value, m.Vec):
            raise self.error(
                f"{what} must be a number, not a point or vector",
                node.span,
                hint="use P.x, norm(v) or dist(A, B) to get a number from points",
            )
        self.check_dependence(node, value, what, velocities, coordinates, time)
        return value

    def vector(self, node, what: str, *, time=True):
        value = self.expr(node)
        if not isinstance(value, m.Vec):
            raise self.error(
                f"{what} must be a point or vector, not a number",
                node.span,
                hint="a point is written (x, y) or (x, y, z), or named with 'point'",
            )
        for component in value.components:
            self.check_dependence(node, component, what, False, True, time)
        self.note_dimension(value, node.span)
        return value

    def position(self, node, what: str):
        value = self.expr(node)
        if isinstance(value, m.Vec):
            return self.vector(node, what)
        self.check_dependence(node, value, what, False, True, True)
        return value

    def check_dependence(self, node, value, what, velocities, coordinates, time):
        if not velocities and value.has(sp.Derivative):
            raise self.error(
                f"{what} cannot depend on velocities",
                node.span,
                hint="velocities (x') belong in 'kinetic', 'damper ... rate' and forces",
            )
        if not coordinates:
            moving = [f for f in value.atoms(sp.core.function.AppliedUndef)]
            if moving:
                raise self.error(
                    f"{what} cannot depend on the coordinate '{moving[0].func.__name__}'",
                    node.span,
                )
        if not time and value.has(TIME):
            raise self.error(f"{what} cannot depend on time", node.span)

    def note_dimension(self, vec: m.Vec, span: Span) -> None:
        dim = vec.dimension
        if dim is None:
            return
        if dim < 2:
            raise self.error(
                "a point has 2 or 3 components",
                span,
                hint="a position along one line is written as a number, e.g. 'mass m at x'",
            )
        if self.dimension is None:
            self.dimension, self.dimension_span = dim, span
        elif dim != self.dimension:
            raise self.error(
                f"this point is {dim}-D but the problem is {self.dimension}-D",
                span,
                hint=f"the first {self.dimension}-D point is on line {self.dimension_span.line}",
            )

    def constant(self, node, what: str):
        """A parameter value or an 'about' value: no coordinates, no time."""
        value = self.expr(node)
        if isinstance(value, m.Vec):
            raise self.error(f"{what} must be a number, not a point", node.span)
        moving = value.atoms(sp.core.function.AppliedUndef)
        if moving or value.has(sp.Derivative):
            name = next(iter(moving)).func.__name__ if moving else "a velocity"
            raise self.error(
                f"{what} refers to the coordinate '{name}'",
                node.span,
                hint="a value must be a constant expression of numbers and parameters",
            )
        if value.has(TIME):
            raise self.error(f"{what} cannot depend on time", node.span)
        return value

    # ------------------------------------------------------------ statements
    def build(self) -> m.Problem:
        for statement in self.program.statements:
            for name, span in self.defined_names(statement):
                self.declared_later.setdefault(name, span)
        for statement in self.program.statements:
            handler = getattr(self, "stmt_" + statement.kind)
            handler(statement)
        if not self.coordinates:
            raise self.error(
                "the problem declares no coordinates",
                None,
                hint="start with a line such as 'coordinates: x, theta' (see 'vibcalc examples')",
            )
        self.check_overrides()
        self.apply_about_overrides()
        self.check_coordinates_used()
        self.check_gravity()
        return m.Problem(
            source=self.source,
            title=self.program.title,
            time=TIME,
            coordinates=self.coordinates,
            parameters=self.parameters,
            points=self.points,
            elements=self.elements,
            constraints=self.constraints,
            about=self.about,
            about_span=self.about_span,
            dimension=self.dimension,
            warnings=self.warnings,
        )

    @staticmethod
    def defined_names(statement: syn.Statement):
        if statement.kind == "coordinates":
            yield from statement.parts["names"]
        elif statement.kind == "parameters":
            for binding in statement.parts["bindings"]:
                yield binding.name, binding.span
        elif statement.kind in ("let", "point"):
            yield statement.parts["name"]

    def stmt_coordinates(self, st: syn.Statement) -> None:
        for name, span in st.parts["names"]:
            symbol = sp.Function(name)(TIME)
            self.declare(name, span, "coordinate", symbol)
            self.coordinates.append(m.Coordinate(name, symbol, span))

    def stmt_parameters(self, st: syn.Statement) -> None:
        for binding in st.parts["bindings"]:
            value = None
            if binding.name in self.overrides:
                value = self.override_value(binding.name)
            elif binding.value is not None:
                value = self.parameter_value(binding.value, binding.name)
            symbol = parameter_symbol(binding.name, value)
            self.declare(binding.name, binding.span, "parameter", symbol)
            self.parameters.append(m.Parameter(binding.name, symbol, value, binding.span))

    def parameter_value(self, node, name: str):
        value = self.constant(node, f"the value of '{name}'")
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        missing = sorted(
            str(s) for s in value.free_symbols if s not in values
        )
        if missing:
            raise self.error(
                f"the value of '{name}' refers to '{missing[0]}', which has no value",
                node.span,
                hint=f"give '{missing[0]}' a value first, or leave '{name}' without one",
            )
        value = value.subs(values) if values else value
        number = complex(value.evalf(30))
        if abs(number.imag) > 1e-12 * max(1.0, abs(number.real)) or not math.isfinite(number.real):
            raise self.error(
                f"the value of '{name}' is not a real number ({sp.sstr(value)})", node.span
            )
        return sp.nsimplify(value) if value.is_Float else value

    def override_value(self, name: str):
        """The value given on the command line (``--set name=text``)."""
        text = self.overrides[name]
        expression_source = Source(f"--set {name}={text}", text)
        saved, self.source = self.source, expression_source
        try:
            node = syn.parse_expression(text, expression_source)
            return self.parameter_value(node, name)
        except VibcalcError as exc:
            exc.source = expression_source
            raise
        finally:
            self.source = saved

    def check_overrides(self) -> None:
        known = [p.name for p in self.parameters]
        for name in self.overrides:
            if name not in known:
                close = difflib.get_close_matches(name, known, n=1)
                raise VibcalcError(
                    f"--set {name}=...: '{name}' is not a parameter of {self.source.name}",
                    hint=f"did you mean '{close[0]}'?" if close else
                    "its parameters are: " + (", ".join(known) or "none"),
                )

    def apply_about_overrides(self) -> None:
        """``--about name=value``: starting values that replace the file's 'about'."""
        for name, text in self.about_overrides.items():
            expression_source = Source(f"--about {name}={text}", text)
            entry = self.names.get(name)
            if entry is None or entry.kind != "coordinate":
                close = difflib.get_close_matches(name, [c.name for c in self.coordinates], n=1)
                raise VibcalcError(
                    f"--about {name}=...: '{name}' is not a coordinate of {self.source.name}",
                    hint=f"did you mean '{close[0]}'?" if close else
                    "its coordinates are: " + ", ".join(c.name for c in self.coordinates),
                )
            saved, self.source = self.source, expression_source
            try:
                node = syn.parse_expression(text, expression_source)
                self.about[name] = self.constant(node, f"the value of '{name}'")
            finally:
                self.source = saved

    def stmt_let(self, st: syn.Statement) -> None:
        name, span = st.parts["name"]
        value = self.expr(st.parts["expr"])
        if isinstance(value, m.Vec):
            self.note_dimension(value, st.parts["expr"].span)
        self.declare(name, span, "name", value)

    def stmt_point(self, st: syn.Statement) -> None:
        name, span = st.parts["name"]
        value = self.vector(st.parts["expr"], f"point {name}")
        self.declare(name, span, "point", value)
        self.points.append(m.Point(name, value, span))

    def stmt_mass(self, st: syn.Statement) -> None:
        mass = self.scalar(st.parts["mass"], "a mass", coordinates=False, time=False)
        position = self.position(st.parts["at"], "the position of a mass")
        self.elements.append(m.Mass(st.span, self.text(st), mass, position))

    def stmt_body(self, st: syn.Statement) -> None:
        p = st.parts
        mass = self.scalar(p["mass"], "a mass", coordinates=False, time=False)
        inertia = self.scalar(p["inertia"], "a moment of inertia", coordinates=False, time=False)
        position = self.position(p["at"], "the position of a body")
        angle = self.scalar(p["angle"], "the angle of a body")
        self.elements.append(m.Body(st.span, self.text(st), mass, inertia, position, angle))

    def stmt_rotor(self, st: syn.Statement) -> None:
        inertia = self.scalar(st.parts["inertia"], "a moment of inertia", coordinates=False, time=False)
        angle = self.scalar(st.parts["angle"], "the angle of a rotor")
        self.elements.append(m.Rotor(st.span, self.text(st), inertia, angle))

    def _between(self, st: syn.Statement):
        a = self.position(st.parts["a"], "an end point")
        b = self.position(st.parts["b"], "an end point")
        if isinstance(a, m.Vec) != isinstance(b, m.Vec):
            scalar_end = st.parts["a"] if not isinstance(a, m.Vec) else st.parts["b"]
            if not (isinstance(a, m.Vec) and not a.components) and not (
                isinstance(b, m.Vec) and not b.components
            ):
                raise self.error(
                    "the two ends must both be points or both be positions along a line",
                    scalar_end.span,
                )
            # O between a scalar position: the origin of the line
            a = sp.Integer(0) if isinstance(a, m.Vec) else a
            b = sp.Integer(0) if isinstance(b, m.Vec) else b
        along = None
        if "along" in st.parts:
            along = self.vector(st.parts["along"], "a direction", time=False)
            if not along.components or all(c == 0 for c in along.components):
                raise self.error("the direction is the zero vector", st.parts["along"].span)
            if not isinstance(a, m.Vec):
                raise self.error(
                    "'along' needs the ends to be points", st.parts["along"].span
                )
        return a, b, along

    def stmt_spring_between(self, st: syn.Statement) -> None:
        k = self.scalar(st.parts["stiffness"], "a stiffness", coordinates=False, time=False)
        a, b, along = self._between(st)
        length = None
        if "length" in st.parts:
            length = self.scalar(st.parts["length"], "a natural length", coordinates=False, time=False)
        self.elements.append(
            m.Spring(st.span, self.text(st), k, a=a, b=b, natural_length=length, along=along)
        )

    def stmt_spring_stretch(self, st: syn.Statement) -> None:
        k = self.scalar(st.parts["stiffness"], "a stiffness", coordinates=False, time=False)
        stretch = self.scalar(st.parts["stretch"], "the stretch of a spring")
        self.elements.append(m.Spring(st.span, self.text(st), k, stretch=stretch))

    def stmt_torsion(self, st: syn.Statement) -> None:
        k = self.scalar(st.parts["stiffness"], "a torsional stiffness", coordinates=False, time=False)
        angle = self.scalar(st.parts["angle"], "the twist of a torsion spring")
        self.elements.append(m.Torsion(st.span, self.text(st), k, angle))

    def stmt_damper_between(self, st: syn.Statement) -> None:
        c = self.scalar(st.parts["coefficient"], "a damping coefficient", coordinates=False, time=False)
        a, b, along = self._between(st)
        self.elements.append(m.Damper(st.span, self.text(st), c, a=a, b=b, along=along))

    def stmt_damper_rate(self, st: syn.Statement) -> None:
        c = self.scalar(st.parts["coefficient"], "a damping coefficient", coordinates=False, time=False)
        rate = self.scalar(st.parts["rate"], "the rate of a damper", velocities=True)
        if not rate.has(sp.Derivative):
            raise self.error(
                "the rate of a damper is a velocity",
                st.parts["rate"].span,
                hint="write the rate with a derivative, e.g. 'damper c rate x''",
            )
        self.elements.append(m.Damper(st.span, self.text(st), c, rate=rate))

    def stmt_cable(self, st: syn.Statement) -> None:
        tension = self.scalar(st.parts["tension"], "a tension", coordinates=False, time=False)
        a, b, _ = self._between(st)
        if not isinstance(a, m.Vec):
            raise self.error(
                "a cable joins two points",
                st.parts["a"].span,
                hint="write its ends as points, e.g. 'cable Tn between (0, 0) and P'",
            )
        self.elements.append(m.Cable(st.span, self.text(st), tension, a, b))

    def stmt_gravity(self, st: syn.Statement) -> None:
        if self.elements_of_kind(m.Gravity):
            first = self.elements_of_kind(m.Gravity)[0]
            raise self.error(
                "gravity is given twice",
                st.span,
                hint=f"the first is on line {first.span.line}",
            )
        g = self.scalar(st.parts["g"], "gravity", coordinates=False, time=False)
        node = st.parts.get("along")
        direction = line_axis = None
        if node is not None:
            direction, line_axis = self.gravity_direction(node)
        self.elements.append(
            m.Gravity(st.span, self.text(st), g, direction=direction, line_axis=line_axis)
        )

    def gravity_direction(self, node):
        # `along y` / `along -z`: an axis of the plane or space when not a name of ours
        sign, inner = 1, node
        if isinstance(node, syn.Neg):
            sign, inner = -1, node.operand
        if isinstance(inner, syn.Name) and inner.id in AXES and inner.id not in self.names:
            index = AXES[inner.id]
            dim = max(self.dimension or 2, index + 1)
            comps = [sp.Integer(0)] * dim
            comps[index] = sp.Integer(sign)
            vec = m.Vec(tuple(comps))
            self.note_dimension(vec, node.span)
            return vec, None
        value = self.expr(node)
        if isinstance(value, m.Vec):
            vec = self.vector(node, "the direction of gravity", time=False)
            if not vec.components or all(c == 0 for c in vec.components):
                raise self.error("the direction of gravity is the zero vector", node.span)
            return vec, None
        coords = {c.symbol for c in self.coordinates}
        if value in coords or (value.could_extract_minus_sign() and -value in coords):
            return None, value
        raise self.error(
            "gravity is along a direction vector, an axis, or a coordinate",
            node.span,
            hint="e.g. 'gravity g along (0, -1)', 'gravity g along -y' or 'gravity g along x'",
        )

    def elements_of_kind(self, kind):
        return [e for e in self.elements if isinstance(e, kind)]

    def stmt_kinetic(self, st: syn.Statement) -> None:
        expr = self.scalar(st.parts["expr"], "a kinetic energy", velocities=True)
        self.elements.append(m.EnergyTerm(st.span, self.text(st), "kinetic", expr))

    def stmt_potential(self, st: syn.Statement) -> None:
        expr = self.scalar(st.parts["expr"], "a potential energy")
        self.elements.append(m.EnergyTerm(st.span, self.text(st), "potential", expr))

    def stmt_force(self, st: syn.Statement) -> None:
        amplitude = self.scalar(st.parts["amplitude"], "a force", velocities=True)
        name, span = st.parts["on"]
        coordinate = next((c for c in self.coordinates if c.name == name), None)
        if coordinate is None:
            if name in self.names:
                raise self.error(
                    f"'{name}' is not a coordinate", span,
                    hint="a generalized force acts 'on' a coordinate",
                )
            raise self.undefined(name, span)
        self.elements.append(m.Force(st.span, self.text(st), amplitude, coordinate))

    def stmt_constraint(self, st: syn.Statement) -> None:
        lhs = self.scalar(st.parts["lhs"], "a constraint")
        rhs = self.scalar(st.parts["rhs"], "a constraint")
        difference = sp.expand(lhs - rhs)
        if not difference.atoms(sp.core.function.AppliedUndef):
            raise self.error(
                "this constraint involves no coordinate",
                st.span,
                hint="a constraint relates coordinates, e.g. 'constraint theta = x/a'",
            )
        self.constraints.append(m.Constraint(lhs, rhs, st.span, self.text(st)))

    def stmt_about(self, st: syn.Statement) -> None:
        if self.about_span is not None:
            raise self.error(
                "'about' is given twice", st.span,
                hint=f"list all coordinates in one line: about x = 0, theta = pi "
                f"(first on line {self.about_span.line})",
            )
        self.about_span = st.span
        for binding in st.parts["bindings"]:
            entry = self.names.get(binding.name)
            if entry is None or entry.kind != "coordinate":
                if entry is None and binding.name not in self.declared_later:
                    raise self.undefined(binding.name, binding.span)
                raise self.error(
                    f"'{binding.name}' is not a coordinate",
                    binding.span,
                    hint="'about' gives starting values of coordinates: about theta = pi",
                )
            if binding.name in self.about:
                raise self.error(f"'{binding.name}' is given twice", binding.span)
            self.about[binding.name] = self.constant(binding.value, f"the value of '{binding.name}'")

    # ------------------------------------------------------------ validation
    def check_coordinates_used(self) -> None:
        used = set()

        def collect(value):
            if isinstance(value, m.Vec):
                for c in value.components:
                    collect(c)
            elif value is not None and hasattr(value, "atoms"):
                used.update(value.atoms(sp.core.function.AppliedUndef))

        for element in self.elements:
            for attr in vars(element).values():
                if isinstance(attr, m.Coordinate):
                    continue
                collect(attr)
        for constraint in self.constraints:
            collect(constraint.lhs)
            collect(constraint.rhs)
        for coordinate in self.coordinates:
            if coordinate.symbol not in used:
                raise self.error(
                    f"nothing depends on the coordinate '{coordinate.name}'",
                    coordinate.span,
                    hint="use it in a position, an element or a constraint, or remove it",
                )

    def check_gravity(self) -> None:
        gravity = self.elements_of_kind(m.Gravity)
        if not gravity:
            return
        g = gravity[0]
        for element in self.elements:
            if not isinstance(element, (m.Mass, m.Body)):
                continue
            scalar = not isinstance(element.position, m.Vec)
            if scalar and g.line_axis is None:
                self.warn(
                    "gravity cannot act on a mass at a scalar position: its line has no stated direction",
                    element.span,
                    "say which way is down, e.g. 'gravity g along x', or give the mass a 2-D point",
                )
            elif not scalar and g.line_axis is not None and element.position.components:
                self.warn(
                    "gravity along a coordinate acts only on scalar positions, not on this point",
                    element.span,
                    "give a direction vector instead, e.g. 'gravity g along (0, -1)'",
                )

    def warn(self, message: str, span: Span, hint: str) -> None:
        self.warnings.append(ProblemWarning(message, span, hint=hint, source=self.source))


def build(program: syn.Program, overrides: dict[str, str] | None = None,
          about: dict[str, str] | None = None) -> m.Problem:
    """Validate a parsed program and build its model.

    ``overrides`` replace parameter values (``--set``), ``about`` the starting
    point of the equilibrium search (``--about``); both map names to text in
    the problem language.
    """
    return Builder(program, overrides, about).build()


def load(text: str, name: str = "<stdin>", overrides: dict[str, str] | None = None,
         about: dict[str, str] | None = None) -> m.Problem:
    """Parse and build a problem from its text (a leading byte-order mark is ignored)."""
    source = Source(name, text.removeprefix("\ufeff"))
    return build(syn.parse(source), overrides, about)
