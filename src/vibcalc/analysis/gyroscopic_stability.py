"""The stability of a gyroscopic equilibrium from its closed-form modes: K alone does not decide it (a
sleeping top's K is negative definite), the roots ω² of det(s²M + s(C + G) + K) = 0 do."""

from __future__ import annotations

from typing import Any

from vibcalc.errors import VibcalcError


def gyroscopic_stability(analysis: Any) -> tuple[str, Any] | None:
    """(word, condition) of an :class:`~vibcalc.analysis.Analysis`'s gyroscopic equilibrium whose modes are
    closed forms: K alone does not decide it (a sleeping top's K is negative definite), the roots ω² of
    det(s²M + s(C + G) + K) = 0 do — stable (neutral with a free drift) where all are real, nonnegative and
    simple (the condition)."""
    try:
        found = analysis.modes
    except VibcalcError:
        return None
    if not found or analysis.assembled is not None:  # no modes (periodic coefficients), or numbers alone
        return None
    closed = analysis.closed_forms
    if not closed.gyroscopic or closed.roots is None:
        return None
    condition = closed.condition
    if condition is None:
        chosen = analysis.search.chosen
        keep = chosen.stability == "stable" and not any(e != 0 for e in analysis.reduced.damping_matrix.values())
        return (chosen.stability, chosen.condition) if keep else ("unknown", None)  # Kelvin–Tait: K > 0 holds
    if condition is False:
        return "unstable", None
    free = any(md.kind == "rigid-body" for md in found)
    if condition is True:
        return ("neutral" if free else "stable"), None
    return "conditional", condition
