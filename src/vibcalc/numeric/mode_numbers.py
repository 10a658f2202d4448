"""The numbers of one mode from a numeric eigenproblem (:class:`ModeNumbers`), and what the undamped and the
state-space solvers share: the relative tolerances, shape scaling, ordering."""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any, overload

from vibcalc.records import record

if TYPE_CHECKING:
    import numpy as np


# Tolerances are relative: the matrices are scaled (M to unit size, time to
# the system's own fastest rate) before any comparison, so that a MEMS
# resonator (m = 1e-12) or a huge slow mass (m = 1e30, k = 1e-30) is judged
# like a unit oscillator. ZERO_TOLERANCE: |ω²| (or |s|) below this fraction of
# the largest is zero; it sits far above round-off (~1e-16 · n) yet far below
# any physical ratio a problem file is likely to hold (a stiff link, 1e-9).
ZERO_TOLERANCE = 1e-11
ROUND_OFF_ZETA = 1e-9  # |ζ| below this is round-off and is reported as 0


@record
class ModeNumbers:
    """The numbers of one mode from the numeric eigenproblem."""

    kind: str  # oscillatory, rigid-body, unstable (divergence), flutter, overdamped, critically-damped
    omega: float | None
    zeta: float | None = None
    omega_d: float | None = None
    growth_rate: float | None = None
    shape: np.ndarray | None = None
    shape_mass_normalised: np.ndarray | None = None
    # a real initial state (q, q') that excites this mode alone
    initial_state: np.ndarray | None = None
    omega_n: float | None = None  # undamped natural frequency, det(K − ω²M) = 0
    omega_error: float | None = None  # a bound on |ω − the exact ω| (eigen.omega_bound), where one is known
    # a bound on |s − the exact s| of the mode's eigenvalue(s) (root_bounds.eigenvalue_bounds), where known
    eigenvalue_error: float | None = None
    zeta_error: float | None = None  # a bound on |ζ − the exact ζ| where ζ has its own (an overdamped mode's)
    modulus: float | None = None  # |s| of the damped eigenvalue
    # the eigenvalues s of the state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] that belong to this mode: ±iω of an
    # undamped one, the pair s, s̄ of a damped one, one real s of a real root, (0, 0) of a free direction
    eigenvalues: tuple[complex, ...] = ()
    # the displacement eigenvector, largest entry 1, when its entries are not in phase (a whirl, a
    # non-proportionally damped mode): complex; None when it is real to round-off (``shape`` is then all)
    shape_complex: np.ndarray | None = None


class Floats(Sequence[float]):
    """A vector of floats kept in a numpy array (8 bytes an entry): read as the list of Python floats it
    stands for (``tolist``'s, the same numbers as ``float(x)`` each), and equal to that list.

    A list holds a float object per entry (32 bytes): the 1000 modes of a 1000-mass chain, each with its
    shape, its mass-normalised shape and its initial state, held 80 MB of them.

    >>> v = Floats([1.0, -0.5]); v == [1.0, -0.5], v[1], list(v)
    (True, -0.5, [1.0, -0.5])
    """

    __slots__ = ("_array",)

    def __init__(self, values: Any):
        import numpy as np

        array = np.array(values, dtype=float)  # a copy of its own, which nothing else writes to
        array.flags.writeable = False
        self._array = array

    def __len__(self) -> int:
        return len(self._array)

    @overload
    def __getitem__(self, index: int) -> float: ...
    @overload
    def __getitem__(self, index: slice) -> list[float]: ...
    def __getitem__(self, index: int | slice) -> float | list[float]:
        if isinstance(index, slice):
            return self._array[index].tolist()
        return float(self._array[index])

    def __iter__(self) -> Iterator[float]:
        return iter(self._array.tolist())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Floats | list | tuple):
            return self._array.tolist() == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # as a list's: not hashable

    def __add__(self, other: Sequence[float]) -> list[float]:
        return [*self, *other]

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        return self._array if dtype is None else self._array.astype(dtype)

    def __repr__(self) -> str:
        return repr(self._array.tolist())

    def __reduce__(self) -> tuple:
        return (Floats, (self._array,))


