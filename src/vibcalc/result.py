"""The Python API's results: a :class:`Result` is a frozen view of a command's answer
(:mod:`vibcalc.answers`), with numpy arrays (read-only) where the answer holds sequences of numbers:
everything the JSON object holds, by the same names. Tables come out as pandas DataFrames
(:meth:`Result.to_pandas`, the ``pandas`` extra) and the linear system as a
``scipy.signal.StateSpace`` with named inputs, outputs and states (:meth:`Result.to_statespace`).

>>> import vibcalc
>>> vibcalc.parse("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x").freq().modes[0].f_hz
0.3183098861837907
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from vibcalc.errors import VibcalcError
from vibcalc.tables import Damp, FrequencyResponse, TimeHistory, finite, frozen, modes_frame, statespace, sweep_frame


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode of vibration: ω in rad/s (|s| of a damped pair), f in Hz, ζ, its eigenvalues s of the state
    matrix as a complex numpy array, and the shape (largest component 1) as a numpy array: the JSON
    ``modes`` entry's fields by the same names (docs/json.md), numbers as floats (None for the JSON's
    null), closed forms as sympy expressions, sequences as read-only numpy arrays."""

    index: int
    # oscillatory, rigid-body, unstable, flutter(-decaying), divergence-decaying, overdamped, critically-damped,
    # massless
    kind: str
    omega_rad_s: float | None
    f_hz: float | None
    period_s: float | None
    zeta: float | None
    omega_d_rad_s: float | None
    growth_rate_per_s: float | None
    shape: Any  # numpy array, or None
    shape_mass_normalised: Any  # numpy array, or None
    closed_form: Any = None  # sympy expression of ω, or None (an unstable mode has no real ω)
    omega_squared: Any = None  # sympy expression of ω², or None
    eigenvalues: Any = None  # numpy complex array of this mode's s [1/s] (empty for a massless direction)
    time_constant_s: float | None = None  # τ = −1/s of a real decaying root
    omega_n_rad_s: float | None = None  # the undamped system's ω (C = 0) paired with a damped mode, or None
    rpm: float | None = None  # ω in revolutions per minute
    eigenvalue_modulus_rad_s: float | None = None  # |s| of a damped (or circulatory) pair, or None
    zeta_closed_form: Any = None  # sympy expression of ζ, or None
    shape_closed_form: Any = None  # sympy column Matrix: the null vector of K − ω²M (first nonzero entry 1), or None
    shape_phase_deg: Any = None  # numpy array: the phases [deg] of a shape not in phase (φ = shape·e^(i·phase))
    growth_rate_closed_form: Any = None  # sympy expression of σ of an unstable mode (s = ±σ), or None

    @property
    def shape_complex(self) -> Any:
        """φ as a complex numpy array (largest entry 1): ``shape·e^(i·phase)``; real when in phase."""
        import numpy as np

        if self.shape is None:
            return None
        phase = 0.0 if self.shape_phase_deg is None else np.radians(self.shape_phase_deg)
        return frozen(np.asarray(self.shape, dtype=float) * np.exp(1j * phase))


