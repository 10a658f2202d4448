"""The benchmark bicycle from its bodies (issue 21, point 6): derive, linearize and the eigenvalues at one
speed in vibcalc (target under 10 s), a 100-point speed sweep, and sympy.physics.mechanics' KanesMethod
build of the same bicycle timed in the same run.

vibcalc: ``problems/whipple-bicycle.txt`` loaded (the bodies, frames, points and the rolling rows built),
then ``freq`` at v = 5 (the numeric linearization and the eigenvalues), after one warm-up run on a small
problem that pays the imports; then ``sweep v=0:10:100n`` (which loads the file again), and ``verify`` at
v = 5 (the linearization again, then each mode released and Kane's equations integrated in numbers). The peer: sympy's
own test of the Meijaard et al. bicycle (sympy/physics/mechanics/tests/test_kane3.py, Kane's equations
and ``KanesMethod.linearize``), run to its linearized A matrix, then numpy's eigenvalues at v = 5. Wall and
CPU seconds (on a loaded machine the CPU seconds are the figure). Prints figures; not a test.

Run: ``uv run python bench/bicycle.py`` (``--no-peer`` skips the peer, which takes minutes).
"""

from __future__ import annotations

import inspect
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TABLE_2 = (-0.77534188219585 + 4.46486771378823j, -0.32286642900409, -14.07838969279820)


def _timed(fn):
    start, cpu = time.perf_counter(), time.process_time()
    value = fn()
    return value, time.perf_counter() - start, time.process_time() - cpu


def _vibcalc() -> None:
    import numpy as np

    import vibcalc

    vibcalc.load(ROOT / "problems" / "rolling-disc.txt").freq()  # warm-up: imports, first lambdify
    path = ROOT / "problems" / "whipple-bicycle.txt"
    problem, t_load, c_load = _timed(lambda: vibcalc.load(path))
    result, t_freq, c_freq = _timed(lambda: problem.freq(set={"v": 5}))
    roots = sorted(np.asarray(result.eigenvalues, dtype=complex), key=lambda s: (s.real, s.imag))
    error = max(min(abs(s - e) / abs(e) for s in roots) for e in TABLE_2)
    print(f"vibcalc  load (bodies, rolling rows)  {t_load:7.2f} s ({c_load:.2f} CPU s)")
    print(f"vibcalc  freq v=5 (linearize, eig)    {t_freq:7.2f} s ({c_freq:.2f} CPU s)")
    print(f"vibcalc  total                        {t_load + t_freq:7.2f} s ({c_load + c_freq:.2f} CPU s)")
    print("vibcalc  eigenvalues " + ", ".join(f"{s:.14g}" for s in roots) + f"  (Table 2 to {error:.1e})")
    sweep, t_sweep, c_sweep = _timed(lambda: vibcalc.load(path).sweep("v=0:10:100n"))
    found = [
        (c["kind"], c["value"]) for c in sweep.to_dict()["sweep"]["crossings"] if c["kind"] in ("stable", "unstable")
    ]
    print(f"vibcalc  sweep v=0:10:100n (load again) {t_sweep:5.2f} s ({c_sweep:.2f} CPU s): {found}")
    report, t_verify, c_verify = _timed(lambda: problem.verify(set={"v": 5}))
    errors = ", ".join(f"mode {c.index} {c.error:.1e}" for c in report.answer.checks if c.error is not None)
    print(f"vibcalc  verify v=5 (freq + each mode simulated) {t_verify:5.2f} s ({c_verify:.2f} CPU s): {errors}")


def _peer() -> None:
    import numpy as np
    from sympy.physics.mechanics.tests import test_kane3

    source = inspect.getsource(test_kane3.test_bicycle)
    source = source[source.index("def test_bicycle") : source.index("    # Precomputed for comparison")]
    namespace = dict(vars(test_kane3))
    exec(compile(source + "    return A, v\n", test_kane3.__file__, "exec"), namespace)  # sympy's own code
    (A, v), t_peer, c_peer = _timed(namespace["test_bicycle"])
    roots = np.linalg.eigvals(np.array(A.subs(v, 5), dtype=float))
    print(f"sympy    KanesMethod derive+linearize {t_peer:7.2f} s ({c_peer:.2f} CPU s)")
    print("sympy    eigenvalues " + ", ".join(f"{s:.14g}" for s in sorted(roots, key=lambda s: (s.real, s.imag))))


def main() -> None:
    _vibcalc()
    if "--no-peer" not in sys.argv[1:]:
        _peer()


if __name__ == "__main__":
    main()
