"""The numeric route's pieces: a problem read straight from its parse tree into numbers, without sympy.

:mod:`~vibcalc.numeric.jet` holds the second-order jets, :mod:`~vibcalc.numeric.reader` reads the declared
subset of the language into a graph of numeric expressions, :mod:`~vibcalc.numeric.energies` gives M(q)
and V's gradient and Hessian there. No command dispatches to it yet (docs/performance.md, "The numeric
route": what is built and what is left).
"""
