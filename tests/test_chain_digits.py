"""Every printed digit of a long chain's frequencies is right (the assembled path's Rayleigh refinement).

A symmetric eigensolver's ω² is good to about eps·‖K‖ absolute, so the lowest of a 1000-mass chain
(ω²_max/ω²_min ≈ 4·10⁶) printed 0.0313845291137 against the exact 20 sin(π/2002) = 0.0313845291133. The
truths here are independent of vibcalc: the closed forms of the uniform chain, fixed-fixed
ω_j = 2√(k/m) sin(jπ/(2(N+1))) and fixed-free ω_j = 2√(k/m) sin((2j−1)π/(2(2N+1))), and, for a chain of
unequal masses and springs, a Sturm-sequence bisection of the exact tridiagonal M⁻¹K in 50-digit arithmetic.
(The fixed-fixed chain of 1000 masses and the 10,000-mass chain's lowest 10 are checked to every digit in
tests/test_assembled.py, which runs them already.)
"""

from __future__ import annotations

import mpmath
import pytest
from conftest import PROBLEMS_DIR

from vibcalc.answers.freq import frequencies
from vibcalc.lang.build import load

LOOP = (PROBLEMS_DIR / "spring-chain-loop.txt").read_text(encoding="utf-8")  # m = 1, k = 100, fixed-fixed

FIXED_FREE = """title: Chain of N masses hanging from one wall
parameters: N = 500, m = 0.3, k = 7.1
coordinates: x[1..N]
for i in 1..N: mass m at x[i]
spring k stretch x[1]
for i in 1..N-1: spring k stretch x[i+1] - x[i]
"""


def _omegas(text: str, n: int | None, modes: int | None = None) -> tuple[list[float], list[str]]:
    answer = frequencies(load(text, "chain.txt", overrides={"N": str(n)} if n else None), modes=modes)
    omegas = [md.omega for md in answer.findings.modal.modes]
    return omegas, answer.quiet("rad/s")


def _exact(kind: str, n: int, j: int, k: str, m: str) -> mpmath.mpf:
    with mpmath.workdps(40):
        angle = j * mpmath.pi / (2 * (n + 1)) if kind == "fixed-fixed" else (2 * j - 1) * mpmath.pi / (2 * (2 * n + 1))
        return 2 * mpmath.sqrt(mpmath.mpf(k) / mpmath.mpf(m)) * mpmath.sin(angle)


def _printed_right(printed: str, exact: mpmath.mpf) -> bool:
    """Whether a -q line (the digits its bound supports, trailing zeros kept) is the exact value rounded: within
    half a unit of its last digit (and a hair, 1e-14 relative, for a truth that sits on the boundary)."""
    exponent = int(printed.split("e")[1]) if "e" in printed else 0
    decimals = (len(printed.split("e")[0].split(".")[1]) if "." in printed else 0) - exponent
    with mpmath.workdps(40):
        unit = mpmath.mpf(10) ** -decimals
        return abs(mpmath.mpf(printed) - exact) <= unit / 2 + abs(exact) * mpmath.mpf("1e-14")


def _digits(printed: str) -> int:
    return len(printed.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))


@pytest.mark.parametrize(
    ("text", "kind", "n", "modes", "k", "m"),
    [
        (LOOP, "fixed-fixed", 200, None, "100", "1"),
        (FIXED_FREE, "fixed-free", 500, None, "7.1", "0.3"),
    ],
)
def test_a_long_chains_frequencies_match_the_closed_form_to_every_printed_digit(text, kind, n, modes, k, m):
    omegas, printed = _omegas(text, n, modes)
    assert len(omegas) == (modes or n)
    errors = [
        abs(float((mpmath.mpf(w) - _exact(kind, n, j, k, m)) / _exact(kind, n, j, k, m)))
        for j, w in enumerate(omegas, 1)
    ]
    assert max(errors[:10]) <= 1e-13, errors[:10]  # was 1.3e-11 at 500 fixed-free masses
    assert max(errors) <= 1e-13
    wrong = [(j, p) for j, p in enumerate(printed, 1) if not _printed_right(p, _exact(kind, n, j, k, m))]
    assert not wrong
    assert sum(_digits(p) >= 9 for p in printed) >= 0.9 * len(printed)  # the bound keeps most of the digits


MASSES, SPRINGS = ("0.4", "1", "2.5"), ("1.1", "0.5", "3", "0.7")  # in turn along the chain
UNEVEN_N = 300


def _uneven() -> str:
    """A fixed-fixed chain of UNEVEN_N masses, MASSES and SPRINGS in turn, written out element by element."""
    lines = ["title: Chain of unequal masses and springs between two walls", f"coordinates: x[1..{UNEVEN_N}]"]
    lines += [f"mass {MASSES[i % 3]} at x[{i + 1}]" for i in range(UNEVEN_N)]
    lines.append(f"spring {SPRINGS[0]} stretch x[1]")
    lines += [f"spring {SPRINGS[(i + 1) % 4]} stretch x[{i + 2}] - x[{i + 1}]" for i in range(UNEVEN_N - 1)]
    lines.append(f"spring {SPRINGS[UNEVEN_N % 4]} stretch -x[{UNEVEN_N}]")
    return "\n".join(lines) + "\n"


def _uneven_lowest(count: int) -> list[mpmath.mpf]:
    """The lowest ω of :func:`_uneven` from its numbers (in 50 digits), by bisection on the Sturm count of K − λM
    (the negative pivots of its LDLᵀ; K tridiagonal, M diagonal), in 50 digits."""
    n = UNEVEN_N
    with mpmath.workdps(50):
        mass = [mpmath.mpf(MASSES[i % 3]) for i in range(n)]
        springs = [mpmath.mpf(SPRINGS[i % 4]) for i in range(n + 1)]  # springs[i]: between x[i] and x[i+1]
        diagonal = [springs[i] + springs[i + 1] for i in range(n)]

        def below(lam):
            count, pivot = 0, mpmath.mpf(1)
            for i in range(n):
                pivot = diagonal[i] - lam * mass[i] - (springs[i] ** 2 / pivot if i else 0)
                count += pivot < 0
            return count

        out = []
        for j in range(1, count + 1):
            low, high = mpmath.mpf(0), mpmath.mpf(1)
            while below(high) < j:
                high *= 2
            for _ in range(140):
                middle = (low + high) / 2
                low, high = (middle, high) if below(middle) < j else (low, middle)
            out.append(mpmath.sqrt((low + high) / 2))
        return out


def test_an_uneven_chains_lowest_frequencies_match_an_exact_sturm_bisection():
    omegas, printed = _omegas(_uneven(), None)
    for w, p, exact in zip(omegas, printed, _uneven_lowest(3)):
        assert abs(float((mpmath.mpf(w) - exact) / exact)) <= 1e-13
        assert _printed_right(p, exact)
