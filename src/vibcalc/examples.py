"""The bundled example problems and references (``vibcalc examples``, ``vibcalc docs``)."""

from __future__ import annotations

import re
from pathlib import Path


def problems_dir() -> Path:
    """``vibcalc/problems`` in an installed wheel, else the checkout's ``problems/``."""
    packaged = Path(__file__).with_name("problems")
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "problems"


REFERENCES = {"format": "format.md", "json": "json.md"}


def reference(topic: str) -> Path:
    """The path of a bundled reference: ``format`` (the language) or ``json`` (the schema)."""
    packaged = Path(__file__).with_name("docs") / REFERENCES[topic]
    if packaged.is_file():
        return packaged
    return Path(__file__).resolve().parents[2] / "docs" / REFERENCES[topic]


def _title(path: Path) -> str:
    match = re.search(r"^\s*title\s*:(.*)$", path.read_text(encoding="utf-8"), re.MULTILINE)
    return match.group(1).strip() if match else ""


def bundled() -> list[tuple[Path, str]]:
    """(path, title) of every bundled problem, by name."""
    root = problems_dir()
    return [(p, _title(p)) for p in sorted(root.rglob("*.txt"))]


def find(name: str) -> Path | None:
    name = name.removesuffix(".txt")
    for path, _ in bundled():
        if path.stem == name:
            return path
    return None
