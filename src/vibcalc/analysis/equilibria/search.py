"""Equilibrium: the search for the static equilibria, their stability, and the one analysed.

The static equations ∂V_eff/∂q = Q0 (+ Σ λ ∂g/∂q, g = 0) are solved, in this
order of preference:

1. linear statics (springs and loads): one equilibrium, exactly;
2. parameters with values — numbers first: every equilibrium by multi-start
   Newton (the ``about`` point, the reference configuration, half-turns of
   its angles, a fixed spread scaled to the parameters, deflation; at most
   ``EQUILIBRIA_LIMIT`` of them, with a note when the search stops there), values
   that are 0, the start or a multiple of π/2 made exact; closed forms are
   added within one short CPU budget (factor by factor, then ``sympy.solve``;
   equations it cannot finish are not handed to it; the garbage collector's
   pauses do not count) and never change the set of equilibria; the numbers
   at a closed form are evaluated from it, so they may differ from the
   numeric root's in the last digit;
3. symbols only: every equilibrium with ``sympy.solve`` within the deadline's
   ``solve`` share (plus the half-turn partners ``solve`` misses), else the
   starting point if it satisfies them.

Static equations that depend on time are refused. Each equilibrium is
classified from the eigenvalues of M⁻¹K on the constraints' tangent space
(numbers, zero judged against the stiffest equilibrium), or from the leading
principal minors of K (symbols: stable, unstable, neutral, or stable under a
condition on the parameters); one where M is singular takes the word of the
limit of a vanishing mass on the part without inertia (K's eigenvalues decide,
:func:`~vibcalc.analysis.linear.condense.massless_limit`), or is "singular" at a
coordinate singularity (the pole of polar coordinates). The one analysed is
the one nearest ``about`` when given (angles modulo a turn), else the first
stable one, and is listed first.
:func:`find_equilibria` returns an :class:`EquilibriumSearch`, with the springs' stretch at the one analysed
(none where the question shows none: ``freq -q``'s numbers, :attr:`~vibcalc.analysis.Analysis.numbers_only`).

This module is the entry point and the choice; the parts live beside it:
:mod:`~vibcalc.analysis.equilibria.problem` (the results, the context, the start,
time), :mod:`~vibcalc.analysis.equilibria.newton` (the search in numbers),
:mod:`~vibcalc.analysis.equilibria.closed` (the search in symbols) and
:mod:`~vibcalc.analysis.equilibria.classify` (the classification).
"""

from __future__ import annotations

import math
from dataclasses import replace

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.classify import (
    PointNumbers,
    classify_by_numbers,
    classify_equilibrium,
    tangent_eigenvalues,
)
from vibcalc.analysis.equilibria.closed import (
    ClosedFormBudget,
    closed_by_factors,
    from_solutions,
    half_turn_equilibria,
    linear_equilibrium,
    on_each_side_of_kinks,
    start_or_numeric_equilibrium,
)
from vibcalc.analysis.equilibria.newton import (
    EQUILIBRIA_LIMIT,
    matching_equilibrium,
    numeric_roots,
    numeric_system,
    snap_root,
)
from vibcalc.analysis.equilibria.problem import (
    Equilibrium,
    EquilibriumContext,
    EquilibriumSearch,
    has_time,
    refuse_time_dependent,
    rests_at_every_time,
    starting_point,
    time_symbols,
)
from vibcalc.analysis.equilibria.ranges import undeclared_signs, within_ranges
from vibcalc.analysis.forms import StaticForms, to_static
from vibcalc.analysis.linear.assembled import AssembledSystem
from vibcalc.analysis.linear.linearize import PointMatrices, matrices_at
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics
from vibcalc.mechanics.feasibility import undecided
from vibcalc.runtime.deadline import Deadline

# the search's parts keep their names here: other modules (the sweep) and tests import them from this module
__all__ = [
    "EQUILIBRIA_LIMIT",
    "Equilibrium",
    "EquilibriumSearch",
    "find_equilibria",
    "starting_point",
    "static_deflections",
]


