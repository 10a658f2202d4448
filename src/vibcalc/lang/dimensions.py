"""Dimensional analysis of the model, when the file writes units (docs/format.md, "Dimensions").

The dimensions come from the units of the parameters' values (``k = 1.2 kN/m``),
from values computed from them (``J = m*l^2/12``) and from ``t`` (a time). A
coordinate's dimension is inferred from how it is used, in this order: an
``about`` value with a unit; the angle of a body, rotor, torsion spring or
moment, or the argument of sin/cos/tan (an angle); a position (a length); then
whatever the first statement that needs it makes it (``spring k stretch x``
with k in N/m: a length). With these, every term of T and V must be an energy
(D a power), every position a length, the two sides of a constraint alike, and
arguments of sin, cos, exp... dimensionless. A mismatch is an error at its
statement (E208); names that have no unit make the check partial (a warning,
W205). A file without any unit is not checked.

A continuous member's properties are checked the same way (a beam's EI in N·m², its ρA in kg/m: lang/member_units),
its length, what it carries and where, and a point of it in a lumped element, ``b(a)``: a displacement at a.

Angles are dimensionless, as in SI (rad·m is m); they are kept apart only to
say "an angle" in messages. A bare number added to a quantity (``x - 0.3``) is
a number in that quantity's SI unit, so it agrees with anything.

Why it is over 400 lines: one inference, every name's dimension, and the check of every statement by it.
"""

from __future__ import annotations

from fractions import Fraction
from typing import TYPE_CHECKING

import sympy as sp
from sympy.core.function import AppliedUndef

from vibcalc import model as m
from vibcalc.errors import ProblemWarning, codes
from vibcalc.lang.member_units import MEMBER_UNITS, TWISTED, carried_units, member_hint, member_statement, member_values
from vibcalc.lang.members import MEANING, POSITION
from vibcalc.model import ANGLE, DURATION, ENERGY, LENGTH, MASS, NONE, POWER, Dimension

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc.lang.draft import Draft

_NUMBER = "number"  # a bare number: dimensionless in a product, any dimension in a sum
_DIMENSIONLESS_ARGUMENT = (sp.sin, sp.cos, sp.tan, sp.sinh, sp.cosh, sp.tanh, sp.exp, sp.log)
_TRIG = (sp.sin, sp.cos, sp.tan)
_ANGLE_VALUED = (sp.asin, sp.acos, sp.atan)


class Mismatch(Exception):
    """Two things that must have one dimension do not (raised inside an expression)."""

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


