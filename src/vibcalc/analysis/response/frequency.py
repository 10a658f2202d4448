"""The frequency response: H(ω) = (K − ω²M + iω(C + G))⁻¹ F̂(ω) over a range, and its refined peaks.

With the excitation F(t) = Re(F̂(Ω) e^{iΩt}) (:mod:`vibcalc.analysis.response.excitation`), the steady state is
q(t) = Re(X̂ e^{iΩt}), X̂ = (K − Ω²M + iΩ(C + G))⁻¹ F̂. Each coordinate's amplitude is |X̂ᵢ| and its phase
lag behind cos(Ωt) is φᵢ = −arg X̂ᵢ: qᵢ(t) = |X̂ᵢ| cos(Ωt − φᵢ). Resonances and anti-resonances are
refined from the grid by bounded Brent; undamped resonances are the natural frequencies.

Refused, with the reason (beside the excitation's own refusals): a steady motion, coefficients that vary
with t (Floquet), an unstable equilibrium (no steady state), and matrices with parameters without values.

Why it is over 400 lines: the grid, the refined extrema (maxima and minima) and the bounds of their ω,
amplitude and lag are one computation on one :class:`ForcedSystem`, whose private evaluation of X̂ and d|X|²/dω
they share; split, the pieces would reach into each other's internals.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.response.excitation import OMEGA, Excitation, as_sympy, excitation
from vibcalc.analysis.support import lambdify_numeric, numpy_modules, to_numpy
from vibcalc.errors import PhysicsError, UsageError, VibcalcError

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

DEFAULT_POINTS = 400
MIN_POINTS, MAX_POINTS = 10, 100_000
DECADE = 10.0  # the default range: a decade below the lowest and above the highest natural frequency


@dataclass(frozen=True)
class Peak:
    """A resonance (local maximum of one coordinate's amplitude) or anti-resonance (minimum), refined."""

    coordinate: str
    kind: str  # resonance, anti-resonance (a minimum of amplitude 0), minimum, peak
    omega: float  # rad/s
    amplitude: float  # inf: an undamped resonance
    phase: float | None  # degrees (None where the amplitude is unbounded, or 0)
    # bounds on each number's error, where known (a lumped system's damped peaks and anti-resonances)
    omega_error: float | None = None
    amplitude_error: float | None = None
    phase_error: float | None = None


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
    forcing_slope: Any = field(default=None, compare=False)  # Ω (array) -> dF̂/dΩ, as ``forcing``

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

    def amplitude_bounds(self, omega: Any, X: Any) -> Any:
        """A bound on the round-off of each X̂ (``X`` from :meth:`amplitudes` at ``omega``): the solve's
        backward error 8·n·ε‖Z‖ (the matrices' own rounding included) through κ(Z), times ‖X̂‖; (len ω,)."""
        import numpy as np

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        Z = self.stiffness[None] - w[:, None, None] ** 2 * self.mass[None] + 1j * w[:, None, None] * self.damping[None]
        n = max(Z.shape[-1], 1)
        with np.errstate(all="ignore"):
            kappa = np.linalg.cond(Z) if Z.shape[-1] else np.ones(len(w))
        size = np.max(np.abs(np.atleast_2d(X)), axis=1, initial=0.0)
        return 8 * n * np.finfo(float).eps * np.where(np.isfinite(kappa), kappa, np.inf) * size

    def steady_state(self, omega: float, support: float | None = None) -> SteadyState:
        """|X̂ᵢ| and φᵢ at one frequency (and the transmissibility, given the support's amplitude)."""
        X = self.amplitudes([omega])[0]
        return steady_state_of(X, omega, support, float(self.amplitude_bounds([omega], X[None])[0]))


def steady_state_of(X: Any, omega: float, support: float | None = None, bound: float | None = None) -> SteadyState:
    """The :class:`SteadyState` of the complex amplitudes ``X`` (one a coordinate) at ``omega``: |X̂ᵢ|, the
    phase lags (None for a coordinate at rest: only round-off), and |X̂ᵢ|/Y given the support's Y.
    ``bound``: the round-off of each X̂ (:meth:`ForcedSystem.amplitude_bounds`), below which |X̂ᵢ| is rest
    and within which of 0 or 180° a phase is that (:func:`supported_phase`); else 1e-12 of the largest."""
    import numpy as np

    amplitude = tuple(float(a) for a in np.abs(X))
    largest = max(amplitude, default=0.0)
    at_rest = max(1e-12 * largest, bound or 0.0)
    # a coordinate standing still (an absorber's main mass) has no phase, only round-off
    phase = tuple(supported_phase(x, bound or 0.0) if abs(x) > at_rest else None for x in X)
    trans = tuple(a / support for a in amplitude) if support else None
    return SteadyState(float(omega), amplitude, phase, trans)


def supported_phase(x: complex, bound: float) -> float:
    """The lag of ``x`` (:func:`_phase`) where ``bound`` (its round-off, < |x|) moves it; within that of 0°
    or 180° it is that: a phase of 1.2e-15° is round-off of 0.

    >>> supported_phase(1 + 1e-17j, 1e-15), supported_phase(-1 + 1e-17j, 1e-15), round(supported_phase(1j, 1e-15), 9)
    (0.0, 180.0, -90.0)
    """
    lag = _phase(x)
    spread = math.degrees(math.asin(min(1.0, bound / abs(x)))) if abs(x) > 0 else 180.0
    if abs(lag) <= spread:
        return 0.0
    return 180.0 if 180.0 - abs(lag) <= spread else lag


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
    # the coordinates that are angles: their |X̂ᵢ|/Y (rad/m) is a frequency response, not a transmissibility
    angles: tuple[str, ...] = ()
    closed_form: tuple[sp.Expr, sp.Expr | None] | None = None  # 1 DOF: |X̂|(ω) and φ(ω)
    system: ForcedSystem | None = field(default=None, compare=False, repr=False)


def _angles(analysis: Analysis, coordinates: tuple[str, ...]) -> tuple[str, ...]:
    """The coordinates used as angles (θ over a support's Y in metres is no like-over-like ratio)."""
    from vibcalc.lang.validate import angle_coordinates

    angles = angle_coordinates(analysis.mech.problem)
    return tuple(name for name in coordinates if name in angles)


def _phase(x: complex) -> float:
    """The lag −arg(x) in degrees, in (−180, 180]."""
    if not math.isfinite(abs(x)) or x == 0:
        return 0.0
    lag = -math.degrees(math.atan2(x.imag, x.real))
    return 180.0 if lag <= -180.0 else lag + 0.0  # + 0.0: no −0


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
    amplitude = found.amplitude.xreplace(values)
    F = lambdify_numeric(OMEGA, list(amplitude), numpy_modules())
    dF = lambdify_numeric(OMEGA, list(amplitude.diff(OMEGA)), numpy_modules())

    def columns(of: Any) -> Any:
        def at(w: Any) -> Any:
            return np.stack([np.broadcast_to(np.asarray(c, dtype=complex), w.shape) for c in of(w)], axis=1)

        return at

    names = tuple(str(q) for q in analysis.forms.q)
    return ForcedSystem(names, M, C, K, N, columns(F), columns(dF)), found, analysis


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


def extremum_near(system: Any, j: int, omega: float, sign: float, reach: float = 0.01) -> float | None:
    """The frequency within ``reach`` (relative) of ``omega`` where |X̂ⱼ| is largest (sign −1) or smallest
    (sign +1), None where that is the bracket's edge (no extremum inside): a peak looked for in another model."""
    lo, hi = omega * (1 - reach), omega * (1 + reach)
    w = _refine(system, j, lo, hi, sign)
    return None if min(w - lo, hi - w) < 1e-3 * reach * omega else w


def _located(
    system: ForcedSystem, omega: Any, amplitude: Any, natural: tuple, damped: bool, poles: tuple = ()
) -> list[Peak]:
    """Each coordinate's extrema where the slope of |Xⱼ|² changes sign on the grid or beside a natural
    frequency, located to full precision with their bounds (:mod:`vibcalc.analysis.response.peaks`): the
    maxima when damped (but for a sign change across one of the undamped ``poles``), and every minimum (an
    anti-resonance where the amplitude is 0 within its bound)."""
    import numpy as np

    from vibcalc.analysis.response.peaks import brackets, locate

    out = []
    for j, found in enumerate(brackets(system, omega, natural if damped else ())):
        a = amplitude[:, j]
        if float(np.max(a[np.isfinite(a)], initial=0.0)) == 0.0:
            continue
        for lo, hi, maximum in found:
            if maximum and (not damped or any(lo <= w <= hi for w in poles)):
                continue  # the slope changes sign across an undamped ω_n's pole: that resonance is the caller's
            at = locate(system, j, lo, hi, maximum)
            # a minimum of amplitude 0 within its bound is an anti-resonance (the coordinate stands still),
            # any other a minimum (damped, or between two poles undamped)
            kind = "resonance" if maximum else "anti-resonance" if at.amplitude == 0.0 else "minimum"
            bounds = (at.omega_error, at.amplitude_error, at.phase_error)
            out.append(Peak(system.coordinates[j], kind, at.omega, at.amplitude, at.phase, *bounds))
    return out


def _peaks(
    system: ForcedSystem, omega: Any, amplitude: Any, natural: tuple, damped: bool, poles: tuple | None = None
) -> list[Peak]:
    import numpy as np

    lumped = getattr(system, "forcing_slope", None) is not None  # a lumped system: the analytic slope
    lo, hi = float(omega[0]), float(omega[-1])
    if poles is None:  # the undamped natural frequencies: all of them undamped; damped, those no damper moves
        poles = tuple(w for w in natural if lo <= w <= hi and (not damped or (lumped and _pole(system, w))))
    peaks: list[Peak] = _located(system, omega, amplitude, natural, damped, poles) if lumped else []
    for j, name in enumerate(() if lumped else system.coordinates):
        a = amplitude[:, j]
        scale = float(np.max(a[np.isfinite(a)], initial=0.0))
        if scale == 0.0:
            continue
        for k in range(1, len(a) - 1):
            left, right = float(omega[k - 1]), float(omega[k + 1])
            if damped and a[k] > a[k - 1] and a[k] >= a[k + 1] and not any(left <= w <= right for w in poles):
                w = _refine(system, j, left, right, -1.0)
                s = system.steady_state(w)
                peaks.append(Peak(name, "resonance", w, s.amplitude[j], s.phase[j]))
            elif a[k] < a[k - 1] and a[k] <= a[k + 1]:  # every local minimum (the caller tells an anti-resonance)
                w = _refine(system, j, left, right, 1.0)
                s = system.steady_state(w)
                peaks.append(Peak(name, "minimum", w, s.amplitude[j], s.phase[j]))
    peaks += unbounded(system, poles, natural or poles)
    order = {name: i for i, name in enumerate(system.coordinates)}
    return sorted(peaks, key=lambda p: (order[p.coordinate], p.omega))


REACH = 0.1  # an unbounded resonance is told from |X̂| this far off its pole (relative), ...


def unbounded(system: Any, poles: tuple, natural: tuple) -> list[Peak]:
    """An undamped mode's resonance at each of the ``poles``: unbounded for each coordinate whose |X̂| 1e-7
    off it is 10⁴ times that :data:`REACH` off (nearer where another of the ``natural`` frequencies is within
    three times that: a third of the way to it), i.e. where the mode is excited and moves the coordinate."""
    import numpy as np

    out = []
    for w in poles:
        others = [abs(v - w) / w for v in natural if abs(v - w) > 1e-9 * w]
        reach = min([REACH, *(gap / 3 for gap in others)])
        near = np.abs(system.amplitudes([w * (1 - 1e-7), w * (1 + 1e-7)]))
        far = np.abs(system.amplitudes([w * (1 - reach), w * (1 + reach)]))
        for j, name in enumerate(system.coordinates):
            if np.min(near[:, j]) > 1e4 * max(float(np.max(far[:, j])), 1e-300):
                out.append(Peak(name, "resonance", float(w), math.inf, None))
    return out


def _pole(system: ForcedSystem, w: float) -> bool:
    """Z = K − ω²M + iω(C + G) is singular at ``w`` within its rounding: a mode there that the damping
    does not move (Cφ = 0, an in-phase mode beside a damper between equal masses) has no finite peak."""
    import numpy as np

    Z = system.stiffness - w**2 * system.mass + 1j * w * system.damping  # on the tangent space already
    size = np.linalg.norm(system.stiffness) + w**2 * np.linalg.norm(system.mass) + w * np.linalg.norm(system.damping)
    smallest = float(np.linalg.svd(Z, compute_uv=False)[-1]) if Z.shape[0] else math.inf
    return smallest <= 64 * max(1, Z.shape[0]) * np.finfo(float).eps * size


def damped_peaks(
    system: Any, omega: Any, amplitude: Any, damped: bool, poles: tuple = (), natural: tuple = ()
) -> list[Peak]:
    """The refined resonances (when ``damped``) and every local minimum (kind ``minimum``: the caller, who
    knows its bound, tells an anti-resonance) of the ``amplitude`` grid (ω, coordinate) of ``system``:
    anything with :class:`ForcedSystem`'s ``coordinates``, ``amplitudes`` and ``steady_state`` (a continuous
    member's modal sum, too); and the unbounded resonances at the undamped ``poles`` (no finite maximum is
    refined across one; ``natural``, all the natural frequencies, keep the test of each off its neighbours)."""
    return _peaks(system, omega, amplitude, tuple(natural), damped, tuple(poles))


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


def natural_frequencies(analysis: Analysis) -> tuple[float, ...]:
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
    natural = natural_frequencies(analysis)
    own = analysis.values.get(found.symbol)
    own_omega = float(own * found.scale) if own is not None and not as_sympy(own).free_symbols else None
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
    bounds = system.amplitude_bounds(omega, X)  # a phase within its round-off of 0° or 180° is that
    phase = np.vectorize(supported_phase, otypes=[float])(X, np.minimum(bounds[:, None], 0.5 * np.abs(X)))
    damped = bool(np.any(system.damping + system.damping.T != 0))  # dissipation, not G alone
    peaks = _peaks(system, omega, amplitude, natural, damped)
    support = None
    trans = None
    if found.kind == "base" and found.support is not None:
        Y = lambdify_numeric(OMEGA, found.support, numpy_modules())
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
        angles=_angles(analysis, system.coordinates) if trans is not None else (),
        closed_form=_closed_form(analysis, found),
        system=system,
    )


