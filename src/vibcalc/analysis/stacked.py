"""Expressions evaluated for a stack of states at once, a few numpy calls per kind of operation.

A simulation's right-hand side is hundreds of small expressions (a 10-link pendulum's M(q) and
f(q, q̇): 45 cosines, 45 sines, 180 products). Generated as Python code (``lambdify``), each node is one
numpy call on a short row, and a call's fixed cost is the whole cost: 560 calls, 0.34 ms per
evaluation. :func:`stacked_program` shares each distinct subexpression once (the expressions' own
structure, as sympy hashes it), orders the nodes by their depth, and evaluates every node of the same
depth and kind in one call on a block of rows: all the cosines at once, all the products by one
``multiply.reduceat``. The arithmetic is the same IEEE operations on the same numbers (a sum's terms
added in the expression's order, x**2 as x*x, x**-1 as 1/x, x**(1/2) as sqrt), so the values agree with
lambdify's to round-off. What it cannot write (a Piecewise, a complex number, a function outside
:data:`_FUNCTIONS`) gives None, and the caller keeps lambdify, as it does where the program does not pay
(:attr:`StackedProgram.pays`: few nodes of each kind).

>>> import numpy as np, sympy as sp
>>> x, y = sp.symbols("x y")
>>> program = stacked_program([x, y], [x * sp.cos(y) + 1, sp.cos(y) ** 2])
>>> program([np.array([1.0, 2.0]), np.array([0.0, 0.0])], 2).tolist()
[[2.0, 3.0], [1.0, 1.0]]
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Sequence
from typing import Any

import sympy as sp

# sympy's function -> the numpy function of the same name (one argument each, real in, real out)
_FUNCTIONS = {
    sp.sin: "sin",
    sp.cos: "cos",
    sp.tan: "tan",
    sp.exp: "exp",
    sp.log: "log",
    sp.sinh: "sinh",
    sp.cosh: "cosh",
    sp.tanh: "tanh",
    sp.asin: "arcsin",
    sp.acos: "arccos",
    sp.atan: "arctan",
    sp.Abs: "abs",
    sp.sign: "sign",
}


class _Unwritable(Exception):
    """A node the program has no numpy operation for."""


class StackedProgram:
    """The expressions as numpy operations on a table of rows: one row a node, one column a state."""

    def __init__(self, size: int, inputs: list[int], constants: dict[int, float], steps: list, outputs: list[int]):
        import numpy as np

        self.size, self.inputs, self.outputs = size, inputs, np.array(outputs, dtype=int)
        self.constant_rows = np.array(list(constants), dtype=int)
        self.constant_values = np.array(list(constants.values()), dtype=float)[:, None]
        self.steps: list[Callable[[Any], None]] = steps
        self.operations = size - len(inputs) - len(constants)

    @property
    def pays(self) -> bool:
        """Whether it takes fewer numpy calls than lambdify's code, one a node: a step is about three calls (its
        operands gathered, the operation, the result stored) and the table a few more, so a small system (a
        double pendulum: 14 nodes in 9 steps) is cheaper as lambdify's code. A rule on the expressions alone."""
        return self.operations >= 4 * len(self.steps) + 16

    def __call__(self, values: Any, count: int) -> Any:
        """The outputs, shape (outputs, count), for the inputs' ``values``: one row an input, in the order
        of the symbols (an array of shape (inputs, count), or a sequence of numbers or rows of ``count``)."""
        import numpy as np

        table = np.empty((self.size, count))
        table[self.constant_rows] = self.constant_values
        if isinstance(values, np.ndarray):
            table[: len(self.inputs)] = values  # the inputs are the table's first rows
        else:
            for row, value in zip(self.inputs, values):
                table[row] = value
        for step in self.steps:
            step(table)
        return table[self.outputs]


def stacked_program(symbols: Sequence[sp.Symbol], expressions: Sequence[Any]) -> StackedProgram | None:
    """The ``expressions`` of ``symbols`` as a :class:`StackedProgram`, or None when a node cannot be
    written with numpy's real functions (the caller then evaluates them another way)."""
    try:
        return _Builder(symbols).program(expressions)
    except (_Unwritable, RecursionError, TypeError, ValueError, OverflowError):
        return None


