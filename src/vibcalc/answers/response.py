"""``vibcalc response``: the steady-state response to the file's harmonic excitation, over its frequency (of
lumped systems, and of a continuous member: :class:`MemberForcedResponse`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.blocks import finite, rounded
from vibcalc.answers.member import (
    bounds_object,
    continuum_section,
    member_damping,
    member_modal,
    member_notes,
    method_notes,
    rounded_angle,
    supported,
    supported_response,
)
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced, findings, gather
from vibcalc.answers.running import (
    analysis_of,
    one_run,
    refuse_no_freedom,
    refuse_several_members,
    refuse_velocity_constraints,
    run_deadline,
)
from vibcalc.document import Column, Equations, Note, Table
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.steps import Labelled
from vibcalc.working.answer_notes import NoteKind


@dataclass(frozen=True)
class ForcedResponse(Answer):
    """The free vibration's findings (equilibrium, matrices, modes) and the forced response
    (:class:`vibcalc.analysis.response.Response`). The note that the excitation is left out of the
    free vibration is left out here: the excitation is the answer."""

    COMMAND = "response"

    findings: Findings
    response: Any  # analysis.response.Response

    @property
    def modes(self) -> tuple[Any, ...]:
        """The natural modes (analysis.Mode)."""
        return self.findings.modes

    def sections(self, unit: str) -> dict:
        return {**self.findings.sections(self.problem.values, unit), "response": response_object(self.response)}

    def blocks(self, unit: str) -> list:
        return [
            *b.equilibria(self.findings.statics, self.problem.values),
            b.modes_table(self.findings.modes, unit),
            *response_blocks(self.response),
        ]

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)


@one_run
def forced_response(
    problem: m.Problem,
    about: dict | None = None,
    start: float | None = None,
    stop: float | None = None,
    points: int | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> ForcedResponse:
    """The frequency response to the file's harmonic excitation (``vibcalc response``).

    >>> from vibcalc.lang.build import load
    >>> text = "coordinates: x\\nparameters: m = 1, k = 4, F0 = 2, w = 1\\nmass m at x\\nspring k stretch x\\n"
    >>> round(forced_response(load(text + "force F0*cos(w*t) on x")).response.forcing.amplitude[0], 12)
    0.666666666667
    """
    refuse_velocity_constraints(problem, "response")
    refuse_no_freedom(problem, "response")
    if problem.members:
        refuse_several_members(problem, "response")
        return member_forced_response(problem, start, stop, points)  # type: ignore[return-value]
    from vibcalc.analysis.response import DEFAULT_POINTS
    from vibcalc.analysis.response import forced_response as respond
    from vibcalc.working import notes

    summary = ProblemSummary.of(problem)
    analysis = analysis_of(problem, about, run_deadline(timeout, deadline))
    found: dict = {}
    gather(analysis, found)
    said = (*summary.unit_notes, *notes(analysis))
    result = respond(analysis, start, stop, points or DEFAULT_POINTS)
    # the free-vibration notes say the excitation is left out: here it is the answer
    kept = tuple(note for note in said if note.kind is not NoteKind.EXCITATION)
    return ForcedResponse(summary, Reduced.of(analysis.mech.reduction), kept, findings(found), result)


def response_object(result) -> dict:
    """The ``response`` object: the curves, the refined peaks, the steady state at the file's frequency."""
    from vibcalc.render import json as js

    names = result.coordinates
    two_pi = 2 * math.pi

    def by_name(values):
        return {name: js.finite(v) for name, v in zip(names, values)} if values is not None else None

    at = result.forcing
    closed = None
    if result.closed_form is not None:
        magnitude, phase = result.closed_form
        closed = {"amplitude": js.expression(magnitude), "phase": js.expression(phase)}
    return {
        "frequency_symbol": result.frequency,
        "kind": result.kind,
        "excitation": list(result.lines),
        "coordinates": list(names),
        "natural_frequencies_rad_s": list(result.natural),
        "damped": result.damped,
        "omega_rad_s": list(result.omega),
        "f_hz": [w / two_pi for w in result.omega],
        "curves": {
            name: {
                "amplitude": [js.finite(x) for x in result.amplitude[j]],
                "phase_deg": [js.finite(x) for x in result.phase[j]],
                "transmissibility": [js.finite(x) for x in result.transmissibility[j]]
                if result.transmissibility is not None
                else None,
            }
            for j, name in enumerate(names)
        },
        "peaks": [
            {
                "coordinate": p.coordinate,
                "kind": p.kind,
                "omega_rad_s": p.omega,
                "f_hz": p.omega / two_pi,
                "amplitude": js.finite(p.amplitude),
                "phase_deg": js.finite(p.phase),
                "unbounded": p.amplitude == math.inf,
                "omega_error_rad_s": js.finite(p.omega_error),
                "amplitude_error": js.finite(p.amplitude_error),
                "phase_error_deg": js.finite(p.phase_error),
            }
            for p in result.peaks
        ],
        "at_forcing": {
            "omega_rad_s": at.omega,
            "f_hz": at.omega / two_pi,
            "amplitude": by_name(at.amplitude),
            "phase_deg": by_name(at.phase),
            "transmissibility": by_name(at.transmissibility),
        }
        if at is not None
        else None,
        "support_amplitude": result.support_amplitude,
        "closed_form": closed,
    }


