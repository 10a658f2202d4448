"""Start-up cost of vibcalc (whole process), with and without compiled bytecode.

    uv run python bench/startup.py [--runs 7] [--skip-installs]

Every figure is CPU time (user + system of the process and its children, ``os.wait4``), not wall time:
the machine is shared. Medians of N runs, and the smallest.

1. In the project's environment: `vibcalc --help`, `--version` and
   `freq -q problems/pulley.txt`, median of N runs (bytecode cache warm), beside the floor
   (`python -c "import sympy"`) and the same run with `PYTHONDONTWRITEBYTECODE=1` and no cached
   bytecode of vibcalc's own modules (an editable install: uv compiles only the dependencies).
2. Three fresh project environments (UV_PROJECT_ENVIRONMENT in a temporary
   directory): nothing compiled; uv's compile-bytecode setting on (it recompiles the
   whole environment at every `uv run`); and the README's set-up, `uv sync
   --compile-bytecode` once and then plain `uv run`. For each: the `uv sync` time, then
   `freq problems/pulley.txt` through `uv run` and called directly, with
   `PYTHONDONTWRITEBYTECODE=1` (containers, CI: nothing cached is ever written, so what
   was not compiled at install is compiled on every run) and with a writable cache.

Target: `--help` under 60 ms, importing neither typer nor sympy nor numpy (tests/test_help_text.py checks that
and that its text is the typer app's): the console script prints the app's stored text (vibcalc/help_text.py)
on a terminal of 80 columns or more; the row at 79 columns is the typer app answering.
The dependencies come from uv's cache; run `uv sync` first.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PULLEY = str(ROOT / "problems" / "pulley.txt")


def _uv() -> list[str]:
    found = shutil.which("uv")
    return [found] if found else [sys.executable, "-m", "uv"]


def _env(dont_write: bool, **extra: str) -> dict[str, str]:
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in ("PYTHONDONTWRITEBYTECODE", "VIRTUAL_ENV", "UV_COMPILE_BYTECODE")
    }
    if dont_write:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    env.update(extra)
    return env


def _time(command: list[str], env: dict[str, str], cwd: Path | str = ROOT) -> float:
    """CPU seconds (user + system) of the process and the children it waited for."""
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=cwd)
    _, status, usage = os.wait4(process.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise subprocess.CalledProcessError(os.waitstatus_to_exitcode(status), command)
    return usage.ru_utime + usage.ru_stime


def _median(command: list[str], env: dict[str, str], runs: int, cwd: Path | str = ROOT) -> tuple[float, float]:
    times = [_time(command, env, cwd) for _ in range(runs)]
    return statistics.median(times), min(times)


def _row(label: str, seconds: tuple[float, float] | float) -> None:
    if isinstance(seconds, tuple):
        print(f"  {label:<58} {seconds[0]:7.3f} s  (min {seconds[1]:.3f})")
    else:
        print(f"  {label:<58} {seconds:7.3f} s")


def project_env(runs: int) -> None:
    print("project environment (bytecode cache warm), CPU seconds:")
    for args in (["--help"], ["--version"], ["freq", "-q", PULLEY], ["freq", PULLEY]):
        command = [sys.executable, "-m", "vibcalc", *args]
        subprocess.run(command, capture_output=True, env=_env(False))  # warm the cache
        _row(
            "vibcalc " + " ".join(a if a != PULLEY else "problems/pulley.txt" for a in args),
            _median(command, _env(False), runs),
        )
    help_by_typer = [sys.executable, "-m", "vibcalc", "--help"]
    _row("vibcalc --help at 79 columns (typer answers)", _median(help_by_typer, _env(False, COLUMNS="79"), runs))
    _row("python -c 'import typer'", _median([sys.executable, "-c", "import typer"], _env(False), runs))
    _row("the floor: python -c 'import sympy'", _median([sys.executable, "-c", "import sympy"], _env(False), runs))
    _row("bare python -c pass (for scale)", _median([sys.executable, "-c", "pass"], _env(False), runs))
    with tempfile.TemporaryDirectory(prefix="vibcalc-source-") as scratch:
        # vibcalc's own modules with no bytecode (a copy of the sources), the dependencies' compiled as installed
        shutil.copytree(ROOT / "src", Path(scratch) / "src", ignore=shutil.ignore_patterns("__pycache__"))
        env = _env(True, PYTHONPATH=str(Path(scratch) / "src"))
        _row(
            "vibcalc freq -q pulley, PYTHONDONTWRITEBYTECODE=1",
            _median([sys.executable, "-m", "vibcalc", "freq", "-q", PULLEY], env, runs),
        )


def project_envs(runs: int) -> None:
    """The three ways to set up the project's environment, each in a fresh one.

    uv's compile-bytecode setting (``[tool.uv] compile-bytecode = true`` or ``UV_COMPILE_BYTECODE=1``)
    compiles the whole site-packages at every ``uv run``, not once (astral-sh/uv#12202): the set-up the
    README gives is ``uv sync --compile-bytecode`` once, then plain ``uv run``.
    """
    setups = (
        ("nothing compiled (uv sync, then uv run):", [], {}),
        (
            "compiled at every uv run (UV_COMPILE_BYTECODE=1, the old [tool.uv] setting):",
            [],
            {"UV_COMPILE_BYTECODE": "1"},
        ),
        ("the README's set-up (uv sync --compile-bytecode once, then uv run):", ["--compile-bytecode"], {}),
    )
    for title, sync_flags, extra in setups:
        with tempfile.TemporaryDirectory(prefix="vibcalc-bench-") as scratch:
            env = {**_env(False), "UV_PROJECT_ENVIRONMENT": str(Path(scratch) / "venv"), **extra}
            print("fresh project environment, " + title)
            _row("uv sync (dependencies from uv's cache)", _time([*_uv(), "sync", "--quiet", *sync_flags], env))
            direct = [str(Path(scratch) / "venv" / "bin" / "vibcalc"), "freq", PULLEY]
            through_uv = [*_uv(), "run", "--quiet", "vibcalc", "freq", PULLEY]
            dont_write = {**env, "PYTHONDONTWRITEBYTECODE": "1"}
            _row("uv run vibcalc freq pulley, PYTHONDONTWRITEBYTECODE=1", _median(through_uv, dont_write, runs))
            _row("     vibcalc freq pulley, PYTHONDONTWRITEBYTECODE=1", _median(direct, dont_write, runs))
            _row("uv run vibcalc freq pulley, cache writable: later runs", _median(through_uv, env, runs))
            _row("     vibcalc freq pulley, cache writable: later runs", _median(direct, env, runs))
            _row("uv run vibcalc --version", _median([*_uv(), "run", "--quiet", "vibcalc", "--version"], env, runs))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--skip-installs", action="store_true", help="only the project environment")
    args = parser.parse_args()
    project_env(args.runs)
    if not args.skip_installs:
        project_envs(args.runs)


if __name__ == "__main__":
    main()
