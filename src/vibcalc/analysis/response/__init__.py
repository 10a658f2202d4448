"""Forced response: H(ω) = (K − ω²M + iω(C + G))⁻¹ F̂(ω) under harmonic excitation (``vibcalc response``).

The core is split by job; this module keeps the one import path everyone uses:

- :mod:`~vibcalc.analysis.response.excitation`: reading the harmonic forcing F(t) = Re(F̂(Ω) e^{iΩt}) from the
  linearized equations (forces, moving supports), the checks and refusals (``mean_forms`` and ``support_points``
  from :mod:`~vibcalc.analysis.moving_supports`);
- :mod:`~vibcalc.analysis.response.frequency`: the solve over a log-spaced range, the refined peaks,
  the 1-DOF closed form (``forced_response``, ``Response``);
- :mod:`~vibcalc.analysis.response.bode`: the figure (``response_figure``);
- :mod:`~vibcalc.analysis.response.export`: the numbers ``--export`` writes (``linear_system``, ``LinearSystem``).
"""

from __future__ import annotations

from vibcalc.analysis.moving_supports import mean_forms, support_points
from vibcalc.analysis.response.bode import response_figure
from vibcalc.analysis.response.excitation import OMEGA, Excitation, excitation
from vibcalc.analysis.response.export import LinearSystem, linear_system
from vibcalc.analysis.response.frequency import (
    DECADE,
    DEFAULT_POINTS,
    MAX_POINTS,
    MIN_POINTS,
    ForcedSystem,
    Peak,
    Response,
    SteadyState,
    forced_response,
    forced_system,
)

__all__ = [
    "DECADE",
    "DEFAULT_POINTS",
    "MAX_POINTS",
    "MIN_POINTS",
    "OMEGA",
    "Excitation",
    "ForcedSystem",
    "LinearSystem",
    "Peak",
    "Response",
    "SteadyState",
    "excitation",
    "forced_response",
    "forced_system",
    "linear_system",
    "mean_forms",
    "response_figure",
    "support_points",
]
