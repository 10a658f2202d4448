"""Forced response: H(ω) = (K − ω²M + iω(C + G))⁻¹ F̂(ω) under harmonic excitation.

The excitation comes from the file: a harmonic force (``force F0*cos(w*t) on x``,
``force (F0*cos(w*t), 0) at P``) or prescribed support motion (``point S =
(Y*cos(w*t), 0)`` with springs and dampers to it: base excitation). Lagrange's
equations linearized about the equilibrium read M q̈ + (C + G) q̇ + K q = F(t)
with F(t) = −r(t), the residual of :func:`~vibcalc.analysis.floquet.linear_time_varying`
(so the support's spring, damper and inertia terms are all in it). F must be one
harmonic of one frequency symbol Ω (the symbol multiplying t):
F(t) = Re(F̂(Ω) e^{iΩt}), and the steady state is q(t) = Re(X̂ e^{iΩt}),
X̂ = (K − Ω²M + iΩ(C + G))⁻¹ F̂. Each coordinate's amplitude is |X̂ᵢ| and its phase
lag behind cos(Ωt) is φᵢ = −arg X̂ᵢ: qᵢ(t) = |X̂ᵢ| cos(Ωt − φᵢ).

Refused, with the reason: coefficients that vary with t (parametric excitation:
Floquet), an unstable equilibrium (no steady state), several excitation
frequencies or harmonics, a frequency that also changes M, C or K, and parameters
without values. :func:`linear_system` gives the numbers ``--export`` writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.floquet import _explicit, _varies, linear_time_varying
from vibcalc.analysis.forms import StaticForms, static_forms
from vibcalc.analysis.support import test_values, to_numpy
from vibcalc.errors import PhysicsError, UsageError, VibcalcError
from vibcalc.figure import Figure, Marker, Panel, Series

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

DEFAULT_POINTS = 400
MIN_POINTS, MAX_POINTS = 10, 100_000
DECADE = 10.0  # the default range: a decade below the lowest and above the highest natural frequency
OMEGA = sp.Symbol("omega", positive=True)  # the swept frequency in the closed forms


@dataclass(frozen=True)
class Peak:
    """A resonance (local maximum of one coordinate's amplitude) or anti-resonance (minimum), refined."""

    coordinate: str
    kind: str  # resonance, anti-resonance
    omega: float  # rad/s
    amplitude: float  # inf: an undamped resonance
    phase: float | None  # degrees (None where the amplitude is unbounded)


@dataclass(frozen=True)
class SteadyState:
    """The steady-state response at one excitation frequency."""

    omega: float  # rad/s
    amplitude: tuple[float, ...]  # |X̂ᵢ| per coordinate
    phase: tuple[float | None, ...]  # φᵢ in degrees: qᵢ = |X̂ᵢ| cos(Ωt − φᵢ); None for a coordinate at rest
    transmissibility: tuple[float, ...] | None = None  # |X̂ᵢ|/Y under base excitation


@dataclass(frozen=True)
class ForcedSystem:
    """The numbers of M q̈ + (C + G) q̇ + K q = Re(F̂(Ω) e^{iΩt}) in the generalized coordinates."""

    coordinates: tuple[str, ...]
    mass: Any  # numpy (n, n), on the tangent space with implicit constraints
    damping: Any  # C + G
    stiffness: Any
    basis: Any  # N: q = N u (identity without implicit constraints)
    forcing: Any = field(compare=False)  # Ω (array) -> F̂ (len Ω, n) complex, in the generalized coordinates

    def amplitudes(self, omega: Any) -> Any:
        """X̂ for each frequency of ``omega`` (rad/s): complex array (len ω, n); inf where singular."""
        import numpy as np

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        F = self.forcing(w)  # (len w, n)
        N = self.basis
        Z = self.stiffness[None] - w[:, None, None] ** 2 * self.mass[None] + 1j * w[:, None, None] * self.damping[None]
        rhs = F @ N  # Nᵀ F̂ for each ω (row vectors)
        try:
            u = np.linalg.solve(Z, rhs[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:
            u = np.empty_like(rhs)
            for k in range(len(w)):
                try:
                    u[k] = np.linalg.solve(Z[k], rhs[k])
                except np.linalg.LinAlgError:
                    u[k] = np.inf
        return u @ N.T

    def steady_state(self, omega: float, support: float | None = None) -> SteadyState:
        """|X̂ᵢ| and φᵢ at one frequency (and the transmissibility, given the support's amplitude)."""
        import numpy as np

        X = self.amplitudes([omega])[0]
        amplitude = tuple(float(a) for a in np.abs(X))
        largest = max(amplitude, default=0.0)
        # a coordinate standing still (an absorber's main mass) has no phase, only round-off
        phase = tuple(_phase(x) if abs(x) > 1e-12 * largest else None for x in X)
        trans = tuple(a / support for a in amplitude) if support else None
        return SteadyState(float(omega), amplitude, phase, trans)


@dataclass(frozen=True)
class Response:
    """The frequency response of every coordinate over a log-spaced range, with its peaks."""

    coordinates: tuple[str, ...]
    frequency: str  # the file's frequency symbol (the one multiplying t)
    kind: str  # force, base, force and base
    lines: tuple[str, ...]  # the file's lines that bring the excitation in
    omega: tuple[float, ...]  # rad/s, log-spaced
    amplitude: tuple[tuple[float, ...], ...]  # [coordinate][point]
    phase: tuple[tuple[float, ...], ...]  # degrees, lag behind cos(Ωt)
    natural: tuple[float, ...]  # the natural frequencies (rad/s) of the modes, as freq gives them
    damped: bool
    peaks: tuple[Peak, ...]
    forcing: SteadyState | None  # at the file's own frequency, when it has a value
    support_amplitude: float | None = None  # Y, under base excitation by one support
    transmissibility: tuple[tuple[float, ...], ...] | None = None  # |X̂ᵢ|/Y [coordinate][point]
    closed_form: tuple[sp.Expr, sp.Expr | None] | None = None  # 1 DOF: |X̂|(ω) and φ(ω)
    system: ForcedSystem | None = field(default=None, compare=False, repr=False)


def _phase(x: complex) -> float:
    """The lag −arg(x) in degrees, in (−180, 180]."""
    if not math.isfinite(abs(x)) or x == 0:
        return 0.0
    lag = -math.degrees(math.atan2(x.imag, x.real))
    return 180.0 if lag <= -180.0 else lag + 0.0  # + 0.0: no −0


# ---- the excitation -------------------------------------------------------------------------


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
            point = test_values(rest.xreplace({W: omega, t: time}), values)
            size = max(size, *(abs(complex(e.xreplace(point).evalf())) for e in column.xreplace({W: omega, t: time})))
            if any(abs(complex(e.xreplace(point).evalf())) > 1e-9 * size for e in rest.xreplace({W: omega, t: time})):
                return A - sp.I * B, False
    return A - sp.I * B, True


def support_points(problem: Any, t: sp.Symbol) -> list:
    """(point, components) of the points that move with t and hold no coordinate: moving supports."""
    moving = []
    coordinates = {c.symbol for c in problem.coordinates}
    for point in problem.points:
        comps = point.position.components if hasattr(point.position, "components") else (point.position,)
        if any(hasattr(c, "has") and c.has(t) for c in comps):
            if not any(c.has(*coordinates) for c in comps if hasattr(c, "has")):
                moving.append((point, comps))
    return moving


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
    lines = tuple(e.text for e in problem.elements if any(_timed(v, t) for v in _element_values(e))) + tuple(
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
            "numbers need values for: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set",
            source=source,
        )
    support = None
    if len(moving) == 1:
        comps = [_basic(c).xreplace(values).xreplace({symbol: W / scale}) for c in moving[0][1]]
        centred = sp.Matrix(comps) - (sp.Matrix(comps).xreplace({t: 0}) + sp.Matrix(comps).xreplace({t: sp.pi / W})) / 2
        hat, ok = _harmonic(centred, t, W, {})
        moving_parts = [h for h in hat if h != 0]
        if ok and len(moving_parts) == 1 and not (moving_parts[0].free_symbols - {W}):
            support = moving_parts[0].xreplace({W: OMEGA})
    forced = any(isinstance(e, _force_types()) for e in problem.elements if e.text in lines)
    prescribed = moving or any(
        any(_explicit(c, t) for c in getattr(p.position, "components", (p.position,))) for p in problem.points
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
    if any(_varies(X, t, values) for X in matrices):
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


def mean_forms(forms: StaticForms, problem: Any) -> StaticForms | None:
    """The forms with the moving supports held at their mean positions (None without moving supports).

    A support ``point S = (Y*cos(w*t), 0)`` moves the static equations with t: the equilibrium to vibrate
    about is the one of the mean support (every sin and cos of t alone replaced by its mean, 0), and the
    motion about it is the excitation. The energies stay the file's own (a spring's natural length is the
    one of the file's reference configuration); the analysis then checks that Lagrange's equations
    linearized there have constant M, C, K (else it refuses).
    """
    from dataclasses import fields, replace

    t = forms.t
    if not support_points(problem, problem.time):
        return None
    q = set(forms.q)
    mapping: dict = {}

    def collect(value: Any) -> None:
        if isinstance(value, (tuple, list)):
            for v in value:
                collect(v)
        elif hasattr(value, "atoms"):
            for f in value.atoms(sp.sin, sp.cos):
                if f.has(t) and not f.free_symbols & q:
                    mapping[f] = sp.Integer(0)

    def still(value: Any) -> Any:
        if isinstance(value, tuple):
            return tuple(still(v) for v in value)
        if isinstance(value, dict):
            return {k: still(v) for k, v in value.items()}
        return value.xreplace(mapping) if hasattr(value, "xreplace") else value

    changed: tuple[str, ...] = ("inertial", "kinetic_user", "T0", "linear_b", "potential", "dissipation")
    changed += ("static_loads", "forces", "gradient", "hessian", "jacobians")
    for name in changed:
        collect(getattr(forms, name))
    if not mapping:
        return None
    names = {f.name for f in fields(forms)}
    return replace(forms, **{name: still(getattr(forms, name)) for name in changed if name in names})


def _basic(value: Any) -> Any:
    """A model's number or expression as a sympy object (a point's component may be a plain 0)."""
    if isinstance(value, sp.Basic):
        return value
    return sp.Integer(value) if isinstance(value, int) else sp.Float(value)


def _timed(expr: Any, t: sp.Symbol) -> bool:
    """Whether ``expr`` contains t other than through the coordinates and their rates."""
    if not hasattr(expr, "has") or not expr.has(t):
        return False
    rates = {d: sp.Dummy() for d in expr.atoms(sp.Derivative)}
    return _explicit(expr.xreplace(rates), t)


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


# ---- the response -------------------------------------------------------------------------------


def _numbers(matrix: sp.Matrix, values: dict, what: str, source: Any) -> Any:
    try:
        return to_numpy(matrix, values)
    except VibcalcError as exc:
        raise PhysicsError(f"{what}: {exc.message}", hint=exc.hint, source=source) from None


def forced_system(analysis: Analysis) -> tuple[ForcedSystem, Excitation, Analysis]:
    """The numbers of the forced linear system about the analysed equilibrium (refusals: see the module)."""
    import numpy as np

    problem = analysis.problem
    source = problem.source
    if analysis.steady is not None:
        raise PhysicsError(
            "a forced response about a steady motion ('steady') is not supported",
            problem.steady_span,
            source=source,
        )
    if analysis.time_variation.kind == "periodic":
        raise PhysicsError(
            "the linearized M, C or K vary with time (parametric excitation): there is no frequency response",
            hint="'vibcalc freq' gives the Floquet multipliers of this system",
            source=source,
        )
    found = excitation(analysis)
    lin = analysis.linearization
    values = {k: v for k, v in analysis.values.items() if k != found.symbol}
    M = _numbers(lin.mass_matrix, analysis.values, "the mass matrix", source)
    C = _numbers(lin.damping_matrix + lin.gyroscopic_matrix, analysis.values, "the damping matrix", source)
    K = _numbers(lin.stiffness_matrix, analysis.values, "the stiffness matrix", source)
    n_full = len(analysis.forms.q)
    N = (
        _numbers(lin.tangent_basis, analysis.values, "the constraints' tangent basis", source)
        if lin.tangent_basis is not None
        else np.eye(n_full)
    )
    if analysis.dynamic_stability == "unstable":
        raise PhysicsError(
            "the equilibrium is unstable: a forced motion about it has no steady state",
            hint="study a stable equilibrium with 'about'",
            source=source,
        )
    F = sp.lambdify(OMEGA, list(found.amplitude.xreplace(values)), "numpy")

    def forcing(w: Any) -> Any:
        columns = [np.broadcast_to(np.asarray(c, dtype=complex), w.shape) for c in F(w)]
        return np.stack(columns, axis=1)

    names = tuple(str(q) for q in analysis.forms.q)
    return ForcedSystem(names, M, C, K, N, forcing), found, analysis


def _grid(start: float, stop: float, points: int) -> Any:
    import numpy as np

    return np.geomspace(start, stop, points)


def _refine(system: ForcedSystem, j: int, lo: float, hi: float, sign: float) -> float:
    """The frequency in [lo, hi] where |X̂ⱼ| is largest (sign −1) or smallest (sign +1), by bounded Brent."""
    import numpy as np
    from scipy.optimize import minimize_scalar

    def objective(w: float) -> float:
        a = float(np.abs(system.amplitudes([w])[0][j]))
        if sign < 0:
            return -math.log(a) if a > 0 else math.inf
        return a

    found = minimize_scalar(objective, bounds=(lo, hi), method="bounded", options={"xatol": 1e-11 * hi})
    return float(found.x)


def _peaks(system: ForcedSystem, omega: Any, amplitude: Any, natural: tuple, damped: bool) -> list[Peak]:
    import numpy as np

    peaks: list[Peak] = []
    for j, name in enumerate(system.coordinates):
        a = amplitude[:, j]
        scale = float(np.max(a[np.isfinite(a)], initial=0.0))
        if scale == 0.0:
            continue
        for k in range(1, len(a) - 1):
            if damped and a[k] > a[k - 1] and a[k] >= a[k + 1]:
                w = _refine(system, j, float(omega[k - 1]), float(omega[k + 1]), -1.0)
                s = system.steady_state(w)
                peaks.append(Peak(name, "resonance", w, s.amplitude[j], s.phase[j]))
            elif a[k] < a[k - 1] and a[k] <= a[k + 1] and a[k] < 0.5 * max(a[k - 1], a[k + 1]):
                w = _refine(system, j, float(omega[k - 1]), float(omega[k + 1]), 1.0)
                s = system.steady_state(w)
                peaks.append(Peak(name, "anti-resonance", w, s.amplitude[j], s.phase[j]))
    if not damped:  # undamped: the resonances are the natural frequencies, unbounded where excited
        lo, hi = float(omega[0]), float(omega[-1])
        for w in natural:
            if not lo <= w <= hi:
                continue
            near = np.abs(system.amplitudes([w * (1 - 1e-7), w * (1 + 1e-7)]))
            far = np.abs(system.amplitudes([w * 0.9, w * 1.1]))
            for j, name in enumerate(system.coordinates):
                if np.min(near[:, j]) > 1e4 * max(float(np.max(far[:, j])), 1e-300):
                    peaks.append(Peak(name, "resonance", float(w), math.inf, None))
    order = {name: i for i, name in enumerate(system.coordinates)}
    return sorted(peaks, key=lambda p: (order[p.coordinate], p.omega))


def _closed_form(analysis: Analysis, found: Excitation) -> tuple[sp.Expr, sp.Expr | None] | None:
    """1 DOF: |X̂| = |F̂|/√((k − mω²)² + (cω)²), φ = atan2(cω, k − mω²) (− arg F̂)."""
    lin = analysis.linearization
    if lin.mass_matrix.shape != (1, 1) or lin.tangent_basis is not None:
        return None
    m, c, k = (X[0, 0] for X in (lin.mass_matrix, lin.damping_matrix + lin.gyroscopic_matrix, lin.stiffness_matrix))
    forms = analysis.forms
    if not forms.symbolic:
        return None
    # the amplitude from the symbolic forms (the values were put in for the numbers: take them out again)
    F = found.symbolic[0]
    re, im = sp.re(F), sp.im(F)
    size = sp.sqrt(sp.expand(re**2 + im**2)) if im != 0 else sp.Abs(re)
    if size.has(sp.re, sp.im):
        return None
    magnitude = size / sp.sqrt((k - m * OMEGA**2) ** 2 + (c * OMEGA) ** 2)
    phase = sp.atan2(c * OMEGA, k - m * OMEGA**2) if im == 0 and (re.is_positive or re.is_number and re > 0) else None
    return magnitude, phase


def _natural(analysis: Analysis) -> tuple[float, ...]:
    """The natural frequencies of the vibrating modes (undamped ω_n where known), rad/s."""
    out = []
    for md in analysis.modes:
        w = md.omega_n if md.omega_n is not None else (md.omega if md.kind == "oscillatory" else None)
        if w is not None and w > 0:
            out.append(float(w))
    return tuple(out)


def forced_response(
    analysis: Analysis,
    start: float | None = None,
    stop: float | None = None,
    points: int = DEFAULT_POINTS,
) -> Response:
    """The frequency response about the analysed equilibrium over [start, stop] rad/s, log-spaced.

    The default range is a decade below the lowest natural frequency to a decade above the highest
    (and the file's own forcing frequency inside it).
    """
    import numpy as np

    if not MIN_POINTS <= points <= MAX_POINTS:
        raise UsageError(f"--points must be between {MIN_POINTS} and {MAX_POINTS} (got {points})")
    system, found, analysis = forced_system(analysis)
    natural = _natural(analysis)
    own = analysis.values.get(found.symbol)
    own_omega = float(own * found.scale) if own is not None and not _basic(own).free_symbols else None
    around = [w for w in natural if w > 0] + ([own_omega] if own_omega else [])
    if (start is None or stop is None) and not around:
        raise UsageError("no natural frequency to centre the range on: give --from and --to (rad/s)")
    lo = start if start is not None else min(around) / DECADE
    hi = stop if stop is not None else max(around) * DECADE
    if start is not None and stop is None and hi <= lo:
        hi = lo * DECADE**2
    if stop is not None and start is None and lo >= hi:
        lo = hi / DECADE**2
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise UsageError(f"the range must satisfy 0 < --from < --to (got {lo:g} to {hi:g} rad/s)")
    omega = _grid(lo, hi, points)
    X = system.amplitudes(omega)
    amplitude = np.abs(X)
    phase = np.vectorize(_phase, otypes=[float])(X)
    damped = bool(np.any(system.damping + system.damping.T != 0))  # dissipation, not G alone
    peaks = _peaks(system, omega, amplitude, natural, damped)
    support = None
    trans = None
    if found.kind == "base" and found.support is not None:
        Y = sp.lambdify(OMEGA, found.support, "numpy")
        size = np.abs(np.broadcast_to(np.asarray(Y(omega), dtype=complex), omega.shape))
        if np.all(size > 0) and np.allclose(size, size[0], rtol=1e-12):
            support = float(size[0])
            trans = tuple(tuple(float(x) for x in amplitude[:, j] / support) for j in range(amplitude.shape[1]))
    forcing = system.steady_state(own_omega, support) if own_omega else None
    return Response(
        coordinates=system.coordinates,
        frequency=str(found.symbol),
        kind=found.kind,
        lines=found.lines,
        omega=tuple(float(w) for w in omega),
        amplitude=tuple(tuple(float(x) for x in amplitude[:, j]) for j in range(amplitude.shape[1])),
        phase=tuple(tuple(float(x) for x in phase[:, j]) for j in range(phase.shape[1])),
        natural=natural,
        damped=damped,
        peaks=tuple(peaks),
        forcing=forcing,
        support_amplitude=support,
        transmissibility=trans,
        closed_form=_closed_form(analysis, found),
        system=system,
    )


def response_figure(result: Response) -> Figure:
    """The Bode plot: amplitude against ω (log-log) and phase lag against ω, one curve per coordinate."""
    magnitude = tuple(
        Series(name, result.omega, amp) for name, amp in zip(result.coordinates, result.amplitude) if max(amp) > 0
    )
    phase = tuple(Series(name, result.omega, ph) for name, ph in zip(result.coordinates, result.phase))
    markers = tuple(Marker(p.omega, f"{p.kind} {p.coordinate}") for p in result.peaks if p.kind == "resonance")
    panels = [
        Panel("amplitude", "ω [rad/s]", "|X|", magnitude, logx=True, logy=True, markers=markers),
        Panel("phase", "ω [rad/s]", "φ [deg]", phase, logx=True),
    ]
    if result.transmissibility is not None:
        series = tuple(Series(name, result.omega, tr) for name, tr in zip(result.coordinates, result.transmissibility))
        panels.append(Panel("transmissibility", "ω [rad/s]", "|X|/Y", series, logx=True, logy=True))
    return Figure(f"frequency response ({result.frequency} swept)", tuple(panels))


# ---- the exported linear system ------------------------------------------------------------------


@dataclass(frozen=True)
class LinearSystem:
    """M, C, G, K at the equilibrium, the state-space A (and B for harmonic forces) as numbers."""

    coordinates: tuple[str, ...]  # the rows of M, C, G, K (u1, u2... on a constraint's tangent space)
    equilibrium: tuple[tuple[str, float], ...]  # the generalized coordinates' values there
    mass: Any
    damping: Any
    gyroscopic: Any
    stiffness: Any
    state: Any | None  # A of x' = A x + B u, x = (q, q'); None when M is singular
    inputs: Any | None = None  # B, u = (cos Ωt, sin Ωt) at the file's frequency
    frequency: float | None = None  # Ω of B, rad/s


def linear_system(analysis: Analysis) -> LinearSystem:
    """The numbers of the linearization for export; refuses a matrix with symbols and no values."""
    import numpy as np

    lin = analysis.linearization
    source = analysis.problem.source
    values = analysis.values

    def numbers(matrix: sp.Matrix, name: str) -> Any:
        try:
            return to_numpy(matrix, values)
        except VibcalcError as exc:
            raise PhysicsError(
                f"cannot export {name}: it is symbolic ({exc.message.removeprefix('numbers need ')})",
                hint="give the parameters values (in the file or with --set) to export numbers",
                source=source,
            ) from None

    M = numbers(lin.mass_matrix, "M")
    C = numbers(lin.damping_matrix, "C")
    G = numbers(lin.gyroscopic_matrix, "G")
    K = numbers(lin.stiffness_matrix, "K")
    eq = []
    for q, value in analysis.search.chosen.values.items():
        try:
            eq.append((str(q), float(_basic(value).xreplace(values))))
        except TypeError:
            raise PhysicsError(
                f"cannot export the equilibrium: {q} = {sp.sstr(value)} is symbolic",
                hint="give the parameters values (in the file or with --set) to export numbers",
                source=source,
            ) from None
    n = M.shape[0]
    A = B = None
    frequency = None
    if n and np.linalg.matrix_rank(M) == n:
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ (C + G)]])
        found = None
        if analysis.time_variation.kind == "forced":
            try:
                found = excitation(analysis)
            except VibcalcError:  # not one harmonic: no B
                found = None
        own = values.get(found.symbol) if found is not None else None
        if found is not None and own is not None:
            frequency = float(own * found.scale)
            F = np.array([complex(e) for e in found.amplitude.xreplace({OMEGA: frequency})])
            if lin.tangent_basis is not None:
                F = numbers(lin.tangent_basis, "the tangent basis").T @ F
            lower = np.stack([Minv @ F.real, -(Minv @ F.imag)], axis=1)
            B = np.vstack([np.zeros((n, 2)), lower])
    return LinearSystem(tuple(lin.coordinates), tuple(eq), M, C, G, K, A, B, frequency)
