"""Energies: the elements of a problem as T, V, D and Q in its generalized coordinates.

:class:`Mechanics` is the problem written in the generalized coordinates
q(t) (``q.diff(t)`` is the generalized velocity): the constraint
:class:`~vibcalc.mechanics.constraints.Reduction`, each element's inertial,
potential and dissipative term, and the virtual work of the forces. Each
piece is computed once, on first use. :func:`energies` collects the totals
T, V, D, Q and L = T − V as a plain :class:`Energies`.
"""

from __future__ import annotations

from fractions import Fraction
from functools import cached_property
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc import model as m
from vibcalc.lang.sums import SumMap
from vibcalc.mechanics.constraints import Reduction, reduce_constraints
from vibcalc.mechanics.lagrange import LagrangesEquations, lagranges_equations
from vibcalc.mechanics.polynomials import Atoms, NotPolynomial, add, multiply, scale
from vibcalc.mechanics.rigid import BodyRotation, body_rotation
from vibcalc.mechanics.tidy import tidy, tidy_polynomial
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline, unlimited

if TYPE_CHECKING:
    from vibcalc.mechanics.nonholonomic import VelocityRows

# ------------------------------------------------------------------- elements


@frozen_record
class InertialPart:
    """A term w/2 |d/dt r|^2 of T: a mass with its position, or a rotation."""

    weight: sp.Expr
    components: tuple  # r(q(t), t)
    element: m.Element


@frozen_record
class ScalarTerm:
    """c/2 * rate^2 of D, or a potential term, tagged with its element (and, for gravity, the mass or
    body it acts on: one gravity line has a term for each)."""

    expr: sp.Expr
    element: m.Element
    acts_on: m.Element | None = None


def vector_components(position: Any) -> tuple:
    """The components of a position: a vector's, or a scalar alone."""
    if isinstance(position, m.Vec):
        return position.components
    return (position,)


def vector_norm(components: Any) -> sp.Expr:
    """|v| of the components (0 exactly when every component is 0)."""
    squared = sum(c**2 for c in components)
    if squared == 0:
        return sp.Integer(0)
    return sp.sqrt(squared)


