"""The parts answers share: the problem's summary, the reduction, the equilibria, the matrices and
the modes, each a small frozen class with its part of the JSON object (docs/json.md).

An answer (:mod:`vibcalc.answers`) composes the parts it has; :func:`json_object` puts their
sections in the schema's one order, so that every command writes its keys in the same order.

Why it is over 400 lines: the parts are small and many, and they are one thing, the shared JSON object.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

from vibcalc import model as m
from vibcalc.records import frozen_record
from vibcalc.working.answer_notes import Note, NoteKind

if TYPE_CHECKING:
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Reduction

ELEMENT_KINDS = {
    m.Mass: "mass",
    m.Body: "body",
    m.RigidBody: "body",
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


# ---- the problem ------------------------------------------------------------------------------


@frozen_record
class ProblemSummary:
    """What the problem file says: title, coordinates, constraints, parameters, elements, DOF."""

    file: str
    title: str
    coordinates: tuple[str, ...]
    constraints: tuple[str, ...]
    parameters: tuple[tuple[str, Any], ...]  # (name, sympy value or None)
    elements: tuple[tuple[str, str], ...]  # (kind, source text)
    dof: int | None  # None: a continuous member (infinitely many)
    units: Mapping[str, str]  # parameter -> SI unit, for values written with a unit
    warnings: tuple[Any, ...]  # errors.ProblemWarning
    unit_notes: tuple[Note, ...]
    motion_dof: int | None = None  # with velocity constraints: the independent speeds (dof less their rows)
    velocity_constraints: tuple[str, ...] = ()  # their statements
    fields: tuple[str, ...] = ()  # a continuous member's displacement field, as its points are written: b(x)

    @classmethod
    def of(cls, problem: m.Problem) -> ProblemSummary:
        """The summary of a built problem."""
        return cls(
            file=problem.source.name,
            title=problem.name,
            coordinates=tuple(c.name for c in problem.coordinates),
            constraints=tuple(c.text.removeprefix("constraint").strip() for c in problem.constraints),
            parameters=tuple((p.name, p.value) for p in problem.parameters),
            elements=tuple((element_kind(e), e.text) for e in problem.elements)
            + tuple((member.kind, member.text) for member in problem.members),
            dof=None if problem.members else problem.degrees_of_freedom,
            units=dict(problem.units),
            warnings=tuple(problem.warnings),
            unit_notes=tuple(Note(NoteKind.UNITS, text) for text in problem.unit_notes()),
            motion_dof=problem.motion_degrees_of_freedom if problem.velocity_constraints else None,
            velocity_constraints=tuple(c.text for c in problem.velocity_constraints),
            fields=tuple(f"{member.name}(x)" for member in problem.members),
        )

    @property
    def values(self) -> dict:
        """Parameter name → value (symbols are matched by name: their sign assumptions depend on their values)."""
        return {name: value for name, value in self.parameters if value is not None}

    def head(self, command: str, generalized: tuple[str, ...], notes: tuple[Note, ...], warnings: tuple) -> dict:
        """The JSON object's first keys: schema, command, the problem, notes and warnings."""
        from vibcalc.render import json as js
        from vibcalc.render import text as tx

        return {
            "schema": js.SCHEMA,
            "command": command,
            "file": self.file,
            "title": self.title,
            "coordinates": list(self.coordinates),
            "generalized_coordinates": list(generalized),
            "constraints": list(self.constraints),
            "dof": self.dof,
            **(
                {"motion_dof": self.motion_dof, "velocity_constraints": list(self.velocity_constraints)}
                if self.motion_dof is not None
                else {}
            ),
            "parameters": {
                name: {
                    "value": js.number(value, {}) if value is not None else None,
                    "expr": tx.sympy_string(value) if value is not None else None,
                    **({"unit": self.units[name]} if name in self.units else {}),
                }
                for name, value in self.parameters
            },
            "elements": [{"kind": kind, "statement": text} for kind, text in self.elements],
            "notes": [note.text for note in notes],
            "warnings": [w.to_dict() for w in warnings],
        }