class Dimensions:
    """The dimension of every symbol the model uses, and the walk of an expression."""

    def __init__(self, builder: Draft):
        self.builder = builder
        self.of: dict = {}  # sympy symbol or coordinate q(t) -> Dimension
        self.names: dict = {}  # the same keys -> the name people wrote
        self.unknown_parameters: set[str] = set()

    # ------------------------------------------------------------ an expression's dimension
    def dim(self, e):
        """The dimension of ``e``; None when a name in it has none; ``_NUMBER`` for a bare number."""
        if isinstance(e, m.Vec):
            raise TypeError(e)  # pragma: no cover - callers walk components
        if e.is_number:
            return _NUMBER
        if e in self.of:
            return self.of[e]
        if e.is_Symbol:
            if e.name == "t":
                return DURATION
            self.unknown_parameters.add(self.names.get(e, e.name))
            return None
        if isinstance(e, AppliedUndef):
            return None
        if isinstance(e, sp.Derivative):
            inner = self.dim(e.expr)
            if inner is None or inner == _NUMBER:
                return inner
            return inner / DURATION ** sum(count for _, count in e.variable_count)
        if e.is_Add:
            return self._sum(e)
        if e.is_Mul:
            out = NONE
            for factor in e.args:
                d = self.dim(factor)
                if d is None:
                    return None
                if d != _NUMBER:
                    out = out * d
            return out
        if e.is_Pow:
            base, exponent = e.args
            d_exp = self.dim(exponent)
            if exponent.is_Rational:
                d = self.dim(base)
                if d is None or d == _NUMBER:
                    return d
                return d ** Fraction(int(exponent.p), int(exponent.q))
            self._dimensionless(exponent, d_exp, "an exponent")
            d = self.dim(base)
            if d not in (None, _NUMBER) and not d.dimensionless:
                raise Mismatch(f"{_show(base)} is {d.describe()}, raised to the power {_show(exponent)}")
            return NONE
        if isinstance(e, _DIMENSIONLESS_ARGUMENT):
            self._dimensionless(e.args[0], self.dim(e.args[0]), f"the argument of {type(e).__name__}")
            return NONE
        if isinstance(e, _ANGLE_VALUED):
            self._dimensionless(e.args[0], self.dim(e.args[0]), f"the argument of {type(e).__name__}")
            return ANGLE
        if isinstance(e, sp.atan2):
            self._sum(sp.Add(*e.args, evaluate=False), e.args)
            return ANGLE
        if isinstance(e, sp.Abs):
            return self.dim(e.args[0])
        if isinstance(e, sp.sign):
            return NONE
        return None

    def _sum(self, e, terms=None):
        known = None
        unknown = False
        for term in terms or e.args:
            d = self.dim(term)  # once per term: nested sums stay linear in the size
            if d is None:
                unknown = True
            if d is None or d == _NUMBER:
                continue
            if known is None:
                known = (term, d)
            elif not known[1].same(d):
                raise Mismatch(
                    f"{_show(known[0])} is {known[1].describe()} and {_show(term)} is {d.describe()}: "
                    "they cannot be added"
                )
        return known[1] if known else (None if unknown else _NUMBER)

    @staticmethod
    def _dimensionless(arg, d, what: str) -> None:
        if d not in (None, _NUMBER) and not d.dimensionless:
            raise Mismatch(f"{what} must be dimensionless, and {_show(arg)} is {d.describe()}")

    # ------------------------------------------------------------ inferring coordinates
    def solve(self, e, target: Dimension) -> None:
        """Give the coordinates of ``e`` whose dimension is not known what makes ``e`` of ``target``."""
        if isinstance(e, m.Vec):
            for component in e.components:
                self.solve(component, target)
            return
        try:
            if e.is_number or self.dim(e) is not None:
                return
        except Mismatch:
            return  # reported by the check
        if isinstance(e, AppliedUndef):
            if e in self.names:
                self.of[e] = target
            return
        if isinstance(e, sp.Derivative):
            order = sum(count for _, count in e.variable_count)
            self.solve(e.expr, target * DURATION**order)
            return
        if e.is_Add:
            for term in e.args:
                self.solve(term, target)
            return
        if e.is_Mul:
            dims = [(factor, _quiet(self, factor)) for factor in e.args]
            unknown = [factor for factor, d in dims if d is None]
            if len(unknown) == 1:
                rest = NONE
                for _, d in dims:
                    if d not in (None, _NUMBER):
                        rest = rest * d
                self.solve(unknown[0], target / rest)
            return
        if e.is_Pow and e.args[1].is_Rational and e.args[1] != 0:
            exponent = e.args[1]
            self.solve(e.args[0], target ** Fraction(int(exponent.q), int(exponent.p)))

    def angles_in(self, e) -> None:
        """The arguments of sin, cos and tan are angles: their coordinates are."""
        items = e.components if isinstance(e, m.Vec) else (e,)
        for item in items:
            if isinstance(item, sp.Basic):
                for call in item.atoms(*_TRIG):
                    self.solve(call.args[0], ANGLE)


def _quiet(dims: Dimensions, e):
    try:
        return dims.dim(e)
    except Mismatch:
        return _NUMBER


def _show(e) -> str:
    """``e`` as the file writes it: x2' for a velocity (never ``Derivative(x2(t), t)``), x2 for x2(t), ^ for a power."""
    if isinstance(e, sp.Basic) and e.has(sp.Derivative):
        primes = {
            d: sp.Symbol(
                getattr(d.expr, "name", getattr(d.expr.func, "__name__", str(d.expr))) + "'" * d.derivative_count
            )
            for d in e.atoms(sp.Derivative)
            if len(d.variables) == d.derivative_count and set(d.variables) <= {sp.Symbol("t")}
        }
        e = e.xreplace(primes)
    text = sp.sstr(e).replace("(t)", "").replace("**", "^")
    return text if len(text) <= 40 else text[:39] + "…"


