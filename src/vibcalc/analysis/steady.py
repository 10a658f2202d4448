"""Steady motion about a cyclic coordinate: Routh's procedure.

A coordinate φ that appears in L only through its velocity (``steady phi``)
has a conserved momentum p = ∂L/∂φ̇. With T = ½ q̇ᵀ A q̇ + q̇ᵀ B φ̇ + ½ C φ̇²
(q the other coordinates) the Routhian

    R = L − p φ̇ = ½ q̇ᵀ (A − B Bᵀ/C) q̇ + q̇ᵀ B p/C − (V + p²/(2C))

governs q like a Lagrangian, with the effective potential V_R = V + p²/(2C).
A steady motion is a stationary point of V_R: at the ``about`` values of q
that fixes p², and the small oscillations about it come from M_R = A − BBᵀ/C,
K = ∂²V_R/∂q∂q and the gyroscopic terms of q̇ᵀ B p/C — with p held at its
steady value. The cyclic coordinate itself is a rigid-body mode (φ → φ + c).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.search import Equilibrium, EquilibriumSearch
from vibcalc.analysis.forms import StaticForms
from vibcalc.analysis.linear.linearize import (
    Linearization,
    PointMatrices,
    circulatory_at,
    damping_matrix_at,
    mass_matrix_at,
)
from vibcalc.errors import Source, VibcalcError
from vibcalc.mechanics.tidy import motion_groups
from vibcalc.model import Problem
from vibcalc.runtime.deadline import Deadline


@dataclass(frozen=True)
class SteadyMotion:
    """A steady motion about a cyclic coordinate, reduced by Routh's procedure."""

    cyclic: str
    kept: tuple[str, ...]
    momentum_symbol: sp.Symbol  # p_φ
    momentum: sp.Expr  # p_φ = ∂L/∂φ̇ (plain symbols, velocities _v_…)
    routhian: sp.Expr | None  # R(q, q̇; p_φ); None for a question that shows none of it (freq -q)
    effective_potential: sp.Expr  # V_R = V + p_φ²/(2C)
    momentum_squared: sp.Expr  # p_φ² at the steady motion
    rate: sp.Expr  # φ̇ of the steady motion
    rate_law: sp.Expr  # φ̇(q, q̇) = (p_φ − Bᵀq̇)/C with p_φ at its steady value, for a simulation
    search: EquilibriumSearch  # the steady motion, as the one configuration analysed
    linearization: Linearization  # over ``kept``; tangent_basis maps to every coordinate (φ's row 0)
    other_rates: tuple = ()  # φ̇ of the other steady motions here (a top's fast precession; simplified if not a number)


def _refuse(message: str, problem: Problem, hint: str = "") -> VibcalcError:
    return VibcalcError(message, problem.steady_span, hint=hint, source=problem.source)


def _nonzero(expr: sp.Expr, values: dict) -> bool:
    number = complex(sp.N(expr.xreplace(su.test_values(expr, values))))
    return abs(number) > 1e-12


