"""How long `vibcalc sweep` takes for a Strutt diagram: the Floquet stability of x'' + (δ + ε cos t) x = 0
over a 61 × 26 grid (1586 monodromy matrices) with the tongues' boundaries refined, on one core.

Prints the CPU time of the grid and of the refinement, and the number of boundaries found.

    uv run python bench/strutt.py [--delta 61] [--eps 26]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

PROBLEM = Path(__file__).resolve().parent.parent / "problems" / "mathieu-strutt.txt"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--delta", type=int, default=61)
    parser.add_argument("--eps", type=int, default=26)
    args = parser.parse_args()

    import scipy.integrate  # noqa: F401  (its import is start-up, not the sweep)

    from vibcalc.analysis.sweep import build_system, floquet_grid, grid_points, load_swept, parse_axis, sweep

    axes = [parse_axis(f"delta=-1:5:{args.delta}n"), parse_axis(f"eps=0:5:{args.eps}n")]
    problem = load_swept(PROBLEM.read_text(), "strutt", {}, None, axes)
    c0 = time.process_time()
    system = build_system(problem, axes)
    c1 = time.process_time()
    floquet_grid(system, grid_points(axes))
    c2 = time.process_time()
    result = sweep(problem, axes)
    c3 = time.process_time()
    points = result.grid.shape[0]
    print(f"symbolic build: {c1 - c0:.3f} s CPU")
    print(f"grid of {points} monodromies: {c2 - c1:.3f} s CPU ({1e3 * (c2 - c1) / points:.2f} ms a point)")
    print(f"whole sweep (build, grid, {len(result.crossings)} boundaries refined): {c3 - c2:.3f} s CPU")


if __name__ == "__main__":
    main()
