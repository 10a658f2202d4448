"""The working: the steps of the blackboard, built from the stages' plain results.

The physics stages write no prose; this module turns their results into
:class:`~vibcalc.steps.Step` data (title, formula, explanation, stage) that
the renderers draw. The order is textbook order, fixed by :data:`ORDER`
alone, so it does not depend on which result was computed or read first.
A stage that refuses (a :class:`~vibcalc.errors.VibcalcError`) ends the
working there: the steps before it stay.

The package, by stage of the working: ``model`` (constraints, elements, energies), ``lagrange``, ``force``
(Newton's equation beside Lagrange's), ``statics`` (equilibria, steady motion, Floquet), ``linearization``,
``modes``, ``shapes`` (the mode shapes), ``damping`` (the damped characteristic equation), and ``answer_notes``
(the notes under the answers); this module holds the one :data:`ORDER` and :func:`working`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING

from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics, tidy
from vibcalc.steps import Step

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis

from vibcalc.working.answer_notes import Note, NoteKind, notes, time_notes
from vibcalc.working.bodies import rigid_body_steps
from vibcalc.working.damping import damped_characteristic_steps, damping_ratio_steps
from vibcalc.working.force import force_method_steps
from vibcalc.working.lagrange import lagrange_steps, textbook_order
from vibcalc.working.linearization import (
    condensation_steps,
    deviation_steps,
    linear_equation_steps,
    linearization_steps,
    tangent_steps,
)
from vibcalc.working.model import (
    constraint_name,
    constraint_steps,
    element_steps,
    energies_by_element,
    energy_steps,
    no_motion,
    no_motion_steps,
)
from vibcalc.working.modes import characteristic_steps, frequency_steps
from vibcalc.working.nonholonomic import (
    constrained_linear_steps,
    constrained_steady_steps,
    constraint_rows_steps,
    multiplier_steps,
)
from vibcalc.working.numeric_steady import numeric_steady_steps
from vibcalc.working.shapes import constrained_shape_steps, shape_steps
from vibcalc.working.statics import condition_words, equilibrium_steps, floquet_steps, steady_steps

# ---- the order --------------------------------------------------------------------------------

Builder = Callable[["Mechanics", "Analysis | None"], list[Step]]


def _analysis(analysis: Analysis | None) -> Analysis:
    if analysis is None:
        raise VibcalcError("no analysis")  # a derivation without the small-oscillation analysis ends here
    return analysis


def _numeric(mech: Mechanics) -> bool:
    """Whether the steady motion is linearized in numbers (no symbolic T, L or Lagrange's equations)."""
    from vibcalc.analysis.numeric_steady import numeric_route

    return numeric_route(mech)


def _symbolic(build: Builder) -> Builder:
    """``build``, or nothing where the steady motion is linearized in numbers."""
    return lambda mech, a: [] if _numeric(mech) else build(mech, a)


def _numeric_steps(mech: Mechanics, analysis: Analysis | None) -> list[Step]:
    """The numeric linearization's steps (nothing elsewhere)."""
    if not _numeric(mech):
        return []
    motion = _analysis(analysis).constrained
    return numeric_steady_steps(motion) if motion is not None and motion.numeric is not None else []


def _statics(analysis: Analysis) -> list[Step]:
    """The equilibrium's steps, or with 'steady' those of the steady motion (Routh, or under velocity
    constraints the dependent speeds eliminated)."""
    if (constrained := analysis.constrained) is not None:
        return constrained_steady_steps(constrained) if constrained.numeric is None else []
    answered = _answered(analysis)
    steady = analysis.steady
    if steady is not None:
        chosen = next(eq for eq in answered if eq.chosen)
        word = f"stable if {condition_words(chosen.condition)}" if chosen.condition is not None else chosen.stability
        return steady_steps(steady, lambda g: tidy(g, analysis.deadline), word)
    return equilibrium_steps(
        analysis.forms,
        analysis.search,
        lambda g: tidy(g, analysis.deadline),
        constraint_name(analysis.problem),
        answered,
    )


def _answered(analysis: Analysis) -> list:
    """The equilibria as the answer gives them (the analysed one's word from the full linear system, gyroscopic
    terms included); K's, the search's, where the modes cannot be found."""
    try:
        return list(analysis.equilibria)
    except VibcalcError:
        return list(analysis.search.equilibria)


def _lagrange(mech: Mechanics) -> list[Step]:
    """Lagrange's equation per coordinate; under velocity constraints without the last step (the equations
    without their constraint forces): :func:`multiplier_steps` writes them with the multipliers."""
    steps = lagrange_steps(mech.lagrange, mech.q, constraint_name(mech.problem))
    return steps[:-1] if mech.problem.velocity_constraints else steps


def _linearization(analysis: Analysis) -> list[Step]:
    """M, C, G, K from the quadratic forms (under velocity constraints: :func:`constrained_linear_steps`)."""
    if analysis.constrained is not None:
        return []
    equilibrium = analysis.equilibrium
    return linearization_steps(
        analysis.linearization,
        analysis.problem.values,
        constraint_name(analysis.problem),
        equilibrium.multipliers if equilibrium is not None else None,
    )


def _tangent(analysis: Analysis) -> list[Step]:
    """The tangent-space coordinates of implicit constraints (none under velocity constraints: the
    independent coordinates are the file's own)."""
    if analysis.constrained is not None:
        return []
    return tangent_steps(analysis.linearization, analysis.forms.names, constraint_name(analysis.problem))


def _constrained_linear(analysis: Analysis) -> list[Step]:
    """M, D, K of F under velocity constraints (nothing without them)."""
    constrained = analysis.constrained
    return constrained_linear_steps(constrained) if constrained is not None else []


def _shapes(analysis: Analysis, values: dict) -> list[Step]:
    """The mode shapes' working; under velocity constraints the dependent entries from the constraints."""
    lin = analysis.reduced
    if lin.kinematics is not None and lin.undetermined:
        return constrained_shape_steps(lin, analysis.modes, values, list(analysis.coordinate_names))
    return shape_steps(lin, analysis.modes, values)


ORDER: tuple[tuple[str, Builder], ...] = (
    ("constraints", lambda mech, a: constraint_steps(mech.problem, mech.reduction)),
    ("constraints", _symbolic(lambda mech, a: constraint_rows_steps(mech))),
    ("energies", _symbolic(lambda mech, a: rigid_body_steps(mech))),
    ("energies", _symbolic(lambda mech, a: energies_by_element(mech))),
    ("lagrange", _symbolic(lambda mech, a: _lagrange(mech))),
    ("lagrange", _symbolic(lambda mech, a: force_method_steps(mech))),  # the force method beside it (1 DOF)
    ("lagrange", _symbolic(lambda mech, a: multiplier_steps(mech, a.constrained if a is not None else None))),
    ("lagrange", _numeric_steps),
    (
        "equilibrium",
        lambda mech, a: _statics(_analysis(a)),
    ),
    ("equilibrium", lambda mech, a: floquet_steps(_analysis(a))),
    ("linearization", lambda mech, a: deviation_steps(_analysis(a).linearization, _analysis(a).equilibrium)),
    ("linearization", lambda mech, a: _constrained_linear(_analysis(a))),
    ("linearization", lambda mech, a: _tangent(_analysis(a))),
    ("linearization", lambda mech, a: _linearization(_analysis(a))),
    ("linearization", lambda mech, a: condensation_steps(_analysis(a).condensation)),
    ("linearization", lambda mech, a: linear_equation_steps(_analysis(a).linearization, _analysis(a).equilibrium)),
    ("modes", lambda mech, a: characteristic_steps(_analysis(a).closed_forms, mech.problem.values)),
    ("modes", lambda mech, a: damped_characteristic_steps(_analysis(a).reduced, mech.problem.values, mech.deadline)),
    ("modes", lambda mech, a: frequency_steps(_analysis(a).modes)),
    ("modes", lambda mech, a: damping_ratio_steps(_analysis(a).reduced, _analysis(a).modes)),
    ("shapes", lambda mech, a: _shapes(_analysis(a), mech.problem.values)),
)
"""The textbook order of the working: (stage, builder) pairs."""

STAGES = tuple(dict.fromkeys(stage for stage, _ in ORDER))


def working(mech: Mechanics, analysis: Analysis | None = None, stages: Iterable[str] = STAGES) -> list[Step]:
    """The steps of ``stages`` in textbook order, up to the first stage that refuses.

    >>> from vibcalc.lang.build import load
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x"))
    >>> [step.title for step in working(mech, stages=["energies"])]
    ['Kinetic energy', 'Potential energy', 'Lagrangian']
    """
    wanted = set(stages)
    steps: list[Step] = []
    fixed = no_motion(mech.reduction)
    for stage, build in ORDER:
        if stage not in wanted or (fixed and stage not in ("constraints", "energies")):
            continue
        try:
            steps.extend(build(mech, analysis))
        except VibcalcError:
            break
    if fixed and wanted - {"constraints", "energies"}:
        steps += no_motion_steps(mech.reduction)  # the equations, statics and modes of nothing: said once
    return steps


__all__ = [
    "ORDER",
    "Note",
    "NoteKind",
    "STAGES",
    "Builder",
    "characteristic_steps",
    "rigid_body_steps",
    "shape_steps",
    "condensation_steps",
    "constraint_steps",
    "damped_characteristic_steps",
    "damping_ratio_steps",
    "deviation_steps",
    "element_steps",
    "energy_steps",
    "equilibrium_steps",
    "floquet_steps",
    "force_method_steps",
    "frequency_steps",
    "lagrange_steps",
    "linear_equation_steps",
    "linearization_steps",
    "notes",
    "steady_steps",
    "tangent_steps",
    "textbook_order",
    "time_notes",
    "working",
]
