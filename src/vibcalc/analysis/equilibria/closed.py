"""Equilibria in closed form: exact linear statics, ``sympy.solve`` on the static equations, and closed forms
for equilibria found in numbers (factor by factor, within a count of solves).

Every symbolic call goes through the run's deadline; the closed forms of numeric roots make at most
``Limits.solves`` calls of ``sympy.solve`` all told, each on equations within ``Limits.solve_ops``
(:class:`ClosedFormBudget`). Each ``solve`` is asked once per problem (its outcome is kept), and
equations it cannot answer in a short time are not handed to it (:func:`beyond_solve`): a
coordinate both inside and outside sin/cos (x + R·sin(x/R), no algorithm), sin and cos
of one angle together (a·sinθ + b·cosθ, 0.5 s through tan(θ/2)), and a system with
square roots of the coordinates (a spring's length: seconds, then nothing).
``solve`` reaches trigonometric equations through tan(θ/2) and misses θ = π:
:func:`half_turn_equilibria` adds the half-turn partners.
"""

from __future__ import annotations

import math
from typing import Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.newton import NumericStatics
from vibcalc.analysis.equilibria.problem import Equilibrium, EquilibriumContext, multipliers_at, residual_zero
from vibcalc.analysis.forms import StaticForms
from vibcalc.analysis.linear.lu import lu_solve
from vibcalc.errors import VibcalcError
from vibcalc.mechanics.feasibility import undecided
from vibcalc.runtime.deadline import BEYOND_LIMITS, Deadline, Outcome


class ClosedFormBudget:
    """What is left of the closed forms' solves (``Limits.solves``); every attempt goes through the deadline."""

    def __init__(self, deadline: Deadline):
        self.deadline = deadline
        self.left = deadline.limits.solves
        self.reason = ""
        self.solved: dict[tuple, Outcome] = {}  # (equation, unknown) -> the outcome of its one solve

    def solve(self, expr: sp.Expr, q: sp.Symbol) -> Outcome:
        """``sympy.solve(expr, q)`` within the budget, once per equation: every numeric root asks the same ones
        (a failure is not retried: the answer would be the same); not tried when
        :func:`beyond_solve` says it cannot finish."""
        key = (expr, q)
        if key not in self.solved:
            self.solved[key] = self._unless_beyond([expr], [q], True) or self._solve(expr, q)
        return self.solved[key]

    def solve_system(self, equations: list, unknowns: list) -> Outcome:
        """``sympy.solve(equations, unknowns, dict=True)`` within the budget, unless it cannot finish."""
        return self._unless_beyond(equations, unknowns, False) or self._solve(equations, unknowns, dict=True)

    def _unless_beyond(self, equations: list, unknowns: list, single: bool) -> Outcome | None:
        """The failed outcome of a solve not tried (once the budget is spent: beyond the limits, as any)."""
        if self.left <= 0:
            return None
        why = beyond_solve(equations, unknowns, single)
        if not why:
            return None
        self.reason = self.reason or why
        return Outcome(None, False, why)

    def _solve(self, equations: Any, unknowns: Any, **kwargs: Any) -> Outcome:
        """One ``sympy.solve``: it uses up one of the budget's solves (none left, or equations over
        ``Limits.solve_ops``: not tried, beyond the limits)."""
        if self.left <= 0:
            outcome = Outcome(None, False, BEYOND_LIMITS)
        else:
            self.left -= 1
            limit = self.deadline.limits.solve_ops
            outcome = self.deadline.attempt_within(lim.ops(equations), limit, sp.solve, equations, unknowns, **kwargs)
        if not outcome.ok and not self.reason:
            self.reason = outcome.reason
        return outcome

    def factor_terms(self, expr: sp.Expr) -> Outcome:
        """``sympy.factor_terms(expr)`` (a pass over the terms, no search), within ``Limits.simplify_ops``."""
        return lim.attempt_simplify(self.deadline, expr, sp.factor_terms)


# what sympy's solve cannot do in a short time, and why: the reason becomes the note under the answers
NOT_SOUGHT = "not sought"
_TRIG = (sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc)


