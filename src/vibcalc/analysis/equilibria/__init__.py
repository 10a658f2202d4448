"""Equilibria: where the system can rest, and whether it stays there.

Owns the static problem and its search, from the static equations of :mod:`~vibcalc.analysis.forms`:

* :mod:`~vibcalc.analysis.equilibria.problem` — the results (:class:`~vibcalc.analysis.equilibria.problem.Equilibrium`),
  the search's context and the checks every search shares;
* :mod:`~vibcalc.analysis.equilibria.newton` — the equilibria in numbers (multi-start Newton with deflation);
* :mod:`~vibcalc.analysis.equilibria.closed` — the equilibria in closed form (linear statics, ``solve``);
* :mod:`~vibcalc.analysis.equilibria.classify` — the stability of each one;
* :mod:`~vibcalc.analysis.equilibria.search` — the search itself and the one analysed
  (:func:`~vibcalc.analysis.equilibria.search.find_equilibria`).
"""
