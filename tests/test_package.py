"""The package as a user installs it: a wheel in a fresh venv, run outside the checkout.

The other tests run from the checkout, where ``problems/`` and ``docs/`` are at
hand; these catch a wheel that forgot them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from conftest import PROBLEMS, PROBLEMS_DIR, ROOT


def _uv() -> list[str]:
    found = shutil.which("uv")
    if found:
        return [found]
    return [sys.executable, "-m", "uv"]


def _clean_env() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH", "UV_PROJECT_ENVIRONMENT")}
    env["NO_COLOR"] = "1"
    return env


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh venv outside the checkout with the freshly built wheel installed; its bin/."""
    base = tmp_path_factory.mktemp("installed")
    dist = base / "dist"
    env = _clean_env()
    subprocess.run(
        [*_uv(), "build", "--wheel", "--out-dir", str(dist), str(ROOT)],
        check=True,
        capture_output=True,
        env=env,
        cwd=base,
        timeout=300,
    )
    wheels = list(dist.glob("vibcalc-*.whl"))
    assert len(wheels) == 1
    venv = base / "venv"
    subprocess.run(
        [*_uv(), "venv", "--python", sys.executable, str(venv)],
        check=True,
        capture_output=True,
        env=env,
        cwd=base,
        timeout=120,
    )
    python = venv / "bin" / "python"
    install = [*_uv(), "pip", "install", "--python", str(python), str(wheels[0])]
    # the dependencies are in uv's cache after `uv sync`; go to the index only if they are not
    done = subprocess.run([*install, "--offline"], capture_output=True, env=env, cwd=base, timeout=300)
    if done.returncode != 0:
        subprocess.run(install, check=True, capture_output=True, env=env, cwd=base, timeout=600)
    return venv / "bin"


def _run(bin_dir: Path, *args: str, input: str | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(bin_dir / "vibcalc"), *args],
        input=input,
        capture_output=True,
        text=True,
        env=_clean_env(),
        cwd=bin_dir.parent.parent,
        timeout=300,
    )


def test_installed_version(installed):
    from vibcalc import __version__

    done = _run(installed, "--version")
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"vibcalc {__version__}"


def test_installed_examples_list_every_bundled_problem(installed):
    done = _run(installed, "examples")
    assert done.returncode == 0, done.stderr
    listed = [line.split()[0] for line in done.stdout.splitlines()]
    assert listed == [p.stem for p in PROBLEMS]


def test_installed_example_pipes_into_freq(installed):
    shown = _run(installed, "examples", "pulley")
    assert shown.returncode == 0, shown.stderr
    assert shown.stdout == (PROBLEMS_DIR / "pulley.txt").read_text(encoding="utf-8")
    done = _run(installed, "freq", "-", "-q", input=shown.stdout)
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) == pytest.approx(14.142135623730951)  # the lecture note's Tutorial 2.1


@pytest.mark.parametrize("topic, path", [("format", "docs/format.md"), ("json", "docs/json.md")])
def test_installed_docs_print_the_references(installed, topic, path):
    done = _run(installed, "docs", topic)
    assert done.returncode == 0, done.stderr
    assert done.stdout == (ROOT / path).read_text(encoding="utf-8")


def test_installed_package_is_not_the_checkout(installed):
    code = "import vibcalc, sys; sys.stdout.write(vibcalc.__file__)"
    done = subprocess.run(
        [str(installed / "python"), "-c", code],
        capture_output=True,
        text=True,
        env=_clean_env(),
        cwd=installed.parent.parent,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    assert not Path(done.stdout).resolve().is_relative_to(ROOT)


def test_wheel_contents(installed):
    (wheel,) = (installed.parent.parent / "dist").glob("vibcalc-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for problem in PROBLEMS:
        assert f"vibcalc/problems/{problem.name}" in names
    for needed in (
        "vibcalc/docs/format.md",
        "vibcalc/docs/json.md",
        "vibcalc/schema.json",
        "vibcalc/lang/grammar.lark",
    ):
        assert needed in names
