"""The results' numbers for scientific Python: read-only numpy views of the response and the time
response (the JSON objects' fields, by their names), the ``damp`` table, pandas DataFrames (the
optional extra ``vibcalc[pandas]``, imported only when a table is asked for) and the linearized system
as a ``scipy.signal.StateSpace`` with names. :mod:`vibcalc.result` hands them out.

>>> frozen(floats([1, None])).flags.writeable
False
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

MODE_COLUMNS = (
    "index",
    "kind",
    "omega_rad_s",
    "f_hz",
    "rpm",
    "period_s",
    "zeta",
    "omega_d_rad_s",
    "growth_rate_per_s",
    "omega_n_rad_s",
    "eigenvalue_modulus_rad_s",
    "time_constant_s",
)
"""The columns of a freq or modes result's :meth:`Result.to_pandas` (then ``shape[q]`` per coordinate):
the JSON ``modes`` fields of the same names, nan for null."""


def pandas_module() -> Any:
    """pandas, imported now (it is the optional extra ``vibcalc[pandas]``); a clear error without it."""
    try:
        import pandas
    except ImportError:
        raise ModuleNotFoundError(
            "to_pandas() needs pandas, which vibcalc does not install by itself: "
            "install the extra, pip install 'vibcalc[pandas]' (or pip install pandas)",
            name="pandas",
        ) from None
    return pandas


@dataclass(frozen=True)
class Damp:
    """The eigenvalues s of the linearized state matrix (``poles``, complex), each with ωn = |s| in
    rad/s (``wn``) and ζ = −Re(s)/|s| (``zeta``, nan for s = 0) and the ``mode`` it belongs to:
    MATLAB's and python-control's ``damp`` table. ``wn, zeta, poles = r.damp()`` unpacks it."""

    mode: Any
    poles: Any
    wn: Any
    zeta: Any

    def __iter__(self):
        return iter((self.wn, self.zeta, self.poles))

    def to_pandas(self) -> Any:
        """Columns ``mode``, ``s`` (complex), ``wn_rad_s``, ``zeta``: one row per eigenvalue."""
        pd = pandas_module()
        return pd.DataFrame({"mode": self.mode, "s": self.poles, "wn_rad_s": self.wn, "zeta": self.zeta})


@dataclass(frozen=True)
class SteadyState:
    """The steady state at the file's own excitation frequency: ``omega_rad_s``, ``f_hz``, ``amplitude``
    and ``phase_deg`` (nan for a coordinate at rest) per coordinate, ``transmissibility`` (base excitation)
    or None: the JSON ``at_forcing`` object, as numpy arrays in the order of ``coordinates``."""

    coordinates: tuple[str, ...]
    omega_rad_s: float
    f_hz: float
    amplitude: Any
    phase_deg: Any
    transmissibility: Any = None

    @property
    def omega(self) -> float:
        """Ω in rad/s (the name the core uses)."""
        return self.omega_rad_s

    @property
    def phase(self) -> Any:
        """``phase_deg`` (the name the core uses)."""
        return self.phase_deg


@dataclass(frozen=True)
class FrequencyResponse:
    """A response result's numbers (the JSON ``response`` object) as numpy arrays: ``omega_rad_s`` and
    ``f_hz`` (points,), ``amplitude``, ``phase_deg`` and ``transmissibility`` (coordinates, points) —
    row j is ``coordinates[j]``'s curve, the JSON's ``curves[name]`` —, ``natural_frequencies_rad_s``,
    the refined ``peaks`` (analysis.response.Peak) and the steady state ``forcing`` at the file's own
    frequency (:class:`SteadyState`, None without a value); ``closed_form`` (1 DOF) is (|X̂|(ω), φ(ω))."""

    coordinates: tuple[str, ...]
    frequency_symbol: str
    kind: str
    excitation: tuple[str, ...]
    omega_rad_s: Any
    f_hz: Any
    amplitude: Any
    phase_deg: Any
    transmissibility: Any
    natural_frequencies_rad_s: Any
    damped: bool
    peaks: tuple[Any, ...]
    forcing: SteadyState | None
    support_amplitude: float | None
    closed_form: Any

    @classmethod
    def of(cls, response: Any) -> FrequencyResponse:
        """The view of an analysis.response.Response."""
        import numpy as np

        def table(rows: Any) -> Any:
            return None if rows is None else frozen(floats(rows).reshape(len(response.coordinates), -1))

        omega = floats(response.omega)
        at = response.forcing
        forcing = None
        if at is not None:
            forcing = SteadyState(
                tuple(response.coordinates),
                float(at.omega),
                float(at.omega) / (2 * math.pi),
                frozen(floats(at.amplitude)),
                frozen(floats(at.phase)),
                None if at.transmissibility is None else frozen(floats(at.transmissibility)),
            )
        return cls(
            coordinates=tuple(response.coordinates),
            frequency_symbol=response.frequency,
            kind=response.kind,
            excitation=tuple(response.lines),
            omega_rad_s=frozen(omega),
            f_hz=frozen(np.array([w / (2 * math.pi) for w in response.omega], dtype=float)),
            amplitude=table(response.amplitude),
            phase_deg=table(response.phase),
            transmissibility=table(response.transmissibility),
            natural_frequencies_rad_s=frozen(floats(response.natural)),
            damped=response.damped,
            peaks=tuple(response.peaks),
            forcing=forcing,
            support_amplitude=response.support_amplitude,
            closed_form=response.closed_form,
        )

    @property
    def omega(self) -> Any:
        """``omega_rad_s`` (the name the core uses)."""
        return self.omega_rad_s

    @property
    def phase(self) -> Any:
        """``phase_deg`` (the name the core uses)."""
        return self.phase_deg

    def to_pandas(self) -> Any:
        """One row per frequency: ``omega_rad_s``, ``f_hz``, then ``amplitude[q]``, ``phase_deg[q]`` (and
        ``transmissibility[q]`` under base excitation) for each coordinate q in turn."""
        pd = pandas_module()
        data: dict[str, Any] = {"omega_rad_s": self.omega_rad_s, "f_hz": self.f_hz}
        for j, name in enumerate(self.coordinates):
            data[f"amplitude[{name}]"] = self.amplitude[j]
            data[f"phase_deg[{name}]"] = self.phase_deg[j]
            if self.transmissibility is not None:
                data[f"transmissibility[{name}]"] = self.transmissibility[j]
        return pd.DataFrame(data)


@dataclass(frozen=True)
class TimeHistory:
    """A simulate result's numbers (the JSON ``simulation`` object) as numpy arrays: ``times_s`` (rows,),
    ``positions`` and ``velocities`` (rows, coordinates), ``energy`` (rows,) or None when it is not
    conserved; the start (``initial_positions``, ``initial_velocities``, ``equilibrium``, per coordinate),
    ``until_s``, ``every_s``, the integrator's ``method``, ``rtol``, ``atol`` and ``evaluations``; with
    velocity constraints ``constraint_drift`` (the largest |A(q) q̇| along the run; else None); a lumped
    system's ``position_errors`` and ``velocity_errors`` (rows, coordinates), a bound on each number (the JSON's
    ``error_bounds``; None for a continuous member, whose bounds are in its ``member`` object)."""

    coordinates: tuple[str, ...]
    start: str
    times_s: Any
    positions: Any
    velocities: Any
    energy: Any
    energy_drift: float | None
    energy_relative_drift: float | None
    initial_positions: Any
    initial_velocities: Any
    equilibrium: Any
    until_s: float
    every_s: float
    forced: bool
    conservative: bool
    method: str
    rtol: float
    atol: float
    evaluations: int
    constraint_drift: float | None = None  # max |A(q) q̇| with velocity constraints, else None
    position_errors: Any = None  # a bound on each of positions (a lumped system's integration), else None
    velocity_errors: Any = None

    @classmethod
    def of(cls, motion: Any) -> TimeHistory:
        """The view of a time_response.TimeResponse."""
        n = len(motion.coordinates)

        def rows(values: Any) -> Any:
            return frozen(floats(values).reshape(-1, n))

        return cls(
            coordinates=tuple(motion.coordinates),
            start=motion.start,
            times_s=frozen(floats(motion.times)),
            positions=rows(motion.positions),
            velocities=rows(motion.velocities),
            energy=None if motion.energy is None else frozen(floats(motion.energy)),
            energy_drift=finite(motion.energy_drift),
            energy_relative_drift=finite(motion.energy_relative_drift),
            initial_positions=frozen(floats(motion.initial_positions)),
            initial_velocities=frozen(floats(motion.initial_velocities)),
            equilibrium=frozen(floats(motion.equilibrium)),
            until_s=motion.until,
            every_s=motion.every,
            forced=motion.forced,
            conservative=motion.conservative,
            method=motion.method,
            rtol=motion.rtol,
            atol=motion.atol,
            evaluations=motion.steps,
            constraint_drift=finite(motion.constraint_drift),
            position_errors=None if motion.position_errors is None else rows(motion.position_errors),
            velocity_errors=None if motion.velocity_errors is None else rows(motion.velocity_errors),
        )

    @property
    def times(self) -> Any:
        """``times_s`` (the name the core uses)."""
        return self.times_s

    def to_pandas(self) -> Any:
        """One row per output time: ``time_s``, each coordinate q, each velocity ``q'`` (the problem
        language's name for it), and ``energy`` when it is conserved."""
        pd = pandas_module()
        data: dict[str, Any] = {"time_s": self.times_s}
        data.update({name: self.positions[:, j] for j, name in enumerate(self.coordinates)})
        data.update({f"{name}'": self.velocities[:, j] for j, name in enumerate(self.coordinates)})
        if self.energy is not None:
            data["energy"] = self.energy
        return pd.DataFrame(data)


