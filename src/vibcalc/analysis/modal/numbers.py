"""The numbers of one mode from a numeric eigenproblem (:class:`ModeNumbers`), and what the undamped and the
state-space solvers share: the relative tolerances, shape scaling, ordering."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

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


@dataclass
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
    modulus: float | None = None  # |s| of the damped eigenvalue
    # the eigenvalues s of the state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] that belong to this mode: ±iω of an
    # undamped one, the pair s, s̄ of a damped one, one real s of a real root, (0, 0) of a free direction
    eigenvalues: tuple[complex, ...] = ()
    # the displacement eigenvector, largest entry 1, when its entries are not in phase (a whirl, a
    # non-proportionally damped mode): complex; None when it is real to round-off (``shape`` is then all)
    shape_complex: np.ndarray | None = None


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


# |ζ − 1| within this is ζ = 1: the double root −ω of critical damping splits by ~1e-8 in floating point
CRITICAL = 1e-6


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
