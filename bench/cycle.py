"""A 1-DOF limit cycle's run time beyond start-up (``vibcalc cycle``).

Times ``self_excited_oscillation`` on van der Pol at several μ (and Rayleigh at μ = 1) in this process,
after one warm-up run that pays the imports; wall and CPU seconds (on a loaded machine the CPU seconds
are the figure), and the turns of the return map integrated. Run: ``uv run python bench/cycle.py``.
"""

from __future__ import annotations

import time
from pathlib import Path

from vibcalc.answers import self_excited_oscillation
from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parent.parent
VAN_DER_POL = (ROOT / "problems" / "van-der-pol.txt").read_text(encoding="utf-8")
RAYLEIGH = "coordinates: x\nparameters: mu = 1\nmass 1 at x\nspring 1 stretch x\nforce mu*(x' - x'^3/3) on x\n"
CASES = (
    ("van der Pol mu = 0.1", VAN_DER_POL.replace("mu = 1", "mu = 0.1")),
    ("van der Pol mu = 1", VAN_DER_POL),
    ("van der Pol mu = 5", VAN_DER_POL.replace("mu = 1", "mu = 5")),
    ("Rayleigh mu = 1", RAYLEIGH),
)


def main() -> None:
    self_excited_oscillation(load(VAN_DER_POL, "warm-up"))  # imports, lambdify's first use
    for name, text in CASES:
        start, cpu = time.perf_counter(), time.process_time()
        found = self_excited_oscillation(load(text, name)).cycle
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        turns = found.shot.evaluations
        print(f"{name:22} T = {found.period:.9f}  {turns:3d} turns  {seconds:6.3f} s ({cpu:.3f} CPU s)")


if __name__ == "__main__":
    main()
