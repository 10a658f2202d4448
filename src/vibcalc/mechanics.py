"""Mechanics: constraints, generalized coordinates, T, V, D, Q and Lagrange's equations.

Reads a :class:`~vibcalc.model.Problem`; knows nothing of rendering. All
expressions here are in the generalized coordinates as functions of time
``q(t)``, so ``q.diff(t)`` is the generalized velocity.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp
from sympy.core.function import AppliedUndef

from vibcalc import model as m
from vibcalc.errors import VibcalcError
from vibcalc.steps import Labelled, StepLog, partial


def applied_functions(expr) -> set:
    return expr.atoms(AppliedUndef) if hasattr(expr, "atoms") else set()


# ------------------------------------------------------------------ constraints


@dataclass
class Reduction:
    """How the problem's coordinates reduce to generalized coordinates."""

    coordinates: list[m.Coordinate]  # all n, as declared
    generalized: list[m.Coordinate]  # the s + (implicit) kept
    eliminated: dict  # dependent q(t) -> expression of the kept q(t) and t
    eliminated_by: dict  # dependent q(t) -> the Constraint that removed it
    implicit: list[tuple[sp.Expr, m.Constraint]]  # g(q, t) = 0 kept with multipliers

    @property
    def degrees_of_freedom(self) -> int:
        return len(self.generalized) - len(self.implicit)


def _linear_solution(difference, coordinate):
    """Solve ``difference = 0`` for ``coordinate`` if it appears linearly with a
    coefficient free of all coordinates; else None."""
    coefficient = sp.expand(difference).coeff(coordinate, 1)
    if coefficient == 0:
        return None
    rest = sp.expand(difference - coefficient * coordinate)
    if rest.has(coordinate) or applied_functions(coefficient) or coefficient.has(sp.Derivative):
        return None
    return sp.simplify(-rest / coefficient) if rest.count_ops() < 40 else -rest / coefficient


def reduce_constraints(problem: m.Problem) -> Reduction:
    """Eliminate explicit constraints by substitution; keep the rest implicit.

    ``constraint theta = x/a`` removes ``theta``; a constraint in which some
    coordinate appears linearly (``x1 + x2 = L``) removes the last such
    coordinate; anything else (``x^2 + y^2 = R^2``) stays implicit and is
    handled with a Lagrange multiplier.
    """
    eliminated: dict = {}
    eliminated_by: dict = {}
    implicit: list = []
    order = [c.symbol for c in problem.coordinates]
    for constraint in problem.constraints:
        lhs = constraint.lhs.xreplace(eliminated)
        rhs = constraint.rhs.xreplace(eliminated)
        difference = sp.expand(lhs - rhs)
        present = applied_functions(difference)
        if not present:
            simplified = sp.simplify(difference)
            if simplified == 0:
                raise VibcalcError(
                    "this constraint is redundant: the constraints above it already imply it",
                    constraint.span,
                    hint="remove it; each constraint must remove one degree of freedom",
                    source=problem.source,
                )
            raise VibcalcError(
                "this constraint contradicts the constraints above it",
                constraint.span,
                hint=f"after substituting them it says {sp.sstr(simplified)} = 0",
                source=problem.source,
            )
        target = solution = None
        for side, other in ((lhs, rhs), (rhs, lhs)):
            if side in present and side in order and not other.has(side):
                target, solution = side, other
                break
        if target is None:
            for candidate in reversed(order):
                if candidate in present and candidate not in eliminated:
                    solution = _linear_solution(difference, candidate)
                    if solution is not None:
                        target = candidate
                        break
        if target is None:
            implicit.append((difference, constraint))
            continue
        eliminated = {k: v.xreplace({target: solution}) for k, v in eliminated.items()}
        eliminated[target] = solution
        eliminated_by[target] = constraint
        implicit = [(g.xreplace({target: solution}), c) for g, c in implicit]
    kept = [c for c in problem.coordinates if c.symbol not in eliminated]
    for g, constraint in implicit:
        if not applied_functions(g):
            raise VibcalcError(
                "this constraint is redundant or contradicts the others",
                constraint.span,
                source=problem.source,
            )
    if len(kept) - len(implicit) < 0:
        raise VibcalcError(
            "there are more constraints than coordinates",
            problem.constraints[-1].span,
            source=problem.source,
        )
    return Reduction(problem.coordinates, kept, eliminated, eliminated_by, implicit)


