"""Reading input is under --timeout too (issue 27, point 1): a FIFO with no writer and a silent stdin
used to block forever, whatever --timeout said. Waiting uses no CPU, so they wait the run's wall-time
backstop (BACKSTOP × --timeout) and end with E301 and no traceback; a regular file, a FIFO whose writer
comes and a pipe that is written are read as before."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from vibcalc.runtime.deadline import BACKSTOP

PULLEY = Path(__file__).resolve().parent.parent / "problems" / "pulley.txt"
PATIENCE = 120  # a hang guard, not a measurement: the runs end after the backstop of --timeout 0.2
WAIT = f"{BACKSTOP * 0.2:g}"  # seconds of wall time a read waits under --timeout 0.2


def _vibcalc(*args: str, timeout: str = "0.2", **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", *args, "--timeout", timeout, "-q"],
        capture_output=True,
        text=True,
        timeout=PATIENCE,
        **kwargs,
    )


def _refused_in_time(done: subprocess.CompletedProcess, shown: str) -> None:
    assert done.returncode == 1, done.stderr
    assert (
        f"nothing came from {shown} within {WAIT} s, the run's wall-time backstop ({BACKSTOP:g} × --timeout) [E301]"
        in done.stderr
    )
    assert "Traceback" not in done.stderr
    assert done.stdout == ""


def test_a_fifo_with_no_writer_ends_at_the_timeout(tmp_path):
    fifo = tmp_path / "problem.fifo"
    os.mkfifo(fifo)
    _refused_in_time(_vibcalc(str(fifo), stdin=subprocess.DEVNULL), str(fifo))


def test_a_fifo_whose_writer_comes_is_read(tmp_path):
    fifo = tmp_path / "problem.fifo"
    os.mkfifo(fifo)

    def writer() -> None:
        with open(fifo, "w", encoding="utf-8") as handle:  # opens when the reader does
            handle.write(PULLEY.read_text(encoding="utf-8"))

    threading.Thread(target=writer, daemon=True).start()
    # the file's deadline covers its analysis too: 2 s of wall clock is too tight for that on a loaded machine
    done = _vibcalc(str(fifo), timeout="30", stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    assert float(done.stdout.split()[0]) == pytest.approx(14.1421356, rel=1e-8)


def test_a_silent_stdin_ends_at_the_timeout():
    read_end, write_end = os.pipe()  # the write end stays open and silent for the whole run
    try:
        _refused_in_time(_vibcalc("-", stdin=read_end), "standard input")
    finally:
        os.close(read_end)
        os.close(write_end)


def test_a_piped_stdin_is_read():
    done = _vibcalc("-", timeout="30", input=PULLEY.read_text(encoding="utf-8"))
    assert done.returncode == 0, done.stderr
    assert float(done.stdout.split()[0]) == pytest.approx(14.1421356, rel=1e-8)
