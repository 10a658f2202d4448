"""``vibcalc freq`` of several continuous members coupled by lumped elements: their modes by finite
elements, the convergence table, and the working."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers import blocks as b
from vibcalc.answers.answer import Answer
from vibcalc.answers.member import convergence_table, member_modal, supported
from vibcalc.answers.parts import Findings, ProblemSummary, Reduced, step_section
from vibcalc.answers.running import check_mode_count, one_run
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline


@dataclass(frozen=True)
class StructureFrequencies(Answer):
    """``freq`` of several members: their modes (``findings``), the working when asked (``steps``) and
    ``structure``, the :class:`~vibcalc.analysis.continuum.structure.StructureAnalysis` behind them."""

    COMMAND = "freq"

    findings: Findings
    steps: tuple | None = None
    structure: Any = None
    linear_system: Any = None  # always None: nothing lumped to --export (refused before)

    @property
    def modes(self) -> tuple[Any, ...]:
        """The modes (analysis.Mode), the lowest frequencies."""
        return self.findings.modes

    def quiet(self, unit: str) -> list[str]:
        return self.findings.modal.quiet(unit)

    def sections(self, unit: str) -> dict:
        return {
            **self.findings.sections({}, unit),
            "structure": structure_section(self.structure),
            **step_section(self.steps),
        }

    def blocks(self, unit: str) -> list:
        from vibcalc.document import Note as Sentence

        result = self.structure
        out = [supported(block, result) for block in b.modal_blocks(self.findings, unit)]
        worst = max(result.convergence.error_estimates) if result.modes else 0.0
        members = ", ".join(f"{p.member.kind} '{p.member.name}'" for p in result.parts)
        out.append(
            Sentence(
                f"modes 1–{len(result.modes)}: finite elements of the members ({members}) coupled by the lumped "
                f"elements (no frequency equation is built for several members), within about {worst:.2g} rad/s "
                "of the limit by the convergence table"
            )
        )
        out.append(convergence_table(result))
        return out


def structure_section(result) -> dict:
    """The JSON ``structure`` object: the members, the lumped coupling, the method and the table."""
    coupling = result.coupling
    table = result.convergence
    return {
        "members": [
            {
                "member": p.member.kind,
                "name": p.member.name,
                "values": dict(p.values),
                "ends": list(p.member.ends),
                "carries": [{"kind": kind, "value": value, "position": at} for kind, value, at in p.carried],
                "elements": n,
            }
            for p, n in zip(result.parts, result.elements, strict=True)
        ],
        "coordinates": list(coupling.coordinates),
        "points": [
            {"name": name, "member": result.parts[i].member.name, "position": at}
            for (name, at), i in zip(coupling.points, result.owners, strict=True)
        ],
        "mass_matrix": [list(row) for row in coupling.mass],
        "stiffness_matrix": [list(row) for row in coupling.stiffness],
        "method": "finite elements",
        "convergence": {
            "element": table.element,
            "order": table.order,
            "elements": list(table.elements),
            "omega_rad_s": [list(row) for row in table.omegas],
            "error_estimate_rad_s": list(table.error_estimates),
        },
    }


@one_run
def structure_frequencies(
    problem: m.Problem,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> StructureFrequencies:
    """The lowest modes of the problem's members coupled by its lumped elements (``modes``: how many).

    >>> from vibcalc.lang.build import load
    >>> p = load("parameters: k = 2\\nrod a length 1 EA=1 rhoA=1 ends fixed free\\n"
    ...          "rod b length 1 EA=1 rhoA=1 ends fixed free\\nspring k stretch a(1) - b(1)")
    >>> round(structure_frequencies(p).modes[1].omega, 6)
    2.570432
    """
    from vibcalc.analysis.continuum.structure import analyse_structure
    from vibcalc.working.structure import structure_steps

    result = analyse_structure(problem, check_mode_count(modes))
    summary = ProblemSummary.of(problem)
    return StructureFrequencies(
        problem=summary,
        reduced=Reduced((), (), 0),
        notes=summary.unit_notes,
        findings=Findings(None, modal=member_modal(result)),
        steps=tuple(structure_steps(result)) if show_steps else None,
        structure=result,
    )
