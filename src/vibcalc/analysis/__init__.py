"""Analysis: equilibrium, linearization (M, C, G, K) and modes.

Why it is over 400 lines: :class:`Analysis` is the one place that runs the stages in order and remembers
them (equilibria, steady motion by Routh or under velocity constraints, Floquet, condensation, modes).

Reads :class:`~vibcalc.mechanics.Mechanics`; writes no working. Each stage
returns a plain frozen result; the package owns them by concept:

* :mod:`~vibcalc.analysis.forms` — the energies in plain symbols and the
  static equations (:class:`StaticForms`); :mod:`~vibcalc.analysis.support`,
  the helpers every stage shares; :mod:`~vibcalc.analysis.moving_supports`;
* :mod:`~vibcalc.analysis.equilibria` — the search, the stability, the
  choice (:class:`EquilibriumSearch`);
* :mod:`~vibcalc.analysis.linear` — M, C, G and K = K_V + K_Q
  (:class:`Linearization`), and static condensation (:class:`Condensation`);
* :mod:`~vibcalc.analysis.periodic` — coefficients that vary with t (Floquet);
  :mod:`~vibcalc.analysis.steady` — steady motion (Routh; under velocity constraints ``nonholonomic``);
* :mod:`~vibcalc.analysis.modal` — det(K − ω²M) = 0 and its roots
  (:class:`ClosedForms`), the modes (:class:`Mode`), undamped, damped,
  gyroscopic and circulatory (flutter);
* :mod:`~vibcalc.analysis.response` and :mod:`~vibcalc.analysis.sweep` — the
  forced response and parameter sweeps, built on an :class:`Analysis`.

:class:`Analysis` runs them in order, each once, on first use: it only
remembers results (and a stage's refusal), so any order of reading gives the
same results.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.analysis.equilibria.search import Equilibrium, EquilibriumSearch, assembled_search, find_equilibria
from vibcalc.analysis.forms import StaticForms, static_forms
from vibcalc.analysis.gyroscopic_stability import gyroscopic_stability
from vibcalc.analysis.linear.assembled import AssembledSystem, assembled_system
from vibcalc.analysis.linear.condense import Condensation, condense, massless_modes, model_geometry
from vibcalc.analysis.linear.linearize import Linearization, linearize
from vibcalc.analysis.modal.modes import (
    SYMBOLIC_DOF_LIMIT,
    ClosedForms,
    Mode,
    assembled_modes,
    closed_forms,
    in_numbers,
    lowest,
    modes,
    stability,
)
from vibcalc.analysis.multipliers import Floquet
from vibcalc.analysis.periodic import TimeVariation, check_time_free, time_variation, with_floquet_stability
from vibcalc.analysis.support import symbolic_power_of_coordinate, to_numpy
from vibcalc.errors import VibcalcError, codes
from vibcalc.mechanics import Mechanics
from vibcalc.runtime.blas import one_thread as one_blas_thread
from vibcalc.runtime.deadline import Deadline

if TYPE_CHECKING:  # imported where a problem needs them (velocity constraints, 'steady'): not on every run's start
    from vibcalc.analysis.nonholonomic import ConstrainedMotion
    from vibcalc.analysis.steady import SteadyMotion


def __getattr__(name: str) -> Any:
    """``SteadyMotion``, its module imported now (the problems without 'steady' never import it)."""
    if name == "SteadyMotion":
        from vibcalc.analysis.steady import SteadyMotion

        return SteadyMotion
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _steady_constrained_motion(*args: Any) -> Any:  # the stages of velocity constraints and 'steady', imported
    from vibcalc.analysis.numeric_motion import steady_constrained_motion  # where a problem has them

    return steady_constrained_motion(*args)


def _steady_motion(*args: Any) -> Any:
    from vibcalc.analysis.steady import steady_motion

    return steady_motion(*args)


def _cyclic_mode_shape(*args: Any) -> Any:
    from vibcalc.analysis.steady import cyclic_mode_shape

    return cyclic_mode_shape(*args)


__all__ = [
    "Analysis",
    "ClosedForms",
    "Condensation",
    "Equilibrium",
    "EquilibriumSearch",
    "Linearization",
    "Mode",
    "StaticForms",
    "SteadyMotion",
    "closed_forms",
    "find_equilibria",
    "linearize",
    "modes",
    "static_forms",
    "to_numpy",
]


# the most coordinates the general path takes (the most the families could expand to before the assembled path):
# its stages hold n × n sympy matrices
GENERAL_DOF_LIMIT = 10_000

# what each stage does, for the error that says which step was too big for the deadline
STAGE_WORDS = {
    "forms": "the energies in plain symbols (∇V and the Hessian)",
    "search": "the search for the equilibria",
    "linearization": "the linearization (M, C, G, K at the equilibrium)",
    "closed_forms": "the closed forms of ω²",
    "modes": "the modes",
}


class Analysis:
    """The analysis stages of one problem, each run once when first needed.

    >>> from vibcalc.lang.build import load
    >>> a = Analysis(Mechanics(load("coordinates: x\\nparameters: m = 2, k = 8\\nmass m at x\\nspring k stretch x")))
    >>> round(a.modes[0].omega, 12)
    2.0
    """

    def __init__(
        self,
        mechanics: Mechanics,
        about: dict | None = None,
        symbolic: bool | None = None,
        deadline: Deadline | None = None,
        mode_count: int | None = None,  # --modes N and freq -q, fixed here: an analysis is never changed after
        numbers_only: bool = False,
    ):
        one_blas_thread()  # numbers come next: one BLAS thread, whatever the entry point
        self.mech = mechanics
        self.problem = mechanics.problem
        self.deadline: Deadline = deadline or mechanics.deadline
        self.about_override = about  # name -> sympy value, from --about
        dof = mechanics.reduction.degrees_of_freedom
        if symbolic is None:
            symbolic = dof <= SYMBOLIC_DOF_LIMIT or not self.problem.fully_numeric
            # q^n with n a parameter: ∂(q^n)/∂q = n q^n/q is 0/0 at q = 0 until n has its value
            if symbolic and self.problem.fully_numeric and symbolic_power_of_coordinate(mechanics):
                symbolic = False
        self.symbolic = symbolic
        self.assembled = _assembled(mechanics, symbolic)  # a big linear system of masses and springs, or None
        self.values = self.problem.values
        self.mode_count = mode_count  # --modes N: only the N lowest modes
        self.numbers_only = numbers_only  # freq -q: numbers alone (no closed-form roots, stretch, Routhian)
        self._results: dict[str, Any] = _assembled_stages(self.assembled, mechanics, self.deadline)
        self._last_stage: str | None = None

    def _once(self, name: str, compute: Callable[[], Any]) -> Any:
        if name not in self._results:
            if self.deadline.expired:  # the stage before this one used the time up
                last = self._last_stage or name
                raise self.deadline.expiry(STAGE_WORDS.get(last, last))
            try:
                with self.deadline.step(STAGE_WORDS.get(name, name)):  # an expiry inside names it
                    self._results[name] = compute()
            except VibcalcError as exc:
                self._results[name] = exc
            self._last_stage = name
        result = self._results[name]
        if isinstance(result, VibcalcError):
            raise result
        return result

    def has(self, name: str) -> bool:
        """Whether a stage (forms, search, linearization, closed_forms, modes) has run and succeeded."""
        return name in self._results and not isinstance(self._results[name], VibcalcError)

    # ---- the stages, in order ----------------------------------------------------------------
    @property
    def forms(self) -> StaticForms:
        """The energies in plain symbols and the static equations."""
        return self._once("forms", lambda: static_forms(self.mech, self.symbolic, self.deadline))

    @property
    def constrained(self) -> ConstrainedMotion | None:
        """The steady motion under velocity constraints, the dependent speeds eliminated (None without them)."""
        if not self.problem.velocity_constraints:
            return None
        about = {**self.problem.about, **(self.about_override or {})}
        return self._once("constrained", lambda: _steady_constrained_motion(self.mech, about, self.deadline))

    @property
    def steady(self) -> SteadyMotion | None:
        """Routh's steady motion about the 'steady' coordinates (None without them or under velocity constraints)."""
        if not self.problem.steady or self.problem.velocity_constraints:
            return None
        about = {**self.problem.about, **(self.about_override or {})}
        args = (self.forms, self.problem, about, self.problem.source, self.deadline, not self.numbers_only)
        return self._once("steady", lambda: _steady_motion(*args))  # freq -q (numbers_only) forms no Routhian

    @property
    def search(self) -> EquilibriumSearch:
        """Every equilibrium, classified (Floquet where periodic), one chosen (with 'steady': the steady motion)."""
        if (steady := self.steady or self.constrained) is not None:
            return steady.search
        return self._once("search", self._search)

    def _search(self) -> EquilibriumSearch:
        try:
            found = find_equilibria(self.forms, self.mech, self.about_override, self.deadline, not self.numbers_only)
        except VibcalcError as refusal:  # a support moving harmonically: vibrate about its mean position
            from vibcalc.analysis.moving_supports import mean_forms, support_points

            mean = mean_forms(self.forms, self.problem) if "depend on time" in refusal.message else None
            if mean is None:
                raise
            found = find_equilibria(mean, self.mech, self.about_override, self.deadline, not self.numbers_only)
            try:
                kind = time_variation(self.forms, found, self.problem, self.deadline).kind
            except VibcalcError:  # the mean position does not rest either: the reason below is the first one
                kind = "varying"
            if kind != "forced":
                raise VibcalcError(  # the coefficients vary too: the mean position is no equilibrium
                    "the moving support changes the linearized coefficients and moves the rest position "
                    "with time: there is no fixed equilibrium to vibrate about",
                    support_points(self.problem, self.problem.time)[0][0].span,
                    hint="a support moving harmonically is excitation when M, C and K stay constant "
                    "(springs and dampers along its motion)",
                    source=self.problem.source,
                ) from None
        variation = time_variation(self.forms, found, self.problem, self.deadline)
        self._results["time_variation"] = variation
        return with_floquet_stability(found, variation)

    @property
    def time_variation(self) -> TimeVariation:
        """How the linearization depends on t: none, steady, forced, or periodic (with Floquet results)."""
        if (self.steady or self.constrained) is not None:  # steady motion refuses time-dependent systems
            return TimeVariation("none")
        _ = self.search  # the search works it out
        return self._results["time_variation"]

    @property
    def floquet(self) -> Floquet | None:
        """The Floquet analysis at the chosen equilibrium, when the coefficients are periodic."""
        variation = self.time_variation
        if not variation.periodic:
            return None
        return variation.floquet[self.search.equilibria.index(self.search.chosen)]

    @property
    def linearization(self) -> Linearization:
        """M, C, G and K at the chosen equilibrium (with 'steady': Routh's reduced system)."""
        if (steady := self.steady or self.constrained) is not None:
            return steady.linearization
        return self._once("linearization", self._linearize)

    def _linearize(self) -> Linearization:
        if self.floquet is not None:
            raise VibcalcError(
                "the linearized coefficients are periodic in time: there are no time-free M, C, G, K",
                hint="the Floquet multipliers say whether the equilibrium is stable",
                source=self.problem.source,
            )
        chosen = self.search.chosen.values
        lin = linearize(self.forms, chosen, self.search.matrices, self.problem.source, self.deadline, self.values)
        index = self.search.equilibria.index(self.search.chosen)
        check_time_free(lin, self.time_variation, index, self.values, self.problem)
        return lin

    @property
    def condensation(self) -> Condensation | None:
        """The coordinates without inertia condensed out statically (None when M is regular: always in numbers)."""
        if (constrained := self.constrained) is not None and constrained.numeric is not None:
            return None
        return self._once(
            "condensation",
            lambda: condense(
                self.forms,
                self.search.chosen.values,
                self.linearization,
                self.values,
                self.problem.source,
                self.deadline,
                self._geometry,
            ),
        )

    def _geometry(self) -> tuple:
        """Every point's coordinates and every spring's stretch, in the static symbols (for condense)."""
        return model_geometry(self.mech, self.forms)

    @property
    def reduced(self) -> Linearization:
        """The linearization the modes come from: after static condensation, if any."""
        condensation = self.condensation
        return condensation.reduced if condensation is not None else self.linearization

    @property
    def closed_forms(self) -> ClosedForms:
        """ω² in closed form, where det(K − ω²M) = 0 allows (:attr:`numbers_only`: only whether it does)."""
        # an equilibrium known only in numbers has no closed form to build on
        symbolic = self.symbolic and self.search.chosen.how != "numeric"
        fully, values = self.problem.fully_numeric, self.problem.values  # -q: only whether roots exist, in numbers
        roots = lambda: not (self.numbers_only and in_numbers(self.reduced, fully, values))  # noqa: E731
        return self._once("closed_forms", lambda: closed_forms(self.reduced, symbolic, self.deadline, roots()))

    @property
    def modes(self) -> list[Mode]:
        """The modes of vibration about the chosen equilibrium (none when its coefficients are periodic)."""
        if self.floquet is not None:
            return []
        return list(self._once("modes", lambda: _with_massless(self, self._modes())))

    def _modes(self) -> tuple[Mode, ...]:
        if self.assembled is not None:
            return lowest(assembled_modes(self.assembled, self.mode_count), self.mode_count)
        try:
            return modes(
                self.reduced,
                self.closed_forms,
                self.values,
                self.problem.fully_numeric,
                self.problem.source,
                self.deadline,
                self.mode_count,
            )
        except VibcalcError as exc:
            if exc.message.startswith("the mass matrix is singular") and _inertia_elsewhere(self):
                point = ", ".join(f"{q} = {sp.sstr(v)}" for q, v in self.search.chosen.values.items())
                raise VibcalcError(
                    f"a coordinate singularity at the equilibrium ({point}): the mass matrix is singular "
                    "there but not elsewhere (like an angle about a point at zero distance)",
                    hint="describe the motion with other coordinates there (x, y instead of r, θ), "
                    "or study another equilibrium with 'about'",
                    source=self.problem.source,
                ) from None
            raise

    @property
    def mode_total(self) -> int:
        """How many modes the whole list has (with --modes, more than are computed)."""
        reduced, condensation = self.reduced, self.condensation
        massless = len(condensation.massless_directions) if condensation is not None else 0
        # damped, a real root is a mode of its own: count them (the whole list, not the --modes cut)
        whole = self.mode_count is not None and reduced.damped
        rows = len(_whole_modes(self)) if whole else reduced.mass_matrix.shape[0]
        return rows + massless + (1 if self.steady is not None else 0)

    # ---- what the report reads -----------------------------------------------------------------
    @property
    def equilibria(self) -> list[Equilibrium]:
        """Every equilibrium found (the analysed one's stability from its full eigenvalues, when known)."""
        word = self.dynamic_stability
        if word is None and (gyroscopic := gyroscopic_stability(self)) is not None:
            word, condition = gyroscopic
            return [
                replace(eq, stability=word, condition=condition) if eq.chosen else eq for eq in self.search.equilibria
            ]
        return [replace(eq, stability=word) if eq.chosen and word else eq for eq in self.search.equilibria]

    @property
    def equilibrium(self) -> Equilibrium:
        """The equilibrium analysed."""
        return next(eq for eq in self.equilibria if eq.chosen)

    @property
    def dynamic_stability(self) -> str | None:
        """Stable, neutral or unstable from the eigenvalues of M, C, G and K (circulatory part
        included), when the modes are numbers; None otherwise (K alone has decided)."""
        try:
            found = self.modes
        except VibcalcError:
            return None
        # a condensed direction without inertia has no number of its own, and condensation holds it at a
        # minimum of V (it refuses a maximum): the others decide
        vibrating = [md for md in found if md.kind != "massless"]
        if not vibrating or any(md.omega is None and md.growth_rate is None and not md.eigenvalues for md in vibrating):
            return None
        return stability(found)

    @property
    def q(self) -> list:
        """The generalized coordinates as plain symbols."""
        return list(self.forms.q)

    @property
    def coordinate_names(self) -> list[str]:
        """The names of the generalized coordinates (the entries of a mode shape)."""
        return [c.name for c in self.mech.reduction.generalized]

    @property
    def tangent_basis(self) -> sp.Matrix | None:
        """N, a basis of the constraints' tangent space (None without implicit constraints)."""
        return self.linearization.tangent_basis

    @property
    def mass_matrix(self) -> sp.Matrix:
        """M at the equilibrium."""
        return self.linearization.mass_matrix

    @property
    def stiffness_matrix(self) -> sp.Matrix:
        """K = K_V + K_Q at the equilibrium."""
        return self.linearization.stiffness_matrix

    @property
    def damping_matrix(self) -> sp.Matrix:
        """C at the equilibrium."""
        return self.linearization.damping_matrix

    @property
    def gyroscopic_matrix(self) -> sp.Matrix:
        """G at the equilibrium."""
        return self.linearization.gyroscopic_matrix


