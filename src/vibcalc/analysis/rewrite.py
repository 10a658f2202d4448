"""Rewriting expressions that share their subexpressions: each distinct one rewritten, or walked, once.

An N-link pendulum's points are sums of the links above them: the same N terms recur in N(N+1)/2 places,
and a plain ``xreplace`` or ``has`` walks every place anew. :func:`shared_xreplace` remembers every
subexpression's replacement over many calls, and rebuilds a long sum from the rebuilt shorter sum it
extends (:class:`~vibcalc.lang.sums.SumMap`); :func:`holds` remembers the subexpressions found without a
symbol.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.lang.sums import SHORTEST, SumMap

__all__ = ["holds", "holds_kind", "shared_xreplace"]


def shared_xreplace(expr: Any, rule: dict, replaced: dict) -> Any:
    """``expr.xreplace(rule)``, the same expression, with ``replaced`` remembering every subexpression's
    replacement for the next calls with the same ``rule``.

    An N-link pendulum's points are sums of the links above them: the same N terms recur in N(N+1)/2
    places. xreplace rebuilds each place anew, and once the terms outnumber sympy's cache of constructors
    (a 320-link pendulum) every rebuild is built from scratch: the static forms grew as N³. Here each
    distinct subexpression is rebuilt once (xreplace's own rule: a match is replaced whole, else the
    arguments are, and the node is rebuilt only when one of them changed).

    >>> x, y = sp.symbols("x y")
    >>> shared_xreplace(sp.sin(x) + x * y, {x: 2}, {})
    2*y + sin(2)
    """
    if not rule or not isinstance(expr, sp.Basic):
        return expr.xreplace(rule) if isinstance(expr, sp.Basic) else expr
    return _replaced(expr, rule, replaced)[0]


_SUMS = object()  # the key under which ``replaced`` keeps its SumMap (no expression equals it)


def _replaced(node: Any, rule: dict, replaced: dict) -> tuple[Any, bool]:
    done = replaced.get(node)
    if done is not None:
        return done
    if node in rule:
        out = (rule[node], True)
    elif node.is_Add and len(node.args) > SHORTEST:
        # P[i] = P[i-1] + tᵢ: from P[i-1]'s image, one insertion (sums.SumMap), not i terms walked and sorted
        # anew; only the new term is rewritten. An image equal to the sum is the sum itself, unchanged
        maps = _sum_maps(replaced)
        if None not in maps:
            maps[None] = SumMap(lambda a: _replaced(a, rule, replaced)[0])
        image = maps[None](node)
        out = (node, False) if image == node else (image, True)
    else:
        args = []
        changed = False
        for a in node.args:
            if isinstance(a, sp.Basic):
                new, moved = _replaced(a, rule, replaced)
                args.append(new)
                changed |= moved
            else:
                args.append(a)
        if not changed:
            out = (node, False)
        else:
            scaled = _scaled_sum(args, replaced) if node.is_Mul else None
            out = (node.func(*args) if scaled is None else scaled, True)
    replaced[node] = out
    return out


def _sum_maps(replaced: dict) -> dict:
    """The SumMaps a ``replaced`` dict keeps (None: the rule's own; a number: times that number)."""
    maps = replaced.get(_SUMS)
    if maps is None:
        maps = replaced[_SUMS] = {}
    return maps


def _scaled_sum(args: list, replaced: dict) -> Any:
    """``Mul(*args)`` when it is numbers times one long sum, or None. sympy distributes a number over a sum
    (m g y of a pendulum's mass, its values given: −9.81·(y's i terms)) and sorts the terms anew; here the
    scaled sum comes from the scaled shorter sum (one SumMap per number)."""
    from sympy.core.parameters import global_parameters

    sums = [a for a in args if isinstance(a, sp.Add)]
    if len(sums) != 1 or len(sums[0].args) <= SHORTEST or not global_parameters.distribute:
        return None
    numbers = [a for a in args if a is not sums[0]]
    if len(numbers) != len(args) - 1 or not all(isinstance(a, sp.Number) for a in numbers):
        return None
    coefficient = sp.Mul(*numbers)  # the numbers multiplied in their order, as Mul.flatten does
    if not isinstance(coefficient, sp.Number) or not coefficient.is_finite or coefficient.is_zero:
        return None
    if coefficient == 1:
        return sums[0]
    maps = _sum_maps(replaced)
    if coefficient not in maps:
        maps[coefficient] = SumMap(lambda term: coefficient * term)
    return maps[coefficient](sums[0])


def holds(expr: Any, symbol: Any, without: set) -> bool:
    """Whether ``expr`` holds ``symbol``; ``without`` remembers the subexpressions found without it (each
    walked once over many expressions that share them)."""
    stack, walked = [expr], []
    while stack:
        node = stack.pop()
        if node in without:
            continue
        if node == symbol:
            return True
        walked.append(node)
        stack.extend(a for a in node.args if isinstance(a, sp.Basic))
    without.update(walked)
    return False


def holds_kind(expr: Any, kind: type, without: set) -> bool:
    """Whether ``expr`` holds a subexpression of type ``kind`` (``expr.has(kind)``); ``without`` remembers
    the subexpressions found without one (each walked once over many expressions that share them).

    >>> x = sp.Symbol("x")
    >>> holds_kind(sp.sin(x) + 1, sp.sin, set()), holds_kind(x + 1, sp.sin, set())
    (True, False)
    """
    stack, walked = [expr], []
    while stack:
        node = stack.pop()
        if node in without:
            continue
        if isinstance(node, kind):
            return True
        walked.append(node)
        stack.extend(a for a in node.args if isinstance(a, sp.Basic))
    without.update(walked)
    return False