# ------------------------------------------------------------------ the requirements of each statement


def _positions(element) -> list:
    out: list = []
    for attr in ("position", "a", "b", "point"):
        value = getattr(element, attr, None)
        if value is None:
            continue
        out.extend(value.components if isinstance(value, m.Vec) else [value])
    return out


def _angles(element) -> list:
    if isinstance(element, (m.Body, m.Rotor, m.Torsion, m.Moment)):
        return [element.angle]
    if isinstance(element, m.RigidBody):
        return list(element.frame.angles)
    return []


def _coefficient(element):
    for attr in ("mass", "stiffness", "coefficient", "tension", "inertia"):
        value = getattr(element, attr, None)
        if value is not None:
            return value
    return None


def check(builder: Draft) -> None:
    """Check the dimensions of the model when the file writes units; see the module's docstring."""
    if not builder.quantities:
        return
    dims = Dimensions(builder)
    for p in builder.parameters:
        dims.names[p.symbol] = p.name
        if p.dimension is not None:
            dims.of[p.symbol] = p.dimension
        elif p.name in builder.raw_values:
            try:
                derived = dims.dim(builder.raw_values[p.name])
            except Mismatch as exc:
                raise builder.error(f"the value of '{p.name}': {exc.message}", p.span, code=codes.DIMENSIONS) from None
            if derived not in (None, _NUMBER):
                dims.of[p.symbol] = derived
    for c in builder.coordinates:
        dims.names[c.symbol] = c.name
        quantity = builder.quantities.get("about " + c.name)
        if quantity is not None:
            dims.of[c.symbol] = quantity.dimension
    dims.unknown_parameters.clear()
    if builder.members:
        _check_members(builder, dims)

    elements = builder.elements
    # the strongest evidence first: angles, then positions, then what each statement needs
    for element in elements:
        for angle in _angles(element):
            dims.solve(angle, ANGLE)
        for value in vars(element).values():
            if isinstance(value, (sp.Basic, m.Vec)):
                dims.angles_in(value)
    for point in builder.points:
        dims.angles_in(point.position)
    for element in elements:
        for position in _positions(element):
            dims.solve(position, LENGTH)
    for element in elements:
        _check_element(builder, dims, element, solve=True)
    for element in elements:
        _check_element(builder, dims, element, solve=False)
    for constraint in builder.constraints:
        _run(builder, constraint, lambda c=constraint: dims._sum(c.lhs - c.rhs, (c.lhs, c.rhs)), dims)

    used = set()
    for member in builder.members:
        for value in (member.length, *member_values(member)):
            used |= value.free_symbols
    for element in elements:
        for value in vars(element).values():
            if isinstance(value, sp.Basic):
                used |= value.free_symbols
            elif isinstance(value, m.Vec):
                for component in value.components:
                    used |= component.free_symbols
    lacking = sorted(p.name for p in builder.parameters if p.symbol in used and p.symbol not in dims.of)
    unknown_coordinates = sorted(c.name for c in builder.coordinates if c.symbol not in dims.of)
    if lacking or unknown_coordinates:
        said = []
        if lacking:
            said.append("no unit for " + ", ".join(lacking))
        if unknown_coordinates:
            said.append("no dimension could be inferred for " + ", ".join(unknown_coordinates))
        builder.warnings.append(
            ProblemWarning(
                "the dimensional check is partial: " + "; ".join(said),
                None,
                hint="give every value a unit (a ratio: 'zeta = 0.05 dimensionless') to check the whole model",
                source=builder.source,
                code=codes.PARTIAL_DIMENSIONS,
            )
        )


def _run(builder: Draft, element, fn, dims: Dimensions | None = None) -> None:
    try:
        fn()
    except Mismatch as exc:
        hint = None
        if isinstance(element, m.Spring) and element.stretch is not None and "an angle" in exc.message:
            hint = (
                "a spring's stretch is a length; an angle takes a torsion spring: "
                "'torsion kt angle theta' (kt in N*m/rad)"
            )
        elif dims is not None:
            hint = _names_hint(dims, element)
            expected = _EXPECTED_COEFFICIENT.get(type(element))
            if expected is not None and getattr(element, "stretch", getattr(element, "rate", None)) is not None:
                hint = f"{hint}; {expected}" if hint else expected
        raise builder.error(f"{element.text}: {exc.message}", element.span, hint=hint, code=codes.DIMENSIONS) from None


