"""Rewrite the golden renderings: `uv run python tests/golden/regenerate.py`.

Run it only after a deliberate change to the output, then read the diff.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
TUTORIALS = ("pulley", "spring-pendulum")
VIEWS = (  # (command, format, file suffix)
    ("freq", "table", "freq.table.txt"),
    ("freq", "plain", "freq.plain.txt"),
    ("derive", "table", "steps.table.txt"),
    ("derive", "plain", "steps.plain.txt"),
    ("derive", "markdown", "steps.md"),
    ("derive", "latex", "steps.tex"),
)


def render(name: str, command: str, fmt: str) -> str:
    from vibcalc import answers
    from vibcalc.lang.build import load
    from vibcalc.render import RenderOptions
    from vibcalc.render import render as draw

    path = ROOT / "problems" / f"{name}.txt"
    problem = load(path.read_text(encoding="utf-8"), f"problems/{name}.txt")
    if command == "freq":
        result = answers.frequencies(problem)
    else:
        result = answers.derivation(problem, show_steps=True)
    return draw(result, fmt, RenderOptions(width=100, color=False))


def main() -> None:
    for name in TUTORIALS:
        for command, fmt, suffix in VIEWS:
            (HERE / f"{name}.{suffix}").write_text(render(name, command, fmt), encoding="utf-8")
    print(f"wrote {len(TUTORIALS) * len(VIEWS)} golden files in {HERE}", file=sys.stderr)


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT / "src"))
    main()
