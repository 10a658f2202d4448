"""Equilibrium: the search for the static equilibria, their stability, and the one analysed.

The static equations ∂V_eff/∂q = Q0 (+ Σ λ ∂g/∂q, g = 0) are solved, in this
order of preference:

1. linear statics (springs and loads): one equilibrium, exactly;
2. a few coordinates: every equilibrium with ``sympy.solve``, within the
   deadline's ``solve`` share (plus the half-turn partners ``solve`` misses);
3. the starting point (``about``, else all zero) if it satisfies them;
4. numbers, from the starting point (``scipy.optimize.root``).

Each equilibrium is classified from the eigenvalues of M⁻¹K on the
constraints' tangent space (numbers), or from the leading principal minors of
K (symbols). The one analysed is the one nearest ``about`` when given, else
the first stable one. :func:`find_equilibria` returns an
:class:`EquilibriumSearch`.

(A little over 400 lines: the four strategies and the classification share
their small helpers and read best together.)
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis import support as su
from vibcalc.analysis.forms import StaticForms, to_static
from vibcalc.analysis.linearize import PointMatrices, matrices_at
from vibcalc.deadline import Deadline, Outcome
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics


@dataclass(frozen=True)
class Equilibrium:
    """One static equilibrium: coordinate values, multipliers and stability."""

    values: dict  # static coordinate symbol -> expression
    multipliers: dict = field(default_factory=dict)
    stability: str = "unknown"  # stable, unstable, neutral, unknown
    numeric: dict | None = None  # name -> float, when parameter values are known
    chosen: bool = False
    how: str = ""  # symbolic, numeric, linear, start

    def named(self) -> dict:
        """The coordinate values by name."""
        return {str(k): v for k, v in self.values.items()}


@dataclass(frozen=True)
class EquilibriumSearch:
    """Every equilibrium found, classified, with the chosen one's matrices and spring deflections."""

    equilibria: tuple[Equilibrium, ...]
    matrices: PointMatrices  # M and K at the chosen equilibrium
    deflections: tuple[tuple[str, sp.Expr], ...]  # (spring, stretch at the chosen equilibrium)
    symbolic_failure: str = ""  # why the symbolic search for every equilibrium failed ("" if it did not)
    none_stable: bool = False  # no equilibrium is stable: the one analysed is not

    @property
    def chosen(self) -> Equilibrium:
        """The equilibrium analysed."""
        return next(e for e in self.equilibria if e.chosen)


@dataclass(frozen=True)
class _Context:
    forms: StaticForms
    mech: Mechanics
    about: dict  # the file's 'about', updated with --about
    deadline: Deadline

    @property
    def problem(self) -> m.Problem:
        return self.mech.problem

    def solve(self, *args: Any) -> Outcome:
        return self.deadline.attempt(sp.solve, *args, dict=True, share=self.deadline.shares.solve)

    def simplify(self, expr: sp.Expr) -> Outcome:
        return self.deadline.attempt(sp.simplify, expr, share=self.deadline.shares.simplify)


def find_equilibria(forms: StaticForms, mech: Mechanics, about: dict | None, deadline: Deadline) -> EquilibriumSearch:
    """The equilibria of the system, classified, one of them chosen for the analysis.

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.analysis.forms import static_forms
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k, F\\nmass m at x\\nspring k stretch x\\nforce F on x"))
    >>> find_equilibria(static_forms(mech, True, Deadline()), mech, None, Deadline()).chosen.values
    {x: F/k}
    """
    merged = dict(mech.problem.about)
    merged.update(about or {})
    ctx = _Context(forms, mech, merged, deadline)
    found, failure = _search(ctx)
    classified = []
    matrices = []
    for eq in found:
        at = matrices_at(forms, eq.values, eq.multipliers, mech.reduction, mech.problem.source, deadline)
        classified.append(_classify(ctx, eq, at))
        matrices.append(at)
    chosen, none_stable = _choose(ctx, classified)
    equilibria = tuple(replace(eq, chosen=True) if i == chosen else eq for i, eq in enumerate(classified))
    return EquilibriumSearch(
        equilibria, matrices[chosen], static_deflections(ctx, equilibria[chosen]), failure, none_stable
    )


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