class Mechanics:
    """A problem in its generalized coordinates: the pieces of T, V, D and Q.

    >>> from vibcalc.lang.build import load
    >>> Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x")).potential_energy
    k*x(t)**2/2
    """

    def __init__(self, problem: m.Problem, deadline: Deadline | None = None):
        self.problem = problem
        self.deadline = deadline or unlimited()

    # ---- coordinates -----------------------------------------------------
    @cached_property
    def reduction(self) -> Reduction:
        """The constraints eliminated or kept implicit."""
        return reduce_constraints(self.problem, self.deadline)

    @property
    def t(self):
        """The time symbol."""
        return self.problem.time

    @cached_property
    def q(self) -> list:
        """The generalized coordinates q(t)."""
        return [c.symbol for c in self.reduction.generalized]

    @cached_property
    def qd(self) -> list:
        """The generalized velocities q̇(t)."""
        return [c.diff(self.t) for c in self.q]

    def substitute(self, expr):
        """Express ``expr`` in the generalized coordinates."""
        eliminated = self.reduction.eliminated
        if not eliminated or not hasattr(expr, "has"):
            return expr
        if expr.has(sp.Derivative):
            return expr.subs(eliminated).doit()
        return expr.xreplace(eliminated)

    def substitute_all(self, components) -> tuple:
        """Each component in the generalized coordinates."""
        return tuple(self.substitute(c) for c in components)

    def reference(self, expr):
        """``expr`` in the reference configuration: every coordinate 0, t = 0."""
        zero = {c.symbol: sp.Integer(0) for c in self.problem.coordinates}  # x(t) -> 0 stays a sympy 0
        return expr.xreplace(zero).xreplace({self.t: sp.Integer(0)})

    # ---- elements to energies ---------------------------------------------
    @cached_property
    def gravity(self) -> m.Gravity | None:
        """The problem's gravity element, if any."""
        found = self.problem.elements_of(m.Gravity)
        return found[0] if found else None

    def down(self, dimension: int):
        """The unit vector of gravity in ``dimension`` dimensions (None along a line)."""
        g = self.gravity
        if g is None or (g.line_axis is not None and g.direction is None):
            return None
        if g.direction is not None:
            if not g.reaches(dimension):
                return None  # along z, a coordinate's name, for a point in the plane: it cannot act there
            comps = tuple(g.direction.components)[:dimension]
            comps += (0,) * (dimension - len(comps))  # `along y` in space: (0, -1, 0)
            return tuple(c / vector_norm(comps) for c in comps)
        return (0, -1) if dimension == 2 else (0, 0, -1)

    @cached_property
    def inertial_parts(self) -> list[InertialPart]:
        """w/2 |ṙ|² terms of T: each mass with its position, each rotation with its angle."""
        parts = []
        for element in self.problem.elements:
            if isinstance(element, (m.Mass, m.Body, m.RigidBody)):
                comps = self.substitute_all(vector_components(element.position))
                if comps:
                    parts.append(InertialPart(element.mass, comps, element))
            if isinstance(element, (m.Body, m.Rotor)):
                parts.append(InertialPart(element.inertia, (self.substitute(element.angle),), element))
        return parts

    @cached_property
    def body_rotations(self) -> list[BodyRotation]:
        """R, ω and ½ ω·I_G·ω of each 3-D rigid body (in the file's coordinates)."""
        return [body_rotation(e, self.t, self.deadline) for e in self.problem.elements_of(m.RigidBody)]

    @cached_property
    def kinetic_terms(self) -> list[ScalarTerm]:
        """The kinetic-energy terms that are not ½ w |ṙ|²: each 3-D body's ½ ω·I_G·ω, and the terms written
        out."""
        rotational = [ScalarTerm(self.substitute(r.energy), r.element) for r in self.body_rotations]
        return rotational + [
            ScalarTerm(self.substitute(e.expr), e)
            for e in self.problem.elements_of(m.EnergyTerm)
            if e.kind == "kinetic"
        ]

    def spring_stretch(self, spring: m.Spring):
        """The stretch of a spring in the original coordinates."""
        if spring.stretch is not None:
            return spring.stretch
        return self._extension(spring.a, spring.b, spring.along, spring.natural_length)

    def _extension(self, a, b, along, natural_length):
        if isinstance(a, m.Vec) or isinstance(b, m.Vec):
            a_c, b_c = vector_components(a), vector_components(b)
            dim = max(len(a_c), len(b_c))
            a_c = a_c or (0,) * dim
            b_c = b_c or (0,) * dim
            diff = tuple(bb - aa for aa, bb in zip(a_c, b_c))
            if along is not None:
                u = along.components
                length = sum(d * c for d, c in zip(diff, u)) / vector_norm(u)
            else:
                length = vector_norm(diff)
        else:
            length = b - a
        if natural_length is None:
            natural_length = self.reference(length)
        return length - natural_length

    @cached_property
    def potential_terms(self) -> list[ScalarTerm]:
        """The terms of V: gravity, springs, torsion springs, cables, written-out terms."""
        terms = []
        g = self.gravity
        for element in self.problem.elements:
            if isinstance(element, (m.Mass, m.Body, m.RigidBody)) and g is not None:
                height = self._gravity_height(element.position)
                if height is not None:
                    terms.append(ScalarTerm(self.substitute(-element.mass * g.g * height), g, element))
            if isinstance(element, m.Spring):
                stretch = self.substitute(self.spring_stretch(element))
                terms.append(ScalarTerm(element.stiffness * stretch**2 / 2, element))
            elif isinstance(element, m.Torsion):
                angle = self.substitute(element.angle)
                terms.append(ScalarTerm(element.stiffness * angle**2 / 2, element))
            elif isinstance(element, m.Cable):
                length = self.substitute(self._extension(element.a, element.b, None, 0))
                terms.append(ScalarTerm(element.tension * length, element))
            elif isinstance(element, m.EnergyTerm) and element.kind == "potential":
                terms.append(ScalarTerm(self.substitute(element.expr), element))
        return terms

    def _gravity_height(self, position):
        """The distance travelled along gravity's direction (V = -m g · this)."""
        g = self.gravity
        if isinstance(position, m.Vec):
            if not position.components:
                return None
            down = self.down(len(position.components))
            if down is None:
                return None
            return sp.Add(*[_times(c, d, self) for c, d in zip(position.components, down) if d != 0])
        if g.line_axis is None:
            return None
        sign = -1 if g.line_axis.could_extract_minus_sign() else 1
        return sign * position

    @cached_property
    def dissipation_terms(self) -> list[ScalarTerm]:
        """c/2 (rate)² of each damper."""
        terms = []
        for element in self.problem.elements_of(m.Damper):
            if element.rate is not None:
                rate = self.substitute(element.rate)
            else:
                extension = self.substitute(self._extension(element.a, element.b, element.along, 0))
                rate = extension.diff(self.t)
            terms.append(ScalarTerm(element.coefficient * rate**2 / 2, element))
        return terms

    @cached_property
    def virtual_work(self) -> list[tuple[sp.Expr, sp.Expr, m.Element]]:
        """(force, displacement it works on as expression of q, element): δW = Σ force · δdisplacement.

        A force on a coordinate works on that coordinate, a moment on its angle,
        a force vector at a point on each of the point's components (F · δP)."""
        out: list[tuple[sp.Expr, sp.Expr, m.Element]] = []
        for element in self.problem.elements:
            if isinstance(element, m.Force):
                out.append((self.substitute(element.amplitude), self.substitute(element.coordinate.symbol), element))
            elif isinstance(element, m.Moment):
                out.append((self.substitute(element.moment), self.substitute(element.angle), element))
            elif isinstance(element, m.PointForce):
                forces = self.substitute_all(vector_components(element.force))
                moved = self.substitute_all(vector_components(element.point))
                for f, x in zip(forces, moved):
                    if f != 0:
                        out.append((f, x, element))
        return out

    def held(self, still: Any) -> Mechanics:
        """The same system with ``still`` (an expression -> expression) applied to every term of T, V, D
        and Q, after the natural lengths are fixed by the file's reference configuration: e.g. a moving
        support held at its mean position. The constraints' reduction is this one's."""
        held = Mechanics(self.problem, self.deadline)
        held.__dict__["reduction"] = self.reduction
        held.__dict__["inertial_parts"] = [
            InertialPart(still(p.weight), tuple(still(c) for c in p.components), p.element) for p in self.inertial_parts
        ]
        for name in ("kinetic_terms", "potential_terms", "dissipation_terms"):
            held.__dict__[name] = [ScalarTerm(still(term.expr), term.element) for term in getattr(self, name)]
        held.__dict__["virtual_work"] = [(still(f), still(x), element) for f, x, element in self.virtual_work]
        return held

    # ---- totals ------------------------------------------------------------
    @cached_property
    def potential_energy(self) -> sp.Expr:
        """V, the sum of the potential terms."""
        return sp.Add(*[term.expr for term in self.potential_terms])

    @cached_property
    def dissipation(self) -> sp.Expr:
        """D, Rayleigh's dissipation function."""
        return sp.Add(*[term.expr for term in self.dissipation_terms])

    @cached_property
    def generalized_forces(self) -> list:
        """Q_i = Σ F ∂x/∂q_i for each generalized coordinate (F · ∂P/∂q_i for a force vector at P)."""
        forces = []
        for q in self.q:
            total = sp.Integer(0)
            for amplitude, moved, _ in self.virtual_work:
                total += amplitude * moved.diff(q)
            forces.append(total)
        return forces

    @cached_property
    def multipliers(self) -> list:
        """λ(t), one per implicit constraint."""
        from vibcalc.mechanics.constraints import multiplier_functions

        return multiplier_functions(self.problem, self.t, len(self.reduction.implicit))

    @cached_property
    def energies(self) -> Energies:
        """T, V, D, Q and L as written in the working."""
        return energies(self)

    @cached_property
    def lagrange(self) -> LagrangesEquations:
        """Lagrange's equations and the derivatives they are made of."""
        return lagranges_equations(self, self.energies)

    @cached_property
    def velocity_rows(self) -> VelocityRows:
        """The velocity constraints' rows A(q) q̇ = 0 and Lagrange's equations with their multipliers."""
        from vibcalc.mechanics.nonholonomic import velocity_rows

        return velocity_rows(self)

    @property
    def equations_of_motion(self) -> list:
        """d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ − Q − Σλ ∂g/∂q = 0 for each q, tidied."""
        return self.lagrange.equations

    @cached_property
    def equations_for_numbers(self) -> list:
        """The same equations as :attr:`equations_of_motion`, derived from the same (tidied) L but not
        tidied themselves: what a simulation evaluates, where the way a person writes them does not
        matter. The tidied ones when they are already at hand."""
        if "lagrange" in self.__dict__:
            return self.equations_of_motion
        return lagranges_equations(self, self.energies, tidied=False).equations


