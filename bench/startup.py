"""Time `vibcalc --help` and `vibcalc --version` (whole process), median of N runs.

    uv run python bench/startup.py [--runs 15]

Target: under 100 ms; neither imports sympy nor numpy (a test checks that).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=15)
    runs = parser.parse_args().runs
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    for args in (["--help"], ["--version"]):
        command = [sys.executable, "-m", "vibcalc", *args]
        subprocess.run(command, capture_output=True, env=env)  # warm the bytecode cache
        times = []
        for _ in range(runs):
            start = time.perf_counter()
            subprocess.run(command, capture_output=True, env=env, check=True)
            times.append(time.perf_counter() - start)
        print(f"vibcalc {' '.join(args):<10} median {1000 * statistics.median(times):6.1f} ms "
              f"(min {1000 * min(times):.1f}, max {1000 * max(times):.1f}, {runs} runs)")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], env=env, check=True)
    print(f"bare python -c pass     {1000 * (time.perf_counter() - start):6.1f} ms (for scale)")


if __name__ == "__main__":
    main()
