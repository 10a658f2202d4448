"""Every printed digit of a damped mode is right, and a mode is called critically damped only where its
double root cannot be told from two (a new user's findings: c = 20.00001 for m = 1, k = 100 was printed as
the double root −10, −10, although its roots −9.990005 and −10.010005 are 0.2 % apart).

The truths are independent of vibcalc: the one-degree-of-freedom roots s = −ζω ± ω√(ζ² − 1) in closed form,
and, for the tuned-mass dampers and a chain with non-proportional damping, the eigenvalues of the state
matrix [[0, I], [−M⁻¹K, −M⁻¹C]] built here by hand and solved by mpmath at 40 digits. Each printed number of
the modes table (ω = |s|, f, the period, ζ = −Re s/|s|, ω_d = |Im s|, a real s, τ = −1/s) must be the truth
rounded to the digits shown, trailing zeros counted.
"""

from __future__ import annotations

import mpmath
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

SDOF = "coordinates: x\nparameters: m = 1, k = 100, c = {c}\nmass m at x\nspring k stretch x\ndamper c rate x'\n"

TMD = """coordinates: x, xa
parameters: m = 1, k = 100, ma = 0.05, ka = {ka}, ca = {ca}
mass m at x
mass ma at xa
spring k stretch x
spring ka stretch xa - x
damper ca rate xa' - x'
"""

CHAIN = """coordinates: x1, x2, x3
parameters: m1 = 1, m2 = 2, m3 = 1.5, k1 = 300, k2 = 200, k3 = 150, c1 = 3, c3 = 7
mass m1 at x1
mass m2 at x2
mass m3 at x3
spring k1 stretch x1
spring k2 stretch x2 - x1
spring k3 stretch x3 - x2
damper c1 rate x1'
damper c3 rate x3' - x1'
"""


def _eigenvalues(M, C, K) -> list:
    """The state matrix's eigenvalues at 40 digits (M, C, K as lists of decimal strings)."""
    with mpmath.workdps(40):
        m, c, k = (mpmath.matrix([[mpmath.mpf(v) for v in row] for row in x]) for x in (M, C, K))
        n = m.rows
        A = mpmath.zeros(2 * n, 2 * n)
        lower_k, lower_c = -(m**-1) * k, -(m**-1) * c
        for i in range(n):
            A[i, n + i] = 1
            for j in range(n):
                A[n + i, j], A[n + i, n + j] = lower_k[i, j], lower_c[i, j]
        values, _ = mpmath.eig(A)
        return [mpmath.mpc(v) for v in values]


def _tmd(ka: str, ca: str):
    M = [["1", "0"], ["0", "0.05"]]
    K = [[str(mpmath.mpf(100) + mpmath.mpf(ka)), f"-{ka}"], [f"-{ka}", ka]]
    C = [[ca, f"-{ca}"], [f"-{ca}", ca]]
    return _eigenvalues(M, C, K)


def _rows(text: str) -> list[list[str]]:
    result = CliRunner().invoke(app, ["freq", "-"], input=text)
    assert result.exit_code == 0, result.output
    rows, inside = [], False
    for line in result.stdout.splitlines():
        if line.startswith("#"):
            inside = line.startswith("# mode kind")  # the modes table, not the undamped one after it
        elif inside and line:
            rows.append(line.split())
    return rows


def _right(printed: str, truth) -> bool:
    """The printed number is the truth rounded to its digits: within half a unit of its last digit (and
    1e-14 relative, for a truth on the boundary)."""
    mantissa, _, exponent = printed.partition("e")
    decimals = (len(mantissa.split(".")[1]) if "." in mantissa else 0) - (int(exponent) if exponent else 0)
    with mpmath.workdps(40):
        unit = mpmath.mpf(10) ** -decimals
        return abs(mpmath.mpf(printed) - truth) <= unit / 2 + abs(truth) * mpmath.mpf("1e-14")


