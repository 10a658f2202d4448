"""The harmonic excitation of a file, read from Lagrange's equations linearized about the equilibrium.

The excitation comes from the file: a harmonic force (``force F0*cos(w*t) on x``,
``force (F0*cos(w*t), 0) at P``) or prescribed support motion (``point S =
(Y*cos(w*t), 0)`` with springs and dampers to it: base excitation). Lagrange's
equations linearized about the equilibrium read M q̈ + (C + G) q̇ + K q = F(t)
with F(t) = −r(t), the residual of :func:`~vibcalc.analysis.periodic.linear_time_varying`
(so the support's spring, damper and inertia terms are all in it). F must be one
harmonic of one frequency symbol Ω (the symbol multiplying t): F(t) = Re(F̂(Ω) e^{iΩt}).

Refused, with the reason: coefficients that vary with t (parametric excitation), several
excitation frequencies or harmonics, a frequency that also changes M, C or K, and amplitudes
with parameters without values. :func:`~vibcalc.analysis.moving_supports.mean_forms` holds a moving
support at its mean for the equilibrium search.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.forms import static_forms
from vibcalc.analysis.moving_supports import support_points
from vibcalc.analysis.periodic import has_explicit_time, linear_time_varying, varies_with_time
from vibcalc.analysis.support import test_values
from vibcalc.errors import PhysicsError

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

OMEGA = sp.Symbol("omega", positive=True)  # the swept frequency in the closed forms


@dataclass(frozen=True)
class Excitation:
    """F(t) = Re(F̂(Ω) e^{iΩt}): the frequency symbol and F̂ as expressions of ``OMEGA``."""

    symbol: sp.Symbol  # the file's frequency symbol s (Ω = scale·s)
    scale: sp.Expr  # Ω = scale·s
    amplitude: sp.Matrix  # F̂(ω) in the generalized coordinates, with the other parameters' values
    symbolic: sp.Matrix  # F̂(ω) in the parameters' symbols (for the closed form)
    kind: str
    lines: tuple[str, ...]
    support: sp.Expr | None  # the complex amplitude of the one moving support, when there is one


def _rates(expr: sp.Expr, t: sp.Symbol) -> set:
    """The rates Ω of every sin(Ωt + φ) and cos(Ωt + φ) of the forcing (refuses any other t)."""
    rates = set()
    trig = [f for f in expr.atoms(sp.sin, sp.cos) if f.has(t)]
    for f in trig:
        arg = sp.expand(f.args[0])
        rate = arg.diff(t)
        if arg.diff(t, 2) != 0 or rate == 0 or rate.has(t):
            raise PhysicsError(
                "the excitation is not harmonic in t: a sin or cos of something other than Ω·t + φ",
                hint="a frequency response needs harmonic excitation, like F0*cos(w*t)",
            )
        rates.add(-rate if rate.could_extract_minus_sign() else rate)
    if expr.xreplace({f: sp.Dummy() for f in trig}).has(t):
        raise PhysicsError(
            "the excitation depends on t other than through sin and cos",
            hint="a frequency response needs harmonic excitation, like F0*cos(w*t)",
        )
    return rates


def _harmonic(column: sp.Matrix, t: sp.Symbol, W: sp.Symbol, values: dict) -> tuple[sp.Matrix, bool]:
    """(A − iB, True) when ``column`` = A cos(Wt) + B sin(Wt) exactly (checked at sample points)."""
    A = column.xreplace({t: sp.Integer(0)})
    B = column.xreplace({t: sp.pi / (2 * W)})
    rest = column - A * sp.cos(W * t) - B * sp.sin(W * t)
    size = 1.0
    for omega in (0.7390851, 2.3, 17.0):
        for time in (0.1, 0.45, 1.3, 2.9):
            point = test_values(column.xreplace({W: omega, t: time}), values)  # rest's symbols are column's
            size = max(size, *(abs(complex(e.xreplace(point).evalf())) for e in column.xreplace({W: omega, t: time})))
            if any(abs(complex(e.xreplace(point).evalf())) > 1e-9 * size for e in rest.xreplace({W: omega, t: time})):
                return A - sp.I * B, False
    return A - sp.I * B, True


def excitation(analysis: Analysis) -> Excitation:
    """The harmonic excitation of the file at the analysed equilibrium, or a refusal saying why not."""
    problem = analysis.problem
    source = problem.source
    mean = analysis
    forms = analysis.forms
    t = forms.t
    if not forms.symbolic:  # the frequency symbol must stay a symbol: the forms again, without values
        forms = static_forms(analysis.mech, True, analysis.deadline)
    chosen = mean.search.chosen
    point = {**chosen.values, **chosen.multipliers}
    M, C, K, r = linear_time_varying(forms, point)
    _same_coefficients((M, C, K), mean, t, source)
    force = -r
    rates = _rates(force, t) if force.has(t) else set()
    moving = support_points(problem, t)
    lines = tuple(e.text for e in problem.elements if any(has_explicit_time(v, t) for v in _element_values(e))) + tuple(
        f"point {p.name}" for p, _ in moving
    )
    if not rates:
        raise PhysicsError(
            "nothing forces the system harmonically: no force or support motion depends on t",
            hint="write the excitation in the file, like 'force F0*cos(w*t) on x' or "
            "'point S = (Y*cos(w*t), 0)' with a spring to S",
            source=source,
        )
    if len(rates) > 1:
        names = ", ".join(sorted(sp.sstr(r) for r in rates))
        raise PhysicsError(
            f"the excitation has several frequencies ({names}): a frequency response needs one",
            hint="the response is linear: analyse each frequency in its own file and add the results",
            source=source,
        )
    rate = rates.pop()
    free = rate.free_symbols
    if len(free) != 1:
        raise PhysicsError(
            f"the excitation frequency {sp.sstr(rate)} is not one parameter: it cannot be swept",
            hint="name the frequency as a parameter, like 'parameters: w = 15' and 'force F0*cos(w*t) on x'",
            source=source,
        )
    (symbol,) = free
    scale = rate / symbol
    if scale.free_symbols or not scale.is_number:
        raise PhysicsError(
            f"the excitation frequency {sp.sstr(rate)} is not a multiple of one parameter", source=source
        )
    values = {k: v for k, v in problem.values.items() if k != symbol}
    W = sp.Dummy("W", positive=True)
    column = force.xreplace(values).xreplace({symbol: W / scale})
    amplitude, ok = _harmonic(column, t, W, {})
    if not ok:
        raise PhysicsError(
            "the excitation is not one harmonic: it has a constant part or several multiples of the frequency",
            hint="a frequency response needs F(t) = A cos(Ωt) + B sin(Ωt); split other parts into files",
            source=source,
        )
    probe = amplitude.xreplace(test_values(amplitude, {}))
    if all(abs(complex(e.evalf())) < 1e-300 for e in probe):
        raise PhysicsError(
            "nothing forces the system harmonically: the time-dependent terms cancel at the equilibrium",
            hint="write the excitation in the file, like 'force F0*cos(w*t) on x'",
            source=source,
        )
    for X in (M, C, K):
        if X.has(symbol):
            raise PhysicsError(
                f"the excitation frequency {symbol} also changes M, C or K (a rotation rate?): "
                "sweeping it changes the system, not only the forcing",
                hint="'vibcalc sweep' varies a parameter of the system",
                source=source,
            )
    missing = sorted(str(s) for s in amplitude.free_symbols - {W})
    if missing:
        raise PhysicsError(
            "the response's amplitudes need values for: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set " + " ".join(f"{n}=..." for n in missing),
            source=source,
        )
    support = None
    if len(moving) == 1:
        comps = [as_sympy(c).xreplace(values).xreplace({symbol: W / scale}) for c in moving[0][1]]
        centred = sp.Matrix(comps) - (sp.Matrix(comps).xreplace({t: 0}) + sp.Matrix(comps).xreplace({t: sp.pi / W})) / 2
        hat, ok = _harmonic(centred, t, W, {})
        moving_parts = [h for h in hat if h != 0]
        if ok and len(moving_parts) == 1 and not (moving_parts[0].free_symbols - {W}):
            support = moving_parts[0].xreplace({W: OMEGA})
    forced = any(isinstance(e, _force_types()) for e in problem.elements if e.text in lines)
    prescribed = moving or any(
        any(has_explicit_time(c, t) for c in getattr(p.position, "components", (p.position,))) for p in problem.points
    )
    kind = "force and base" if forced and prescribed else ("base" if prescribed else "force")
    symbolic, _ = _harmonic(force.xreplace({symbol: W / scale}), t, W, values)
    return Excitation(
        symbol, scale, amplitude.xreplace({W: OMEGA}), symbolic.xreplace({W: OMEGA}), kind, lines, support
    )


def _same_coefficients(matrices: tuple, mean: Analysis, t: sp.Symbol, source: Any) -> None:
    """Refuse unless Lagrange's linearized M(t), C(t), K(t) are constant and those of ``mean``."""
    import numpy as np

    values = mean.values
    if any(varies_with_time(X, t, values) for X in matrices):
        raise PhysicsError(
            "the linearized M, C or K vary with time (parametric excitation): there is no frequency response",
            hint="'vibcalc freq' analyses periodic coefficients (Floquet multipliers) when the equilibrium is fixed",
            source=source,
        )
    lin = mean.linearization
    if lin.tangent_basis is not None:
        return  # the tangent-space matrices are checked by the analysis itself
    ours = (lin.mass_matrix, lin.damping_matrix + lin.gyroscopic_matrix, lin.stiffness_matrix)
    for theirs, mine in zip(matrices, ours):
        difference = (theirs.xreplace({t: 0}) - mine).xreplace(values)
        both = (mine.xreplace(values), difference)
        point = test_values(sp.Matrix.hstack(*both), {})
        scale, gap = (np.abs(np.array(X.xreplace(point).evalf(), dtype=complex)).max(initial=0.0) for X in both)
        if gap > 1e-8 * max(scale, 1e-300):
            raise PhysicsError(
                "the moving support adds terms to the linearized equations that this analysis leaves out",
                hint="a frequency response needs constant M, C, K about a fixed equilibrium",
                source=source,
            )


def as_sympy(value: Any) -> Any:
    """A model's number or expression as a sympy object (a point's component may be a plain 0)."""
    if isinstance(value, sp.Basic):
        return value
    return sp.Integer(value) if isinstance(value, int) else sp.Float(value)


def _force_types() -> tuple:
    from vibcalc import model as m

    return (m.Force, m.PointForce, m.Moment)


def _element_values(element: Any) -> list:
    out = []
    for value in vars(element).values():
        if hasattr(value, "components"):
            out.extend(value.components)
        elif hasattr(value, "has"):
            out.append(value)
    return out
