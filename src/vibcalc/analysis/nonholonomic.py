"""Steady motion under velocity (nonholonomic) constraints, linearized with the dependent speeds eliminated.

The r rows of the velocity constraints are A(q) q̇ = 0. Of the n coordinates' rates, r are dependent
(q̇_D, chosen so that A_D is regular at the motion studied) and k = n − r independent (u = q̇_I):
q̇ = B(q) u with B = [I; −A_D⁻¹A_I]. Lagrange's equations with multipliers, E(q, q̇, q̈) = Aᵀλ
(E = d/dt ∂L/∂q̇ − ∂L/∂q + ∂D/∂q̇ − Q), multiplied by Bᵀ lose the multipliers (BᵀAᵀ = 0):

    F(q, u, u̇) = Bᵀ E(q, B u, B u̇ + Ḃ u) = 0,

k equations in the independent speeds: Maggi's form of Lagrange's equations, the same equations as
Kane's with the dependent speeds eliminated. About a steady motion (the coordinates kept at their
``about`` values, one coordinate turning at its given rate, the dependent ones following) the deviations
obey M δü + D δu̇ + K δq_I = 0 with M = ∂F/∂u̇, D = ∂F/∂u, K = ∂F/∂q_I, the independent coordinates'
deviations the unknowns. The dependent coordinates must not appear in F (like a disc's contact point
(x, y)), and M, D, K must be the same all along the steady motion; else the case is refused.

Why it is over 400 lines: one derivation, Maggi's equations and their linearization about the steady motion.
"""

from __future__ import annotations

import cmath
import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis import support as su
from vibcalc.analysis.equilibria.search import Equilibrium, EquilibriumSearch
from vibcalc.analysis.linear.linearize import Linearization, PointMatrices
from vibcalc.analysis.modal.dependent import linearized_rows
from vibcalc.errors import PhysicsError
from vibcalc.lang.velocity import velocity_refusal
from vibcalc.mechanics import Mechanics
from vibcalc.runtime.deadline import Deadline

_SHIFTS = (0.0, 0.7310, -1.3172, 2.5429)  # positions along the steady motion where M, D, K are compared


@dataclass(frozen=True)
class ConstrainedMotion:
    """A steady motion under velocity constraints: the speeds chosen, B, the steady rates, M, D, K."""

    independent: tuple[str, ...]  # the coordinates whose rates are the independent speeds u
    dependent: tuple[str, ...]  # the coordinates whose rates follow from the constraints
    constraint_matrix: sp.Matrix  # A(q): A q̇ = 0 (plain symbols)
    speeds: sp.Matrix  # B(q): q̇ = B u (rows: every coordinate)
    rates: tuple[tuple[str, sp.Expr], ...]  # every coordinate's rate along the steady motion
    velocity_matrix: sp.Matrix  # D = ∂F/∂u at the steady motion (gyroscopic and nonholonomic terms)
    search: EquilibriumSearch  # the steady motion, as the one configuration analysed
    linearization: Linearization  # over ``independent``; tangent_basis maps to every coordinate
    maggi: MaggiEquations | None = None  # the nonlinear equations linearized (what a simulation integrates)
    numeric: Any = None  # the numeric linearization's NumericSteady (analysis.numeric_steady), if it was made so


def lossless(mech: Mechanics) -> bool:
    """Whether nothing in ``mech`` dissipates: no damper (D = 0) and no force that depends on a velocity. The
    rolling constraints do no work, so the symmetric part of the linearized velocity terms is not damping."""
    forces = [amplitude for amplitude, _, _ in mech.virtual_work]
    return mech.dissipation == 0 and not any(isinstance(f, sp.Basic) and f.has(sp.Derivative) for f in forces)


def _refuse(message: str, mech: Mechanics, hint: str = "") -> PhysicsError:
    return velocity_refusal(mech.problem, message, hint)


def _expr(e) -> sp.Basic:
    """A sympy object for a number the matrices hold (they are sympy already; a plain 0 is not)."""
    return e if isinstance(e, sp.Basic) else sp.Integer(e)


def _numbers(exprs, values: dict, extra: dict | None = None) -> dict:
    """The parameters' values, and fixed generic numbers for any other symbol."""
    point = dict(values)
    symbols: set = set()
    for e in exprs:
        symbols |= _expr(e).free_symbols
    for j, s in enumerate(sorted(symbols - set(point) - set(extra or {}), key=str)):
        point[s] = 0.8731 + 0.1379 * j
    return {**point, **(extra or {})}


