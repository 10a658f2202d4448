"""One BLAS thread from every entry point (issue 20, point 5): the Python API and the tests as the
console script, unless the user chose a number; ``import vibcalc`` loads neither numpy nor threadpoolctl."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import PROBLEMS_DIR, ROOT

THREADS_AFTER_A_RUN = f"""
import json, sys
import vibcalc
loaded = sorted(m for m in ("numpy", "threadpoolctl") if m in sys.modules)
vibcalc.load({str(PROBLEMS_DIR / "pulley.txt")!r}).freq()
from threadpoolctl import threadpool_info
print(json.dumps([loaded, sorted({{i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}})]))
"""


def _run(**chosen: str) -> list:
    env = {
        k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
    }
    env.update(chosen)
    env["PYTHONPATH"] = str(ROOT / "src")
    done = subprocess.run(
        [sys.executable, "-c", THREADS_AFTER_A_RUN], capture_output=True, text=True, env=env, cwd=ROOT, timeout=300
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_the_api_runs_with_one_blas_thread_and_import_loads_no_numpy():
    loaded, threads = _run()
    assert loaded == []
    assert threads == [1]


def test_a_users_choice_of_threads_is_kept():
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: OpenBLAS gives one thread whatever is chosen")
    _, threads = _run(OPENBLAS_NUM_THREADS="2")
    assert threads == [2]