def _with_massless(analysis: Analysis, found: tuple[Mode, ...]) -> tuple[Mode, ...]:
    """The modes with the condensed massless directions and a steady motion's cyclic mode added."""
    condensation = analysis.condensation
    found = massless_modes(found, condensation, analysis.values) if condensation is not None else found
    if (steady := analysis.steady) is not None:  # the cyclic coordinate moves freely: φ → φ + c
        shape = _cyclic_mode_shape(steady, analysis.coordinate_names)
        zero = sp.Integer(0)
        cyclic = Mode(
            len(found) + 1, "rigid-body", 0.0, zero, zero, shape=shape, initial_state=shape + [0.0] * len(shape)
        )
        found = (*found, cyclic)
    return lowest(found, analysis.mode_count)


def _assembled(mechanics: Mechanics, symbolic: bool) -> AssembledSystem | None:
    """The system's M and K assembled numerically (:mod:`~vibcalc.analysis.linear.assembled`: a rule of the
    system alone), or None for the general path, which refuses more than :data:`GENERAL_DOF_LIMIT` coordinates."""
    system = None if symbolic else assembled_system(mechanics)
    dof = mechanics.reduction.degrees_of_freedom
    if system is None and dof > GENERAL_DOF_LIMIT:
        raise VibcalcError(
            f"this system has {dof} coordinates: the general analysis takes at most {GENERAL_DOF_LIMIT}",
            hint="only a linear system of point masses and springs (M and K assembled numerically) may be larger",
            source=mechanics.problem.source,
            code=codes.TOO_LARGE,
        )
    return system


