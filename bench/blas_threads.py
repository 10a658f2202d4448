"""CPU time of `vibcalc freq` on spring chains with one BLAS thread (vibcalc's default) and with OpenBLAS's own.

    uv run python bench/blas_threads.py            # chains of 100 and 300 masses
    uv run python bench/blas_threads.py --n 100,1000

Each run is a fresh process; the figure is its user + system CPU time (children included), the median of
``--repeat`` runs, so that a busy machine inflates both columns alike.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from problems import chain  # noqa: E402

VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def cpu_seconds(args: list[str], env: dict) -> float:
    """User + system CPU time of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(args, check=True, capture_output=True, env=env)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", default="100,300")
    parser.add_argument("--repeat", type=int, default=3)
    options = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="vibcalc-blas-"))
    base = {k: v for k, v in os.environ.items() if k not in VARIABLES}
    cores = os.cpu_count() or 1
    print(f"# CPU time of vibcalc freq [s], median of {options.repeat}; {cores} cores, load {os.getloadavg()[0]:.1f}")
    print(f"# {'masses':>6} {'1 thread':>9} {f'{cores} threads':>10}")
    for n in (int(x) for x in options.n.split(",")):
        path = folder / f"chain-{n}.txt"
        path.write_text(chain(n), encoding="utf-8")
        args = [sys.executable, "-m", "vibcalc", "freq", "-q", str(path)]
        one = statistics.median(cpu_seconds(args, base) for _ in range(options.repeat))
        many_env = {**base, **{name: str(cores) for name in VARIABLES}}
        many = statistics.median(cpu_seconds(args, many_env) for _ in range(options.repeat))
        print(f"  {n:>6} {one:>9.2f} {many:>10.2f}")


if __name__ == "__main__":
    main()
