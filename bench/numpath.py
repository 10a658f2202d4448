"""The numeric route's floor: what a sympy-free `freq` of the N-link pendulum costs without its output.

    uv run python bench/numpath.py                  # N = 10, 40, 160, median of 3
    uv run python bench/numpath.py --n 10 --repeat 5

Each row is a fresh process's user + system CPU time and peak RSS (``os.wait4``, bench/issue_table.py's
``measure``), the median of ``--repeat`` runs, alternating: ``vibcalc freq`` of
``problems/n-link-pendulum.txt --set N=n`` (the general route, sympy), then the numeric route's pieces
alone — parse, :func:`vibcalc.numeric.reader.read`, :func:`vibcalc.numeric.energies.at` q = 0 and the
eigenvalues of M⁻¹K in numpy (no equilibrium search, no output: a floor, not an answer) — and the floors
``python -c "import sympy"`` and ``python -c "import numpy"``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from issue_table import measure  # noqa: E402

PY = sys.executable
PENDULUM = str(ROOT / "problems" / "n-link-pendulum.txt")

ROUTE = """
import sys
import numpy as np
from vibcalc.errors import Source
from vibcalc.lang.syntax import parse
from vibcalc.numeric.energies import at
from vibcalc.numeric.reader import read
problem = read(parse(Source("p", open(sys.argv[1]).read())), {"N": sys.argv[2]})
M, gradient, K = at(problem, np.zeros(len(problem.coordinates)))
L_inv = np.linalg.inv(np.linalg.cholesky(M))
print(np.sqrt(np.linalg.eigvalsh(L_inv @ K @ L_inv.T))[:3])
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, action="append", help="links (repeatable; default 10, 40, 160)")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    cases = {
        "import sympy": [PY, "-c", "import sympy"],
        "import numpy": [PY, "-c", "import numpy"],
    }
    for n in args.n or [10, 40, 160]:
        cases[f"vibcalc freq, N = {n}"] = [PY, "-m", "vibcalc", "freq", PENDULUM, "--set", f"N={n}"]
        cases[f"numeric route's floor, N = {n}"] = [PY, "-c", ROUTE, PENDULUM, str(n)]
    runs: dict[str, list[tuple[float | None, float]]] = {name: [] for name in cases}
    for _ in range(args.repeat):  # alternating, so a change of load falls on every row alike
        for name, command in cases.items():
            runs[name].append(measure(command, 3600))
    print(f"  {'case':<34} {'CPU s':>8} {'MB':>6}")
    for name, results in runs.items():
        cpus = [c for c, _ in results]
        shown = "failed" if any(c is None for c in cpus) else f"{statistics.median(c for c in cpus if c):.3f}"
        print(f"  {name:<34} {shown:>8} {max(mb for _, mb in results):>6.0f}", flush=True)


if __name__ == "__main__":
    main()
