"""The report: one data object holding a command's results and its working.

``check``, ``frequencies``, ``mode_shapes`` and ``derivation`` run the core
stages each command needs — and only those — and return a :class:`Report`
that every renderer draws from. Nothing here prints.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from vibcalc import model as m
from vibcalc.errors import VibcalcError

ELEMENT_KINDS = {
    m.Mass: "mass",
    m.Body: "body",
    m.Rotor: "rotor",
    m.Spring: "spring",
    m.Torsion: "torsion",
    m.Damper: "damper",
    m.Cable: "cable",
    m.Gravity: "gravity",
    m.Force: "force",
}


def element_kind(element: m.Element) -> str:
    if isinstance(element, m.EnergyTerm):
        return element.kind
    return ELEMENT_KINDS[type(element)]


@dataclass
class Report:
    command: str
    file: str
    title: str
    coordinates: list[str]
    constraints: list[str]
    parameters: list[tuple[str, Any]]  # (name, value or None)
    elements: list[tuple[str, str]]  # (kind, source text)
    dof: int
    generalized: list[str] = field(default_factory=list)
    eliminated: list[tuple[str, Any]] = field(default_factory=list)
    implicit: int = 0
    equilibria: list = field(default_factory=list)  # analysis.Equilibrium
    mass_matrix: Any = None
    stiffness_matrix: Any = None
    damping_matrix: Any = None
    gyroscopic_matrix: Any = None
    modal_coordinates: list[str] = field(default_factory=list)  # the entries of a mode shape
    matrix_coordinates: list[str] = field(default_factory=list)  # the rows of M, C, G, K
    modes: list = field(default_factory=list)  # analysis.Mode
    equations: list = field(default_factory=list)  # sympy Eq in q(t)
    steps: list = field(default_factory=list)  # steps.Step
    notes: list[str] = field(default_factory=list)
    warnings: list = field(default_factory=list)  # errors.ProblemWarning
    deflections: list = field(default_factory=list)
    show_steps: bool = False
    checks: list = field(default_factory=list)  # verify.ModeCheck
    tolerance: float | None = None
    passed: bool | None = None  # verify: did every mode agree with the simulation?

    @property
    def equilibrium(self):
        return next((e for e in self.equilibria if e.chosen), None)

    @property
    def damped(self) -> bool:
        return any(md.zeta is not None or md.zeta_closed_form is not None for md in self.modes)


def _base(problem: m.Problem, command: str) -> Report:
    return Report(
        command=command,
        file=problem.source.name,
        title=problem.name,
        coordinates=[c.name for c in problem.coordinates],
        constraints=[c.text.removeprefix("constraint").strip() for c in problem.constraints],
        parameters=[(p.name, p.value) for p in problem.parameters],
        elements=[(element_kind(e), e.text) for e in problem.elements],
        dof=problem.degrees_of_freedom,
        warnings=list(problem.warnings),
    )


def check(problem: m.Problem) -> Report:
    """Validate a problem and summarise it (no physics beyond the DOF count)."""
    from vibcalc.mechanics import reduce_constraints

    report = _base(problem, "check")
    _fill_coordinates(report, reduce_constraints(problem))
    return report


def _fill_coordinates(report: Report, reduction) -> None:
    report.generalized = [c.name for c in reduction.generalized]
    report.eliminated = [(str(k.func.__name__), v) for k, v in reduction.eliminated.items()]
    report.implicit = len(reduction.implicit)


def _analysis(problem: m.Problem, about: dict | None, record_steps: bool = True):
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics
    from vibcalc.steps import StepLog

    return Analysis(Mechanics(problem, StepLog(recording=record_steps)), about)


def _fill_analysis(report: Report, analysis) -> None:
    _fill_coordinates(report, analysis.mech.reduction)
    report.equilibria = analysis.equilibria
    report.deflections = analysis.static_deflections(analysis.equilibrium)
    report.modes = analysis.modes
    report.mass_matrix = analysis.mass_matrix
    report.stiffness_matrix = analysis.stiffness_matrix
    report.damping_matrix = analysis.damping_matrix
    report.gyroscopic_matrix = analysis.gyroscopic_matrix
    report.modal_coordinates = analysis.coordinate_names
    if analysis.tangent_basis is None:
        report.matrix_coordinates = analysis.coordinate_names
    else:  # M and K live on the constraints' tangent space
        report.matrix_coordinates = [f"u{j + 1}" for j in range(analysis.mass_matrix.shape[0])]
    report.notes.extend(analysis.notes)


def frequencies(problem: m.Problem, about: dict | None = None, command: str = "freq",
                show_steps: bool = False) -> Report:
    """Equilibrium, M/C/K there and the natural frequencies — no equations of motion.

    The working is recorded only with ``show_steps``."""
    return analysed(problem, about, command, show_steps)[0]


def analysed(problem: m.Problem, about: dict | None = None, command: str = "freq",
             show_steps: bool = False):
    """:func:`frequencies`' report together with the analysis behind it, for
    callers (verify) that go on to use the same mechanics."""
    report = _base(problem, command)
    report.show_steps = show_steps
    analysis = _analysis(problem, about, record_steps=show_steps)
    _fill_analysis(report, analysis)
    report.steps = list(analysis.steps)
    return report, analysis


def mode_shapes(problem: m.Problem, about: dict | None = None) -> Report:
    """Like :func:`frequencies`; the renderers add the mode shapes."""
    return frequencies(problem, about, command="modes")


def derivation(problem: m.Problem, about: dict | None = None, show_steps: bool = False) -> Report:
    """Lagrange's equations; with ``show_steps`` the whole working to the frequencies."""
    report = _base(problem, "derive")
    report.show_steps = show_steps
    analysis = _analysis(problem, about, record_steps=show_steps)
    mech = analysis.mech
    report.equations = mech.equations_of_motion
    _fill_coordinates(report, mech.reduction)
    if show_steps:
        try:
            _fill_analysis(report, analysis)
        except VibcalcError as exc:
            report.notes.append(f"the small-oscillation analysis stopped: {exc.message}")
    report.steps = list(mech.steps)
    return report
