"""Independent reference answers for the systems of issue 8.

Nothing here imports vibcalc: every answer is built from first principles
(hand-built matrices, textbook closed forms, sympy.physics.mechanics, scipy
simulations), so a test that compares vibcalc with these can fail.
"""
