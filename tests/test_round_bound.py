"""Every digit ``freq`` prints of a lumped system's numeric ω is the exact value's, correctly rounded: each ω
carries a bound (:func:`vibcalc.numeric.eigen.eigenvalue_bounds`, the pencil's residual bound) and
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
from vibcalc.numeric.digits import shown_digits
from vibcalc.render.text import number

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
    return number(value, 10)  # the plain table's text, trailing zeros and all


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
    # every bounded digit is printed, trailing zeros too: the text's digits are the bound's (N = 40's mode 20,
    # 15.68317000, was printed 15.68317, as if it had seven)
    assert digits == [shown_digits(mode.omega, mode.omega_error) for mode in answer.modes]


@pytest.mark.parametrize("n", [40, 100, 149])
def test_printed_pendulum_frequencies_are_the_exact_ones_rounded(n: int) -> None:
    _check(n)


@pytest.mark.slow
def test_the_320_link_pendulum_prints_only_right_digits() -> None:
    _check(320)


def test_exact_entries_carry_no_rounding_term() -> None:
    """stiff-link's M and K (1, 100, 1e11) are floats exactly, so no rounding of the entries is bounded: the old
    bound counted one (eps·K ≈ 2e-5 on ω²) and printed ω₁ as 7.0711. The truth is the closed form
    ω² = K + k/2 ∓ √(K² + k²/4) (m = 1) in mpmath."""
    text = (PROBLEMS_DIR / "stiff-link.txt").read_text(encoding="utf-8")
    answer = frequencies(load(text, "stiff-link.txt"), timeout=900)
    table = next(block for block in answer.blocks("rad/s") if getattr(block, "key", None) == "modes")
    with mpmath.workdps(40):
        K, k = mpmath.mpf(10) ** 11, mpmath.mpf(100)
        root = mpmath.sqrt(K**2 + k**2 / 4)
        exact = [mpmath.sqrt(K + k / 2 - root), mpmath.sqrt(K + k / 2 + root)]
    for row, mode, w in zip(table.rows, answer.modes, exact, strict=True):
        assert abs(mpmath.mpf(mode.omega) - w) <= mode.omega_error
        assert _correctly_rounded(_printed(row[2]), w)
    assert len(_printed(table.rows[0][2]).replace(".", "")) >= 6


def test_a_decimal_entry_keeps_its_rounding_term() -> None:
    """k = 0.1 is no float: its rounding is bounded (the bound is larger than with k = 1/8, a float exactly)."""
    base = "coordinates: x\nparameters: m = 1, k = {}\nmass m at x\nspring k stretch x\n"
    decimal = frequencies(load(base.format("0.1"), "a.txt"), timeout=60).modes[0]
    dyadic = frequencies(load(base.format("0.125"), "b.txt"), timeout=60).modes[0]
    assert decimal.omega_error / decimal.omega > 1e-17
    assert dyadic.omega_error / dyadic.omega < decimal.omega_error / decimal.omega
