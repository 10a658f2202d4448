"""Equilibrium: the search for the static equilibria, their stability, and the one analysed.

The static equations ∂V_eff/∂q = Q0 (+ Σ λ ∂g/∂q, g = 0) are solved, in this
order of preference:

1. linear statics (springs and loads): one equilibrium, exactly;
2. parameters with values — numbers first: every equilibrium by multi-start
   Newton (the ``about`` point, the reference configuration, half-turns of
   its angles, a fixed spread scaled to the parameters, deflation), values
   that are 0, the start or a multiple of π/2 made exact; closed forms are
   added within one short CPU budget (factor by factor, then ``sympy.solve``)
   and never change the set of equilibria or the numbers;
3. symbols only: every equilibrium with ``sympy.solve`` within the deadline's
   ``solve`` share (plus the half-turn partners ``solve`` misses), else the
   starting point if it satisfies them.

Static equations that depend on time are refused. Each equilibrium is
classified from the eigenvalues of M⁻¹K on the constraints' tangent space
(numbers, zero judged against the stiffest equilibrium), or from the leading
principal minors of K (symbols: stable, unstable, neutral, or stable under a
condition on the parameters); one where M is singular is a coordinate
singularity. The one analysed is the one nearest ``about`` when given (angles
modulo a turn), else the first stable one, and is listed first.
:func:`find_equilibria` returns an :class:`EquilibriumSearch`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis import support as su
from vibcalc.analysis.forms import StaticForms, to_static
from vibcalc.analysis.linearize import PointMatrices, matrices_at
from vibcalc.deadline import TIMED_OUT, Deadline, Outcome
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics


@dataclass(frozen=True)
class Equilibrium:
    """One static equilibrium: coordinate values, multipliers and stability."""

    values: dict  # static coordinate symbol -> expression
    multipliers: dict = field(default_factory=dict)
    stability: str = "unknown"  # stable, unstable, neutral, conditional, singular, unknown
    numeric: dict | None = None  # name -> float, when parameter values are known
    chosen: bool = False
    how: str = ""  # symbolic, numeric, linear, start
    condition: Any = None  # when "conditional": the parameters' condition for stability (a sympy relation)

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
    numbers_first: bool = False  # every equilibrium was found in numbers; symbols only gave closed forms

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
    t = forms.t
    timed = any(_has_time(g, t) for g in (*forms.gradient, *forms.constraint_functions))
    if timed:  # search at t = 0, then keep the rest positions that stay put at every t (Mathieu, Kapitza)
        at_zero = {s_: sp.Integer(0) for s_ in _time_symbols(forms, t)}
        search_forms = replace(
            forms,
            gradient=tuple(g.xreplace(at_zero) for g in forms.gradient),
            constraint_functions=tuple(c.xreplace(at_zero) for c in forms.constraint_functions),
            hessian=forms.hessian.xreplace(at_zero),
        )
        ctx = _Context(search_forms, mech, merged, deadline)
    else:
        ctx = _Context(forms, mech, merged, deadline)
    found, failure = _search(ctx)
    if timed:
        found = [eq for eq in found if _rests_at_every_time(forms, eq, t, deadline)]
        if not found:
            _refuse_time_dependent(_Context(forms, mech, merged, deadline))
        ctx = _Context(forms, mech, merged, deadline)
    matrices = [
        matrices_at(forms, eq.values, eq.multipliers, mech.reduction, mech.problem.source, deadline) for eq in found
    ]
    spectra = [_eigenvalues(ctx, at) for at in matrices]
    # zero is judged against the stiffest equilibrium of the problem, not each one's own scale
    scale = max([1.0] + [float(max(abs(x) for x in lam)) for lam in spectra if lam is not None and len(lam)])
    classified = [_classify(ctx, eq, at, lam, scale) for eq, at, lam in zip(found, matrices, spectra)]
    chosen, none_stable = _choose(ctx, classified)
    # the analysed equilibrium first, the others in the order found
    order = [chosen] + [i for i in range(len(classified)) if i != chosen]
    equilibria = tuple(replace(classified[i], chosen=True) if i == chosen else classified[i] for i in order)
    matrices = [matrices[i] for i in order]
    chosen = 0
    return EquilibriumSearch(
        equilibria,
        matrices[chosen],
        static_deflections(ctx, equilibria[chosen]),
        failure,
        none_stable,
        numbers_first=mech.problem.fully_numeric,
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


def _has_time(expr: Any, t: sp.Symbol) -> bool:
    return hasattr(expr, "free_symbols") and any(str(s) == str(t) for s in expr.free_symbols)


def _search(ctx: _Context) -> tuple[list[Equilibrium], str]:
    forms = ctx.forms
    _refuse_time_dependent(ctx)
    start = starting_point(forms, ctx.mech, ctx.about)
    unknowns = list(forms.q) + list(forms.lam)
    equations = list(forms.gradient) + list(forms.constraint_functions)
    # 1. linear statics (springs and loads): one equilibrium, solved exactly
    coordinates = set(forms.q)
    if not forms.lam and not any(h.free_symbols & coordinates for h in forms.hessian.values()):
        return [_linear_equilibrium(ctx, start)], ""
    # 2. numbers first when the parameters have values: every equilibrium, numerically;
    #    the symbolic solve only gives closed forms to some of them
    if ctx.problem.fully_numeric:
        return _numbers_first(ctx, start)
    # 3. symbols only: all equilibria symbolically, within a time budget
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


def _time_symbols(forms: StaticForms, t: sp.Symbol) -> set:
    """The symbols that are time in the static forms (t itself, or a copy with its name)."""
    parts = (*forms.gradient, *forms.constraint_functions)
    return {s_ for e in parts if hasattr(e, "free_symbols") for s_ in e.free_symbols if str(s_) == str(t)}


def _rests_at_every_time(forms: StaticForms, eq: Equilibrium, t: sp.Symbol, deadline: Deadline) -> bool:
    """Whether the static equations hold at ``eq`` for every t, not only at t = 0."""
    point = {**eq.values, **eq.multipliers}
    residuals = [g.xreplace(point).xreplace(forms.values) for g in (*forms.gradient, *forms.constraint_functions)]
    times = _time_symbols(forms, t)
    for r in residuals:
        if not (r.free_symbols & times):
            continue
        if r.free_symbols - times:  # symbols without values: decide symbolically
            zero, ok = deadline.attempt(lambda r=r: sp.simplify(r) == 0, share=deadline.shares.simplify)
            if not (ok and zero):
                return False
            continue
        for when in (0.37, 1.13, 2.71, 5.3):
            value = complex(r.xreplace({s_: sp.Float(when) for s_ in times}).evalf())
            if abs(value) > 1e-9:
                return False
    return True


def _refuse_time_dependent(ctx: _Context) -> None:
    """An equilibrium that moves with time is no equilibrium: refuse, naming the line responsible."""
    t = ctx.forms.t
    if not any(g.has(t) for g in ctx.forms.gradient):
        return
    problem = ctx.problem
    span = next((c.span for c in problem.constraints if _has_time(c.lhs, t) or _has_time(c.rhs, t)), None)
    raise VibcalcError(
        "the static equations depend on time: there is no equilibrium to vibrate about",
        span,
        hint="a constraint or a potential that moves with time forces the motion; "
        "write the time-dependent part as a force on a coordinate (excitation)",
        source=problem.source,
    )


# ---- numbers first ---------------------------------------------------------------------------------

SYMBOLIC_SHARE = 0.3  # CPU seconds, all told, for the closed forms of equilibria found in numbers


class _Budget:
    """What is left of the closed forms' CPU time; every attempt within it goes through the deadline."""

    def __init__(self, deadline: Deadline, seconds: float):
        self.deadline = deadline
        self.left = seconds
        self.reason = ""

    def attempt(self, fn: Any, *args: Any, **kwargs: Any) -> Outcome:
        import time

        if self.left <= 0.01:
            self.reason = self.reason or TIMED_OUT
            return Outcome(None, False, TIMED_OUT)
        start = time.process_time()
        outcome = self.deadline.attempt(fn, *args, share=self.left, **kwargs)
        self.left -= time.process_time() - start
        if not outcome.ok and not self.reason:
            self.reason = outcome.reason
        return outcome


