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
MAX_EXPRESSION_NODES = 2000  # nodes of any value's expression tree
MAX_EXPRESSION_DEPTH = 60  # levels of any value's expression tree
_MAX_VALUE_BITS = int(MAX_VALUE_DIGITS * math.log2(10))


def too_large(parts) -> tuple[str, str] | None:
    """``(message, hint)`` when an expression in ``parts`` exceeds a cap, else None.

    Walks the tree iteratively and stops at the first excess, so the check
    itself costs at most ``MAX_EXPRESSION_NODES`` steps."""
    nodes, deepest = 0, 0
    stack = [(part, 1) for part in parts]
    while stack:
        item, depth = stack.pop()
        nodes += 1
        deepest = max(deepest, depth)
        if item.is_Rational and max(abs(item.p), item.q).bit_length() > _MAX_VALUE_BITS:
            return (
                f"this number is too large (more than {MAX_VALUE_DIGITS} digits)",
                "vibcalc bounds the numbers it builds so that an expression cannot hang it",
            )
        if item.is_Pow and item.exp.is_Number and abs(item.exp) > MAX_EXPONENT:
            return (
                f"exponent is too large (|exponent| ≤ {MAX_EXPONENT})",
                "vibcalc bounds powers so that an expression cannot hang it",
            )
        if nodes > MAX_EXPRESSION_NODES:
            return (
                f"this expression is too large (more than {MAX_EXPRESSION_NODES} terms)",
                "write it in fewer, simpler terms; vibcalc bounds expressions so that none can hang it",
            )
        if deepest > MAX_EXPRESSION_DEPTH:
            return (
                f"this expression is too large (nested more than {MAX_EXPRESSION_DEPTH} levels deep)",
                "write it in fewer, simpler terms; vibcalc bounds expressions so that none can hang it",
            )
        stack.extend((arg, depth + 1) for arg in item.args)
    return None
