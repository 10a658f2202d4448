"""Every ``vibcalc …`` example in README.md is a real command line: the command exists, its options and
their values parse as the command reads them (click's own parser and vibcalc's option checks), and the
problem files it names are bundled. The answers the examples quote are tested where they are computed
(test_problems, test_golden); this test keeps the README from drifting from the CLI."""

from __future__ import annotations

import glob
import re
import shlex
from pathlib import Path

import pytest
import typer.main

from vibcalc.cli import app

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"


def _examples() -> list[str]:
    """The command lines of the README's ``sh`` blocks that run vibcalc (continuation lines joined, ``uv run``
    dropped), each without its redirections."""
    text = README.read_text(encoding="utf-8")
    found: list[str] = []
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():
            part: list[str] = []
            redirected = False
            for word in [*shlex.split(line, comments=True), "|"]:
                if word in ("|", ";", "&&"):
                    if part[:2] == ["uv", "run"]:
                        part = part[2:]
                    if part[:1] == ["vibcalc"]:
                        found.append(shlex.join(part))
                    part, redirected = [], False
                elif word[:1] in "<>" or word[:2] in ("1>", "2>"):
                    redirected = True  # this word and the rest of this part are the shell's
                elif not redirected:
                    part.append(word)
    return found


EXAMPLES = _examples()


def test_the_readme_has_examples():
    assert len(EXAMPLES) > 30, len(EXAMPLES)  # the tour, forced response, sweeps, simulate, --expect, …


@pytest.mark.parametrize("line", EXAMPLES)
def test_a_readme_example_parses_as_the_cli_reads_it(line):
    words = shlex.split(line)[1:]
    group = typer.main.get_command(app)
    name, args = words[0], words[1:]
    commands = group.commands  # type: ignore[attr-defined]
    assert name in commands, f"{line}: no command {name!r}"
    with group.make_context("vibcalc", [name]) as parent:
        ctx = commands[name].make_context(name, list(args), parent=parent)
    for value in ctx.params.get("files") or []:
        if value.startswith("problems/"):
            assert glob.glob(str(ROOT / value)), f"{line}: {value} is not a bundled problem"


def test_the_readme_says_how_to_get_the_bare_command_before_its_first_use():
    text = README.read_text(encoding="utf-8")
    first_bare = min(
        block.start()
        for block in re.finditer(r"```sh\n(.*?)```", text, flags=re.S)
        if re.search(r"^vibcalc ", block.group(1), flags=re.M)
    )
    before = text[:first_bare]
    for way in ("uv run vibcalc", "source .venv/bin/activate", "uv tool install"):
        assert way in before, way