@dataclass
class _Numeric:
    """The static equations with the problem's values, as numpy functions of u = (q, λ)."""

    ctx: _Context
    f: Any
    jac: Any
    angles: list  # indices of the angle coordinates in u
    n: int  # number of coordinates

    def residual(self, u: Any) -> float:
        import numpy as np

        with np.errstate(all="ignore"):
            r = np.asarray(self.f(u), dtype=float).ravel()
        if not r.size:
            return 0.0
        return float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else math.inf

    def wrapped(self, u: Any) -> Any:
        import numpy as np

        u = np.array(u, dtype=float)
        for i in self.angles:
            u[i] = math.remainder(u[i], 2 * math.pi)
            if u[i] <= -math.pi + 1e-12:
                u[i] += 2 * math.pi
        return u


def _numeric_system(ctx: _Context) -> _Numeric:
    forms = ctx.forms
    unknowns = list(forms.q) + list(forms.lam)
    # the generated code sees only internal names: a coordinate named 'arctan' must not shadow numpy's
    internal = [sp.Dummy(f"u{i}") for i in range(len(unknowns))]
    renamed = dict(zip(unknowns, internal))
    equations = [
        e.xreplace(forms.values).xreplace(renamed) for e in list(forms.gradient) + list(forms.constraint_functions)
    ]
    jacobian = sp.Matrix(equations).jacobian(internal).applyfunc(su.numeric_ready)
    f = sp.lambdify([internal], [su.numeric_ready(e) for e in equations], modules=su.NUMERIC_MODULES)
    jac = sp.lambdify([internal], jacobian, modules=su.NUMERIC_MODULES)
    angles = [i for i, q in enumerate(forms.q) if q in forms.angle_coordinates]
    return _Numeric(ctx, f, jac, angles, len(forms.q))