def _assembled_stages(system: AssembledSystem | None, mechanics: Mechanics, deadline: Deadline) -> dict[str, Any]:
    """The stages an assembled system's analysis knows at once, under the names :class:`Analysis` keeps them:
    the search (q = 0), no time variation, M and K (C = G = 0), no condensation (every coordinate has its mass)."""
    if system is None:
        return {}
    search = assembled_search(system, mechanics, deadline)
    at = search.matrices
    zero = at.circulatory
    linearization = Linearization(system.names, at.mass, zero, zero, at.stiffness, at.stiffness, zero, None, False)
    return {
        "search": search,
        "time_variation": TimeVariation("none"),
        "linearization": linearization,
        "condensation": None,
    }


def _inertia_elsewhere(analysis: Analysis) -> bool:
    """Whether M is regular at a generic point (so its singularity at the equilibrium is the coordinates')."""
    import numpy as np

    from vibcalc.analysis.linear.linearize import mass_matrix_at

    point = {q: sp.Float(0.6180339887 + 0.1 * i) for i, q in enumerate(analysis.forms.q)}
    try:
        M = to_numpy(mass_matrix_at(analysis.forms, point, analysis.deadline), analysis.values)
        return bool(M.size) and float(np.min(np.linalg.eigvalsh((M + M.T) / 2))) > 1e-9 * max(1.0, np.abs(M).max())
    except (TypeError, ValueError, np.linalg.LinAlgError):
        return False


def _whole_modes(analysis: Analysis) -> tuple:
    """Every mode of the analysed state, uncut by --modes."""
    problem = analysis.problem
    return tuple(
        modes(
            analysis.reduced,
            analysis.closed_forms,
            analysis.values,
            problem.fully_numeric,
            problem.source,
            analysis.deadline,
        )
    )
