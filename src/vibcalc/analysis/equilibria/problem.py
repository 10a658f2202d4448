"""The static problem: the equilibrium results, the search's context and the checks every search shares.

:class:`Equilibrium` and :class:`EquilibriumSearch` are the results of
:mod:`~vibcalc.analysis.equilibria.search`; the context holds the static forms, the
mechanics, the ``about`` point and the run's deadline. Here too: where the
search starts (:func:`starting_point`), the refusal of static equations that
depend on time, the multipliers at a point and the exact check of a point.
"""

from __future__ import annotations

from dataclasses import field
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis import limits as lim
from vibcalc.analysis.forms import StaticForms
from vibcalc.analysis.linear.linearize import PointMatrices
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline, Outcome


@frozen_record
class Equilibrium:
    """One static equilibrium: coordinate values, multipliers and stability."""

    values: dict  # static coordinate symbol -> expression
    multipliers: dict = field(default_factory=dict)
    stability: str = "unknown"  # stable, unstable, neutral, conditional, singular, unknown
    numeric: dict | None = None  # name -> float, when parameter values are known
    chosen: bool = False
    how: str = ""  # symbolic, numeric, linear, start
    condition: Any = None  # when "conditional": the parameters' condition for stability (a sympy relation)
    errors: dict = field(default_factory=dict)  # coordinate symbol -> a bound on a numeric root's value

    def named(self) -> dict:
        """The coordinate values by name."""
        return {str(k): v for k, v in self.values.items()}


@frozen_record
class ExcludedEquilibrium:
    """A root of the static equations outside a coordinate's declared range (``r > 0``): no equilibrium."""

    equilibrium: Equilibrium
    range: m.CoordinateRange  # the declaration it breaks


@frozen_record
class EquilibriumSearch:
    """Every equilibrium found, classified, with the chosen one's matrices and spring deflections."""

    equilibria: tuple[Equilibrium, ...]
    matrices: PointMatrices  # M and K at the chosen equilibrium
    deflections: tuple[tuple[str, sp.Expr], ...]  # (spring, stretch at the chosen equilibrium); () if not asked for
    symbolic_failure: str = ""  # why the symbolic search for every equilibrium failed ("" if it did not)
    none_stable: bool = False  # no equilibrium is stable: the one analysed is not
    numbers_first: bool = False  # every equilibrium was found in numbers; symbols only gave closed forms
    search_limit: int = 0  # the numeric search stopped at this many equilibria: others may exist (0: it did not)
    complete: bool = False  # the search proves these are all the equilibria (linear statics, a finished solve)
    deflection_errors: tuple[float | None, ...] = ()  # a bound on each stretch, at an equilibrium found in numbers
    excluded: tuple[ExcludedEquilibrium, ...] = ()  # roots outside a declared range (r > 0), left out
    undeclared: tuple[str, ...] = ()  # coordinates negative at an equilibrium that enter V as |q|: declare r > 0?
    kinks: int = 0  # points left out where V has a kink (|x| at 0: δ(0) in K), other equilibria being found

    @property
    def chosen(self) -> Equilibrium:
        """The equilibrium analysed."""
        return next(e for e in self.equilibria if e.chosen)


@frozen_record
class EquilibriumContext:
    """What every equilibrium search reads: the static forms, the mechanics, the starting point, the deadline."""

    forms: StaticForms
    mech: Mechanics
    about: dict  # the file's 'about', updated with --about
    deadline: Deadline

    @property
    def problem(self) -> m.Problem:
        return self.mech.problem

    def solve(self, *args: Any) -> Outcome:
        return self.deadline.attempt_within(lim.ops(*args), self.deadline.limits.solve_ops, sp.solve, *args, dict=True)

    def simplify(self, expr: sp.Expr) -> Outcome:
        return lim.attempt_simplify(self.deadline, expr)