def find_equilibria(
    forms: StaticForms, mech: Mechanics, about: dict | None, deadline: Deadline, deflections: bool = True
) -> EquilibriumSearch:
    """The equilibria of the system, classified, one of them chosen for the analysis, with the springs' stretch
    there (``deflections=False``: none, for a question that shows none, such as ``freq -q``'s numbers).

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.analysis.forms import static_forms
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k, F\\nmass m at x\\nspring k stretch x\\nforce F on x"))
    >>> find_equilibria(static_forms(mech, True, Deadline()), mech, None, Deadline()).chosen.values
    {x: F/k}
    """
    merged = dict(mech.problem.about)
    merged.update(about or {})
    t = forms.t
    timed = any(has_time(g, t) for g in (*forms.gradient, *forms.constraint_functions))
    if timed:  # search at t = 0, then keep the rest positions that stay put at every t (Mathieu, Kapitza)
        at_zero = {s_: sp.Integer(0) for s_ in time_symbols(forms, t)}
        search_forms = replace(
            forms,
            gradient=tuple(g.xreplace(at_zero) for g in forms.gradient),
            constraint_functions=tuple(c.xreplace(at_zero) for c in forms.constraint_functions),
            hessian=forms.hessian.xreplace(at_zero),
        )
        ctx = EquilibriumContext(search_forms, mech, merged, deadline)
    else:
        ctx = EquilibriumContext(forms, mech, merged, deadline)
    found, failure, complete = _search(ctx)
    limited = EQUILIBRIA_LIMIT if mech.problem.fully_numeric and len(found) >= EQUILIBRIA_LIMIT else 0
    if timed:
        found = [eq for eq in found if rests_at_every_time(forms, eq, t, deadline)]
        if not found:
            refuse_time_dependent(EquilibriumContext(forms, mech, merged, deadline))
        ctx = EquilibriumContext(forms, mech, merged, deadline)
    found, excluded = within_ranges(mech.problem, found, forms.values)
    smooth = [eq for eq in found if not on_a_kink(ctx, eq)] if has_kinks(ctx.forms) else found
    kinks = len(found) - len(smooth) if smooth else 0  # every one on a kink: refused where it is linearized
    found = smooth or found
    classified, chosen, none_stable, at_chosen = _classified(ctx, found, timed)
    # the analysed equilibrium first, the others in the order found
    order = [chosen] + [i for i in range(len(classified)) if i != chosen]
    equilibria = tuple(replace(classified[i], chosen=True) if i == chosen else classified[i] for i in order)
    chosen = 0
    return EquilibriumSearch(
        equilibria,
        at_chosen,
        static_deflections(ctx, equilibria[chosen]) if deflections else (),
        failure,
        none_stable,
        deflection_errors=stretch_errors(ctx.mech, ctx.forms.symbolic, equilibria[chosen]),
        numbers_first=mech.problem.fully_numeric,
        search_limit=limited,
        complete=complete and not limited,
        excluded=excluded,
        undeclared=undeclared_signs(mech.problem, forms, equilibria),
        kinks=kinks,
    )


def has_kinks(forms: StaticForms) -> bool:
    """Whether V's second derivatives hold a kink's functions anywhere (|x|, sign x, δ(x))."""
    return any(h.has(sp.sign, sp.Abs, sp.DiracDelta, sp.Heaviside) for h in forms.hessian.values())


def on_a_kink(ctx: EquilibriumContext, eq: Equilibrium) -> bool:
    """Whether ``eq`` sits on a kink of V (|x| at x = 0: V is not differentiable there, its K holds δ(0)),
    so that it is no equilibrium of the smooth statics. Asked of the second derivatives, not of K."""
    point = {**eq.values, **eq.multipliers}
    return any(h.xreplace(point).has(sp.DiracDelta) for h in ctx.forms.hessian.values())


