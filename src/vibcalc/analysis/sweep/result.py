"""The result of a sweep: its grid and the numbers at every grid point (:class:`SweepResult`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from vibcalc.analysis.sweep.crossings import Crossing
from vibcalc.analysis.sweep.grid import Axis

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

#: ω = nΩ lines of a Campbell diagram, by default.
DEFAULT_ORDERS = (1, 2)


@dataclass(frozen=True)
class FloquetGrid:
    """The Floquet numbers of a sweep whose coefficients are periodic in t (rows: grid points)."""

    period: np.ndarray  # (points,) T [s]
    multipliers: np.ndarray  # (points, 2n) complex, the largest |μ| first

    @property
    def largest(self) -> np.ndarray:
        """max |μ| per grid point."""
        import numpy as np

        return np.max(np.abs(self.multipliers), axis=1)


@dataclass(frozen=True)
class SweepResult:
    """A sweep's grid and numbers (rows: grid points, the first parameter varying fastest)."""

    problem: str
    coordinates: tuple[str, ...]
    axes: tuple[Axis, ...]
    grid: np.ndarray  # (points, parameters)
    equilibrium: np.ndarray  # (points, coordinates)
    omega: np.ndarray  # (points, modes)
    zeta: np.ndarray
    growth: np.ndarray
    stable: np.ndarray  # (points,) bool
    crossings: tuple[Crossing, ...]
    undamped: bool
    moving_equilibrium: bool
    campbell: str | None = None  # the rotation rate of a Campbell diagram
    orders: tuple[int, ...] = DEFAULT_ORDERS
    notes: tuple[str, ...] = field(default_factory=tuple)
    floquet: FloquetGrid | None = None  # periodic coefficients: omega and zeta have no columns, growth one
    errors: np.ndarray | None = None  # (points, modes) a member's finite-element ω bounds (0: exact), else None
    roots: np.ndarray | None = None  # (points, modes, 2) a column's two real eigenvalues s (larger first), NaN else
    # (points, modes) a lumped sweep's bound on |s − the exact s| of each column's eigenvalues (freq's: their
    # condition numbers, a double root's Jordan-chain bound), inf where none is known; it bounds ω, σ and the
    # real roots, and ζ by 2e/|s|
    eigenvalue_errors: np.ndarray | None = None

    @property
    def periodic(self) -> bool:
        """Whether the coefficients are periodic in t (a Floquet sweep, a Strutt diagram on two axes)."""
        return self.floquet is not None

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    @property
    def modes(self) -> int:
        return int(self.omega.shape[1])