# ------------------------------------------------------------------- elements


@dataclass
class InertialPart:
    """A term w/2 |d/dt r|^2 of T: a mass with its position, or a rotation."""

    weight: sp.Expr
    components: tuple  # r(q(t), t)
    element: m.Element


@dataclass
class ScalarTerm:
    """c/2 * rate^2 of D, or a potential term, tagged with its element."""

    expr: sp.Expr
    element: m.Element


def _components(position) -> tuple:
    if isinstance(position, m.Vec):
        return position.components
    return (position,)


def _norm(components) -> sp.Expr:
    squared = sum(c**2 for c in components)
    if squared == 0:
        return sp.Integer(0)
    return sp.sqrt(squared)


@dataclass
class Mechanics:
    """The energies and equations of a problem in its generalized coordinates."""

    problem: m.Problem
    steps: StepLog = field(default_factory=StepLog)  # StepLog(recording=False) to skip the working

    # ---- coordinates -----------------------------------------------------
    @cached_property
    def reduction(self) -> Reduction:
        reduction = reduce_constraints(self.problem)
        self._record_constraints(reduction)
        return reduction

    @property
    def t(self):
        return self.problem.time

    @cached_property
    def q(self) -> list:
        return [c.symbol for c in self.reduction.generalized]

    @cached_property
    def qd(self) -> list:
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
        return tuple(self.substitute(c) for c in components)

    def reference(self, expr):
        """``expr`` in the reference configuration: every coordinate 0, t = 0."""
        zero = {c.symbol: 0 for c in self.problem.coordinates}
        return expr.xreplace(zero).xreplace({self.t: 0})

    # ---- elements to energies ---------------------------------------------
    @cached_property
    def gravity(self) -> m.Gravity | None:
        found = self.problem.elements_of(m.Gravity)
        return found[0] if found else None

    def down(self, dimension: int):
        g = self.gravity
        if g is None or g.line_axis is not None:
            return None
        if g.direction is not None:
            comps = g.direction.components
            return tuple(c / _norm(comps) for c in comps)
        return (0, -1) if dimension == 2 else (0, 0, -1)

    @cached_property
    def inertial_parts(self) -> list[InertialPart]:
        parts = []
        for element in self.problem.elements:
            if isinstance(element, (m.Mass, m.Body)):
                comps = self.substitute_all(_components(element.position))
                if comps:
                    parts.append(InertialPart(element.mass, comps, element))
            if isinstance(element, (m.Body, m.Rotor)):
                parts.append(
                    InertialPart(element.inertia, (self.substitute(element.angle),), element)
                )
        return parts

    @cached_property
    def kinetic_terms(self) -> list[ScalarTerm]:
        return [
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
            a_c, b_c = _components(a), _components(b)
            dim = max(len(a_c), len(b_c))
            a_c = a_c or (0,) * dim
            b_c = b_c or (0,) * dim
            diff = tuple(bb - aa for aa, bb in zip(a_c, b_c))
            if along is not None:
                u = along.components
                length = sum(d * c for d, c in zip(diff, u)) / _norm(u)
            else:
                length = _norm(diff)
        else:
            length = b - a
        if natural_length is None:
            natural_length = self.reference(length)
        return length - natural_length

    @cached_property
    def potential_terms(self) -> list[ScalarTerm]:
        terms = []
        g = self.gravity
        for element in self.problem.elements:
            if isinstance(element, (m.Mass, m.Body)) and g is not None:
                height = self._gravity_height(element.position)
                if height is not None:
                    terms.append(ScalarTerm(self.substitute(-element.mass * g.g * height), g))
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
            return sum(c * d for c, d in zip(position.components, down))
        if g.line_axis is None:
            return None
        sign = -1 if g.line_axis.could_extract_minus_sign() else 1
        return sign * position

    @cached_property
    def dissipation_terms(self) -> list[ScalarTerm]:
        terms = []
        for element in self.problem.elements_of(m.Damper):
            if element.rate is not None:
                rate = self.substitute(element.rate)
            else:
                extension = self.substitute(
                    self._extension(element.a, element.b, element.along, 0)
                )
                rate = extension.diff(self.t)
            terms.append(ScalarTerm(element.coefficient * rate**2 / 2, element))
        return terms

    @cached_property
    def virtual_work(self) -> list[tuple[sp.Expr, sp.Expr, m.Force]]:
        """(force, moved coordinate as expression of q, element) for each force."""
        out = []
        for force in self.problem.elements_of(m.Force):
            out.append(
                (self.substitute(force.amplitude), self.substitute(force.coordinate.symbol), force)
            )
        return out

    # ---- symbolic energies in q(t) ------------------------------------------
    @cached_property
    def kinetic_energy(self) -> sp.Expr:
        total = sp.Integer(0)
        for part in self.inertial_parts:
            speed2 = sum(c.diff(self.t) ** 2 for c in part.components)
            total += part.weight * speed2 / 2
        for term in self.kinetic_terms:
            total += term.expr
        return tidy(total)

    @cached_property
    def potential_energy(self) -> sp.Expr:
        return sp.Add(*[term.expr for term in self.potential_terms])

    @cached_property
    def dissipation(self) -> sp.Expr:
        return sp.Add(*[term.expr for term in self.dissipation_terms])

    @cached_property
    def generalized_forces(self) -> list:
        forces = []
        for q in self.q:
            total = sp.Integer(0)
            for amplitude, moved, _ in self.virtual_work:
                total += amplitude * moved.diff(q)
            forces.append(total)
        return forces

    @cached_property
    def lagrangian(self) -> sp.Expr:
        return self.kinetic_energy - self.potential_energy

    # ---- Lagrange's equations -----------------------------------------------
    @cached_property
    def multipliers(self) -> list:
        n = len(self.reduction.implicit)
        if n == 0:
            return []
        if n == 1:
            return [sp.Function("lambda")(self.t)]
        return [sp.Function(f"lambda{j + 1}")(self.t) for j in range(n)]

    @cached_property
    def equations_of_motion(self) -> list:
        """d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ − Q − Σλ ∂g/∂q = 0 for each q, tidied."""
        _ = self.reduction  # records the constraint steps before the energies
        self._record_energies()
        L = self.lagrangian
        D = self.dissipation
        equations = []
        for i, (q, qd) in enumerate(zip(self.q, self.qd)):
            dL_dqd = tidy(L.diff(qd))
            ddt = tidy(dL_dqd.diff(self.t))
            dL_dq = tidy(L.diff(q))
            lhs = ddt - dL_dq
            explanation = f"for the generalized coordinate {q.func.__name__}"
            rhs_terms = []
            if D != 0:
                dD = tidy(D.diff(qd))
                if dD != 0:
                    lhs += dD
            Q = self.generalized_forces[i]
            for lam, (g, _) in zip(self.multipliers, self.reduction.implicit):
                coefficient = tidy(g.diff(q))
                if coefficient != 0:
                    rhs_terms.append(lam * coefficient)
            rhs = Q + sp.Add(*rhs_terms)
            equation = sp.Eq(tidy(lhs), tidy(rhs))
            name = q.func.__name__
            self.steps.add(
                "lagrange",
                f"Lagrange's equation for {name}",
                [
                    _labelled(partial("L", name, velocity=True), dL_dqd),
                    _labelled(partial("L", name, velocity=True, time_derivative=True), ddt),
                    _labelled(partial("L", name), dL_dq),
                ],
                explanation,
            )
            equations.append(equation)
        self.steps.add(
            "lagrange",
            "Lagrange's equations",
            equations,
            "d/dt(∂L/∂q') − ∂L/∂q + ∂D/∂q' = Q"
            + (" + λ ∂g/∂q" if self.multipliers else "")
            + ", in full nonlinear form",
        )
        return equations

    # ---- the working ------------------------------------------------------------
    def _record_constraints(self, reduction: Reduction) -> None:
        p = self.problem
        n, mm = len(p.coordinates), len(p.constraints)
        names = ", ".join(c.name for c in p.coordinates)
        formulas = [sp.Eq(c.lhs, c.rhs) for c in p.constraints]
        self.steps.add(
            "constraints",
            "Coordinates and constraints",
            formulas,
            f"n = {n} coordinate{'s' * (n != 1)} ({names}), m = {mm} holonomic constraint{'s' * (mm != 1)}: "
            f"s = n − m = {reduction.degrees_of_freedom} degree{'s' * (reduction.degrees_of_freedom != 1)} of freedom",
        )
        if reduction.eliminated:
            self.steps.add(
                "constraints",
                "Eliminated by substitution",
                [sp.Eq(k, v) for k, v in reduction.eliminated.items()],
                "each explicit constraint removes its dependent coordinate",
            )
        gen = ", ".join(c.name for c in reduction.generalized)
        explanation = f"generalized coordinates: {gen}"
        if reduction.implicit:
            explanation += (
                f"; {len(reduction.implicit)} implicit constraint(s) kept with Lagrange multipliers"
            )
        self.steps.add(
            "constraints",
            "Generalized coordinates",
            [sp.Symbol(c.name) for c in reduction.generalized],
            explanation,
        )

    _energies_recorded = False

    def _record_energies(self) -> None:
        if self._energies_recorded:
            return
        self._energies_recorded = True
        T, V, D = sp.Symbol("T"), sp.Symbol("V"), sp.Symbol("D")
        self.steps.add(
            "energies",
            "Kinetic energy",
            sp.Eq(T, self.kinetic_energy),
            "T = Σ m/2 |v|² + Σ I/2 φ'² (+ terms written out)",
        )
        self.steps.add(
            "energies",
            "Potential energy",
            sp.Eq(V, self.potential_energy),
            "gravity, springs, torsion springs, cables and written-out terms",
        )
        if self.dissipation != 0:
            self.steps.add(
                "energies",
                "Rayleigh dissipation function",
                sp.Eq(D, tidy(self.dissipation)),
                "D = Σ c/2 (rate)²",
            )
        if any(f != 0 for f in self.generalized_forces):
            self.steps.add(
                "energies",
                "Generalized forces",
                [sp.Eq(sp.Symbol(f"Q_{q.func.__name__}"), f) for q, f in zip(self.q, self.generalized_forces)],
                "Q_i = Σ F ∂x/∂q_i (virtual work of the non-conservative forces)",
            )
        self.steps.add(
            "energies",
            "Lagrangian",
            sp.Eq(sp.Symbol("L"), self.lagrangian),
            "L = T − V",
        )


def _labelled(label: tuple[str, str], expr) -> Labelled:
    text, latex = label
    return Labelled(text, expr, latex)


TIDY_SECONDS = 3.0  # per expression, across all its coefficients


def tidy(expr, budget_ops: int = 300, seconds: float = TIDY_SECONDS):
    """Write an expression the way a person would: grouped by its velocity and
    acceleration monomials (ẍ, ẋ², ẋθ̇, ...), each coefficient simplified on
    its own. Simplifying the small coefficients separately is what keeps a
    10-link pendulum's equations quick; past the time budget the remaining
    coefficients are left expanded."""
    import time

    from vibcalc.budget import attempt

    if not isinstance(expr, sp.Expr) or expr == 0:
        return expr
    groups: dict = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        motion, rest = [], []
        for factor in sp.Mul.make_args(term):
            base = factor.base if factor.is_Pow else factor
            (motion if isinstance(base, sp.Derivative) else rest).append(factor)
        groups.setdefault(sp.Mul(*motion), []).append(sp.Mul(*rest))
    deadline = time.monotonic() + seconds
    pieces = []
    for monomial in sorted(groups, key=_motion_order):
        coefficient = sp.Add(*groups[monomial])
        left = deadline - time.monotonic()
        if left > 0 and coefficient.has(sp.sin, sp.cos) and coefficient.count_ops() <= budget_ops:
            simplified, ok = attempt(left, lambda c=coefficient: sp.expand(sp.trigsimp(c)))
            if ok and simplified.count_ops() <= coefficient.count_ops():
                coefficient = simplified
        pieces.append(coefficient * monomial)
    return sp.Add(*pieces)


def _motion_order(monomial):
    """Accelerations first, then velocities, then the rest (as a person writes)."""
    orders = [d.derivative_count for d in monomial.atoms(sp.Derivative)]
    return (-max(orders, default=0), sp.default_sort_key(monomial))