def _classified(
    ctx: EquilibriumContext, found: list[Equilibrium], timed: bool
) -> tuple[list[Equilibrium], int, bool, PointMatrices]:
    """Every equilibrium classified, the index of the one analysed, whether none is stable, and its matrices.

    With every parameter valued and several equilibria, each is classified from M and K in floats
    (:class:`~vibcalc.analysis.equilibria.classify.PointNumbers`) and only the analysed one from its exact matrices;
    should the two disagree there, every equilibrium is classified exactly.
    """
    forms, mech, deadline = ctx.forms, ctx.mech, ctx.deadline

    def exact(eq: Equilibrium) -> PointMatrices:
        return matrices_at(forms, eq.values, eq.multipliers, mech.reduction, mech.problem.source, deadline)

    def all_exactly() -> tuple[list[Equilibrium], int, bool, PointMatrices]:
        matrices = [exact(eq) for eq in found]
        if any(at.stiffness.has(sp.DiracDelta) for at in matrices):  # every one on a kink (the rest are left out)
            raise su.not_a_number(matrices[0].stiffness)
        spectra = [tangent_eigenvalues(ctx, at) for at in matrices]
        scale = _scale(spectra)
        classified = [classify_equilibrium(ctx, eq, at, lam, scale) for eq, at, lam in zip(found, matrices, spectra)]
        chosen, none_stable = _choose(ctx, classified)
        return classified, chosen, none_stable, matrices[chosen]

    if not (ctx.problem.fully_numeric and not timed and len(found) > 1):
        return all_exactly()
    try:
        numbers = PointNumbers(ctx)
        floats = [numbers.spectrum(eq) for eq in found]
    except (ArithmeticError, AttributeError, KeyError, NameError, TypeError, ValueError):
        return all_exactly()  # the floats are only a shortcut: whatever they cannot do, the exact path does
    # the numbers cannot decide somewhere, or M is singular there (a massless part or a coordinate
    # singularity, which the exact matrices tell apart): the exact matrices decide
    if any(f is None or f[0] for f in floats):
        return all_exactly()
    spectra = [f[1] for f in floats if f is not None]  # every one, none singular here
    scale = _scale(spectra)
    classified = [classify_by_numbers(ctx, eq, lam, scale) for eq, lam in zip(found, spectra)]
    chosen, none_stable = _choose(ctx, classified)
    at = exact(found[chosen])
    if classify_equilibrium(ctx, found[chosen], at, tangent_eigenvalues(ctx, at), scale) != classified[chosen]:
        return all_exactly()  # the floats did not decide as the exact matrices do
    return classified, chosen, none_stable, at


def _scale(spectra: list) -> float:
    """Zero is judged against the stiffest equilibrium of the problem, not each one's own scale."""
    return max([1.0] + [float(max(abs(x) for x in lam)) for lam in spectra if lam is not None and len(lam)])


# ---- the search --------------------------------------------------------------------------------


def _search(ctx: EquilibriumContext) -> tuple[list[Equilibrium], str, bool]:
    """The equilibria, why the symbolic search failed ("" if it did not), and whether they are all there are:
    only linear statics and a finished symbolic solve of polynomial equations can say so, never a numeric
    search from starting points."""
    forms = ctx.forms
    refuse_time_dependent(ctx)
    start = starting_point(forms, ctx.mech, ctx.about)
    unknowns = list(forms.q) + list(forms.lam)
    equations = list(forms.gradient) + list(forms.constraint_functions)
    # 1. linear statics (springs and loads): one equilibrium, solved exactly
    coordinates = set(forms.q)
    if not forms.lam and not any(h.free_symbols & coordinates for h in forms.hessian.values()):
        return [linear_equilibrium(ctx, start)], "", True
    # 2. numbers first when the parameters have values: every equilibrium, numerically;
    #    the symbolic solve only gives closed forms to some of them
    if ctx.problem.fully_numeric:
        return (*_numbers_first(ctx, start), False)
    # 3. symbols only: all equilibria symbolically, within a time budget
    why = ""
    if len(unknowns) <= 4 and forms.symbolic:
        outcome = ctx.solve(equations, unknowns)
        solutions, ok = outcome
        if ok and solutions:
            result = from_solutions(ctx, solutions, start)
            if result:
                # solve is complete on polynomial equations only: trigonometric ones it may leave roots of
                polynomial = all(e.is_polynomial(*unknowns) for e in equations)
                return result + half_turn_equilibria(ctx, result), "", polynomial
        why = "" if ok else outcome.reason
        sides = on_each_side_of_kinks(ctx, equations, unknowns)  # |x|: smooth on each side of x = 0
        result = from_solutions(ctx, sides, start) if sides else []
        if result:
            return result + half_turn_equilibria(ctx, result), "", False
    return [start_or_numeric_equilibrium(ctx, start)], why, False