def beyond_solve(equations: list, unknowns: list, single: bool) -> str:
    """Why ``sympy.solve`` finds no closed form of ``equations = 0`` in a short time ("" when it may).
    Measured on sympy 1.14 (CPU s, no limit): x + R·sin(x/R) raises NotImplementedError
    after 1.9 s; F·cosθ − mg·sinθ is solved through tan(θ/2) in 0.5–0.6 s, ten times a hoop's; the
    statics of two pendulums joined by a spring (square roots of the coordinates) return [] after 30 s, of a
    mass between two springs [] after 4.5 s, of a spring pendulum in x, y the answer after 0.8 s."""
    for q in unknowns:
        for e in equations:
            if not e.has(q):
                continue
            trig = {f for f in e.atoms(*_TRIG) if f.has(q)}
            if trig and e.xreplace({f: sp.Dummy() for f in trig}).has(q):
                return f"{NOT_SOUGHT}: equations with {q} both inside and outside sin/cos"
            if len({f.args[0] for f in trig}) > 1 or len({type(f) for f in trig}) > 1:
                return f"{NOT_SOUGHT}: equations with sin and cos of {q} together"
    if not single:
        for e in equations:
            for power in e.atoms(sp.Pow):
                if not power.exp.is_Integer and any(power.base.has(q) for q in unknowns):
                    return f"{NOT_SOUGHT}: equations with square roots of the coordinates"
    return ""


def closed_by_factors(
    ctx: EquilibriumContext, system: NumericStatics, eq: Equilibrium, u: Any, budget: ClosedFormBudget
) -> Equilibrium | None:
    """The numeric root in closed form, where each remaining coordinate is the root of a factor of a
    static equation in that coordinate alone (the hoop's cos θ = g/(RΩ²)); None if some is not."""
    forms = ctx.forms
    if forms.lam or not forms.symbolic:
        return None
    known = {q: v for q, v in eq.values.items() if not isinstance(v, sp.Float)}
    numbers = {q: float(u[i]) for i, q in enumerate(forms.q)}
    progress = True
    while len(known) < len(forms.q) and progress and budget.left > 0:
        progress = False
        for g in forms.gradient:
            expr = g.xreplace(known)
            factored, ok = budget.factor_terms(expr)
            if not ok:
                continue
            for factor in sp.Mul.make_args(factored):
                unknown = (factor.free_symbols & set(forms.q)) - set(known)
                if len(unknown) != 1:
                    continue
                q = unknown.pop()
                solutions, ok = budget.solve(factor, q)
                if not ok or not isinstance(solutions, list):
                    continue
                value = matching_value(forms, q, solutions, numbers[q])
                if value is not None:
                    known[q] = value
                    progress = True
                    break
            if progress:
                break
    if len(known) < len(forms.q):
        return None
    point = {q: known[q] for q in forms.q}
    check = [complex(sp.N(g.xreplace(point).xreplace(forms.values))) for g in forms.gradient]
    if any(abs(c) > 1e-9 * max(1.0, system.residual(u)) for c in check if c == c):
        return None
    return Equilibrium(point, {}, how="symbolic")


def _branch_at_values(expr: Any, values: dict) -> Any:
    """A ``Piecewise`` solution as the branch that holds at the parameters' values: sympy's solve gives
    ``Piecewise(((k − g m)/k, (k − g m)/k ≥ 0), (nan, True))`` where it meets √(y²) = |y|, and the
    equilibria listed are the file's. Unchanged where a condition cannot be decided (symbols)."""
    if not values or not isinstance(expr, sp.Basic) or not expr.has(sp.Piecewise):
        return expr

    def branch(piecewise: sp.Piecewise) -> Any:
        for value, condition in piecewise.args:
            try:
                holds = condition.xreplace(values) if isinstance(condition, sp.Basic) else condition
            except (TypeError, ValueError):  # a comparison sympy cannot make there (zoo ≥ 0): undecided
                return piecewise
            if holds is sp.true or holds is True:
                return value
            if not (holds is sp.false or holds is False):
                return piecewise  # not decided by the values
        return piecewise

    return expr.replace(lambda e: isinstance(e, sp.Piecewise), branch)


def matching_value(forms: StaticForms, q: sp.Symbol, solutions: list, x: float) -> sp.Expr | None:
    """The solution equal to the number x (an angle up to whole turns), wrapped and in its plainest form."""
    for solution in solutions:
        if not isinstance(solution, sp.Expr):
            continue
        solution = _branch_at_values(solution, forms.values)
        try:
            number = complex(sp.N(solution.xreplace(forms.values)))
        except (TypeError, ValueError):
            continue
        if abs(number.imag) > 1e-9 * max(1.0, abs(number.real)):
            continue
        diff = x - number.real
        turns = round(diff / (2 * math.pi)) if q in forms.angle_coordinates else 0
        if abs(diff - 2 * math.pi * turns) <= 1e-8 * (1.0 + abs(x)):
            value = solution + 2 * sp.pi * turns if turns else solution
            if q in forms.angle_coordinates:
                value = su.wrap_angle(value, forms.values)
            return value
    return None