class _Builder:
    """Numbers the distinct nodes, records each one's operation and depth, then groups them."""

    def __init__(self, symbols: Sequence[sp.Symbol]):
        self.row: dict[Any, int] = {}
        self.depth: list[int] = []
        self.node: list[tuple] = []  # (kind, detail, operand rows) of each row
        self.constants: dict[int, float] = {}
        self.constant_row: dict[float, int] = {}
        self.inputs = [self._new(s, ("input", None, ()), 0) for s in symbols]

    def _new(self, expr: Any, node: tuple, depth: int) -> int:
        row = len(self.node)
        self.row[expr] = row
        self.node.append(node)
        self.depth.append(depth)
        return row

    def _constant(self, value: float) -> int:
        if value not in self.constant_row:
            row = len(self.node)
            self.node.append(("constant", None, ()))
            self.depth.append(0)
            self.constants[row], self.constant_row[value] = value, row
        return self.constant_row[value]

    def visit(self, expr: Any) -> int:
        if expr in self.row:
            return self.row[expr]
        if isinstance(expr, sp.Symbol):
            raise _Unwritable(expr)  # not one of the inputs
        if expr.is_Number or isinstance(expr, sp.NumberSymbol):
            if not expr.is_real or not expr.is_finite:
                raise _Unwritable(expr)
            row = self._constant(float(expr))
            self.row[expr] = row
            return row
        if isinstance(expr, sp.Add | sp.Mul):
            kind = "add" if isinstance(expr, sp.Add) else "multiply"
            operands = tuple(self.visit(a) for a in expr.args)
            return self._new(expr, (kind, None, operands), 1 + max(self.depth[r] for r in operands))
        if isinstance(expr, sp.Pow):
            base = self.visit(expr.base)
            exponent = expr.exp
            if exponent.is_Number and exponent.is_real and exponent.is_finite:
                special = {2: "square", -1: "reciprocal", sp.S.Half: "sqrt"}.get(exponent)
                node = (special, None, (base,)) if special else ("power", float(exponent), (base,))
                return self._new(expr, node, 1 + self.depth[base])
            power = self.visit(exponent)
            return self._new(expr, ("power of", None, (base, power)), 1 + max(self.depth[base], self.depth[power]))
        if isinstance(expr, sp.atan2):
            operands = tuple(self.visit(a) for a in expr.args)
            return self._new(expr, ("arctan2", None, operands), 1 + max(self.depth[r] for r in operands))
        name = _FUNCTIONS.get(type(expr))
        if name is None or len(expr.args) != 1:
            raise _Unwritable(expr)
        argument = self.visit(expr.args[0])
        return self._new(expr, (name, None, (argument,)), 1 + self.depth[argument])

    def program(self, expressions: Sequence[Any]) -> StackedProgram:
        outputs = [self.visit(_as_expression(e)) for e in expressions]
        groups: dict[tuple, list[int]] = defaultdict(list)
        for row, (kind, detail, _) in enumerate(self.node):
            if kind not in ("input", "constant"):
                groups[(self.depth[row], kind, detail if kind != "power" else None)].append(row)
        steps = [_step(kind, rows, [self.node[r] for r in rows]) for (_, kind, _), rows in sorted(groups.items())]
        return StackedProgram(len(self.node), self.inputs, self.constants, steps, outputs)


def _as_expression(value: Any) -> Any:
    """A sympy expression, or a Python number as sympy's (the rows of a matrix may hold either)."""
    if isinstance(value, sp.Basic):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _Unwritable(value)
    return sp.Integer(value) if isinstance(value, int) else sp.Float(value)


def _step(kind: str, rows: list[int], nodes: list[tuple]) -> Callable[[Any], None]:
    """One numpy operation that computes the nodes ``rows`` (all of one kind and depth) from their operands."""
    import numpy as np

    out = np.array(rows, dtype=int)
    if kind in ("add", "multiply"):
        ufunc = np.add if kind == "add" else np.multiply
        arities = [len(node[2]) for node in nodes]
        if all(a == 2 for a in arities):
            first = np.array([node[2][0] for node in nodes], dtype=int)
            second = np.array([node[2][1] for node in nodes], dtype=int)

            def pairs(table):
                table[out] = ufunc(table[first], table[second])

            return pairs
        operands = np.array([r for node in nodes for r in node[2]], dtype=int)
        starts = np.cumsum([0, *arities[:-1]])

        def reduced(table):
            # reduceat adds (multiplies) each node's operands in their order, as a + b + c does
            table[out] = ufunc.reduceat(table[operands], starts, axis=0)

        return reduced
    arguments = [np.array([node[2][i] for node in nodes], dtype=int) for i in range(len(nodes[0][2]))]
    if kind == "square":
        (a,) = arguments

        def square(table):
            x = table[a]
            table[out] = x * x

        return square
    if kind == "reciprocal":
        (a,) = arguments

        def reciprocal(table):
            table[out] = 1.0 / table[a]

        return reciprocal
    if kind == "power":
        (a,) = arguments
        exponents = np.array([node[1] for node in nodes], dtype=float)[:, None]

        def power(table):
            table[out] = np.power(table[a], exponents)

        return power
    if kind == "power of":
        a, b = arguments

        def power_of(table):
            table[out] = np.power(table[a], table[b])

        return power_of
    function = getattr(np, kind)
    if kind == "arctan2":
        a, b = arguments

        def two(table):
            table[out] = function(table[a], table[b])

        return two
    (a,) = arguments

    def one(table):
        table[out] = function(table[a])

    return one


def point_function(symbols: Sequence[sp.Symbol], expressions: Sequence[Any], where_it_pays: bool = False) -> Any:
    """u -> the values of ``expressions`` at the point u (a sequence of numbers, one a symbol): a
    :class:`StackedProgram` (built in a fraction of lambdify's printing: a 320-link pendulum's 640 static
    equations and Jacobian entries take 0.4 s to lambdify, 15 ms as a program), or lambdify's code where the
    program cannot write a node or, with ``where_it_pays``, where it does not pay (:attr:`StackedProgram.pays`,
    a rule on the expressions alone: the small systems keep lambdify's code and so its roundings).

    >>> x = sp.Symbol("x")
    >>> point_function([x], [2 * sp.sin(x), x**2])([3.0]).tolist()
    [0.2822400161197344, 9.0]
    """
    import numpy as np

    from vibcalc.analysis import support as su

    program = stacked_program(symbols, expressions)
    if program is None or (where_it_pays and not program.pays):
        return su.lambdify_numeric([list(symbols)], list(expressions), modules=su.numeric_modules(), docstring_limit=0)

    def evaluate(u: Any) -> Any:
        return program(np.asarray(u, dtype=float)[:, None], 1)[:, 0]

    return evaluate