def _starts(ctx: _Context, system: _Numeric, start: dict) -> list:
    """The starting points: the reference one, half-turns of its angles, zero, and a spread scaled to the problem."""
    import itertools

    import numpy as np

    forms = ctx.forms
    n = system.n
    first = np.array([float(sp.N(start[q].xreplace(forms.values))) for q in forms.q], dtype=float)
    points = [first, np.zeros(n)]
    # half-turns of the angles: every combination for a few angles, single ones and all at once for many
    flips = (
        [c for k in range(1, len(system.angles) + 1) for c in itertools.combinations(system.angles, k)]
        if len(system.angles) <= 4
        else [(a,) for a in system.angles] + [tuple(system.angles)]
    )
    for chosen in flips:
        for base in (first, np.zeros(n)):
            p = base.copy()
            p[list(chosen)] += math.pi
            points.append(p)
    magnitudes = {1.0} | {abs(float(v)) for v in forms.values.values() if _is_number(v) and float(v) != 0}
    magnitudes |= {abs(x) for x in first if x != 0}
    scales = sorted(magnitudes)
    rng = np.random.default_rng(20260)  # fixed: the same starts on every run
    for scale in scales[:8]:
        for _ in range(6):
            p = rng.uniform(-scale, scale, n)
            for i in system.angles:
                p[i] = rng.uniform(-math.pi, math.pi)
            points.append(first + p if scale == 1.0 else p)
    return points


def _is_number(v: Any) -> bool:
    try:
        float(v)
    except (TypeError, ValueError):
        return False
    return math.isfinite(float(v))


def _initial_multipliers(system: _Numeric, q0: Any, m: int) -> Any:
    """λ minimising the static residual at q0 (the equations are linear in λ)."""
    import numpy as np

    u = np.concatenate([q0, np.zeros(m)])
    if not m:
        return u
    with np.errstate(all="ignore"):
        r = np.asarray(system.f(u), dtype=float).ravel()[: system.n]
        J = np.asarray(system.jac(u), dtype=float)[: system.n, system.n :]
    if np.all(np.isfinite(r)) and np.all(np.isfinite(J)):
        u[system.n :] = np.linalg.lstsq(J, -r, rcond=None)[0]
    return u


def _solve_from(system: _Numeric, u0: Any, found: list) -> Any | None:
    """Newton (scipy's hybrid method) from u0, deflated away from the roots already found."""
    import numpy as np
    from scipy.optimize import root

    def f(u: Any) -> Any:
        with np.errstate(all="ignore"):
            r = np.asarray(system.f(u), dtype=float).ravel()
        for known in found:
            r = r * (1.0 / float(np.sum((system.wrapped(u) - known) ** 2) + 1e-300) + 1.0)
        return r

    try:
        with np.errstate(all="ignore"):
            if found:
                result = root(f, u0, method="hybr", tol=1e-13)
            else:
                result = root(f, u0, jac=lambda u: np.asarray(system.jac(u), dtype=float), method="hybr", tol=1e-13)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        return None
    u = result.x
    if not np.all(np.isfinite(u)):
        return None
    # polish without deflation
    try:
        with np.errstate(all="ignore"):
            polished = root(
                lambda x: np.asarray(system.f(x), dtype=float).ravel(),
                u,
                jac=lambda x: np.asarray(system.jac(x), dtype=float),
                method="hybr",
                tol=1e-14,
            )
        if np.all(np.isfinite(polished.x)) and system.residual(polished.x) <= system.residual(u):
            u = polished.x
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        pass
    return u


