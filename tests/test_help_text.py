"""The console script's fast path (vibcalc/help_text.py) prints exactly what the typer app prints.

The stored text is compared with the app's own output at the same width, without colour, not on a
terminal, so that a change to a command's help fails here until ``uv run python docs/make_help.py`` is
run; each fast-path invocation is compared byte for byte with the app's, exit code and stream included,
and the fast path is checked to import neither typer nor sympy (and to step aside where it would differ).
"""

from __future__ import annotations

import importlib.util
import io
import os
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

from vibcalc import __version__, help_text
from vibcalc.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _app(args: list[str], monkeypatch, columns: int = 80) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of the typer app itself, in this process."""
    monkeypatch.setenv("COLUMNS", str(columns))
    monkeypatch.setenv("NO_COLOR", "1")
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(args)
    return code, out.getvalue(), err.getvalue()


def _console(args: list[str], columns: int = 80, **extra: str) -> subprocess.CompletedProcess:
    """The console script, a fresh process, output to pipes (not a terminal)."""
    env = {**os.environ, "COLUMNS": str(columns), "NO_COLOR": "1", "PYTHONIOENCODING": "utf-8", **extra}
    return subprocess.run([sys.executable, "-m", "vibcalc", *args], capture_output=True, env=env, timeout=120)


def test_the_stored_text_is_the_apps_help(monkeypatch):
    code, out, _ = _app(["--help"], monkeypatch)
    assert code == 0
    assert help_text.TEXT == out, "the app's --help changed: run `uv run python docs/make_help.py`"


def test_the_generator_writes_the_stored_text(monkeypatch):
    spec = importlib.util.spec_from_file_location("make_help", ROOT / "docs" / "make_help.py")
    assert spec is not None and spec.loader is not None
    make_help = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_help)
    _, out, _ = _app(["--help"], monkeypatch)
    stored = make_help.HELP_MODULE.read_text(encoding="utf-8")
    assert make_help.rewritten(stored, out) == stored


@pytest.mark.parametrize("args", [[], ["--help"], ["-h"], ["--version"], ["-V"]])
def test_the_fast_path_prints_what_the_app_prints(args, monkeypatch):
    code, out, err = _app(args, monkeypatch)
    done = _console(args)
    assert done.returncode == code
    assert done.stdout == out.encode("utf-8")
    assert done.stderr == err.encode("utf-8")
    if args in (["--version"], ["-V"]):
        assert done.stdout == f"vibcalc {__version__}\n".encode()


def test_the_fast_path_imports_no_typer_and_no_sympy():
    listing = (
        "import atexit, sys\n"
        "sys.argv = ['vibcalc', '--help']\n"
        "atexit.register(lambda: sys.stderr.write(repr(sorted(m for m in ('typer', 'click', 'rich', 'sympy', "
        "'numpy', 'vibcalc.cli') if m in sys.modules))))\n"
        "from vibcalc.__main__ import main\n"
        "main()\n"
    )
    env = {**os.environ, "COLUMNS": "80"}
    done = subprocess.run([sys.executable, "-c", listing], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0
    assert done.stderr.endswith("[]"), done.stderr


def test_a_narrow_terminal_gets_the_apps_own_wrapping(monkeypatch):
    code, out, _ = _app(["--help"], monkeypatch, columns=60)
    done = _console(["--help"], columns=60)
    assert done.returncode == code == 0
    assert done.stdout == out.encode("utf-8")
    assert out != help_text.TEXT  # the text is wrapped at 58 columns here: the app answered


def test_the_fast_path_steps_aside_where_it_would_differ(monkeypatch):
    monkeypatch.setenv("COLUMNS", "79")
    assert help_text.answer(["--help"]) is None
    monkeypatch.setenv("COLUMNS", "200")
    assert help_text.answer(["freq"]) is None
    assert help_text.answer(["--help", "freq"]) is None
    assert help_text.answer(["--version", "--help"]) is None


def test_a_shells_completion_is_the_apps():
    done = _console([], _VIBCALC_COMPLETE="complete_bash", COMP_WORDS="vibcalc fr", COMP_CWORD="1")
    assert b"freq" in done.stdout.split()