@dataclass(frozen=True)
class Matrices:
    """M, C, G, K of the linearised equations about the equilibrium, as sympy matrices,
    over ``coordinates``; :meth:`arrays` gives them as numpy arrays."""

    coordinates: tuple[str, ...]
    mass: Any
    stiffness: Any
    damping: Any
    gyroscopic: Any
    _values: Mapping[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def arrays(self) -> dict[str, Any]:
        """``{"mass": ndarray, ...}``: the matrices in numbers (a matrix that needs a
        parameter without a value is None). The numbers are the JSON output's."""
        import numpy as np

        return {
            name: None if entry is None or entry["value"] is None else frozen(np.array(entry["value"], dtype=float))
            for name, entry in self._values.items()
        }


@dataclass(frozen=True)
class Result:
    """What one command found: a thin view of its answer (:mod:`vibcalc.answers`, in ``answer``).
    ``to_dict()`` is the CLI's JSON object for it; sequences of numbers are numpy arrays."""

    answer: Any = field(repr=False)

    @property
    def command(self) -> str:
        """The command that answered (freq, modes, derive, ...)."""
        return self.answer.command

    @property
    def file(self) -> str:
        return self.answer.file

    @property
    def title(self) -> str:
        return self.answer.title

    @property
    def coordinates(self) -> tuple[str, ...]:
        return self.answer.problem.coordinates

    @property
    def generalized_coordinates(self) -> tuple[str, ...]:
        return self.answer.reduced.generalized

    @property
    def dof(self) -> int | None:
        """The degrees of freedom (None for a continuous member: infinitely many)."""
        return self.answer.problem.dof

    @property
    def parameters(self) -> dict[str, Any]:
        """Parameter name → sympy value or None."""
        return dict(self.answer.problem.parameters)

    @property
    def modes(self) -> tuple[Mode, ...]:
        """Each mode (:class:`Mode`), lowest first; none for check, derive without steps, sweep."""
        return tuple(_mode(mode) for mode in getattr(self.answer, "modes", ()))

    @property
    def matrices(self) -> Matrices | None:
        """M, C, G, K about the equilibrium (None where the question has none)."""
        found = _findings(self.answer)
        if found is None or found.linear.matrices is None:
            return None
        matrices = found.linear.matrices
        numbers_ = self.to_dict()["matrices"]
        return Matrices(
            coordinates=matrices.coordinates,
            mass=matrices.mass,
            stiffness=matrices.stiffness,
            damping=matrices.damping,
            gyroscopic=matrices.gyroscopic,
            _values={name: numbers_[name] for name in ("mass", "stiffness", "damping", "gyroscopic")},
        )

    @property
    def equations(self) -> tuple:
        """Lagrange's equations in q(t) (derive), sympy Eq."""
        return tuple(getattr(self.answer, "equations", ()))

    @property
    def passed(self) -> bool | None:
        """verify: whether every mode agreed with the simulation (None for the other commands)."""
        return self.answer.passed

    @property
    def response(self) -> FrequencyResponse | None:
        """response: the curves and peaks (:class:`FrequencyResponse`, numpy arrays), None for the other commands."""
        found = getattr(self.answer, "response", None)
        return None if found is None else FrequencyResponse.of(found)

    @property
    def nonlinear_response(self) -> Any:
        """response --nonlinear: analysis.harmonic.NonlinearResponse (omega, amplitude, phase, peak, stable,
        multiplier, residual, coefficients, piece as read-only numpy arrays; folds...)."""
        import dataclasses

        import numpy as np

        found = getattr(self.answer, "nonlinear", None)
        if found is None:
            return None
        arrays = ("omega", "amplitude", "phase", "peak", "multiplier", "residual", "coefficients", "natural")
        numbers_ = {name: frozen(np.array(getattr(found, name), dtype=float)) for name in arrays}
        numbers_["stable"] = frozen(np.array(found.stable, dtype=bool))
        numbers_["piece"] = frozen(np.array(found.piece, dtype=int))
        return dataclasses.replace(found, **numbers_)

    @property
    def sweep(self) -> Any:
        """sweep: analysis.sweep.SweepResult (grid, omega, zeta, growth, stable as read-only numpy arrays,
        crossings...), None for the other commands."""
        import dataclasses

        found = getattr(self.answer, "sweep", None)
        if found is None:
            return None
        arrays = ("grid", "equilibrium", "omega", "zeta", "growth", "stable")
        return dataclasses.replace(found, **{name: frozen(getattr(found, name).copy()) for name in arrays})

    @property
    def backbone(self) -> Any:
        """backbone: analysis.backbone.Backbone (the expansion, the first correction, the exact points)."""
        return getattr(self.answer, "backbone", None)

    @property
    def cycle(self) -> Any:
        """cycle: analysis.cycle.LimitCycle (amplitude, period, multipliers, stability, the averaging)."""
        return getattr(self.answer, "cycle", None)

    @property
    def time_response(self) -> TimeHistory | None:
        """simulate: q(t) and q̇(t) (:class:`TimeHistory`, numpy arrays), None for the other commands."""
        found = getattr(self.answer, "time_response", None)
        return None if found is None else TimeHistory.of(found)

    @property
    def notes(self) -> tuple[str, ...]:
        """The notes under the results, as sentences."""
        return tuple(note.text for note in self.answer.notes)

    @property
    def warnings(self) -> tuple[VibcalcError, ...]:
        return tuple(self.answer.warnings)

    @property
    def mode_selection(self) -> tuple[int, int] | None:
        """modes=N: (N, how many modes there are in all)."""
        found = _findings(self.answer)
        return None if found is None else found.modal.selection

    @property
    def frequencies(self) -> Any:
        """ω of each mode in rad/s, a numpy array (nan where a mode has no frequency)."""
        return _array([mode.omega_rad_s for mode in self.modes])

    @property
    def eigenvalues(self) -> Any:
        """Every eigenvalue s [1/s] of the linearized state matrix, mode by mode, as a complex numpy array
        (each mode's ``eigenvalues`` in turn; with ``modes=N`` only those of the N listed)."""
        import numpy as np

        arrays = [mode.eigenvalues for mode in self.modes if mode.eigenvalues is not None]
        return np.concatenate(arrays) if arrays else np.zeros(0, dtype=complex)

    @property
    def frequencies_hz(self) -> Any:
        """f = ω/2π of each mode in Hz, a numpy array (nan where a mode has no frequency)."""
        return _array([mode.f_hz for mode in self.modes])

    @property
    def frequencies_rpm(self) -> Any:
        """ω of each mode in revolutions per minute, a numpy array (the JSON's ``rpm``)."""
        return _array([mode.rpm for mode in self.modes])

    @property
    def omega_n(self) -> Any:
        """The undamped natural frequency (C = 0) of each mode in rad/s, a numpy array (the JSON's
        ``omega_n_rad_s``; nan where the analysis pairs none with a mode)."""
        return _array([mode.omega_n_rad_s for mode in self.modes])

    @property
    def zeta(self) -> Any:
        """The damping ratio ζ of each mode, a numpy array (nan where a mode has none)."""
        return _array([mode.zeta for mode in self.modes])

    @property
    def mode_coordinates(self) -> tuple[str, ...]:
        """The coordinates the shapes' entries belong to (the JSON's ``mode_coordinates``)."""
        found = _findings(self.answer)
        return () if found is None else tuple(found.modal.coordinates)

    def damp(self) -> Damp:
        """Each eigenvalue s of the linearized state matrix with its natural frequency ωn = |s| and
        damping ratio ζ = −Re(s)/|s|, like MATLAB's and python-control's ``damp`` (:class:`Damp`;
        ``wn, zeta, poles = r.damp()`` unpacks as python-control's does)."""
        import numpy as np

        index = [mode.index for mode in self.modes for _ in mode.eigenvalues]
        poles = np.array(self.eigenvalues, dtype=complex)
        wn = np.abs(poles)
        with np.errstate(invalid="ignore", divide="ignore"):
            zeta = np.where(wn > 0, -poles.real / np.where(wn > 0, wn, 1.0), math.nan)
        return Damp(frozen(np.array(index, dtype=int)), frozen(poles), frozen(wn), frozen(zeta))

    def to_pandas(self) -> Any:
        """The result's table as a pandas DataFrame (needs the ``pandas`` extra: ``vibcalc[pandas]``).

        freq and modes: one row per mode, the columns of :data:`MODE_COLUMNS` then ``shape[q]`` for each
        of ``mode_coordinates``; response: :meth:`FrequencyResponse.to_pandas`; sweep: one row per grid
        point (:func:`sweep_frame`); simulate: :meth:`TimeHistory.to_pandas`."""
        if self.command in ("freq", "modes") and self.dof is not None:
            return modes_frame(self.modes, self.mode_coordinates)
        if self.response is not None:
            return self.response.to_pandas()
        if self.time_response is not None:
            return self.time_response.to_pandas()
        if self.sweep is not None:
            return sweep_frame(self.sweep)
        from vibcalc.errors import UsageError, codes

        raise UsageError(
            f"to_pandas: a {self.command} result has no table (freq, modes, response, sweep and simulate have)",
            code=codes.USAGE,
        )

    def to_statespace(self) -> Any:
        """The linearized system as a ``scipy.signal.StateSpace`` (:func:`statespace`): states and
        outputs (q, q̇), inputs the generalized forces Q on each coordinate; the names in its
        ``state_names``, ``input_names`` and ``output_names``. Needs numbers for M, C, G, K and M
        regular (a PhysicsError says which is missing)."""
        from vibcalc.errors import PhysicsError, codes

        matrices = self.matrices
        if matrices is None:
            raise PhysicsError(
                f"to_statespace: a {self.command} result has no linearized M, C, G, K (freq and modes have)",
                code=codes.PHYSICS,
            )
        arrays = matrices.arrays()
        missing = [name for name, value in arrays.items() if value is None]
        if missing:
            raise PhysicsError(
                "to_statespace: " + ", ".join(missing) + " need a value for every parameter they hold",
                hint="give the parameters values (in the file or with set=)",
                code=codes.PHYSICS,
            )
        return statespace(
            matrices.coordinates, arrays["mass"], arrays["damping"], arrays["gyroscopic"], arrays["stiffness"]
        )

    def to_dict(self, unit: str = "rad/s") -> dict:
        """The JSON object of this result (schema in docs/json.md); ``unit`` is ``--unit``'s."""
        return self.answer.to_dict(unit)

    # ---- notebook display --------------------------------------------------------------

    def _repr_html_(self) -> str:
        from vibcalc.notebook import html_view

        return html_view(self.answer)

    def _repr_latex_(self) -> str | None:
        from vibcalc.notebook import latex_summary

        return latex_summary(self.to_dict())


def _findings(answer: Any) -> Any:
    """The findings of the small-oscillation analysis an answer holds (None: it holds none)."""
    inner = getattr(answer, "frequencies", None)
    return getattr(answer, "findings", None) or getattr(inner, "findings", None)


def _array(values: list) -> Any:
    import numpy as np

    return frozen(np.array([math.nan if v is None else v for v in values], dtype=float))


def _mode(mode) -> Mode:
    import numpy as np
    import sympy as sp

    from vibcalc.render.text import in_unit

    return Mode(
        index=mode.index,
        kind=mode.kind,
        omega_rad_s=finite(mode.omega),
        f_hz=finite(mode.frequency_hz),
        period_s=finite(mode.period),
        zeta=finite(mode.zeta),
        omega_d_rad_s=finite(mode.omega_d),
        growth_rate_per_s=finite(mode.growth_rate),
        shape=None if mode.shape is None else frozen(np.array([float(x) for x in mode.shape])),
        shape_mass_normalised=None
        if mode.shape_mass_normalised is None
        else frozen(np.array([float(x) for x in mode.shape_mass_normalised])),
        closed_form=mode.closed_form,
        growth_rate_closed_form=mode.growth_rate_closed_form,
        omega_squared=mode.omega_squared,
        eigenvalues=frozen(np.array(mode.eigenvalues, dtype=complex)),
        time_constant_s=finite(mode.time_constant),
        omega_n_rad_s=finite(mode.omega_n),
        rpm=finite(in_unit(mode.omega, "rpm")),
        eigenvalue_modulus_rad_s=finite(mode.modulus),
        zeta_closed_form=mode.zeta_closed_form,
        shape_closed_form=None
        if mode.shape_closed_form is None
        else sp.ImmutableMatrix(len(mode.shape_closed_form), 1, list(mode.shape_closed_form)),
        shape_phase_deg=None if mode.shape_phase_deg is None else frozen(np.array(mode.shape_phase_deg, dtype=float)),
    )