def _peak_numbers(peak) -> tuple:
    """A peak's ω, f, amplitude and lag, each to the digits its bound supports where it has one (a lumped
    system's located peaks), else as they are."""
    omega, f = peak.omega, peak.omega / (2 * math.pi)
    if peak.omega_error is None:
        return omega, f, finite(peak.amplitude), peak.phase
    return (
        rounded(omega, peak.omega_error),
        rounded(f, peak.omega_error / (2 * math.pi)),
        rounded(peak.amplitude, peak.amplitude_error),
        rounded_angle(peak.phase, peak.phase_error) if peak.phase is not None else None,
    )


def _unbounded(amplitude: float) -> str | None:
    return "unbounded (undamped)" if amplitude == math.inf else None


def response_blocks(result) -> list:
    """The forced response: the excitation, closed form, peaks, the steady state at the file's
    frequency, and the response over the range, one row a frequency."""
    names = result.coordinates
    two_pi = 2 * math.pi
    blocks: list = [
        Note(
            f"excitation ({result.kind}, {result.frequency} swept): " + "; ".join(result.lines)
            if result.lines
            else f"excitation ({result.kind}, {result.frequency} swept)"
        ),
        Note(
            "steady state q_i(t) = X_i cos(Ωt − φ_i): X_i the amplitude, φ_i the phase lag behind cos(Ωt) "
            "of the excitation; X solves (K − Ω²M + iΩ(C + G)) X = F"
        ),
    ]
    if result.closed_form is not None:
        magnitude, phase = result.closed_form
        formulas = [Labelled(f"amplitude |{names[0]}|", magnitude)]
        if phase is not None:
            formulas.append(Labelled("φ", phase, r"\varphi"))
        blocks.append(Equations(f"Closed form (ω = {result.frequency})", tuple(formulas), numbered=False))
    peak_rows = tuple((p.coordinate, p.kind, *_peak_numbers(p), _unbounded(p.amplitude)) for p in result.peaks)
    blocks.append(
        Table(
            "peaks",
            "resonances, anti-resonances and minima (refined)",
            (
                Column("coordinate", "coordinate"),
                Column("kind", "kind"),
                Column("omega_rad_s", "ω", "rad/s", kind="number", digits=10),
                Column("f_hz", "f", "Hz", kind="number", digits=10),
                Column("amplitude", "amplitude", kind="number"),
                Column("phase_deg", "phase lag", "deg", kind="number"),
                Column("note", "note", sparse=True),
            ),
            peak_rows,
        )
    )
    if result.forcing is not None:
        at = result.forcing
        columns = [
            Column("coordinate", "coordinate"),
            Column("omega_rad_s", "ω", "rad/s", kind="number"),
            Column("amplitude", "amplitude", kind="number"),
            Column("phase_deg", "phase lag", "deg", kind="number"),
        ]
        steady: list[list] = [[name, at.omega, finite(a), ph] for name, a, ph in zip(names, at.amplitude, at.phase)]
        if at.transmissibility is not None:
            columns.append(Column("transmissibility", _ratio_heading(names, result.angles), kind="number"))
            for line, tr in zip(steady, at.transmissibility):
                line.append(finite(tr))
        title = f"steady state at the file's frequency {result.frequency} = {at.omega:g} rad/s"
        blocks.append(Table("steady_state", title, tuple(columns), tuple(tuple(r) for r in steady)))
    if result.support_amplitude is not None:
        blocks.append(
            Note(f"support amplitude Y = {result.support_amplitude:.6g}; {_ratio_words(names, result.angles)}")
        )
    columns = [Column("omega_rad_s", "ω", "rad/s", kind="number"), Column("f_hz", "f", "Hz", kind="number")]
    for name in names:
        columns += [
            Column(f"amplitude_{name}", f"|{name}|", kind="number"),
            Column(f"phase_{name}_deg", f"φ {name}", "deg", kind="number"),
        ]
        if result.transmissibility is not None:
            label = f"|{name}|/Y" if name in result.angles else f"T {name}"
            columns.append(
                Column(f"transmissibility_{name}", label, "rad/m" if name in result.angles else "", "number")
            )
    rows: list[tuple] = []
    for k, w in enumerate(result.omega):
        row: list = [w, w / two_pi]
        for j in range(len(names)):
            row += [finite(result.amplitude[j][k]), result.phase[j][k]]
            if result.transmissibility is not None:
                row.append(finite(result.transmissibility[j][k]))
        rows.append(tuple(row))
    blocks.append(Table("response", "frequency response", tuple(columns), tuple(rows)))
    return blocks


def _ratio_heading(names, angles) -> str:
    """The steady state's |X|/Y column: a transmissibility when every coordinate is a length like Y."""
    if not angles:
        return "transmissibility X/Y"
    return "|X|/Y" if len(angles) < len(names) else "|X|/Y [rad/m]"