# ---- the search --------------------------------------------------------------------------------


def _search(ctx: _Context) -> tuple[list[Equilibrium], str]:
    forms = ctx.forms
    start = starting_point(forms, ctx.mech, ctx.about)
    unknowns = list(forms.q) + list(forms.lam)
    equations = list(forms.gradient) + list(forms.constraint_functions)
    # 1. linear statics (springs and loads): one equilibrium, solved exactly
    coordinates = set(forms.q)
    if not forms.lam and not any(h.free_symbols & coordinates for h in forms.hessian.values()):
        return [_linear_equilibrium(ctx, start)], ""
    # 2. a few coordinates: all equilibria symbolically, within a time budget
    why = ""
    if len(unknowns) <= 4 and forms.symbolic:
        outcome = ctx.solve(equations, unknowns)
        solutions, ok = outcome
        if ok and solutions:
            result = _from_solutions(ctx, solutions, start)
            if result:
                return result + _half_turn_equilibria(ctx, result), ""
        why = "" if ok else outcome.reason
    return [_start_or_numeric_equilibrium(ctx, start)], why


def _residual_zero(ctx: _Context, point: dict) -> bool:
    equations = [g.xreplace(point) for g in ctx.forms.gradient]
    equations += [c.xreplace(point) for c in ctx.forms.constraint_functions]
    for e in equations:
        if e == 0:
            continue
        simplified, ok = ctx.simplify(e)
        if not ok or simplified != 0:
            return False
    return True


def _start_or_numeric_equilibrium(ctx: _Context, start: dict) -> Equilibrium:
    # 3. the starting point itself (hanging pendulums, symmetric systems)
    if not ctx.forms.lam:
        if _residual_zero(ctx, start):
            return Equilibrium(dict(start), how="start")
    else:
        point = dict(start)
        lam_solution = _multipliers_at(ctx, point)
        if lam_solution is not None and _residual_zero(ctx, {**point, **lam_solution}):
            return Equilibrium(point, lam_solution, how="start")
    # 4. numbers from the start
    if ctx.problem.fully_numeric:
        return _numeric_equilibrium(ctx, start)
    raise VibcalcError(
        "could not find an equilibrium symbolically",
        hint="give the parameters values (in the file or with --set) so it can be found "
        "numerically, or say where to start with 'about'",
        source=ctx.problem.source,
    )


def _half_turn_equilibria(ctx: _Context, found: list[Equilibrium]) -> list[Equilibrium]:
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
            multipliers = _multipliers_at(ctx, point)
            if multipliers is None or not _residual_zero(ctx, {**point, **multipliers}):
                continue
            known.add(key)
            extra.append(Equilibrium(point, multipliers, how="symbolic"))
    return extra


def _multipliers_at(ctx: _Context, point: dict) -> dict | None:
    if not ctx.forms.lam:
        return {}
    equations = [g.xreplace(point) for g in ctx.forms.gradient]
    solution, ok = ctx.solve(equations, list(ctx.forms.lam))
    if ok and solution:
        return solution[0]
    return None


