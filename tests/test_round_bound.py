"""Every digit ``freq`` prints of a lumped system's numeric ω is the exact value's, correctly rounded: each ω
carries a bound (:func:`vibcalc.analysis.modal.eigen.eigenvalue_bounds`, the pencil's residual bound) and
the table prints only the digits ω − bound and ω + bound share (the members' rule, answers.blocks.rounded).

The truth is independent of vibcalc: the N-link pendulum of equal masses and links has M_ij = N − max(i,j) + 1
(times m l²), K = diag(g (N − i + 1)) (times m g l), so ω² = λ g/l with λ the zeros of the Laguerre
polynomial L_N, refined here by Newton's method in mpmath at 50 digits. At N = 149 the old table printed
mode 84 as 34.95342979; the exact 34.95342979500… rounds to …80 (the N = 320 of the report: mode 291,
91.39771415 for 91.397714144995…). N = 40 and 100 the old code printed right; they check that the bound
holds and keeps the digits.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from conftest import PROBLEMS_DIR

from vibcalc.answers.freq import frequencies
from vibcalc.lang.build import load

PENDULUM = (PROBLEMS_DIR / "n-link-pendulum.txt").read_text(encoding="utf-8")  # m = 1, l = 1, g = 9.81


def _laguerre_omegas(n: int) -> list[mpmath.mpf]:
    """√(λ g/l) for the zeros λ of L_n: Golub–Welsch's Jacobi matrix for a start, Newton at 50 digits."""
    from scipy.linalg import eigvalsh_tridiagonal

    start = eigvalsh_tridiagonal(2.0 * np.arange(n) + 1, np.arange(1.0, n))
    out = []
    with mpmath.workdps(50):
        for x0 in start:
            x = mpmath.mpf(float(x0))
            for _ in range(100):
                step = mpmath.laguerre(n, 0, x) / -mpmath.laguerre(n - 1, 1, x)
                x -= step
                if abs(step) < mpmath.mpf(10) ** -40 * abs(x):
                    break
            out.append(mpmath.sqrt(x * mpmath.mpf("9.81")))
    return out


def _printed(value: float) -> str:
    return f"{value:.10g}"  # the text table's digits


def _correctly_rounded(printed: str, exact: mpmath.mpf) -> bool:
    """Whether ``printed`` is ``exact`` rounded to the digits it shows (within half a unit of its last one)."""
    mantissa = printed.split("e")[0].replace("-", "")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    with mpmath.workdps(50):
        return abs(mpmath.mpf(printed) - exact) <= mpmath.mpf(10) ** -decimals / 2


def _check(n: int) -> None:
    answer = frequencies(load(PENDULUM, "n-link-pendulum.txt", overrides={"N": str(n)}), timeout=900)
    table = next(block for block in answer.blocks("rad/s") if getattr(block, "key", None) == "modes")
    exact = _laguerre_omegas(n)
    wrong = [
        (row[0], _printed(row[2]), mpmath.nstr(w, 15))
        for row, w in zip(table.rows, exact, strict=True)
        if not _correctly_rounded(_printed(row[2]), w)
    ]
    assert not wrong
    for mode, w in zip(answer.modes, exact, strict=True):  # the bound holds, and keeps most of the digits
        assert abs(mpmath.mpf(mode.omega) - w) <= mode.omega_error
        assert mode.omega_error < 1e-9 * mode.omega
    digits = [len(_printed(row[2]).replace(".", "").lstrip("0")) for row in table.rows]
    assert sum(d >= 9 for d in digits) >= 0.9 * n


@pytest.mark.parametrize("n", [40, 100, 149])
def test_printed_pendulum_frequencies_are_the_exact_ones_rounded(n: int) -> None:
    _check(n)


@pytest.mark.slow
def test_the_320_link_pendulum_prints_only_right_digits() -> None:
    _check(320)
