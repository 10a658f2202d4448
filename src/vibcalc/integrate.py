"""Integrating the full nonlinear equations of motion: Lagrange's equations as y' = f(t, y), y = (q, q'),
solved for the accelerations (and the multipliers of implicit constraints, whose second derivative is
enforced with Baumgarte stabilisation), the start point projected onto the constraints, and the
measurements on scipy's dense solution (upward crossings, peaks). ``verify`` uses it to check the modes;
the right-hand side is plain numbers (numpy), so any solve_ivp method can integrate it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.stacked import stacked_program
from vibcalc.analysis.support import floats_for_numpy, lambdify_numeric, numeric_modules
from vibcalc.errors import PhysicsError, VibcalcError
from vibcalc.mechanics import Mechanics
from vibcalc.mechanics.derivatives import sparse_derivatives
from vibcalc.runtime.deadline import Deadline

BAUMGARTE = 20.0  # the constraints' stabilisation: g'' + 2 B g' + B² g = 0


@dataclass
class Simulation:
    """The full equations as first-order numeric functions of (t, q, q')."""

    n: int
    rhs: Callable[..., Any]  # f(t, y) -> y'
    constraints: Callable[..., Any] | None  # g(q) -> residual, for the start point
    constraint_jacobian: Callable[..., Any] | None
    # F(t, Y) -> Y' for a stack of independent states, one a row (Y of shape (N, 2n)); t a number or one a row
    rates: Callable[..., Any] | None = None


def require_values(problem, doing: str, needed: frozenset | None = None) -> None:
    """Refuse a simulation of ``problem`` while a parameter has no value (``doing``: "verify simulates");
    ``needed``: only those parameter symbols (:func:`free_parameters`: a forcing's w and F0 may have none)."""
    missing = [p.name for p in problem.parameters if p.value is None and (needed is None or p.symbol in needed)]
    if missing:
        raise PhysicsError(
            f"{doing} the motion, so every parameter {'' if needed is None else 'of its equations '}needs a value; "
            "missing: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set " + " ".join(f"{n}=..." for n in missing),
            source=problem.source,
        )


def free_vibration_equations(mech: Mechanics) -> list:
    """Lagrange's equations without the explicitly time-dependent forcing."""
    t = mech.t
    eqs = [eq.lhs - eq.rhs for eq in mech.equations_for_numbers]
    static = {qt: sp.Symbol(f"_q{i}") for i, qt in enumerate(mech.q)}
    velocity = {qt.diff(t): sp.Symbol(f"_v{i}") for i, qt in enumerate(mech.q)}
    for i, Q in enumerate(mech.generalized_forces):
        for term in sp.Add.make_args(sp.expand(Q)):
            frozen = term.xreplace(velocity).xreplace(static)
            if frozen.has(t):
                eqs[i] += term  # remove the excitation from Q
    return eqs


def free_parameters(mech: Mechanics, moving: Mechanics | None = None, rest: dict | None = None) -> frozenset:
    """The symbols the free vibration's equations (:func:`free_vibration_equations`) and the implicit
    constraints hold: what a simulation of the free vibration needs the values of. ``moving``: the file's
    system when ``mech`` holds its supports still, whose M, C, K at ``rest`` (coordinate -> its equilibrium)
    :func:`free_linearization` compares with the held ones: their symbols count too (not a moving support's
    w and Y, which only its motion holds)."""
    expressions = [*free_vibration_equations(mech), *(g for g, _ in mech.reduction.implicit)]
    if moving is not None:
        t = moving.t
        n = len(moving.q)
        q, v, a = (sp.symbols(f"_{x}0:{n}", real=True) for x in "qva")
        replace = {**{qt.diff(t, 2): x for qt, x in zip(moving.q, a)}, **{qt.diff(t): x for qt, x in zip(moving.q, v)}}
        at = {**{x: (rest or {}).get(qt, x) for qt, x in zip(moving.q, q)}, **{x: 0 for x in (*v, *a)}}
        for e in free_vibration_equations(moving):
            e = e.xreplace(replace).xreplace(dict(zip(moving.q, q)))
            expressions += [e.diff(x).xreplace(at) for x in (*a, *v, *q)]
    return frozenset().union(*(e.free_symbols for e in expressions)) - {mech.t}


def free_linearization(mech: Mechanics, point: Any, multipliers: Any, times: Any, residual: bool = True) -> list:
    """The free vibration's equations (:func:`free_vibration_equations`) at rest at ``point`` (the
    coordinates' numbers; ``multipliers`` the λ's there) at each of ``times``: (r, M, C, K) as numpy
    arrays, r the residual and M, C, K the derivatives by the accelerations, velocities and coordinates.
    What the simulation starts from: r = 0 means the point rests in the simulated system. Without
    ``residual``, r is 0: M, C, K alone, which need no value of what only the residual holds."""
    import numpy as np

    t = mech.t
    n = len(mech.q)
    q = sp.symbols(f"q0:{n}", real=True)
    v = sp.symbols(f"v0:{n}", real=True)
    a = sp.symbols(f"a0:{n}", real=True)
    replace = {}
    for qt, vs, as_ in zip(mech.q, v, a):
        replace[qt.diff(t, 2)] = as_
        replace[qt.diff(t)] = vs
    positions = dict(zip(mech.q, q))
    lam = dict(zip(mech.multipliers, [sp.Float(float(x)) for x in multipliers]))
    rows = []
    for e in free_vibration_equations(mech):
        e = e.xreplace(replace).xreplace(positions).xreplace(lam).xreplace(mech.problem.values)
        rows.append(e.doit() if e.has(sp.Derivative) else e)
    rest = {**dict(zip(q, [sp.Float(float(x)) for x in point])), **{s: 0 for s in (*v, *a)}}
    parts = [
        sp.Matrix(rows).xreplace(rest) if residual else sp.zeros(n, 1),
        *(sp.Matrix(n, n, lambda i, j, x=x: rows[i].diff(x[j])).xreplace(rest) for x in (a, v, q)),
    ]
    functions = [lambdify_numeric([t], part, modules=numeric_modules()) for part in parts]
    return [tuple(np.array(f(float(time)), dtype=complex).real for f in functions) for time in times]


def build_simulation(mech: Mechanics, extra_inertia: Any = None, forced: bool = False) -> Simulation:
    """Lagrange's equations of ``mech`` as y' = f(t, y), y = (q, q'), solved for the accelerations
    (and the multipliers, with the constraints' second derivative stabilised à la Baumgarte).

    ``forced``: keep the file's time-dependent forces (``simulate``); without it, the free vibration
    (``verify`` measures the modes).

    ``extra_inertia`` (an n×n array, or None) is added to the mass matrix: a small mass along the
    directions without inertia, so that a condensed system can be simulated as its limit."""
    t = mech.t
    n = len(mech.q)
    q = sp.symbols(f"q0:{n}", real=True)
    v = sp.symbols(f"v0:{n}", real=True)
    a = sp.symbols(f"a0:{n}", real=True)
    lam = sp.symbols(f"l0:{len(mech.multipliers)}", real=True)
    values = mech.problem.values
    replace = {}
    for qt, vs, as_ in zip(mech.q, v, a):
        replace[qt.diff(t, 2)] = as_
        replace[qt.diff(t)] = vs
    positions = dict(zip(mech.q, q))
    multipliers = dict(zip(mech.multipliers, lam))

    # one pass: xreplace matches a whole q̇(t) before its q(t), and no replacement holds another's key, so
    # this is the four replacements in turn, with the expression rebuilt once instead of four times
    numbers = {**replace, **positions, **multipliers, **values}

    def numeric(expr):
        expr = expr.xreplace(numbers)
        # d|q|/dq and the like stay unevaluated on functions of t; on the real q they become sign(q)
        return floats_for_numpy(expr.doit() if expr.has(sp.Derivative) else expr)

    equations = [eq.lhs - eq.rhs for eq in mech.equations_for_numbers] if forced else free_vibration_equations(mech)
    eqs = [numeric(e) for e in equations]
    if extra_inertia is not None:
        eqs = [e + sum(float(extra_inertia[i][j]) * a[j] for j in range(n)) for i, e in enumerate(eqs)]
    unknowns = list(a) + list(lam)
    rows = list(eqs)
    constraint_fn = jacobian_fn = None
    if mech.reduction.implicit:
        gs = [numeric(g) for g, _ in mech.reduction.implicit]
        for g in gs:
            gradient = [g.diff(qi) for qi in q]
            g_dot = sum(gr * vi for gr, vi in zip(gradient, v)) + g.diff(t)
            g_ddot = (
                sum(g_dot.diff(qi) * vi for qi, vi in zip(q, v))
                + sum(gr * ai for gr, ai in zip(gradient, a))
                + g_dot.diff(t)
            )
            rows.append(g_ddot + 2 * BAUMGARTE * g_dot + BAUMGARTE**2 * g)
        constraint_fn = lambdify_numeric([q], gs, modules=numeric_modules())
        jacobian_fn = lambdify_numeric([q], sp.Matrix(gs).jacobian(q), modules=numeric_modules())
    system = sp.Matrix(rows)
    # the rows are linear in the unknowns: A from each row's derivatives by the unknowns it holds
    index = {u: j for j, u in enumerate(unknowns)}
    A = sp.zeros(len(rows), len(unknowns))
    for i, row in enumerate(rows):
        for j, entry in sparse_derivatives(row, index).items():
            A[i, j] = entry
    b = -system.xreplace({u: 0 for u in unknowns})
    leftover = (A.free_symbols | b.free_symbols) - set(q) - set(v) - {t}
    if leftover:
        raise VibcalcError(
            "verify needs numbers for: " + ", ".join(sorted(map(str, leftover))),
            hint="give them values in 'parameters:' or with --set",
            source=mech.problem.source,
        )
    rates = _stacked_rates(t, q, v, A, b, n)

    def rhs(time, y):
        return rates(time, y[None, :])[0]

    return Simulation(n, rhs, constraint_fn, jacobian_fn, rates)


def _stacked_rates(t, q, v, A: sp.Matrix, b: sp.Matrix, n: int) -> Callable[..., Any]:
    """F(t, Y) -> Y' of the system A(t, q, v)·(a, λ) = b(t, q, v), for a stack of states Y (one a row).

    The entries are evaluated for every row at once, each distinct subexpression once and every node
    of one kind and depth in one numpy call (:func:`~vibcalc.analysis.stacked.stacked_program`;
    lambdify's code with its common subexpressions shared for a small system or when a node has no such
    call); A's constant
    entries are set once, and a constant A (a chain's mass matrix) is factorised once."""
    import numpy as np
    from scipy.linalg import lu_factor, lu_solve

    size = A.shape[0]
    cells = [(i, j) for i in range(size) for j in range(size) if A[i, j] != 0]
    varying = [(i, j) for i, j in cells if A[i, j].free_symbols]
    template = np.zeros((size, size))
    for i, j in cells:
        if not A[i, j].free_symbols:
            template[i, j] = float(A[i, j])
    places = np.array([i * size + j for i, j in varying], dtype=int)  # in the flattened matrix
    flat_template = template.ravel()
    entries = [A[i, j] for i, j in varying] + list(b)
    program = stacked_program([t, *q, *v], entries)
    if program is not None and not program.pays:
        program = None
    if program is None:  # a small system, or a node numpy's real functions cannot write: one call a node
        evaluate = lambdify_numeric([t, q, v], entries, modules=numeric_modules(), cse=True)
    skip = len(varying)
    if not varying:
        factors = lu_factor(template, check_finite=False)
        singular = bool(np.any(np.diag(factors[0]) == 0))

    def stacked(values: list, count: int) -> Any:
        """The values as one (len(values), count) array: at once when every one is a full row."""
        try:
            out = np.array(values, dtype=float)
            if out.shape == (len(values), count):
                return out
        except ValueError:  # numbers beside rows
            pass
        out = np.empty((len(values), count))
        for r, value in enumerate(values):
            out[r] = value
        return out

    def rates(time, Y):
        Y = np.asarray(Y, dtype=float)
        count = Y.shape[0]
        if program is not None:  # already one array of rows
            inputs = np.empty((1 + 2 * n, count))
            inputs[0] = time
            inputs[1:] = Y.T
            values = program(inputs, count)
            right, entries = values[skip:], values[:skip]
        else:
            values = evaluate(time, Y[:, :n].T, Y[:, n:].T)
            right, entries = stacked(values[skip:], count), stacked(values[:skip], count) if varying else None
        if not varying:
            if singular:
                raise np.linalg.LinAlgError("Singular matrix")
            accelerations = lu_solve(factors, right, check_finite=False)[:n].T
        else:
            left = np.empty((count, size * size))
            left[:] = flat_template
            left[:, places] = entries.T
            left = left.reshape(count, size, size)
            accelerations = np.linalg.solve(left, right.T[:, :, None])[:, :n, 0]
        return np.concatenate([Y[:, n:], accelerations], axis=1)

    return rates


def project_onto_constraints(sim: Simulation, q0, held: tuple[int, ...] = ()):
    """``q0`` moved onto the implicit constraints g(q) = 0 by Newton's method (the least change each step),
    the coordinates ``held`` (indices) kept as they are; None when that finds no point on the constraints
    (the held values leave none, or none near ``q0``)."""
    import numpy as np

    constraints, jacobian = sim.constraints, sim.constraint_jacobian
    assert constraints is not None and jacobian is not None
    q = np.array(q0, dtype=np.float64)
    free = [i for i in range(len(q)) if i not in held]
    for _ in range(50):
        g = np.atleast_1d(np.asarray(constraints(q), dtype=np.float64))
        if np.max(np.abs(g)) < 1e-14:
            return q
        if not free:
            break
        J = np.atleast_2d(np.asarray(jacobian(q), dtype=np.float64))[:, free]
        if len(free) == len(q):
            q = q - J.T @ np.linalg.solve(J @ J.T, g)
        else:  # the least change of the free coordinates (least squares when they cannot meet every constraint)
            q[free] = q[free] - np.linalg.lstsq(J, g, rcond=None)[0]
    g = np.atleast_1d(np.asarray(constraints(q), dtype=np.float64))
    scale = 1.0 + float(np.max(np.abs(q))) ** 2
    return q if np.all(np.isfinite(q)) and np.max(np.abs(g)) <= 1e-12 * scale else None


def velocities_along_constraints(sim: Simulation, q, v0, held: tuple[int, ...] = ()):
    """``v0`` made tangent to the constraints at ``q`` (J v = 0) by the least change of the velocities not
    ``held``; None when no such change exists (the held velocities leave the constraints)."""
    import numpy as np

    assert sim.constraint_jacobian is not None
    J = np.atleast_2d(np.asarray(sim.constraint_jacobian(q), dtype=np.float64))
    v = np.array(v0, dtype=np.float64)
    free = [i for i in range(len(v)) if i not in held]
    if free:
        v[free] = v[free] - np.linalg.lstsq(J[:, free], J @ v, rcond=None)[0]
    scale = float(np.max(np.abs(J), initial=0.0)) * (1.0 + float(np.max(np.abs(v), initial=0.0)))
    return v if np.max(np.abs(J @ v), initial=0.0) <= 1e-12 * max(scale, 1e-300) else None


def crossings(solution, k, offset, t_end, samples):
    """Times where q_k(t) - offset changes sign upward, refined on the dense output."""
    import numpy as np
    from scipy.optimize import brentq

    times = np.linspace(0.0, t_end, samples)
    signal = solution.sol(times)[k] - offset
    out = []
    for i in range(len(times) - 1):
        if signal[i] < 0 <= signal[i + 1]:
            out.append(brentq(lambda s: solution.sol(s)[k] - offset, times[i], times[i + 1], xtol=1e-14))
    return out


def peaks(solution, k, n, offset, t_end, samples):
    """Maxima of q_k(t) - offset (where q'_k crosses zero downward)."""
    import numpy as np
    from scipy.optimize import brentq

    times = np.linspace(0.0, t_end, samples)
    velocity = solution.sol(times)[n + k]
    out = []
    for i in range(len(times) - 1):
        if velocity[i] > 0 >= velocity[i + 1]:
            s = brentq(lambda s: solution.sol(s)[n + k], times[i], times[i + 1], xtol=1e-14)
            out.append(solution.sol(s)[k] - offset)
    return out


def within(sim: Simulation, deadline: Deadline) -> Simulation:
    """``sim`` with a right-hand side that checks the run's deadline at every evaluation: the integration
    is numbers only, but it runs within the run's time budget too (``DeadlineExpired`` when it is up)."""
    rhs, rates = sim.rhs, sim.rates

    def bounded(time, y):
        deadline.check()
        return rhs(time, y)

    def bounded_rates(time, Y):
        deadline.check()
        return rates(time, Y)

    sim.rhs = bounded
    if rates is not None:
        sim.rates = bounded_rates
    return sim


def held_on_constraints(analysis: Any, sim: Any, q0, v0, given: tuple[dict, dict]):
    """The start of ``--initial`` on the implicit constraints: the given coordinates and velocities held,
    the others solved (Newton from the equilibrium's values; the least change of the velocities not
    given), or a refusal that names what was given and the constraint it leaves."""
    import numpy as np

    names = list(analysis.forms.names)
    positions, velocities = given
    held = tuple(names.index(name) for name in positions)
    implicit = [c for _, c in analysis.mech.reduction.implicit]
    placed = project_onto_constraints(sim, q0, held)
    if placed is None:
        texts = ", ".join(f"{k}={x:g}" for k, x in positions.items())
        free = [name for name in names if name not in positions]
        how = f"Newton on {', '.join(free)} from the equilibrium's values finds none" if free else "all are given"
        g = np.atleast_1d(np.asarray(sim.constraints(q0), dtype=float))
        worst = implicit[int(np.argmax(np.abs(g)))]
        raise PhysicsError(
            f"--initial {texts}: no configuration on the constraints has these values ({how})",
            worst.span,
            hint="give values the constraints allow, or fewer coordinates (the others are solved from the constraints)",
            source=analysis.problem.source,
        )
    moving = tuple(names.index(name) for name in velocities)
    along = velocities_along_constraints(sim, placed, v0, moving)
    if along is None:
        texts = ", ".join(f"{k}'={x:g}" for k, x in velocities.items())
        J = np.atleast_2d(np.asarray(sim.constraint_jacobian(placed), dtype=float))
        worst = implicit[int(np.argmax(np.abs(J @ v0)))]
        raise PhysicsError(
            f"--initial {texts}: these velocities leave the constraints (their rate d/dt g(q) = 0 cannot hold "
            "with them given)",
            worst.span,
            hint="give fewer velocities: the others are solved from the constraints",
            source=analysis.problem.source,
        )
    return placed, along
