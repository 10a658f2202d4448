"""``vibcalc freq`` of a continuous member (string, rod, shaft, beam): its modes, which method gave
each number, the frequency equation or the finite elements' convergence table, and the working."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.parts import Findings, Modal, ProblemSummary, Reduced, step_section
from vibcalc.answers.running import check_mode_count, one_run
from vibcalc.document import Shown
from vibcalc.numeric.digits import rounded, shown_digits
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.working.answer_notes import Note, NoteKind


@dataclass(frozen=True)
class MemberFrequencies(Answer):
    """``freq`` of a continuous member: its modes (``findings``, as
    :class:`~vibcalc.answers.freq.Frequencies` has them), the working when asked (``steps``) and
    ``member``, the :class:`~vibcalc.analysis.continuum.MemberAnalysis` behind the modes."""

    COMMAND = "freq"

    findings: Findings
    steps: tuple | None = None
    member: Any = None
    linear_system: Any = None  # always None: nothing lumped to --export (refused before)

    @property
    def modes(self) -> tuple[Any, ...]:
        """The modes (analysis.Mode), rigid-body ones first, then the lowest frequencies."""
        return self.findings.modes

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)

    def sections(self, unit: str) -> dict:
        return {
            **self.findings.sections({}, unit),
            "continuum": continuum_section(self.member),
            **step_section(self.steps),
        }

    def blocks(self, unit: str) -> list:
        out = [*(supported(block, self.member) for block in b.modal_blocks(self.findings, unit))]
        out += method_notes(self.member)
        if self.member.convergence is not None:
            out.append(convergence_table(self.member))
        return out


def rounded_angle(value, error: float):
    """A phase ``value`` (degrees) rounded to the decimal place its error bound supports: an angle is an
    absolute quantity, so it keeps its whole degrees and is never rounded to significant figures (never
    174.45 ± 0.04 shown as 200); None ("-") where value ± error do not round alike even to whole degrees.
    Anything but a finite float as it is.

    >>> rounded_angle(174.4502, 0.004), rounded_angle(174.4502, 0.04), rounded_angle(174.4502, 0.83)
    (174.45, 174.0, None)
    >>> rounded_angle(-179.99999999, 2e-8), rounded_angle(179.6, 0.5)  # ±180 is one lag
    (180.0, None)
    """
    if not isinstance(value, float) or not math.isfinite(value):
        return value
    if not math.isfinite(error):
        return None
    if abs(value) + error > 180.0:  # it may wrap to the other side: ±180 is one lag, 180 where both round there
        if 180.0 - abs(value) > error:
            return None
        value = abs(value)
    places = 10 - len(str(int(abs(value))))  # at most 10 digits, as rounded()
    decimals = min(places, max(0, math.floor(-math.log10(2 * error)))) if error > 0 else places
    while decimals >= 0 and round(value - error, decimals) != round(value + error, decimals):
        decimals -= 1
    if decimals < 0:
        return None
    near = round(value, decimals) + 0.0
    digits = decimals + math.floor(math.log10(abs(near))) + 1 if near else 0
    return Shown(near, digits) if digits >= 1 else near  # its digits: 174.40 keeps its 0


def supported(block, result):
    """The modes table with each finite-element mode's ω, f and period rounded to the digits its
    convergence bound supports (:func:`shown_digits`); other blocks as they are."""
    from dataclasses import replace

    if getattr(block, "key", None) != "modes" or result is None or result.convergence is None:
        return block
    errors = element_bounds(result)
    keys = [c.key for c in block.columns]
    numbers = [i for i, k in enumerate(keys) if k in ("omega_rad_s", "f_hz", "n_rpm", "period_s")]
    rows = []
    for row, mode in zip(block.rows, result.modes, strict=True):
        if mode.omega and mode.index in errors:
            digits = shown_digits(mode.omega, errors[mode.index])
            row = tuple(
                Shown(float(f"{v:.{digits}g}"), digits) if i in numbers and isinstance(v, float) else v
                for i, v in enumerate(row)
            )
        rows.append(row)
    return replace(block, rows=tuple(rows))


def element_bounds(result) -> dict[int, float]:
    """Each finite-element mode's ω bound by its convergence table (mode index → rad/s); a root of the
    frequency equation and a rigid-body mode have none (their ω is printed to 10 digits)."""
    from vibcalc.analysis import continuum as ct

    if result is None or result.convergence is None:
        return {}
    estimates = dict(
        zip(range(result.rigid + 1, len(result.modes) + 1), result.convergence.error_estimates, strict=False)
    )
    return {
        mode.index: estimates[mode.index]
        for mode, method in zip(result.modes, result.methods, strict=True)
        if method == ct.ELEMENTS and mode.index in estimates
    }


def member_modal(result) -> Modal:
    """The :class:`~vibcalc.answers.parts.Modal` of a member's (or several members') modes, with each
    finite-element ω's convergence bound (:func:`element_bounds`), so that ``-q`` prints the digits it supports."""
    errors = element_bounds(result)
    return Modal(tuple(result.modes), (), bounds=tuple(errors.get(mode.index) for mode in result.modes))


