"""Time `vibcalc derive` (whole process) on N-link pendulums: the full
nonlinear equations of motion, tidied.

    uv run python bench/derive_pendulum.py [--n 2,5,10]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import pendulum  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", default="2,5,10")
    sizes = [int(n) for n in parser.parse_args().n.split(",")]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    folder = Path(tempfile.mkdtemp(prefix="vibcalc-derive-"))
    for n in sizes:
        path = folder / f"pendulum-{n}.txt"
        path.write_text(pendulum(n), encoding="utf-8")
        start = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "vibcalc", "derive", str(path), "--format", "plain"],
            capture_output=True,
            text=True,
            env=env,
            check=True,
        )
        elapsed = time.perf_counter() - start
        equations = [line for line in done.stdout.splitlines() if not line.startswith("#")]
        print(
            f"derive {n:>3}-link pendulum: {elapsed:6.2f} s, {len(equations)} equations, "
            f"{sum(map(len, equations))} characters",
            flush=True,
        )


if __name__ == "__main__":
    main()