def _numbers_first(ctx: EquilibriumContext, start: dict) -> tuple[list[Equilibrium], str]:
    """Every equilibrium found numerically; closed forms attached where a short symbolic solve gives them."""
    import numpy as np

    forms = ctx.forms
    system = numeric_system(ctx)
    roots = numeric_roots(ctx, system, start)
    if not roots:
        raise VibcalcError(
            "no equilibrium was found",
            hint="give a better start with 'about' (or --about), or check the forces"
            + undecided(ctx.mech.reduction.implicit),
            source=ctx.problem.source,
        )
    found = [snap_root(ctx, system, u, start) for u in roots]
    budget = ClosedFormBudget(ctx.deadline)
    # closed forms, one coordinate at a time, from the factors of the static equations
    for i, eq in enumerate(found):
        if eq.how == "numeric":
            found[i] = closed_by_factors(ctx, system, eq, roots[i], budget) or eq
    inexact = [i for i, eq in enumerate(found) if eq.how == "numeric"]
    unknowns = list(forms.q) + list(forms.lam)
    if inexact and forms.symbolic and len(unknowns) <= 4:
        equations = list(forms.gradient) + list(forms.constraint_functions)
        outcome = budget.solve_system(equations, unknowns)
        if outcome.ok and outcome.value:
            symbolic = from_solutions(ctx, outcome.value, start)
            symbolic += half_turn_equilibria(ctx, symbolic)
            for i in inexact:
                match = matching_equilibrium(system, symbolic, roots[i])
                if match is not None:
                    found[i] = match
    why = budget.reason if any(eq.how == "numeric" for eq in found) else ""
    del np
    return found, why


# ---- the choice ---------------------------------------------------------------------------------


def _choose(ctx: EquilibriumContext, found: list[Equilibrium]) -> tuple[int, bool]:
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


def static_deflections(ctx: EquilibriumContext, eq: Equilibrium) -> tuple[tuple[str, sp.Expr], ...]:
    """(spring, stretch at the equilibrium) for every spring."""
    return spring_deflections(ctx.mech, ctx.forms.symbolic, eq, ctx.deadline)


def spring_deflections(
    mech: Mechanics, symbolic: bool, eq: Equilibrium, deadline: Deadline
) -> tuple[tuple[str, sp.Expr], ...]:
    """(spring, stretch at ``eq``) for every spring whose stretch there does not depend on time, the
    stretch in the plain symbols of the forms (``symbolic``: those of the symbolic forms)."""
    numbers = _values_beside_numbers(mech, eq)
    return _deflections(
        mech, lambda stretch: to_static(mech, stretch, symbolic).xreplace(eq.values).xreplace(numbers), deadline
    )


