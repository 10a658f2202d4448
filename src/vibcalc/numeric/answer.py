"""The numeric route's answer (:class:`NumericFrequencies`) and the steps its two rules share: the
general route's undamped modes of rounded M and K (:func:`oscillating_modes`) and its stability label
(:func:`label`), each giving Doubt where it cannot vouch for the general route's answer.

>>> NumericFrequencies("p", "", ()).quiet("rad/s")
[]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc.numeric.digits import quiet_number
from vibcalc.numeric.exact import Doubt

SYMBOLIC_DOF_LIMIT = 3  # closed forms are sought up to this many DOF when the parameters have values
ROUTE_DOF_LIMIT = 40  # beyond, the exact matrices in fractions cost more than the general route's


@dataclass(frozen=True)
class Note:
    """A note on stderr, as the general route's answer notes (``text``)."""

    text: str


@dataclass(frozen=True)
class NumericFrequencies:
    """``freq``'s answer by the numeric route: the file, the modes' numbers (ModeNumbers, lowest first) and
    the notes; what ``-q`` prints (:meth:`quiet`). No warnings, no check: the rule admits no problem that has
    them."""

    file: str
    title: str
    modes: tuple
    notes: tuple[Note, ...] = ()
    warnings: tuple = ()
    passed: bool | None = None
    linear_system: Any = None

    def quiet(self, unit: str) -> list[str]:
        """``-q``'s lines, one frequency a line (the general route's rule)."""
        lines = [quiet_number(mode, unit) for mode in self.modes]
        assert all(line is not None for line in lines)  # numbers only: no closed form
        return [line for line in lines if line is not None]


def oscillating_modes(M: Any, K: Any, exact: bool) -> list:
    """The general route's undamped modes of the rounded M and K (``exact``: its ``floats_exact``), or Doubt
    where K is not symmetric or a mode does not oscillate."""
    from vibcalc.numeric.eigen import symmetric, undamped_modes, unit_mass

    if not symmetric(K):
        raise Doubt("K not symmetric")
    Ms, Ks, exact, _ = unit_mass(M, K, exact)
    modes = undamped_modes(Ms, Ks, None, exact)
    if any(md.kind != "oscillatory" or not md.omega for md in modes):
        raise Doubt("a mode that does not oscillate")
    return modes


def label(lam: Any, scale: float) -> str:
    """The general route's label (zero within 1e-9 of the scale, a root made exact), or Doubt where an
    eigenvalue is within a thousand times that of the threshold: other rounding could move it across."""
    import numpy as np

    zero = 1e-9 * scale
    if np.any(np.abs(lam) <= 1e3 * zero):
        raise Doubt("an eigenvalue near zero")
    return "unstable" if np.any(lam < 0) else "stable"