def _numeric_roots(ctx: _Context, system: _Numeric, start: dict) -> list:
    """Every equilibrium the starts reach, wrapped, without repeats (a continuum only where it meets the start)."""
    import numpy as np

    m = len(ctx.forms.lam)
    starts = _starts(ctx, system, start)
    scale = max(
        [1.0] + [r for p in starts[:2] if math.isfinite(r := system.residual(_initial_multipliers(system, p, m)))]
    )
    tolerance = 1e-9 * scale
    roots: list = []
    isolated: list[bool] = []

    def add(u: Any, from_reference: bool) -> None:
        if u is None:
            return
        w = system.wrapped(u)
        size = 1.0 + float(np.max(np.abs(w[: system.n]))) if system.n else 1.0
        residual = system.residual(u)
        if residual > tolerance:
            # stiff problems: round-off in F is of the order of |J| |u| ε, not of 1
            with np.errstate(all="ignore"):
                J0 = np.asarray(system.jac(u), dtype=float)
            if not (np.all(np.isfinite(J0)) and residual <= 1e-9 * float(np.abs(J0).max()) * size):
                return
        for r in roots:
            if float(np.max(np.abs(r[: system.n] - w[: system.n]))) <= 1e-7 * size:
                return
        with np.errstate(all="ignore"):
            J = np.asarray(system.jac(w), dtype=float)
        single = bool(np.all(np.isfinite(J))) and np.linalg.matrix_rank(J, tol=1e-9 * max(1.0, np.abs(J).max())) == len(
            w
        )
        if not single and not from_reference:
            return  # a point of a continuum of equilibria: only the one nearest the start is kept
        roots.append(w)
        isolated.append(single)

    for i, p in enumerate(starts):
        u0 = _initial_multipliers(system, p, m)
        add(u0 if system.residual(u0) <= tolerance else _solve_from(system, u0, []), i == 0)
    # deflation from the reference start: roots the plain starts did not reach
    first = _initial_multipliers(system, starts[0], m)
    for _ in range(4):
        before = len(roots)
        add(_solve_from(system, first, [r for r in roots]), False)
        if len(roots) == before:
            break
    return roots


def _numbers_first(ctx: _Context, start: dict) -> tuple[list[Equilibrium], str]:
    """Every equilibrium found numerically; closed forms attached where a short symbolic solve gives them."""
    import numpy as np

    forms = ctx.forms
    system = _numeric_system(ctx)
    roots = _numeric_roots(ctx, system, start)
    if not roots:
        raise VibcalcError(
            "no equilibrium was found",
            hint="give a better start with 'about' (or --about), or check the forces",
            source=ctx.problem.source,
        )
    found = [_snapped(ctx, system, u, start) for u in roots]
    budget = _Budget(ctx.deadline, min(SYMBOLIC_SHARE, ctx.deadline.shares.solve))
    # closed forms, one coordinate at a time, from the factors of the static equations
    for i, eq in enumerate(found):
        if eq.how == "numeric":
            found[i] = _closed_by_factors(ctx, system, eq, roots[i], budget) or eq
    inexact = [i for i, eq in enumerate(found) if eq.how == "numeric"]
    unknowns = list(forms.q) + list(forms.lam)
    if inexact and forms.symbolic and len(unknowns) <= 4:
        equations = list(forms.gradient) + list(forms.constraint_functions)
        outcome = budget.attempt(sp.solve, equations, unknowns, dict=True)
        if outcome.ok and outcome.value:
            symbolic = _from_solutions(ctx, outcome.value, start)
            symbolic += _half_turn_equilibria(ctx, symbolic)
            for i in inexact:
                match = _matching(system, symbolic, roots[i])
                if match is not None:
                    found[i] = match
    why = budget.reason if any(eq.how == "numeric" for eq in found) else ""
    del np
    return found, why


