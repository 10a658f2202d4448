"""Rewrite src/vibcalc/help_text.py, the top-level help the console script prints without importing typer.

    uv run python docs/make_help.py

The text is what the typer app prints for ``vibcalc --help`` on a terminal of 80 columns or more, without
colour and not on a terminal (click wraps at min(columns, 80) − 2 and prints no colour without rich);
tests/test_help_text.py fails while the stored text and the app's output differ.
"""

from __future__ import annotations

import io
import os
from contextlib import redirect_stdout
from pathlib import Path

HELP_MODULE = Path(__file__).resolve().parents[1] / "src" / "vibcalc" / "help_text.py"
BEGIN = "# --- written by docs/make_help.py from the typer app; do not edit by hand ---\n"
END = "# --- end of the written text ---\n"


def app_help() -> str:
    """What the typer app prints for ``vibcalc --help`` at 80 columns, without colour, not on a terminal."""
    from vibcalc.cli import main

    os.environ["COLUMNS"] = "80"
    os.environ["NO_COLOR"] = "1"
    out = io.StringIO()
    with redirect_stdout(out):
        code = main(["--help"])
    if code != 0:
        raise SystemExit(f"vibcalc --help ended with {code}")
    return out.getvalue()


def _quoted(line: str) -> str:
    """A Python string literal of ``line`` in double quotes (as ruff format writes it)."""
    return '"' + line.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def rewritten(text: str, help_text: str) -> str:
    """``text`` (help_text.py) with the stored help between the markers written afresh."""
    head, _, rest = text.partition(BEGIN)
    _, found, tail = rest.partition(END)
    if not found:
        raise SystemExit(f"{HELP_MODULE}: the markers of the stored help are missing")
    lines = "".join(f"    {_quoted(line)}\n" for line in help_text.splitlines(keepends=True))
    return head + BEGIN + f"TEXT = (\n{lines})\n" + END + tail


if __name__ == "__main__":
    HELP_MODULE.write_text(rewritten(HELP_MODULE.read_text(encoding="utf-8"), app_help()), encoding="utf-8")
