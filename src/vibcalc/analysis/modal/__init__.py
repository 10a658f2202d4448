"""Modes: natural frequencies, damping and shapes of the linear system.

* :mod:`~vibcalc.analysis.modal.modes` — the modes (:class:`~vibcalc.analysis.modal.modes.Mode`), their order and
  the stability they give;
* :mod:`~vibcalc.analysis.modal.closed_forms` — det(K − ω²M) = 0 and its roots in closed form;
* :mod:`~vibcalc.analysis.modal.ordering` — the order of symbolic roots ω²;
* :mod:`~vibcalc.numeric.eigen` — the numeric symmetric eigenproblems (dense and banded);
* :mod:`~vibcalc.numeric.mode_numbers` — one mode's numbers from a numeric eigenproblem;
* :mod:`~vibcalc.analysis.modal.state_space` — damped, gyroscopic and circulatory systems (flutter, divergence).
"""