def supported_response(block, bounds):
    """A member's peaks, steady-state and response tables with each number rounded to the digits its error
    bound supports (:class:`~vibcalc.analysis.continuum.forced.ResponseBounds`, freq's rule); other blocks
    as they are."""
    from dataclasses import replace

    key = getattr(block, "key", None)
    if bounds is None or key not in ("peaks", "steady_state", "response"):
        return block

    angle = rounded_angle
    rows = []
    for k, row in enumerate(block.rows):
        cells = list(row)
        if key == "peaks":  # coordinate, kind, ω, f, amplitude, phase, note
            omega, amplitude, phase = bounds.peaks[k]
            cells[2], cells[3] = rounded(cells[2], omega), rounded(cells[3], omega / (2 * math.pi))
            cells[4], cells[5] = rounded(cells[4], amplitude), angle(cells[5], phase)
        elif key == "steady_state":  # coordinate, ω (the file's), amplitude, phase
            amplitude, phase = bounds.steady_state[k]
            cells[2], cells[3] = rounded(cells[2], amplitude), angle(cells[3], phase)
        else:  # ω, f, then |X| and φ of each coordinate
            for j in range(len(bounds.amplitude)):
                at = 2 + 2 * j
                cells[at] = rounded(cells[at], bounds.amplitude[j][k])
                cells[at + 1] = angle(cells[at + 1], bounds.phase[j][k])
        rows.append(tuple(cells))
    return replace(block, rows=tuple(rows))


def bounds_object(bounds) -> dict | None:
    """The JSON ``error_bounds`` of a member's response: each number's bound, shaped as the numbers (null
    where nothing bounds it: an undamped resonance's amplitude, a peak the half mesh lacks)."""
    from vibcalc.render import json as js

    if bounds is None:
        return None
    return {
        "amplitude": [[js.finite(e) for e in row] for row in bounds.amplitude],
        "phase_deg": [[js.finite(e) for e in row] for row in bounds.phase],
        "peaks": [
            {"omega_rad_s": js.finite(w), "amplitude": js.finite(a), "phase_deg": js.finite(p)}
            for w, a, p in bounds.peaks
        ],
        "steady_state": None
        if bounds.steady_state is None
        else [{"amplitude": js.finite(a), "phase_deg": js.finite(p)} for a, p in bounds.steady_state],
    }


