"""Analysis: equilibrium, linearization (M, C, G, K) and modes.

Reads :class:`~vibcalc.mechanics.Mechanics`; writes no working. Each stage
is a module with one job and returns a plain frozen result:

* :mod:`~vibcalc.analysis.forms` — the energies in plain symbols and the
  static equations (:class:`StaticForms`);
* :mod:`~vibcalc.analysis.equilibrium` — the search, the stability, the
  choice (:class:`EquilibriumSearch`);
* :mod:`~vibcalc.analysis.linearize` — M, C, G and K = K_V + K_Q
  (:class:`Linearization`);
* :mod:`~vibcalc.analysis.modal` — closed forms, undamped, damped and
  state-space modes (:class:`ClosedForms`, :class:`Mode`).

:class:`Analysis` runs them in order, each once, on first use: it only
remembers results (and a stage's refusal), so any order of reading gives the
same results.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import sympy as sp

from vibcalc.analysis.equilibrium import Equilibrium, EquilibriumSearch, find_equilibria
from vibcalc.analysis.forms import StaticForms, static_forms
from vibcalc.analysis.linearize import Linearization, linearize
from vibcalc.analysis.modal import SYMBOLIC_DOF_LIMIT, ClosedForms, Mode, closed_forms, modes
from vibcalc.analysis.support import to_numpy
from vibcalc.deadline import Deadline, DeadlineExpired
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics

_to_numpy = to_numpy  # the name tests/test_properties.py imports

__all__ = [
    "Analysis",
    "ClosedForms",
    "Equilibrium",
    "EquilibriumSearch",
    "Linearization",
    "Mode",
    "StaticForms",
    "closed_forms",
    "find_equilibria",
    "linearize",
    "modes",
    "static_forms",
    "to_numpy",
]


# what each stage does, for the error that says which step was too big for the deadline
STAGE_WORDS = {
    "forms": "the energies in plain symbols (∇V and the Hessian)",
    "search": "the search for the equilibria",
    "linearization": "the linearization (M, C, G, K at the equilibrium)",
    "closed_forms": "the closed forms of ω²",
    "modes": "the modes",
}


def _in_step(exc: DeadlineExpired, name: str) -> DeadlineExpired:
    """The same expiry, saying which stage it happened in (once: the innermost stage names it)."""
    if getattr(exc, "step", None):
        return exc
    named = DeadlineExpired(f"{exc}: {STAGE_WORDS.get(name, name)} did not finish in time")
    named.step = name  # type: ignore[attr-defined]
    return named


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
    ):
        self.mech = mechanics
        self.problem = mechanics.problem
        self.deadline = deadline or mechanics.deadline
        self.about_override = about  # name -> sympy value, from --about
        dof = mechanics.reduction.degrees_of_freedom
        if symbolic is None:
            symbolic = dof <= SYMBOLIC_DOF_LIMIT or not self.problem.fully_numeric
        self.symbolic = symbolic
        self.values = self.problem.values
        self._results: dict[str, Any] = {}
        self._last_stage: str | None = None

    def _once(self, name: str, compute: Callable[[], Any]) -> Any:
        if name not in self._results:
            try:
                self.deadline.check()
            except DeadlineExpired as exc:  # the stages before this one used the time up
                raise _in_step(exc, self._last_stage or name) from None
            try:
                self._results[name] = compute()
            except VibcalcError as exc:
                self._results[name] = exc
            except DeadlineExpired as exc:
                raise _in_step(exc, name) from None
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
    def search(self) -> EquilibriumSearch:
        """Every equilibrium, classified, one chosen."""
        return self._once("search", lambda: find_equilibria(self.forms, self.mech, self.about_override, self.deadline))

    @property
    def linearization(self) -> Linearization:
        """M, C, G and K at the chosen equilibrium."""
        return self._once(
            "linearization",
            lambda: linearize(
                self.forms, self.search.chosen.values, self.search.matrices, self.problem.source, self.deadline
            ),
        )

    @property
    def closed_forms(self) -> ClosedForms:
        """ω² in closed form, where det(K − ω²M) = 0 allows."""
        return self._once("closed_forms", lambda: closed_forms(self.linearization, self.symbolic, self.deadline))

    @property
    def modes(self) -> list[Mode]:
        """The modes of vibration about the chosen equilibrium."""
        return list(self._once("modes", self._modes))

    def _modes(self) -> tuple[Mode, ...]:
        try:
            return modes(
                self.linearization,
                self.closed_forms,
                self.values,
                self.problem.fully_numeric,
                self.problem.source,
                self.deadline,
            )
        except VibcalcError as exc:
            if exc.message.startswith("the mass matrix is singular") and self._inertia_elsewhere():
                point = ", ".join(f"{q} = {sp.sstr(v)}" for q, v in self.search.chosen.values.items())
                raise VibcalcError(
                    f"the coordinates are singular at the equilibrium ({point}): the mass matrix is singular "
                    "there but not elsewhere (like an angle about a point at zero distance)",
                    hint="describe the motion with other coordinates there (x, y instead of r, θ), "
                    "or study another equilibrium with 'about'",
                    source=self.problem.source,
                ) from None
            raise

    def _inertia_elsewhere(self) -> bool:
        """Whether M is regular at a generic point (so its singularity at the equilibrium is the coordinates')."""
        import numpy as np

        from vibcalc.analysis.linearize import mass_matrix_at

        point = {q: sp.Float(0.6180339887 + 0.1 * i) for i, q in enumerate(self.forms.q)}
        try:
            M = to_numpy(mass_matrix_at(self.forms, point, self.deadline), self.values)
            return bool(M.size) and float(np.min(np.linalg.eigvalsh((M + M.T) / 2))) > 1e-9 * max(1.0, np.abs(M).max())
        except (TypeError, ValueError, np.linalg.LinAlgError):
            return False

    # ---- what the report reads -----------------------------------------------------------------
    @property
    def equilibria(self) -> list[Equilibrium]:
        """Every equilibrium found."""
        return list(self.search.equilibria)

    @property
    def equilibrium(self) -> Equilibrium:
        """The equilibrium analysed."""
        return self.search.chosen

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
