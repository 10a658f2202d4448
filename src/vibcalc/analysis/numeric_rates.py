"""Maggi's (Kane's) equations in numbers: the nonlinear motion of a steady motion that was linearized in
numbers (:mod:`vibcalc.analysis.numeric_steady`: velocity constraints beside an implicit position
constraint, the benchmark bicycle), for ``simulate`` and ``verify``. No symbolic T is formed.

The route is the same rule of the system alone (:func:`~vibcalc.analysis.numeric_steady.numeric_route`).
The state is every coordinate q and the independent speeds u; at each evaluation:

1. the position constraints Φ(q) = 0 are solved by Newton for the coordinates they make dependent (the
   bicycle's pitch), from the state's own value, the others as they are: the contact holds to rounding at
   every evaluation, so nothing drifts and no stabilisation constant is chosen (the dependent coordinate is a
   function of the others; its derivative form Φ_q q̇ = 0 alone would let Φ drift, and a projection after the
   steps would change the states the integrator's error control saw);
2. N(q) = [Φ_q; A(q)], the rows of Φ̇ = 0 and of the velocity constraints: q̇ = B(q) u with the dependent speeds
   of the linearization, B's dependent rows −N_D⁻¹N_I;
3. the velocities are linear in q̇: a mass's v = J(q) q̇ (J = ∂r/∂q), a body's ω = W(q) q̇ in its axes, the rows
   N(q) q̇; their rates along the motion J̇ q̇ = Σₗ ∂J/∂qₗ q̇ₗ q̇, Ẇ q̇, Ṅ q̇ come from one evaluation at the
   complex point q + i h q̇ (Im/h is the derivative along q̇, exact to rounding: no difference is taken);
   the expressions are compiled once (their coefficients by sympy's rules, then lambdify);
4. Kane's equations Bᵀ(M q̈ + h) = 0, M = Σ m JᵀJ + WᵀI W, h = Σ m Jᵀ J̇q̇ + Wᵀ(I Ẇq̇ + ω × Iω) + ∇V, with
   q̈ = B u̇ + w, N_D w_D = −Ṅq̇: u̇ = −(BᵀMB)⁻¹Bᵀ(M w + h).

T + V (T is quadratic in the rates: nothing moves with t) is the energy the simulation must keep.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.analysis.nonholonomic import MaggiRates
from vibcalc.analysis.numeric_steady import NumericSteady, NumericSystem
from vibcalc.errors import PhysicsError
from vibcalc.mechanics import Mechanics

_STEP = 1e-20  # the complex step h (its error is of order h², far below rounding)
_NEWTON = 12  # Newton steps allowed for the position constraints at one evaluation
_ANALYTIC = (sp.sin, sp.cos, sp.tan, sp.exp, sp.log)  # functions the complex step differentiates


def _refuse(mech: Mechanics, message: str, span: Any = None, hint: str = "") -> PhysicsError:
    span = span or mech.problem.velocity_constraints[0].span
    return PhysicsError(message, span, hint=hint, source=mech.problem.source)


def _compiled(mech: Mechanics, system: NumericSystem) -> tuple:
    """The compiled expressions: (position(q) → Φ, Φ_q, A), (motion(q) → J's, W's, N, ∇V, V) and the parts'
    weights and inertias in numbers."""
    from vibcalc.analysis import support as su
    from vibcalc.mechanics.derivatives import derivative

    values = mech.problem.values
    t = mech.t
    n = len(system.q)
    qs = [sp.Symbol(f"_q{j}") for j in range(n)]  # no assumptions: sqrt(cos²) stays analytic, not |cos|
    vs = [sp.Symbol(f"_v{j}") for j in range(n)]
    rates = {sp.Derivative(q, t): v for q, v in zip(system.q, vs)}
    places = dict(zip(system.q, qs))

    def plain(expr: Any, span: Any, what: str) -> Any:
        out = sp.Add(expr).xreplace(rates).xreplace(places).xreplace(values)
        stray = out.free_symbols - set(qs) - set(vs)
        if stray:
            raise _refuse(mech, f"the {what} holds {', '.join(sorted(map(str, stray)))} without a value", span)
        for f in out.atoms(sp.Function):
            if not isinstance(f, _ANALYTIC):
                raise _refuse(mech, f"the {what} holds {sp.sstr(f)}, which the simulation does not differentiate", span)
        if out.has(sp.Derivative):
            raise _refuse(mech, f"the {what} holds a derivative the simulation does not evaluate", span)
        return out

    def number(expr: Any, span: Any, what: str) -> float:
        value = plain(expr, span, what)
        if value.free_symbols:
            raise _refuse(mech, f"the {what} depends on the coordinates", span)
        return float(value)

    memos: dict = {s: {} for s in (*qs, *vs)}

    def gradient(expr: Any, by: list) -> list:
        return [derivative(expr, s, memos[s]) for s in by]

    def coefficients(expr: Any, span: Any, what: str) -> list:
        """The row of q̇'s coefficients of an expression linear in the rates (refused otherwise)."""
        row = gradient(expr, vs)
        if any(set(vs) & c.free_symbols for c in row) or expr.xreplace(dict.fromkeys(vs, 0)) != 0:
            raise _refuse(mech, f"the {what} is not linear in the rates (A(q) q̇ = 0)", span)
        return row

    weights, jacobians = [], []
    for part in mech.inertial_parts:
        span = getattr(part.element, "span", None)
        weights.append(number(part.weight, span, "mass"))
        jacobians.append([gradient(plain(c, span, "position"), qs) for c in part.components])
    inertias, omegas = [], []
    for inertia, omega in system.rotations:
        inertias.append([[number(i, None, "inertia") for i in row] for row in inertia])
        omegas.append([coefficients(plain(w, None, "angular velocity"), None, "angular velocity") for w in omega])
    phis = [plain(g, span, "position constraint") for g, span in zip(system.positions, system.position_spans)]
    phi_q = [gradient(g, qs) for g in phis]
    rows = [
        coefficients(plain(r, span, "velocity constraint"), span, "velocity constraint")
        for r, span in zip(system.rows, system.row_spans)
    ]
    V = plain(system.potential, None, "potential energy")
    flat_j = [e for J in jacobians for row in J for e in row]
    flat_w = [e for W in omegas for row in W for e in row]
    flat_n = [e for row in (*phi_q, *rows) for e in row]
    modules = [{"sqrt": _csqrt()}, "cmath"]
    position = su.lambdify_numeric([qs], [*phis, *flat_n], modules=modules, cse=True)
    motion = su.lambdify_numeric([qs], [*flat_j, *flat_w, *flat_n, *gradient(V, qs), V], modules=modules, cse=True)
    shapes = ([len(J) for J in jacobians], len(omegas), len(phis), len(rows))
    return position, motion, weights, inertias, shapes