def start_or_numeric_equilibrium(ctx: EquilibriumContext, start: dict) -> Equilibrium:
    # 3. the starting point itself (hanging pendulums, symmetric systems)
    """The starting point when it is an equilibrium itself; otherwise a refusal saying what to give."""
    if not ctx.forms.lam:
        if residual_zero(ctx, start):
            return Equilibrium(dict(start), how="start")
    else:
        point = dict(start)
        lam_solution = multipliers_at(ctx, point)
        if lam_solution is not None and residual_zero(ctx, {**point, **lam_solution}):
            return Equilibrium(point, lam_solution, how="start")
    raise VibcalcError(
        "could not find an equilibrium symbolically",
        hint="give the parameters values (in the file or with --set) so it can be found "
        "numerically, or say where to start with 'about'" + undecided(ctx.mech.reduction.implicit),
        source=ctx.problem.source,
    )


def half_turn_equilibria(ctx: EquilibriumContext, found: list[Equilibrium]) -> list[Equilibrium]:
    """Equilibria that differ from a found one by half a turn of an angle.

    sympy's solve reaches trigonometric equations through tan(θ/2), which
    cannot represent θ = π, so the hoop's top would be lost; try each
    numeric angle shifted by π and keep the shift if the statics hold."""
    known = {tuple(sp.srepr(v) for v in eq.values.values()) for eq in found}
    extra = []
    for eq in found:
        for q in ctx.forms.angle_coordinates:
            value = eq.values[q]
            if not (value / sp.pi).is_rational:
                continue
            shifted = value + sp.pi if (value / sp.pi) <= 0 else value - sp.pi
            point = {**eq.values, q: shifted}
            key = tuple(sp.srepr(v) for v in point.values())
            if key in known:
                continue
            multipliers = multipliers_at(ctx, point)
            if multipliers is None or not residual_zero(ctx, {**point, **multipliers}):
                continue
            known.add(key)
            extra.append(Equilibrium(point, multipliers, how="symbolic"))
    return extra


def linear_equilibrium(ctx: EquilibriumContext, start: dict) -> Equilibrium:
    """The equilibrium of linear statics (K q = F) in closed form, also where K is singular."""
    forms = ctx.forms
    H = forms.hessian
    zero = {q: 0 for q in forms.q}
    rhs = sp.Matrix([-g.xreplace(zero) for g in forms.gradient])
    n = len(forms.q)
    rank = rank_at = None
    if n <= 12 and ctx.problem.fully_numeric:
        # the rank at the values is at most the generic rank: full there, it is full, without the symbolic rank
        at_values = H.xreplace(forms.values)
        rank_at, ok = lim.attempt_on_matrix(ctx.deadline, at_values, at_values.rank)
        rank_at = rank_at if ok else None
        rank = n if rank_at == n else None
    if n <= 12 and rank is None:
        rank, ok = lim.attempt_on_matrix(ctx.deadline, H, H.rank)
        if not ok:
            rank = None
    if rank is None:
        if not ctx.problem.fully_numeric:
            raise VibcalcError(
                "the rank of the linear static equations is too large to find symbolically",
                hint="give the parameters values (in the file or with --set)",
                source=ctx.problem.source,
            )
        rank = rank_at = su.numeric_rank(H, forms.values)  # the rank at the values, as numbers
    if ctx.problem.fully_numeric:
        # the generic rank need not be the rank at the file's values (k·(2R − 1) with R = 1/2, or a spring
        # k = 0 beside a coordinate nothing holds): the values decide
        at_values = H.xreplace(forms.values)
        if rank_at is None:
            rank_at, ok = lim.attempt_on_matrix(ctx.deadline, at_values, at_values.rank)
            if not ok:
                rank_at = su.numeric_rank(H, forms.values)
        if rank_at < rank:
            return Equilibrium(least_squares_statics(ctx, at_values, start, at_values=True), how="linear")
    if rank < n:
        return Equilibrium(least_squares_statics(ctx, H, start), how="linear")
    if n <= 12 or forms.symbolic:
        solution, ok = lim.attempt_on_matrix(ctx.deadline, H, lu_solve, H, rhs)
        if ok:
            values = {
                q: su.simplified(s, ctx.deadline, lambda e: sp.factor(sp.cancel(e))) if s.free_symbols else s
                for q, s in zip(forms.q, solution)
            }
            return Equilibrium(values, how="linear")
        if not ctx.problem.fully_numeric:
            raise VibcalcError(
                "the linear static equations are too large to solve symbolically",
                hint="give the parameters values (in the file or with --set)",
                source=ctx.problem.source,
            )
    import numpy as np

    Hn = su.to_numpy(H, forms.values)
    bn = su.to_numpy(rhs, forms.values).ravel()
    numbers = np.linalg.solve(Hn, bn)
    return Equilibrium({q: sp.Float(s, 15) for q, s in zip(forms.q, numbers)}, how="linear")