def _closed_by_factors(ctx: _Context, system: _Numeric, eq: Equilibrium, u: Any, budget: _Budget) -> Equilibrium | None:
    """The numeric root in closed form, where each remaining coordinate is the root of a factor of a
    static equation in that coordinate alone (the hoop's cos θ = g/(RΩ²)); None if some is not."""
    forms = ctx.forms
    if forms.lam or not forms.symbolic:
        return None
    known = {q: v for q, v in eq.values.items() if not isinstance(v, sp.Float)}
    numbers = {q: float(u[i]) for i, q in enumerate(forms.q)}
    progress = True
    while len(known) < len(forms.q) and progress and budget.left > 0.01:
        progress = False
        for g in forms.gradient:
            expr = g.xreplace(known)
            factored, ok = budget.attempt(sp.factor_terms, expr)
            if not ok:
                continue
            for factor in sp.Mul.make_args(factored):
                unknown = (factor.free_symbols & set(forms.q)) - set(known)
                if len(unknown) != 1:
                    continue
                q = unknown.pop()
                solutions, ok = budget.attempt(sp.solve, factor, q)
                if not ok or not isinstance(solutions, list):
                    continue
                value = _matching_value(forms, q, solutions, numbers[q])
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


def _matching_value(forms: StaticForms, q: sp.Symbol, solutions: list, x: float) -> sp.Expr | None:
    """The solution equal to the number x (an angle up to whole turns), wrapped and in its plainest form."""
    for solution in solutions:
        if not isinstance(solution, sp.Expr):
            continue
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


def _point_numbers(system: _Numeric, eq: Equilibrium) -> Any | None:
    import numpy as np

    forms = system.ctx.forms
    try:
        u = [complex(sp.N(eq.values[q].xreplace(forms.values))) for q in forms.q]
    except (TypeError, ValueError):
        return None
    if any(abs(x.imag) > 1e-9 * max(1.0, abs(x.real)) for x in u):
        return None
    return system.wrapped(np.array([x.real for x in u]))[: system.n]


def _matching(system: _Numeric, symbolic: list[Equilibrium], u: Any) -> Equilibrium | None:
    import numpy as np

    target = u[: system.n]
    size = 1.0 + float(np.max(np.abs(target))) if system.n else 1.0
    for eq in symbolic:
        p = _point_numbers(system, eq)
        if p is not None and float(np.max(np.abs(p - target))) <= 1e-7 * size:
            return eq
    return None


def _snapped(ctx: _Context, system: _Numeric, u: Any, start: dict) -> Equilibrium:
    """The numeric root, with coordinates that are 0, the start's value or a multiple of π/2 made exact."""
    import numpy as np

    forms = ctx.forms
    values: dict = {}
    exact = True
    for i, q in enumerate(forms.q):
        x = float(u[i])
        candidates = [sp.Integer(0)]
        wrapped_start = start[q]
        if q in forms.angle_coordinates and not wrapped_start.free_symbols:
            wrapped_start = su.wrap_angle(wrapped_start, forms.values)
        if not wrapped_start.xreplace(forms.values).free_symbols:
            candidates.append(wrapped_start)
        if q in forms.angle_coordinates:
            candidates += [sp.pi, sp.pi / 2, -sp.pi / 2]
        for c in candidates:
            cx = float(sp.N(c.xreplace(forms.values)))
            if abs(cx - x) <= 1e-9 * (1.0 + abs(x)):
                values[q] = c
                break
        else:
            values[q] = sp.Float(x, 15)
            exact = False
    u_exact = np.array(u, dtype=float)
    for i, q in enumerate(forms.q):
        u_exact[i] = float(sp.N(values[q].xreplace(forms.values)))
    if not exact:
        lam = {l_: sp.Float(float(x), 15) for l_, x in zip(forms.lam, u[system.n :])}
        return Equilibrium(values, lam, how="numeric")
    if forms.lam:
        multipliers = _multipliers_at(ctx, values)
        if multipliers is None:
            lam = {l_: sp.Float(float(x), 15) for l_, x in zip(forms.lam, u[system.n :])}
            return Equilibrium(values, lam, how="numeric")
        return Equilibrium(values, multipliers, how="start")
    return Equilibrium(values, {}, how="start")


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


# ---- stability and the choice ------------------------------------------------------------------


def _eigenvalues(ctx: _Context, at: PointMatrices) -> Any:
    """The real parts of the eigenvalues of M⁻¹K on the tangent space, in numbers (None with free symbols)."""
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if K.xreplace(values).free_symbols | M.xreplace(values).free_symbols:
        return None
    import numpy as np

    Kn = su.to_numpy(K, values)
    Mn = su.to_numpy(M, values)
    if not len(Kn):
        return np.array([])
    if not (np.all(np.isfinite(Kn)) and np.all(np.isfinite(Mn))):
        return None
    try:
        if np.linalg.cond(Mn) > 1e12:  # a massless coordinate: V alone decides (analysis.condense)
            raise np.linalg.LinAlgError
        return np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real
    except np.linalg.LinAlgError:
        return np.linalg.eigvalsh((Kn + Kn.T) / 2)