def _value(expr, point: dict) -> complex:
    """The number at ``point``; infinite where it has none (a pole, 0/0), so that a check fails rather than
    passes on a NaN."""
    try:
        number = complex(sp.N(_expr(expr).xreplace(point)))
    except (TypeError, ValueError, ZeroDivisionError):
        return complex("inf")
    return number if cmath.isfinite(number) else complex("inf")


@dataclass(frozen=True)
class MaggiEquations:
    """Maggi's equations F(q, u, u̇) = Bᵀ E(q, B u, B u̇ + Ḃ u) = 0 in plain symbols (the module's docstring):
    what the linearization and the simulation of a velocity-constrained system both start from."""

    names: tuple[str, ...]  # every coordinate, in the file's order
    coordinates: tuple[sp.Symbol, ...]  # q, plain symbols, one per name
    independent: tuple[int, ...]  # indices of the coordinates whose rates are the independent speeds u
    dependent: tuple[int, ...]  # indices of the coordinates whose rates follow from the constraints
    speeds: tuple[sp.Symbol, ...]  # u (the independent coordinates' rates)
    accelerations: tuple[sp.Symbol, ...]  # u̇
    constraint_matrix: sp.Matrix  # A(q), r × n
    speed_matrix: sp.Matrix  # B(q), n × k: q̇ = B u
    acceleration_map: sp.Matrix  # q̈ = B u̇ + Ḃ u (every coordinate)
    equations: sp.Matrix  # F, k rows, linear in u̇
    cyclic: int  # the index of the coordinate that turns at the steady rate
    rate: sp.Expr  # its rate


def maggi_equations(mech: Mechanics, about: dict) -> MaggiEquations:
    """Maggi's equations of ``mech`` with the dependent speeds chosen regular at the motion studied (``about``
    and the steady rate); refused at the first velocity constraint's line where they cannot be formed."""
    problem = mech.problem
    if mech.reduction.implicit:
        raise _refuse(
            "velocity constraints together with implicit position constraints (with multipliers) have no "
            "symbolic equations in the independent speeds here",
            mech,
            hint="freq and sweep linearize such a steady motion in numbers (analysis.numeric_steady)",
        )
    if not problem.steady or problem.steady_rate is None:
        raise _refuse(
            "with velocity constraints vibcalc linearizes about a steady motion, given by a rate",
            mech,
            hint="name the coordinate that turns and its rate, e.g. steady phi' = Omega (and 'about' for the rest); "
            "an equilibrium at rest is a steady motion at rate 0",
        )
    names = [str(q.func.__name__) for q in mech.q]
    n = len(names)
    t = mech.t
    qs = [sp.Symbol(name, real=True) for name in names]
    vs = [sp.Symbol(f"_v_{name}", real=True) for name in names]
    accs = [sp.Symbol(f"_a_{name}", real=True) for name in names]
    plain = {}
    for q, v, a in zip(mech.q, vs, accs):
        plain[q.diff(t, 2)] = a
        plain[q.diff(t)] = v
    plain.update(dict(zip(mech.q, qs)))

    def to_plain(expr):
        return _expr(expr).xreplace(plain)

    rows = [to_plain(row) for row in mech.velocity_rows.rows]
    r = len(rows)
    A = sp.Matrix([[sp.expand(row).coeff(v) for v in vs] for row in rows])
    cyclic = problem.steady[0]
    if cyclic not in names:
        raise _refuse(f"'{cyclic}' is eliminated by a constraint, so it cannot turn steadily", mech)
    c = names.index(cyclic)
    rate = problem.steady_rate
    values = problem.values
    point = {qs[i]: about.get(names[i], sp.Integer(0)) for i in range(n)}
    # the dependent speeds: r columns of A regular at the motion, constant columns first, the last coordinates first
    numbers = _numbers([*A, rate], values, {k: float(sp.N(v.xreplace(values))) for k, v in point.items()})
    choice = None
    for constant_only in (True, False):
        for cols in itertools.combinations(reversed(range(n)), r):
            if c in cols:
                continue
            A_D = A.extract(list(range(r)), list(cols))
            if constant_only and any(A_D.has(x) for x in qs):
                continue
            size = abs(_value(A_D.det(), numbers)) if r else 1.0
            if 1e-9 < size < float("inf"):
                choice = sorted(cols)
                break
        if choice is not None:
            break
    if choice is None:
        raise _refuse(
            "the velocity constraints are not independent at the motion studied (no set of dependent speeds)",
            mech,
            hint="remove a constraint that the others imply",
        )
    independent = [i for i in range(n) if i not in choice]
    k = len(independent)
    A_D = A.extract(list(range(r)), choice)
    A_I = A.extract(list(range(r)), independent)
    B_D = -A_D.LUsolve(A_I) if r else sp.zeros(0, k)
    B = sp.zeros(n, k)
    for col, i in enumerate(independent):
        B[i, col] = 1
    for row, i in enumerate(choice):
        for col in range(k):
            B[i, col] = sp.cancel(B_D[row, col])
    u = sp.Matrix([vs[i] for i in independent])
    ud = sp.Matrix([accs[i] for i in independent])
    velocities = B * u
    rate_of_B = sp.zeros(n, k)
    for j in range(n):
        if B.has(qs[j]):
            rate_of_B += B.diff(qs[j]) * velocities[j]
    accelerations = B * ud + rate_of_B * u
    E = sp.Matrix([to_plain(eq.lhs - eq.rhs) for eq in mech.equations_for_numbers])
    if E.has(sp.Derivative) or any(e.has(t) for e in E):
        raise _refuse("the equations depend on time or hold derivatives vibcalc cannot linearize here", mech)
    speed_values = {vs[i]: velocities[i] for i in range(n)}
    speed_values.update({accs[i]: accelerations[i] for i in range(n)})
    F = B.T * E.xreplace(speed_values)
    return MaggiEquations(
        names=tuple(names),
        coordinates=tuple(qs),
        independent=tuple(independent),
        dependent=tuple(choice),
        speeds=tuple(u),
        accelerations=tuple(ud),
        constraint_matrix=A,
        speed_matrix=B,
        acceleration_map=accelerations,
        equations=F,
        cyclic=c,
        rate=rate,
    )