def stretch_errors(mech: Mechanics, symbolic: bool, eq: Equilibrium) -> tuple[float | None, ...]:
    """A bound on each stretch of :func:`spring_deflections` at an equilibrium found in numbers, from its
    coordinates' bounds δq: Σ |∂s/∂q| δq plus four units in the last place of s (None for one not a number);
    () at an exact equilibrium.

    The bead on a circle's spring: s = 0.652989581035212… ± 3e-16 (its roots' bounds 2e-16)."""
    if not eq.errors:
        return ()
    numbers = dict(mech.problem.values)
    out: list[float | None] = []
    for element in mech.problem.elements_of(m.Spring):
        stretch = to_static(mech, mech.substitute(mech.spring_stretch(element)), symbolic).xreplace(numbers)
        if stretch.xreplace(eq.values).has(mech.t):
            continue
        try:
            value = float(stretch.xreplace(eq.values))
            slope = sum(abs(float(sp.diff(stretch, q).xreplace(eq.values))) * e for q, e in eq.errors.items())
        except TypeError:  # a symbol without a value
            out.append(None)
            continue
        out.append(slope + 4 * math.ulp(value))
    return tuple(out)


def _values_beside_numbers(mech: Mechanics, eq: Equilibrium) -> dict:
    """The parameters' values where ``eq`` was found in numbers (a Float in it), else nothing: a stretch that
    mixes the numeric search's floats with the parameters' symbols (1.152989581 − l₀) is no closed form, and
    its number is what the spring does."""
    if not any(isinstance(v, sp.Expr) and v.has(sp.Float) for v in eq.values.values()):
        return {}
    return dict(mech.problem.values)


def _deflections(mech: Mechanics, at_equilibrium, deadline: Deadline) -> tuple[tuple[str, sp.Expr], ...]:
    out = []
    for element in mech.problem.elements_of(m.Spring):
        value = at_equilibrium(mech.substitute(mech.spring_stretch(element)))
        if value.has(mech.t):
            continue
        out.append((element.text, su.simplified(value, deadline)))
    return tuple(out)


def _assembled_deflections(mech: Mechanics, eq: Equilibrium, deadline: Deadline) -> tuple[tuple[str, sp.Expr], ...]:
    """:func:`spring_deflections` (the numeric forms' symbols) of an assembled system, the same expressions,
    without rewriting each stretch in the plain symbols first where that changes nothing: a stretch that
    holds no parameter has its q(t) replaced by their values at ``eq`` directly (renaming q(t) to q is
    one-to-one, so it combines no terms: the same tree, the same sum of the same zeros). A stretch that holds
    a parameter is rewritten first, as the general path does: putting in the values can combine terms
    (x − a·x at a = 1/2 is x/2). The rewrite cost 0.2 ms a spring, 2 s of a 10,000-mass chain."""
    from vibcalc.analysis.forms import static_symbols

    q, _ = static_symbols(mech)
    direct = {qt: eq.values[s_] for qt, s_ in zip(mech.q, q)}

    def at_equilibrium(stretch):
        if isinstance(stretch, sp.Expr) and stretch.free_symbols <= {mech.t} and not stretch.has(sp.Derivative):
            return stretch.xreplace(direct)
        return to_static(mech, stretch, False).xreplace(eq.values)

    return _deflections(mech, at_equilibrium, deadline)


def assembled_search(system: AssembledSystem, mech: Mechanics, deadline: Deadline) -> EquilibriumSearch:
    """The search's result for a system assembled numerically (:mod:`~vibcalc.analysis.linear.assembled`),
    what the general search finds for it: the one equilibrium q = 0 (linear statics; stable, K being
    positive definite), M and K there as sparse sympy matrices of Floats, the springs' stretch there."""
    from vibcalc.analysis.forms import static_symbols
    from vibcalc.analysis.linear.assembled import sympy_matrix

    q, _ = static_symbols(mech)
    zero = sp.Float(0.0)
    equilibrium = Equilibrium(
        {s_: zero for s_ in q}, stability="stable", numeric={str(s_): 0.0 for s_ in q}, chosen=True, how="linear"
    )
    M, K, Z = sympy_matrix(system, "mass"), sympy_matrix(system, "stiffness"), sympy_matrix(system, "zero")
    return EquilibriumSearch(
        (equilibrium,),
        PointMatrices(None, M, K, Z, K),
        _assembled_deflections(mech, equilibrium, deadline),
        numbers_first=True,
        complete=True,
    )
