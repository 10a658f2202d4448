"""A steady motion linearized in numbers (:func:`vibcalc.analysis.numeric_steady.numeric_steady`) as the
:class:`~vibcalc.analysis.nonholonomic.ConstrainedMotion` the answers read: M, D, K as sympy numbers
quadratic in the steady rate (its own symbols kept in a sweep), B, A, the rates and the reference; and the
nonlinear equations either route simulates (:func:`motion_rates`)."""

from __future__ import annotations

import sympy as sp

from vibcalc.analysis.nonholonomic import ConstrainedMotion, MaggiRates, constrained_motion, lossless, maggi_rates
from vibcalc.analysis.numeric_steady import numeric_route, numeric_steady
from vibcalc.mechanics import Mechanics
from vibcalc.runtime.deadline import Deadline


def steady_constrained_motion(
    mech: Mechanics, about: dict, deadline: Deadline, swept: bool = False
) -> ConstrainedMotion:
    """The linearized steady motion under velocity constraints: in numbers beside implicit position constraints
    (:func:`~vibcalc.analysis.numeric_steady.numeric_route`, the system's rule; ``swept``: the rate's
    parameters may have no value), else Maggi's equations in symbols
    (:func:`~vibcalc.analysis.nonholonomic.constrained_motion`)."""
    if numeric_route(mech):
        return numeric_constrained_motion(mech, about, swept)
    return constrained_motion(mech, about, deadline)


def motion_rates(motion: ConstrainedMotion, mech: Mechanics) -> MaggiRates:
    """The nonlinear equations a simulation of ``motion`` integrates, as numbers: Maggi's in symbols
    (:func:`~vibcalc.analysis.nonholonomic.maggi_rates`), or, where the steady motion was linearized in numbers,
    Kane's evaluated in numbers (:func:`~vibcalc.analysis.numeric_rates.numeric_rates`)."""
    if motion.maggi is not None:
        return maggi_rates(motion.maggi, mech)
    from vibcalc.analysis.numeric_rates import numeric_rates

    return numeric_rates(mech, motion.numeric)


def _entries(arrays: tuple, rate: sp.Expr, scale: float) -> sp.Matrix:
    """a₀ + a₁ρ + a₂ρ² entry by entry (a coefficient below rounding, 1e-12 of the matrices' size, is 0)."""
    a0 = arrays[0]
    rows, cols = a0.shape

    def entry(i: int, j: int) -> sp.Expr:
        terms = [float(a[i, j]) for a in arrays]
        return sp.Add(*(sp.Float(x, 15) * rate**p for p, x in enumerate(terms) if abs(x) > 1e-12 * scale))

    return sp.Matrix(rows, cols, lambda i, j: entry(i, j))


def numeric_constrained_motion(mech: Mechanics, about: dict, swept: bool = False) -> ConstrainedMotion:
    """The :class:`~vibcalc.analysis.nonholonomic.ConstrainedMotion` of :func:`numeric_steady`: M, D, K as
    numbers quadratic in the steady rate (the rate's own symbols stay when ``swept``)."""
    import numpy as np

    from vibcalc.analysis.equilibria.search import Equilibrium, EquilibriumSearch
    from vibcalc.analysis.linear.linearize import Linearization, PointMatrices

    found = numeric_steady(mech, about, swept)
    rate = found.rate
    M, D0, D1, D2, K0, K1, K2 = found.coefficients
    r0 = max(1.0, abs(found.rate_value))
    scale = max(float(np.max(np.abs(X))) * r0**p for X, p in ((M, 0), (D0, 0), (D1, 1), (K0, 0), (K1, 1), (K2, 2)))
    M_, D_, K_ = _entries((M,), rate, scale), _entries((D0, D1, D2), rate, scale), _entries((K0, K1, K2), rate, scale)
    names = list(found.names)
    k = len(found.independent)
    basis = sp.zeros(len(names), k)
    for col, name in enumerate(found.independent):
        basis[names.index(name), col] = 1
    linearization = Linearization(
        coordinates=found.independent,
        mass_matrix=M_,
        damping_matrix=(D_ + D_.T) / 2,
        gyroscopic_matrix=(D_ - D_.T) / 2,
        stiffness_matrix=K_,
        potential_stiffness=(K_ + K_.T) / 2,
        circulatory=(K_ - K_.T) / 2,
        tangent_basis=basis,
        with_multipliers=False,
        undetermined=tuple(i for i, name in enumerate(names) if name not in found.independent),
        kinematics=_kinematics(found),
        lossless=lossless(mech),
    )
    moving = {n for n, e in zip(names, found.unit_rates) if abs(e) > 0}
    shown = {
        sp.Symbol(name, real=True): sp.Float(found.reference[names.index(name)], 15)
        for name in found.independent
        if name not in moving
    }
    steady = Equilibrium(
        values=shown,
        stability="unknown",
        numeric={str(s): float(v) for s, v in shown.items()},
        chosen=True,
        how="numeric",
    )
    search = EquilibriumSearch(
        equilibria=(steady,),
        matrices=PointMatrices(None, M_, linearization.potential_stiffness, linearization.circulatory, K_),
        deflections=(),
    )
    return ConstrainedMotion(
        independent=found.independent,
        dependent=found.by_position + found.dependent,
        constraint_matrix=sp.Matrix(np.vstack([found.position_rows, found.rows])),
        speeds=sp.Matrix(found.speeds),
        rates=tuple(
            (name, sp.Float(e, 15) * rate if abs(e) > 1e-15 else sp.Integer(0))
            for name, e in zip(names, found.unit_rates)
        ),
        velocity_matrix=D_,
        search=search,
        linearization=linearization,
        maggi=None,
        numeric=found,
    )


def _kinematics(found) -> tuple[sp.Matrix, sp.Matrix]:
    """(P, R), P δq + R δq̇ = 0: the position constraints' Φ_q (R = 0) above the rolling rows linearized,
    ρ ∂(A q̇*)/∂q and A (the rates ρ times the unit rates; ρ stays a symbol in a sweep)."""
    import numpy as np

    Phi_q, A, H = found.position_rows, found.rows, found.rate_rows
    scale = max(1.0, float(np.max(np.abs(np.vstack([Phi_q, A, H])))))

    def entries(X, factor=sp.Integer(1)) -> sp.Matrix:
        return sp.Matrix(
            X.shape[0], X.shape[1], lambda i, j: sp.Float(X[i, j], 15) * factor if abs(X[i, j]) > 1e-14 * scale else 0
        )

    P = sp.Matrix.vstack(entries(Phi_q), entries(H, found.rate))
    R = sp.Matrix.vstack(sp.zeros(*Phi_q.shape), entries(A))
    return P, R
