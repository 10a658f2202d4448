"""Second-order jets: an expression's value, gradient and Hessian at one point, by forward differentiation
of its sympy tree with numbers (no symbolic derivative, no simplification).

A :class:`Jet` is (f, ∇f, ∇²f) at a point in the variables x = (q, q̇); a sympy expression of the
coordinates q(t), their rates q̇(t) and parameters with values is evaluated node by node with the chain
rule (sums, products, powers, sin, cos, tan, exp, log), each shared subexpression once. What a numeric
linearization needs (∂²L/∂q̇², ∂²L/∂q∂q̇, ∂²L/∂q², a constraint row's A(q) and ∂A/∂q) are entries of
the jets of L and of the rows, exact to rounding.

>>> import sympy as sp
>>> x = sp.Function("x")(sp.Symbol("t"))
>>> jet = JetPoint([x], [2.0], [0.0], {}).jet(x**3)
>>> (jet.value, float(jet.gradient[0]), float(jet.hessian[0, 0]))
(8.0, 12.0, 12.0)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import sympy as sp

from vibcalc.numeric.jet import DERIVATIVES, Jet, applied


class NotNumeric(ValueError):
    """An expression the jets cannot evaluate: what it holds (a parameter without a value, the time, a
    function vibcalc does not differentiate numerically)."""


_FUNCTIONS: dict[Any, Callable[[float], tuple[float, float, float]]] = {
    getattr(sp, name): derivatives for name, derivatives in DERIVATIVES.items()
}


class JetPoint:
    """The point q = ``q0``, q̇ = ``rates`` (``coordinates``: the q(t), in order) and the parameters'
    ``values``; :meth:`jet` evaluates an expression's jet there (2n variables: q, then q̇)."""

    def __init__(self, coordinates: Sequence[Any], q0: Sequence[float], rates: Sequence[float], values: dict):
        n = len(coordinates)
        self.size = 2 * n
        self._values = values
        self._time = coordinates[0].args[0] if coordinates and coordinates[0].args else None
        self._memo: dict[Any, Jet] = {}
        eye = np.eye(2 * n)
        zero = np.zeros((2 * n, 2 * n))
        for j, q in enumerate(coordinates):
            self._memo[q] = Jet(float(q0[j]), eye[j], zero)
            t = q.args[0] if q.args else None
            if t is not None:
                self._memo[sp.Derivative(q, t)] = Jet(float(rates[j]), eye[n + j], zero)
        self._constants: dict[Any, float] = {}

    def constant(self, c: float) -> Jet:
        """The jet of a number."""
        return Jet(float(c), np.zeros(self.size), np.zeros((self.size, self.size)))

    def jet(self, expr: Any) -> Jet:
        """The jet of ``expr`` at this point; :class:`NotNumeric` where it holds what has no number."""
        found = self._memo.get(expr)
        if found is None:
            found = self._evaluate(expr)
            self._memo[expr] = found
        return found

    def _number(self, expr: Any) -> float | None:
        """``expr``'s value when it holds no coordinate (None otherwise)."""
        if isinstance(expr, (int, float)):
            return float(expr)
        if expr in self._constants:
            return self._constants[expr]
        if isinstance(expr, sp.Number) or isinstance(expr, sp.NumberSymbol):
            value = float(expr)
        elif isinstance(expr, sp.Symbol):
            if expr == self._time:
                raise NotNumeric("the time t appears (a steady motion's equations do not hold it)")
            given = self._values.get(expr)
            if given is None:
                raise NotNumeric(f"the parameter {expr} has no value")
            try:
                value = float(sp.N(given))
            except TypeError:
                raise NotNumeric(f"the parameter {expr} has no numeric value") from None
        else:
            return None
        self._constants[expr] = value
        return value

    def _evaluate(self, expr: Any) -> Jet:
        number = self._number(expr)
        if number is not None:
            return self.constant(number)
        if isinstance(expr, sp.Add):
            total = self.jet(expr.args[0])
            for arg in expr.args[1:]:
                total = total + self.jet(arg)
            return total
        if isinstance(expr, sp.Mul):
            product = self.jet(expr.args[0])
            for arg in expr.args[1:]:
                factor = self.jet(arg)
                product = product.times(factor)
            return product
        if isinstance(expr, sp.Pow):
            base, exponent = self.jet(expr.args[0]), self._number(expr.args[1])
            if exponent is None:  # a power of a coordinate's expression: exp(b log a)
                return self.jet(sp.exp(expr.args[1] * sp.log(expr.args[0])))
            a = base.value
            if exponent == 2:
                return applied(base, a * a, 2 * a, 2.0)
            if a == 0 and exponent < 2 and exponent != 1:
                raise NotNumeric(f"{sp.sstr(expr)} has no derivative where its base is 0")
            if a < 0 and exponent != int(exponent):
                raise NotNumeric(f"{sp.sstr(expr)} is not real there")
            p = exponent
            return applied(base, a**p, p * a ** (p - 1), p * (p - 1) * a ** (p - 2))
        for function, derivatives in _FUNCTIONS.items():
            if isinstance(expr, function):
                inner = self.jet(expr.args[0])
                try:
                    return applied(inner, *derivatives(inner.value))
                except (ValueError, ZeroDivisionError):
                    raise NotNumeric(f"{sp.sstr(expr)} has no value there") from None
        if isinstance(expr, sp.Derivative):
            raise NotNumeric(f"{sp.sstr(expr)}: only first derivatives of the coordinates are evaluated")
        raise NotNumeric(f"{sp.sstr(expr)} is not differentiated numerically by vibcalc")
