"""Numbers written outside a problem file (``sweep k=0:10:0.5``, ``--timeout 30``) as the language writes them.

The grammar's NUMBER takes the ASCII digits 0-9 only; Python's ``float()`` and ``int()`` also take any
Unicode digit ("৪00" is 400), underscores ("1_000"), "inf" and "nan", none of which a reader sees as the
number it becomes. Every number vibcalc reads from text goes through the grammar or through here.
"""

from __future__ import annotations

import re

DECIMAL = re.compile(r"\s*[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?\s*")


def read_decimal(text: str) -> float:
    """``text`` as a float, if it is a decimal number in ASCII digits (ValueError otherwise).

    >>> read_decimal("1e3"), read_decimal("-.5")
    (1000.0, -0.5)
    """
    if not DECIMAL.fullmatch(text):
        raise ValueError(f"not a decimal number: {text!r}")
    return float(text)


def read_whole(text: str) -> int:
    """``text`` as an int, if it is a whole number in ASCII digits with an optional sign (ValueError otherwise).

    >>> read_whole("+12")
    12
    """
    digits = text.strip()
    digits = digits[1:] if digits[:1] in "+-" else digits
    if not (digits.isascii() and digits.isdigit()):
        raise ValueError(f"not a whole number: {text!r}")
    return int(text)
