"""Local workers (``sweep --jobs``) end with their parent, however it ends (issue 27, point 2).

Each test starts a real ``vibcalc sweep … --jobs 2`` whose grid takes far longer than the test,
waits until both workers are there, signals the main process alone (as a supervisor,
``subprocess.run(timeout=…)`` or the OOM killer does) and then asks: are the workers gone, and does a
reader of the pipe see its end? The waits are liveness bounds (how long to wait before calling it a
hang), not measurements: a pass never depends on how fast the machine is.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from vibcalc.runtime.parallel import process_mapper

GYRO = str(Path(__file__).resolve().parent.parent / "problems" / "gyroscopic-stabilised.txt")
PATIENCE = 120.0  # seconds before a condition that should come is called a hang


def _parent_of(pid: int) -> int | None:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = stat[stat.rindex(")") + 2 :].split()
    return None if fields[0] == "Z" else int(fields[1])  # a zombie has ended, only not been reaped


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and _parent_of(int(entry.name)) == pid:
            found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    return _parent_of(pid) is not None


def _until(condition, what: str) -> None:
    end = time.monotonic() + PATIENCE
    while not condition():
        if time.monotonic() > end:
            raise AssertionError(f"still waiting after {PATIENCE:.0f} s: {what}")
        time.sleep(0.05)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM, signal.SIGINT], ids=["KILL", "TERM", "INT"])
def test_the_workers_end_when_only_the_main_process_is_signalled(sig):
    sweep = subprocess.Popen(
        [sys.executable, "-m", "vibcalc", "sweep", GYRO, "Omega=0:3:1000000n", "--format", "tsv", "--jobs", "2"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        stdin=subprocess.DEVNULL,
    )
    read_to_end = threading.Event()

    def reader() -> None:  # what `| wc -c` does: read until every writer has let go of the pipe
        assert sweep.stdout is not None
        while sweep.stdout.read(65536):
            pass
        read_to_end.set()

    threading.Thread(target=reader, daemon=True).start()
    try:
        _until(lambda: len(_children(sweep.pid)) >= 2, "the sweep's two workers to start")
        workers = _children(sweep.pid)
        os.kill(sweep.pid, sig)
        sweep.wait(timeout=PATIENCE)
        _until(lambda: not any(_alive(w) for w in workers), f"workers {workers} to end after {sig.name}")
        _until(read_to_end.is_set, "the pipe's reader to see its end")
    finally:
        if sweep.poll() is None:
            sweep.kill()
            sweep.wait()


def test_a_worker_lets_go_of_stdout_and_watches_its_parent():
    """In a child of this test: after start_worker, fd 1 is /dev/null, and a parent pid that is not the
    child's parent (as after re-parenting) ends it at once."""
    child = subprocess.run(
        [
            sys.executable,
            "-c",
            "import os, sys\n"
            "from vibcalc.runtime.parallel import start_worker\n"
            "start_worker(os.getppid())\n"
            "sys.stderr.write(os.readlink('/proc/self/fd/1'))\n"
            "start_worker(os.getppid() + 1_000_000)\n"  # not its parent: as if it had died
            "sys.stderr.write(' still here')\n",
        ],
        capture_output=True,
        text=True,
        timeout=PATIENCE,
    )
    assert child.stderr == os.devnull
    assert child.returncode == 1


def test_the_pool_gives_results_in_order_and_tells_progress():
    told: list[float] = []
    assert process_mapper(2, told.append)(pow, [(2, k) for k in range(9)]) == [2**k for k in range(9)]
    assert told[0] == 0.0 and told[-1] == 1.0 and told == sorted(told) and len(told) == 10


def test_an_error_in_a_task_ends_the_map_with_that_error():
    with pytest.raises(ZeroDivisionError):
        process_mapper(2)(divmod, [(1, 1), (1, 0), (2, 1)])
