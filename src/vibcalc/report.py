"""The report: one data object holding a command's results and its working.

``check``, ``frequencies``, ``mode_shapes`` and ``derivation`` run the core
stages each command needs — and only those — and return a :class:`Report`
that every renderer draws from. Nothing here prints. Each call is one run
with one :class:`~vibcalc.runtime.deadline.Deadline` (``timeout`` seconds overall,
or the ``deadline`` given), passed down to every stage.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, TypeVar

from vibcalc import model as m
from vibcalc.errors import OUT_OF_TIME, PhysicsError, VibcalcError
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline, DeadlineExpired

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Reduction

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
    m.PointForce: "force",
    m.Moment: "moment",
}


def element_kind(element: m.Element) -> str:
    """The element's kind as the problem file writes it (mass, spring, ...)."""
    if isinstance(element, m.EnergyTerm):
        return element.kind
    return ELEMENT_KINDS[type(element)]


@dataclass
class Report:
    """A command's results and working, for the renderers."""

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
    units: dict[str, str] = field(default_factory=dict)  # parameter -> SI unit, for values written with a unit
    warnings: list = field(default_factory=list)  # errors.ProblemWarning
    deflections: list = field(default_factory=list)
    show_steps: bool = False
    checks: list = field(default_factory=list)  # verify.ModeCheck
    tolerance: float | None = None
    passed: bool | None = None  # verify: did every mode agree with the simulation?
    floquet: Any = None  # analysis.floquet.Floquet: periodic coefficients, no natural frequencies
    time_variation: str = "none"  # none, steady, forced, periodic
    condensation: Any = None  # analysis.Condensation: coordinates without inertia, condensed statically
    steady: Any = None  # analysis.SteadyMotion: a steady motion about a cyclic coordinate (Routh)
    response: Any = None  # analysis.response.Response: the forced response (vibcalc response)
    linear_system: Any = None  # analysis.response.LinearSystem: the numbers --export writes
    sweep: Any = None  # analysis.sweep.SweepResult: ω, ζ, growth over a parameter grid
    time_response: Any = None  # time_response.TimeResponse: simulate's table of q(t)
    expectation: Any = None  # expect.Expectation: the student's answers (--expect) checked
    characteristic: Any = None  # det(K − ω²M) = 0, factored, when its roots have no closed form (no modes)
    mode_selection: tuple[int, int] | None = None  # --modes N: (N, how many modes there are in all)

    @property
    def equilibrium(self):
        """The equilibrium analysed."""
        return next((e for e in self.equilibria if e.chosen), None)

    @property
    def damped(self) -> bool:
        """Whether any mode has a damping ratio."""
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
        notes=problem.unit_notes(),
        units=problem.units,
    )


F = TypeVar("F", bound=Callable[..., Any])


