"""Substitutions into a row linear in the velocities, in one walk (the rolling rows' coefficients)."""

from __future__ import annotations

import sympy as sp


def each_velocity_alone(row, velocities):
    """``row`` with every velocity 0, and for each velocity v the row with v = 1 and the others 0: what
    ``row.xreplace`` gives for each, to the letter, in one walk. xreplace rebuilds every node that holds a
    velocity, once per velocity (a bicycle's 2,499-operation row, once for each of its rates); here each node's
    form at rest is built once, and for v only the nodes that hold v are rebuilt, from their parts at rest.

    >>> t = sp.Symbol("t"); x, y = sp.Function("x")(t).diff(t), sp.Function("y")(t).diff(t)
    >>> each_velocity_alone(sp.cos(t) * x + 2 * y + 3, [x, y])
    (3, [cos(t) + 3, 5])
    """
    wanted = frozenset(velocities)
    held: dict = {}  # node -> the velocities in it
    rest: dict = {}  # node -> what xreplace({every velocity: 0}) makes of it

    def walk(node):
        if node in held:
            return held[node]
        if node in wanted:
            found = frozenset((node,))
            rest[node] = sp.Integer(0)
        else:
            found = frozenset()
            args = []
            for a in node.args:
                if isinstance(a, sp.Basic):
                    found |= walk(a)
                    args.append(rest[a])
                else:
                    args.append(a)
            rest[node] = node.func(*args) if found else node
        held[node] = found
        return found

    walk(row)

    def alone(node, v):
        if node == v:
            return sp.Integer(1)
        if v not in held[node]:
            return rest[node]
        args = [(alone(a, v) if isinstance(a, sp.Basic) else a) for a in node.args]
        return node.func(*args)

    return rest[row], [alone(row, v) if v in held[row] else rest[row] for v in velocities]
