"""Build the :class:`~vibcalc.model.Problem` from the syntax tree.

One handler per statement class of :mod:`vibcalc.lang.nodes` (``stmt_mass``
for :class:`~vibcalc.lang.nodes.Mass`), then the checks of the whole model.
Expressions are evaluated by :mod:`vibcalc.lang.evaluate`; the command-line
values by :mod:`vibcalc.lang.overrides`, units by :mod:`vibcalc.lang.units`, the
dimensional check by :mod:`vibcalc.lang.dimensions`.

The handlers share one state, dispatched by statement kind: :class:`Builder` holds the declarations (coordinates,
families and loops, parameters, names, the starting point, steady motion) and the order of the checks;
:class:`~vibcalc.lang.elements.ElementStatements`, its base, the statements that add a point or an element;
:class:`~vibcalc.lang.draft.Draft`, theirs, the state and the checked values. The checks of the whole model
(:mod:`~vibcalc.lang.validate`, dimensions, values from the command line) take the draft.
"""

from __future__ import annotations

import functools

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import Source, Span, codes
from vibcalc.lang import dimensions, overrides, units, validate
from vibcalc.lang import nodes as syn
from vibcalc.lang.bodies import BodyStatements
from vibcalc.lang.elements import ElementStatements
from vibcalc.lang.evaluate import TIME, parameter_symbol
from vibcalc.lang.members import MemberStatements
from vibcalc.lang.signs import coordinate_range
from vibcalc.lang.syntax import parse
from vibcalc.lang.velocity import VelocityStatements


@functools.cache
def printed_as_sympys_own() -> frozenset[str]:
    """The names sympy's text printing takes for its own kinds of expression (``Float``, ``Integer``, ``Mul``,
    ``tuple``...): it chooses how to print by the name of an expression's class, and a coordinate x(t) is a
    function whose class is named x, so ``Float(t)`` was printed as a number (an internal error). A coordinate
    may not have such a name; a parameter, a symbol, may.

    >>> "Float" in printed_as_sympys_own() and "theta" not in printed_as_sympys_own()
    True
    """
    from sympy.printing.precedence import PRECEDENCE_FUNCTIONS
    from sympy.printing.str import StrPrinter  # the vector printer vibcalc uses adds no kind (and loads slowly)

    own = {name[len("_print_") :] for name in dir(StrPrinter) if name.startswith("_print_")}
    return frozenset(own - {"Function"} | set(PRECEDENCE_FUNCTIONS))


class Builder(VelocityStatements, BodyStatements, ElementStatements, MemberStatements):
    """Turns a :class:`~vibcalc.lang.nodes.Program` into a :class:`~vibcalc.model.Problem`."""

    def stmt_constraint(self, st: syn.Constraint) -> None:
        """A constraint on positions, or (with primes) on velocities."""
        if not self.written_velocity_constraint(st):
            super().stmt_constraint(st)

    # ------------------------------------------------------------ statements
    def build(self) -> m.Problem:
        self.frames = []
        self.steady_rate = None
        self.velocity_constraints = []
        for statement in self.program.statements:
            for name, span in self.defined_names(statement):
                self.declared_later.setdefault(name, span)
        for statement in self.program.statements:
            handler = getattr(self, "stmt_" + statement.kind)
            handler(statement)
        if self.members:
            return self.member_problem()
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
        validate.check_parameters_used(self)
        validate.check_gravity(self)
        validate.check_degrees(self)
        validate.check_inertias(self)
        self.check_rotations()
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
            steady_rate=self.steady_rate,
            frames=self.frames,
            velocity_constraints=self.velocity_constraints,
        )

    def member_problem(self) -> m.Problem:
        """A file of one continuous member, alone or with lumped elements joined to it at its points
        (``spring k stretch z - b(a)``: :mod:`vibcalc.lang.coupling` checks what may join it)."""
        from vibcalc.lang.coupling import check_coupling

        lumped = bool(self.coordinates or self.elements or self.constraints)
        if lumped:
            check_coupling(self)
        overrides.check_overrides(self)
        if lumped:
            overrides.apply_about_overrides(self)
            validate.check_coordinates_used(self)
        validate.check_parameters_used(self)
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
            members=tuple(self.members),
            member_points=tuple(self.member_points),
        )

    @staticmethod
    def defined_names(statement: syn.Statement):
        if isinstance(statement, syn.Coordinates):
            for ident in statement.names:
                if isinstance(ident, syn.Ident):
                    yield ident.id, ident.span
                elif isinstance(ident, syn.Ranged):
                    yield ident.id, ident.id_span
        elif isinstance(statement, syn.Parameters) and not isinstance(statement, syn.About):
            for binding in statement.bindings:
                yield binding.name, binding.span
        elif isinstance(statement, syn.Let):
            yield statement.name.id, statement.name.span
        elif isinstance(statement, syn.Member):
            yield statement.name.id, statement.name.span

    def stmt_coordinates(self, st: syn.Coordinates) -> None:
        for item in st.names:
            if isinstance(item, syn.Family):
                self.coordinate_family(item)
                continue
            span = item.id_span if isinstance(item, syn.Ranged) else item.span
            if item.id in printed_as_sympys_own():
                raise self.error(
                    f"'{item.id}' names a kind of expression of sympy, the algebra vibcalc computes with: a "
                    "coordinate of that name would be printed as one",
                    span,
                    hint=f"choose another name, e.g. '{item.id.lower()}1'",
                    code=codes.NAME,
                )
            listed = {i.id for i in st.names}
            declared = coordinate_range(self, item, listed) if isinstance(item, syn.Ranged) else None
            symbol = sp.Function(item.id, **(declared.assumptions if declared else {}))(TIME)
            self.declare(item.id, span, "coordinate", symbol)
            self.coordinates.append(m.Coordinate(item.id, symbol, span, declared))

    # ------------------------------------------------------------ families and loops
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

    def stmt_let(self, st: syn.Let) -> None:
        name, span = st.name.id, st.name.span
        value = self.expr(st.expr)
        if isinstance(value, m.Vec):
            self.note_dimension(value, st.expr.span)
        self.declare(name, span, "name", value)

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
            if isinstance(ident, syn.Ranged):
                raise self.error(
                    f"'steady' names cyclic coordinates; the sign of '{ident.id}' is declared in the coordinates line",
                    ident.span,
                    hint=f"coordinates: {ident.id} {ident.relation} ..., then 'steady {ident.id}'",
                    code=codes.WRONG_KIND,
                )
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