def least_squares_statics(ctx: EquilibriumContext, H: sp.Matrix, start: dict, at_values: bool = False) -> dict:
    """Singular statics: keep free directions at their start, solve the rest (``at_values``: H is singular
    only at the parameters' values, so the equations are solved at those values)."""
    forms = ctx.forms
    n = len(forms.q)
    values = dict(start)
    reduced, ok = lim.attempt_on_matrix(ctx.deadline, H, H.rref)
    if not ok:
        raise VibcalcError(
            "the singular static equations are too large to reduce symbolically",
            hint="give the parameters values (in the file or with --set)",
            source=ctx.problem.source,
        )
    pivots = reduced[1]
    free = [j for j in range(n) if j not in pivots]
    known = {forms.q[j]: start[forms.q[j]] for j in free}
    unknowns = [forms.q[j] for j in pivots]
    equations = [g.xreplace(known) for g in forms.gradient]
    if at_values:
        equations = [e.xreplace(forms.values) for e in equations]
    # linear equations: elimination, whose work grows with their number, not a search (no solve limit)
    solution, ok = ctx.deadline.attempt(sp.solve, equations, unknowns, dict=True)

    def unbalanced(e: Any) -> bool:
        e = sp.cancel(e.xreplace(forms.values))  # linear statics: a rational function, exactly 0 if balanced
        if e.is_number:
            return bool(abs(complex(e)) > 1e-9)
        return bool(su.simplified(e, ctx.deadline) != 0)

    # sympy's solve drops an equation free of the unknowns (-3·g = 0 from a load nothing resists) as a
    # condition on the parameters: the solution must satisfy every equation
    if (
        not ok
        or (not solution and any(su.simplified(e, ctx.deadline) != 0 for e in equations))
        or (solution and any(unbalanced(e.xreplace(solution[0])) for e in equations))
    ):
        raise VibcalcError(
            "there is no static equilibrium: a load acts along a direction nothing resists",
            hint="check the springs and constraints, or the direction of gravity",
            source=ctx.problem.source,
        )
    if solution:
        values.update(solution[0])
    return values


def from_solutions(ctx: EquilibriumContext, solutions: list, start: dict) -> list[Equilibrium]:
    """The equilibria of ``sympy.solve``'s solutions, each with its multipliers, without repeats."""
    forms = ctx.forms
    out = []
    seen = set()
    for solution in solutions:
        point = {q: _branch_at_values(solution.get(q, start[q]), forms.values) for q in forms.q}
        free = {s for v in point.values() for s in v.free_symbols} & set(forms.q)
        if free:
            point = {q: v.xreplace({f: start[f] for f in free}) for q, v in point.items()}
        lam = {l_: solution[l_].xreplace(point) for l_ in forms.lam if l_ in solution}
        if len(lam) < len(forms.lam):
            extra = multipliers_at(ctx, point)
            if extra is None:
                continue
            lam.update(extra)
        if not all(su.maybe_real(v, forms.values) for v in point.values()):
            continue
        point = {
            q: su.wrap_angle(su.prettier_angle(v, forms.values, ctx.deadline), forms.values)
            if q in forms.angle_coordinates
            else v
            for q, v in point.items()
        }
        key = tuple(sp.srepr(v) for v in point.values())
        if key in seen:
            continue
        seen.add(key)
        out.append(Equilibrium(point, lam, how="symbolic"))
    return out


def on_each_side_of_kinks(ctx: EquilibriumContext, equations: list, unknowns: list) -> list | None:
    """``sympy.solve``'s solutions of static equations with |q| or sign(q) of a coordinate (a spring of free
    length from the origin along a line: V = k(|x| − l₀)²/2), solved on each side of q = 0, where they are
    smooth (q = ±p, p > 0): x = ±l₀. None where no coordinate has such a kink (or more than two do).

    The kink q = 0 itself is no root here: V is not differentiable there (δ(0) in K)."""
    import itertools

    kinked = sorted(
        {q for e in equations for f in e.atoms(sp.Abs, sp.sign) for q in ctx.forms.q if f.args[0] in (q, -q)},
        key=str,
    )
    if not kinked or len(kinked) > 2:
        return None
    others = [u for u in unknowns if u not in kinked]
    out: list = []
    for signs in itertools.product((1, -1), repeat=len(kinked)):
        sizes = [sp.Dummy(f"{q}_size", positive=True) for q in kinked]
        side = {q: s_ * p for q, s_, p in zip(kinked, signs, sizes)}
        smooth = [e.xreplace(side) for e in equations]
        solutions, ok = ctx.solve(smooth, sizes + others)
        if not ok:
            return None
        for solution in solutions:
            if any(solution.get(p, p).is_positive is False for p in sizes):
                continue
            back = {q: s_ * solution.get(p, p) for q, s_, p in zip(kinked, signs, sizes)}
            if any(v.has(*sizes) for v in back.values()):
                continue  # a size left free: a continuum of rests, not a point
            out.append({**back, **{u: v for u, v in solution.items() if u in others}})
    return out
