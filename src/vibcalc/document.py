"""The document: an answer as typed blocks, drawn by every renderer.

Each answer (:mod:`vibcalc.answers`) decides *what* it shows — which tables,
columns, equations, notes and verdict — as a list of these blocks, so that
every format shows the same results; the renderers in :mod:`vibcalc.render`
decide only *how* each kind of block is drawn, and know no command.
"""

from __future__ import annotations

from typing import Any

from vibcalc.numeric.digits import Shown as Shown  # where the blocks' users import it
from vibcalc.records import frozen_record
from vibcalc.steps import Labelled

# ---- a number with its digits -----------------------------------------------------------------


# ---- the blocks -------------------------------------------------------------------------------


@frozen_record
class Summary:
    """The document's head: title, file, the DOF count in words and in fields."""

    title: str
    file: str
    dof: int | None  # None: a continuous member
    coordinates: tuple[str, ...]
    generalized: tuple[str, ...]
    sentence: str
    # under velocity constraints: the coordinates whose speeds are the motion's DOF, and the others
    independent: tuple[str, ...] = ()
    dependent: tuple[str, ...] = ()


@frozen_record
class Heading:
    text: str


@frozen_record
class Statement:
    """``label: a = 1, b = 2 (words)`` on one line; ``key`` names it in plain output."""

    key: str
    label: str
    formulas: tuple  # sympy Eq
    words: str = ""
    muted: bool = False
    subject: str = ""  # what the values are of, for plain output, which shows no label
    # each formula's right side in numbers at the parameters' values (a float), beside a closed form that is
    # not a number itself (x = g·m/k ≈ 0.1962); None where there is none or it would repeat the formula
    numbers: tuple = ()

    def number_of(self, i: int) -> float | None:
        """The number beside the ``i``-th formula, or None."""
        return self.numbers[i] if i < len(self.numbers) else None


@frozen_record
class Equations:
    """A titled group of equations (one step of the working): sympy objects,
    :class:`~vibcalc.steps.Labelled` or a list of them shown on one line."""

    title: str
    formulas: tuple
    explanation: str = ""
    numbered: bool = True


@frozen_record
class Matrix:
    symbol: str
    matrix: Any
    coordinates: tuple[str, ...] = ()


@frozen_record
class Column:
    """A table column: ``key`` for plain/TSV headers, ``label`` and ``unit`` for people.

    ``kind`` is "number" (float or None), "expr" (sympy or None), "text" or
    "code" (the user's own statement). A ``sparse`` column is left out of the
    human formats when it is empty in every row (the data formats keep it)."""

    key: str
    label: str
    unit: str = ""
    kind: str = "text"
    digits: int = 6
    sparse: bool = False

    @property
    def heading(self) -> str:
        return f"{self.label} [{self.unit}]" if self.unit else self.label


@frozen_record
class Table:
    key: str
    title: str
    columns: tuple[Column, ...]
    rows: tuple[tuple, ...]

    def shown_columns(self) -> list[int]:
        """The columns a person sees: the sparse ones only when they hold something."""
        return [
            i
            for i, column in enumerate(self.columns)
            if not column.sparse or any(row[i] is not None for row in self.rows)
        ]


@frozen_record
class Note:
    """A sentence under the results; ``kind`` is "sentence" (part of the answer) or "note"."""

    text: str
    kind: str = "sentence"


@frozen_record
class Verdict:
    passed: bool | None  # None: not decided (nothing could be checked)
    text: str


def verdict_word(passed: bool | None, right: str = "pass", wrong: str = "FAIL") -> str:
    """A verdict's first word: ``right``, ``wrong`` or 'not decided' (None).

    >>> verdict_word(True), verdict_word(None), verdict_word(False, "passed", "FAILED")
    ('pass', 'not decided', 'FAILED')
    """
    return "not decided" if passed is None else right if passed else wrong


Block = Summary | Heading | Statement | Equations | Matrix | Table | Note | Verdict


@frozen_record
class Document:
    """An answer's blocks in reading order; ``command`` only labels it (a LaTeX comment)."""

    command: str
    title: str
    file: str
    blocks: tuple = ()

    def of(self, kind: type) -> list:
        """The blocks of one kind, in order."""
        return [b for b in self.blocks if isinstance(b, kind)]


__all__ = [
    "Block",
    "Column",
    "Document",
    "Equations",
    "Heading",
    "Labelled",
    "Matrix",
    "Note",
    "Statement",
    "Summary",
    "Table",
    "Verdict",
]