@frozen_record
class Energies:
    """The totals of a system in its generalized coordinates q(t)."""

    kinetic_energy: sp.Expr  # T, tidied
    potential_energy: sp.Expr  # V
    dissipation: sp.Expr  # D
    dissipation_tidied: sp.Expr
    generalized_forces: tuple  # Q_i, one per generalized coordinate
    lagrangian: sp.Expr  # L = T − V


def energies(mech: Mechanics) -> Energies:
    """T = Σ m/2 |v|² + Σ I/2 φ̇² (+ written-out terms), V, D, Q and L = T − V.

    >>> from vibcalc.lang.build import load
    >>> energies(Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x"))).lagrangian
    -k*x(t)**2/2 + m*Derivative(x(t), t)**2/2
    """
    with mech.deadline.step("the energies (T, V and D)"):  # for an expiry in them to name
        T = _polynomial_kinetic_energy(mech)
        if T is None:
            total = sp.Integer(0)
            for part in mech.inertial_parts:
                speed2 = sum(c.diff(mech.t) ** 2 for c in part.components)
                total += part.weight * speed2 / 2
            for term in mech.kinetic_terms:
                total += term.expr
            T = tidy(total, mech.deadline)
        V = mech.potential_energy
        D = mech.dissipation
        return Energies(T, V, D, tidy(D, mech.deadline), tuple(mech.generalized_forces), T - V)