def blank(values: Any, rows: tuple[int, ...]) -> Any:
    """``values`` with NaN (null in JSON, NaN in the API's tables, '-' in a human table) at ``rows``: the coordinates
    whose amplitude the linearization does not give (those velocity constraints make dependent, until
    :mod:`~vibcalc.analysis.modal.dependent` computes them where the mode's eigenvalue fixes them).

    >>> blank([1.0, 0.0, 0.5], (1,))
    [1.0, nan, 0.5]
    """
    if values is None or not rows:
        return values
    return [math.nan if i in rows else v for i, v in enumerate(values)]


def complex_shape(vector: np.ndarray) -> np.ndarray | None:
    """``vector`` scaled so that its largest entry is 1, when its entries are not in phase; None when
    it is real to round-off (then :func:`unit_largest` says all).

    >>> complex_shape([1j, 1.0]) is not None, complex_shape([2j, -1j])
    (True, None)
    """
    import numpy as np

    vector = np.asarray(vector, dtype=complex)
    k = int(np.argmax(np.abs(vector)))
    if vector[k] == 0:
        return None
    scaled = vector / vector[k]
    scaled[k] = 1.0  # the reference entry exactly: a complex quotient z/z can round to 1 ± 1e-16i
    return scaled if float(np.max(np.abs(scaled.imag))) > 1e-9 else None


def signed_magnitudes(shape: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A complex shape as signed magnitudes and phases in degrees in (−90°, 90°], so that φₖ = shapeₖ·e^(i·phaseₖ):
    an entry nearly in phase with the largest keeps its sign, one in antiphase its minus sign.

    >>> [list(map(float, a)) for a in signed_magnitudes([1, -0.5 + 0.01j, 1j])]
    [[1.0, -0.5000999900019995, 1.0], [0.0, -1.1457628381751022, 90.0]]
    """
    import numpy as np

    shape = np.asarray(shape, dtype=complex)
    phase = np.angle(shape, deg=True)  # (−180°, 180°]
    flip = (phase > 90) | (phase <= -90)
    magnitude = np.where(flip, -1.0, 1.0) * np.abs(shape)
    phase = np.where(phase > 90, phase - 180, np.where(phase <= -90, phase + 180, phase))
    small = np.abs(shape) < 1e-12
    magnitude[small], phase[small] = 0.0, 0.0
    return magnitude, phase + 0.0  # + 0.0: no −0.0 for the largest entry's phase


def unit_largest(vector: np.ndarray) -> np.ndarray:
    """The vector scaled so its largest entry is 1 (a complex one first rotated to be real there)."""
    import numpy as np

    vector = np.asarray(vector)
    if np.iscomplexobj(vector):
        k = int(np.argmax(np.abs(vector)))
        vector = vector / vector[k]
        vector = vector.real
    k = int(np.argmax(np.abs(vector)))
    if vector[k] == 0:
        return vector
    out = vector / vector[k]
    out[np.abs(out) < 1e-12] = 0.0
    return out


def w2_scale(M, K) -> float:
    """The size of M⁻¹K, against which an ω² is zero."""
    import numpy as np

    if not K.size:
        return 0.0
    diagonal = np.diag(M)
    if not np.count_nonzero(M - np.diag(diagonal)):  # a chain's M: no n³ solve for what a division gives
        return float(np.max(np.abs(K / diagonal[:, None])))
    return float(np.max(np.abs(np.linalg.solve(M, K))))


def mode_order(md: ModeNumbers) -> tuple:
    """The sort key of a mode: the unstable ones first, fastest growth first, then by |s| (ω undamped)."""
    unstable = md.kind in ("unstable", "flutter")
    if unstable:
        return (False, -(md.growth_rate or 0.0))
    frequency = md.modulus if md.modulus is not None else md.omega
    return (True, frequency if frequency is not None else 0.0)


def real_state(vector: np.ndarray, n: int) -> np.ndarray:
    """Re(v e^{iα}) with α chosen so the largest displacement is real and 1:
    starting there excites one complex mode pair and nothing else."""
    import numpy as np

    k = int(np.argmax(np.abs(vector[:n])))
    scaled = vector / vector[k]
    return scaled.real