NEAR = 0.1  # a maximum within 10 % of a natural frequency is its resonance; farther, a peak


def labelled(peaks: list, natural: Any, system: Any) -> list:
    """A damped maximum is a ``resonance`` of a mode within :data:`NEAR` of it whose station's amplitude
    has no dip between the two (the curve climbs from the natural frequency to it); otherwise a ``peak``: a
    station's local maximum between two modes (w(3L/4) at 30.2 rad/s of the forced tuned-mass damper,
    between 22.05 and 61.70), or the hump past an anti-resonance beside a mode (the spring-mass cantilever's
    w(L/2) at 67.6 rad/s, past its minimum at 63.8, beyond ω₄ = 62.03)."""
    import numpy as np

    names = list(system.coordinates)

    def climbs(p, w: float) -> bool:  # no interior dip of |X̂| between ω = w and the maximum p
        j = names.index(p.coordinate)
        between = np.abs(system.amplitudes(np.geomspace(min(w, p.omega), max(w, p.omega), 66)[1:-1])[:, j])
        return bool(np.min(between, initial=math.inf) >= min(p.amplitude, float(np.abs(system.amplitudes([w])[0][j]))))

    out = []
    for p in peaks:
        resonance = p.kind == "resonance" and math.isfinite(p.amplitude)
        own = resonance and any(abs(p.omega - w) <= NEAR * w and climbs(p, w) for w in natural if w > 0)
        out.append(Peak(p.coordinate, "peak", p.omega, p.amplitude, p.phase) if resonance and not own else p)
    return out