def _polynomial_kinetic_energy(mech: Mechanics) -> Any:
    """T = Σ w/2 |ṙ|² + the written-out terms, tidied, by polynomial arithmetic in the atoms of the
    positions (the same terms as the expanded sum of sympy's derivatives, without building them: the
    |v|² of a 20-link pendulum is a square of 20 terms); None when a position or weight is not a
    polynomial in such atoms."""
    atoms = Atoms(tuple(mech.q), mech.t)
    try:
        parts = []
        for part in mech.inertial_parts:
            speed2 = add(*[_square(atoms.rate(atoms.polynomial(c))) for c in part.components])
            parts.append(scale(multiply(atoms.polynomial(part.weight), speed2), Fraction(1, 2)))
        parts += [atoms.polynomial(term.expr) for term in mech.kinetic_terms]
    except NotPolynomial:
        return None
    return tidy_polynomial(add(*parts), atoms, mech.deadline)


def _square(p: dict) -> dict:
    return multiply(p, p)


def _times(component: Any, factor: Any, mech: Mechanics) -> Any:
    """``component * factor``. A rational times a long sum is the sum of its terms times the rational
    (sympy distributes it and sorts the terms anew): a point built link by link is scaled from the point
    above it (one :class:`~vibcalc.lang.sums.SumMap` per factor and problem)."""
    if not isinstance(factor, (int, sp.Rational)) or factor == 1 or not isinstance(component, sp.Add):
        return component * factor
    maps = mech.__dict__.setdefault("_scaled_sums", {})
    if factor not in maps:
        maps[factor] = SumMap(lambda term: term * factor)
    return maps[factor](component)
