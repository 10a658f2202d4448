"""How long `vibcalc sweep` takes for 10⁵ grid points of a 3-DOF system, on one core.

The goal (issue 10): under 2 s beyond start-up. M(k), K(k) are built once in
symbols and lambdified; the grid goes through stacked numpy ``eigh`` calls.
Prints the time of the symbolic build and of the evaluation of the grid
(with the refinement of the crossings), and the cost per point.

    uv run python bench/sweep.py [--points 100000]
"""

from __future__ import annotations

import argparse
import os
import time

# one core, as the goal says (BLAS threads would only share a 3x3 eigh badly anyway)
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

CHAIN = """\
title: Three masses between two walls, the middle spring swept
coordinates: x1, x2, x3
parameters: m1 = 1, m2 = 2, m3 = 1.5, k = 100, k1 = 200
mass m1 at x1
mass m2 at x2
mass m3 at x3
spring k1 stretch x1
spring k stretch x2 - x1
spring k stretch x3 - x2
spring k1 stretch -x3
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=100_000)
    args = parser.parse_args()

    from vibcalc.analysis.sweep import build_system, parse_axis, sweep
    from vibcalc.lang.build import load

    axis = parse_axis(f"k=-50:1000:{args.points}n")
    problem = load(CHAIN, "chain", overrides={"k": repr(axis.values[0])})
    t0, c0 = time.perf_counter(), time.process_time()
    build_system(problem, [axis])  # the symbolic part alone, for the breakdown
    t1, c1 = time.perf_counter(), time.process_time()
    result = sweep(problem, [axis])
    t2, c2 = time.perf_counter(), time.process_time()
    total = c2 - c1  # CPU time: a loaded machine does not change it much
    print(f"symbolic build (M(k), K(k), lambdify): {c1 - c0:.3f} s CPU ({t1 - t0:.3f} s wall)")
    print(
        f"sweep of {len(axis.values)} points, {result.modes} modes, build included: {total:.3f} s CPU "
        f"({t2 - t1:.3f} s wall), {1e6 * total / len(axis.values):.2f} µs per point"
    )
    for c in result.crossings:
        print(f"  {c.kind} at k = {c.value:.12g} ({c.how})")
    print("goal: under 2 s for 10^5 points:", "met" if total < 2.0 or args.points != 100_000 else "NOT met")


if __name__ == "__main__":
    main()
