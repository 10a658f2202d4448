"""Errors and warnings that point at the problem file.

Every mistake in a problem file becomes a :class:`VibcalcError` carrying the
span it refers to, what was expected and a hint. ``format()`` renders it the
way compilers do::

    pulley.txt:3:8: error: undefined name 'kk'
      3 | spring kk stretch x
        |        ^^
      hint: did you mean 'k'?
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import IntEnum


class ExitCode(IntEnum):
    """Process exit codes (documented in the README and ``--help``)."""

    OK = 0
    PROBLEM = 1  # bad input or physics: parse error, no equilibrium, singular M
    USAGE = 2  # wrong command-line usage
    INTERRUPTED = 130


@dataclass(frozen=True)
class Span:
    """A place in a source file: 1-based line and columns (end exclusive)."""

    line: int
    col: int
    end_col: int | None = None


@dataclass
class Source:
    """The text of a problem file and the name used to report on it."""

    name: str
    text: str
    lines: list[str] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.lines = self.text.splitlines()

    def line(self, number: int) -> str:
        if 1 <= number <= len(self.lines):
            return self.lines[number - 1]
        return ""


def _excerpt(source: Source | None, span: Span | None) -> list[str]:
    if source is None or span is None:
        return []
    text = source.line(span.line).expandtabs(1).rstrip("\n")
    width = 1
    if span.end_col is not None and span.end_col > span.col:
        width = span.end_col - span.col
    width = max(1, min(width, max(1, len(text) - span.col + 1)))
    gutter = str(span.line)
    pad = " " * len(gutter)
    return [
        f"  {gutter} | {text}",
        f"  {pad} | {' ' * (span.col - 1)}{'^' * width}",
    ]


class VibcalcError(Exception):
    """A problem with the user's input or physics, reported without a traceback."""

    severity = "error"

    def __init__(
        self,
        message: str,
        span: Span | None = None,
        *,
        hint: str | None = None,
        expected: str | None = None,
        source: Source | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.hint = hint
        self.expected = expected
        self.source = source

    def with_source(self, source: Source) -> "VibcalcError":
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
        lines = [head, *_excerpt(self.source, self.span)]
        if self.hint:
            lines.append(f"  hint: {self.hint}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {
            "severity": self.severity,
            "message": self.message,
            "file": self.source.name if self.source else None,
            "line": self.span.line if self.span else None,
            "col": self.span.col if self.span else None,
            "expected": self.expected,
            "hint": self.hint,
        }

    def __str__(self) -> str:  # pragma: no cover - used only in debugging
        return self.format()


class ProblemWarning(VibcalcError):
    """A remark about the input that does not stop the work."""

    severity = "warning"