def _linear_equilibrium(ctx: _Context, start: dict) -> Equilibrium:
    forms = ctx.forms
    H = forms.hessian
    zero = {q: 0 for q in forms.q}
    rhs = sp.Matrix([-g.xreplace(zero) for g in forms.gradient])
    n = len(forms.q)
    rank = None
    if n <= 12:
        rank, ok = ctx.deadline.attempt(H.rank, share=ctx.deadline.shares.simplify)
        if not ok:
            rank = None
    if rank is None:
        if not ctx.problem.fully_numeric:
            raise VibcalcError(
                "the rank of the linear static equations took too long to find symbolically",
                hint="give the parameters values (in the file or with --set)",
                source=ctx.problem.source,
            )
        rank = su.numeric_rank(H, forms.values)
    if rank < n:
        return Equilibrium(_least_squares_statics(ctx, H, start), how="linear")
    if n <= 12 or forms.symbolic:
        solution, ok = ctx.deadline.attempt(H.LUsolve, rhs, share=ctx.deadline.shares.solve)
        if ok:
            values = {
                q: su.simplified(s, ctx.deadline, lambda e: sp.factor(sp.cancel(e))) if s.free_symbols else s
                for q, s in zip(forms.q, solution)
            }
            return Equilibrium(values, how="linear")
        if not ctx.problem.fully_numeric:
            raise VibcalcError(
                "the linear static equations took too long to solve symbolically",
                hint="give the parameters values (in the file or with --set)",
                source=ctx.problem.source,
            )
    import numpy as np

    Hn = su.to_numpy(H, forms.values)
    bn = su.to_numpy(rhs, forms.values).ravel()
    numbers = np.linalg.solve(Hn, bn)
    return Equilibrium({q: sp.Float(s, 15) for q, s in zip(forms.q, numbers)}, how="linear")


def _least_squares_statics(ctx: _Context, H: sp.Matrix, start: dict) -> dict:
    """Singular statics: keep free directions at their start, solve the rest."""
    forms = ctx.forms
    n = len(forms.q)
    values = dict(start)
    reduced, ok = ctx.deadline.attempt(H.rref, share=ctx.deadline.shares.simplify)
    if not ok:
        raise VibcalcError(
            "the singular static equations took too long to reduce symbolically",
            hint="give the parameters values (in the file or with --set)",
            source=ctx.problem.source,
        )
    pivots = reduced[1]
    free = [j for j in range(n) if j not in pivots]
    known = {forms.q[j]: start[forms.q[j]] for j in free}
    unknowns = [forms.q[j] for j in pivots]
    equations = [g.xreplace(known) for g in forms.gradient]
    solution, ok = ctx.solve(equations, unknowns)
    if not ok or (not solution and any(su.simplified(e, ctx.deadline) != 0 for e in equations)):
        raise VibcalcError(
            "there is no static equilibrium: a load acts along a direction nothing resists",
            hint="check the springs and constraints, or the direction of gravity",
            source=ctx.problem.source,
        )
    if solution:
        values.update(solution[0])
    return values


def _from_solutions(ctx: _Context, solutions: list, start: dict) -> list[Equilibrium]:
    forms = ctx.forms
    out = []
    seen = set()
    for solution in solutions:
        point = {q: solution.get(q, start[q]) for q in forms.q}
        free = {s for v in point.values() for s in v.free_symbols} & set(forms.q)
        if free:
            point = {q: v.xreplace({f: start[f] for f in free}) for q, v in point.items()}
        lam = {l_: solution[l_].xreplace(point) for l_ in forms.lam if l_ in solution}
        if len(lam) < len(forms.lam):
            extra = _multipliers_at(ctx, point)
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


def _numeric_equilibrium(ctx: _Context, start: dict) -> Equilibrium:
    import numpy as np
    from scipy.optimize import root

    forms = ctx.forms
    unknowns = list(forms.q) + list(forms.lam)
    equations = [e.xreplace(forms.values) for e in list(forms.gradient) + list(forms.constraint_functions)]
    f = sp.lambdify([unknowns], equations, modules="numpy")
    jac = sp.lambdify([unknowns], sp.Matrix(equations).jacobian(unknowns), modules="numpy")
    x0 = [float(start[q].xreplace(forms.values)) for q in forms.q] + [0.0] * len(forms.lam)
    result = root(
        lambda x: np.asarray(f(x), dtype=float),
        x0,
        jac=lambda x: np.asarray(jac(x), dtype=float),
        method="hybr",
        tol=1e-12,
    )
    residual = np.max(np.abs(np.asarray(f(result.x), dtype=float))) if len(x0) else 0.0
    if not result.success and residual > 1e-8:
        raise VibcalcError(
            "no equilibrium was found near the starting point",
            hint="give a better start with 'about' (or --about), or check the forces",
            source=ctx.problem.source,
        )
    values = {q: sp.Float(x, 15) for q, x in zip(forms.q, result.x)}
    lam = {l_: sp.Float(x, 15) for l_, x in zip(forms.lam, result.x[len(forms.q) :])}
    return Equilibrium(values, lam, how="numeric")


