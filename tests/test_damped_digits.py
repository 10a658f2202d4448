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

from pathlib import Path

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
    """A damped pair's row: ω, f, period (of the motion, 2π/ω_d), ζ, ω_d of s (Im s > 0)."""
    with mpmath.workdps(40):
        omega = abs(s)
        truths = [omega, omega / (2 * mpmath.pi), 2 * mpmath.pi / abs(s.imag), -s.real / omega, abs(s.imag)]
    for printed, truth in zip(row[2:7], truths):
        unknown = truth < 1e-4 or truth > 1e4  # "-": not one digit known (a tiny ω_d, its huge period)
        assert printed == "-" and unknown or _right(printed, truth), (row, printed, truth)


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
    for printed, truth in zip([*row[2:4], row[5]], [10, 10 / (2 * mpmath.pi), 1]):
        assert _right(printed, mpmath.mpf(truth)), (row, printed)
    assert row[4] == "-"  # it does not oscillate: no period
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


def _ziegler(P: str) -> str:
    """The bundled problems/ziegler-P10.txt (Ziegler's follower-force pendulum) with the load P."""
    text = (Path(__file__).parents[1] / "problems" / "ziegler-P10.txt").read_text()
    assert "P = 10\n" in text
    return text.replace("P = 10\n", f"P = {P}\n")


def _ziegler_lambdas(P: str) -> list:
    """λ = ω² of Ziegler's follower-force pendulum, linearised by hand: M = ml²[[3, 1], [1, 1]] (2m at the
    middle joint, m at the tip, absolute angles), the springs k[[2, −1], [−1, 1]] less the follower force's
    P·l·(θ₁ − θ₂) on θ₁: K = [[2k − Pl, Pl − k], [−k, k]] (not symmetric); the eigenvalues of M⁻¹K at 40 digits."""
    with mpmath.workdps(40):
        p = mpmath.mpf(P)
        M = mpmath.matrix([[3, 1], [1, 1]])
        K = mpmath.matrix([[20 - p, p - 10], [-10, 10]])
        values, _ = mpmath.eig(M**-1 * K)
        return [mpmath.mpc(v) for v in values]


# the flutter load P_c = (7/2 − √2)k/l = 20.857864376269049…: two frequencies meet, the digits drop near it
@pytest.mark.parametrize(
    "P", ["10", "25", "20", "20.8578", "20.857864376", "20.8578643762", "20.857864376269", "20.85786437627", "20.8579"]
)
def test_circulatory_frequencies_are_right_to_every_printed_digit(P):
    rows = _rows(_ziegler(P))
    lambdas = _ziegler_lambdas(P)
    with mpmath.workdps(40):
        flutter = abs(lambdas[0].imag) > 0
        assert [row[1] for row in rows] == (["flutter", "flutter-decaying"] if flutter else ["oscillatory"] * 2)
        for row, lam in zip(rows, sorted(lambdas, key=lambda v: v.real)):
            s = mpmath.sqrt(-lam)
            omega = abs(s)
            truths = [omega, omega / (2 * mpmath.pi), 2 * mpmath.pi / abs(s.imag), None, abs(s.imag)]  # T = 2π/ω_d
            truths.append(abs(s.real) if row[1] == "flutter" else None)
            for printed, truth in zip(row[2:8], truths):
                if printed != "-":
                    assert truth is not None and _right(printed, truth), (P, row, printed, truth)
    if P in ("20.857864376269", "20.85786437627"):  # within 1e-12 of P_c: only about the √ε digits are known
        assert all(len(row[2].replace(".", "")) <= 7 for row in rows), rows
    if P == "10":
        assert all(len(row[2].replace(".", "")) == 10 for row in rows), rows  # well apart: all ten digits


def _check_real_roots(row: list[str], roots: list) -> None:
    """A critically damped row against the exact roots (two real, a double one or a close complex pair): ω,
    f of each root's |s| (no period: it does not oscillate), and each printed part of the double root s = −ω
    near a root."""
    assert row[4] == "-", row
    with mpmath.workdps(40):
        for s in roots:
            omega = abs(s)
            for printed, truth in zip(row[2:4], [omega, omega / (2 * mpmath.pi)]):
                assert _right(printed, truth), (row, printed, truth)
        parts = row[8].split(",")
        assert len(parts) == 2
        for part, s in zip(parts, roots):
            assert _right(part, s), (row, part, s)


