"""Where vibcalc reads and writes: the :class:`Environment` (streams, TTY flags, colour, width), swapped by
tests for a fake terminal, and :func:`fit`, which writes text in whatever the stream's encoding can take."""

from __future__ import annotations

import os
import re
import sys
from typing import TextIO

from vibcalc.records import record


class OutputError(Exception):
    """Standard output cannot take the result (closed, disk full, an I/O error)."""


def _isatty(stream) -> bool:
    try:
        return bool(stream is not None and stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def _ascii_form(char: str) -> str:
    """A stand-in for a character the output stream cannot encode."""
    import unicodedata

    if char in ASCII_FORMS:
        return ASCII_FORMS[char]
    name = unicodedata.name(char, "")
    if name.startswith("GREEK "):  # ω -> omega, Ω -> Omega, λ -> lambda (Unicode spells it LAMDA)
        word = name.split()[-1].lower().replace("lamda", "lambda")
        return word.capitalize() if "CAPITAL" in name else word
    if name.startswith("BOX DRAWINGS"):
        return (
            "-"
            if "HORIZONTAL" in name and "VERTICAL" not in name
            else ("|" if "VERTICAL" in name and "HORIZONTAL" not in name else "+")
        )
    if name.startswith("SUPERSCRIPT"):
        return "^" + unicodedata.normalize("NFKD", char)
    decomposed = unicodedata.normalize("NFKD", char)
    if decomposed != char:
        return "".join(_ascii_form(c) if ord(c) > 127 else c for c in decomposed)
    if unicodedata.combining(char):
        return ""
    return "?"


ASCII_FORMS = {
    "\u2212": "-",
    "\u2013": "-",
    "\u2014": "--",
    "\u00b7": "*",
    "\u22c5": "*",
    "\u00d7": "x",
    "\u221a": "sqrt",
    "\u2202": "d",
    "\u2248": "~",
    "\u2026": "...",
    "\u2264": "<=",
    "\u2265": ">=",
    "\u2260": "!=",
    "\u2192": "->",
    "\u00b1": "+/-",
    "\u221e": "inf",
    "\u2211": "sum",
    "\u0307": "'",
    "\u0308": "''",  # combining dots: time derivatives
    "\u1d40": "^T",
    "\u2207": "grad",
    "\u2032": "'",
    "\u2033": "''",
    "\u2018": "'",
    "\u2019": "'",
    "\u201c": '"',
    "\u201d": '"',
    "\u00a0": " ",
    "\u2044": "/",  # the fraction slash of ½ (NFKD 1⁄2)
}


_SUPERSCRIPT_DIGITS = "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻"
_SUPERSCRIPTS = re.compile(f"[{_SUPERSCRIPT_DIGITS}]+")


def _exponent(run: str, takes) -> str:
    if all(takes(c) for c in run):
        return run
    return "^" + run.translate(str.maketrans(_SUPERSCRIPT_DIGITS, "0123456789+-"))


def ascii_text(text: str) -> str:
    """``text`` in pure ASCII, for ``--ascii`` (the headings and notes too, not only the formulas).

    >>> ascii_text("# ω₁ = √(k/m), T = Σ ½ m v², M⁻¹K")
    '# omega1 = sqrt(k/m), T = Sigma 1/2 m v^2, M^-1K'
    >>> ascii_text("a multiplier λ, Λ")  # the word the formulas use, not Unicode's LAMDA
    'a multiplier lambda, Lambda'
    >>> ascii_text("∂L/∂ẋ₁ = m₁·ẋ₁")  # the rate of x1 is x1', on the left as on the right
    "dL/dx1' = m1*x1'"
    """
    return fit(text, _ASCII_STREAM)


class _AsciiStream:
    encoding = "ascii"


_ASCII_STREAM = _AsciiStream()


def takes_unicode(stream) -> bool:
    """Whether the stream's encoding can write the working's symbols (ω, θ̇, ²)."""
    try:
        "ω̇²√".encode(getattr(stream, "encoding", None) or "utf-8")
    except (UnicodeEncodeError, LookupError):
        return False
    return True


_DOT_BEFORE_SUBSCRIPT = re.compile("([\u0307\u0308]+)([\u2080-\u2089\u2090-\u209c\u1d62-\u1d65\u2c7c]+)")


def _primes_after_subscripts(text: str, takes) -> str:
    """ẋ₁ -> x₁ with its dot after the subscript, where the stream cannot take the dot: its ASCII form is then
    x1', as the formulas write the rate of x1 (not x'1)."""
    import unicodedata

    if takes("\u0307") and takes("\u0308"):
        return text
    split = unicodedata.normalize("NFD", text)
    moved = _DOT_BEFORE_SUBSCRIPT.sub(lambda m: m.group(2) + m.group(1), split)
    return text if moved == split else unicodedata.normalize("NFC", moved)


def fit(text: str, stream, json: bool = False) -> str:
    """``text`` as the stream's encoding can take it: characters it cannot
    encode become ASCII forms (− -> -, ω -> omega, θ̇ -> theta'), never an error.
    In JSON (``json=True``) they become ``\\uXXXX`` escapes, which read back the same."""
    encoding = getattr(stream, "encoding", None) or "utf-8"
    try:
        text.encode(encoding)
        return text
    except UnicodeEncodeError:
        pass
    except LookupError:
        encoding = "ascii"

    def takes(char: str) -> bool:
        try:
            char.encode(encoding)
            return True
        except UnicodeEncodeError:
            return False

    if not json:  # a run of superscripts is one exponent: M⁻¹ -> M^-1, not M^-^1
        text = _SUPERSCRIPTS.sub(lambda run: _exponent(run.group(), takes), text)
        text = _primes_after_subscripts(text, takes)
    out = []
    for char in text:
        if takes(char):
            out.append(char)
        elif json:  # non-ASCII appears only inside JSON strings, where escapes are exact
            code = ord(char)
            if code > 0xFFFF:
                code -= 0x10000
                out.append(f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}")
            else:
                out.append(f"\\u{code:04x}")
        else:
            form = _ascii_form(char)
            out.append(form if takes(form) else "?")
    return "".join(out)


@record
class Environment:
    """Where vibcalc reads and writes, and what it may assume about the terminal.

    The CLI takes everything from here (never from ``sys`` directly), so tests
    swap in a fake terminal: streams, TTY flags, colour and width.
    """

    stdin: TextIO | None
    stdout: TextIO | None
    stderr: TextIO | None
    stdout_isatty: bool
    stderr_isatty: bool
    color: bool  # colour allowed at all (NO_COLOR, TERM=dumb, --no-color)
    stdin_isatty: bool = False
    width: int = 100  # columns for tables (the terminal's, on a terminal)
    system: bool = False  # the process's own streams (file descriptors 0, 1, 2)

    @classmethod
    def from_system(cls, no_color: bool = False) -> Environment:
        import shutil

        color = not (no_color or "NO_COLOR" in os.environ or os.environ.get("TERM") == "dumb")
        stdout_isatty = _isatty(sys.stdout)
        width = shutil.get_terminal_size((100, 24)).columns if stdout_isatty else 100
        return cls(
            sys.stdin,
            sys.stdout,
            sys.stderr,
            stdout_isatty,
            _isatty(sys.stderr),
            color,
            _isatty(sys.stdin),
            width,
            system=True,
        )

    def without_color(self) -> Environment:
        from dataclasses import replace

        return replace(self, color=False)

    @property
    def spinner(self) -> bool:
        """A progress spinner only on a terminal's stderr, and never without colour
        (NO_COLOR, --no-color, TERM=dumb): a notebook cell or a log gets no frames."""
        return self.stderr_isatty and self.color and self.stderr is not None

    def write(self, text: str, json: bool = False) -> None:
        """Data: results, to stdout. A closed pipe raises BrokenPipeError (the
        caller ends quietly); any other failure raises :class:`OutputError`."""
        if self.stdout is None:
            raise OutputError("standard output is closed")
        try:
            self.stdout.write(fit(text, self.stdout, json=json))
            self.stdout.flush()
        except BrokenPipeError:
            raise
        except (OSError, ValueError) as exc:  # ValueError: write to a closed file
            raise OutputError(getattr(exc, "strerror", None) or str(exc)) from None

    def say(self, text: str) -> None:
        """Talk: warnings, notes, errors — to stderr (dropped if stderr is gone)."""
        if self.stderr is None:
            return
        try:
            self.stderr.write(fit(text.rstrip("\n") + "\n", self.stderr))
            self.stderr.flush()
        except (OSError, ValueError):
            pass

    def discard_stdout(self) -> None:
        """After a failed write: point the process's stdout at /dev/null, so that
        Python's final flush of what is still buffered cannot fail again."""
        if not self.system:
            return
        from vibcalc.runtime.streams import release_stdout

        release_stdout()


_ENVIRONMENT: Environment | None = None  # set by main(env=...) in tests


def environment(no_color: bool = False) -> Environment:
    """The environment of this run: the one handed to :func:`main`, else the system's."""
    env = _ENVIRONMENT or Environment.from_system()
    return env.without_color() if no_color else env


def use_environment(env: Environment | None) -> Environment | None:
    """Make ``env`` the environment of this run (``None``: the system's); return the previous one."""
    global _ENVIRONMENT
    previous, _ENVIRONMENT = _ENVIRONMENT, env
    return previous