def sweep_frame(sweep: Any) -> Any:
    """A sweep's grid as a DataFrame, one row per grid point: each swept parameter, ``equilibrium[q]`` per
    coordinate, then ``omega_rad_s[i]``, ``zeta[i]``, ``growth_rate_per_s[i]`` per mode i (from 1), and
    ``stable``; periodic coefficients (a Floquet sweep): ``growth_rate_per_s[1]`` = ln(max |μ|)/T, then
    ``period_s`` and ``largest_multiplier``."""
    pd = pandas_module()
    data: dict[str, Any] = {name: sweep.grid[:, i] for i, name in enumerate(sweep.parameters)}
    data.update({f"equilibrium[{name}]": sweep.equilibrium[:, i] for i, name in enumerate(sweep.coordinates)})
    for label, values in (("omega_rad_s", sweep.omega), ("zeta", sweep.zeta), ("growth_rate_per_s", sweep.growth)):
        data.update({f"{label}[{i + 1}]": values[:, i] for i in range(values.shape[1])})
    if sweep.floquet is not None:  # periodic coefficients: the growth rate is ln(max |μ|)/T
        data["period_s"] = sweep.floquet.period
        data["largest_multiplier"] = sweep.floquet.largest
    data["stable"] = sweep.stable
    return pd.DataFrame(data)


