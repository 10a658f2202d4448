"""The working of the linearization: the deviations, M, C, G, K, a condensed direction, the linear equations."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.steps import Labelled, Step, ordered_sum, shown_floats, shown_numbers, supported_number, symbol_text
from vibcalc.working.shown import shown_form, shown_matrix

if TYPE_CHECKING:
    from vibcalc.analysis import (
        Condensation,
        Linearization,
    )


def deviation_steps(lin: Linearization, equilibrium: Any) -> list[Step]:
    """The equilibrium substitution q = q₀ + δq and the deviations the linear equations are written in
    (the note's ρ = r − l₀ − mg/k), when the matrices' rows are the generalized coordinates."""
    if lin.tangent_basis is not None or equilibrium is None:
        return []
    values = equilibrium.named()
    errors = {str(q): e for q, e in equilibrium.errors.items()}
    formulas = []
    for name in lin.coordinates:
        value = values.get(name, 0)
        if value != 0:
            # a root found in numbers to the digits its bound supports, as the equilibria's lines print it
            terms = [supported_number(-value, errors.get(name))] if isinstance(value, sp.Float) else None
            deviation = ordered_sum([sp.Symbol(name), *(terms or sp.Add(-value).as_ordered_terms())])  # r − l₀ − mg/k
            formulas.append(sp.Eq(sp.Symbol(f"delta_{name}"), deviation, evaluate=False))
    if not formulas:
        return []
    return [
        Step(
            "Deviation from the equilibrium",
            formulas,
            "the coordinates measured from the equilibrium (one whose equilibrium value is 0 is its own deviation)",
            "linearization",
        )
    ]


def _deviation_name(name: str, equilibrium: Any) -> str:
    value = equilibrium.named().get(name, 0) if equilibrium is not None else 0
    return f"delta_{name}" if value != 0 else name


def _common_factor(coefficients: list) -> Any:
    """The factor every coefficient of a row shares (a row may be divided by it, as the note's
    Eq. 13 is by m(l₀ + mg/k)); 1 when there is none to take out."""
    import functools

    try:
        common = functools.reduce(sp.gcd, [sp.factor(c) for c in coefficients])
    except (sp.PolynomialError, TypeError, ValueError):
        return sp.Integer(1)
    if common == 0 or not common.free_symbols and not common.is_positive:
        return sp.Integer(1)
    return common


def _divided(c: Any, common: Any) -> Any:
    quotient = sp.cancel(c / common)
    return min((quotient, sp.expand(quotient)), key=sp.count_ops)


def _term(c: Any, x: Any) -> Any:
    """c·x, a float c as the working writes it (:func:`~vibcalc.steps.shown_floats`; a product would make
    it a plain Float again)."""
    if not isinstance(c, sp.Float):
        return c * x
    shown = shown_floats(c)
    return x if shown == 1 else sp.Mul(shown, x, evaluate=False)


def linear_equation_steps(lin: Linearization, equilibrium: Any) -> list[Step]:
    """M q̈ + C q̇ + K q = 0 written out, one equation a row, in the deviations."""
    t = sp.Symbol("t")
    tangent = lin.tangent_basis is not None
    q = [sp.Function(name if tangent else _deviation_name(name, equilibrium))(t) for name in lin.coordinates]
    velocity = lin.damping_matrix + lin.gyroscopic_matrix
    n = len(q)
    formulas = []
    divided: list[str] = []  # the rows divided by the factor their terms share
    for i in range(n):
        row = [(lin.mass_matrix[i, j], q[j].diff(t, 2)) for j in range(n) if lin.mass_matrix[i, j] != 0]
        row += [(velocity[i, j], q[j].diff(t)) for j in range(n) if velocity[i, j] != 0]
        row += [(lin.stiffness_matrix[i, j], q[j]) for j in range(n) if lin.stiffness_matrix[i, j] != 0]
        row = [(c if c.is_Number else shown_form(c), x) for c, x in row]
        if row:
            common = _common_factor([c for c, _ in row])
            if common != 1:
                divided.append(str(i + 1))
            terms = [_term(c if common == 1 else _divided(c, common), x) for c, x in row]
            formulas.append(sp.Eq(ordered_sum(terms), 0, evaluate=False))
    velocity_names = [
        name for name, X in (("C", lin.damping_matrix), ("G", lin.gyroscopic_matrix)) if any(e != 0 for e in X.values())
    ]
    velocity_term = {0: "", 1: f" + {''.join(velocity_names)} q̇"}.get(len(velocity_names), " + (C + G) q̇")
    return [
        Step(
            "Linearized equations of motion",
            formulas,
            f"M q̈{velocity_term} + K q = 0: Lagrange's equations to first order in the deviations"
            + (
                f"; {'rows' if len(divided) > 1 else 'row'} {', '.join(divided)}: M's and K's row divided by the "
                "factor its terms share"
                if divided
                else ""
            ),
            "linearization",
        )
    ]


def _with_numbers(name: str, matrix: sp.Matrix, values: dict) -> Any:
    """``M = [...]`` (each entry as :func:`~vibcalc.working.shown.shown_form` writes it), and beside it
    ``M = [numbers]`` when the file gives every symbol a value."""
    matrix = shown_floats(shown_matrix(matrix))  # one found in numbers: its floats as the working writes them
    shown = sp.Eq(sp.Symbol(name), matrix, evaluate=False)
    numbers = shown_numbers(matrix, values)
    return shown if numbers is None else [shown, sp.Eq(sp.Symbol(name), numbers, evaluate=False)]


def _multiplier_values(multipliers: dict, values: dict) -> list:
    """``λ = −g·m/(2·R)`` for each multiplier at the equilibrium, and beside it ``λ = −1.22625`` in numbers
    when the file gives every symbol a value (a value found in numbers is written once)."""
    formulas: list = []
    for lam, value in multipliers.items():
        # labelled, not an equation: an equation holding a rounded-for-the-eye number would not read back
        label, latex = symbol_text(str(lam)), sp.latex(lam)
        formulas.append(Labelled(label, value, latex))
        numbers = shown_numbers(value, values)
        if numbers is not None and numbers != value:
            formulas.append(Labelled(label, numbers, latex))
    return formulas


def _stiffness_label(lin: Linearization, multipliers: dict, constraint: str) -> str:
    """What K is, exactly as :func:`~vibcalc.analysis.linear.linearize.potential_stiffness_at` computes it:
    the Hessian of V_eff − λ·f (the static equations' ∂(V_eff − λ·f)/∂q = 0), at the equilibrium's λ."""
    if not lin.with_multipliers:
        return "K = ∂²V_eff/∂q∂q at the equilibrium"
    letter = symbol_text(constraint)
    names = [symbol_text(str(name)) for name in multipliers] or ["λ"]
    # as the static equations write it: one multiplier by its name, several as a sum
    lam = f"{names[0]}·{letter}" if len(names) == 1 else f"Σλ·{letter}"
    return f"K = ∂²(V_eff − {lam})/∂q∂q at the equilibrium and its multiplier (from the static equations)"


def linearization_steps(
    lin: Linearization, values: dict | None = None, constraint: str = "g", multipliers: dict | None = None
) -> list[Step]:
    """M and K, and C and G where they are not zero; each also in numbers when ``values`` give them
    (``constraint``: the constraint function's letter, :func:`~vibcalc.working.model.constraint_name`;
    ``multipliers``: the multipliers' values at the equilibrium, written before K, which holds them)."""
    values = values or {}
    multipliers = multipliers or {}
    stiffness = _with_numbers("K", lin.stiffness_matrix, values)
    if lin.with_multipliers and multipliers:
        stiffness = [
            *_multiplier_values(multipliers, values),
            *(stiffness if isinstance(stiffness, list) else [stiffness]),
        ]
    steps = [
        Step(
            "Mass matrix",
            _with_numbers("M", lin.mass_matrix, values),
            "M = Σ m JᵀJ + Σ I ∇φ∇φᵀ at the equilibrium (J: Jacobian of each position)"
            + (", on the constraint's tangent space" if lin.with_multipliers else ""),
            "linearization",
        ),
        Step(
            "Stiffness matrix",
            stiffness,
            _stiffness_label(lin, multipliers, constraint),
            "linearization",
        ),
    ]
    if lin.damping_matrix != sp.zeros(*lin.damping_matrix.shape):
        steps.append(
            Step(
                "Damping matrix",
                _with_numbers("C", lin.damping_matrix, values),
                "C = ∂²D/∂q̇∂q̇ at the equilibrium",
                "linearization",
            )
        )
    if lin.gyroscopic_matrix != sp.zeros(*lin.gyroscopic_matrix.shape):
        steps.append(
            Step(
                "Gyroscopic matrix",
                _with_numbers("G", lin.gyroscopic_matrix, values),
                "from the terms of T linear in the velocities",
                "linearization",
            )
        )
    return steps


def condensation_steps(condensation: Condensation | None) -> list[Step]:
    """The coordinates without inertia, fixed statically by the others (Guyan's static condensation)."""
    if condensation is None:
        return []
    where = "at every configuration" if condensation.everywhere else "at this configuration"
    reduced = condensation.reduced
    return [
        Step(
            "Static condensation",
            [
                *condensation.relations,
                sp.Eq(sp.Symbol("M_c"), reduced.mass_matrix, evaluate=False),
                sp.Eq(sp.Symbol("K_c"), reduced.stiffness_matrix, evaluate=False),
            ],
            f"M is singular {where}: {', '.join(condensation.condensed)} carries no inertia along "
            "its direction, so its equation is static, Zᵀ K q = 0 (M Z = 0); it fixes "
            f"{', '.join(condensation.condensed)} through {', '.join(condensation.kept)} (q = T u), and "
            "M_c = Tᵀ M T, K_c = Tᵀ K T remain",
            "linearization",
        )
    ]


def tangent_steps(lin: Linearization, names: list[str], constraint: str = "g") -> list[Step]:
    """On an implicit constraint's tangent space: the coordinates u used, δq = N u (``constraint``: the
    constraint function's letter)."""
    N = lin.tangent_basis
    if N is None:
        return []
    deviations = sp.Matrix([sp.Symbol(f"delta_{name}") for name in names])
    u = sp.Matrix([sp.Symbol(name) for name in lin.coordinates])
    along = ", ".join(symbol_text(str(s)) for s in u)
    return [
        Step(
            "Tangent-space coordinates",
            [sp.Eq(sp.Symbol("N"), N, evaluate=False)] + [sp.Eq(d, value) for d, value in zip(deviations, N * u)],
            f"small motions stay on the constraint to first order: the deviations δq = N·u, N spanning the null "
            f"space of ∂{symbol_text(constraint)}/∂q at the equilibrium; {along} "
            f"{'measures' if len(u) == 1 else 'measure'} the motion "
            "along the constraint's tangent, and M, K below are NᵀMN, NᵀKN",
            "linearization",
        )
    ]
