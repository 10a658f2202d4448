"""Holonomic constraints: which coordinates they eliminate, which stay implicit.

The result is a :class:`Reduction`: the generalized coordinates, the
dependent coordinates written in them, and the implicit constraints
g(q, t) = 0 kept with Lagrange multipliers.
"""

from __future__ import annotations

from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef

from vibcalc import model as m
from vibcalc.errors import ProblemWarning, VibcalcError, codes
from vibcalc.mechanics.feasibility import lines_of, refuse_unsatisfiable
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline, unlimited


def applied_functions(expr: Any) -> set:
    """The coordinates q(t) (applied undefined functions) in ``expr``."""
    return expr.atoms(AppliedUndef) if hasattr(expr, "atoms") else set()


@frozen_record
class Reduction:
    """How the problem's coordinates reduce to generalized coordinates."""

    coordinates: tuple[m.Coordinate, ...]  # all n, as declared
    generalized: tuple[m.Coordinate, ...]  # the s + (implicit) kept
    eliminated: dict  # dependent q(t) -> expression of the kept q(t) and t
    eliminated_by: dict  # dependent q(t) -> the Constraint that removed it
    implicit: tuple[tuple[sp.Expr, m.Constraint], ...]  # g(q, t) = 0 kept with multipliers
    warnings: tuple[ProblemWarning, ...] = ()  # what the eliminations silently took away (W207)

    @property
    def degrees_of_freedom(self) -> int:
        """s = n − m: the generalized coordinates less the implicit constraints."""
        return len(self.generalized) - len(self.implicit)


def multiplier_names(problem: m.Problem, count: int) -> list[str]:
    """Names for the Lagrange multipliers that no coordinate, parameter or point of the problem has.

    λ when free; else μ, ν, ... (a coordinate may be named ``lambda``).
    """
    taken = {c.name for c in problem.coordinates} | {p.name for p in problem.parameters}
    taken |= {p.name for p in problem.points}
    for base in ("lambda", "mu", "nu", "kappa", "lambda_c"):
        names = [base] if count == 1 else [f"{base}{j + 1}" for j in range(count)]
        if not taken & set(names):
            return names
    return [f"lambda_c{j + 1}" for j in range(count)]  # pragma: no cover


def multiplier_functions(problem: m.Problem, t: sp.Symbol, count: int) -> list:
    """λ(t) per implicit constraint: functions no name in the file can forge (their class carries a marker)."""
    return [sp.Function(name, multiplier=True)(t) for name in multiplier_names(problem, count)]


def _simplified(expr: sp.Expr, deadline: Deadline) -> sp.Expr:
    value, ok = deadline.attempt_within(sp.count_ops(expr), deadline.limits.simplify_ops, sp.simplify, expr)
    return value if ok else expr


def _linear_solution(difference: sp.Expr, coordinate: sp.Expr, deadline: Deadline) -> sp.Expr | None:
    """Solve ``difference = 0`` for ``coordinate`` if it appears linearly with a
    coefficient free of all coordinates; else None."""
    coefficient = sp.expand(difference).coeff(coordinate, 1)
    if coefficient == 0:
        return None
    rest = sp.expand(difference - coefficient * coordinate)
    if rest.has(coordinate) or applied_functions(coefficient) or coefficient.has(sp.Derivative):
        return None
    return _simplified(-rest / coefficient, deadline) if rest.count_ops() < 40 else -rest / coefficient


def reduce_constraints(problem: m.Problem, deadline: Deadline | None = None) -> Reduction:
    """Eliminate explicit constraints by substitution; keep the rest implicit.

    ``constraint theta = x/a`` removes ``theta``; a constraint in which some
    coordinate appears linearly (``x1 + x2 = L``) removes the last such
    coordinate; anything else (``x^2 + y^2 = R^2``) stays implicit and is
    handled with a Lagrange multiplier.

    >>> from vibcalc.lang.build import load
    >>> reduce_constraints(load("coordinates: x, theta\\nparameters: a\\nconstraint theta = x/a")).degrees_of_freedom
    1
    """
    deadline = deadline or unlimited()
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
            simplified = _simplified(difference, deadline)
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
                    solution = _linear_solution(difference, candidate, deadline)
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
    kept = tuple(c for c in problem.coordinates if c.symbol not in eliminated)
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
    refuse_unsatisfiable(problem, implicit, deadline)
    warnings = _fixed_angles(problem, eliminated, eliminated_by)
    if problem.coordinates and len(kept) == len(implicit):
        warnings += (_no_freedom(problem, eliminated),)
    return Reduction(tuple(problem.coordinates), kept, eliminated, eliminated_by, tuple(implicit), warnings)


def _no_freedom(problem: m.Problem, eliminated: dict) -> ProblemWarning:
    """The constraints fix every coordinate (W208): the answers that describe the system say so, and those
    that need motion refuse (:func:`vibcalc.answers.running.refuse_no_freedom`). Where they prescribe one as
    a function of time (``constraint x = sin(t)``) it moves, but nothing is left free."""
    n, c = len(problem.coordinates), len(problem.constraints)
    timed = any(s.name == "t" for value in eliminated.values() for s in getattr(value, "free_symbols", ()))
    return ProblemWarning(
        f"the constraints on {lines_of(problem.constraints)} leave no degree of freedom ({n} coordinate"
        f"{'' if n == 1 else 's'}, {c} constraint{'' if c == 1 else 's'}): "
        + ("the motion is prescribed, nothing is free" if timed else "nothing can move")
        + ", so there is no natural frequency or mode",
        problem.constraints[-1].span,
        hint="remove a constraint to let the system move; verify, response, sweep, simulate, backbone and cycle "
        "refuse a system that cannot move",
        source=problem.source,
        code=codes.NO_FREEDOM,
    )


def _fixed_angles(problem: m.Problem, eliminated: dict, eliminated_by: dict) -> tuple[ProblemWarning, ...]:
    """A body or rotor whose angle a constraint fixes (``constraint theta = 0``): its moment of inertia then
    adds nothing to the equations of motion, which the file does not say (W207)."""
    out = []
    for element in problem.elements:
        if not isinstance(element, (m.Body, m.Rotor)):
            continue
        written = applied_functions(element.angle)
        if not written or applied_functions(element.angle.xreplace(eliminated)):
            continue
        names = sorted(str(q.func.__name__) for q in written)
        lines = sorted({eliminated_by[q].span.line for q in written if q in eliminated_by})
        out.append(
            ProblemWarning(
                f"the angle of this {'body' if isinstance(element, m.Body) else 'rotor'} ({', '.join(names)}) "
                f"is fixed once the constraint on line {', '.join(map(str, lines))} eliminates it: its moment of "
                "inertia adds nothing to the equations of motion",
                element.span,
                hint="if the body turns, give it an angle that a coordinate keeps (e.g. 'constraint theta = x/r' "
                "for rolling); if it does not, a 'mass' says so",
                source=problem.source,
                code=codes.FIXED_ANGLE,
            )
        )
    return tuple(out)