def method_notes(result) -> list:
    """Which method gave which numbers, in words."""
    from vibcalc.analysis import continuum as ct
    from vibcalc.document import Note as Sentence

    indices = {
        method: [md.index for md, used in zip(result.modes, result.methods, strict=True) if used == method]
        for method in (ct.EXACT, ct.ELEMENTS)
    }
    out = []
    if indices[ct.EXACT]:
        closed = " (closed form)" if result.equation.closed else ""
        out.append(
            Sentence(
                f"modes {_span(indices[ct.EXACT])}: roots of the frequency equation {result.equation.text}{closed}"
            )
        )
    if indices[ct.ELEMENTS]:
        table = result.convergence
        worst = max(table.error_estimates) if table.error_estimates else 0.0
        why = (
            _coupled_words(result.coupling)
            if result.coupling is not None
            else "a tapered member, its element matrices by Gauss quadrature"
            if result.profile is not None
            else "a member that carries masses or springs"
        )
        out.append(
            Sentence(
                f"modes {_span(indices[ct.ELEMENTS])}: finite elements ({table.elements[-1]} {table.element} elements; "
                f"no frequency equation for {why}), within about {worst:.2g} rad/s of the limit by the "
                "convergence table"
            )
        )
    if result.rayleigh is not None:
        bound = result.rayleigh
        out.append(
            Sentence(
                f"Rayleigh quotient of {bound.trial}: R = {bound.quotient:.10g}, so ω₁ ≤ √R = {bound.omega:.10g} rad/s "
                "(an upper bound, whatever the trial that meets the ends)"
            )
        )
    return out


def _coupled_words(coupling) -> str:
    """The coupled system in words: the lumped coordinates and the member's points they are joined at."""
    points = ", ".join(name for name, _ in coupling.points)
    return f"a member coupled to lumped elements ({', '.join(coupling.coordinates)}) at {points}"


def _span(indices: list[int]) -> str:
    return str(indices[0]) if len(indices) == 1 else f"{indices[0]}–{indices[-1]}"


def convergence_table(result):
    """Elements against ω of each flexible mode, with the change per refinement."""
    from vibcalc.document import Column, Table

    table = result.convergence
    first = result.rigid + 1
    columns = [Column("elements", "elements", kind="text")]
    for i in range(len(table.omegas[0])):
        columns += [
            Column(f"omega{first + i}", f"ω{first + i}", "rad/s", kind="number", digits=10),
            Column(f"change{first + i}", "change", "rad/s", kind="number", digits=3, sparse=True),
        ]
    rows = []
    for n, omegas, changes in zip(table.elements, table.omegas, table.changes, strict=True):
        row: list = [str(n)]
        for w, dw in zip(omegas, changes, strict=True):
            row += [w, dw]
        rows.append(tuple(row))
    title = f"convergence: {table.element} finite elements (ω error falls as h^{table.order})"
    return Table("convergence", title, tuple(columns), tuple(rows))


def sp_text(expr) -> str:
    """A property as text (sympy's plain printing)."""
    import sympy as sp

    return sp.sstr(expr)


def member_damping(given, dampers: tuple[str, ...]) -> dict:
    """JSON ``member.damping``: the member's ``zeta``, ``alpha``, ``beta`` in numbers and, beside lumped
    elements, the lumped dampers that act (``lumped_dampers``, as written; the key only when there are).

    >>> member_damping((("beta", 0.001),), ("damper c rate z' - b(L)'",))
    {'beta': 0.001, 'lumped_dampers': ["damper c rate z' - b(L)'"]}
    """
    return {**dict(given), **({"lumped_dampers": list(dampers)} if dampers else {})}


