"""The caps on what the evaluator builds (docs/format.md, "Limits", gives the reasons).

Checked as each value is built, so a chain of ``let`` lines that doubles a
value's size per line stops at once instead of running for minutes, and no
value is deep enough to take sympy past Python's recursion limit.
"""

from __future__ import annotations

import math

MAX_EXPONENT = 1000  # |n| in x^n
MAX_NUMBER_DIGITS = 60
MAX_RESULT_DIGITS = 2000  # a number^number may not grow past this
MAX_VALUE_DIGITS = 2000  # digits of any exact number built (numerator or denominator)
MAX_EXPRESSION_NODES = 2000  # nodes of any value's expression tree (at least; see nodes_allowed)
NODES_PER_COORDINATE = 20  # ... and as many nodes per declared coordinate, for a big system's positions
MAX_EXPRESSION_DEPTH = 60  # levels of any value's expression tree
_MAX_VALUE_BITS = int(MAX_VALUE_DIGITS * math.log2(10))


def nodes_allowed(coordinates: int) -> int:
    """The nodes a value may have in a problem of ``coordinates`` coordinates: ``MAX_EXPRESSION_NODES``, or
    ``NODES_PER_COORDINATE`` a coordinate when that is more.

    A position built link by link (``P[i] = P[i-1] + (l*sin(theta[i]), -l*cos(theta[i]))``) has about 9 nodes
    per link, so a 320-link pendulum's last point has 2,900: the cap follows the size of the system, which
    families bound (``draft.MAX_EXPANDED``), while a chain of ``let`` lines that doubles a value still stops
    within a few lines of the cap (the run's ``--timeout`` and ``--max-memory`` bound the work after it).

    >>> nodes_allowed(4), nodes_allowed(320)
    (2000, 6400)
    """
    return max(MAX_EXPRESSION_NODES, NODES_PER_COORDINATE * coordinates)


def too_large(parts, max_nodes: int = MAX_EXPRESSION_NODES, known: dict | None = None) -> tuple[str, str] | None:
    """``(message, hint)`` when an expression in ``parts`` exceeds a cap (at most ``max_nodes`` nodes), else None.

    Walks the tree depth first and stops at the first excess, so the check itself costs at most
    ``max_nodes`` steps. ``known`` (kept by the caller from call to call) remembers the size and height of
    every compound subexpression already found within the caps, so that a value built from earlier ones
    (a family's ``P[i] = P[i-1] + ...``) is not walked again term by term.

    >>> import sympy as sp; x = sp.Symbol("x")
    >>> too_large([x + 1]) is None, too_large([sp.Integer(10) ** 3000])[0][:25]
    (True, 'this number is too large ')
    """
    seen = {} if known is None else known
    nodes = 0

    def excess(depth: int) -> tuple[str, str] | None:
        if nodes > max_nodes:
            return (
                f"this expression is too large (more than {max_nodes} terms)",
                "write it in fewer, simpler terms; vibcalc bounds expressions so that none can hang it",
            )
        if depth > MAX_EXPRESSION_DEPTH:
            return (
                f"this expression is too large (nested more than {MAX_EXPRESSION_DEPTH} levels deep)",
                "write it in fewer, simpler terms; vibcalc bounds expressions so that none can hang it",
            )
        return None

    def walk(item, depth: int) -> tuple[tuple[str, str] | None, int]:
        """(the first excess in ``item`` at ``depth``, or None; ``item``'s height)."""
        nonlocal nodes
        if item.args:
            hit = seen.get(item)
            if hit is not None:
                nodes += hit[0]
                return excess(depth + hit[1] - 1), hit[1]
        nodes += 1
        before = nodes
        if item.is_Rational and max(abs(item.p), item.q).bit_length() > _MAX_VALUE_BITS:
            return (
                f"this number is too large (more than {MAX_VALUE_DIGITS} digits)",
                "vibcalc bounds the numbers it builds so that an expression cannot hang it",
            ), 1
        if item.is_Pow and item.exp.is_Number and abs(item.exp) > MAX_EXPONENT:
            return (
                f"exponent is too large (|exponent| ≤ {MAX_EXPONENT})",
                "vibcalc bounds powers so that an expression cannot hang it",
            ), 1
        problem = excess(depth)
        if problem is not None:
            return problem, 1
        height = 1
        for arg in item.args:
            problem, below = walk(arg, depth + 1)
            if problem is not None:
                return problem, height
            height = max(height, below + 1)
        if item.args:
            seen[item] = (nodes - before + 1, height)
        return None, height

    for part in parts:
        problem, _ = walk(part, 1)
        if problem is not None:
            return problem
    return None
