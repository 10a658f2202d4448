"""``--export`` destroys no file (issue 27, point 3): not the problem being read, not a read-only file,
not the permissions of the file it replaces, and no temporary file is left when the run is interrupted."""

from __future__ import annotations

import os
import shutil
import signal
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
from typer.testing import CliRunner

from vibcalc.cli import app

PULLEY = Path(__file__).resolve().parent.parent / "problems" / "pulley.txt"


def _export(problem: Path, target: Path):
    return CliRunner().invoke(app, ["freq", str(problem), "--export", str(target)])


def test_the_problem_file_is_never_the_export(tmp_path):
    problem = tmp_path / "pulley.csv"
    shutil.copy(PULLEY, problem)
    before = problem.read_bytes()
    done = _export(problem, problem)
    assert done.exit_code == 2, done.output
    assert "is the problem file being read" in done.output
    assert problem.read_bytes() == before


def test_a_link_to_the_problem_file_is_refused_too(tmp_path):
    problem = tmp_path / "pulley.csv"
    shutil.copy(PULLEY, problem)
    link = tmp_path / "link.csv"
    link.symlink_to(problem)
    before = problem.read_bytes()
    done = _export(problem, link)
    assert done.exit_code == 2, done.output
    assert problem.read_bytes() == before and link.is_symlink()


def test_a_read_only_file_is_not_replaced(tmp_path):
    target = tmp_path / "system.json"
    target.write_text("{}", encoding="utf-8")
    target.chmod(0o444)
    done = _export(PULLEY, target)
    assert done.exit_code == 2, done.output
    assert "is read-only" in done.output
    assert target.read_text(encoding="utf-8") == "{}"
    assert stat.S_IMODE(target.stat().st_mode) == 0o444


def test_a_replaced_file_keeps_its_permissions(tmp_path):
    target = tmp_path / "system.npz"
    target.write_bytes(b"old")
    target.chmod(0o600)
    done = _export(PULLEY, target)
    assert done.exit_code == 0, done.output
    assert stat.S_IMODE(target.stat().st_mode) == 0o600
    with np.load(target) as data:  # the new content, whole: M of the pulley is m + I_c/a²
        assert data["M"].shape == (1, 1) and data["M"][0, 0] > 0


def test_a_link_is_kept_and_the_file_it_names_is_written(tmp_path):
    real = tmp_path / "real.npz"
    real.write_bytes(b"old")
    link = tmp_path / "link.npz"
    link.symlink_to(real)
    done = _export(PULLEY, link)
    assert done.exit_code == 0, done.output
    assert link.is_symlink() and real.read_bytes() != b"old"


def _interrupted_write(tmp_path: Path, sig: signal.Signals) -> subprocess.CompletedProcess:
    """A real process with the console script's signal handling, signalled in the middle of the write."""
    script = textwrap.dedent(
        f"""
        import os, signal
        import vibcalc.__main__ as console
        from vibcalc.render import export

        signal.signal(signal.SIGINT, console._interrupted)
        signal.signal(signal.SIGTERM, console._interrupted)

        class System:
            coordinates, equilibrium, forcing = ["x"], [("x", 0.0)], None
            mass = damping = gyroscopic = stiffness = [[1.0]]
            state = [[0.0, 1.0], [-1.0, 0.0]]

        def npz(data, stream):  # half the file written, then the signal
            stream.write(b"PK" * 1000)
            stream.flush()
            os.kill(os.getpid(), signal.{sig.name})

        export._npz = npz
        export.arrays = lambda system: {{"M": [[1.0]]}}
        export.write_export(System(), {str(tmp_path / "system.npz")!r})
        """
    )
    return subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)


def test_an_interrupted_export_leaves_no_temporary_file(tmp_path):
    for sig in (signal.SIGINT, signal.SIGTERM):
        done = _interrupted_write(tmp_path, sig)
        assert done.returncode == 128 + sig, done.stderr
        assert os.listdir(tmp_path) == [], (sig.name, os.listdir(tmp_path))
