"""The periodic linearization of a Floquet sweep in symbols (:class:`PeriodicSystem`, :func:`periodic_system`).

M(t, p), C(t, p) and K(t, p) of the linearization about the equilibrium chosen at the first grid point are built
**once**, in the time and the swept parameters p (every other parameter at its value), with the rates of t in
them and the residual of the equations at rest (zero at every t where the equilibrium holds).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.errors import PhysicsError
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # pragma: no cover
    from vibcalc import model as m


@dataclass(frozen=True)
class PeriodicSystem:
    """M(t, p), C(t, p), K(t, p) about the equilibrium, and the rates of t in them (picklable)."""

    coordinates: tuple[str, ...]
    parameters: tuple[str, ...]
    t: sp.Symbol
    p: tuple  # plain symbols of the swept parameters
    mass: sp.Matrix
    damping: sp.Matrix
    stiffness: sp.Matrix
    rates: tuple  # the angular frequencies of t in the coefficients, in p
    residual: sp.Matrix  # the equations at rest at the equilibrium, less the excitation: zero at every t
    equilibrium: tuple[float, ...]
    line: Any  # the span of the line bringing t in (for refusals)
    key: str = ""

    @property
    def size(self) -> int:
        return len(self.coordinates)


def periodic_system(
    base: m.Problem, free: m.Problem, names: list[str], forms: Any, chosen: Any, deadline: Deadline
) -> PeriodicSystem | None:
    """The periodic linearization about the equilibrium ``chosen`` at the first grid point, in the swept parameters
    (``free``: the problem with them as symbols, ``forms`` its static forms); None when M, C and K do not vary
    with t (a steady rotation: the ordinary sweep)."""
    from vibcalc.analysis.periodic import excitation_at, linear_time_varying, time_line, varies_with_time

    source = base.source
    point = {**chosen.values, **chosen.multipliers}
    values = {k: float(sp.N(v.xreplace(base.values))) for k, v in point.items()}
    t = forms.t
    at = {sym: sp.Float(v) for sym, v in values.items()}
    M, C, K, r = linear_time_varying(forms, at)
    if not any(varies_with_time(X, t, forms.values) for X in (M, C, K)):
        return None
    line = time_line(base, t)
    if forms.lam:
        raise PhysicsError(
            "a Floquet sweep of a system with implicit constraints is not supported yet",
            line,
            hint="write the constraints explicitly, solved for one coordinate",
            source=source,
        )
    residual = r + excitation_at(forms, at)
    p = tuple(next(par.symbol for par in free.parameters if par.name == name) for name in names)
    M, C, K, residual = (X.xreplace(forms.values) for X in (M, C, K, residual))
    allowed = {t, *p}
    for X in (M, C, K, residual):
        extra = X.free_symbols - allowed
        if extra:
            raise PhysicsError(
                f"the linearized system still holds {', '.join(sorted(map(str, extra)))} after the values are put in",
                source=source,
            )
    rates = _rates([M, C, K], t, set(p))
    if rates is None:
        raise PhysicsError(
            "the linearized equations depend on time, but not through sin and cos of a rate times t "
            "for every value of the swept parameters",
            line,
            hint="a Floquet sweep needs coefficients periodic in t (sin and cos of commensurate multiples of t)",
            source=source,
        )
    key = hashlib.sha256("\x00".join(sp.srepr(X) for X in (M, C, K, residual, sp.Tuple(*p))).encode()).hexdigest()
    return PeriodicSystem(
        coordinates=tuple(forms.names),
        parameters=tuple(names),
        t=t,
        p=p,
        mass=M,
        damping=C,
        stiffness=K,
        rates=tuple(rates),
        residual=residual,
        equilibrium=tuple(values.get(str(q), 0.0) for q in forms.q),
        line=line,
        key=key,
    )


def _rates(matrices: list[sp.Matrix], t: sp.Symbol, allowed: set) -> list | None:
    """The rates ω of every sin/cos(ω t + φ) in the matrices (expressions in the swept parameters), or None
    when t appears otherwise."""
    found: list = []
    for matrix in matrices:
        for entry in matrix:
            if not entry.has(t):
                continue
            trig = [f for f in entry.atoms(sp.sin, sp.cos) if f.has(t)]
            for f in trig:
                arg = sp.expand(f.args[0])
                rate = arg.diff(t)
                if rate.has(t) or not rate.free_symbols <= allowed:
                    return None
                if rate not in found:
                    found.append(rate)
            if entry.xreplace({f: sp.Dummy() for f in trig}).has(t):
                return None
    return found