def _check_pair(row: list[str], s) -> None:
    """A damped pair's row: ω, f, period, ζ, ω_d of s (Im s > 0)."""
    with mpmath.workdps(40):
        omega = abs(s)
        truths = [omega, omega / (2 * mpmath.pi), 2 * mpmath.pi / omega, -s.real / omega, abs(s.imag)]
    for printed, truth in zip(row[2:7], truths):
        assert _right(printed, truth), (row, printed, truth)


@pytest.mark.parametrize("c", ["20.00001", "20.0001", "20.001"])
def test_just_overdamped_is_two_real_roots_to_every_printed_digit(c):
    rows = _rows(SDOF.format(c=c))
    with mpmath.workdps(40):
        zeta = mpmath.mpf(c) / 20
        roots = sorted([10 * (-zeta + mpmath.sqrt(zeta**2 - 1)), 10 * (-zeta - mpmath.sqrt(zeta**2 - 1))], reverse=True)
    assert [row[1] for row in rows] == ["overdamped", "overdamped"]
    for row, s in zip(rows, roots):
        assert _right(row[8], s), (row, s)  # the real eigenvalue
        assert _right(row[9], -1 / s), (row, s)  # its time constant
        assert _right(row[5], zeta), row  # ζ of the undamped mode both roots belong to


@pytest.mark.parametrize("c", ["19.999999", "19.99999", "19.9999", "18"])
def test_just_underdamped_is_an_oscillation_to_every_printed_digit(c):
    (row,) = _rows(SDOF.format(c=c))
    with mpmath.workdps(40):
        zeta = mpmath.mpf(c) / 20
        s = mpmath.mpc(-10 * zeta, 10 * mpmath.sqrt(1 - zeta**2))
    assert row[1] == "oscillatory"
    _check_pair(row, s)


def test_exactly_critical_is_one_double_root_and_its_digits_are_right():
    (row,) = _rows(SDOF.format(c="20"))
    assert row[1] == "critically-damped"
    for printed, truth in zip(row[2:6], [10, 10 / (2 * mpmath.pi), 2 * mpmath.pi / 10, 1]):
        assert _right(printed, mpmath.mpf(truth)), (row, printed)
    assert all(_right(part, mpmath.mpf(-10)) for part in row[8].split(","))


@pytest.mark.parametrize(
    ("ka", "ca"),
    [
        ("5", "0.98750395"),  # branches near their coalescence: two pairs, one with ω_d ≈ 3.9e-4
        ("5", "0.9875"),
        ("4.5351473922902494", "0.1212069124319385"),  # Den Hartog's optimum for μ = 0.05
    ],
)
def test_tuned_mass_damper_pairs_are_right_to_every_printed_digit(ka, ca):
    rows = _rows(TMD.format(ka=ka, ca=ca))
    pairs = sorted((s for s in _tmd(ka, ca) if s.imag > 0), key=abs)
    assert [row[1] for row in rows] == ["oscillatory", "oscillatory"]
    for row, s in zip(rows, pairs):
        _check_pair(row, s)


def test_non_proportional_chain_is_right_to_every_printed_digit():
    M = [["1", "0", "0"], ["0", "2", "0"], ["0", "0", "1.5"]]
    K = [["500", "-200", "0"], ["-200", "350", "-150"], ["0", "-150", "150"]]
    C = [["10", "0", "-7"], ["0", "0", "0"], ["-7", "0", "7"]]
    rows = _rows(CHAIN)
    pairs = sorted((s for s in _eigenvalues(M, C, K) if s.imag > 0), key=abs)
    assert len(rows) == 3
    for row, s in zip(rows, pairs):
        _check_pair(row, s)
        assert len(row[2].replace(".", "")) == 10  # a well-separated mode keeps the table's ten digits


def test_a_damped_single_degree_of_freedom_keeps_its_closed_form_shape():
    """One coordinate: the shape is 1 whatever the damping (it was dropped with the gyroscopic systems' shapes,
    which are complex null vectors of s²M + sG + K, not of K − ω²M)."""
    import json

    result = CliRunner().invoke(app, ["freq", "-", "--json"], input=SDOF.format(c="2"))
    (mode,) = json.loads(result.stdout)["modes"]
    assert [entry["expr"] for entry in mode["shape_closed_form"]] == ["1"]
