"""Bounds on what is read and parsed: file size, line length, characters, nesting.

A problem file is a few kilobytes; these limits (documented with their reasons
in docs/format.md, "Limits") make every input end quickly with a clean error,
whatever is thrown at vibcalc (``/dev/zero``, a binary, a generated monster).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from typing import BinaryIO, TextIO

from vibcalc.errors import ParseError, PhysicsError, Source, Span, codes, escape
from vibcalc.runtime.deadline import BACKSTOP

MAX_FILE_BYTES = 10 * 1024 * 1024  # 10 MB
MAX_LINES = 5000
MAX_LINE_LENGTH = 1000
MAX_NESTING = 40
MAX_OPERATORS = 250  # + - * / ^ and ' in one line

# Control characters, the Unicode line/paragraph separators and the bidi
# overrides: they can hide text from `cat` and editors. Tab is allowed.
_FORBIDDEN = re.compile("[\x00-\x08\x0a-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
_OPERATOR = re.compile(r"\*\*|[-+*/^']")


def read_bounded(stream: BinaryIO | TextIO, name: str, limit: int = MAX_FILE_BYTES) -> str:
    """Read at most ``limit`` bytes of a problem (a file or stdin) as UTF-8 text.

    Reads ``limit + 1`` bytes at most, so ``/dev/zero`` or ``/dev/urandom`` end
    at once; refuses text beyond the limit, NUL bytes and anything not UTF-8.
    A text stream is read through its binary buffer when it has one. cli.py
    calls ``read_bounded(env.stdin, "-")`` and, for a file,
    ``with open(name, "rb") as handle: return read_bounded(handle, name)``."""
    where = Source("<stdin>" if name == "-" else name, "")
    stream = getattr(stream, "buffer", stream)
    data = stream.read(limit + 1)
    if isinstance(data, str):  # a text stream without a buffer (tests, notebooks)
        text = data
        data = text.encode("utf-8", "surrogatepass")
    if len(data) > limit:
        raise ParseError(
            f"is larger than {limit // (1024 * 1024)} MB; a problem file is a few kilobytes",
            source=where,
            hint="is this the right file?",
            code=codes.NOT_A_PROBLEM_FILE,
        )
    if b"\x00" in data:
        raise ParseError("is not a text file (it contains NUL bytes)", source=where, code=codes.NOT_A_PROBLEM_FILE)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise ParseError(
            f"is not UTF-8 text (byte {exc.start + 1}, line {line})", source=where, code=codes.NOT_A_PROBLEM_FILE
        ) from None


def read_in_time(read: Callable[[], str], name: str, timeout: float) -> str:
    """``read()`` (the open and the read of a FIFO, a device or a piped stdin, which can wait forever for a
    writer) given at most the wall-time backstop of the run's ``timeout`` (``BACKSTOP × timeout`` seconds:
    waiting uses no CPU, so the CPU budget itself would never pass); past it the run stops with E301.

    The reader is a daemon thread: a process that stops here leaves it waiting on nothing of ours.

    >>> read_in_time(lambda: "coordinates: x", "-", 1.0)
    'coordinates: x'
    """
    done: dict = {}

    def target() -> None:
        try:
            done["text"] = read()
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread below
            done["error"] = exc

    reader = threading.Thread(target=target, name="vibcalc-read", daemon=True)
    reader.start()
    seconds = BACKSTOP * timeout
    reader.join(seconds)
    if reader.is_alive():
        shown = "standard input" if name == "-" else name
        raise PhysicsError(
            f"nothing came from {shown} within {seconds:g} s, the run's wall-time backstop ({BACKSTOP:g} × --timeout)",
            source=Source("<stdin>" if name == "-" else name, ""),
            hint="a FIFO or a pipe waits for a writer: start the program that writes it, or give a problem file",
            code=codes.OUT_OF_TIME,
        )
    if "error" in done:
        raise done["error"]
    return done["text"]


def check_characters(source: Source) -> None:
    """Refuse control characters anywhere, comments included, with their place.

    Only \\n, \\r\\n and \\r end a line (see :func:`vibcalc.errors.split_lines`);
    a \\x1c, U+0085 or ESC inside a comment would otherwise hide a statement
    from ``cat`` and ``grep``, or act on the terminal."""
    if len(source.lines) > MAX_LINES:
        raise ParseError(
            f"the file has more than {MAX_LINES} lines",
            Span(MAX_LINES + 1, 1, 2),
            source=source,
            hint="a problem file is a few dozen lines; is this the right file?",
            code=codes.LANGUAGE_LIMIT,
        )
    for number, line in enumerate(source.lines, start=1):
        if len(line) > MAX_LINE_LENGTH:
            raise ParseError(
                f"line is too long ({len(line)} characters, at most {MAX_LINE_LENGTH})",
                Span(number, MAX_LINE_LENGTH + 1, MAX_LINE_LENGTH + 2),
                source=source,
                hint="split the expression with 'let' definitions",
                code=codes.LANGUAGE_LIMIT,
            )
        match = _FORBIDDEN.search(line)
        if match:
            col = match.start() + 1
            raise ParseError(
                f"control character {escape(match.group())} in the text",
                Span(number, col, col + 1),
                source=source,
                hint="only tabs and line breaks may appear besides printable text; remove it",
                code=codes.CONTROL_CHARACTER,
            )


def check_line_size(text: str, line: int) -> None:
    """Bounds that keep parsing and building a line from recursing too deep."""
    if len(text) > MAX_LINE_LENGTH:
        raise ParseError(
            f"line is too long ({len(text)} characters, at most {MAX_LINE_LENGTH})",
            Span(line, MAX_LINE_LENGTH + 1, MAX_LINE_LENGTH + 2),
            hint="split the expression with 'let' definitions",
            code=codes.LANGUAGE_LIMIT,
        )
    depth = 0
    for index, char in enumerate(text):
        depth += char == "("
        depth -= char == ")"
        if depth > MAX_NESTING:
            raise ParseError(
                f"brackets are nested too deeply (more than {MAX_NESTING} levels)",
                Span(line, index + 1, index + 2),
                hint="split the expression with 'let' definitions",
                code=codes.LANGUAGE_LIMIT,
            )
    for operators, match in enumerate(_OPERATOR.finditer(text), start=1):
        if operators > MAX_OPERATORS:
            col = match.start() + 1
            raise ParseError(
                f"too many operators in one line (more than {MAX_OPERATORS})",
                Span(line, col, col + 1),
                hint="split the expression with 'let' definitions",
                code=codes.LANGUAGE_LIMIT,
            )
