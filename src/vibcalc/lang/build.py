"""Build the :class:`~vibcalc.model.Problem` from the syntax tree.

One handler per statement class of :mod:`vibcalc.lang.nodes` (``stmt_mass``
for :class:`~vibcalc.lang.nodes.Mass`), then the checks of the whole model.
Expressions are evaluated by :mod:`vibcalc.lang.evaluate`; the command-line
values by :mod:`vibcalc.lang.overrides`, units by :mod:`vibcalc.lang.units`, the
dimensional check by :mod:`vibcalc.lang.dimensions`.

Why it is over 400 lines: one class of ~580 lines, because the handlers share one state (the names declared
so far, the elements, the families, the current source for ``--set``) and are
dispatched by statement kind, so each is a short method beside its siblings;
split into modules they would pass that state around without making any one
handler shorter. What is not a statement's handler lives elsewhere: the checks
of the whole model (:mod:`~vibcalc.lang.validate`), values from the command
line, units and dimensions.
"""

from __future__ import annotations

import math

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import Source, Span, codes
from vibcalc.lang import dimensions, overrides, units, validate
from vibcalc.lang import nodes as syn
from vibcalc.lang.evaluate import AXES, TIME, parameter_symbol
from vibcalc.lang.syntax import parse
from vibcalc.lang.typed import TypedEvaluator

MAX_ABOUT = 1e9  # |starting value|: beyond it float positions and angles are noise
# Statements that families and loops may expand to: each builds sympy expressions (≈ 1 ms) and adds terms the
# analysis differentiates; 10,000 is a 5,000-mass chain, past which the run is minutes, not a problem file.
MAX_EXPANDED = 10_000