def steady_motion(
    forms: StaticForms,
    problem: Problem,
    about: dict,
    source: Source | None,
    deadline: Deadline,
    routhian: bool = True,
) -> SteadyMotion:
    """Routh's reduction about the steady motion at ``about`` (the file's values, updated with --about);
    ``routhian=False`` (``freq -q``, which shows no working) leaves the Routhian out: its simplification,
    by monomial, is most of a heavy top's reduction, and nothing else is computed from it."""
    names = forms.names
    if len(problem.steady) != 1:
        raise _refuse("a steady motion about more than one cyclic coordinate is not supported yet", problem)
    cyclic = problem.steady[0]
    if cyclic not in names:
        raise _refuse(f"'{cyclic}' is eliminated by a constraint, so it cannot be cyclic", problem)
    c = names.index(cyclic)
    phi, v_phi = forms.q[c], forms.v[c]
    kept = [i for i in range(len(names)) if i != c]
    if not kept:
        raise _refuse("a steady motion needs another coordinate besides the cyclic one", problem)
    if forms.constraint_functions:
        raise _refuse("a steady motion with implicit constraints is not supported yet", problem)
    t = forms.t
    if forms.T0.has(t) or any(b.has(t) for b in forms.linear_b) or any(w.has(t) for w, _ in forms.inertial):
        raise _refuse("a steady motion with prescribed motion (positions depending on t) is not supported", problem)
    M = mass_matrix_at(forms, {}, deadline)  # M(q) at every configuration
    M = M.applyfunc(lambda e: su.simplified(e, deadline, su.simplify_trig) if e.has(phi) else e)
    where = {
        "the kinetic energy": M.has(phi),
        "the potential energy": forms.potential.has(phi),
        "a force": any(f.has(phi) for f in forms.forces) or forms.forces[c] != 0,
        "a term of T linear in the velocities": any(b.has(phi) for b in forms.linear_b) or forms.T0.has(phi),
        "the dissipation function": forms.dissipation.has(phi, v_phi),
    }
    spoiled = [what for what, present in where.items() if present]
    if spoiled:
        raise _refuse(
            f"'{cyclic}' is not cyclic: it (or a force on it) appears in {', '.join(spoiled)}",
            problem,
            hint="a cyclic coordinate appears only through its velocity, like φ of a spherical pendulum",
        )
    missing = [names[i] for i in kept if names[i] not in about]
    if missing:
        raise _refuse(
            "a steady motion needs the values of the other coordinates: " + ", ".join(missing),
            problem,
            hint=f"give them with 'about', e.g. about {missing[0]} = 0.6",
        )
    point = {forms.q[i]: about[names[i]] for i in kept}
    point[phi] = sp.Integer(0)
    values = forms.values

    p = sp.Symbol(f"p_{cyclic}")
    inverse = 1 / M[c, c]
    # T's part linear in the velocities (gyroscopic: a spin eliminated beforehand): b_φ shifts the momentum,
    # p_φ = Bᵀq' + C φ' + b_φ, and V_R = V − T₀ + (p_φ − b_φ)²/(2C) (the gradient holds V − T₀ already)
    b_phi = forms.linear_b[c]
    others: list = []  # the rates of the other steady motions through the same point
    if b_phi != 0:
        momentum_value, others = _gyroscopic_momentum(forms, problem, kept, point, p, b_phi, inverse, deadline)
        squared = momentum_value**2
        return _reduced(forms, problem, deadline, c, kept, M, point, p, momentum_value, squared, others, routhian)
    if problem.steady_rate is not None:
        momentum_value = _given_rate_momentum(forms, problem, kept, point, p, inverse, deadline)
        return _reduced(forms, problem, deadline, c, kept, M, point, p, momentum_value, momentum_value**2, [], routhian)
    # the steady condition ∂V_R/∂q = 0 at the given point: gradient + P/2 ∂(1/C)/∂q
    conditions = [(forms.gradient[i].xreplace(point), inverse.diff(forms.q[i]).xreplace(point) / 2) for i in kept]
    solving = next(((g, d) for g, d in conditions if _nonzero(d, values)), None)
    if solving is None:
        raise _refuse(
            f"the rate of '{cyclic}' does not change the statics at this configuration, so it fixes no steady motion",
            problem,
            hint=f"a spin the statics leave free (a sleeping top) is given with its rate: steady {cyclic}' = w",
        )
    squared = su.simplified(-solving[0] / solving[1], deadline, su.simplify_trig)
    for g, d in conditions:
        if _nonzero(su.simplified(g + squared * d, deadline), values):
            raise _refuse(
                "no steady motion passes through the 'about' values: the equations of the other coordinates "
                "cannot all be balanced by one rate",
                problem,
                hint="give the 'about' values of a steady motion",
            )
    number = complex(sp.N(squared.xreplace(su.test_values(squared, values))))
    if squared.is_negative or number.real < -1e-12 * max(1.0, abs(number)):
        where_text = ", ".join(f"{names[i]} = {about[names[i]]}" for i in kept)
        raise _refuse(
            f"no steady motion at {where_text}: it would need p_{cyclic}² = {sp.sstr(squared)} < 0",
            problem,
            hint="a spherical pendulum, for one, can only circle below its pivot",
        )
    momentum_value = sp.sqrt(squared)
    return _reduced(forms, problem, deadline, c, kept, M, point, p, momentum_value, squared, others, routhian)


def _given_rate_momentum(
    forms: StaticForms, problem: Problem, kept: list, point: dict, p: sp.Symbol, inverse: sp.Expr, deadline: Deadline
) -> sp.Expr:
    """p_φ = C φ' + b_φ at ``point`` for the rate the file gives (``steady phi' = w``), with the other
    coordinates at rest; refused unless ∂V_R/∂q = 0 there with that momentum (a steady motion)."""
    c = forms.names.index(problem.steady[0])
    b_phi = forms.linear_b[c]
    momentum_value = sp.expand((problem.steady_rate / inverse + b_phi).xreplace(point))
    shifted = (p - b_phi) ** 2 * inverse / 2
    values = forms.values
    for i in kept:
        condition = (forms.gradient[i] + shifted.diff(forms.q[i])).xreplace(point).xreplace({p: momentum_value})
        if _nonzero(su.simplified(condition, deadline), values):
            where_text = ", ".join(f"{forms.names[j]} = {point[forms.q[j]]}" for j in kept)
            raise _refuse(
                f"no steady motion at {where_text} with {problem.steady[0]}' = {sp.sstr(problem.steady_rate)}: "
                f"the equation of {forms.names[i]} is not balanced there",
                problem,
                hint="give the 'about' values of a steady motion at that rate (a sleeping top: upright), "
                f"or leave the rate out ('steady {problem.steady[0]}') to have it found",
            )
    return momentum_value


