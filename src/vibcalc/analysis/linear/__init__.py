"""The linear system about an equilibrium: M q̈ + (C + G) q̇ + K q = 0.

* :mod:`~vibcalc.analysis.linear.linearize` — M, C, G and K = K_V + K_Q
  (:class:`~vibcalc.analysis.linear.linearize.Linearization`);
* :mod:`~vibcalc.analysis.linear.condense` — static condensation of the coordinates without inertia
  (:class:`~vibcalc.analysis.linear.condense.Condensation`);
* :mod:`~vibcalc.analysis.linear.assembled` — M and K of a big linear system of masses and springs, assembled
  numerically and sparse (:class:`~vibcalc.analysis.linear.assembled.AssembledSystem`);
* :mod:`~vibcalc.analysis.linear.lu` — the exact linear solve.
"""