def _csqrt():
    import cmath

    return cmath.sqrt


def numeric_rates(mech: Mechanics, found: NumericSteady) -> MaggiRates:
    """:class:`~vibcalc.analysis.nonholonomic.MaggiRates` of the steady motion ``found`` linearized in numbers
    (the module's docstring): the same speeds, the position constraints kept by Newton at each evaluation."""
    import numpy as np

    problem = mech.problem
    system = NumericSystem(mech, problem.values)
    position, motion, weights, inertias, (dims, bodies, m_count, r_count) = _compiled(mech, system)
    names = list(found.names)
    n = len(names)
    placed_by = [names.index(x) for x in found.by_position]
    dependent = placed_by + [names.index(x) for x in found.dependent]
    independent = [names.index(x) for x in found.independent]
    k, c = len(independent), len(dependent)
    rows = m_count + r_count
    I_b = [np.array(i, dtype=float) for i in inertias]
    w_parts = np.array(weights)
    contact = mech.reduction.implicit[0][1].span if mech.reduction.implicit else None

    def where(q) -> str:
        return ", ".join(f"{name} = {x:.6g}" for name, x in zip(names, q))

    def evaluated(function, point):
        try:
            out = np.asarray(function(list(point)), dtype=complex)
        except (ZeroDivisionError, ValueError, OverflowError):
            out = np.full(1, np.nan, dtype=complex)
        if not np.all(np.isfinite(out)):
            raise _refuse(
                mech,
                f"the motion reaches {where(point.real)}, where the equations have no value (a division by "
                "zero: a wheel lying flat, a singular position), so the simulation ends there",
                hint="simulate a shorter time (--until), or start nearer the steady motion (--amplitude)",
            )
        return out

    def frame(q):
        out = np.real(evaluated(position, q.astype(complex)))
        return out[:m_count], out[m_count:].reshape(rows, n)

    def placed(q):
        """q with the position constraints solved for their dependent coordinates (Newton from q's values)."""
        q = np.array(q, dtype=float)
        size = 2.5e-14 * max(1.0, float(np.max(np.abs(q))))
        for _ in range(_NEWTON):
            phi, N = frame(q)
            if not m_count or float(np.max(np.abs(phi))) <= size:
                return q, N
            try:
                q[placed_by] -= np.linalg.solve(N[:m_count, placed_by], phi)
            except np.linalg.LinAlgError:
                break
            if not np.all(np.isfinite(q)):
                break
        raise _refuse(
            mech,
            f"the motion reaches {where(q)}, where Newton's method does not solve the position constraint for "
            f"{', '.join(found.by_position)}, so the simulation ends there",
            contact,
            hint="simulate a shorter time (--until), or start nearer the steady motion (--amplitude)",
        )

    def speeds(q, N):
        block = N[:, dependent]
        if not np.all(np.isfinite(block)) or np.linalg.cond(block) > 1e12:
            raise _refuse(
                mech,
                f"the motion reaches {where(q)}, where the dependent speeds cannot be solved for from the "
                "constraints, so the equations in these speeds end there",
                hint="simulate a shorter time (--until), or start nearer the steady motion (--amplitude)",
            )
        B = np.zeros((n, k))
        B[independent, range(k)] = 1.0
        B[dependent, :] = -np.linalg.solve(block, N[:, independent])
        return B, block

    def parts(q, qdot):
        """(J's, W's, N, ∇V, V) at q and their rates along q̇ (the imaginary parts over h)."""
        out = evaluated(motion, q + 1j * _STEP * qdot)
        return out.real, out.imag / _STEP

    def unpack(values):
        at, J, W = 0, [], []
        for d in dims:
            J.append(values[at : at + d * n].reshape(d, n))
            at += d * n
        for _ in range(bodies):
            W.append(values[at : at + 3 * n].reshape(3, n))
            at += 3 * n
        N = values[at : at + rows * n].reshape(rows, n)
        at += rows * n
        return J, W, N, values[at : at + n], float(values[at + n])

    def accelerations(q, u):
        """(q̇, u̇, q̈) at the placed q."""
        q, N = placed(q)
        B, block = speeds(q, N)
        qdot = B @ u
        value, rate = parts(q, qdot)
        J, W, _, dV, _ = unpack(value)
        dJ, dW, dN, _, _ = unpack(rate)
        M = np.zeros((n, n))
        h = dV.copy()
        for w, Jp, dJp in zip(w_parts, J, dJ):
            M += w * Jp.T @ Jp
            h += w * Jp.T @ (dJp @ qdot)
        for inertia, Wb, dWb in zip(I_b, W, dW):
            omega = Wb @ qdot
            M += Wb.T @ inertia @ Wb
            h += Wb.T @ (inertia @ (dWb @ qdot) + np.cross(omega, inertia @ omega))
        w_acc = np.zeros(n)
        if c:
            w_acc[dependent] = -np.linalg.solve(block, dN @ qdot)
        mass = B.T @ M @ B
        if np.linalg.cond(mass) > 1e12:
            raise _refuse(
                mech,
                f"the motion reaches {where(q)}, where the mass matrix of the independent speeds is "
                "singular, so the equations in these speeds end there",
            )
        udot = -np.linalg.solve(mass, B.T @ (M @ w_acc + h))
        return qdot, udot, B @ udot + w_acc

    def rates(time, y):
        qdot, udot, _ = accelerations(y[:n], y[n:])
        return np.concatenate([qdot, udot])

    def velocities(q, u):
        q, N = placed(q)
        return speeds(q, N)[0] @ np.asarray(u, dtype=float)

    def second_order(time, y):
        qdot, _, qdd = accelerations(y[:n], y[n:][independent])
        return np.concatenate([qdot, qdd])

    def residual(q, qdot):
        return placed(q)[1] @ np.asarray(qdot, dtype=float)

    def energy(q, qdot):
        """T + V at the placed q."""
        q, _ = placed(q)
        J, W, _, _, V = unpack(parts(q, np.zeros(n))[0])
        qdot = np.asarray(qdot, dtype=float)
        T = sum(w * float(np.dot(Jp @ qdot, Jp @ qdot)) for w, Jp in zip(w_parts, J)) / 2
        T += sum(float((Wb @ qdot) @ inertia @ (Wb @ qdot)) for inertia, Wb in zip(I_b, W)) / 2
        return T + V

    return MaggiRates(
        names=tuple(names),
        independent=tuple(independent),
        cyclic=names.index(problem.steady[0]),
        rate=found.rate,
        rates=rates,
        velocities=velocities,
        second_order=second_order,
        residual=residual,
        placed=lambda q: placed(q)[0],
        fixed=tuple(placed_by),
        energy=energy,
        how="Maggi's (Kane's) equations evaluated in numbers (no symbolic T; "
        f"{', '.join(found.by_position)} solved by Newton from the position constraint and the dependent speeds "
        "from the constraints at every evaluation)",
    )
