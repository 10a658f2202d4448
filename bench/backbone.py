"""The 1-DOF backbone's run time beyond start-up (issue 23, point 6: under 1 s); and the 2-DOF nonlinear normal modes'.

Times ``backbone_curve`` on the bundled pendulum and Duffing problems in this process, after one warm-up
run that pays the imports: the default table (10 amplitudes) and one amplitude; wall and CPU seconds (on a
loaded machine the CPU seconds are the figure). Run: ``uv run python
bench/backbone.py``.
"""

from __future__ import annotations

import time
from pathlib import Path

from vibcalc.answers import backbone_curve
from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parent.parent
CASES = (
    ("simple-pendulum.txt", None),
    ("simple-pendulum.txt", "theta=1.5"),
    ("duffing-hardening.txt", None),
    ("duffing-softening.txt", None),
    ("nnm-two-dof.txt", None),  # two DOF: the nonlinear normal modes by shooting (no goal in the issue)
    ("nnm-two-dof.txt", "x1=1"),
)


def main() -> None:
    text = (ROOT / "problems" / "simple-pendulum.txt").read_text(encoding="utf-8")
    backbone_curve(load(text, "warm-up"), amplitude=0.1)  # imports, lambdify's first use
    for name, amplitude in CASES:
        text = (ROOT / "problems" / name).read_text(encoding="utf-8")
        start, cpu = time.perf_counter(), time.process_time()
        answer = backbone_curve(load(text, name), amplitude=amplitude)
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        found = answer.backbone
        rows = sum(len(md.points) for md in found.modes) if hasattr(found, "modes") else len(found.points)
        print(f"{name:24} {amplitude or 'table':>10}  {rows:3d} amplitudes  {seconds:6.3f} s ({cpu:.3f} CPU s)")


if __name__ == "__main__":
    main()