def statespace(coordinates: tuple[str, ...], mass: Any, damping: Any, gyroscopic: Any, stiffness: Any) -> Any:
    """x' = A x + B u, y = C x + D u of M q̈ + (C + G) q̇ + K q = Q, as a ``scipy.signal.StateSpace``:
    x = y = (q, q̇), u = Q (the generalized force on each coordinate), A = [[0, I], [−M⁻¹K, −M⁻¹(C + G)]],
    B = [[0], [M⁻¹]], C = I, D = 0 (``+ 0.0``: no −0 entries). The names are attributes of the object:
    ``state_names`` and ``output_names`` (``x``, ..., ``x'``, ...), ``input_names`` (``Q_x``, ...).

    >>> import numpy as np
    >>> sys = statespace(("x",), np.eye(1), np.zeros((1, 1)), np.zeros((1, 1)), 4 * np.eye(1))
    >>> sys.input_names, sys.output_names, sys.A.tolist()
    (('Q_x',), ('x', "x'"), [[0.0, 1.0], [-4.0, 0.0]])
    """
    import numpy as np
    from scipy import signal

    from vibcalc.errors import PhysicsError, codes

    n = len(coordinates)
    M = np.asarray(mass, dtype=float)
    if n == 0 or np.linalg.matrix_rank(M) < n:
        raise PhysicsError(
            "to_statespace: M is singular (a coordinate without inertia), so q̈ has no explicit form",
            hint="give every coordinate inertia, or condense the massless ones out of the model",
            code=codes.PHYSICS,
        )
    Minv = np.linalg.inv(M)
    zero, one = np.zeros((n, n)), np.eye(n)
    A = np.block([[zero, one], [-Minv @ np.asarray(stiffness, dtype=float), -Minv @ (damping + gyroscopic)]]) + 0.0
    B = np.vstack([zero, Minv])
    system = signal.StateSpace(A, B, np.eye(2 * n), np.zeros((2 * n, n)))
    states = (*coordinates, *(f"{name}'" for name in coordinates))
    system.state_names = states
    system.output_names = states
    system.input_names = tuple(f"Q_{name}" for name in coordinates)
    return system


def floats(values: Any) -> Any:
    """A numpy float array of numbers (nan for None)."""
    import numpy as np

    def one(v: Any) -> Any:
        if v is None:
            return math.nan
        if isinstance(v, list | tuple):
            return [one(x) for x in v]
        return v

    return np.array(one(list(values)), dtype=float)


def modes_frame(modes: Any, names: tuple[str, ...]) -> Any:
    """A freq or modes result's DataFrame: one row per mode (result.Mode), the columns of
    :data:`MODE_COLUMNS`, then ``shape[q]`` for each mode coordinate q (nan without a shape), and
    ``phase_deg[q]`` when some shape's entries are not in phase (0 for an in-phase shape)."""
    pd = pandas_module()
    phased = any(mode.shape_phase_deg is not None for mode in modes)
    rows = []
    for mode in modes:
        shape = mode.shape if mode.shape is not None else [math.nan] * len(names)
        row = {column: getattr(mode, column) for column in MODE_COLUMNS}
        row.update({f"shape[{name}]": float(x) for name, x in zip(names, shape)})
        if phased:
            phase = mode.shape_phase_deg if mode.shape_phase_deg is not None else [0.0] * len(names)
            phase = phase if mode.shape is not None else [math.nan] * len(names)
            row.update({f"phase_deg[{name}]": float(x) for name, x in zip(names, phase)})
        rows.append(row)
    columns = [*MODE_COLUMNS, *(f"shape[{name}]" for name in names)]
    columns += [f"phase_deg[{name}]" for name in names] if phased else []
    return pd.DataFrame(rows, columns=columns).astype({c: float for c in columns[2:]})


def frozen(array: Any) -> Any:
    """A numpy array made read-only: a result is frozen, its arrays too."""
    array.setflags(write=False)
    return array


def finite(value: Any) -> float | None:
    """A number as a float, None for a missing or non-finite one (the JSON's null)."""
    if value is None:
        return None
    number = float(value)
    return number if math.isfinite(number) else None
