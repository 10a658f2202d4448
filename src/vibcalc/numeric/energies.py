"""M(q) and V's gradient and Hessian of a :class:`~vibcalc.numeric.reader.NumericProblem`, by jets, without sympy.

T = ½ q̇ᵀ M(q) q̇ with M = Σ m JᵀJ (J the Jacobian of each mass's position: first derivatives only);
V = Σ m g h + Σ ½ k s² (h the height, up being +y in the plane and +z in space; s a spring's stretch),
differentiated twice by forward second-order jets over the n coordinates.

>>> from vibcalc.errors import Source
>>> from vibcalc.lang.syntax import parse
>>> from vibcalc.numeric.reader import read
>>> text = "coordinates: x\\nmass 2 at x\\nspring 8 stretch x"
>>> M, gradient, K = at(read(parse(Source("s", text))), [0.0])
>>> (float(M[0, 0]), float(K[0, 0]))
(2.0, 8.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from vibcalc.numeric.jet import DERIVATIVES, Jet, applied
from vibcalc.numeric.reader import Expr, NumericProblem, OutsideSubset


class _Point:
    """Jets of the graph's nodes at q, each shared node once (memo by identity: the graph's tuples live
    as long as the problem)."""

    def __init__(self, q: Sequence[float]):
        self.n = len(q)
        self.q = [float(x) for x in q]
        self.eye = np.eye(self.n)
        self.zero_h = np.zeros((self.n, self.n))
        self.memo: dict[int, Jet] = {}

    def jet(self, e: Expr) -> Jet:
        key = id(e)
        found = self.memo.get(key)
        if found is None:
            found = self.memo[key] = self._evaluate(e)
        return found

    def _evaluate(self, e: Expr) -> Jet:
        kind = e[0]
        if kind == "c":
            return Jet(float(e[1]), np.zeros(self.n), self.zero_h)
        if kind == "q":
            return Jet(self.q[e[1]], self.eye[e[1]], self.zero_h)
        if kind == "+":
            return self.jet(e[1]) + self.jet(e[2])
        if kind == "*":
            a, b = e[1], e[2]
            if a[0] == "c":
                return self.jet(b).scaled(float(a[1]))
            if b[0] == "c":
                return self.jet(a).scaled(float(b[1]))
            return self.jet(a).times(self.jet(b))
        if kind == "^":
            base, p = self.jet(e[1]), e[2]
            a = base.value
            if p == 2:
                return applied(base, a * a, 2 * a, 2.0)
            if a == 0 and p < 2 and p != 1:
                raise OutsideSubset("a power with no derivative where its base is 0")
            if a < 0 and p != int(p):
                raise OutsideSubset("a power that is not real there")
            return applied(base, a**p, p * a ** (p - 1), p * (p - 1) * a ** (p - 2))
        inner = self.jet(e[2])
        try:
            return applied(inner, *DERIVATIVES[e[1]](inner.value))
        except (ValueError, ZeroDivisionError):
            raise OutsideSubset(f"{e[1]} has no value there") from None


def at(problem: NumericProblem, q: Sequence[float]) -> tuple[Any, Any, Any]:
    """M(q), ∇V(q) and ∇²V(q) as numpy arrays (n × n, n, n × n)."""
    point = _Point(q)
    n = point.n
    M = np.zeros((n, n))
    V = Jet(0.0, np.zeros(n), np.zeros((n, n)))
    g = problem.gravity
    for mass, position, is_vector in problem.masses:
        components = position if is_vector else (position,)
        for c in components:
            J = point.jet(c).gradient
            M += mass * np.outer(J, J)
        if g is not None and is_vector and position:
            up = position[1] if len(position) == 2 else position[2]
            V = V + point.jet(up).scaled(mass * g)
    for k, stretch in problem.springs:
        V = V + _half_square(point.jet(stretch), k)
    return M, V.gradient, V.hessian


def _half_square(s: Jet, k: float) -> Jet:
    """½ k s²."""
    return applied(s, 0.5 * k * s.value * s.value, k * s.value, k)
