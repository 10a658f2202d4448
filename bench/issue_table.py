"""The table of issue 13: CPU time (and peak memory) of whole `vibcalc` processes, the peer in the same run.

    uv run python bench/issue_table.py                 # every row (several minutes; derive/verify are slow)
    uv run python bench/issue_table.py --only freq     # the freq rows
    uv run python bench/issue_table.py --timeout 60 --no-peer

Each figure is a fresh process's user + system CPU time (``os.wait4``), the median of ``--repeat`` runs,
after one warm-up run that fills the bytecode cache: CPU time, not wall time, so that a shared machine
(load ≈ 8 on 2 cores while this was written) inflates the figures less. The peer is
sympy.physics.mechanics (bench/freq_vs_peer.py's script) on the same system, timed the same way.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from freq_vs_peer import PEER  # noqa: E402

from problems import chain, pendulum  # noqa: E402


def measure(args: list[str], timeout: float) -> tuple[float | None, float]:
    """(CPU seconds, peak MB) of one process, from its own rusage; CPU None past the timeout or on failure."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
    deadline = time.monotonic() + timeout
    while True:
        pid, status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline:
            process.kill()
            os.wait4(process.pid, 0)
            return None, 0.0
        time.sleep(0.02)
    process.returncode = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    return (cpu if process.returncode == 0 else None), usage.ru_maxrss / 1024


def median_cpu(args: list[str], repeat: int, timeout: float) -> tuple[float | None, float]:
    runs = [measure(args, timeout) for _ in range(repeat)]
    cpus = [c for c, _ in runs]
    if any(c is None for c in cpus):
        return None, max(r for _, r in runs)
    return statistics.median(c for c in cpus if c is not None), max(r for _, r in runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", choices=["freq", "derive", "verify", "batch"], default=None)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=300.0)
    parser.add_argument("--no-peer", action="store_true")
    options = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="vibcalc-issue-"))
    peer = folder / "peer.py"
    peer.write_text(PEER, encoding="utf-8")
    vibcalc = [sys.executable, "-m", "vibcalc"]
    timeout = ["--timeout", "600"]  # the deadline must not cut a run the load slowed down

    def file(name: str, text: str) -> str:
        path = folder / name
        path.write_text(text, encoding="utf-8")
        return str(path)

    rows: list[tuple[str, str, list[str], list[str] | None]] = [
        ("freq", "1-DOF problem (pulley)", vibcalc + ["freq", "-q", "problems/pulley.txt"], None),
        (
            "freq",
            "10-link pendulum",
            vibcalc + ["freq", "-q", *timeout, file("p10.txt", pendulum(10))],
            [sys.executable, str(peer), "pendulum", "10"],
        ),
        ("freq", "40-link pendulum", vibcalc + ["freq", "-q", *timeout, file("p40.txt", pendulum(40))], None),
        ("freq", "80-link pendulum", vibcalc + ["freq", "-q", *timeout, file("p80.txt", pendulum(80))], None),
        ("freq", "160-link pendulum", vibcalc + ["freq", "-q", *timeout, file("p160.txt", pendulum(160))], None),
        (
            "freq",
            "chain of 100 masses",
            vibcalc + ["freq", "-q", *timeout, file("c100.txt", chain(100))],
            [sys.executable, str(peer), "chain", "100"],
        ),
        ("freq", "chain of 300 masses", vibcalc + ["freq", "-q", *timeout, file("c300.txt", chain(300))], None),
        ("freq", "chain of 1000 masses", vibcalc + ["freq", "-q", *timeout, file("c1000.txt", chain(1000))], None),
        ("derive", "derive 10-link pendulum", vibcalc + ["derive", *timeout, str(folder / "p10.txt")], None),
        ("derive", "derive 20-link pendulum", vibcalc + ["derive", *timeout, file("p20.txt", pendulum(20))], None),
        ("verify", "verify 10-link pendulum", vibcalc + ["verify", *timeout, str(folder / "p10.txt")], None),
        ("verify", "verify 40-mass chain", vibcalc + ["verify", *timeout, file("c40.txt", chain(40))], None),
        (
            "batch",
            "bundled problems, one call",
            vibcalc + ["freq", "-q", *sorted(str(p) for p in (ROOT / "problems").glob("*.txt"))],
            None,
        ),
    ]
    load = os.getloadavg()[0]
    print(f"# CPU time [s] of whole processes, median of {options.repeat}; load {load:.1f} on {os.cpu_count()} cores")
    print(f"# {'case':<28} {'vibcalc':>8} {'MB':>6} {'peer':>8} {'ratio':>7}")
    measure(vibcalc + ["freq", "-q", "problems/pulley.txt"], options.timeout)  # warm the bytecode cache
    for group, name, ours_args, peer_args in rows:
        if options.only and group != options.only:
            continue
        ours, mb = median_cpu(ours_args, options.repeat, options.timeout)
        theirs = None
        if peer_args and not options.no_peer:
            theirs, _ = median_cpu(peer_args, 1, options.timeout)
        ours_text = "timeout" if ours is None else f"{ours:.2f}"
        peer_text = "-" if not peer_args or options.no_peer else ("timeout" if theirs is None else f"{theirs:.2f}")
        ratio = f"{theirs / ours:.0f}x" if ours and theirs else "-"
        print(f"  {name:<28} {ours_text:>8} {mb:>6.0f} {peer_text:>8} {ratio:>7}", flush=True)


if __name__ == "__main__":
    main()