def _gyroscopic_momentum(
    forms: StaticForms, problem: Problem, kept: list, point: dict, p: sp.Symbol, b_phi: sp.Expr, inverse: sp.Expr,
    deadline: Deadline,
) -> tuple[sp.Expr, list]:  # fmt: skip
    """p_φ of the steady motion through ``point`` where T has a part b_φ φ' (a spin eliminated beforehand):
    ∂V_R/∂q = 0 with V_R = V − T₀ + (p − b_φ)²/(2C) is a quadratic in p, so two steady motions (a top's slow
    and fast precession) may pass through one point: the slower is analysed, the other's rate returned."""
    names = forms.names
    shifted = (p - b_phi) ** 2 * inverse / 2
    conditions = [sp.expand(forms.gradient[i].xreplace(point) + shifted.diff(forms.q[i]).xreplace(point)) for i in kept]
    values = forms.values
    solving = next((g for g in conditions if g.has(p)), None)
    if solving is None:
        raise _refuse(
            f"the rate of '{problem.steady[0]}' does not change the statics at this configuration, so it fixes "
            "no steady motion",
            problem,
        )
    roots = []
    # the equation solved for p holds at its roots exactly: only the other coordinates' equations are checked
    # (simplifying it at a root, sin(1/2) and a square root in it, took seconds to find the 0 it must be)
    others_hold = [g for g in conditions if g is not solving]
    for root in sp.solve(solving, p):
        number = complex(sp.N(root.xreplace(su.test_values(root, values))))
        if abs(number.imag) > 1e-9 * max(1.0, abs(number)):
            continue
        if all(not _nonzero(su.simplified(g.xreplace({p: root}), deadline), values) for g in others_hold):
            rate = ((root - b_phi) * inverse).xreplace(point)
            roots.append((abs(complex(sp.N(rate.xreplace(su.test_values(rate, values))))), root, rate))
    if not roots:
        where_text = ", ".join(f"{names[i]} = {point[forms.q[i]]}" for i in kept)
        raise _refuse(
            f"no steady motion at {where_text}: no real rate of '{problem.steady[0]}' balances the other coordinates",
            problem,
            hint="a heavy top, for one, precesses steadily only when it spins fast enough",
        )
    roots.sort(key=lambda r: r[0])
    return roots[0][1], [_other_rate(r[2], values, deadline) for r in roots[1:]]


def _other_rate(rate: sp.Expr, values: dict, deadline: Deadline) -> sp.Expr:
    """The rate of another steady motion, for its note: simplified only where it keeps a symbol without a
    value (a number is shown as one, and simplifying a number's trig of 1/2 took seconds)."""
    if not rate.xreplace(values).free_symbols:
        return rate
    return su.simplified(rate, deadline, su.simplify_trig)


