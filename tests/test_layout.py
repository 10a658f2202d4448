"""The layout of the source: no module over ~400 lines without the reason stated at its top (issue 12)."""

from __future__ import annotations

import ast
from pathlib import Path

import vibcalc

LIMIT = 420  # "~400": a few lines of slack before a module must say why it is long
SOURCE = Path(vibcalc.__file__).parent
GENERATED = {"lang/_grammar_tables.py", "lang/_lark_standalone.py"}


def test_long_modules_state_their_reason():
    unexplained = []
    for path in sorted(SOURCE.rglob("*.py")):
        name = path.relative_to(SOURCE).as_posix()
        text = path.read_text(encoding="utf-8")
        if name in GENERATED or text.count("\n") <= LIMIT:
            continue
        docstring = ast.get_docstring(ast.parse(text)) or ""
        if "Why it is over 400 lines:" not in docstring:
            unexplained.append(f"{name} ({text.count(chr(10))} lines)")
    assert not unexplained, "split these or state the reason at the top: " + ", ".join(unexplained)