_EXPECTED_COEFFICIENT = {
    m.Spring: "a spring's stiffness is in N/m on a stretch that is a length",
    m.Damper: "a damper's coefficient is in N*s/m on a rate that is a speed",
}
"""What a lumped spring's or damper's coefficient is in, said beside the names when its stretch or rate is wrong."""


def _names_hint(dims: Dimensions, element) -> str | None:
    """What the names of a statement are: 'k is in N/m, x is a length'."""
    symbols: set = set()
    for value in vars(element).values():
        items = value.components if isinstance(value, m.Vec) else (value,)
        for item in items:
            if isinstance(item, sp.Basic):
                symbols |= item.free_symbols | item.atoms(AppliedUndef)
    said = []
    for symbol in sorted(symbols, key=str):
        d = dims.of.get(symbol)
        name = dims.names.get(symbol)
        if d is None or name is None:
            continue
        said.append(f"{name} is {d.describe()}" if isinstance(symbol, AppliedUndef) else f"{name} is in {d.si()}")
    return ", ".join(said) if said else None


def _require(dims: Dimensions, value, target: Dimension, what: str, solve: bool, because: str = "") -> None:
    """``value`` must be of ``target`` (inferring its coordinates first when ``solve``)."""
    if solve:
        dims.solve(value, target)
        return
    d = dims.dim(value)
    if d in (None, _NUMBER) or d.same(target):
        return
    raise Mismatch(f"{what} is {d.describe()}{because}")


def _check_element(builder: Draft, dims: Dimensions, element, solve: bool) -> None:
    def body() -> None:
        for position in _positions(element):
            _require(dims, position, LENGTH, f"the position {_show(position)}", solve, ", not a length")
        for angle in _angles(element):
            _require(dims, angle, ANGLE, f"the angle {_show(angle)}", solve, ", not an angle")
        coefficient = _coefficient(element)
        c = None if coefficient is None else dims.dim(coefficient)
        has = "" if c in (None, _NUMBER) else f", {_show(coefficient)} is in {c.si()}"
        if isinstance(element, m.RigidBody):
            for entry in dict.fromkeys(x for row in (element.written or element.inertia) for x in row if x != 0):
                _require(dims, entry, MASS * LENGTH**2, f"the moment of inertia {_show(entry)}", solve, ", not kg*m^2")
        if isinstance(element, (m.Mass, m.Body, m.RigidBody)):
            _require(dims, element.mass, MASS, f"the mass {_show(element.mass)}", solve, ", not a mass")
        if isinstance(element, (m.Body, m.Rotor)):
            inertia = element.inertia
            _require(dims, inertia, MASS * LENGTH**2, f"the moment of inertia {_show(inertia)}", solve, ", not kg*m^2")
        if isinstance(element, m.Spring) and c not in (None, _NUMBER):
            if element.stretch is not None:
                _require(dims, element.stretch, (ENERGY / c) ** Fraction(1, 2), "the stretch", solve, has)
            else:
                _require(dims, coefficient, ENERGY / LENGTH**2, f"the stiffness {_show(coefficient)}", solve)
            if element.natural_length is not None:
                _require(dims, element.natural_length, LENGTH, "the natural length", solve, ", not a length")
        if isinstance(element, m.Torsion) and c not in (None, _NUMBER):
            _require(dims, coefficient, ENERGY, f"the torsional stiffness {_show(coefficient)}", solve, ", not N*m/rad")
        if isinstance(element, m.Damper) and c not in (None, _NUMBER):
            if element.rate is not None:
                _require(dims, element.rate, (POWER / c) ** Fraction(1, 2), "the rate", solve, has)
            else:
                _require(
                    dims, coefficient, POWER / (LENGTH / DURATION) ** 2, f"the coefficient {_show(coefficient)}", solve
                )
        if isinstance(element, m.Cable):
            _require(
                dims, element.tension, ENERGY / LENGTH, f"the tension {_show(element.tension)}", solve, ", not a force"
            )
        if isinstance(element, m.Gravity):
            _require(
                dims, element.g, LENGTH / DURATION**2, f"gravity {_show(element.g)}", solve, ", not an acceleration"
            )
        if isinstance(element, m.EnergyTerm):
            target = ENERGY
            _require(dims, element.expr, target, f"the {element.kind} energy", solve, ", not an energy (J)")
        if isinstance(element, m.Force):
            moved = dims.dim(element.coordinate.symbol)
            if moved not in (None, _NUMBER):
                _require(
                    dims,
                    element.amplitude,
                    ENERGY / moved,
                    "the force",
                    solve,
                    f", and {element.coordinate.name} is {moved.describe()}",
                )
        if isinstance(element, m.PointForce):
            components = element.force.components if isinstance(element.force, m.Vec) else (element.force,)
            for component in components:
                _require(dims, component, ENERGY / LENGTH, f"the force {_show(component)}", solve, ", not a force (N)")
        if isinstance(element, m.Moment):
            _require(dims, element.moment, ENERGY, f"the moment {_show(element.moment)}", solve, ", not a moment (N*m)")

    _run(builder, element, body, dims)