class Builder(TypedEvaluator):
    """Turns a :class:`~vibcalc.lang.nodes.Program` into a :class:`~vibcalc.model.Problem`."""

    def __init__(
        self, program: syn.Program, overrides: dict[str, str] | None = None, about: dict[str, str] | None = None
    ):
        super().__init__(program.source)
        self.program = program
        self.overrides = dict(overrides or {})
        self.about_overrides = dict(about or {})
        self.parameters: list[m.Parameter] = []
        self.points: list[m.Point] = []
        self.elements: list[m.Element] = []
        self.constraints: list[m.Constraint] = []
        self.about: dict[str, sp.Expr] = {}
        self.about_span: Span | None = None
        self.about_places: dict[str, tuple[Span, Source]] = {}
        self.steady: list[str] = []
        self.steady_span: Span | None = None
        self.families: dict[str, str] = {}  # family name -> kind (coordinate, point)
        self.expanded = 0  # members and loop bodies built so far (≤ MAX_EXPANDED)
        self.quantities: dict[str, units.Quantity] = {}  # parameters and about values written with a unit
        self.raw_values: dict[str, sp.Expr] = {}  # values without a unit, in the names they were written with

    def text(self, statement: syn.Statement) -> str:
        return self.source.line(statement.span.line).split("#")[0].strip()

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
                code=codes.INCOMPLETE,
            )
        overrides.check_overrides(self)
        overrides.apply_about_overrides(self)
        validate.check_coordinates_used(self)
        validate.check_gravity(self)
        validate.check_degrees(self)
        validate.check_inertias(self)
        dimensions.check(self)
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
            steady=tuple(self.steady),
            steady_span=self.steady_span,
        )

    @staticmethod
    def defined_names(statement: syn.Statement):
        if isinstance(statement, syn.Coordinates):
            for ident in statement.names:
                if isinstance(ident, syn.Ident):
                    yield ident.id, ident.span
        elif isinstance(statement, syn.Parameters) and not isinstance(statement, syn.About):
            for binding in statement.bindings:
                yield binding.name, binding.span
        elif isinstance(statement, syn.Let):
            yield statement.name.id, statement.name.span

    def stmt_coordinates(self, st: syn.Coordinates) -> None:
        for item in st.names:
            if isinstance(item, syn.Family):
                self.coordinate_family(item)
                continue
            symbol = sp.Function(item.id)(TIME)
            self.declare(item.id, item.span, "coordinate", symbol)
            self.coordinates.append(m.Coordinate(item.id, symbol, item.span))

    # ------------------------------------------------------------ families and loops
    def whole_number(self, node, what: str) -> int:
        """A constant whole number: a loop bound, a family's range, an index."""
        value = self.constant(node, what)
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        value = value.xreplace(values)
        if not value.is_Integer:
            raise self.error(
                f"{what} must be a whole number, not {value}",
                node.span,
                hint="indices and bounds are whole numbers, made of numbers, parameters with values and loop variables",
                code=codes.WRONG_KIND,
            )
        return int(value)

    def count_expanded(self, n: int, span: Span) -> None:
        self.expanded += n
        if self.expanded > MAX_EXPANDED:
            raise self.error(
                f"families and loops expand to more than {MAX_EXPANDED} members and statements",
                span,
                hint="vibcalc bounds the expansion so that a file cannot hang it; write a smaller system",
                code=codes.TOO_LARGE,
            )

    def coordinate_family(self, family: syn.Family) -> None:
        first = self.whole_number(family.first, f"the first index of '{family.id}'")
        last = self.whole_number(family.last, f"the last index of '{family.id}'")
        if last < first:
            raise self.error(
                f"the family {family.id}[{first}..{last}] is empty",
                family.span,
                hint="write the smaller index first, e.g. x[1..N]",
                code=codes.INCOMPLETE,
            )
        self.count_expanded(last - first + 1, family.span)
        self.declare_family(family.id, family.span, "coordinate")
        for k in range(first, last + 1):
            name = f"{family.id}{k}"
            symbol = sp.Function(name)(TIME)
            self.declare(name, family.span, "coordinate", symbol)
            self.coordinates.append(m.Coordinate(name, symbol, family.span))

    def declare_family(self, name: str, span: Span, kind: str) -> None:
        if name in self.names:
            self.declare(name, span, kind, None)  # the error: declared twice
        known = self.families.setdefault(name, kind)
        if known != kind:
            raise self.error(f"'{name}' is already a family of {known}s", span, code=codes.NAME)

    def member(self, name: str, index_node, span: Span) -> str:
        """The name of ``name[index]``, checked: x[3] is x3."""
        if name not in self.families:
            hint = (
                f"'{name}' is a single {self.names[name].kind}, not a family"
                if name in self.names
                else "declare a family first, e.g. 'coordinates: x[1..N]' or 'point P[0] = O'"
            )
            raise self.error(f"'{name}' is not an indexed family", span, hint=hint, code=codes.NAME)
        return f"{name}{self.whole_number(index_node, f'the index of {name}')}"

    def _expr_Index(self, node: syn.Index):
        name = self.member(node.id, node.index, node.id_span)
        entry = self.names.get(name)
        if entry is None:
            members = sorted(
                int(n[len(node.id) :])
                for n in self.names
                if n.startswith(node.id) and n[len(node.id) :].lstrip("-").isdigit()
            )
            have = f"{node.id}[{members[0]}..{members[-1]}]" if members else "none yet"
            raise self.error(
                f"{node.id}[{name[len(node.id) :]}] is not defined",
                node.span,
                hint=f"the family '{node.id}' has {have}",
                code=codes.NAME,
            )
        return entry.value

    def stmt_point_item(self, st: syn.PointItem) -> None:
        if st.name.id not in self.families:
            self.declare_family(st.name.id, st.name.span, "point")
        name = self.member(st.name.id, st.index, st.name.span)
        self.count_expanded(1, st.span)
        value = self.vector(st.expr, f"point {name}")
        self.declare(name, st.name.span, "point", value)
        self.points.append(m.Point(name, value, st.name.span))

    def stmt_for_loop(self, st: syn.ForLoop) -> None:
        first = self.whole_number(st.first, "the loop's first value")
        last = self.whole_number(st.last, "the loop's last value")
        self.count_expanded(max(0, last - first + 1), st.span)
        handler = getattr(self, "stmt_" + st.body.kind)
        for k in range(first, last + 1):
            self.declare(st.var.id, st.var.span, "loop variable", sp.Integer(k))
            try:
                handler(st.body)
            finally:
                del self.names[st.var.id]

    def stmt_parameters(self, st: syn.Parameters) -> None:
        for binding in st.bindings:
            value = None
            if binding.name in self.overrides:
                value = overrides.override_value(self, binding.name)
                units.inherit(self, binding)
            elif binding.value is not None:
                value = self.parameter_value(binding.value, binding.name)
            symbol = parameter_symbol(binding.name, value)
            self.declare(binding.name, binding.span, "parameter", symbol)
            quantity = self.quantities.get(binding.name)
            self.parameters.append(m.Parameter(binding.name, symbol, value, binding.span, *units.as_written(quantity)))

    def parameter_value(self, node, name: str):
        """A parameter's value: a real, finite constant of numbers and earlier values, in SI units."""
        node, quantity = units.split(node, self.source)
        value = self.constant(node, f"the value of '{name}'") * (quantity.factor if quantity else 1)
        if quantity:
            self.quantities[name] = quantity
        else:
            self.raw_values[name] = value  # before the values go in: its dimension is that of its names
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        missing = sorted(str(s) for s in value.free_symbols if s not in values)
        if missing:
            raise self.error(
                f"the value of '{name}' refers to '{missing[0]}', which has no value",
                node.span,
                hint=f"give '{missing[0]}' a value first, or leave '{name}' without one",
                code=codes.NOT_REAL,
            )
        value = value.subs(values) if values else value
        self.real_number(value, node, f"the value of '{name}'")
        return sp.nsimplify(value) if value.is_Float else value

    def real_number(self, value, node, what: str, limit: float = math.inf) -> float | None:
        """``value`` as a float when it is a number; refuses complex, infinite or huge ones."""
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        value = value.subs(values) if values else value
        if value.free_symbols:
            return None
        exact = value.evalf(30)
        real, imag = exact.as_real_imag()
        if imag != 0 or not real.is_finite:
            shown = sp.sstr(value) if len(sp.sstr(value)) < 60 else "a complex or infinite number"
            raise self.error(f"{what} is not a real number ({shown})", node.span, code=codes.NOT_REAL)
        number = float(real) if abs(real) < 1e308 else None
        if number is None:
            raise self.error(
                f"{what} is too large to compute with (above 1e308)",
                node.span,
                hint="values are in SI units; no physical value is this large",
                code=codes.TOO_LARGE,
            )
        if abs(number) > limit:
            raise self.error(
                f"{what} is too large (|value| > {limit:g})",
                node.span,
                hint="a starting value is a position or an angle in SI units (radians)",
                code=codes.TOO_LARGE,
            )
        return number

    def about_value(self, node, name: str):
        """A starting value of the equilibrium search (file or ``--about``): real and finite, in SI units."""
        node, quantity = units.split(node, self.source)
        value = self.constant(node, f"the value of '{name}'") * (quantity.factor if quantity else 1)
        if quantity:
            self.quantities["about " + name] = quantity
        self.real_number(value, node, f"the value of '{name}'", limit=MAX_ABOUT)
        self.about_places[name] = (node.span, self.source)
        return value

    def stmt_let(self, st: syn.Let) -> None:
        name, span = st.name.id, st.name.span
        value = self.expr(st.expr)
        if isinstance(value, m.Vec):
            self.note_dimension(value, st.expr.span)
        self.declare(name, span, "name", value)

    def stmt_point(self, st: syn.Point) -> None:
        name, span = st.name.id, st.name.span
        value = self.vector(st.expr, f"point {name}")
        self.declare(name, span, "point", value)
        self.points.append(m.Point(name, value, span))

    def stmt_mass(self, st: syn.Mass) -> None:
        mass = self.scalar(st.mass, "a mass", coordinates=False, time=False)
        position = self.position(st.at, "the position of a mass")
        self.elements.append(m.Mass(st.span, self.text(st), mass, position))

    def stmt_body(self, st: syn.Body) -> None:
        mass = self.scalar(st.mass, "a mass", coordinates=False, time=False)
        inertia = self.scalar(st.inertia, "a moment of inertia", coordinates=False, time=False)
        position = self.position(st.at, "the position of a body")
        angle = self.scalar(st.angle, "the angle of a body")
        self.elements.append(m.Body(st.span, self.text(st), mass, inertia, position, angle))

    def stmt_rotor(self, st: syn.Rotor) -> None:
        inertia = self.scalar(st.inertia, "a moment of inertia", coordinates=False, time=False)
        angle = self.scalar(st.angle, "the angle of a rotor")
        self.elements.append(m.Rotor(st.span, self.text(st), inertia, angle))

    def _between(self, st: syn.SpringBetween | syn.DamperBetween | syn.Cable):
        a = self.position(st.a, "an end point")
        b = self.position(st.b, "an end point")
        if isinstance(a, m.Vec) != isinstance(b, m.Vec):
            scalar_end = st.a if not isinstance(a, m.Vec) else st.b
            if not (isinstance(a, m.Vec) and not a.components) and not (isinstance(b, m.Vec) and not b.components):
                raise self.error(
                    "the two ends must both be points or both be positions along a line",
                    scalar_end.span,
                    code=codes.WRONG_KIND,
                )
            # O between a scalar position: the origin of the line
            a = sp.Integer(0) if isinstance(a, m.Vec) else a
            b = sp.Integer(0) if isinstance(b, m.Vec) else b
        along = None
        along_node = getattr(st, "along", None)
        if along_node is not None:
            along = self.vector(along_node, "a direction", time=False)
            if not along.components or all(c == 0 for c in along.components):
                raise self.error("the direction is the zero vector", along_node.span, code=codes.INCOMPLETE)
            if not isinstance(a, m.Vec):
                raise self.error("'along' needs the ends to be points", along_node.span, code=codes.WRONG_KIND)
        return a, b, along

    def stmt_spring_between(self, st: syn.SpringBetween) -> None:
        k = self.scalar(st.stiffness, "a stiffness", coordinates=False, time=False)
        a, b, along = self._between(st)
        length = None
        if st.length is not None:
            length = self.scalar(st.length, "a natural length", coordinates=False, time=False)
        self.elements.append(m.Spring(st.span, self.text(st), k, a=a, b=b, natural_length=length, along=along))

    def stmt_spring_stretch(self, st: syn.SpringStretch) -> None:
        k = self.scalar(st.stiffness, "a stiffness", coordinates=False, time=False)
        stretch = self.scalar(st.stretch, "the stretch of a spring")
        self.elements.append(m.Spring(st.span, self.text(st), k, stretch=stretch))

    def stmt_torsion(self, st: syn.Torsion) -> None:
        k = self.scalar(st.stiffness, "a torsional stiffness", coordinates=False, time=False)
        angle = self.scalar(st.angle, "the twist of a torsion spring")
        self.elements.append(m.Torsion(st.span, self.text(st), k, angle))

    def stmt_damper_between(self, st: syn.DamperBetween) -> None:
        c = self.scalar(st.coefficient, "a damping coefficient", coordinates=False, time=False)
        a, b, along = self._between(st)
        self.elements.append(m.Damper(st.span, self.text(st), c, a=a, b=b, along=along))

    def stmt_damper_rate(self, st: syn.DamperRate) -> None:
        c = self.scalar(st.coefficient, "a damping coefficient", coordinates=False, time=False)
        rate = self.scalar(st.rate, "the rate of a damper", velocities=True)
        if not rate.has(sp.Derivative):
            raise self.error(
                "the rate of a damper is a velocity",
                st.rate.span,
                hint="write the rate with a derivative, e.g. 'damper c rate x''",
                code=codes.WRONG_KIND,
            )
        self.elements.append(m.Damper(st.span, self.text(st), c, rate=rate))

    def stmt_cable(self, st: syn.Cable) -> None:
        tension = self.scalar(st.tension, "a tension", coordinates=False, time=False)
        a, b, _ = self._between(st)
        if not isinstance(a, m.Vec):
            raise self.error(
                "a cable joins two points",
                st.a.span,
                hint="write its ends as points, e.g. 'cable Tn between (0, 0) and P'",
                code=codes.WRONG_KIND,
            )
        self.elements.append(m.Cable(st.span, self.text(st), tension, a, b))

    def stmt_gravity(self, st: syn.Gravity) -> None:
        if self.elements_of_kind(m.Gravity):
            first = self.elements_of_kind(m.Gravity)[0]
            raise self.error(
                "gravity is given twice",
                st.span,
                hint=f"the first is on line {first.span.line}",
                code=codes.GIVEN_TWICE,
            )
        g = self.scalar(st.g, "gravity", coordinates=False, time=False)
        node = st.along
        direction = line_axis = None
        if node is not None:
            direction, line_axis = self.gravity_direction(node)
        self.elements.append(m.Gravity(st.span, self.text(st), g, direction=direction, line_axis=line_axis))

    def gravity_direction(self, node):
        # `along y` / `along -z`: an axis of the plane or space when not a name of ours, or when it is a
        # coordinate's (coordinates x, y of a point: `along -y` is the axis for points, and lines point down
        # along the coordinate as `along x1` says)
        sign, inner = 1, node
        if isinstance(node, syn.Neg):
            sign, inner = -1, node.operand
        coordinate_names = {c.name for c in self.coordinates}
        if (
            isinstance(inner, syn.Name)
            and inner.id in AXES
            and (inner.id not in self.names or inner.id in coordinate_names)
        ):
            index = AXES[inner.id]
            comps = [sp.Integer(0)] * max(2, index + 1)
            comps[index] = sp.Integer(sign)
            vec = m.Vec(tuple(comps))
            if index == 2 and inner.id not in coordinate_names:
                # z: the problem is 3-D; x or y fits the points of either (mechanics pads it), and so does
                # a coordinate named z, which may be a line's in a plane problem (check_gravity warns there)
                self.note_dimension(vec, node.span)
            # `along x` (or the name of a coordinate) also says that lines (masses at scalar positions)
            # point down (docs/format.md)
            lines = index == 0 or inner.id in coordinate_names
            return vec, (sp.Integer(sign) if lines else None)
        value = self.expr(node)
        if isinstance(value, m.Vec):
            vec = self.vector(node, "the direction of gravity", time=False)
            if not vec.components or all(c == 0 for c in vec.components):
                raise self.error("the direction of gravity is the zero vector", node.span, code=codes.INCOMPLETE)
            return vec, None
        coords = {c.symbol for c in self.coordinates}
        if value in coords or (value.could_extract_minus_sign() and -value in coords):
            return None, value
        raise self.error(
            "gravity is along a direction vector, an axis, or a coordinate",
            node.span,
            hint="e.g. 'gravity g along (0, -1)', 'gravity g along -y' or 'gravity g along x'",
            code=codes.INCOMPLETE,
        )

    def elements_of_kind(self, kind):
        return [e for e in self.elements if isinstance(e, kind)]

    def stmt_kinetic(self, st: syn.Kinetic) -> None:
        expr = self.scalar(st.expr, "a kinetic energy", velocities=True)
        self.elements.append(m.EnergyTerm(st.span, self.text(st), "kinetic", expr))

    def stmt_potential(self, st: syn.Potential) -> None:
        expr = self.scalar(st.expr, "a potential energy")
        self.elements.append(m.EnergyTerm(st.span, self.text(st), "potential", expr))

    def stmt_force(self, st: syn.Force) -> None:
        amplitude = self.scalar(st.amplitude, "a force", velocities=True)
        name, span = st.on.id, st.on.span
        coordinate = next((c for c in self.coordinates if c.name == name), None)
        if coordinate is None:
            if name in self.names:
                raise self.error(
                    f"'{name}' is not a coordinate",
                    span,
                    hint="a generalized force acts 'on' a coordinate",
                    code=codes.WRONG_KIND,
                )
            raise self.undefined(name, span)
        self.elements.append(m.Force(st.span, self.text(st), amplitude, coordinate))

    def stmt_force_at(self, st: syn.ForceAt) -> None:
        point = self.position(st.at, "the point a force acts at")
        if st.along is None:
            force = self.expr(st.force)
            if isinstance(point, m.Vec):
                force = self.vector(st.force, "a force acting at a point")
                if len(force.components) != len(point.components):
                    raise self.error(
                        f"the force has {len(force.components)} components and the point {len(point.components)}",
                        st.force.span,
                        code=codes.WRONG_KIND,
                    )
            else:
                force = self.scalar(st.force, "a force along a line")
            self.elements.append(m.PointForce(st.span, self.text(st), force, point))
            return
        magnitude = self.scalar(st.force, "the magnitude of a force")
        if not isinstance(point, m.Vec):
            raise self.error("'along' needs the force to act at a point", st.along.span, code=codes.WRONG_KIND)
        direction = self.vector(st.along, "the direction of a force")
        if len(direction.components) != len(point.components):
            raise self.error(
                f"the direction has {len(direction.components)} components and the point {len(point.components)}",
                st.along.span,
                code=codes.WRONG_KIND,
            )
        if all(c == 0 for c in direction.components):
            raise self.error("the direction is the zero vector", st.along.span, code=codes.INCOMPLETE)
        length = sp.sqrt(sum(c**2 for c in direction.components))
        force = m.Vec(tuple(magnitude * c / length for c in direction.components))
        follower = any(c.atoms(sp.core.function.AppliedUndef) for c in direction.components)
        self.elements.append(m.PointForce(st.span, self.text(st), force, point, follower=follower))

    def stmt_moment(self, st: syn.Moment) -> None:
        moment = self.scalar(st.moment, "a moment", velocities=True)
        angle = self.scalar(st.on, "the angle a moment turns")
        if not angle.atoms(sp.core.function.AppliedUndef):
            raise self.error(
                "a moment turns an angle that involves a coordinate",
                st.on.span,
                hint="write the angle it turns, e.g. 'moment M0 on theta' or 'moment M0 on theta2 - theta1'",
                code=codes.INCOMPLETE,
            )
        self.elements.append(m.Moment(st.span, self.text(st), moment, angle))

    def stmt_constraint(self, st: syn.Constraint) -> None:
        lhs = self.scalar(st.lhs, "a constraint")
        rhs = self.scalar(st.rhs, "a constraint")
        difference = sp.expand(lhs - rhs)
        if not difference.atoms(sp.core.function.AppliedUndef):
            raise self.error(
                "this constraint involves no coordinate",
                st.span,
                hint="a constraint relates coordinates, e.g. 'constraint theta = x/a'",
                code=codes.INCOMPLETE,
            )
        self.constraints.append(m.Constraint(lhs, rhs, st.span, self.text(st)))

    def stmt_about(self, st: syn.About) -> None:
        if self.about_span is not None:
            raise self.error(
                "'about' is given twice",
                st.span,
                hint=f"list all coordinates in one line: about x = 0, theta = pi "
                f"(first on line {self.about_span.line})",
                code=codes.GIVEN_TWICE,
            )
        self.about_span = st.span
        for binding in st.bindings:
            entry = self.names.get(binding.name)
            if entry is None or entry.kind != "coordinate":
                if entry is None and binding.name not in self.declared_later:
                    raise self.undefined(binding.name, binding.span)
                raise self.error(
                    f"'{binding.name}' is not a coordinate",
                    binding.span,
                    hint="'about' gives starting values of coordinates: about theta = pi",
                    code=codes.WRONG_KIND,
                )
            if binding.name in self.about:
                raise self.error(f"'{binding.name}' is given twice", binding.span, code=codes.GIVEN_TWICE)
            self.about[binding.name] = self.about_value(binding.value, binding.name)

    def stmt_steady(self, st: syn.Steady) -> None:
        if self.steady_span is not None:
            raise self.error(
                "'steady' is given twice",
                st.span,
                hint=f"list every cyclic coordinate in one line (first on line {self.steady_span.line})",
                code=codes.GIVEN_TWICE,
            )
        self.steady_span = st.span
        for ident in st.names:
            entry = self.names.get(ident.id)
            if entry is None or entry.kind != "coordinate":
                if entry is None and ident.id not in self.declared_later:
                    raise self.undefined(ident.id, ident.span)
                raise self.error(
                    f"'{ident.id}' is not a coordinate",
                    ident.span,
                    hint="'steady' names the cyclic coordinates of a steady motion: steady phi",
                    code=codes.WRONG_KIND,
                )
            if ident.id in self.steady:
                raise self.error(f"'{ident.id}' is given twice", ident.span, code=codes.GIVEN_TWICE)
            self.steady.append(ident.id)


def build(
    program: syn.Program, overrides: dict[str, str] | None = None, about: dict[str, str] | None = None
) -> m.Problem:
    """Validate a parsed program and build its model.

    ``overrides`` replace parameter values (``--set``), ``about`` the starting
    point of the equilibrium search (``--about``); both map names to text in
    the problem language.
    """
    return Builder(program, overrides, about).build()


def load(
    text: str, name: str = "<stdin>", overrides: dict[str, str] | None = None, about: dict[str, str] | None = None
) -> m.Problem:
    """Parse and build a problem from its text (a leading byte-order mark is ignored)."""
    source = Source(name, text.removeprefix("\ufeff"))
    return build(parse(source), overrides, about)
