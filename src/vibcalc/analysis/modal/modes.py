"""Modes: natural frequencies, damping and shapes of M q̈ + (C + G) q̇ + K q = 0.

* **Closed forms** (:func:`~vibcalc.analysis.closed_forms.closed_forms`): the roots ω² of det(K − ω²M) = 0,
  by factors and quadratics only (Cardano's formulas are no textbook closed
  form), up to three degrees of freedom, when there is no gyroscopic
  coupling (and damping only with one degree of freedom); a gyroscopic system's from
  det(s²M + s(C + G) + K) = 0 when it holds only even powers of s (no closed-form shapes then).
* **Undamped, numbers** (:func:`modal_analysis` without C): the generalized
  symmetric eigenproblem K φ = ω² M φ, reduced with the Cholesky factor M = L Lᵀ to (L⁻¹ K L⁻ᵀ) ψ = ω² ψ,
  φ = L⁻ᵀ ψ — what LAPACK's sygvd (behind ``scipy.linalg.eigh(K, M)``) does, here in numpy so that
  ``freq`` need not import scipy (0.2 s); the shapes come out mass-normalised. A non-symmetric
  K (circulatory forces) goes to the general eigenproblem of M⁻¹K.
* **Damped or gyroscopic, numbers** (the state space): the first-order form
  is solved; a complex pair s, s̄ is a mode with ω = |s|, ζ = −Re(s)/|s| and ω_d = |Im(s)|, a real s a mode
  of its own (a time constant −1/s, or a growth rate s); every eigenvalue of the state matrix is in
  exactly one mode's ``eigenvalues``. The undamped system's ω (det(K − ω²M) = 0) is ``omega_n``, apart.

:func:`modes` joins them into plain :class:`Mode` results. The closed forms live in
:mod:`~vibcalc.analysis.modal.closed_forms`, the circulatory and state-space solvers in
:mod:`~vibcalc.analysis.modal.state_space` (with :mod:`~vibcalc.numeric.mode_numbers`, what they share);
this module is the entry point, with the undamped path.

Why it is over 400 lines: what is left is one job, the undamped eigenproblem
and the joining of its numbers with the closed forms into :class:`Mode`
results (with the mass checks and the banded solver for long chains); the
other solvers already live in their own modules, and cutting the undamped
path further would part the Cholesky reduction from the checks that guard it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.linear.linearize import Linearization
from vibcalc.analysis.modal.closed_forms import SYMBOLIC_DOF_LIMIT, ClosedForms, closed_forms, gyroscopic_omega
from vibcalc.analysis.modal.state_space import attach_undamped, circulatory_modes, state_space_modes
from vibcalc.analysis.rational import floats_exact
from vibcalc.analysis.signs import real_roots_positive
from vibcalc.errors import Source, UsageError, VibcalcError
from vibcalc.numeric.eigen import symmetric, undamped_modes, unit_mass
from vibcalc.numeric.mode_numbers import (
    ROUND_OFF_ZETA,
    ZERO_TOLERANCE,
    Floats,
    ModeNumbers,
    blank,
    complex_shape,
    signed_magnitudes,
)
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:
    from vibcalc.analysis.linear.assembled import AssembledSystem


@frozen_record
class Mode:
    """One mode of vibration: its kind, frequency, damping and shape."""

    index: int
    kind: str  # oscillatory, rigid-body, unstable (divergence), flutter(-decaying), overdamped, critically-damped
    omega: float | None = None  # the mode's frequency [rad/s]: ω undamped, |s| of a damped pair
    omega_squared: sp.Expr | None = None  # closed form of ω² (undamped)
    closed_form: sp.Expr | None = None  # closed form of ω (None for an unstable mode: ω² < 0, no real ω)
    growth_rate_closed_form: sp.Expr | None = None  # closed form of σ of an unstable mode (s = ±σ, ω² = −σ²)
    zeta: float | None = None
    zeta_closed_form: sp.Expr | None = None
    omega_d: float | None = None
    growth_rate: float | None = None  # for unstable modes: e^{σt}
    shape: list | Floats | None = None  # largest component 1
    shape_mass_normalised: list | Floats | None = None
    initial_state: list | Floats | None = None  # (q, q') in the generalized coordinates
    shape_closed_form: list | None = None  # null vector of K − ω²M, first nonzero entry 1
    # when the entries are not in phase (a whirl, non-proportional damping): φₖ = shapeₖ·e^(i·phaseₖ), shape then
    # the signed magnitudes and this the phases in degrees, in (−90°, 90°]; None for a real shape
    shape_phase_deg: list | Floats | None = None
    omega_n: float | None = None  # undamped natural frequency from det(K − ω²M) = 0 [rad/s]
    omega_error: float | None = None  # a bound on |ω − exact ω| [rad/s] of a numeric ω, where one is known
    eigenvalue_error: float | None = None  # a bound on |s − exact s| [1/s] of a damped mode's eigenvalues
    zeta_error: float | None = None  # a bound on |ζ − exact ζ| of its own (an overdamped mode's, from both roots)
    modulus: float | None = None  # |s| of a damped (or circulatory) eigenvalue [rad/s]
    # the eigenvalues s [1/s] of the state matrix that belong to this mode: ±iω undamped, s and s̄ of a
    # damped pair, one real s (a real root is a mode of its own), s = 0 of a free direction
    eigenvalues: tuple[complex, ...] = ()

    @property
    def time_constant(self) -> float | None:
        """τ = −1/s [s] of a mode of one real decaying eigenvalue s < 0 (None for any other mode)."""
        if len(self.eigenvalues) != 1 or self.eigenvalues[0].imag != 0 or self.eigenvalues[0].real >= 0:
            return None
        return -1.0 / self.eigenvalues[0].real

    @property
    def frequency_hz(self) -> float | None:
        """f = ω/2π [Hz]."""
        return None if self.omega is None else self.omega / (2 * math.pi)

    @property
    def period(self) -> float | None:
        """T = 2π/ω_d [s], the period of the motion: ω_d of a damped or flutter pair, ω of an undamped mode
        (where ω_d = ω); None where the mode does not oscillate (ω = 0, real roots, critical damping)."""
        if self.kind == "critically-damped":
            return None
        frequency = self.omega_d if self.omega_d is not None else self.omega
        if frequency is None or frequency <= 0:
            return None
        return 2 * math.pi / frequency


def modes(
    lin: Linearization,
    closed: ClosedForms,
    values: dict,
    fully_numeric: bool,
    source: Source | None,
    deadline: Deadline,
    count: int | None = None,
) -> tuple[Mode, ...]:
    """The modes: numbers whenever the parameters have values, closed forms attached where found.

    ``count``: only the ``count`` lowest (:func:`lowest`); a big undamped system then solves for
    those alone."""
    M, K = lin.mass_matrix, lin.stiffness_matrix
    n = M.shape[0]
    roots = list(closed.roots) if closed.roots is not None else None
    # numbers whenever every symbol of M, C, G, K has a value: a forcing's w, F0 without one leave them alone
    numeric = in_numbers(lin, fully_numeric, values)
    if not numeric:
        _check_symbolic_mass(lin, roots, source)
    if numeric:
        found = numeric_modes(lin, values, source, count)
        if any(md.kind == "flutter" for md in found):
            roots = None  # det(K − ω²M) has complex roots: no real ω² to attach
        if any(len(md.eigenvalues) == 1 for md in found):
            roots = None  # a real root s is a mode of its own: the roots ω² name no mode of the list
        if roots is not None:
            found = _attach_closed_forms(found, roots, values)
    elif roots is not None:
        if count is not None and count < len(roots) and not closed.ordered:
            raise UsageError(
                f"--modes {count}: sympy cannot prove which closed-form frequencies are the lowest "
                "for every value of the parameters",
                hint="give the parameters values (in the file or with --set), or list every mode",
                source=source,
            )
        found = [_symbolic_mode(i, w2) for i, w2 in enumerate(roots)]
    elif closed.characteristic is not None:  # what is known is M, K and det(K − ω²M) = 0: no modes to list
        return ()
    else:
        raise VibcalcError(
            f"no closed form was found for this {n}-degree-of-freedom system",
            hint="give the parameters values (in the file or with --set) to get numbers",
            source=source,
        )
    found = list(lowest(found, count))
    if roots is not None and closed.gyroscopic:  # ω denested where it can be: (I₃ω₃ ∓ √(I₃²ω₃² − 4I₁mgl))/(2I₁)
        found = [_denested(md) for md in found]
    if roots is not None:
        found = _attach_symbolic_shapes(found, lin, deadline)
    overdamped = bool(found) and all(md.kind == "overdamped" and md.zeta is not None for md in found)
    if n == 1 and lin.damped and (roots is not None or overdamped) and lin.gyroscopic_matrix[0, 0] == 0:
        C = lin.damping_matrix[0, 0]
        zeta = su.simplified(C / (2 * sp.sqrt(K[0, 0] * M[0, 0])), deadline)
        # ζ = c/(2√(km)) of the one degree of freedom: of its pair, or of both real roots when ζ > 1
        marked = len(found) if overdamped else 1
        found = [replace(md, zeta_closed_form=zeta) if i < marked else md for i, md in enumerate(found)]
    return tuple(found)


def in_numbers(lin: Linearization, fully_numeric: bool, values: dict) -> bool:
    """Whether :func:`modes` finds the modes in numbers (the closed forms only attached to them): every
    parameter has a value, or every symbol of M, C, G and K has one (a forcing's w without one leaves them
    alone)."""
    matrices = (lin.mass_matrix, lin.stiffness_matrix, lin.damping_matrix, lin.gyroscopic_matrix)
    return fully_numeric or set().union(*(matrix.free_symbols for matrix in matrices)) <= set(values)


def _rank(mode: Mode) -> tuple:
    """Where a mode stands in the order of the list: growing modes first (the fastest first), then by
    frequency (ω undamped; |s|, the state-space eigenvalue's modulus, damped or gyroscopic); a massless
    direction (no vibration, an infinite frequency) last."""
    if mode.kind in ("unstable", "flutter"):
        return (0, -(mode.growth_rate or 0.0))
    if mode.kind == "massless":
        return (2, 0.0)
    frequency = mode.modulus if mode.modulus is not None else mode.omega
    return (1, frequency if frequency is not None else 0.0)


def lowest(found: tuple[Mode, ...] | list[Mode], count: int | None) -> tuple[Mode, ...]:
    """The ``count`` lowest modes (all of them for None or a count above their number), in their order.

    The modes come in the order :func:`_rank` gives (a steady motion's cyclic mode, ω = 0, is added
    at the end), so this is the first ``count`` of them but for that one. Since growing modes come
    first and rigid-body ones (ω = 0) before any oscillation, the stability read from the lowest modes is
    that of all of them.
    """
    if count is None or count >= len(found):
        return tuple(found)
    keep = sorted(range(len(found)), key=lambda i: (_rank(found[i]), i))[:count]
    return tuple(found[i] for i in sorted(keep))


def _check_symbolic_mass(lin: Linearization, roots: list | None, source: Source | None) -> None:
    """A coordinate whose row of M is zero has no inertia: ω² = K/M would be zoo or nan, not a mode."""
    M = lin.mass_matrix
    for i, name in enumerate(lin.coordinates):
        if all(M[i, j] == 0 for j in range(M.shape[1])):
            raise VibcalcError(
                f"the mass matrix is singular: coordinate {name} has no inertia",
                hint="every coordinate must carry inertia (a mass, body, rotor or kinetic term)",
                source=source,
            )
    if roots is not None and any(isinstance(r, sp.Basic) and r.has(sp.nan, sp.zoo, sp.oo, -sp.oo) for r in roots):
        raise VibcalcError(
            "the mass matrix is singular: some coordinate has no inertia",
            hint="every coordinate must carry inertia (a mass, body, rotor or kinetic term)",
            source=source,
        )


def stability(found: tuple[Mode, ...] | list[Mode]) -> str:
    """The equilibrium's stability from the full eigenvalues (M, C, G, K with its circulatory part).

    Unstable when some mode grows (divergence or flutter), neutral with a
    rigid-body mode, stable otherwise.
    """
    kinds = {md.kind for md in found}
    if kinds & {"unstable", "flutter"}:
        return "unstable"
    if "rigid-body" in kinds:
        return "neutral"
    return "stable"


def _attach_symbolic_shapes(found: list[Mode], lin: Linearization, deadline: Deadline) -> list[Mode]:
    """Closed-form shapes: the null vector of K − ω²M for each closed-form ω²,
    mapped to the coordinates (through the tangent basis for implicit
    constraints), scaled so that the first nonzero entry is 1. When the modes
    have numbers, only the lowest ``Limits.shapes`` get one, so that they never hold the numbers up;
    each step is within the matrix and simplify limits (:class:`~vibcalc.runtime.deadline.Limits`). None under
    velocity constraints (the dependent entries are numbers: :mod:`~vibcalc.analysis.modal.dependent`)."""
    if lin.undetermined or lin.gyroscopic:  # a gyroscopic mode's shape is the complex null vector of s²M + sG + K
        return found
    M, K = lin.mass_matrix, lin.stiffness_matrix
    N = lin.tangent_basis
    numbers = any(mode.omega is not None or mode.growth_rate is not None for mode in found)
    left = deadline.limits.shapes if numbers else math.inf
    out = []
    for mode in found:
        if mode.omega_squared is not None and left > 0:
            left -= 1
            w2 = mode.omega_squared
            matrix = K - w2 * M
            basis, ok = lim.attempt_on_matrix(deadline, matrix, lambda m=matrix: su.nullspace_simplified(m))
            if ok and len(basis) == 1:  # repeated frequencies have no single shape
                vector = N * basis[0] if N is not None else basis[0]
                pivot = next((x for x in vector if x != 0), None)
                if pivot is not None:
                    ratios = [x / pivot for x in vector]
                    simplify_all = lambda r=ratios: [sp.simplify(x) for x in r]  # noqa: E731
                    largest = max(lim.ops(x) for x in ratios)  # each is simplified on its own
                    shape, ok = deadline.attempt_within(largest, deadline.limits.simplify_ops, simplify_all)
                    if ok:
                        mode = replace(mode, shape_closed_form=shape)
        out.append(mode)
    return out


def _symbolic_mode(index: int, w2: sp.Expr) -> Mode:
    if w2 == 0:
        return Mode(index + 1, "rigid-body", omega=0.0, omega_squared=w2, closed_form=sp.Integer(0))
    # s = ±σ, σ = √(−ω²): a growth rate, never written as ω; a √B in ω² is real at a real equilibrium
    if w2.is_negative or real_roots_positive(w2)[0].is_negative:
        return Mode(
            index + 1, "unstable", omega_squared=w2, growth_rate_closed_form=sp.sqrt(su.negated(w2), evaluate=False)
        )
    return Mode(index + 1, "oscillatory", omega_squared=w2, closed_form=sp.sqrt(w2, evaluate=False))


def _denested(mode: Mode) -> Mode:
    """A gyroscopic oscillatory mode with its ω = √(ω²) denested (:func:`gyroscopic_omega`)."""
    if mode.kind != "oscillatory" or mode.omega_squared is None or mode.omega_squared == 0:
        return mode
    return replace(mode, closed_form=gyroscopic_omega(mode.omega_squared))


def _signed_w2(mode: Mode) -> float:
    if mode.kind == "rigid-body":
        return 0.0
    if mode.kind == "unstable":
        return -((mode.growth_rate or 0.0) ** 2)
    return (mode.omega or 0.0) ** 2


def _attach_closed_forms(found: list[Mode], roots: list, values: dict) -> list[Mode]:
    numbers = []
    for w2 in roots:
        number = complex(sp.N(w2.xreplace(values)))
        numbers.append((number.real, w2))
    numbers.sort(key=lambda pair: pair[0])
    out = list(found)
    by_kind = sorted(range(len(found)), key=lambda i: _signed_w2(found[i]))
    for i, (number, w2) in zip(by_kind, numbers):
        if number < 0:  # a divergence: σ = √(−ω²) is its growth rate, not an ω
            out[i] = replace(out[i], omega_squared=w2, growth_rate_closed_form=sp.sqrt(su.negated(w2), evaluate=False))
        else:
            closed_form = sp.Integer(0) if w2 == 0 else sp.sqrt(w2, evaluate=False)
            out[i] = replace(out[i], omega_squared=w2, closed_form=closed_form)
    return out


def numeric_modes(lin: Linearization, values: dict, source: Source | None, count: int | None = None) -> list[Mode]:
    """The modes in numbers (shapes mapped back to the coordinates through the tangent basis);
    with ``count``, the lowest ``count`` of them at least (exactly those for a big undamped system)."""

    M = su.to_numpy(lin.mass_matrix, values)
    K = su.to_numpy(lin.stiffness_matrix, values)
    C = su.to_numpy(lin.damping_matrix, values)
    G = su.to_numpy(lin.gyroscopic_matrix, values)
    try:
        exact = not lin.damped and floats_exact(values, lin.mass_matrix, lin.stiffness_matrix)
        results: list = modal_analysis(
            M, K, C + G if lin.damped else None, count=count, exact=exact, lossless=lin.lossless
        )
    except ValueError as exc:
        negative = "negative" in str(exc)
        raise VibcalcError(
            str(exc),
            hint="check the signs of the kinetic terms (T = ½ q̇ᵀMq̇ must be positive for every motion)"
            if negative
            else "every coordinate must carry inertia (a mass, body, rotor or kinetic term)",
            source=source,
        ) from None
    N = lin.tangent_basis
    found = modes_of_numbers(results, su.to_numpy(N, values) if N is not None else None)
    rows = lin.undetermined  # a rolling disc's contact point: the 0 N maps it to is not its motion
    found = [replace(md, shape=blank(md.shape, rows), shape_phase_deg=blank(md.shape_phase_deg, rows)) for md in found]
    if rows and lin.kinematics is not None:  # their amplitudes from the linearized constraints, where λ fixes them
        from vibcalc.analysis.modal.dependent import kinematic_modes

        found = kinematic_modes(found, lin.kinematics, rows, values)
    return found


def assembled_modes(system: AssembledSystem, count: int | None = None) -> list[Mode]:
    """The ``count`` lowest modes of a system assembled numerically (:mod:`~vibcalc.analysis.linear.assembled`),
    by the banded solve, each ω² refined from the springs (:func:`~vibcalc.numeric.eigen.rayleigh_refined`)."""
    from vibcalc.numeric.eigen import sparse_undamped_modes

    found = sparse_undamped_modes(
        system.mass_diagonal, system.stiffness, system.band, count, system.springs, system.spring_stiffness
    )
    return modes_of_numbers(found, None, compact=True)


def modes_of_numbers(results: list, Nn, compact: bool = False) -> list[Mode]:
    """:class:`Mode` results of the numeric solvers' :class:`ModeNumbers` (``Nn``: the tangent basis in
    numbers, or None), lowest first. ``compact``: the shapes and states as :class:`Floats` (numpy arrays
    read as lists) rather than lists, for a big assembled system's thousands of modes."""
    import numpy as np

    floats: Callable[[Any], list | Floats] = Floats if compact else _floats
    out = []
    for i in range(len(results)):
        r = results[i]
        results[i] = None  # each mode's arrays go once it is a Mode
        shape = r.shape
        state = r.initial_state
        if Nn is not None and shape is not None and state is not None:
            shape = Nn @ np.asarray(shape)
            scale = shape[np.argmax(np.abs(shape))]
            shape = shape / scale
            half = len(state) // 2
            state = np.concatenate([Nn @ state[:half], Nn @ state[half:]]) / scale
        real_list = shape_list = None if shape is None else floats(shape)
        phases = None
        turned = r.shape_complex
        if turned is not None and Nn is not None:
            turned = complex_shape(Nn @ turned)
        if turned is not None:
            magnitudes, degrees = signed_magnitudes(turned)
            shape_list, phases = floats(magnitudes), floats(degrees)
        normalised = None if r.shape_mass_normalised is None or Nn is not None else floats(r.shape_mass_normalised)
        initial = None if state is None else Floats(state) if compact else _state_floats(state, shape, real_list)
        out.append(
            Mode(
                i + 1,
                r.kind,
                omega=r.omega,
                zeta=r.zeta,
                omega_d=r.omega_d,
                growth_rate=r.growth_rate,
                shape=shape_list,
                shape_mass_normalised=normalised,
                initial_state=initial,
                shape_phase_deg=phases,
                omega_n=r.omega_n,
                omega_error=r.omega_error,
                eigenvalue_error=r.eigenvalue_error,
                zeta_error=r.zeta_error,
                modulus=r.modulus,
                eigenvalues=tuple(complex(s) for s in r.eigenvalues),
            )
        )
    return out


