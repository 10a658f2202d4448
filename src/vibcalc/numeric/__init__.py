"""The numeric route's pieces: a problem read straight from its parse tree into numbers, without sympy.

:mod:`~vibcalc.numeric.jet` holds the second-order jets, :mod:`~vibcalc.numeric.reader` reads the declared
subset of the language into a graph of numeric expressions, :mod:`~vibcalc.numeric.energies` gives M(q)
and V's gradient and Hessian there; :mod:`~vibcalc.numeric.freq` answers ``freq -q`` with them where its rule
allows (:mod:`~vibcalc.numeric.multistart` the equilibria, :mod:`~vibcalc.numeric.exact` M and K exactly,
:mod:`~vibcalc.numeric.linear` the rule and the matrices of linear lumped problems,
:mod:`~vibcalc.numeric.eigen` the eigenproblem, :mod:`~vibcalc.numeric.digits` the digits printed), none of
them importing sympy (docs/performance.md, "The numeric route": what is dispatched and what is left).
"""
