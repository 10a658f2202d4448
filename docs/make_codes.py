"""Rewrite the table of error and warning codes in docs/format.md from the registry.

    uv run python docs/make_codes.py

The registry is src/vibcalc/errors/codes.py; tests/test_codes.py fails while the
table and the registry disagree.
"""

from __future__ import annotations

from pathlib import Path

from vibcalc.errors.codes import markdown_table

FORMAT = Path(__file__).resolve().parent / "format.md"
BEGIN = "<!-- codes: written by docs/make_codes.py from src/vibcalc/errors/codes.py; do not edit by hand -->\n"
END = "<!-- end of codes -->\n"


def rewritten(text: str) -> str:
    """``text`` (docs/format.md) with the table between the markers written afresh."""
    head, _, rest = text.partition(BEGIN)
    _, found, tail = rest.partition(END)
    if not found:
        raise SystemExit(f"{FORMAT}: the markers of the codes' table are missing")
    return head + BEGIN + markdown_table() + END + tail


if __name__ == "__main__":
    FORMAT.write_text(rewritten(FORMAT.read_text(encoding="utf-8")), encoding="utf-8")
