"""``vibcalc response --nonlinear``: the steady forced response of the nonlinear system by harmonic balance
and arc-length continuation, with its folds (jumps) and the stability of every point."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers.answer import Answer
from vibcalc.answers.beside import BesideTheLinear, linear_part
from vibcalc.answers.blocks import plural, quiet_value, rounded
from vibcalc.answers.parts import Findings, Reduced, findings
from vibcalc.answers.running import one_run, run_deadline
from vibcalc.document import Column, Note, Table
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.working.answer_notes import Note as AnswerNote
from vibcalc.working.answer_notes import NoteKind

RESIDUAL_WARNING = 1e-2  # above this largest residual the answer says to raise the harmonic count


@dataclass(frozen=True)
class NonlinearForcedResponse(BesideTheLinear, Answer):
    """The linear findings (equilibrium, modes) and the nonlinear forced response
    (:class:`vibcalc.analysis.harmonic.NonlinearResponse`); with the working when asked."""

    COMMAND = "response"
    SECTION = "nonlinear_response"

    findings: Findings
    nonlinear: Any  # analysis.harmonic.NonlinearResponse
    steps: tuple | None = None

    def result_object(self, unit: str) -> dict:
        return nonlinear_object(self.nonlinear)

    def result_blocks(self, unit: str) -> list:
        return nonlinear_blocks(self.nonlinear)

    def quiet(self, unit: str) -> list[str]:
        """The fold frequencies (rad/s), one a line, to the digits their bounds support."""
        return [quiet_value(fold.omega, fold.omega_error) for fold in self.nonlinear.folds]


@one_run
def nonlinear_forced_response(
    problem: m.Problem,
    about: dict | None = None,
    start: float | None = None,
    stop: float | None = None,
    points: int | None = None,
    harmonics: int | None = None,
    residual: float | None = None,
    show_steps: bool = False,
    subharmonic: int | None = None,
    superharmonic: int | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> NonlinearForcedResponse:
    """The nonlinear steady response to the file's harmonic forcing (``vibcalc response --nonlinear``):
    ``harmonics`` H (default 5), ``points`` the continuation's nominal points (default 200), ``residual``
    the largest residual accepted (a refusal above it); ``subharmonic`` ν: the branch of the response at
    Ω/ν (H then counts harmonics of Ω/ν, default 5ν), ``superharmonic`` ν: the resonance of the harmonic
    νΩ (H at least ν).

    >>> from vibcalc.lang.build import load
    >>> text = ("coordinates: x\\nparameters: m = 1, k = 1, k3 = 1, c = 0.1, F0 = 0.5, w = 1\\nmass m at x\\n"
    ...         "potential k*x^2/2 + k3*x^4/4\\ndamper c rate x'\\nforce F0*cos(w*t) on x")
    >>> [round(f.omega, 4) for f in nonlinear_forced_response(load(text), points=60).nonlinear.folds]
    [2.2119, 1.4387]
    """
    from vibcalc.analysis.harmonic import DEFAULT_POINTS, nonlinear_response
    from vibcalc.working import notes

    summary, analysis, found = linear_part(problem, about, run_deadline(timeout, deadline))
    said = (*summary.unit_notes, *notes(analysis))
    result = nonlinear_response(
        analysis,
        start,
        stop,
        DEFAULT_POINTS if points is None else points,
        harmonics,
        residual,
        subharmonic,
        superharmonic,
    )
    from vibcalc.analysis.response import excitation

    forcing = excitation(analysis)
    steps = None
    if show_steps:
        from vibcalc.working.harmonic import harmonic_steps

        steps = tuple(harmonic_steps(result, forcing.symbol, forcing.scale))
    kept = tuple(note for note in said if note.kind is not NoteKind.EXCITATION) + own_frequency_note(
        analysis.values.get(forcing.symbol), forcing
    )
    return NonlinearForcedResponse(summary, Reduced.of(analysis.mech.reduction), kept, findings(found), result, steps)


def own_frequency_note(own, forcing) -> tuple[AnswerNote, ...]:
    """Why the nonlinear answer gives no steady state at the file's own forcing frequency (the linear one does):
    at one frequency the nonlinear curve may hold several steady states, and the continuation's points are
    not placed at it. None when the file gives the frequency no value."""
    from vibcalc.analysis.response.excitation import as_sympy

    if own is None or as_sympy(own).free_symbols:
        return ()
    omega = float(own * forcing.scale)
    return (
        AnswerNote(
            NoteKind.OWN_FREQUENCY,
            f"no steady state is given at the file's own {forcing.symbol} = {omega:g} rad/s: with --nonlinear "
            "one frequency may have several (between two folds), and the curve is traced by continuation, not "
            "solved at that frequency; read the amplitudes there from the curve's points and folds (without "
            "--nonlinear, the linear steady state at it is given)",
        ),
    )


def nonlinear_object(result) -> dict:
    """The ``nonlinear_response`` object: the method, the folds, the curve point by point."""
    from vibcalc.render import json as js

    two_pi = 2 * math.pi
    names = result.coordinates
    bounds = result.bounds
    resonance = {} if result.resonance == "primary" else {"resonance": resonance_object(result)}
    return {
        **resonance,
        "method": "harmonic balance",
        "frequency_symbol": result.frequency,
        "excitation": list(result.lines),
        "coordinates": list(names),
        "harmonics": result.harmonics,
        "samples": result.samples,
        "stability_method": "Floquet multipliers",
        "natural_frequencies_rad_s": list(result.natural),
        "equilibrium": list(result.equilibrium),
        "largest_residual": js.finite(result.largest_residual),
        "residual_asked": result.residual_asked,
        "range_rad_s": [min(result.omega), max(result.omega)] if result.resonance == "primary" else None,
        "turns_back_past_range_rad_s": js.finite(result.beyond),
        "climbing_past_range": result.beyond is not None and not math.isfinite(result.beyond),
        "turns_back_below_range_rad_s": js.finite(result.below),
        "climbing_below_range": result.below is not None and not math.isfinite(result.below),
        "folds": [
            {
                "omega_rad_s": f.omega,
                "omega_error_rad_s": js.finite(f.omega_error),
                "f_hz": f.omega / two_pi,
                "sweep": f.sweep,
                "amplitude": dict(zip(names, f.amplitude)),
                "amplitude_error": {q: js.finite(e) for q, e in zip(names, f.amplitude_error)},
                "lands": dict(zip(names, f.lands)) if f.lands is not None else None,
                "lands_error": (
                    {q: js.finite(e) for q, e in zip(names, f.lands_error)} if f.lands_error is not None else None
                ),
            }
            for f in result.folds
        ],
        "points": [
            {
                "omega_rad_s": w,
                "f_hz": w / two_pi,
                "piece": result.piece[k],
                "stable": result.stable[k],
                "largest_multiplier": js.finite(result.multiplier[k]),
                "largest_multiplier_error": js.finite(bounds.multiplier[k]),
                "residual": js.finite(result.residual[k]),
                "amplitude": {name: result.amplitude[j][k] for j, name in enumerate(names)},
                "amplitude_error": {name: js.finite(bounds.amplitude[j][k]) for j, name in enumerate(names)},
                "phase_deg": {name: result.phase[j][k] for j, name in enumerate(names)},
                "phase_error_deg": {name: js.finite(bounds.phase[j][k]) for j, name in enumerate(names)},
                "peak": {name: result.peak[j][k] for j, name in enumerate(names)},
                "peak_error": {name: js.finite(bounds.peak[j][k]) for j, name in enumerate(names)},
                "harmonics": {name: list(result.coefficients[k][j]) for j, name in enumerate(names)},
                "harmonics_error": {
                    name: [js.finite(e) for e in bounds.coefficients[k][j]] for j, name in enumerate(names)
                },
                **(
                    {}
                    if result.resonance == "primary"
                    else {
                        "resonant_amplitude": {name: result.resonant[j][k] for j, name in enumerate(names)},
                        "resonant_amplitude_error": {
                            name: js.finite(bounds.resonant[j][k]) for j, name in enumerate(names)
                        },
                    }
                ),
            }
            for k, w in enumerate(result.omega)
        ],
    }


def resonant_frequency(result) -> str:
    """The frequency that resonates, in words: ω/ν for a subharmonic, νω for a superharmonic, ω."""
    if result.resonance == "subharmonic":
        return f"ω/{result.order}"
    return f"{result.order}ω" if result.resonance == "superharmonic" else "ω"


def resonance_object(result) -> dict:
    """The ``resonance`` object of a sub- or superharmonic response: its kind, order, the frequency that
    resonates and the range of forcing frequencies the traced branch covers."""
    lo, hi = result.existence
    return {
        "kind": result.resonance,
        "order": result.order,
        "resonant_frequency": resonant_frequency(result),
        "period_factor": result.order if result.resonance == "subharmonic" else 1,
        "omega_range_rad_s": [lo, hi],
    }


def nonlinear_blocks(result) -> list:
    """The method, the folds, the curve (one row a point, stable or unstable), the residual."""
    names = result.coordinates
    two_pi = 2 * math.pi
    blocks: list = [
        Note(f"excitation ({result.frequency} swept): " + "; ".join(result.lines)),
        Note(
            f"harmonic balance with {plural(result.harmonics, 'harmonic')} "
            f"({result.samples} samples a period), pseudo-arc-length continuation in ω; amplitude: the first "
            "harmonic's, √(c₁² + s₁²), qᵢ ≈ Aᵢ cos(ωt − φᵢ); stability by the Floquet multipliers "
            "(stable when every |μ| < 1); each number to the digits its bound supports: twice its change with "
            f"{2 * result.harmonics} harmonics (more --harmonics give more digits; ω of a point is where it was solved)"
        ),
    ]
    if result.resonance != "primary":
        blocks.append(Note(_resonance_note(result)))
    fold_columns = [
        Column("omega_rad_s", "ω", "rad/s", kind="number", digits=9),
        Column("f_hz", "f", "Hz", kind="number", digits=9),
        Column("sweep", "jump when swept"),
    ]
    for name in names:
        fold_columns += [
            Column(f"amplitude_{name}", f"|{name}| at the fold", kind="number"),
            Column(f"lands_{name}", f"|{name}| after the jump", kind="number"),
        ]
    fold_rows = []
    for f in result.folds:  # each number to the digits its bound supports
        row: list = [rounded(f.omega, f.omega_error), rounded(f.omega / two_pi, f.omega_error / two_pi), f.sweep]
        for j in range(len(names)):
            lands = None if f.lands is None or f.lands_error is None else rounded(f.lands[j], f.lands_error[j])
            row += [rounded(f.amplitude[j], f.amplitude_error[j]), lands]
        fold_rows.append(tuple(row))
    blocks.append(
        Table("folds", "folds (turning points): where the response jumps", tuple(fold_columns), tuple(fold_rows))
    )
    past = [sentence for sentence in (_past_the_end(result, -1), _past_the_end(result, 1)) if sentence]
    blocks += [Note(sentence) for sentence in past]
    if not past and not result.folds:
        blocks.append(
            Note(
                "the traced curve has no fold in the range: no jump along it (a continuation sees only the curve "
                "joined to the range's ends, not a detached branch)"
            )
        )
    columns = [Column("omega_rad_s", "ω", "rad/s", kind="number"), Column("f_hz", "f", "Hz", kind="number")]
    several = len(set(result.piece)) > 1
    if several:
        columns.append(Column("piece", "piece"))
    for name in names:
        at = f" at ω/{result.order}" if result.resonance == "subharmonic" else ""
        columns += [
            Column(f"amplitude_{name}", f"|{name}|{at}", kind="number"),
            Column(f"phase_{name}_deg", f"φ {name}", "deg", kind="number"),
        ]
        if result.resonance == "superharmonic":
            columns.append(Column(f"resonant_{name}", f"|{name}| at {result.order}ω", kind="number"))
    columns += [
        Column("stability", "stability"),
        Column("largest_multiplier", "max |μ|", kind="number", digits=4),
        Column("residual", "residual", kind="number", digits=2),
    ]
    rows = []
    bounds = result.bounds
    for k, w in enumerate(result.omega):  # ω is where the point was solved; the rest to their bounds' digits
        row = [w, w / two_pi] + ([str(result.piece[k])] if several else [])
        for j in range(len(names)):
            row += [
                rounded(result.amplitude[j][k], bounds.amplitude[j][k]),
                rounded(result.phase[j][k], bounds.phase[j][k]),
            ]
            if result.resonance == "superharmonic":
                row.append(rounded(result.resonant[j][k], bounds.resonant[j][k]))
        stability = "stable" if result.stable[k] else "unstable"
        row += [stability, rounded(result.multiplier[k], bounds.multiplier[k]), result.residual[k]]
        rows.append(tuple(row))
    blocks.append(
        Table("nonlinear_response", "nonlinear frequency response, along the curve", tuple(columns), tuple(rows))
    )
    if several:
        blocks.append(
            Note(
                "the curve leaves the range at its low end again: the rest is traced from the high end as piece 1 "
                "(piece 0: traced from the low end; the JSON's `piece` numbers them the same)",
                "note",
            )
        )
    worst = result.largest_residual
    if worst > RESIDUAL_WARNING:
        where = result.omega[max(range(len(result.residual)), key=result.residual.__getitem__)]
        blocks.append(
            Note(
                f"the truncation to {plural(result.harmonics, 'harmonic')} leaves a residual up to {worst:.2g} "
                f"of the forcing amplitude (at ω = {where:.6g} rad/s): the higher harmonics are approximate there; "
                "more --harmonics lower it",
                "note",
            )
        )
    else:
        blocks.append(Note(f"largest residual over the curve: {worst:.2g} (of the largest forcing amplitude)", "note"))
    return blocks


def _past_the_end(result, side: int) -> str | None:
    """What the curve does past the range's high end (``side`` +1) or low end (−1) when it leaves it there
    on an overhang (a hardening spring's at the high end, a softening one's at the low); None when it does
    not, or falls off on the tail."""
    past = result.beyond if side > 0 else result.below
    if past is None:
        return None
    if side > 0:
        end, edge, near, option = max(result.omega), "high", "its end", "--to above"
        reach = "within 8 times that"
    else:
        end, edge, near, option = min(result.omega), "low", "its start", "--from below"
        reach = "down to an eighth of that (a branch climbing towards a separatrix or the backbone)"
    if math.isfinite(past):
        return (
            f"the curve leaves the range at its {edge} end ({end:.6g} rad/s) on a branch that turns back past it, "
            f"at a fold at ω ≈ {past:.6g} rad/s: the range cuts an overhang, so near {near} more than one "
            f"steady state coexists and the ones past the cut are not listed; {option} {past:.4g} traces them"
        )
    return (
        f"the curve leaves the range at its {edge} end ({end:.6g} rad/s) still climbing, and was not seen to turn "
        f"back or fall off {reach}: more steady states than the traced ones may coexist near {near}"
    )


def _resonance_note(result) -> str:
    lo, hi = result.existence
    nu = result.order
    if result.resonance == "subharmonic":
        where = f"from {lo:.6g} to {hi:.6g} rad/s"
        return (
            f"subharmonic of order {nu}: the response at ω/{nu} (period {nu}·2π/ω), harmonics hω/{nu}, h = 1.."
            f"{result.harmonics} (the forcing is h = {nu}); amplitude and φ: of the ω/{nu} part, qᵢ ∋ "
            f"Aᵢ cos(ωt/{nu} − φᵢ). The branch traced exists {where} in the range (it leaves the range there "
            "or turns at a fold); outside it the steady state is the response without the subharmonic"
        )
    return (
        f"superharmonic of order {nu}: the resonance of the harmonic {nu}ω, forced near a natural frequency "
        f"over {nu}; |x| at {nu}ω is that harmonic's amplitude √(c{nu}² + s{nu}²)"
    )


def nonlinear_figure(answer: NonlinearForcedResponse) -> Any:
    """The amplitude against ω, both branches, the unstable one dashed."""
    from vibcalc.analysis.harmonic import nonlinear_figure as figure

    return figure(answer.nonlinear)