@dataclass(frozen=True)
class MaggiRates:
    """Maggi's equations as numbers, for an integration of the state y = (q, u): q̇ = B(q) u and
    u̇ = −M_F(q)⁻¹ f(q, u), M_F = ∂F/∂u̇ and f = F at u̇ = 0 (F is linear in u̇); in symbols
    (:func:`maggi_rates`) or in numbers (:func:`vibcalc.analysis.numeric_rates.numeric_rates`)."""

    names: tuple[str, ...]  # every coordinate, in the file's order
    independent: tuple[int, ...]  # indices of the coordinates whose rates are the independent speeds u
    cyclic: int  # the index of the coordinate that turns at the steady rate
    rate: sp.Expr  # its rate
    rates: Callable[[float, Any], Any]  # (t, y) → ẏ; raises PhysicsError where A_D or M_F is singular
    velocities: Callable[[Any, Any], Any]  # (q, u) → q̇ of every coordinate
    second_order: Callable[[float, Any], Any]  # (t, (q, q̇)) → (q̇, q̈): the state of every coordinate (verify's)
    residual: Callable[[Any, Any], Any]  # (q, q̇) → A(q) q̇, the velocity constraints' rows (0 on a motion)
    placed: Callable[[Any], Any] = lambda q: q  # q on the position constraints (implicit ones solved by Newton)
    fixed: tuple[int, ...] = ()  # indices of the coordinates ``placed`` solves for
    energy: Callable[[Any, Any], float] | None = None  # T + V in numbers (else the caller's jacobi_integral)
    how: str = "Maggi's equations (the dependent speeds solved from the velocity constraints at every step)"