@frozen_record
class Reduced:
    """The constraints' reduction: the generalized coordinates, the eliminated ones, the implicit constraints."""

    generalized: tuple[str, ...]
    eliminated: tuple[tuple[str, Any], ...]
    implicit: int
    warnings: tuple[Any, ...] = ()  # what the reduction warns of (errors.ProblemWarning)
    # under velocity constraints, as the analysis chose them: the coordinates whose speeds are the motion's
    # degrees of freedom, and the others, those a position constraint fixes first (a bicycle's pitch)
    independent: tuple[str, ...] = ()
    dependent: tuple[str, ...] = ()
    by_position: tuple[str, ...] = ()
    # where the constraints fix every coordinate (0 degrees of freedom): the equations that hold it
    # (:func:`~vibcalc.working.model.fixed_equations`); empty for a system that can move
    fixed: tuple[Any, ...] = ()

    @classmethod
    def of(cls, reduction: Reduction) -> Reduced:
        """The names of a :class:`~vibcalc.mechanics.Reduction`."""
        from vibcalc.working.model import fixed_equations, no_motion

        return cls(
            tuple(c.name for c in reduction.generalized),
            tuple((str(k.func.__name__), v) for k, v in reduction.eliminated.items()),
            len(reduction.implicit),
            tuple(reduction.warnings),
            fixed=fixed_equations(reduction) if no_motion(reduction) else (),
        )

    def split(self, motion: Any) -> Reduced:
        """This reduction with the independent and dependent coordinates of a
        :class:`~vibcalc.analysis.nonholonomic.ConstrainedMotion` (itself without one)."""
        if motion is None:
            return self
        numeric = motion.numeric
        by_position = tuple(numeric.by_position) if numeric is not None else ()
        return replace(
            self,
            independent=tuple(motion.independent),
            dependent=tuple(c for c in self.generalized if c not in motion.independent),
            by_position=by_position,
        )


# ---- the analysis's findings ------------------------------------------------------------------


@frozen_record
class Statics:
    """The equilibria found (the chosen one marked) and the static stretch of each element."""

    equilibria: tuple[Any, ...]  # analysis.Equilibrium
    deflections: tuple[tuple[str, Any], ...]  # (element text, static stretch)
    stretch_errors: tuple[float | None, ...] = ()  # a bound on each stretch (an equilibrium found in numbers)
    excluded: tuple[Any, ...] = ()  # analysis.ExcludedEquilibrium: roots outside a declared range (r > 0)

    def deflection_errors(self) -> tuple[float | None, ...]:
        """The bound on each stretch, None where there is none (an exact equilibrium)."""
        return self.stretch_errors or (None,) * len(self.deflections)

    @property
    def equilibrium(self) -> Any:
        """The equilibrium analysed."""
        return next((e for e in self.equilibria if e.chosen), None)

    def sections(self, values: dict) -> dict:
        """``equilibrium``, ``equilibria``, ``static_deflections``."""
        from vibcalc.render import json as js

        if not self.equilibria:
            return {}
        return {
            "equilibrium": js.equilibrium(self.equilibrium, values),
            "equilibria": [js.equilibrium(eq, values) for eq in self.equilibria],
            "static_deflections": [
                {"element": text, **(js.supported(value, values, error) or {})}
                for (text, value), error in zip(self.deflections, self.deflection_errors(), strict=True)
            ],
            **(
                {"excluded_equilibria": [js.excluded_equilibrium(x, values) for x in self.excluded]}
                if self.excluded
                else {}
            ),
        }


@frozen_record
class Matrices:
    """M, C, G, K of the linearized equations (sympy matrices) over ``coordinates``."""

    coordinates: tuple[str, ...]
    mass: Any
    stiffness: Any
    damping: Any
    gyroscopic: Any

    def to_dict(self, values: dict) -> dict:
        """The ``matrices`` object: each matrix's entries as text, LaTeX and numbers."""
        from vibcalc.render import json as js

        return {
            "coordinates": list(self.coordinates),
            "mass": js.matrix(self.mass, values),
            "stiffness": js.matrix(self.stiffness, values),
            "damping": js.matrix(self.damping, values),
            "gyroscopic": js.matrix(self.gyroscopic, values),
        }


