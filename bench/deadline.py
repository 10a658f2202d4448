"""How far past ``--timeout`` a run that cannot finish in time ends (issue 27, point 1).

    uv run python bench/deadline.py [--timeout 5] [--chain-timeout 30]

Each case would run for a minute or more without the deadline over the whole run (the old figures are in
the issue). Wall time of the whole process (imports included, ~0.3-1 s), exit status and the error's code;
the promise is E301 within the limit plus a second of the run's start, which comes after the imports.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
N_LINK = str(ROOT / "problems" / "n-link-pendulum.txt")
CHAIN = str(ROOT / "problems" / "spring-chain-loop.txt")


def _case(args: list[str]) -> tuple[float, int, str]:
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "vibcalc", *args], capture_output=True, text=True, cwd=ROOT)
    wall = time.monotonic() - start
    code = next((w.strip("[]") for w in done.stderr.split() if w.startswith("[E")), "-")
    return wall, done.returncode, code + (" traceback!" if "Traceback" in done.stderr else "")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--timeout", type=float, default=5.0)
    parser.add_argument("--chain-timeout", type=float, default=30.0)
    args = parser.parse_args()
    t, tc = f"{args.timeout:g}", f"{args.chain_timeout:g}"
    cases = [
        ["derive", N_LINK, "--set", "N=100", "--timeout", t],
        ["derive", N_LINK, "--set", "N=60", "--timeout", t],
        ["freq", N_LINK, "--set", "N=60", "--timeout", t],
        ["freq", CHAIN, "--set", "N=3000", "--timeout", tc],
        ["derive", CHAIN, "--set", "N=3000", "--timeout", tc],
    ]
    print("| command | limit (s) | wall (s) | past the limit (s) | exit | code |")
    print("|---|---|---|---|---|---|")
    for case in cases:
        limit = float(case[-1])
        wall, rc, code = _case(case)
        shown = " ".join([case[0], Path(case[1]).name, *case[2:4]])
        print(f"| {shown} | {limit:g} | {wall:.2f} | {wall - limit:+.2f} | {rc} | {code} |", flush=True)


if __name__ == "__main__":
    main()