def _floats(vector) -> list:
    """Python floats (``tolist`` gives the same numbers as ``float(x)`` each, at a fraction of the cost)."""
    import numpy as np

    return np.asarray(vector, dtype=float).tolist()


def _state_floats(state, shape, shape_list: Any) -> list:
    """The initial state (q, q') as floats; a start at rest on the shape, (φ, 0), shares the shape's
    float objects (a 1000-mass chain's 1000 states would otherwise hold two million floats more)."""
    import numpy as np

    state = np.asarray(state, dtype=float)
    n = len(state) // 2
    rest = state[n:]
    at_rest = not np.any(rest) and not np.any(np.signbit(rest))  # +0.0 only: the same floats as tolist's
    if shape_list is not None and at_rest and state[:n].tobytes() == np.asarray(shape, dtype=float).tobytes():
        return shape_list + [0.0] * n
    return state.tolist()


# ---- numbers: numpy, the undamped path ----------------------------------------------------------


def modal_analysis(
    M, K, C=None, count: int | None = None, exact: bool = False, lossless: bool = False
) -> list[ModeNumbers]:
    """Modes of M q̈ + C q̇ + K q = 0 sorted by natural frequency (unstable ones first, by growth).

    ``C`` holds damping and gyroscopic terms; ``K`` may be non-symmetric
    (circulatory forces). A complex eigenvalue pair with a positive real part is
    ``flutter``, a positive real eigenvalue ``unstable`` (divergence).

    ``count``: the first ``count`` modes of that order only. A symmetric undamped system of
    :data:`BANDED_FROM` coordinates or more solves for those alone (the lowest ω², which is the same
    order); every other system is solved whole and cut. ``exact``: M, K hold the entries unrounded (floats_exact).
    ``lossless``: nothing dissipates though C has a symmetric part (:func:`state_space_modes`).

    >>> [round(md.omega, 6) for md in modal_analysis([[1.0]], [[4.0]])]
    [2.0]
    """
    import numpy as np

    M = np.atleast_2d(np.asarray(M, dtype=float))
    K = np.atleast_2d(np.asarray(K, dtype=float))
    n = M.shape[0]
    if n == 0:
        return []
    M, K, exact, mass_scale = unit_mass(M, K, exact)
    Cn = None if C is None else np.atleast_2d(np.asarray(C, dtype=float)) / mass_scale
    if Cn is None or not np.any(Cn):
        out = undamped_modes(M, K, count, exact) if symmetric(K) else circulatory_modes(M, K)
    else:
        out = state_space_modes(M, K, Cn, lossless)
        if symmetric(K) and not np.any(Cn - Cn.T):  # no gyroscopic coupling: ω_n from det(K − ω²M)
            attach_undamped(out, undamped_modes(M, K), M, K, Cn)
    out = out[:count] if count is not None else out
    for md in out:
        if md.shape_mass_normalised is not None:
            md.shape_mass_normalised = md.shape_mass_normalised / np.sqrt(mass_scale)
    return out


__all__ = [
    "ROUND_OFF_ZETA",
    "SYMBOLIC_DOF_LIMIT",
    "ZERO_TOLERANCE",
    "ClosedForms",
    "Mode",
    "ModeNumbers",
    "assembled_modes",
    "closed_forms",
    "in_numbers",
    "lowest",
    "modal_analysis",
    "modes",
    "modes_of_numbers",
    "numeric_modes",
    "stability",
]