@frozen_record
class Linear:
    """The linearized system: its matrices, or the Floquet analysis of periodic coefficients; the
    coordinates condensed out and the steady motion (Routh) when there are any."""

    matrices: Matrices | None = None
    floquet: Any = None  # analysis.floquet.Floquet
    steady: Any = None  # analysis.SteadyMotion
    condensation: Any = None  # analysis.Condensation
    time_variation: str = "none"  # the coefficients' time dependence: none, steady, forced, periodic

    def sections(self, values: dict) -> dict:
        """``matrices``, ``floquet``, ``steady``, ``condensed``."""
        from vibcalc.render import json as js

        out: dict[str, Any] = {}
        if self.matrices is not None:
            out["matrices"] = self.matrices.to_dict(values)
        if self.floquet is not None:
            out["floquet"] = js.floquet(self.floquet)
        if self.steady is not None:
            out["steady"] = js.steady(self.steady, values)
        if self.condensation is not None:
            out["condensed"] = js.condensed(self.condensation, values)
        return out


@frozen_record
class Modal:
    """The modes (``--modes N``: the N lowest, ``selection`` = (N, all)), the coordinates of their
    shapes, and the characteristic equation when its roots have no closed form."""

    modes: tuple[Any, ...] = ()  # analysis.Mode
    coordinates: tuple[str, ...] = ()
    selection: tuple[int, int] | None = None
    characteristic: Any = None  # det(K − ω²M) = 0, factored
    bounds: tuple[float | None, ...] = ()  # per mode, an ω bound it does not carry (a member's finite elements)

    @property
    def damped(self) -> bool:
        """Whether any mode has a damping ratio."""
        return any(md.zeta is not None or md.zeta_closed_form is not None for md in self.modes)

    def sections(self, unit: str) -> dict:
        """``mode_coordinates``, ``modes``, ``mode_selection``, ``characteristic``."""
        from vibcalc.render import json as js

        out: dict[str, Any] = {}
        if self.modes:
            out["mode_coordinates"] = list(self.coordinates)
            out["modes"] = [js.mode(md, unit) for md in self.modes]
        if self.selection is not None:
            requested, total = self.selection
            out["mode_selection"] = {"requested": requested, "listed": len(self.modes), "total": total}
        if self.characteristic is not None:
            out["characteristic"] = js.expression(self.characteristic)
        return out

    def quiet(self, unit: str) -> list[str]:
        """``-q``: one frequency a line in the unit (|s| of a damped pair), to the digits its bound supports
        where it has one (its own, or the one in ``bounds``: a member's finite-element ω by its convergence
        table), as the modes table; a mode that does not oscillate prints its real eigenvalue s
        signed (:func:`~vibcalc.numeric.digits.quiet_number`: ``+σ`` grows, ``-|s|`` decays); nan without a value."""
        from vibcalc.numeric.digits import quiet_number

        lines = []
        for k, mode in enumerate(self.modes):
            line = quiet_number(mode, unit, self.bounds[k] if k < len(self.bounds) else None)
            if line is None:  # known only in closed form
                unstable = mode.kind == "unstable"  # its real eigenvalue s = +σ, signed as a number's line
                line = ("+" if unstable else "") + quiet_expression(
                    mode.growth_rate_closed_form if unstable else mode.closed_form
                )
            lines.append(line)
        return lines


def quiet_expression(expr: Any) -> str:
    """An expression as one ``-q`` field: plain, without spaces."""
    from vibcalc.render import text as tx

    return tx.plain(expr).replace(" ", "")


@frozen_record
class Findings:
    """What the small-oscillation analysis found, as far as it got (``derive --show-steps`` keeps
    the parts found before a stage refused): equilibria, the linear system, the modes."""

    statics: Statics | None = None
    linear: Linear = Linear()
    modal: Modal = Modal()

    @property
    def equilibrium(self) -> Any:
        """The equilibrium analysed (None before the search)."""
        return None if self.statics is None else self.statics.equilibrium

    @property
    def modes(self) -> tuple[Any, ...]:
        """The modes (analysis.Mode), lowest first."""
        return self.modal.modes

    def sections(self, values: dict, unit: str) -> dict:
        """The JSON keys of the findings."""
        statics = {} if self.statics is None else self.statics.sections(values)
        return {**statics, **self.linear.sections(values), **self.modal.sections(unit)}