# ------------------------------------------------------------------ continuous members


def _check_members(builder: Draft, dims: Dimensions) -> None:
    """Each member's properties, length, carried values and positions, in the units of :data:`MEMBER_UNITS`
    (E208 at the value); then the member points ``b(a)`` of lumped elements (a at a length) get their
    dimension, a displacement (a shaft's twist: an angle), for the lumped statements' check."""
    if not any(p.symbol == POSITION for p in builder.parameters):  # a parameter x of the file's own is not it
        dims.of[POSITION] = LENGTH  # x along a tapered member
        dims.names[POSITION] = "x"
    for member in builder.members:
        st = member_statement(builder, member)
        if st is None:  # pragma: no cover - every member comes from a statement
            continue

        def require(value, target: Dimension, unit: str, what: str, span, member: m.Member = member) -> None:
            _member_require(builder, dims, member, value, target, unit, what, span)

        written = {binding.name: binding.value.span for binding in st.properties if binding.value is not None}
        for name, value in (*member.properties, *member.shear, *member.damping):
            require(value, *MEMBER_UNITS[name], MEANING[name], written[name])
        require(member.length, LENGTH, "m", "its length", st.length.span)
        for attachment, node in zip(member.attachments, st.carries, strict=True):
            what = attachment.kind
            require(attachment.value, *carried_units(member.kind, what), f"the {what}'s value", node.value.span)
            if attachment.frequency is not None:
                frequency = f"the frequency {attachment.frequency} of the {what}"
                require(attachment.frequency, DURATION**-1, "rad/s", frequency, node.value.span)
            require(attachment.position, LENGTH, "m", f"the position of the {what}", node.at.span)
    for point in builder.member_points:
        member = next(mb for mb in builder.members if mb.name == point.member)
        on = f"the position on the {member.kind} '{member.name}'"
        _member_require(builder, dims, member, point.position, LENGTH, "m", on, point.span)
        dims.names[point.symbol] = str(point.symbol.func)
        dims.of[point.symbol] = ANGLE if member.kind in TWISTED else LENGTH


def _member_require(
    builder: Draft, dims: Dimensions, member: m.Member, value, target: Dimension, unit: str, what: str, span
) -> None:
    """``value`` of ``member`` must be of ``target`` (``unit`` in SI), or E208 at ``span`` with the units of
    its kind of member, and the value that came from ``--set`` when one did."""
    try:
        d = dims.dim(value)
    except Mismatch as exc:
        raise builder.error(f"{what}: {exc.message}", span, code=codes.DIMENSIONS) from None
    if d in (None, _NUMBER) or d.same(target):
        return
    names = sorted(dims.names.get(s, str(s)) for s in value.free_symbols)
    found = f"{_show(value)} is {d.describe()}"
    hint = member_hint(member.kind)
    set_here = [n for n in names if n in builder.overrides]
    if set_here:
        hint = ", ".join(f"{n} = {builder.overrides[n]} comes from --set" for n in set_here) + "; " + hint
    raise builder.error(
        f"the {member.kind} '{member.name}': {what} must be in {unit}, and {found}",
        span,
        hint=hint,
        code=codes.DIMENSIONS,
    )