def _classify(ctx: _Context, eq: Equilibrium, at: PointMatrices, lam: Any, scale: float) -> Equilibrium:
    values = ctx.forms.values
    K = at.project(at.stiffness)
    M = at.project(at.mass)
    if _singular_mass(ctx, M):
        return replace(eq, stability="singular", numeric=_numbers(eq, values))
    if lam is not None:
        import numpy as np

        # a root found by numbers is accurate to ~√ε where it is degenerate: zero is wider there
        zero = (1e-6 if eq.how == "numeric" else 1e-9) * scale
        if np.any(lam < -zero):
            stability = "unstable"
        elif np.any(np.abs(lam) <= zero):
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

    condition = None
    if all(s is True for s in signs):
        stability = "stable"
    elif minors and ((last := last_simplified()) is not None and last.is_negative or negative_diagonal()):
        stability = "unstable"
    elif minors and last is not None and last == 0:
        stability = "neutral"
    elif M.is_diagonal() and all(m_.is_nonnegative for m_ in M.diagonal()) and None not in minors:
        # Sylvester: stable exactly when every leading minor of K is positive
        condition = _positive(ctx, [mi for mi, sign in zip(minors, signs) if sign is not True])
        stability = "conditional" if condition is not None else "unknown"
    else:
        stability = "unknown"
    return replace(eq, stability=stability, condition=condition)


def _positive(ctx: _Context, exprs: list) -> Any:
    """``e > 0`` for each expression, written as a textbook does (k > m Ω², not k − m Ω² > 0)."""
    relations = []
    for e in exprs:
        e, ok = ctx.simplify(sp.factor(e))
        if not ok:
            return None
        # drop factors known positive (m, R², ...)
        kept = [f for f in sp.Mul.make_args(e) if not f.is_positive]
        e = sp.Mul(*kept)
        if e.is_number:
            return None
        e = sp.expand(e)
        terms = sp.Add.make_args(e)
        positive = sp.Add(*[t for t in terms if not t.could_extract_minus_sign()])
        negative = sp.Add(*[-t for t in terms if t.could_extract_minus_sign()])
        relations.append(sp.StrictGreaterThan(positive, negative, evaluate=False))
    if not relations:
        return None
    return relations[0] if len(relations) == 1 else sp.And(*relations, evaluate=False)


def _numbers(eq: Equilibrium, values: dict) -> dict:
    return {str(q): float(v.xreplace(values)) for q, v in eq.values.items() if not v.xreplace(values).free_symbols}


def _singular_mass(ctx: _Context, M: sp.Matrix) -> bool:
    """Whether M is singular at the equilibrium (a coordinate singularity: r = 0 of polar coordinates)."""
    if M.shape[0] == 0:
        return False
    values = ctx.forms.values
    numeric = M.xreplace(values)
    if not numeric.free_symbols:
        import numpy as np

        Mn = su.to_numpy(M, values)
        if not np.all(np.isfinite(Mn)):
            return False
        scale = float(np.max(np.abs(Mn))) if Mn.size else 0.0
        if scale == 0.0:
            return True
        return bool(np.linalg.matrix_rank(Mn / scale, tol=1e-12) < Mn.shape[0])
    det, ok = ctx.deadline.attempt(M.det, share=ctx.deadline.shares.simplify)
    if not ok:
        return False
    det, ok = ctx.simplify(det)
    return bool(ok and det == 0)


def _choose(ctx: _Context, found: list[Equilibrium]) -> tuple[int, bool]:
    """The index of the equilibrium to analyse, and whether none is stable."""
    values = ctx.forms.values
    if ctx.about and len(found) > 1:
        start = starting_point(ctx.forms, ctx.mech, ctx.about)
        angles = set(ctx.forms.angle_coordinates)
        return min(range(len(found)), key=lambda i: su.distance(found[i].values, start, values, angles)), False
    # among equals, prefer the equilibrium whose coordinates are not negative
    ordered = sorted(range(len(found)), key=lambda i: su.negativity(found[i].values, values))
    for preference in ("stable", "conditional", "neutral", "unknown"):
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
