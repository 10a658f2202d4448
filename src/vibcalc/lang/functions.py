"""The functions a problem file may call: a whitelist of sympy constructors.

Nothing outside these tables can be reached from problem text.
"""

from __future__ import annotations

import sympy as sp


def _inertia(factor):
    return lambda mass, radius: factor * mass * radius**2


SCALAR_FUNCTIONS = {
    "sqrt": sp.sqrt,
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "asin": sp.asin,
    "acos": sp.acos,
    "atan": sp.atan,
    "sinh": sp.sinh,
    "cosh": sp.cosh,
    "tanh": sp.tanh,
    "exp": sp.exp,
    "log": sp.log,
    "abs": sp.Abs,
}
TWO_ARGUMENT_FUNCTIONS = {
    "atan2": sp.atan2,
    # inertias from the tables: (mass, length or radius)
    "rod": _inertia(sp.Rational(1, 12)),
    "rod_end": _inertia(sp.Rational(1, 3)),
    "disc": _inertia(sp.Rational(1, 2)),
    "cylinder": _inertia(sp.Rational(1, 2)),
    "ring": _inertia(sp.Integer(1)),
    "sphere": _inertia(sp.Rational(2, 5)),
    "shell": _inertia(sp.Rational(2, 3)),
}
GEOMETRY_FUNCTIONS = {"dist": 2, "norm": 1, "dot": 2}
ALL_FUNCTIONS = set(SCALAR_FUNCTIONS) | set(TWO_ARGUMENT_FUNCTIONS) | set(GEOMETRY_FUNCTIONS)
AXES = {"x": 0, "y": 1, "z": 2}
