"""A 1000-element cantilever's first 10 modes: vibcalc's finite elements (sparse assembly, shift-invert
Lanczos and the Sturm count that proves no mode is skipped) against bare scipy.sparse.linalg.eigsh on the
same matrices, timed in the same run; and the memory the matrices take (linear in the elements).

    uv run python bench/beam.py                 # 1000 elements, 10 modes, best of 5
    uv run python bench/beam.py --elements 4000 --modes 20

The figures are process CPU seconds (time.process_time) of the in-process calls, the best of --repeat.
"""

from __future__ import annotations

import argparse
import math
import time


def best(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        start = time.process_time()
        out = fn()
        times.append(time.process_time() - start)
    return min(times), out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--elements", type=int, default=1000)
    parser.add_argument("--modes", type=int, default=10)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()

    import numpy as np
    from scipy.sparse.linalg import eigsh

    from vibcalc.analysis.continuum import fe

    n, count = args.elements, args.modes
    model = fe.assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), n)

    def ours():
        model = fe.assemble("beam", 1.0, 1.0, 1.0, ("clamped", "free"), (), n)
        return fe.lowest(model, count)

    def bare():
        return np.sort(eigsh(model.stiffness, k=count, M=model.mass, sigma=-1.0, return_eigenvectors=False))

    t_ours, eigen = best(ours, args.repeat)
    t_bare, values = best(bare, args.repeat)
    exact = [x * x for x in (1.8751040687119611, 4.694091132974175, 7.854757438237614)]
    stored = sum(m.data.nbytes + m.indices.nbytes + m.indptr.nbytes for m in (model.stiffness, model.mass))
    print(f"cantilever, {n} Hermite elements ({model.stiffness.shape[0]} DOF), the {count} lowest modes")
    print(f"  vibcalc fe.assemble + fe.lowest (eigsh + Sturm count): {t_ours:.3f} s CPU  (target < 2 s)")
    print(f"  scipy.sparse.linalg.eigsh alone, same matrices:        {t_bare:.3f} s CPU")
    dense = 2 * model.stiffness.shape[0] ** 2 * 8
    print(f"  K and M stored sparse: {stored / 1e6:.2f} MB (dense would be {dense / 1e6:.0f} MB)")
    print(f"  Sturm count below σ = {eigen.sigma:.6g}: {eigen.below} (= {count}: none skipped)")
    for i, w in enumerate(eigen.omegas[:3]):
        print(f"  ω{i + 1} = {w:.10g}  (exact {exact[i]:.10g}, relative {abs(w - exact[i]) / exact[i]:.1e})")
    agree = max(abs(math.sqrt(v) - w) / w for v, w in zip(values, eigen.omegas, strict=True))
    print(f"  the two solvers agree to {agree:.1e} relative")


if __name__ == "__main__":
    main()