def continuum_section(result) -> dict:
    """The JSON ``continuum`` object: the member, the method of each mode, the equation and its roots, the table."""
    from vibcalc.analysis import continuum as ct

    member = result.member
    table = result.convergence
    return {
        "member": member.kind,
        "name": member.name,
        "values": {name: value for name, value in result.values},
        "ends": list(member.ends),
        "carries": [{"kind": kind, "value": value, "position": at} for kind, value, at in result.carried],
        "method": result.method,
        "mode_methods": list(result.methods),
        "rigid_body_modes": result.rigid,
        "frequency_equation": None if result.equation is None else result.equation.text,
        "roots": [{"n": n, "x": x, "bracket": [lo, hi]} for n, x, (lo, hi) in result.roots],
        "tapered": None
        if result.profile is None
        else {name: sp_text(expr) for name, expr in (*member.properties, *member.shear)},
        "timoshenko": None
        if not member.shear
        else {
            "cutoff_rad_s": ct.cutoff(result),
            "roots": list(getattr(result.equation, "labels", ())),
        },
        "rayleigh": None
        if result.rayleigh is None
        else {
            "trial": result.rayleigh.trial,
            "quotient": result.rayleigh.quotient,
            "omega_upper_bound_rad_s": result.rayleigh.omega,
        },
        "coupled": None
        if result.coupling is None
        else {
            "coordinates": list(result.coupling.coordinates),
            "points": [{"name": name, "position": at} for name, at in result.coupling.points],
            "mass_matrix": [list(row) for row in result.coupling.mass],
            "stiffness_matrix": [list(row) for row in result.coupling.stiffness],
        },
        "convergence": None
        if table is None
        else {
            "element": table.element,
            "order": table.order,
            "elements": list(table.elements),
            "omega_rad_s": [list(row) for row in table.omegas],
            "error_estimate_rad_s": list(table.error_estimates),
        },
    }


@one_run
def member_frequencies(
    problem: m.Problem,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> MemberFrequencies:
    """The lowest modes of the problem's member (``modes``: how many, rigid-body ones included).

    >>> from vibcalc.lang.build import load
    >>> round(member_frequencies(load("beam b length 1 EI=1 rhoA=1 ends pinned pinned")).modes[0].omega, 6)
    9.869604
    """
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.working.continuum import member_steps

    result = analyse_problem(problem, check_mode_count(modes), show_steps)
    return member_answer(problem, result, tuple(member_steps(result)) if show_steps else None)


def member_answer(problem: m.Problem, result, steps: tuple | None = None) -> MemberFrequencies:
    """The :class:`MemberFrequencies` of an analysed member (``result``, a ``MemberAnalysis``)."""
    summary = ProblemSummary.of(problem)
    return MemberFrequencies(
        problem=summary,
        reduced=Reduced((), (), 0),
        notes=member_notes(summary, result),
        findings=Findings(None, modal=member_modal(result)),
        steps=steps,
        member=result,
    )


def member_notes(summary: ProblemSummary, result, forced: bool = False) -> tuple[Note, ...]:
    """The notes of a member's answer: the units, its rigid-body modes when nothing holds it, and (unless
    ``forced``: the response's own answer) that its forces and damping are left out of the free vibration."""
    member = result.member
    notes = list(summary.unit_notes)
    if member.forces and not forced:
        notes.append(
            Note(
                NoteKind.EXCITATION,
                f"the {member.forces[0].kind}s on the {member.kind} '{member.name}' are excitation: left out of "
                "its free vibration ('vibcalc response' gives the forced motion)",
            )
        )
    if member.damping and not forced:
        names = ", ".join(name for name, _ in member.damping)
        notes.append(
            Note(
                NoteKind.EXCITATION,
                f"the frequencies are the undamped ones: the damping ({names}) is used by 'vibcalc response'",
            )
        )
    coupling = result.coupling
    if coupling is not None and (coupling.damping or coupling.forces) and not forced:
        notes.append(
            Note(
                NoteKind.EXCITATION,
                "the lumped dampers and forces beside the member are left out of its free vibration (the "
                "frequencies are the undamped ones; 'vibcalc response' uses them)",
            )
        )
    if result.rigid:
        notes.append(
            Note(
                NoteKind.RIGID,
                f"rigid-body modes: nothing holds the {member.kind} '{member.name}' against "
                + ("moving as a whole" if result.rigid == 1 else "translating and rotating")
                + f" ({result.rigid} of them, at ω = 0)",
            )
        )
    return tuple(notes)
