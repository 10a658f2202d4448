"""A steady motion under velocity constraints beside implicit position constraints, linearized with
numbers put in early (a bicycle: its rolling wheels' rows and the front contact that fixes the pitch).

The route is the system's alone (:func:`numeric_route`): velocity constraints together with position
constraints that stay implicit. No symbolic T is formed. The recipe, all in numbers:

1. the position constraints Φ(q) = 0 fix some coordinates (the dependent ones, largest |∂Φ/∂q| first):
   solved by Newton from the ``about`` values, the others kept there: the reference q₀;
2. every body's v_G = ṙ_G and ω, V, the rows A(q) q̇ and Φ are evaluated as second-order jets (value,
   gradient, Hessian in (q, q̇): :mod:`vibcalc.analysis.jets`) at q₀ and the steady rates q̇*; L's jet
   is assembled from them (½ m v·v + ½ ωᵀIω − V);
3. the rows' dependent speeds are chosen among the coordinates V does not depend on first (a rolling
   wheel's position on the plane, heading and spin; the lean and steer stay independent), the last
   coordinates first, each raising the rank of the rows' block; the steady rates are the given rate's
   coordinate turning, the other independent speeds at rest, the dependent ones from [Φ_q; A] q̇ = 0;
4. with L independent of the coordinates that move, the linearized equations are M δq̈ + G δq̇ + K δq =
   Φ_qᵀ δμ + Aᵀ δλ with M = ∂²L/∂q̇², G = (∂²L/∂q∂q̇)ᵀ − ∂²L/∂q∂q̇, K = −∂²L/∂q² − μ ∂²Φ/∂q² −
   ∂(Aᵀλ)/∂q; the constraint forces (μ, λ) solve [Φ_q; A]ᵀ(μ, λ) = −∂L/∂q, whose residual must be 0
   (else it is no steady motion, refused);
5. Φ_q δq = 0 gives δq = T δz, the rows A T δż + ∂(A q̇*)/∂q T δz = 0 give δż = B̃ δu + W̃ δz; (T B̃)ᵀ
   removes the multipliers: M_u δü + D δu̇ + K_u δz_u = 0 in the independent coordinates, where the
   dependent ones must not appear.

The result is quadratic in the steady rate ρ (L is quadratic in the rates): M constant, D = D₀ + ρ D₁,
K = K₀ + ρ K₁ + ρ² K₂, fitted from ρ = 0, ±ρ₀ and checked at ρ₀ with the moving coordinates shifted (the
coefficients must be the same all along the motion), so that ``sweep`` can vary the rate.

Why it is over 400 lines: it is one recipe, the five steps above, with the helpers only it uses (the
tangent T, the speeds B̃, the matrices at one rate); parted, the jets' evaluation would leave the checks
that guard it (a steady motion's residual, the constraints' rank, the coefficients along the motion).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.errors import PhysicsError
from vibcalc.mechanics import Mechanics

_TAKEN = (m.Mass, m.Body, m.RigidBody, m.Rotor, m.Gravity, m.Spring, m.Torsion, m.Cable)
_SHIFT = 0.7310  # where along the motion the coefficients are compared (times 1 + 0.37 j per coordinate)
_GENERIC = 0.8731  # rates at which L's dependence on each coordinate is looked for (plus 0.1379 j)


def numeric_route(mech: Mechanics) -> bool:
    """Whether ``mech``'s steady motion is linearized here: velocity constraints beside implicit position
    constraints (a rule of the system alone)."""
    return bool(mech.problem.velocity_constraints) and bool(mech.reduction.implicit)


@dataclass(frozen=True)
class NumericSteady:
    """What the numeric linearization found, for the working: the reference, the speeds chosen, the
    constraint forces and the full and reduced matrices at the rate studied."""

    names: tuple[str, ...]  # every coordinate
    reference: tuple[float, ...]  # q₀, the position constraints solved
    newton: tuple[float, ...]  # max |Φ| before each Newton step and after the last
    by_position: tuple[str, ...]  # the coordinates Φ makes dependent
    dependent: tuple[str, ...]  # the speeds the rows make dependent
    independent: tuple[str, ...]  # u
    ignorable: tuple[str, ...]  # the coordinates L does not depend on
    unloaded: tuple[str, ...]  # the coordinates V does not depend on (preferred as the rows' dependent speeds)
    unit_rates: tuple[float, ...]  # q̇* per unit of the steady rate
    rate: sp.Expr  # the steady rate ρ (numbers put in; a swept parameter stays)
    rate_value: float  # ρ₀, where the fit is centred and checked
    forces: tuple[float, ...]  # (μ, λ) at ρ₀
    residual: float  # |[Φ_q; A]ᵀ(μ, λ) + ∂L/∂q| at ρ₀ (0 on a steady motion)
    full: tuple[Any, Any, Any]  # M, G, K in every coordinate at ρ₀ (numpy)
    position_rows: Any  # Φ_q at q₀
    rows: Any  # A at q₀
    speeds: Any  # B = T B̃ at q₀: q̇ = B u (every coordinate's rate per independent speed)
    coefficients: tuple[Any, ...]  # M, D₀, D₁, D₂, K₀, K₁, K₂ (numpy; D₂ is 0)
    rate_rows: Any = None  # ∂(A q̇*)/∂q at q₀ per unit of the steady rate (A q̇ is linear in q̇)


def _refuse(mech: Mechanics, message: str, span: Any = None, hint: str = "") -> PhysicsError:
    from vibcalc.lang.velocity import velocity_refusal

    return velocity_refusal(mech.problem, message, hint, span)


class NumericSystem:
    """The expressions evaluated at each point: each part of T (``translations``: weight and velocity,
    ``rotations``: I_G and ω in the body's axes), V, the rows and their lines, Φ and its lines; refused with
    the line of an element the numeric route does not take."""

    def __init__(self, mech: Mechanics, values: dict):
        problem = mech.problem
        for element in problem.elements:
            if not isinstance(element, _TAKEN) and not (
                isinstance(element, m.EnergyTerm) and element.kind == "potential"
            ):
                raise _refuse(
                    mech,
                    "the numeric linearization (velocity constraints beside an implicit position constraint) "
                    f"takes masses, bodies, gravity and springs; not '{element.text}' yet",
                    element.span,
                )
        if problem.members:
            raise _refuse(
                mech, "a continuous member beside velocity constraints is not supported", problem.members[0].span
            )
        self.mech, self.values = mech, values
        t = mech.t
        self.q = list(mech.q)
        self.names = [str(q.func.__name__) for q in self.q]
        from vibcalc.lang.derivative import time_derivative  # sympy's diff, the same tree (its docstring)

        self.translations = [(p.weight, [time_derivative(c, t) for c in p.components]) for p in mech.inertial_parts]
        self.rotations = [
            (body.inertia, [mech.substitute(w) for w in rotations.angular_velocity(body.frame, t)])
            for body in problem.elements_of(m.RigidBody)
        ]
        self.potential = mech.potential_energy
        self.rows = [mech.substitute(row) for c in problem.velocity_constraints for row in c.rows]
        self.row_spans = [c.span for c in problem.velocity_constraints for _ in c.rows]
        self.positions = [g for g, _ in mech.reduction.implicit]
        self.position_spans = [c.span for _, c in mech.reduction.implicit]

    def point(self, q0, rates):
        from vibcalc.analysis.jets import JetPoint

        return JetPoint(self.q, q0, rates, self.values)

    def lagrangian(self, point):
        """L's jet: ½ m v·v + ½ ωᵀIω − V."""
        total = point.constant(0.0)
        for weight, velocity in self.translations:
            w = point.jet(weight).value
            for c in velocity:
                jet = point.jet(c)
                total = total + jet.times(jet).scaled(w / 2)
        for inertia, omega in self.rotations:
            jets = [point.jet(w) for w in omega]
            for a in range(3):
                for b in range(3):
                    if inertia[a][b] != 0:
                        total = total + jets[a].times(jets[b]).scaled(point.jet(inertia[a][b]).value / 2)
        return total - point.jet(self.potential)


def _jets(system: NumericSystem, point, what: str, spans: list, exprs: list) -> list:
    from vibcalc.analysis.jets import NotNumeric

    out = []
    for expr, span in zip(exprs, spans):
        try:
            out.append(point.jet(expr))
        except NotNumeric as why:
            raise _refuse(system.mech, f"the {what} cannot be evaluated in numbers: {why}", span) from None
    return out


def _choose(matrix, order: list[int], count: int) -> list[int]:
    """``count`` columns of ``matrix`` taken in ``order`` while each raises the rank (the largest first)."""
    import numpy as np

    chosen: list[int] = []
    scale = max(1.0, float(np.max(np.abs(matrix)))) if matrix.size else 1.0
    for j in order:
        trial = matrix[:, [*chosen, j]]
        if np.linalg.svd(trial, compute_uv=False)[-1] > 1e-9 * scale:
            chosen.append(j)
        if len(chosen) == count:
            break
    return chosen


def numeric_steady(mech: Mechanics, about: dict, swept: bool = False) -> NumericSteady:
    """The steady motion of ``mech`` linearized in numbers (the module's docstring); refused with the line
    where it cannot be trusted. ``swept``: the rate's parameters may have no value (a sweep's)."""
    import numpy as np

    problem = mech.problem
    values = problem.values
    try:
        system = NumericSystem(mech, values)
    except RecursionError:  # pragma: no cover - a tree deeper than Python's stack
        raise _refuse(mech, "the expressions are too deep to evaluate in numbers") from None
    names, n = system.names, len(system.names)
    if not problem.steady or problem.steady_rate is None:
        raise _refuse(
            mech,
            "with velocity constraints vibcalc linearizes about a steady motion, given by a rate",
            hint="name the coordinate that turns and its rate, e.g. steady thR' = v/rR",
        )
    steady_span = problem.steady_span
    cyclic = problem.steady[0]
    if cyclic not in names:
        raise _refuse(mech, f"'{cyclic}' is eliminated by a constraint, so it cannot turn steadily", steady_span)
    c = names.index(cyclic)
    rate = problem.steady_rate.xreplace(values)
    if rate.free_symbols and not swept:
        raise _refuse(mech, f"the steady rate {sp.sstr(rate)} has no value", steady_span)
    rate0 = 1.0 if rate.free_symbols else float(sp.N(rate))
    rate0 = rate0 if abs(rate0) > 1e-9 else 1.0
    # 1. the reference: the about values, the position constraints solved by Newton for their dependent ones
    q0 = np.zeros(n)
    for i, name in enumerate(names):
        if name in about:
            q0[i] = float(sp.N(sp.Add(about[name]).xreplace(values)))  # a parsed number
    m_count = len(system.positions)
    still = [0.0] * n
    phi = _jets(system, system.point(q0, still), "position constraint", system.position_spans, system.positions)
    Phi_q = np.array([j.gradient[:n] for j in phi])
    by_position = _choose(Phi_q, [j for j in reversed(range(n)) if j != c], m_count)
    if len(by_position) < m_count:
        raise _refuse(
            mech,
            "the position constraints do not fix independent coordinates at the reference",
            system.position_spans[0],
        )
    newton = [max(abs(j.value) for j in phi)]
    for _ in range(50):
        if newton[-1] < 1e-14 * max(1.0, float(np.max(np.abs(q0)))):
            break
        step = np.linalg.solve(Phi_q[:, by_position], -np.array([j.value for j in phi]))
        q0[by_position] += step
        phi = _jets(system, system.point(q0, still), "position constraint", system.position_spans, system.positions)
        Phi_q = np.array([j.gradient[:n] for j in phi])
        newton.append(max(abs(j.value) for j in phi))
    else:
        raise _refuse(
            mech,
            "Newton's method does not solve the position constraints near the 'about' values",
            system.position_spans[0],
            hint="give 'about' values nearer a configuration that meets them",
        )
    # 2.-3. the speeds: L's coordinates at generic rates, the rows' dependent speeds among those it lacks
    generic = system.point(q0, [_GENERIC + 0.1379 * j for j in range(n)])
    L = _lagrangian(system, generic)
    scale = max(1.0, float(np.max(np.abs(L.hessian))))
    ignorable = [
        j for j in range(n) if np.max(np.abs(L.hessian[j])) <= 1e-12 * scale and abs(L.gradient[j]) <= 1e-12 * scale
    ]
    rows = _jets(system, system.point(q0, still), "velocity constraint", system.row_spans, system.rows)
    A = np.array([j.gradient[n:] for j in rows]).reshape(len(rows), n)
    kept = [j for j in range(n) if j not in by_position]
    T = _tangent(Phi_q, by_position, kept, n)
    At = A @ T
    V = generic.jet(system.potential)
    level = max(1.0, float(np.max(np.abs(V.hessian))))
    unloaded = [
        j for j in range(n) if np.max(np.abs(V.hessian[j])) <= 1e-12 * level and abs(V.gradient[j]) <= 1e-12 * level
    ]
    order = [k for k in reversed(range(len(kept))) if kept[k] in unloaded] + [
        k for k in reversed(range(len(kept))) if kept[k] not in unloaded
    ]
    bound = _choose(At, [k for k in order if kept[k] != c], len(rows))
    if len(bound) < len(rows):
        raise _refuse(
            mech,
            "the velocity constraints are not independent at the motion studied (no set of dependent speeds)",
            hint="remove a constraint that the others imply",
        )
    free = [k for k in range(len(kept)) if k not in bound]
    Bt = _speeds(At, bound, free)
    unit = T @ Bt[:, free.index(kept.index(c))]
    moving = [j for j in range(n) if abs(unit[j]) > 1e-12 * float(np.max(np.abs(unit)))]
    if any(j not in ignorable for j in moving):
        turning = ", ".join(names[j] for j in moving if j not in ignorable)
        raise _refuse(
            mech,
            f"the Lagrangian depends on {turning}, which turns in the steady motion, so its "
            "linearized coefficients change along it",
            steady_span,
        )
    context = (system, T, kept, bound, free, unit, moving, by_position)

    def evaluate(rho: float, shift: float):
        return _linear_at(context, q0, rho, shift, mech, steady_span)

    base = evaluate(rate0, 0.0)
    fits = [evaluate(0.0, 0.0), base, evaluate(-rate0, 0.0)]
    coefficients = []
    for which in range(3):
        f0, f1, fm = (f[which] for f in fits)
        coefficients.append((f0, (f1 - fm) / (2 * rate0), ((f1 + fm) / 2 - f0) / rate0**2))
    check = evaluate(1.3 * rate0, _SHIFT)
    for which, (a0, a1, a2) in enumerate(coefficients):
        predicted = a0 + a1 * 1.3 * rate0 + a2 * (1.3 * rate0) ** 2
        size = max(1.0, float(np.max(np.abs(base[which]))))
        if float(np.max(np.abs(predicted - check[which]))) > 1e-8 * size:
            raise _refuse(
                mech,
                "the linearized coefficients change along the steady motion (or with the rate "
                "other than quadratically), so there are no constant M, D, K",
                steady_span,
            )
    M = coefficients[0][0]
    if np.linalg.cond(M) > 1e12:
        raise _refuse(
            mech, "the mass matrix of the independent speeds is singular (a coordinate without inertia)", steady_span
        )
    moving_rows = _jets(system, system.point(q0, unit), "velocity constraint", system.row_spans, system.rows)
    return NumericSteady(
        names=tuple(names),
        reference=tuple(float(x) for x in q0),
        newton=tuple(newton),
        by_position=tuple(names[j] for j in by_position),
        dependent=tuple(names[kept[k]] for k in bound),
        independent=tuple(names[kept[k]] for k in free),
        ignorable=tuple(names[j] for j in ignorable),
        unloaded=tuple(names[j] for j in unloaded),
        unit_rates=tuple(float(x) for x in unit),
        rate=rate,
        rate_value=rate0,
        forces=tuple(base[3]),
        residual=base[4],
        full=base[5],
        position_rows=Phi_q,
        rows=A,
        speeds=T @ Bt,
        coefficients=(M, *coefficients[1], *coefficients[2]),
        rate_rows=np.array([j.gradient[:n] for j in moving_rows]),
    )


def _lagrangian(system: NumericSystem, point):
    from vibcalc.analysis.jets import NotNumeric

    try:
        return system.lagrangian(point)
    except NotNumeric as why:
        raise _refuse(system.mech, f"the energies cannot be evaluated in numbers: {why}") from None


def _tangent(Phi_q, by_position: list[int], kept: list[int], n: int):
    """T: δq = T δz, with Φ_q T = 0 (the dependent coordinates' rows −Φ_D⁻¹Φ_z)."""
    import numpy as np

    T = np.zeros((n, len(kept)))
    for k, i in enumerate(kept):
        T[i, k] = 1.0
    if by_position:
        T[by_position, :] = -np.linalg.solve(Phi_q[:, by_position], Phi_q[:, kept])
    return T


def _speeds(At, bound: list[int], free: list[int]):
    """B̃: δż = B̃ δu (rows: the z coordinates), the bound rows −A_b⁻¹A_f."""
    import numpy as np

    Bt = np.zeros((At.shape[1], len(free)))
    for k, j in enumerate(free):
        Bt[j, k] = 1.0
    if bound:
        Bt[bound, :] = -np.linalg.solve(At[:, bound], At[:, free])
    return Bt


def _linear_at(context: tuple, q0, rho: float, shift: float, mech: Mechanics, steady_span: Any) -> tuple:
    """(M_u, D, K_u, forces, residual, (M, G, K)) at rate ``rho``, the moving coordinates shifted."""
    import numpy as np

    system, T, kept, bound, free, unit, moving, by_position = context
    n = len(system.names)
    q = np.array(q0, dtype=float)
    for j, i in enumerate(moving):
        q[i] += shift * (1 + 0.37 * j)
    point = system.point(q, rho * unit)
    L = _lagrangian(system, point)
    rows = _jets(system, point, "velocity constraint", system.row_spans, system.rows)
    phi = _jets(system, point, "position constraint", system.position_spans, system.positions)
    A = np.array([j.gradient[n:] for j in rows]).reshape(len(rows), n)
    A_rates = np.array([j.gradient[:n] for j in rows]).reshape(len(rows), n)
    Phi_q = np.array([j.gradient[:n] for j in phi]).reshape(len(phi), n)
    H = L.hessian
    Hvv, Hqv, Hqq, Lq = H[n:, n:], H[:n, n:], H[:n, :n], L.gradient[:n]
    N = np.vstack([Phi_q, A])
    forces, *_ = np.linalg.lstsq(N.T, -Lq, rcond=None)
    residual = float(np.linalg.norm(N.T @ forces + Lq))
    slack = max([abs(j.value) for j in rows] + [abs(j.value) for j in phi] + [0.0])
    if residual > 1e-8 * max(1.0, float(np.linalg.norm(Lq))) or slack > 1e-10 * max(1.0, abs(rho)):
        where = ", ".join(
            f"{name} = {x:.6g}" for name, x in zip(system.names, q) if abs(x) > 0 or name in mech.problem.about
        )
        raise _refuse(
            mech,
            f"no steady motion at {where or 'the reference'} with rate {rho:.6g}: the equations "
            f"of motion are not balanced there (residual {residual:.3g})",
            steady_span,
            hint="give the 'about' values of a steady motion at that rate (a bicycle: upright, straight)",
        )
    mu, lam = forces[: len(phi)], forces[len(phi) :]
    K = -Hqq.copy()
    for k, jet in enumerate(phi):
        K -= mu[k] * jet.hessian[:n, :n]
    for k, jet in enumerate(rows):
        K -= lam[k] * jet.hessian[:n, n:].T  # ∂(A_k i)/∂q_l λ_k at (i, l)
    M, G = Hvv, Hqv.T - Hqv
    Tn = _tangent(Phi_q, by_position, kept, n)
    At, Ht = A @ Tn, A_rates @ Tn
    Bt = _speeds(At, bound, free)
    Wt = np.zeros((len(kept), len(kept)))
    if bound:
        Wt[bound, :] = -np.linalg.solve(At[:, bound], Ht)
    TB = Tn @ Bt
    Mr, Cr, Kr = TB.T @ M @ Tn, TB.T @ G @ Tn, TB.T @ K @ Tn
    Ml, Dl, Kz = Mr @ Bt, (Mr @ Wt + Cr) @ Bt, (Mr @ Wt + Cr) @ Wt + Kr
    if bound and float(np.max(np.abs(Kz[:, bound]))) > 1e-9 * max(1.0, float(np.max(np.abs(Kz)))):
        raise _refuse(
            mech,
            "a coordinate whose rate the velocity constraints fix appears in the linearized "
            "equations, so the system in the independent coordinates is not closed",
            steady_span,
        )
    return Ml, Dl, Kz[:, free], forces, residual, (M, G, K)