def gather(analysis: Analysis, found: dict) -> None:
    """The findings' parts into ``found`` (``statics``, ``linear``, ``modal``), in the order the
    stages run: a stage that refuses leaves the parts before it (see :func:`findings`)."""
    equilibria = tuple(analysis.equilibria)
    found["statics"] = Statics(equilibria, ())
    search = analysis.search
    found["statics"] = Statics(equilibria, tuple(search.deflections), search.deflection_errors, search.excluded)
    modes = tuple(analysis.modes)
    found["modal"] = Modal(modes, ())
    variation = analysis.time_variation.kind
    floquet = analysis.floquet
    if floquet is not None:  # periodic coefficients: no time-free M, C, G, K to show
        found["modal"] = Modal(modes, tuple(analysis.coordinate_names))
        found["linear"] = Linear(floquet=floquet, time_variation=variation)
        return
    linearization = analysis.linearization
    matrices = Matrices(
        tuple(linearization.coordinates),  # u1, u2... on a constraint's tangent space
        linearization.mass_matrix,
        linearization.stiffness_matrix,
        linearization.damping_matrix,
        linearization.gyroscopic_matrix,
    )
    found["linear"] = Linear(matrices, time_variation=variation)
    found["modal"] = Modal(modes, tuple(analysis.coordinate_names))
    condensation = analysis.condensation
    found["linear"] = Linear(matrices, None, None, condensation, variation)
    found["linear"] = Linear(matrices, None, analysis.steady, condensation, variation)
    found["modal"] = modal(analysis)


def modal(analysis: Analysis) -> Modal:
    """The :class:`Modal` part of an analysis: its modes over the coordinates, which of them ``--modes``
    kept, and det(K − ω²M) = 0 when there are no modes to list."""
    modes = tuple(analysis.modes)
    if analysis.floquet is not None:
        return Modal(modes, tuple(analysis.coordinate_names))
    characteristic = None
    if not modes and analysis.has("closed_forms"):
        characteristic = analysis.closed_forms.characteristic
    selection = None
    if analysis.mode_count is not None and modes:
        selection = (analysis.mode_count, analysis.mode_total)
    return Modal(modes, tuple(analysis.coordinate_names), selection, characteristic)


def findings(found: dict) -> Findings:
    """The :class:`Findings` of what :func:`gather` put in ``found``."""
    return Findings(found.get("statics"), found.get("linear", Linear()), found.get("modal", Modal()))


# ---- the JSON object --------------------------------------------------------------------------

ORDER = (
    "schema command file title coordinates generalized_coordinates constraints dof motion_dof velocity_constraints "
    "parameters elements notes "
    "warnings no_motion equilibrium equilibria excluded_equilibria static_deflections matrices floquet response "
    "nonlinear_response steady condensed "
    "mode_coordinates modes mode_selection continuum structure verification sweep simulation backbone cycle "
    "characteristic expectation equations steps"
).split()
"""The keys of the JSON object, in the one order every command writes them."""


MOTION_KEYS = frozenset(
    "equilibrium equilibria excluded_equilibria matrices modes mode_coordinates mode_selection characteristic "
    "equations".split()
)
"""The keys that describe motion: a system that cannot move has none of them (:func:`without_motion`)."""


def without_motion(reduced: Reduced, sections: dict) -> dict:
    """``sections`` as they are for a system that can move; for one whose constraints fix every coordinate,
    without the equilibria, matrices and modes (of nothing) and with ``no_motion``: the equations that hold it
    and why nothing is analysed."""
    if not reduced.fixed:
        return sections
    from vibcalc.render import json as js
    from vibcalc.working.model import no_motion_reason

    kept = {key: value for key, value in sections.items() if key not in MOTION_KEYS}
    return {
        **kept,
        "no_motion": {"fixed": [js.expression(eq) for eq in reduced.fixed], "reason": no_motion_reason(reduced.fixed)},
    }


def json_object(*sections: dict) -> dict:
    """The sections' keys in :data:`ORDER`, wrapped with the ``symbols`` table (render/exact.py)."""
    merged: dict = {}
    for section in sections:
        merged.update(section)
    unknown = set(merged) - set(ORDER)
    assert not unknown, unknown
    return {key: merged[key] for key in ORDER if key in merged}


def step_section(steps: tuple | None) -> dict:
    """``steps`` when the working was asked for (None: it was not)."""
    from vibcalc.render import json as js

    if steps is None:
        return {}
    return {
        "steps": [
            {"stage": st.stage, "title": st.title, "formula": js.formula(st.formula), "explanation": st.explanation}
            for st in steps
        ]
    }