def _reduced(
    forms: StaticForms, problem: Problem, deadline: Deadline, c: int, kept: list, M: sp.Matrix,
    point: dict, p: sp.Symbol, momentum_value: sp.Expr, squared: sp.Expr, others: list, with_routhian: bool,
) -> SteadyMotion:  # fmt: skip
    """Routh's reduced system about the steady motion with momentum ``momentum_value`` (the Routhian only
    ``with_routhian``)."""
    names = forms.names
    cyclic = names[c]
    v_phi = forms.v[c]
    values = forms.values
    C = M[c, c]
    B = sp.Matrix([M[i, c] for i in kept])
    A = M.extract(kept, kept)
    q_r = sp.Matrix([forms.q[i] for i in kept])
    v_r = sp.Matrix([forms.v[i] for i in kept])
    inverse = 1 / C
    b_phi = forms.linear_b[c]
    b_q = sp.Matrix([forms.linear_b[i] for i in kept])

    inv_at = inverse.xreplace(point)
    mass = (A - B * B.T * inverse).xreplace(point)
    potential_part = forms.hessian.extract(kept, kept).xreplace(point)
    centrifugal = sp.Matrix(len(kept), len(kept), lambda a, b: inverse.diff(q_r[a], q_r[b]) / 2).xreplace(point)
    if b_phi == 0:
        K_V = potential_part + squared * centrifugal
    else:  # ∂²/∂q∂q of (p − b_φ)²/(2C), p held
        shifted = (momentum_value - b_phi) ** 2 * inverse / 2
        K_V = potential_part + sp.Matrix(len(kept), len(kept), lambda a, b: shifted.diff(q_r[a], q_r[b])).xreplace(
            point
        )
    K_Q = circulatory_at(forms, point).extract(kept, kept)
    b_vec = b_q + B * inverse * (momentum_value - b_phi)
    Bq = sp.Matrix(len(kept), len(kept), lambda a, b: b_vec[a].diff(q_r[b])).xreplace(point)
    G = Bq - Bq.T
    damping = damping_matrix_at(forms, point, deadline).extract(kept, kept)

    def tidy(matrix: sp.Matrix) -> sp.Matrix:
        return matrix.applyfunc(lambda e: su.simplified(e, deadline, su.simplify_trig) if e.free_symbols else e)

    basis = sp.zeros(len(names), len(kept))
    for col, i in enumerate(kept):
        basis[i, col] = 1
    mass, K_V, K_Q, G, damping = (tidy(x) for x in (mass, K_V, K_Q, G, damping))
    linearization = Linearization(
        coordinates=tuple(names[i] for i in kept),
        mass_matrix=mass,
        damping_matrix=damping,
        gyroscopic_matrix=G,
        stiffness_matrix=K_V + K_Q,
        potential_stiffness=K_V,
        circulatory=K_Q,
        tangent_basis=basis,
        with_multipliers=False,
    )
    steady = Equilibrium(
        values=dict(point),
        stability=_stability(linearization, values),
        numeric={
            str(k): float(sp.N(v.xreplace(values))) for k, v in point.items() if not v.xreplace(values).free_symbols
        },
        chosen=True,
        how="steady",
    )
    search = EquilibriumSearch(
        equilibria=(steady,),
        matrices=PointMatrices(None, mass, K_V, K_Q, K_V + K_Q),
        deflections=(),
    )
    v_phi_of_p = (p - (B.T * v_r)[0, 0] - b_phi) * inverse
    T_user = (v_r.T * A * v_r)[0, 0] / 2 + (v_r.T * B)[0, 0] * v_phi + C * v_phi**2 / 2 + (v_r.T * b_q)[0, 0]
    T_user += v_phi * b_phi + forms.T0
    momentum = sp.expand(T_user.diff(v_phi))
    routhian = T_user.xreplace({v_phi: v_phi_of_p}) - p * v_phi_of_p - forms.potential
    V_R = forms.effective_potential + (p - b_phi) ** 2 * inverse / 2
    return SteadyMotion(
        cyclic=cyclic,
        kept=tuple(names[i] for i in kept),
        momentum_symbol=p,
        momentum=momentum,
        routhian=_simplified_by_motion(sp.expand(routhian), {*forms.v, p}, deadline) if with_routhian else None,
        effective_potential=V_R,
        momentum_squared=squared,
        rate=su.simplified(
            momentum_value * inv_at if b_phi == 0 else ((momentum_value - b_phi) * inverse).xreplace(point),
            deadline,
            su.simplify_trig,
        ),
        rate_law=v_phi_of_p.xreplace({p: momentum_value}),
        search=search,
        linearization=linearization,
        other_rates=tuple(others),
    )


def _simplified_by_motion(expanded: sp.Expr, motion: set, deadline: Deadline) -> sp.Expr:
    """The Routhian (expanded) with the coefficient of each monomial in the velocities and p_φ simplified on
    its own. sin² + cos² = 1 and its kin combine terms of one monomial only; simplifying the whole sum could
    also take a factor out across monomials, which none of the bundled Routhians gets (their text is the
    same), at a third of the cost (the heavy top's 15 terms: 2.1 s whole, 0.8 s by monomial)."""
    groups = motion_groups(expanded, lambda base: base in motion)
    return sp.Add(*(su.simplified(sp.Add(*rest), deadline) * monomial for monomial, rest in groups.items()))


def _stability(lin: Linearization, values: dict) -> str:
    K = lin.stiffness_matrix.xreplace(values)
    if K.free_symbols or lin.mass_matrix.xreplace(values).free_symbols:
        return "unknown"
    import numpy as np

    eig = np.linalg.eigvals(su.to_numpy(lin.stiffness_matrix, values)).real
    scale = max(1.0, float(np.max(np.abs(eig))))
    if np.all(eig > 1e-9 * scale):
        return "stable"
    if any(e != 0 for e in lin.gyroscopic_matrix):
        return "unknown"  # gyroscopic terms may stabilise what V_R alone does not
    return "unstable" if np.any(eig < -1e-9 * scale) else "neutral"


def cyclic_mode_shape(steady: SteadyMotion, names: list[str]) -> list[float]:
    """The rigid-body mode of the cyclic coordinate: φ → φ + c, nothing else moves."""
    return [1.0 if name == steady.cyclic else 0.0 for name in names]