def maggi_rates(maggi: MaggiEquations, mech: Mechanics) -> MaggiRates:
    """:class:`MaggiRates` of ``maggi`` with the parameters' values of ``mech``'s problem put in.

    The dependent speeds were chosen regular at the motion studied; along the integration the block A_D of
    the constraint matrix, or the mass matrix M_F, may turn singular (a sleigh's y' = tan θ x' at θ = π/2):
    then the rates refuse, at the first velocity constraint's line, rather than integrate through a pole."""
    import numpy as np

    values = mech.problem.values
    qs, u = list(maggi.coordinates), list(maggi.speeds)
    F = maggi.equations.xreplace(values)
    at_rest = {a: sp.Integer(0) for a in maggi.accelerations}
    mass = F.jacobian(list(maggi.accelerations)).xreplace(at_rest)
    force = F.xreplace(at_rest)
    A = maggi.constraint_matrix.xreplace(values)
    A_D = A.extract(list(range(A.rows)), list(maggi.dependent))
    B = maggi.speed_matrix.xreplace(values)
    modules = su.numeric_modules()
    mass_f = su.lambdify_numeric([qs], mass, modules=modules)
    force_f = su.lambdify_numeric([qs, u], force, modules=modules)
    B_f = su.lambdify_numeric([qs], B, modules=modules)
    A_f = su.lambdify_numeric([qs], A, modules=modules)
    pivot_f = su.lambdify_numeric([qs], A_D, modules=modules)
    qdd_f = su.lambdify_numeric(
        [qs, u, list(maggi.accelerations)], maggi.acceleration_map.xreplace(values), modules=modules
    )
    n, k = len(qs), len(u)
    dependent = ", ".join(f"{maggi.names[i]}'" for i in maggi.dependent)

    def singular(what: str, q) -> PhysicsError:
        where = ", ".join(f"{name} = {x:.6g}" for name, x in zip(maggi.names, q))
        return _refuse(
            f"the motion reaches {where}, where {what}, so the equations in these speeds end there",
            mech,
            hint="simulate a shorter time (--until), or start nearer the steady motion (--amplitude)",
        )

    def velocities(q, speeds):
        return np.asarray(B_f(q), dtype=float).reshape(n, k) @ np.asarray(speeds, dtype=float)

    def rates(time, y):
        q, speeds = y[:n], y[n:]
        if dependent:
            block = np.asarray(pivot_f(q), dtype=float).reshape(len(maggi.dependent), -1)
            if not np.all(np.isfinite(block)) or abs(np.linalg.det(block)) < 1e-9 * max(
                1.0, float(np.max(np.abs(block)))
            ) ** len(maggi.dependent):
                raise singular(f"the dependent speeds {dependent} cannot be solved for (A_D is singular)", q)
        M = np.asarray(mass_f(q), dtype=float).reshape(k, k)
        f = np.asarray(force_f(q, speeds), dtype=float).reshape(k)
        try:
            accelerations = np.linalg.solve(M, -f)
        except np.linalg.LinAlgError:
            raise singular("the mass matrix of the independent speeds is singular", q) from None
        return np.concatenate([velocities(q, speeds), accelerations])

    def residual(q, qdot):
        return np.asarray(A_f(q), dtype=float).reshape(A.rows, n) @ np.asarray(qdot, dtype=float)

    chosen = list(maggi.independent)

    def second_order(time, y):
        """q̇ = B(q) u with u the independent entries of y's rates, q̈ = B u̇ + Ḃ u."""
        q, speeds = y[:n], y[n:][chosen]
        rate = rates(time, np.concatenate([q, speeds]))
        qdd = np.asarray(qdd_f(q, speeds, rate[n:]), dtype=float).reshape(n)
        return np.concatenate([rate[:n], qdd])

    return MaggiRates(
        maggi.names, maggi.independent, maggi.cyclic, maggi.rate, rates, velocities, second_order, residual
    )


