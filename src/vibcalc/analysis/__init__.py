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
from dataclasses import replace
from typing import Any

import sympy as sp

from vibcalc.analysis.equilibrium import Equilibrium, EquilibriumSearch, find_equilibria
from vibcalc.analysis.forms import StaticForms, static_forms
from vibcalc.analysis.linearize import Linearization, linearize
from vibcalc.analysis.modal import SYMBOLIC_DOF_LIMIT, ClosedForms, Mode, closed_forms, modes, stability
from vibcalc.analysis.support import to_numpy
from vibcalc.deadline import Deadline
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

    def _once(self, name: str, compute: Callable[[], Any]) -> Any:
        if name not in self._results:
            self.deadline.check()
            try:
                self._results[name] = compute()
            except VibcalcError as exc:
                self._results[name] = exc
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
        return list(
            self._once(
                "modes",
                lambda: modes(
                    self.linearization,
                    self.closed_forms,
                    self.values,
                    self.problem.fully_numeric,
                    self.problem.source,
                    self.deadline,
                ),
            )
        )

    # ---- what the report reads -----------------------------------------------------------------
    @property
    def equilibria(self) -> list[Equilibrium]:
        """Every equilibrium found (the analysed one's stability from its full eigenvalues, when known)."""
        word = self.dynamic_stability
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
        if not found or any(md.omega is None and md.growth_rate is None for md in found):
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