# ---- stability and the choice ------------------------------------------------------------------


def _classify(ctx: _Context, eq: Equilibrium, at: PointMatrices) -> Equilibrium:
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if not (K.xreplace(values).free_symbols | M.xreplace(values).free_symbols):
        import numpy as np

        Kn = su.to_numpy(K, values)
        Mn = su.to_numpy(M, values)
        try:
            lam = np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real if len(Kn) else np.array([])
        except np.linalg.LinAlgError:
            lam = np.linalg.eigvalsh(Kn) if len(Kn) else np.array([])
        scale = max(1.0, float(np.max(np.abs(lam)))) if len(lam) else 1.0
        if np.any(lam < -1e-9 * scale):
            stability = "unstable"
        elif np.any(np.abs(lam) <= 1e-9 * scale):
            stability = "neutral"
        else:
            stability = "stable"
        numeric = {
            str(q): float(v.xreplace(values)) for q, v in eq.values.items() if not v.xreplace(values).free_symbols
        }
        return replace(eq, stability=stability, numeric=numeric)
    share = ctx.deadline.shares.simplify
    signs = []
    minors = []
    for k in range(1, K.shape[0] + 1):
        minor, ok = ctx.deadline.attempt(K[:k, :k].det, share=share)
        minors.append(minor if ok else None)
        simplified, ok = ctx.simplify(minor) if ok else (None, False)
        signs.append(simplified.is_positive if ok and simplified is not None else None)

    def last_simplified() -> Any:
        if not minors or minors[-1] is None:
            return None
        value, ok = ctx.simplify(minors[-1])
        return value if ok else None

    def negative_diagonal() -> bool:
        for i in range(K.shape[0]):
            value, ok = ctx.simplify(K[i, i])
            if ok and value.is_negative:
                return True
        return False

    if all(s is True for s in signs):
        stability = "stable"
    elif minors and ((last := last_simplified()) is not None and last.is_negative or negative_diagonal()):
        stability = "unstable"
    elif minors and last is not None and last == 0:
        stability = "neutral"
    else:
        stability = "unknown"
    return replace(eq, stability=stability)


def _choose(ctx: _Context, found: list[Equilibrium]) -> tuple[int, bool]:
    """The index of the equilibrium to analyse, and whether none is stable."""
    values = ctx.forms.values
    if ctx.about and len(found) > 1:
        start = starting_point(ctx.forms, ctx.mech, ctx.about)
        return min(range(len(found)), key=lambda i: su.distance(found[i].values, start, values)), False
    # among equals, prefer the equilibrium whose coordinates are not negative
    ordered = sorted(range(len(found)), key=lambda i: su.negativity(found[i].values, values))
    for preference in ("stable", "neutral", "unknown"):
        for i in ordered:
            if found[i].stability == preference:
                return i, False
    return 0, True


def static_deflections(ctx: _Context, eq: Equilibrium) -> tuple[tuple[str, sp.Expr], ...]:
    """(spring, stretch at the equilibrium) for every spring."""
    mech = ctx.mech
    out = []
    for element in mech.problem.elements_of(m.Spring):
        stretch = to_static(mech, mech.substitute(mech.spring_stretch(element)), ctx.forms.symbolic)
        value = stretch.xreplace(eq.values)
        if value.has(mech.t):
            continue
        out.append((element.text, su.simplified(value, ctx.deadline)))
    return tuple(out)
