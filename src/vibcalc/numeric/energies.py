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


def _children(e: Expr) -> tuple:
    kind = e[0]
    if kind in ("+", "*"):
        return (e[1], e[2])
    if kind == "^":
        return (e[1],)
    if kind == "f":
        return (e[2],)
    return ()


class _Point:
    """Jets of the graph's nodes at q, each shared node once, kept only until its last use: ``roots`` are
    every node asked for (once per time it is asked), so a chain's link k is dropped once link k + 1 and
    its mass have used it (a 160-link pendulum held every link's n × n Hessian, 194 MB). Nodes are
    evaluated without recursion (a chain of 320 links is thousands of nodes deep)."""

    def __init__(self, q: Sequence[float], roots: Sequence[Expr]):
        self.n = len(q)
        self.q = [float(x) for x in q]
        self.eye = np.eye(self.n)
        self.zero_h = np.zeros((self.n, self.n))
        self.memo: dict[int, Jet] = {}
        self.uses: dict[int, int] = {}
        seen: set[int] = set()
        stack = list(roots)
        for root in roots:
            self.uses[id(root)] = self.uses.get(id(root), 0) + 1
        while stack:
            node = stack.pop()
            if id(node) in seen:
                continue
            seen.add(id(node))
            for child in _children(node):
                self.uses[id(child)] = self.uses.get(id(child), 0) + 1
                stack.append(child)

    def jet(self, e: Expr) -> Jet:
        """The jet of ``e``, one of the roots."""
        if id(e) not in self.memo:
            stack: list[tuple[Expr, bool]] = [(e, False)]
            while stack:
                node, ready = stack.pop()
                key = id(node)
                if key in self.memo:
                    continue
                if ready:
                    self.memo[key] = self._evaluate(node)
                    continue
                stack.append((node, True))
                stack.extend((child, False) for child in _children(node) if id(child) not in self.memo)
        return self._take(e)

    def _take(self, e: Expr) -> Jet:
        key = id(e)
        found = self.memo[key]
        self.uses[key] -= 1
        if self.uses[key] <= 0:
            del self.memo[key]
        return found

    def _evaluate(self, e: Expr) -> Jet:
        kind = e[0]
        if kind == "c":
            return Jet(float(e[1]), np.zeros(self.n), self.zero_h)
        if kind == "q":
            return Jet(self.q[e[1]], self.eye[e[1]], self.zero_h)
        if kind == "+":
            return self._take(e[1]) + self._take(e[2])
        if kind == "*":
            a, b = self._take(e[1]), self._take(e[2])
            if e[1][0] == "c":
                return b.scaled(a.value)
            if e[2][0] == "c":
                return a.scaled(b.value)
            return a.times(b)
        if kind == "^":
            base, p = self._take(e[1]), float(e[2])
            x = base.value
            if p == 2:
                return applied(base, x * x, 2 * x, 2.0)
            if x == 0 and p < 2 and p != 1:
                raise OutsideSubset("a power with no derivative where its base is 0")
            if x < 0 and p != int(p):
                raise OutsideSubset("a power that is not real there")
            return applied(base, x**p, p * x ** (p - 1), p * (p - 1) * x ** (p - 2))
        inner = self._take(e[2])
        try:
            return applied(inner, *DERIVATIVES[e[1]](inner.value))
        except (ValueError, ZeroDivisionError):
            raise OutsideSubset(f"{e[1]} has no value there") from None


def at(problem: NumericProblem, q: Sequence[float]) -> tuple[Any, Any, Any]:
    """M(q), ∇V(q) and ∇²V(q) as numpy arrays (n × n, n, n × n); rotors, constraints and gravity along a
    name are not read here (:class:`OutsideSubset`)."""
    if problem.rotors or problem.constraints or problem.gravity_along is not None:
        raise OutsideSubset("rotors, constraints and gravity along a name are the linear rule's alone")
    g = problem.gravity
    placed = [(mass, position if is_vector else (position,), is_vector) for mass, position, is_vector in problem.masses]
    roots = [c for _, components, _ in placed for c in components] + [stretch for _, stretch in problem.springs]
    point = _Point(q, roots)
    n = point.n
    M = np.zeros((n, n))
    V = Jet(0.0, np.zeros(n), np.zeros((n, n)))
    for mass, components, is_vector in placed:
        jets = [point.jet(c) for c in components]
        for jet in jets:
            M += mass * np.outer(jet.gradient, jet.gradient)
        if g is not None and is_vector and jets:
            up = jets[1] if len(jets) == 2 else jets[2]
            V = V + up.scaled(mass * g)
    for k, stretch in problem.springs:
        V = V + _half_square(point.jet(stretch), k)
    return M, V.gradient, V.hessian


def _half_square(s: Jet, k: float) -> Jet:
    """½ k s²."""
    return applied(s, 0.5 * k * s.value * s.value, k * s.value, k)
