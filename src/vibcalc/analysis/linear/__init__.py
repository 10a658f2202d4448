"""The linear system about an equilibrium: M q̈ + (C + G) q̇ + K q = 0.

* :mod:`~vibcalc.analysis.linear.linearize` — M, C, G and K = K_V + K_Q
  (:class:`~vibcalc.analysis.linear.linearize.Linearization`);
* :mod:`~vibcalc.analysis.linear.condense` — static condensation of the coordinates without inertia
  (:class:`~vibcalc.analysis.linear.condense.Condensation`).
"""
