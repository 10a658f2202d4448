"""The Python API's results: a :class:`Result` is a frozen view of a command's answer
(:mod:`vibcalc.answers`), with numpy arrays where the answer holds sequences of numbers.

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


@dataclass(frozen=True, eq=False)
class Mode:
    """One mode of vibration: ω in rad/s (|s| of a damped pair), f in Hz, ζ, its eigenvalues s of the state
    matrix as a complex numpy array, and the shape (largest component 1) as a numpy array."""

    index: int
    kind: str  # oscillatory, rigid-body, unstable, flutter, overdamped, critically-damped, massless
    omega_rad_s: float | None
    f_hz: float | None
    period_s: float | None
    zeta: float | None
    omega_d_rad_s: float | None
    growth_rate_per_s: float | None
    shape: Any  # numpy array, or None
    shape_mass_normalised: Any  # numpy array, or None
    closed_form: Any = None  # sympy expression of ω, or None
    omega_squared: Any = None  # sympy expression of ω², or None
    eigenvalues: Any = None  # numpy complex array of this mode's s [1/s] (empty for a massless direction)
    time_constant_s: float | None = None  # τ = −1/s of a real decaying root
    omega_n_rad_s: float | None = None  # the undamped system's ω (C = 0) paired with a damped mode, or None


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
            name: None if entry is None or entry["value"] is None else np.array(entry["value"], dtype=float)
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
    def response(self) -> Any:
        """response: analysis.response.Response (omega, amplitude, phase, peaks, forcing...)."""
        return getattr(self.answer, "response", None)

    @property
    def sweep(self) -> Any:
        """sweep: analysis.sweep.SweepResult (grid, omega, zeta, growth, stable, crossings...)."""
        return getattr(self.answer, "sweep", None)

    @property
    def backbone(self) -> Any:
        """backbone: analysis.backbone.Backbone (the expansion, the first correction, the exact points)."""
        return getattr(self.answer, "backbone", None)

    @property
    def cycle(self) -> Any:
        """cycle: analysis.cycle.LimitCycle (amplitude, period, multipliers, stability, the averaging)."""
        return getattr(self.answer, "cycle", None)

    @property
    def time_response(self) -> Any:
        """simulate: time_response.TimeResponse (times, positions, velocities, energy...)."""
        return getattr(self.answer, "time_response", None)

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

    def to_dict(self, unit: str = "rad/s") -> dict:
        """The JSON object of this result (schema in docs/json.md); ``unit`` is ``--unit``'s."""
        return self.answer.to_dict(unit)

    # ---- notebook display --------------------------------------------------------------

    def _repr_html_(self) -> str:
        from vibcalc.notebook import html_summary

        return html_summary(self.to_dict())

    def _repr_latex_(self) -> str | None:
        from vibcalc.notebook import latex_summary

        return latex_summary(self.to_dict())


def _findings(answer: Any) -> Any:
    """The findings of the small-oscillation analysis an answer holds (None: it holds none)."""
    inner = getattr(answer, "frequencies", None)
    return getattr(answer, "findings", None) or getattr(inner, "findings", None)


def _array(values: list) -> Any:
    import numpy as np

    return np.array([math.nan if v is None else v for v in values], dtype=float)


def _mode(mode) -> Mode:
    import numpy as np

    return Mode(
        index=mode.index,
        kind=mode.kind,
        omega_rad_s=_finite(mode.omega),
        f_hz=_finite(mode.frequency_hz),
        period_s=_finite(mode.period),
        zeta=_finite(mode.zeta),
        omega_d_rad_s=_finite(mode.omega_d),
        growth_rate_per_s=_finite(mode.growth_rate),
        shape=None if mode.shape is None else np.array([float(x) for x in mode.shape]),
        shape_mass_normalised=None
        if mode.shape_mass_normalised is None
        else np.array([float(x) for x in mode.shape_mass_normalised]),
        closed_form=mode.closed_form,
        omega_squared=mode.omega_squared,
        eigenvalues=np.array(mode.eigenvalues, dtype=complex),
        time_constant_s=_finite(mode.time_constant),
        omega_n_rad_s=_finite(mode.omega_n),
    )


def _finite(value) -> float | None:
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None