def constrained_motion(mech: Mechanics, about: dict, deadline: Deadline) -> ConstrainedMotion:
    """The steady motion of ``mech`` under its velocity constraints, linearized (the module's docstring; beside
    implicit position constraints :func:`vibcalc.analysis.numeric_motion.steady_constrained_motion` routes
    to the numeric linearization instead)."""
    problem = mech.problem
    maggi = maggi_equations(mech, about)
    names = list(maggi.names)
    n = len(names)
    qs = list(maggi.coordinates)
    independent = list(maggi.independent)
    choice = list(maggi.dependent)
    k = len(independent)
    u = sp.Matrix(maggi.speeds)
    ud = sp.Matrix(maggi.accelerations)
    A, B, F = maggi.constraint_matrix, maggi.speed_matrix, maggi.equations
    velocities = B * u
    c = maggi.cyclic
    cyclic = names[c]
    rate = maggi.rate
    values = problem.values
    point = {qs[i]: about.get(names[i], sp.Integer(0)) for i in range(n)}
    speed_of = dict(zip(independent, maggi.speeds))

    steady_u = {speed_of[i]: (rate if i == c else sp.Integer(0)) for i in independent}
    at_rest = {a: sp.Integer(0) for a in ud}
    M_full = F.jacobian(list(ud))
    D_full = F.jacobian(list(u))
    K_full = F.jacobian([qs[i] for i in independent])
    Kd_full = F.jacobian([qs[i] for i in choice]) if choice else sp.zeros(k, 0)
    rates = [velocities[i].xreplace(steady_u).xreplace(point) for i in range(n)]
    rate_numbers = _numbers([*rates], values, {})
    moving = [i for i in range(n) if abs(_value(rates[i], rate_numbers)) > 1e-12]

    def at(matrix: sp.Matrix, shift: float) -> sp.Matrix:
        where = {qs[i]: point[qs[i]] + shift * (1 + 0.37 * j) for j, i in enumerate(moving)} if shift else {}
        return matrix.xreplace(at_rest).xreplace(steady_u).xreplace({**point, **where})

    generic = _numbers([*M_full, *D_full, *K_full, *Kd_full, *F, rate], values, {})
    base = [at(X, 0.0) for X in (F, M_full, D_full, K_full, Kd_full)]
    scale = max([1.0] + [abs(_value(e, generic)) for X in base[1:4] for e in X])
    for shift in _SHIFTS:
        now = [at(X, shift) for X in (F, M_full, D_full, K_full, Kd_full)]
        residual = max([0.0] + [abs(_value(e, generic)) for e in now[0]])
        if residual > 1e-8 * scale:
            where_text = ", ".join(f"{names[i]} = {sp.sstr(point[qs[i]])}" for i in range(n) if names[i] in about)
            raise _refuse(
                f"no steady motion at {where_text or 'the configuration studied'} with {cyclic}' = {sp.sstr(rate)}: "
                "the equations of motion are not balanced there",
                mech,
                hint=(
                    f"only {cyclic}' is given a rate, the other independent speeds are at rest: a steady motion "
                    "that needs two rates, such as a disc's steady turn at a lean (heading and spin rates both "
                    "prescribed), is not supported; give 'about' values of a steady motion at that one rate (a "
                    "disc rolling upright: lean 0)"
                ),
            )
        if any(abs(_value(e, generic)) > 1e-8 * scale for e in now[4]):
            raise _refuse(
                "a coordinate whose rate the velocity constraints fix appears in the equations of motion, so the "
                "linearized system in the independent coordinates is not closed",
                mech,
                hint="describe the motion with coordinates the equations do not depend on (a disc's contact point)",
            )
        for X, Y in zip(base[1:4], now[1:4]):
            if any(abs(_value(a - b, generic)) > 1e-8 * scale for a, b in zip(X, Y)):
                raise _refuse(
                    "the linearized coefficients change along the steady motion (a turning coordinate appears in "
                    "the equations), so there are no constant M, D, K to find eigenvalues of",
                    mech,
                )

    def tidy(matrix: sp.Matrix) -> sp.Matrix:
        return matrix.applyfunc(lambda e: su.simplified(sp.expand(e), deadline, su.simplify_trig))

    M, D, K = (tidy(X) for X in base[1:4])
    symmetric_D = tidy((D + D.T) / 2)
    G = tidy((D - D.T) / 2)
    K_V = tidy((K + K.T) / 2)
    K_Q = tidy(K - K_V)
    basis = sp.zeros(n, k)
    for col, i in enumerate(independent):
        basis[i, col] = 1
    linearization = Linearization(
        coordinates=tuple(names[i] for i in independent),
        mass_matrix=M,
        damping_matrix=symmetric_D,
        gyroscopic_matrix=G,
        stiffness_matrix=K,
        potential_stiffness=K_V,
        circulatory=K_Q,
        tangent_basis=basis,
        with_multipliers=False,
        undetermined=tuple(i for i in range(n) if i not in independent),
        kinematics=linearized_rows(A, rates, qs, point),
        lossless=lossless(mech),
    )
    shown = {qs[i]: point[qs[i]] for i in independent if i not in moving}
    steady = Equilibrium(
        values=shown,
        stability="unknown",
        numeric={
            str(q): float(sp.N(v.xreplace(values))) for q, v in shown.items() if not v.xreplace(values).free_symbols
        },
        chosen=True,
        how="steady",
    )
    search = EquilibriumSearch(equilibria=(steady,), matrices=PointMatrices(None, M, K_V, K_Q, K), deflections=())
    return ConstrainedMotion(
        independent=tuple(names[i] for i in independent),
        dependent=tuple(names[i] for i in choice),
        constraint_matrix=A,
        speeds=B,
        rates=tuple((names[i], su.simplified(sp.expand(rates[i]), deadline)) for i in range(n)),
        velocity_matrix=D,
        search=search,
        linearization=linearization,
        maggi=maggi,
    )
