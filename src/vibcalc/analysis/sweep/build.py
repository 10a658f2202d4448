"""The system of a sweep in symbols, built once, and lambdified.

M(p), C(p), G(p), K(p) and the static equations are built **once** in symbols — in the generalized
coordinates q and the swept parameters p, every other parameter at its value (:func:`build_system`, with
its refusals) — and lambdified once per process (:func:`numeric`), to be evaluated as stacked numpy arrays.
:func:`is_rotation_rate` decides whether a swept parameter makes a Campbell diagram.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.support import lambdify_numeric, numpy_modules
from vibcalc.analysis.sweep.grid import Axis
from vibcalc.errors import PhysicsError, UsageError, codes
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc import model as m
    from vibcalc.analysis.sweep.coefficients import PeriodicSystem


@dataclass(frozen=True)
class SweepSystem:
    """M, C, G, K and the static equations in the coordinates and the swept parameters (picklable)."""

    coordinates: tuple[str, ...]
    parameters: tuple[str, ...]
    q: tuple  # plain symbols
    p: tuple  # plain symbols of the swept parameters
    mass: sp.Matrix
    damping: sp.Matrix
    gyroscopic: sp.Matrix
    stiffness: sp.Matrix
    gradient: tuple  # the static equations' left side
    hessian: sp.Matrix  # their Jacobian in q
    equilibrium: tuple[float, ...]  # the equilibrium chosen at the first grid point
    undamped: bool  # C = G = 0 and K symmetric: eigh on (K, M)
    key: str = ""  # a digest of the expressions (a cache key for the lambdified functions)
    # nothing dissipates though C has a symmetric part (rolling constraints: Linearization.lossless, freq's)
    lossless: bool = False


def _digest(*parts: Any) -> str:
    return hashlib.sha256("\x00".join(sp.srepr(p) for p in parts).encode()).hexdigest()


def _without_values(problem: m.Problem, names: list[str]) -> m.Problem:
    """The problem with the swept parameters left as symbols."""
    import copy

    out = copy.copy(problem)
    out.parameters = [replace(p, value=None) if p.name in names else p for p in problem.parameters]
    return out


def build_system(base: m.Problem, axes: list[Axis], deadline: Deadline | None = None) -> SweepSystem | PeriodicSystem:
    """The symbolic system of a sweep from ``base``: the problem with every parameter at a value,
    the swept ones at their first grid value (that is where the equilibrium is chosen). Coefficients periodic
    in t give a :class:`~vibcalc.analysis.sweep.floquet.PeriodicSystem` (a Floquet sweep)."""
    from vibcalc.analysis import Analysis
    from vibcalc.analysis.forms import static_forms
    from vibcalc.analysis.linear.linearize import (
        circulatory_at,
        damping_matrix_at,
        gyroscopic_matrix_at,
        mass_matrix_at,
        potential_stiffness_at,
    )
    from vibcalc.analysis.periodic import depends_on_time
    from vibcalc.analysis.support import trig_time
    from vibcalc.mechanics import Mechanics

    deadline = deadline or Deadline()
    source = base.source
    names = [a.name for a in axes]
    known = {p.name: p for p in base.parameters}
    for name in names:
        if name not in known:
            import difflib

            close = difflib.get_close_matches(name, list(known), n=1)
            raise UsageError(
                f"sweep {name}=...: '{name}' is not a parameter of {source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its parameters are: " + (", ".join(known) or "none"),
                code=codes.NOT_A_PARAMETER,
            )
    missing = [p.name for p in base.parameters if p.value is None]
    if missing:
        raise PhysicsError(
            f"a sweep needs every other parameter to have a value; '{missing[0]}' has none",
            hint=f"give it one in the file or with --set {missing[0]}=...",
            source=source,
        )
    if base.velocity_constraints:
        return _constrained_system(base, names, deadline)
    if base.steady:
        return _routh_system(base, names, deadline)

    mech = Mechanics(base, deadline)
    analysis = Analysis(mech, deadline=deadline)
    free = _without_values(base, names)
    smech = Mechanics(free, deadline)
    forms = static_forms(smech, False, deadline)
    if depends_on_time(forms):  # coefficients periodic in t somewhere on the grid: Floquet (a Strutt diagram)
        from vibcalc.analysis.sweep.coefficients import periodic_system

        periodic = periodic_system(base, free, names, forms, analysis.search.chosen, deadline)
        if periodic is not None:
            return periodic
    _ = analysis.linearization  # the refusals of the analysis itself (periodic coefficients, driven dampers...)
    if analysis.forms.lam:
        raise PhysicsError(
            "a sweep of a system with implicit constraints is not supported yet",
            hint="write the constraints explicitly, solved for one coordinate",
            source=source,
        )
    if analysis.condensation is not None:
        raise PhysicsError(
            "a sweep of a system with coordinates without inertia (a singular mass matrix) is not supported yet",
            source=source,
        )
    chosen = analysis.search.chosen
    q_base = {str(k): float(sp.N(v.xreplace(base.values))) for k, v in chosen.values.items()}

    p = tuple(next(par.symbol for par in free.parameters if par.name == name) for name in names)
    # plain real symbols for p, like the coordinates (the model's parameter symbols are already plain)
    t = forms.t

    def steady(matrix: sp.Matrix) -> sp.Matrix:
        return matrix.applyfunc(lambda e: trig_time(e, t, deadline))

    point: dict = {}
    M = mass_matrix_at(forms, point, deadline)
    C = damping_matrix_at(forms, point, deadline)
    G = gyroscopic_matrix_at(forms, point, deadline)
    K = steady(potential_stiffness_at(forms, point) + circulatory_at(forms, point))
    gradient = tuple(trig_time(g, t, deadline) for g in forms.gradient)
    H = steady(forms.hessian)
    for what, matrix in (("mass", M), ("damping", C), ("gyroscopic", G), ("stiffness", K), ("static", H)):
        if matrix.has(t):
            raise PhysicsError(
                f"the {what} matrix depends on time for some value of the swept parameters",
                hint="a sweep needs steady coefficients (constant rotation, no pulsating support)",
                source=source,
            )
    allowed = set(forms.q) | set(p)
    for matrix in (M, C, G, K, H, sp.Matrix(gradient)):
        extra = matrix.free_symbols - allowed
        if extra:
            raise PhysicsError(
                f"the linearized system still holds {', '.join(sorted(map(str, extra)))} after the values are put in",
                source=source,
            )
    undamped = all(e == 0 for e in C.values()) and all(e == 0 for e in G.values()) and _symmetric(K)
    eq = tuple(q_base.get(str(qi), 0.0) for qi in forms.q)
    return SweepSystem(
        coordinates=tuple(forms.names),
        parameters=tuple(names),
        q=tuple(forms.q),
        p=p,
        mass=M,
        damping=C,
        gyroscopic=G,
        stiffness=K,
        gradient=gradient,
        hessian=H,
        equilibrium=eq,
        undamped=undamped,
        key=_digest(M, C, G, K, sp.Matrix(gradient), sp.Tuple(*p)),
        lossless=bool(analysis.linearization.lossless),
    )


def _constrained_system(base: m.Problem, names: list[str], deadline: Deadline) -> SweepSystem:
    """The sweep's system of a steady motion under velocity constraints: M, D, K at the steady motion in the
    swept parameters (the steady motion does not move with them: no static equations to follow)."""
    from vibcalc.analysis.numeric_motion import steady_constrained_motion
    from vibcalc.mechanics import Mechanics

    free = _without_values(base, names)
    motion = steady_constrained_motion(Mechanics(free, deadline), free.about, deadline, swept=True)
    return _fixed_motion_system(base, free, names, motion.linearization)


def _routh_system(base: m.Problem, names: list[str], deadline: Deadline) -> SweepSystem:
    """The sweep's system of a steady motion about a cyclic coordinate (Routh's reduction, ``steady``): the
    reduced M, C, G, K in the swept parameters. The configuration is the file's ``about`` values; a steady
    motion whose rate the file leaves to be found moves with the parameters, and is refused."""
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    free = _without_values(base, names)
    steady = Analysis(Mechanics(free, deadline), deadline=deadline).steady
    assert steady is not None  # base.steady without velocity constraints
    swept = {par.symbol for par in free.parameters if par.name in names}
    moving = sorted(str(s) for s in steady.rate.free_symbols & swept)
    if base.steady_rate is None and moving:
        raise PhysicsError(
            f"the steady motion's rate of '{steady.cyclic}' is found from the statics and changes with "
            f"{', '.join(moving)}: a sweep about it "
            "is not supported yet",
            base.steady_span,
            hint=f"give the rate (steady {steady.cyclic}' = w) to sweep about that steady motion, or run "
            "'vibcalc freq --set' at each value",
            source=base.source,
        )
    return _fixed_motion_system(base, free, names, steady.linearization)


def _fixed_motion_system(base: m.Problem, free: m.Problem, names: list[str], lin: Any) -> SweepSystem:
    """M, C, G, K of a linearization about a motion that does not move with the swept parameters."""
    p = tuple(next(par.symbol for par in free.parameters if par.name == name) for name in names)
    values = {par.symbol: par.value for par in free.parameters if par.value is not None}
    M, C, G, K = (X.xreplace(values) for X in (lin.mass_matrix, lin.damping_matrix, lin.gyroscopic_matrix,
                                                lin.stiffness_matrix))  # fmt: skip
    extra = set().union(*(X.free_symbols for X in (M, C, G, K))) - set(p)
    if extra:
        raise PhysicsError(
            f"the linearized system still holds {', '.join(sorted(map(str, extra)))} after the values are put in",
            source=base.source,
        )
    k = len(lin.coordinates)
    q = tuple(sp.Symbol(name, real=True) for name in lin.coordinates)
    zero = tuple(sp.Integer(0) for _ in range(k))
    return SweepSystem(
        coordinates=lin.coordinates,
        parameters=tuple(names),
        q=q,
        p=p,
        mass=M,
        damping=C,
        gyroscopic=G,
        stiffness=K,
        gradient=zero,
        hessian=sp.zeros(k, k),
        equilibrium=tuple(0.0 for _ in range(k)),
        undamped=False,
        key=_digest(M, C, G, K, sp.Tuple(*p)),
        lossless=bool(lin.lossless),
    )


def _symmetric(K: sp.Matrix) -> bool:
    n = K.shape[0]
    return all(sp.expand(K[i, j] - K[j, i]) == 0 for i in range(n) for j in range(i + 1, n))


def compile_matrix(args: tuple, X: sp.Matrix) -> tuple:
    """A matrix of expressions in ``args`` compiled once: (shape, the places of its nonzero entries, one
    numpy function of them all), for :func:`stack_matrix`."""
    entries = [(i, j, X[i, j]) for i in range(X.shape[0]) for j in range(X.shape[1]) if X[i, j] != 0]
    fn = lambdify_numeric(args, [e for _, _, e in entries], modules=numpy_modules(), cse=True) if entries else None
    return X.shape, [(i, j) for i, j, _ in entries], fn


def stack_matrix(compiled: tuple, cols: list, count: int) -> np.ndarray:
    """The ``count`` matrices of a :func:`compile_matrix` result at the argument columns ``cols``."""
    import numpy as np

    shape, where, fn = compiled
    out = np.zeros((count, *shape))
    if fn is not None:
        with np.errstate(all="ignore"):
            for (i, j), value in zip(where, fn(*cols)):
                out[:, i, j] = value
    return out


class Lambdified:
    """The lambdified system: stacked matrices at many (q, p) points at once."""

    def __init__(self, system: SweepSystem):
        args = (*system.q, *system.p)
        self.n = len(system.q)
        self.system = system
        self.matrices = [
            compile_matrix(args, X) for X in (system.mass, system.damping + system.gyroscopic, system.stiffness)
        ]
        self.hess = compile_matrix(args, system.hessian)
        grad = sp.Matrix(system.gradient)
        self.grad = compile_matrix(args, grad)

    stack = staticmethod(stack_matrix)

    def columns(self, qs: np.ndarray, ps: np.ndarray) -> list:
        return [qs[:, i] for i in range(qs.shape[1])] + [ps[:, i] for i in range(ps.shape[1])]

    def at(self, qs: np.ndarray, ps: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        cols = self.columns(qs, ps)
        count = ps.shape[0]
        M, D, K = (self.stack(c, cols, count) for c in self.matrices)
        return M, D, K


_COMPILED: dict[str, Lambdified] = {}


def numeric(system: SweepSystem) -> Lambdified:
    """The lambdified system, compiled once per process (keyed by the expressions' digest)."""
    found = _COMPILED.get(system.key)
    if found is None:
        if len(_COMPILED) >= 8:
            _COMPILED.clear()
        found = _COMPILED[system.key] = Lambdified(system)
    return found


def is_rotation_rate(problem: m.Problem, system: SweepSystem, name: str) -> bool:
    """Whether ``name`` is a rotation rate: it multiplies the time inside a prescribed motion
    (``cos(Omega*t)``), or the gyroscopic matrix depends on it and the mass matrix does not."""
    symbol = next((s for s, n in zip(system.p, system.parameters) if n == name), None)
    if symbol is None:
        return False
    rate = problem.steady_rate
    if rate is not None and rate.has(symbol):  # a steady rate is a rotation rate when it is the parameter
        # itself (steady phi' = Omega), not when it is computed from it (a bicycle's wheel turns at v/rR, v in m/s)
        return sp.expand(rate - symbol) == 0 or sp.expand(rate + symbol) == 0
    if system.gyroscopic.has(symbol) and not system.mass.has(symbol):  # a mass in G (2mΩ) is in M too
        return True
    t = problem.time

    def exprs(obj: Any, depth: int = 0) -> Any:
        if isinstance(obj, sp.Basic):
            yield obj
        elif depth < 6 and isinstance(obj, (list, tuple)):
            for item in obj:
                yield from exprs(item, depth + 1)
        elif depth < 6 and hasattr(obj, "__dataclass_fields__"):
            for name_ in obj.__dataclass_fields__:
                yield from exprs(getattr(obj, name_), depth + 1)

    for e in exprs([*problem.points, *problem.elements]):
        for f in sp.preorder_traversal(e):
            if isinstance(f, (sp.sin, sp.cos)) and f.args[0].has(t) and f.args[0].has(symbol):
                return True
    return False