@pytest.mark.parametrize("delta", ["0", "1e-13", "-1e-13", "1e-14", "-1e-14", "1e-15", "-1e-15"])
@pytest.mark.parametrize(("m", "k"), [("1", "100"), ("2", "50"), ("0.001", "4e6")])
def test_near_critical_damping_is_right_to_every_printed_digit(m, k, delta):
    """c = 2√(km)(1 + δ): the roots s = ω(−ζ ± √(ζ² − 1)), ζ = 1 + δ, in closed form; a root pair the
    rounding cannot tell from a double one is printed as one critically damped mode, its digits from the
    double root's own bound (√ of the perturbation times the Jordan-chain constant)."""
    with mpmath.workdps(40):
        omega = mpmath.sqrt(mpmath.mpf(k) / mpmath.mpf(m))
        zeta = 1 + mpmath.mpf(delta)
        c = mpmath.nstr(2 * mpmath.sqrt(mpmath.mpf(k) * mpmath.mpf(m)) * zeta, 30)
        root = mpmath.sqrt(mpmath.mpc(zeta**2 - 1))
        roots = [omega * (-zeta + root), omega * (-zeta - root)]
    text = SDOF.replace("m = 1, k = 100", f"m = {m}, k = {k}").format(c=c)
    rows = _rows(text)
    zeta_exact = mpmath.mpf(c) / (2 * mpmath.sqrt(mpmath.mpf(k) * mpmath.mpf(m)))
    if rows[0][1] == "critically-damped":
        (row,) = rows
        _check_real_roots(row, sorted(roots, key=lambda s: -s.real))
        assert _right(row[5], zeta_exact), row
        assert len(row[2].replace(".", "")) >= 4, row  # a double root is known to about √ε: not to nothing
    else:
        assert delta != "0"
        for row in rows:
            if row[1] == "overdamped":
                assert any(_right(row[8], s) for s in roots), (row, roots)
                assert _right(row[5], zeta_exact), row
            else:
                _check_pair(row, max(roots, key=lambda s: s.imag))


CLASSICAL = """coordinates: x1, x2
parameters: alpha = {alpha}
mass 1 at x1
mass 1 at x2
spring 100 stretch x1
spring 100 stretch x2 - x1
damper 100*alpha rate x1'
damper 100*alpha rate x2' - x1'
"""


@pytest.mark.parametrize("alpha", ["0.5", "0.3236068", "0.32360679774997896964", "0.3"])
def test_classically_damped_chain_is_right_to_every_printed_digit(alpha):
    """C = αK on M = I, K = [[200, −100], [−100, 100]]: ωᵢ² = 50(3 ∓ √5), ζᵢ = αωᵢ/2 in closed form (α = 2/ω₁
    makes the first mode critically damped); every row, overdamped, critical or a pair, against the state
    matrix's eigenvalues at 40 digits and the closed-form ζ."""
    with mpmath.workdps(40):
        a = mpmath.mpf(alpha)
        omegas = [mpmath.sqrt(50 * (3 - mpmath.sqrt(5))), mpmath.sqrt(50 * (3 + mpmath.sqrt(5)))]
        zetas = [a * w / 2 for w in omegas]
    c = [mpmath.nstr(200 * a, 30), mpmath.nstr(-100 * a, 30), mpmath.nstr(100 * a, 30)]
    values = _eigenvalues([["1", "0"], ["0", "1"]], [[c[0], c[1]], [c[1], c[2]]], [["200", "-100"], ["-100", "100"]])
    rows = _rows(CLASSICAL.format(alpha=alpha))
    for row in rows:
        if row[1] == "overdamped":
            s = min(values, key=lambda v: abs(v - mpmath.mpf(row[8])))
            assert _right(row[8], s) and _right(row[9], -1 / s), (row, s)
            # the mode whose s² + 2ζωs + ω² = 0 the root solves
            (mode,) = [
                i
                for i in range(2)
                if abs(s * s + 2 * zetas[i] * omegas[i] * s + omegas[i] ** 2) < 1e-6 * omegas[i] ** 2
            ]
            assert _right(row[5], zetas[mode]), (row, zetas)
        elif row[1] == "critically-damped":
            near = sorted(values, key=lambda v: abs(v + mpmath.mpf(row[2])))[:2]
            _check_real_roots(row, sorted(near, key=lambda s: -s.real))
            assert _right(row[5], zetas[0]), (row, zetas)
        else:
            pairs = [v for v in values if v.imag > 0]
            _check_pair(row, min(pairs, key=lambda v: abs(abs(v) - mpmath.mpf(row[2]))))


def test_an_overdamped_zeta_has_its_own_bound_not_its_roots():
    """Just overdamped, c = 20.0000001: the roots are known to about 7e-9 (κ ≈ 5e4), but ζ = cosh(½ ln(s₁/s₂))
    hardly moves with them near ζ = 1: all ten of its digits are right (1.000000005), where the roots' bound
    gave eight."""
    rows = _rows(SDOF.format(c="20.0000001"))
    assert [row[1] for row in rows] == ["overdamped", "overdamped"]
    for row in rows:
        assert _right(row[5], mpmath.mpf("20.0000001") / 20), row
        assert len(row[5].replace(".", "")) == 10, row
        assert len(row[8].lstrip("-").replace(".", "")) < 10, row  # the roots themselves are known to fewer