def _one_run(fn: F) -> F:
    """The run's deadline expired outside a guarded step: say so, as an error for people."""

    @functools.wraps(fn)
    def run(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except DeadlineExpired as exc:
            problem = next((a for a in args if isinstance(a, m.Problem)), None)
            numeric = problem is not None and problem.fully_numeric
            raise PhysicsError(
                str(exc) or "the analysis ran out of time",
                hint="give a larger --timeout, or analyse fewer degrees of freedom"
                if numeric
                else "give the parameters values (in the file or with --set) so numbers can be used",
                code=OUT_OF_TIME,
            ) from None

    return run  # type: ignore[return-value]


def _deadline(timeout: float, deadline: Deadline | None) -> Deadline:
    return deadline if deadline is not None else Deadline(timeout)


@_one_run
def check(problem: m.Problem, timeout: float = DEFAULT_SECONDS, deadline: Deadline | None = None) -> Report:
    """Validate a problem and summarise it (no physics beyond the DOF count).

    >>> from vibcalc.lang.build import load
    >>> check(load("coordinates: x, y\\nparameters: m\\nmass m at x\\nmass m at y\\nconstraint y = x")).dof
    1
    """
    from vibcalc.mechanics import reduce_constraints

    report = _base(problem, "check")
    _fill_coordinates(report, reduce_constraints(problem, _deadline(timeout, deadline)))
    return report


def _fill_coordinates(report: Report, reduction: Reduction) -> None:
    report.generalized = [c.name for c in reduction.generalized]
    report.eliminated = [(str(k.func.__name__), v) for k, v in reduction.eliminated.items()]
    report.implicit = len(reduction.implicit)


def _analysis(problem: m.Problem, about: dict | None, deadline: Deadline, modes: int | None = None) -> Analysis:
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    analysis = Analysis(Mechanics(problem, deadline), about)
    analysis.mode_count = check_mode_count(modes)
    return analysis


def check_mode_count(modes: Any) -> int | None:
    """``--modes N``: N, a whole number ≥ 1 (None: every mode).

    >>> check_mode_count(3)
    3
    """
    if modes is None:
        return None
    if isinstance(modes, bool) or not isinstance(modes, int) or modes < 1:
        from vibcalc.errors import UsageError

        raise UsageError(
            f"--modes takes a whole number of modes, 1 or more (got {modes!r})",
            hint="--modes 5 lists the 5 lowest modes",
            code="E403",
        )
    return modes


def _fill_analysis(report: Report, analysis: Analysis) -> None:
    from vibcalc.working import notes

    _fill_coordinates(report, analysis.mech.reduction)
    report.equilibria = analysis.equilibria
    report.deflections = list(analysis.search.deflections)
    report.modes = analysis.modes
    report.time_variation = analysis.time_variation.kind
    report.floquet = analysis.floquet
    if report.floquet is not None:  # periodic coefficients: no time-free M, C, G, K to show
        report.modal_coordinates = analysis.coordinate_names
        report.notes.extend(notes(analysis))
        return
    linearization = analysis.linearization
    report.mass_matrix = linearization.mass_matrix
    report.stiffness_matrix = linearization.stiffness_matrix
    report.damping_matrix = linearization.damping_matrix
    report.gyroscopic_matrix = linearization.gyroscopic_matrix
    report.modal_coordinates = analysis.coordinate_names
    report.matrix_coordinates = list(linearization.coordinates)  # u1, u2... on a constraint's tangent space
    report.condensation = analysis.condensation
    report.steady = analysis.steady
    if not report.modes and analysis.has("closed_forms"):
        report.characteristic = analysis.closed_forms.characteristic
    if analysis.mode_count is not None and report.modes:
        report.mode_selection = (analysis.mode_count, analysis.mode_total)
    report.notes.extend(notes(analysis))


ANALYSIS_STAGES = ("constraints", "equilibrium", "linearization", "modes")


def frequencies(
    problem: m.Problem,
    about: dict | None = None,
    command: str = "freq",
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> Report:
    """Equilibrium, M/C/K there and the natural frequencies — no equations of motion.

    The working is built only with ``show_steps``. ``timeout`` is the run's
    time budget in seconds (or pass a ``deadline``). ``modes``: only the N lowest
    modes (:func:`vibcalc.analysis.modal.modes.lowest` says which; ``vibcalc freq --modes N``).

    >>> from vibcalc.lang.build import load
    >>> frequencies(load("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x")).modes[0].omega
    2.0
    """
    return analysed(problem, about, command, show_steps, timeout, deadline, modes)[0]


@_one_run
def analysed(
    problem: m.Problem,
    about: dict | None = None,
    command: str = "freq",
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> tuple[Report, Analysis]:
    """:func:`frequencies`' report together with the analysis behind it, for
    callers (verify) that go on to use the same mechanics."""
    from vibcalc.working import working

    report = _base(problem, command)
    report.show_steps = show_steps
    analysis = _analysis(problem, about, _deadline(timeout, deadline), modes)
    _fill_analysis(report, analysis)
    if show_steps:
        report.steps = working(analysis.mech, analysis, ANALYSIS_STAGES)
    return report, analysis


def mode_shapes(
    problem: m.Problem,
    about: dict | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
    modes: int | None = None,
) -> Report:
    """Like :func:`frequencies`; the renderers add the mode shapes."""
    return frequencies(problem, about, command="modes", timeout=timeout, deadline=deadline, modes=modes)


@_one_run
def forced_response(
    problem: m.Problem,
    about: dict | None = None,
    start: float | None = None,
    stop: float | None = None,
    points: int | None = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> Report:
    """The frequency response to the file's harmonic excitation (``vibcalc response``).

    >>> from vibcalc.lang.build import load
    >>> text = "coordinates: x\\nparameters: m = 1, k = 4, F0 = 2, w = 1\\nmass m at x\\nspring k stretch x\\n"
    >>> round(forced_response(load(text + "force F0*cos(w*t) on x")).response.forcing.amplitude[0], 12)
    0.666666666667
    """
    from vibcalc.analysis.response import DEFAULT_POINTS
    from vibcalc.analysis.response import forced_response as respond

    report = _base(problem, "response")
    analysis = _analysis(problem, about, _deadline(timeout, deadline))
    _fill_analysis(report, analysis)
    report.response = respond(analysis, start, stop, points or DEFAULT_POINTS)
    # the free-vibration notes say the excitation is left out: here it is the answer
    report.notes = [note for note in report.notes if "left out of the free-vibration" not in note]
    return report


@_one_run
def derivation(
    problem: m.Problem,
    about: dict | None = None,
    show_steps: bool = False,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> Report:
    """Lagrange's equations; with ``show_steps`` the whole working to the frequencies.

    >>> from vibcalc.lang.build import load
    >>> derivation(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x")).equations
    [Eq(k*x(t) + m*Derivative(x(t), (t, 2)), 0)]
    """
    from vibcalc.working import working

    report = _base(problem, "derive")
    report.show_steps = show_steps
    analysis = _analysis(problem, about, _deadline(timeout, deadline))
    mech = analysis.mech
    report.equations = mech.equations_of_motion
    _fill_coordinates(report, mech.reduction)
    if show_steps:
        try:
            _fill_analysis(report, analysis)
        except VibcalcError as exc:
            report.notes.append(f"the small-oscillation analysis stopped: {exc.message}")
        report.steps = working(mech, analysis)
    return report


@_one_run
def parameter_sweep(
    problem: m.Problem,
    axes: list,
    campbell: str | bool | None = None,
    orders: tuple[int, ...] = (1, 2),
    mapper: Any = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> Report:
    """ω, ζ and the growth rate of every mode over a grid of one or two parameters
    (``problem``: the swept ones at their first grid value, see :func:`vibcalc.analysis.sweep.load_swept`).

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.analysis.sweep import parse_axis
    >>> r = parameter_sweep(load("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x"),
    ...                     [parse_axis("k=4:16:3n")])
    >>> [round(float(w), 12) for w in r.sweep.omega[:, 0]]
    [2.0, 3.162277660168, 4.0]
    """
    from vibcalc.analysis.sweep import sweep
    from vibcalc.mechanics import reduce_constraints

    deadline = _deadline(timeout, deadline)
    report = _base(problem, "sweep")
    _fill_coordinates(report, reduce_constraints(problem, deadline))
    report.sweep = sweep(problem, list(axes), campbell=campbell, orders=orders, mapper=mapper, deadline=deadline)
    report.modal_coordinates = list(report.sweep.coordinates)
    report.notes.extend(report.sweep.notes)
    return report