def _ratio_words(names, angles) -> str:
    """What |X|/Y is: a transmissibility (like over like, a length over Y) or, for an angle, a frequency
    response magnitude in rad/m (θ over a length is no transmissibility)."""
    lengths = [n for n in names if n not in angles]
    words = []
    if lengths:
        words.append(f"transmissibility = |X|/Y for {', '.join(lengths)}")
    if angles:
        words.append(
            f"|X|/Y for {', '.join(angles)} is in rad/m: a frequency response magnitude (an angle over the "
            "support's length), not a transmissibility"
        )
    return "; ".join(words)


# ---- a continuous member's response (issue 22) ----


@dataclass(frozen=True)
class MemberForcedResponse(Answer):
    """``response`` of a member: its modes (``findings``), the member's analysis (``member``) and the
    :class:`~vibcalc.analysis.continuum.forced.MemberResponse` (``forced``; ``response`` its curves)."""

    COMMAND = "response"

    findings: Findings
    member: Any
    forced: Any

    @property
    def response(self) -> Any:
        """The curves, peaks and steady state (analysis.response.Response over the stations)."""
        return self.forced.response

    @property
    def modes(self) -> tuple[Any, ...]:
        """The natural modes (analysis.Mode), as ``freq`` lists them."""
        return self.findings.modes

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)

    def sections(self, unit: str) -> dict:
        forced = self.forced
        return {
            **self.findings.sections({}, unit),
            "continuum": continuum_section(self.member),
            "response": {
                **response_object(forced.response),
                "member": {
                    "stations": list(forced.stations),
                    "method": "modal superposition over all modes of the finite-element model"
                    if forced.modal
                    else "direct solution of the finite-element model",
                    "elements": forced.elements,
                    "modes_summed": forced.modes,
                    "change_from_half_the_elements": forced.change if forced.response.damped else None,
                    "damping": member_damping(forced.damping, forced.dampers),
                    "error_bounds": bounds_object(forced.bounds),
                },
            },
        }

    def blocks(self, unit: str) -> list:
        return [
            supported(b.modes_table(self.findings.modes, unit), self.member),  # the digits the mesh supports
            *method_notes(self.member),
            *_method(self.forced),
            *(supported_response(block, self.forced.bounds) for block in response_blocks(self.forced.response)),
        ]


def _method(forced) -> list:
    from vibcalc.document import Note as Sentence

    model = f"the {forced.elements}-element ({forced.element}) model, a node at each station and force"
    if forced.lumped:
        model += f", with the lumped coordinates beside it ({', '.join(forced.lumped)})"
    if forced.modal:
        words = f"response: modal superposition over all {forced.modes} modes of {model} (no modal truncation)"
    else:
        words = f"response: direct solution of {model}, (K − Ω²M + iΩC) X = F by sparse LU at each frequency"
    if forced.damping or forced.dampers:
        given = ", ".join(f"{name} = {value:g}" for name, value in forced.damping)
        words += "; damping " + (given or "by the lumped dampers")
        if not forced.lumped:
            words += " (cₙ = 2ζωₙ + α + βωₙ² of each mode)"
        elif forced.modal:
            words += " (ζ of each mode of the coupled model: C = MΦ diag(2ζωₙ) ΦᵀM, Φ mass-normalised)"
        else:
            lumped = "the lumped dampers' C on the coordinates" if forced.dampers else "the lumped elements undamped"
            words += f" (C = αM + βK of the member's elements; {lumped})" if forced.damping else f" ({lumped})"
        words += (
            f"; against {forced.elements // 2} elements the amplitudes change by at most "
            f"{forced.change:.2g} of each station's largest"
        )
    else:
        words += "; undamped (give zeta= or alpha=, beta= on the member's line): the resonances are unbounded"
    words += (
        f"; each number is printed to the digits its error bound supports (its change against {forced.elements // 2} "
        "elements by freq's rule"
        + (", plus the modal sum's round-off (refined on an extended-precision residual)" if forced.modal else "")
        + "; the JSON keeps every digit and the bounds)"
    )
    return [Sentence(words)]


def member_forced_response(
    problem: m.Problem, start: float | None = None, stop: float | None = None, points: int | None = None
) -> MemberForcedResponse:
    """The forced response of the problem's member (``vibcalc response``; the caller's deadline runs it).

    >>> from vibcalc.lang.build import load
    >>> text = "parameters: w = 1\\nstring s length 1 T=1 rho=1 ends fixed fixed with force cos(w*t) at 1/2"
    >>> round(member_forced_response(load(text)).response.forcing.amplitude[1], 6)
    0.273151
    """
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.analysis.continuum.forced import member_response

    result = analyse_problem(problem)  # alone, or with the lumped coordinates beside it
    forced = member_response(result, problem.values, start, stop, points or 400, problem.source)
    summary = ProblemSummary.of(problem)
    return MemberForcedResponse(
        problem=summary,
        reduced=Reduced((), (), 0),
        notes=member_notes(summary, result, forced=True),
        findings=Findings(None, modal=member_modal(result)),
        member=result,
        forced=forced,
    )
