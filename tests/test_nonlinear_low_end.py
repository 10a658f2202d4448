"""A softening spring's overhang leans to low frequencies: where the curve leaves the range at its low end
on it, ``vibcalc response --nonlinear`` follows it past that end until it turns back, and a --from that cuts
it is said (issue: the softening Duffing with k3 = 0.05 over 0.91..1.3 reported only the jump-up fold and
claimed a branch climbing towards a separatrix, while it turns back at ≈ 0.903 just past the end). The
truths: the first-harmonic relation solved here with numpy (the roots of the cubic in A²) and solve_ivp
simulations written here by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from reference import duffing

from vibcalc.answers import nonlinear_forced_response
from vibcalc.cli import main
from vibcalc.lang.build import load

# problems/duffing-forced-softening.txt with k3 = 0.05: the overhang stays well inside the separatrix
SOFT = (
    "coordinates: x\nparameters: m = 1, k = 1, k3 = 0.05, c = 0.05, F0 = 0.1, w = 0.9\nmass m at x\n"
    "potential k*x^2/2 - k3*x^4/4\ndamper c rate x'\nforce F0*cos(w*t) on x\n"
)
M, K, K3, C, F = 1.0, 1.0, -0.05, 0.05, 0.1  # K3 the cubic stiffness: m x'' + c x' + k x + K3 x³ = F cos ωt


def _amplitudes(w: float) -> list[float]:
    return duffing.amplitudes(w, M, K, K3, C, F)


def _folds() -> list[float]:
    return duffing.folds(lambda w: len(_amplitudes(w)), np.linspace(0.8, 1.1, 301))


def _settled_amplitude(w: float, y0: list[float]) -> float:
    return duffing.settled_amplitude(w, y0, M, K, K3, C, F, periods=300)


def _curve(**options):
    return nonlinear_forced_response(load(SOFT, "test"), **options).nonlinear


def test_the_truth_two_stable_steady_states_inside_the_overhang():
    low_fold, high_fold = _folds()
    assert 0.9 < low_fold < 0.91 < 0.93 < high_fold < 0.94  # the case: the fold just past --from 0.91
    A = _amplitudes(0.92)
    assert len(A) == 3
    # a simulation from rest lands on the lower state, one started on the upper state (its first-harmonic
    # phase: tan φ = cω / (k − mω² + ¾k₃A²)) stays there
    assert _settled_amplitude(0.92, [0.0, 0.0]) == pytest.approx(A[0], rel=0.05)
    lag = math.atan2(C * 0.92, K - M * 0.92**2 + 0.75 * K3 * A[2] ** 2)
    start = [A[2] * math.cos(lag), A[2] * 0.92 * math.sin(lag)]
    assert _settled_amplitude(0.92, start) == pytest.approx(A[2], rel=0.05)


def test_a_from_that_cuts_the_overhang_is_said_with_its_fold():
    curve = _curve(points=60, harmonics=1, start=0.91, stop=1.3)
    low_fold, high_fold = _folds()
    assert [f.omega for f in curve.folds] == pytest.approx([high_fold], rel=1e-6)
    assert curve.below == pytest.approx(low_fold, rel=1e-6)  # the fold past the low end, not a climb
    assert curve.beyond is None
    assert min(curve.omega) == 0.91  # the user's range is kept


def test_the_default_range_holds_the_softening_overhang():
    curve = _curve(points=60, harmonics=1)
    assert sorted(f.omega for f in curve.folds) == pytest.approx(_folds(), rel=1e-6)
    assert curve.below is None and curve.beyond is None
    assert min(curve.omega) < min(_folds()) / 1.1


def test_the_text_says_the_cut_and_claims_no_climb(tmp_path, capsys):
    path = tmp_path / "soft.txt"
    path.write_text(SOFT, encoding="utf-8")
    for fmt in ("plain", "markdown", "html"):
        assert (
            main(["response", str(path), "--nonlinear", "--points", "40", "--from", "0.91", "--to", "1.3", "-f", fmt])
            == 0
        )
        out = capsys.readouterr().out
        assert "turns back" in out and "0.90" in out and "--from below" in out, fmt
        assert "separatrix" not in out and "no fold" not in out, fmt


# a softening-then-hardening well (no separatrix): its overhang reaches below the default range's low end
QUINTIC = (
    "coordinates: x\nparameters: m = 1, k = 1, k3 = 2, k5 = 1.1, c = 0.02, F0 = 0.05, w = 1\nmass m at x\n"
    "potential k*x^2/2 - k3*x^4/4 + k5*x^6/6\ndamper c rate x'\nforce F0*cos(w*t) on x\n"
)


def _quintic_amplitudes(w: float) -> list[float]:
    """The first-harmonic amplitudes of x'' + 0.02x' + x − 2x³ + 1.1x⁵ = 0.05 cos ωt (x⁵'s first harmonic
    is (5/8)A⁵): the positive real roots u = A² of ((1 − ω² − (3/4)2u + (5/8)1.1u²)² + (0.02ω)²)u = 0.05²."""
    P = np.polynomial.polynomial
    g = [1 - w * w, -0.75 * 2, 0.625 * 1.1]
    poly = P.polyadd(P.polymul(P.polymul(g, g), [0, 1]), [-(0.05**2), (0.02 * w) ** 2])
    roots = np.roots(poly[::-1])
    return sorted(math.sqrt(r.real) for r in roots if abs(r.imag) < 1e-9 * abs(r) and r.real > 0)


def test_the_default_range_is_widened_below_a_low_overhang():
    truth = duffing.folds(lambda w: len(_quintic_amplitudes(w)), np.linspace(0.3, 2.0, 341))
    assert min(truth) < 0.5  # the default range (half the natural frequency up) would cut it
    curve = nonlinear_forced_response(load(QUINTIC, "test"), points=60, harmonics=1).nonlinear
    assert sorted(f.omega for f in curve.folds) == pytest.approx(truth, rel=1e-6)
    assert min(curve.omega) == pytest.approx(min(truth) / 1.1, rel=1e-6)  # 10 % below the lowest fold
    assert curve.below is None
