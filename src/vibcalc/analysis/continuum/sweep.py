"""``vibcalc sweep`` of a continuous member, alone or beside lumped elements: its lowest natural frequencies
over a grid of one or two parameters (a tip mass, a spring's stiffness, EI), each point's from the route
``freq`` takes there (:func:`~vibcalc.analysis.continuum.coupled.analyse_problem`: the frequency equation
where one exists, else finite elements with the Sturm count, and the coupled finite elements beside lumped
elements), so a sweep point and ``freq --set`` at it give the same numbers, and each finite-element number
carries its convergence bound (the table shows the digits it supports, as ``freq``'s).

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.sweep import parse_axis
>>> p = load("parameters: M = 1\\nbeam b length 1 EI=1 rhoA=1 ends clamped free with mass M at 1")
>>> r = member_sweep(p, [parse_axis("M=1:2:2n")])
>>> [round(float(w), 6) for w in r.omega[:, 0]]
[1.557298, 1.158197]
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

from vibcalc.errors import PhysicsError, UsageError

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc import model as m
    from vibcalc.analysis.sweep import Axis, SweepResult


def member_sweep(problem: m.Problem, axes: list[Axis], deadline: Any = None) -> SweepResult:
    """The member's lowest modes (:data:`~vibcalc.analysis.continuum.DEFAULT_MODES`, rigid-body ones at ω = 0
    first) at every grid point, with the lumped elements beside it if any; undamped (a member's damping is
    ``response``'s), so no crossing is looked for. ``errors``: each finite-element ω's convergence bound
    (0 for a root of the frequency equation and a rigid-body mode)."""
    import numpy as np
    import sympy as sp

    from vibcalc.analysis.continuum import DEFAULT_MODES, ELEMENTS, EXACT
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.analysis.sweep import SweepResult, check_grid, grid_points

    check_grid(axes)
    symbols = {str(s): s for s in problem.values}
    for a in axes:
        if a.name not in symbols:
            raise UsageError(f"sweep: '{a.name}' is not a parameter of the file", hint="sweep one of its parameters")
    ps = grid_points(axes)
    omega = np.zeros((ps.shape[0], DEFAULT_MODES))
    errors = np.zeros_like(omega)
    methods: set[str] = set()
    for k, point in enumerate(ps):
        if deadline is not None:
            deadline.check()
        at = {a.name: sp.Float(float(v)) for a, v in zip(axes, point, strict=True)}
        parameters = [dataclasses.replace(p, value=at[p.name]) if p.name in at else p for p in problem.parameters]
        try:
            result = analyse_problem(dataclasses.replace(problem, parameters=parameters), DEFAULT_MODES)
        except PhysicsError as refusal:  # say at which grid point the route refused
            where = ", ".join(f"{name} = {float(v):g}" for name, v in at.items())
            raise PhysicsError(
                f"{refusal.message} (at the grid point {where})",
                refusal.span,
                hint=refusal.hint,
                expected=refusal.expected,
                source=refusal.source,
                code=refusal.code,
            ) from refusal
        omega[k, :] = [md.omega for md in result.modes]
        if result.convergence is not None:
            bounds = dict(zip(range(result.rigid + 1, len(result.modes) + 1), result.convergence.error_estimates))
            errors[k, :] = [
                bounds.get(md.index, 0.0) if used == ELEMENTS else 0.0
                for md, used in zip(result.modes, result.methods, strict=True)
            ]
        methods.add(result.method)
    routes = " and ".join(sorted(methods))
    beside = f" with the lumped elements beside the member ({', '.join(c.name for c in problem.coordinates)})"
    notes = (
        f"each grid point's frequencies from the route 'freq' takes there ({routes}"
        + (beside if problem.coordinates else "")
        + ("; the roots bracketed and counted" if EXACT in methods else "")
        + ("; each point's count proved, its digits those its table supports" if ELEMENTS in methods else "")
        + "), as 'vibcalc freq --set' at that point gives them; undamped (the member's damping is 'response''s)",
    )
    zeros = np.zeros_like(omega)
    return SweepResult(
        problem=problem.name,
        coordinates=(),
        axes=tuple(axes),
        grid=ps,
        equilibrium=np.zeros((ps.shape[0], 0)),
        omega=omega,
        zeta=zeros,
        growth=zeros.copy(),
        stable=np.ones(ps.shape[0], dtype=bool),
        crossings=(),
        undamped=True,
        moving_equilibrium=False,
        campbell=None,
        orders=(),
        notes=notes,
        errors=errors if ELEMENTS in methods else None,
    )
