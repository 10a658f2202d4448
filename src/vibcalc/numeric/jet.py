"""Second-order jets: a function's value, gradient and Hessian at one point, carried through arithmetic.

>>> import numpy as np
>>> x = Jet(2.0, np.array([1.0]), np.zeros((1, 1)))
>>> cube = x.times(x).times(x)
>>> (cube.value, float(cube.gradient[0]), float(cube.hessian[0, 0]))
(8.0, 12.0, 12.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Jet:
    """f, ∇f and ∇²f at a point."""

    value: float
    gradient: np.ndarray
    hessian: np.ndarray

    def __add__(self, other: Jet) -> Jet:
        return Jet(self.value + other.value, self.gradient + other.gradient, self.hessian + other.hessian)

    def __sub__(self, other: Jet) -> Jet:
        return Jet(self.value - other.value, self.gradient - other.gradient, self.hessian - other.hessian)

    def scaled(self, c: float) -> Jet:
        """c f."""
        return Jet(c * self.value, c * self.gradient, c * self.hessian)

    def times(self, other: Jet) -> Jet:
        """f g."""
        a, b = self, other
        outer = np.outer(a.gradient, b.gradient)
        return Jet(
            a.value * b.value,
            a.value * b.gradient + b.value * a.gradient,
            a.value * b.hessian + b.value * a.hessian + outer + outer.T,
        )


def applied(a: Jet, f0: float, f1: float, f2: float) -> Jet:
    """φ(f) from φ, φ′, φ″ at f's value."""
    return Jet(f0, f1 * a.gradient, f1 * a.hessian + f2 * np.outer(a.gradient, a.gradient))


# φ(x), φ′(x), φ″(x) of the functions the jets differentiate, by their names in the problem language
DERIVATIVES: dict[str, Callable[[float], tuple[float, float, float]]] = {
    "sin": lambda x: (math.sin(x), math.cos(x), -math.sin(x)),
    "cos": lambda x: (math.cos(x), -math.sin(x), -math.cos(x)),
    "tan": lambda x: (math.tan(x), 1 / math.cos(x) ** 2, 2 * math.tan(x) / math.cos(x) ** 2),
    "exp": lambda x: (math.exp(x), math.exp(x), math.exp(x)),
    "log": lambda x: (math.log(x), 1 / x, -1 / x**2),
}
