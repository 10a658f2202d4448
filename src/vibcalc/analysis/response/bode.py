"""The Bode plot of a frequency response, as a :class:`~vibcalc.figure.Figure` (plain numbers)."""

from __future__ import annotations

from vibcalc.analysis.response.frequency import Response
from vibcalc.figure import Figure, Marker, Panel, Series


def response_figure(result: Response) -> Figure:
    """The Bode plot: amplitude against ω (log-log) and phase lag against ω, one curve per coordinate."""
    magnitude = tuple(
        Series(name, result.omega, amp) for name, amp in zip(result.coordinates, result.amplitude) if max(amp) > 0
    )
    phase = tuple(Series(name, result.omega, ph) for name, ph in zip(result.coordinates, result.phase))
    markers = tuple(Marker(p.omega, f"{p.kind} {p.coordinate}") for p in result.peaks if p.kind == "resonance")
    panels = [
        Panel("amplitude", "ω [rad/s]", "|X|", magnitude, logx=True, logy=True, markers=markers),
        Panel("phase", "ω [rad/s]", "φ [deg]", phase, logx=True),
    ]
    if result.transmissibility is not None:
        series = tuple(Series(name, result.omega, tr) for name, tr in zip(result.coordinates, result.transmissibility))
        # an angle over the support's length is a frequency response in rad/m, not a transmissibility
        title = "transmissibility" if not result.angles else "|X|/Y (an angle's in rad/m)"
        panels.append(Panel(title, "ω [rad/s]", "|X|/Y", series, logx=True, logy=True))
    return Figure(f"frequency response ({result.frequency} swept)", tuple(panels))