def starting_point(forms: StaticForms, mech: Mechanics, about: dict) -> dict:
    """Where the search starts: ``about``'s values, every other coordinate 0."""
    problem = mech.problem
    names = {str(q): q for q in forms.q}
    start = {q: sp.Integer(0) for q in forms.q}
    for name, value in about.items():
        if name not in names:
            coordinate = problem.coordinate(name)
            if coordinate is not None and coordinate.symbol in mech.reduction.eliminated:
                constraint = mech.reduction.eliminated_by[coordinate.symbol]
                raise VibcalcError(
                    f"'about' names '{name}', which the constraint on line {constraint.span.line} eliminates",
                    problem.about_span,
                    hint="give the starting value of a generalized coordinate: " + ", ".join(names),
                    source=problem.source,
                )
            raise VibcalcError(
                f"'about' names '{name}', which is not a coordinate", problem.about_span, source=problem.source
            )
        start[names[name]] = value
    return start


def has_time(expr: Any, t: sp.Symbol) -> bool:
    """Whether ``expr`` holds the time symbol t (by name: the static forms may hold a copy of it)."""
    return hasattr(expr, "free_symbols") and any(str(s) == str(t) for s in expr.free_symbols)


def time_symbols(forms: StaticForms, t: sp.Symbol) -> set:
    """The symbols that are time in the static forms (t itself, or a copy with its name)."""
    parts = (*forms.gradient, *forms.constraint_functions)
    return {s_ for e in parts if hasattr(e, "free_symbols") for s_ in e.free_symbols if str(s_) == str(t)}


def rests_at_every_time(forms: StaticForms, eq: Equilibrium, t: sp.Symbol, deadline: Deadline) -> bool:
    """Whether the static equations hold at ``eq`` for every t, not only at t = 0."""
    point = {**eq.values, **eq.multipliers}
    residuals = [g.xreplace(point).xreplace(forms.values) for g in (*forms.gradient, *forms.constraint_functions)]
    times = time_symbols(forms, t)
    for r in residuals:
        if not (r.free_symbols & times):
            continue
        if r.free_symbols - times:  # symbols without values: decide symbolically
            zero, ok = lim.attempt_simplify(deadline, r)
            if not (ok and zero == 0):
                return False
            continue
        for when in (0.37, 1.13, 2.71, 5.3):
            value = complex(r.xreplace({s_: sp.Float(when) for s_ in times}).evalf())
            if abs(value) > 1e-9:
                return False
    return True


def refuse_time_dependent(ctx: EquilibriumContext) -> None:
    """An equilibrium that moves with time is no equilibrium: refuse, naming the line responsible."""
    t = ctx.forms.t
    if not any(g.has(t) for g in ctx.forms.gradient):
        return
    problem = ctx.problem
    span = next((c.span for c in problem.constraints if has_time(c.lhs, t) or has_time(c.rhs, t)), None)
    raise VibcalcError(
        "the static equations depend on time: there is no equilibrium to vibrate about",
        span,
        hint="a constraint or a potential that moves with time forces the motion; "
        "write the time-dependent part as a force on a coordinate (excitation)",
        source=problem.source,
    )


def residual_zero(ctx: EquilibriumContext, point: dict) -> bool:
    """Whether the static equations and the constraints hold exactly at ``point`` (simplified within the deadline)."""
    equations = [g.xreplace(point) for g in ctx.forms.gradient]
    equations += [c.xreplace(point) for c in ctx.forms.constraint_functions]
    for e in equations:
        if e == 0:
            continue
        simplified, ok = ctx.simplify(e)
        if not ok or simplified != 0:
            return False
    return True


def multipliers_at(ctx: EquilibriumContext, point: dict) -> dict | None:
    """The constraint multipliers λ that make ``point`` an equilibrium ({} without constraints; None if none do)."""
    if not ctx.forms.lam:
        return {}
    equations = [g.xreplace(point) for g in ctx.forms.gradient]
    # linear in the multipliers: elimination, not a search (no solve limit; the run's time is the net)
    solution, ok = ctx.deadline.attempt(sp.solve, equations, list(ctx.forms.lam), dict=True)
    if ok and solution:
        return solution[0]
    return None
