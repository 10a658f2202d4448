"""The forced response of a continuous member (``vibcalc response``): the steady state under the harmonic
forces on its span (``with force F0*cos(w*t) at a``), at stations along it, over the frequency.

The member is discretised by the finite elements of :mod:`~vibcalc.analysis.continuum.fe` (Hermite cubics
for a beam, linear elements otherwise; a node at every station and every force). Undamped or with
Rayleigh's damping the response is the model's direct solution (K − Ω²M + iΩ(αM + βK)) X̂ = F̂, a sparse LU
at each frequency; with a modal damping ratio it is the modal superposition over *all* the model's modes
(so no modal truncation): with mass-normalised modes φₙ (ΦᵀMΦ = I),

    w(x, Ω) = Σₙ φₙ(x) Σ_f F̂_f φₙ(a_f) / (ωₙ² − Ω² + iΩcₙ),   cₙ = 2ζωₙ + α + βωₙ²,

cₙ the modal damping of the file's ``zeta=`` (every mode's ratio) and Rayleigh's ``alpha=``, ``beta=``
(C = αM + βK). Its convergence is measured against the model with half the elements: the largest change
of the amplitude anywhere on the grid, relative to that station's largest amplitude.

Why it is over 400 lines: the two systems (the modal sum and the direct solution), which modes they leave
undamped, and the one response computed from them are one answer; split, each piece would reach into the
others' matrices.

>>> from vibcalc.lang.build import load
>>> from vibcalc.analysis.continuum import analyse
>>> p = load("parameters: w = 1\\nstring s length 1 T=1 rho=1 ends fixed fixed with force cos(w*t) at 1/2")
>>> r = member_response(analyse(p.members[0], p.values), p.values)
>>> round(r.response.forcing.amplitude[1], 6)  # at the middle: tan(1/2)/2 of the exact string
0.273151
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

from vibcalc import model as m
from vibcalc.analysis.continuum import MemberAnalysis, element_name, element_order, member_mesh
from vibcalc.analysis.continuum.discrete import discretised
from vibcalc.analysis.continuum.exact import holds_displacement
from vibcalc.errors import PhysicsError, Source, UsageError, codes

BEAM_ELEMENTS = 128  # the response's mesh (the convergence table's finest), and half of it to compare
WAVE_ELEMENTS = 512
REFINEMENTS = 1  # steps of iterative refinement of the direct solve (one takes the LU's ε·cond back)
SYMBOL = {"string": "w", "rod": "u", "shaft": "θ", "beam": "w"}  # the displacement's letter, by kind
STATIONS = ((0, "0"), (0.25, "L/4"), (0.5, "L/2"), (0.75, "3L/4"), (1, "L"))


@dataclass(frozen=True)
class ModalSystem:
    """The discretised member's response at its stations as a sum over all its modes (modal damping
    ``zeta=``): the interface of :class:`~vibcalc.analysis.response.frequency.ForcedSystem`
    (``coordinates``, ``amplitudes``, ``steady_state``) so that the lumped response's peaks serve it."""

    coordinates: tuple[str, ...]
    omegas: Any  # ωₙ of every mode of the model (rad/s)
    damping: Any  # cₙ = 2ζₙωₙ per mode
    shapes: Any  # φₙ at the stations (stations, modes), mass-normalised
    loads: Any  # Σ_f F̂_f φₙ(a_f) per mode (complex)
    vectors: Any = None  # Φ on every degree of freedom (for the round-off bound; None: no bound)
    stiffness: Any = None
    mass: Any = None
    force: Any = None  # F̂ on the model's degrees of freedom
    stations: Any = None  # the degree of freedom of each coordinate

    def amplitudes(self, omega: Any) -> Any:
        """X̂ at each station for each frequency of ``omega`` (rad/s): complex (len ω, stations)."""
        import numpy as np

        w = np.atleast_1d(np.asarray(omega, dtype=float))[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            q = self.loads[None, :] / (self.omegas[None, :] ** 2 - w**2 + 1j * w * self.damping[None, :])
        return q @ self.shapes.T

    @cached_property
    def _parts(self) -> tuple[Any, ...]:
        """Φ, K, M; the three in extended precision; K and M with a fixed pattern of signs (:func:`signed`)."""
        import numpy as np

        from vibcalc.analysis.continuum.bounds import signed

        K, M = self.stiffness.tocsr(), self.mass.tocsr()
        wide = np.clongdouble
        signs = np.random.default_rng(0)  # fixed: the output is a function of the input alone
        parts = (self.vectors.astype(wide), K.astype(wide), M.astype(wide), signed(K, signs), signed(M, signs))
        return (self.vectors, K, M, *parts)

    def solved(self, omega: Any) -> tuple[Any, Any]:
        """X̂ at each station for each ω and its round-off bound, as :meth:`DirectSystem.solved`: the modal sum
        X̃ = ΦD⁻¹ΦᵀF̂ corrected by ΦD⁻¹Φᵀr, r = F̂ − (K − Ω²M + iΩC)X̃ in extended precision (C = MΦ diag(cₙ)ΦᵀM);
        the bound that correction's size plus 10ε|ΦD⁻¹Φᵀ(S∘K − Ω² S∘M)X̂| (S a fixed pattern of signs)."""
        import numpy as np

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        wide = np.clongdouble
        Phi, K, M, wPhi, wK, wM, sK, sM = self._parts
        with np.errstate(divide="ignore", invalid="ignore"):
            D = self.omegas[None, :] ** 2 - w[:, None] ** 2 + 1j * w[:, None] * self.damping[None, :]
        X = (self.loads[None, :] / D) @ Phi.T  # (len ω, dofs)
        Xw, ww = X.astype(wide), w.astype(wide)[:, None]
        MX = (wM @ Xw.T).T
        damped = ((MX @ wPhi) * self.damping[None, :]) @ wPhi.T  # ΦᵀMX̃ in modal coordinates, times cₙ
        r = self.force[None, :].astype(wide) - (wK @ Xw.T).T + ww * ww * MX - 1j * ww * (wM @ damped.T).T
        step = ((np.asarray(r, dtype=complex) @ Phi) / D) @ Phi.T
        X = X + step
        spread = (((sK @ X.T).T - w[:, None] ** 2 * (sM @ X.T).T) @ Phi / D) @ Phi.T
        error = 10 * 2.2e-16 * np.abs(spread[:, self.stations]) + np.abs(step[:, self.stations])
        return X[:, self.stations], error

    def steady_state(self, omega: float, support: float | None = None):
        """|X̂| and the phase lag at one frequency (as ForcedSystem.steady_state)."""
        from vibcalc.analysis.response.frequency import steady_state_of

        return steady_state_of(self.amplitudes([omega])[0], omega)


@dataclass(frozen=True)
class DirectSystem:
    """The discretised member solved directly, (K − Ω²M + iΩ(αM + βK)) X = F for each Ω (sparse LU):
    undamped or Rayleigh-damped. The interface of :class:`ModalSystem`."""

    coordinates: tuple[str, ...]
    stiffness: Any
    mass: Any
    damping: Any  # C = αM + βK (sparse)
    force: Any  # F̂ on the model's free degrees of freedom (complex)
    stations: Any  # the free-DOF index of each station's displacement

    def amplitudes(self, omega: Any) -> Any:
        """X̂ at each station for each frequency of ``omega`` (rad/s): complex (len ω, stations); inf at a
        natural frequency (a singular matrix)."""
        return self.solved(omega)[0]

    def solved(self, omega: Any) -> tuple[Any, Any]:
        """X̂ at each station for each frequency of ``omega`` and its round-off bound (both (len ω, stations)).
        The LU's own round-off (ε·cond, ≈ εN⁴ relative: 1e-8 on the tuned-mass damper at 128 elements) is
        taken back by iterative refinement on a residual in extended precision; what is left is the round-off
        of the assembled K, M, C themselves, bounded by 10 ε per entry carried through the same LU:
        10 |(K − Ω²M + iΩC)⁻¹ (S∘K − Ω² S∘M + iΩ S∘C) X̂| with S a fixed pattern of signs (measured on the
        tuned-mass damper at Ω ≤ 1, where the elements' own error is below it: the 64-, 128- and
        256-element models' error against the exact solution at most 0.017 of it)."""
        import numpy as np
        from scipy.sparse.linalg import splu

        from vibcalc.analysis.continuum.bounds import signed

        wide = np.clongdouble  # the residual's precision (x87 extended on x86: 64-bit mantissa)
        K, M, C = (part.tocsr() for part in (self.stiffness, self.mass, self.damping))
        wK, wM, wC = (part.astype(wide) for part in (K, M, C))
        signs = np.random.default_rng(0)  # fixed: the output is a function of the input alone
        sK, sM, sC = (signed(part, signs) for part in (K, M, C))
        F = np.asarray(self.force).astype(wide)
        frequencies = np.atleast_1d(np.asarray(omega, dtype=float))
        out = np.empty((len(frequencies), len(self.stations)), dtype=complex)
        error = np.empty((len(frequencies), len(self.stations)))
        for k, w in enumerate(frequencies):
            try:
                lu = splu((K - w * w * M + 1j * w * C).tocsc())
            except RuntimeError:  # exactly singular: an undamped resonance
                out[k], error[k] = np.inf, np.inf
                continue
            x = lu.solve(self.force)
            ww = wide(w)
            for _ in range(REFINEMENTS):
                x = x + lu.solve(np.asarray(F - (wK @ x - ww * ww * (wM @ x) + 1j * ww * (wC @ x)), dtype=complex))
            out[k] = x[self.stations]
            spread = lu.solve(sK @ x - w * w * (sM @ x) + 1j * w * (sC @ x))
            error[k] = 10 * 2.2e-16 * np.abs(spread[self.stations])
        return out, error

    def steady_state(self, omega: float, support: float | None = None):
        """|X̂| and the phase lag at one frequency (as ForcedSystem.steady_state)."""
        from vibcalc.analysis.response.frequency import steady_state_of

        return steady_state_of(self.amplitudes([omega])[0], omega)


@dataclass(frozen=True)
class MemberResponse:
    """The member's forced response (``response``, a :class:`~vibcalc.analysis.response.frequency.Response`
    over the stations), the mesh it used, its convergence and the modal damping."""

    response: Any
    elements: int
    modes: int  # the model's modes summed (all of them)
    change: float  # largest |X̂_N − X̂_{N/2}| over the grid, relative to the station's largest |X̂_N|
    damping: tuple[tuple[str, float], ...]  # the file's zeta/alpha/beta in numbers
    stations: tuple[float, ...]  # x of each coordinate
    element: str  # "Hermite cubic" or "linear"
    modal: bool  # modal superposition over all the modes (zeta=), else the direct solution
    lumped: tuple[str, ...] = ()  # the lumped coordinates beside the member (in the response after the stations)
    dampers: tuple[str, ...] = ()  # the lumped dampers beside the member (they act), as written
    bounds: Any = None  # each number's error bound (a continuum.bounds.ResponseBounds)


def _number(expr, values: dict, what: str, member: m.Member, source: Source | None) -> float:
    value = expr.xreplace(values) if values else expr
    if value.free_symbols:
        names = ", ".join(sorted(str(s) for s in value.free_symbols))
        raise PhysicsError(
            f"{what} of the {member.kind} '{member.name}' needs a value for {names}",
            member.span,
            hint="give the parameters values (in the file or with --set): the response is numbers",
            source=source,
            code=codes.PHYSICS,
        )
    return float(value)


def response_stations(kind: str, ends: tuple[str, str], length: float, forces: list[float]) -> list[tuple[float, str]]:
    """The points of the span reported: the quarter points (less an end that holds the displacement)
    and each force's point."""
    held = [holds_displacement(kind, e) for e in ends]  # at x = 0 and at x = L
    out: list[tuple[float, str]] = []
    for fraction, name in STATIONS:
        if (fraction == 0 and held[0]) or (fraction == 1 and held[1]):
            continue
        out.append((fraction * length, name))
    for a in forces:
        if all(abs(a - x) > 1e-12 * length for x, _ in out):
            out.append((a, f"{a:.6g}"))
    return sorted(out)


def _system(result: MemberAnalysis, points, elements, loads, names, given):
    """The ``elements``-element model's response system (direct without ``zeta``, else modal over all the
    model's modes) and the model (its ωₙ and Φ). Beside lumped elements the model is the coupled one
    (:func:`~vibcalc.analysis.continuum.discrete.discretised`): the stations, then each lumped coordinate;
    Rayleigh's damping is the member's own, C = αM + βK of its elements, plus the lumped dampers' C,
    and ``zeta`` gives each mode of the coupled model the ratio ζ (C = MΦ diag(2ζωₙ) ΦᵀM)."""
    import numpy as np

    model = discretised(result, [*points, *(a for a, _ in loads)], elements)
    coordinates = (*names, *(result.coupling.coordinates if result.coupling is not None else ()))
    stations = np.array(model.rows(points), dtype=int)
    alpha, beta = given.get("alpha", 0.0), given.get("beta", 0.0)
    K, M = model.model.stiffness, model.model.mass
    force = np.zeros(model.size, dtype=complex)
    for a, f in loads:
        force[model.dof(a)] += f
    coupling = result.coupling
    if coupling is not None and coupling.forces:  # the lumped coordinates' own forces
        force[model.size - model.lumped :] += np.array(coupling.forces)
    if "zeta" not in given:
        return DirectSystem(coordinates, K, M, model.damping(alpha, beta), force, stations), model
    vecs, omegas = model.vectors, model.omegas
    shapes = vecs[stations, :]
    participation = vecs.T @ force
    c = 2 * given["zeta"] * omegas + alpha + beta * omegas**2
    return ModalSystem(coordinates, omegas, c, shapes, participation, vecs, K, M, force, stations), model


CLUSTER = 1e-8  # natural frequencies this close (relative) are one eigenspace to the test of their damping


def undamped_modes(system: Any, model: Any, damped: bool, lo: float, hi: float) -> tuple[float, ...]:
    """The natural frequencies in [lo, hi] (> 0) whose mode no damping moves, where the resonance is
    unbounded: all of them undamped; with a modal damping, those whose cₙ is 0; else (the direct solution's
    C) those on whose vectors (an orthonormal basis Q of a cluster of equal ωₙ) C vanishes within its
    rounding, σ_min(CQ) ≤ 64 N ε ‖C‖_F: there Z(ωₙ) = K − ωₙ²M + iωₙC is singular (an antisymmetric
    mode of a pinned beam with a damper at mid-span). The lumped answer's test, σ_min(Z) ≤ 64 N ε ‖Z‖, is
    not used: the elements' ‖K‖ (≈ EI N³/L³) makes ε‖Z‖ as large as a damped mode's ωₙ‖Cφₙ‖."""
    import numpy as np
    from scipy.sparse.linalg import norm

    omegas = np.asarray(model.omegas, dtype=float)
    inside = [i for i, w in enumerate(omegas) if lo <= w <= hi and w > 0]
    if not damped:
        return tuple(float(omegas[i]) for i in inside)
    if isinstance(system, ModalSystem):
        return tuple(float(omegas[i]) for i in inside if system.damping[i] == 0.0)
    C = system.damping.tocsr()
    floor = 64 * C.shape[0] * 2.2e-16 * float(norm(C))
    out = []
    for i in inside:
        cluster = np.flatnonzero(np.abs(omegas - omegas[i]) <= CLUSTER * omegas[i])
        Q = np.linalg.qr(model.vectors[:, cluster])[0]
        if float(np.linalg.svd(np.asarray(C @ Q), compute_uv=False)[-1]) <= floor:
            out.append(float(omegas[i]))
    return tuple(out)


def coupled_damping(member: m.Member, given: dict, source: Source | None, coupling) -> None:
    """The damping a member beside lumped elements can take: ``zeta`` alone (each mode of the coupled
    model), or Rayleigh's ``alpha``, ``beta`` of the member's elements with the lumped dampers; a lumped
    damper with ``zeta`` is refused at the damper, ``zeta`` with ``alpha``/``beta`` at the member."""
    if coupling.damping and "zeta" in given:
        raise PhysicsError(  # at the damper
            f"a lumped damper beside the {member.kind} '{member.name}' with a modal zeta is not supported: zeta "
            "gives each coupled mode its ratio, the damper its own",
            coupling.damper_span or member.span,
            hint="damp the member with alpha=, beta= (C = αM + βK of its elements) beside the damper, or drop zeta=",
            source=source,
            code=codes.PHYSICS,
        )
    rayleigh = [name for name in ("alpha", "beta") if name in given]
    if rayleigh and "zeta" in given:
        names = " and ".join(rayleigh)
        raise PhysicsError(
            f"zeta with {names} on the {member.kind} '{member.name}' beside lumped elements is not supported: "
            f"zeta gives each mode of the coupled model its ratio, {names} the member's own elements theirs",
            member.span,
            hint="give one of them: zeta= (every coupled mode's ratio) or alpha=, beta= (C = αM + βK of the member)",
            source=source,
            code=codes.PHYSICS,
        )


def member_response(
    result: MemberAnalysis,
    values: dict,
    start: float | None = None,
    stop: float | None = None,
    points: int = 400,
    source: Source | None = None,
) -> MemberResponse:
    """The steady-state response of the analysed member to the harmonic forces on it, at its stations,
    over [start, stop] rad/s (default: a decade below the lowest natural frequency to a decade above the
    highest listed), log-spaced."""
    import numpy as np

    from vibcalc.analysis.response.frequency import Response, damped_peaks, labelled, steady_state_of

    member = result.member
    forces = member.forces
    coupling = result.coupling
    lumped_forces = coupling is not None and bool(coupling.forces)
    if not forces and not lumped_forces:
        raise PhysicsError(
            f"the {member.kind} '{member.name}' has no harmonic force on it: nothing to respond to",
            member.span,
            hint="add one to what it carries: 'with force F0*cos(w*t) at L/2' (a shaft: 'torque'); "
            "w is the frequency swept",
            source=source,
            code=codes.PHYSICS,
        )
    symbol = forces[0].frequency if forces else coupling.frequency  # type: ignore[union-attr]
    if lumped_forces and coupling.frequency != symbol:  # type: ignore[union-attr]
        raise PhysicsError(
            f"the lumped forces beside the {member.kind} '{member.name}' have the frequency "
            f"{coupling.frequency}, the member's {symbol}",  # type: ignore[union-attr]
            coupling.force_span,  # type: ignore[union-attr]
            hint="the steady state of one sweep has one frequency: give every force the same w",
            source=source,
            code=codes.PHYSICS,
        )
    for f in forces[1:]:
        if f.frequency != symbol:
            raise PhysicsError(
                f"the forces on the {member.kind} '{member.name}' have two frequencies, {symbol} and {f.frequency}",
                f.span,
                hint="the steady state of one sweep has one frequency: give every force the same w",
                source=source,
                code=codes.PHYSICS,
            )
    length = result.values[0][1]
    loads = [
        (
            _number(f.position, values, "a force's position", member, source),
            (-1j if f.sine else 1.0) * _number(f.value, values, f"the {f.kind}", member, source),
        )
        for f in forces
    ]
    for f, (a, _) in zip(forces, loads, strict=True):
        for end, (where, x) in zip(member.ends, (("x = 0", 0.0), ("x = L", length)), strict=True):
            if abs(a - x) <= 1e-12 * length and holds_displacement(member.kind, end):
                raise PhysicsError(
                    f"the {f.kind} at {where} acts on the {end} end of the {member.kind} '{member.name}', which "
                    "holds the displacement: the support takes it, and nothing moves",
                    f.span,
                    hint="put the force inside the span (0 < a < L) or at an end that is free to move",
                    source=source,
                    code=codes.PHYSICS,
                )
    damping = tuple((name, _number(v, values, name, member, source)) for name, v in member.damping)
    given = dict(damping)
    if coupling is not None:
        coupled_damping(member, given, source, coupling)
    stations = response_stations(member.kind, member.ends, length, [a for a, _ in loads])
    xs = [x for x, _ in stations]
    letter = SYMBOL[member.kind]
    names = tuple(f"{letter}({name})" for _, name in stations)
    fine = member_mesh(result, BEAM_ELEMENTS, WAVE_ELEMENTS)
    system, model = _system(result, xs, fine, loads, names, given)
    coarse, coarse_model = _system(result, xs, fine // 2, loads, names, given)
    natural_fe, natural_coarse = model.omegas, coarse_model.omegas
    names = system.coordinates  # beside lumped elements: the stations, then the lumped coordinates
    natural = tuple(md.omega for md in result.modes if md.omega and md.omega > 0)
    own = values.get(symbol)
    own_omega = float(own) if own is not None and not getattr(own, "free_symbols", None) else None
    around = [*natural, *([own_omega] if own_omega else [])]
    lo = start if start is not None else min(around) / 10
    hi = stop if stop is not None else max(around) * 10
    if start is not None and stop is None and hi <= lo:
        hi = lo * 100
    if stop is not None and start is None and lo >= hi:
        lo = hi / 100
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise UsageError(f"the range must satisfy 0 < --from < --to (got {lo:g} to {hi:g} rad/s)")
    omega = np.geomspace(lo, hi, points)
    X, roundoff = system.solved(omega)
    amplitude = np.abs(X)
    damped = any(v > 0 for v in given.values()) or (coupling is not None and bool(coupling.damping))
    change = 0.0
    if damped:  # undamped, the grid's amplitudes near a resonance compare the two meshes' poles
        scale = np.max(amplitude, axis=0)
        finite = np.isfinite(amplitude)  # an undamped mode's pole on the grid: no number to compare
        change = float(
            np.max(np.where(finite, np.abs(X - coarse.amplitudes(omega)) / np.where(scale > 0, scale, 1.0), 0.0))
        )
    poles = undamped_modes(system, model, damped, lo, hi)
    found = damped_peaks(system, omega, amplitude, damped, poles, tuple(natural_fe))
    # an unbounded resonance at the frequency freq lists (the frequency equation's root), where it is that mode
    peaks = [
        replace(p, omega=next((v for v in natural if abs(v - p.omega) <= 1e-4 * p.omega), p.omega))
        if not math.isfinite(p.amplitude)
        else p
        for p in found
    ]
    forcing = steady_state_of(system.amplitudes([own_omega])[0], own_omega) if own_omega else None
    phase = -np.degrees(np.angle(X))
    phase = np.where(phase <= -180.0, 180.0, phase) + 0.0
    lines = tuple(f"{f.kind} {f.value}·{'sin' if f.sine else 'cos'}({symbol}·t) at x = {f.position}" for f in forces)
    if lumped_forces:
        lines += coupling.force_lines  # type: ignore[union-attr]
    element = element_name(member.kind, bool(member.shear))
    lumped = result.coupling.coordinates if result.coupling is not None else ()
    dampers = coupling.damper_lines if coupling is not None and coupling.damping else ()
    from vibcalc.analysis.continuum.bounds import Half, response_bounds

    half = Half(coarse, coarse.amplitudes(omega), natural_coarse, undamped_modes(coarse, coarse_model, damped, lo, hi))
    modal = "zeta" in given
    rate = element_order(member.kind, bool(member.shear))
    # the model's round-off, which no change between the meshes shows (it grows with the elements): each
    # system bounds its own at each frequency (solved: the direct solution's 2e-10 relative on the tuned-mass
    # damper at 128 elements, 5e-9 at 256; the modal sum's refined on its residual)
    bounds = response_bounds(result, rate, fine, X, omega, peaks, forcing, half, damped, 0.0, roundoff, system)
    # a minimum whose amplitude is 0 within its bound is an anti-resonance (the station stands still), any
    # other a minimum: the lumped answer's rule (its number and bound kept: printed "-", never a 0 it can't show)
    peaks = [
        replace(p, kind="anti-resonance") if p.kind == "minimum" and p.amplitude <= bound[1] else p
        for p, bound in zip(peaks, bounds.peaks, strict=True)
    ]
    response = Response(
        coordinates=names,
        frequency=str(symbol),
        kind="force",
        lines=lines,
        omega=tuple(float(w) for w in omega),
        amplitude=tuple(tuple(float(x) for x in amplitude[:, j]) for j in range(len(names))),
        phase=tuple(tuple(float(x) for x in phase[:, j]) for j in range(len(names))),
        natural=natural,
        damped=damped,
        peaks=tuple(labelled(peaks, natural_fe, system)),
        forcing=forcing,
    )
    return MemberResponse(
        response, fine, len(natural_fe), change, damping, tuple(xs), element, modal, lumped, dampers, bounds
    )
