"""Errors and warnings that point at the problem file.

Every mistake in a problem file becomes a :class:`VibcalcError` carrying the
span it refers to, what was expected and a hint. ``format()`` renders it the
way compilers do::

    pulley.txt:3:8: error: undefined name 'kk'
      3 | spring kk stretch x
        |        ^^
      hint: did you mean 'k'?

Each error's ``code`` is one of the registry's (:mod:`vibcalc.errors.codes`), which also says
what the code means, what to do about it and the exit status it gives.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from vibcalc.errors import codes
from vibcalc.errors.codes import ExitCode, Kind


@dataclass(frozen=True)
class Span:
    """A place in a source file: 1-based line and columns (end exclusive)."""

    line: int
    col: int
    end_col: int | None = None


_LINE_BREAK = re.compile(r"\r\n|\r|\n")
# What a terminal may act on: C0 and C1 controls and DEL, the Unicode line and
# paragraph separators, and the bidirectional overrides that reorder text.
_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
EXCERPT_WIDTH = 120  # characters of a long line shown around the caret


def split_lines(text: str) -> list[str]:
    r"""Lines as ``cat`` and editors count them: broken at \n, \r\n and \r only.

    (``str.splitlines`` also breaks at U+0085, U+2028, \x1c..., which would let
    a comment hide a statement and shift every later line number.)"""
    lines = _LINE_BREAK.split(text)
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _escaped_char(char: str) -> str:
    code = ord(char)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def escape(text: str) -> str:
    r"""``text`` with every control character written as an escape (ESC as \x1b).

    Everything echoed from a problem file or an option goes through this, so a
    file cannot retitle the terminal, clear it or hide text."""
    return _UNSAFE.sub(lambda match: _escaped_char(match.group()), text)


@dataclass
class Source:
    """The text of a problem file and the name used to report on it."""

    name: str
    text: str
    lines: list[str] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.lines = split_lines(self.text)

    def line(self, number: int) -> str:
        if 1 <= number <= len(self.lines):
            return self.lines[number - 1]
        return ""


def _shown(char: str) -> str:
    return " " if char == "\t" else escape(char)


def _excerpt(source: Source | None, span: Span | None) -> list[str]:
    """The line under the caret, cut to a window around the column when long."""
    if source is None or span is None:
        return []
    pieces = [_shown(c) for c in source.line(span.line)]
    col = min(max(span.col - 1, 0), len(pieces))
    width = 1
    if span.end_col is not None and span.end_col > span.col:
        width = span.end_col - span.col
    width = max(1, min(width, len(pieces) - col))
    start, end = 0, len(pieces)
    if sum(len(p) for p in pieces) > EXCERPT_WIDTH:
        start = max(0, col - EXCERPT_WIDTH // 2)
        end = min(len(pieces), start + EXCERPT_WIDTH)
        start = max(0, end - EXCERPT_WIDTH)
    before = "\u2026" if start > 0 else ""
    after = "\u2026" if end < len(pieces) else ""
    text = before + "".join(pieces[start:end]) + after
    pad = len(before) + sum(len(p) for p in pieces[start:col])
    carets = max(1, sum(len(p) for p in pieces[col : min(col + width, end)]))
    gutter = str(span.line)
    return [
        f"  {gutter} | {text}",
        f"  {' ' * len(gutter)} | {' ' * pad}{'^' * carets}",
    ]


class VibcalcError(Exception):
    """A problem with the user's input or physics, reported without a traceback.

    The root of vibcalc's errors; scripts and the API tell them apart by the
    subclass (:class:`ParseError`, :class:`ModelError`, :class:`PhysicsError`,
    :class:`UsageError`, :class:`WriteError`) or by the stable ``code`` (``E101``...;
    see docs/format.md). ``VibcalcError(...)`` itself stays constructible, with any
    registered code or none; a subclass takes the codes of its own kind only, and a
    code that is not registered raises ValueError."""

    severity = "error"
    default_code: str | None = None
    kind: Kind | None = None  # the kind of code the class takes (None: any)

    def __init__(
        self,
        message: str,
        span: Span | None = None,
        *,
        hint: str | None = None,
        expected: str | None = None,
        source: Source | None = None,
        code: str | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.hint = hint
        self.expected = expected
        self.source = source
        self.code = code or self.default_code
        if self.code is not None:
            kind = codes.entry(self.code).kind
            if self.kind is not None and kind is not self.kind:
                raise ValueError(f"{type(self).__name__} takes {self.kind.word} codes, not {self.code} ({kind.word})")

    @property
    def exit_code(self) -> ExitCode:
        """The exit status of a run that ends with this error, by its code's class (codes.exit_status)."""
        return codes.exit_status(self.code)

    def with_source(self, source: Source) -> VibcalcError:
        if self.source is None:
            self.source = source
        return self

    @property
    def location(self) -> str | None:
        if self.source is None:
            return None
        if self.span is None:
            return self.source.name
        return f"{self.source.name}:{self.span.line}:{self.span.col}"

    def format(self) -> str:
        """The message as a person reads it: location, excerpt with caret, hint."""
        head = f"{self.severity}: {self.message}"
        if self.location:
            head = f"{self.location}: {head}"
        if self.expected:
            head += f"; expected {self.expected}"
        if self.code:
            head += f" [{self.code}]"
        lines = [escape(head), *_excerpt(self.source, self.span)]
        if self.hint:
            lines.append(escape(f"  hint: {self.hint}"))
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "file": self.source.name if self.source else None,
            "line": self.span.line if self.span else None,
            "col": self.span.col if self.span else None,
            "expected": self.expected,
            "hint": self.hint,
        }

    def __str__(self) -> str:  # pragma: no cover - used only in debugging
        return self.format()


class ParseError(VibcalcError):
    """The text is not a statement of the language (E1xx)."""

    default_code = codes.SYNTAX
    kind = Kind.PARSE


class ModelError(VibcalcError):
    """Well-formed statements that do not make a model (E2xx): names, types, values."""

    default_code = codes.MODEL
    kind = Kind.MODEL


class PhysicsError(VibcalcError):
    """A model vibcalc cannot analyse correctly (E3xx): no equilibrium, singular M..."""

    default_code = codes.PHYSICS
    kind = Kind.PHYSICS


class UsageError(VibcalcError):
    """Wrong command-line use (E4xx): an unknown ``--set`` name, a bad option value."""

    default_code = codes.USAGE
    kind = Kind.USAGE


class WriteError(VibcalcError):
    """The answer was worked out but could not be written (E5xx): ``--export``, ``--plot``, stdout."""

    default_code = codes.WRITE
    kind = Kind.IO


class ProblemWarning(VibcalcError):
    """A remark about the input that does not stop the work."""

    severity = "warning"
    default_code = codes.WARNING
    kind = Kind.WARNING


__all__ = [
    "EXCERPT_WIDTH",
    "ExitCode",
    "ModelError",
    "ParseError",
    "PhysicsError",
    "ProblemWarning",
    "Source",
    "Span",
    "UsageError",
    "VibcalcError",
    "WriteError",
    "codes",
    "escape",
    "split_lines",
]
