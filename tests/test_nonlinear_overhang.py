"""The default range of ``vibcalc response --nonlinear`` holds the whole resonance overhang, and a --to that
cuts one is said (issue: a hardening Duffing forced at w = 1 reported "no fold", one steady state at every
frequency, while three coexist on (1.44, 2)). The truths: the first-harmonic relation solved here with numpy
(the roots of the cubic in A²), solve_ivp simulations written here by hand, and the periodic response's exact
folds by shooting (tests/reference/duffing.py)."""

from __future__ import annotations

import numpy as np
import pytest
from reference import duffing

from vibcalc.answers import nonlinear_forced_response
from vibcalc.cli import main
from vibcalc.lang.build import load

# the hardening Duffing forced at w = 1: the default range is then 0.5 to 2, short of the upper fold
DUFFING = (
    "coordinates: x\nparameters: m = 1, k = 1, k3 = 1, c = 0.1, F0 = 0.5, w = 1\nmass m at x\n"
    "potential k*x^2/2 + k3*x^4/4\ndamper c rate x'\nforce F0*cos(w*t) on x\n"
)
M, K, K3, C, F = 1.0, 1.0, 1.0, 0.1, 0.5


def _amplitudes(w: float) -> list[float]:
    return duffing.amplitudes(w, M, K, K3, C, F)


def _folds() -> list[float]:
    return duffing.folds(lambda w: len(_amplitudes(w)), np.linspace(0.5, 3.0, 501))


def _periodic_folds() -> list[float]:
    """The exact folds of the periodic response (shooting, no harmonic truncation), highest first."""
    return sorted(duffing.periodic_folds(M, K, K3, C, F), reverse=True)


def _settled_amplitude(w: float, y0: list[float]) -> float:
    return duffing.settled_amplitude(w, y0, M, K, K3, C, F, periods=250)


def _at(w: float, curve, k: int) -> float:
    """The amplitude at ω = w between the curve's points k and k + 1 (linear interpolation)."""
    w0, w1 = curve.omega[k], curve.omega[k + 1]
    a0, a1 = curve.amplitude[0][k], curve.amplitude[0][k + 1]
    return a0 + (w - w0) / (w1 - w0) * (a1 - a0)


def _curve(**options):
    return nonlinear_forced_response(load(DUFFING, "test"), **options).nonlinear


def test_the_truth_three_steady_states_past_the_jump_up_fold():
    assert _folds() == pytest.approx([1.4378, 2.2047], abs=1e-3)  # the first-harmonic folds
    assert len(_amplitudes(1.8)) == 3
    # a simulation from rest lands on the lower state, one from the upper state stays there
    low = _settled_amplitude(1.8, [0.0, 0.0])
    A = _amplitudes(1.8)
    high = _settled_amplitude(1.8, [A[2], 0.0])
    assert low == pytest.approx(A[0], rel=0.05) and high == pytest.approx(A[2], rel=0.05)


def test_the_default_range_holds_the_whole_overhang():
    curve = _curve(points=60, harmonics=1)
    truth = _folds()
    assert sorted(f.omega for f in curve.folds) == pytest.approx(truth, rel=1e-6)
    assert max(curve.omega) > max(truth)  # the range reaches past the upper fold
    # at 1.8 the curve passes three times: the first-harmonic amplitudes, the middle one unstable
    w = np.array(curve.omega)
    crossings = [k for k in range(len(w) - 1) if (w[k] - 1.8) * (w[k + 1] - 1.8) < 0]
    assert len(crossings) == 3
    found = sorted(_at(1.8, curve, k) for k in crossings)
    assert found == pytest.approx(_amplitudes(1.8), rel=2e-2)


def test_with_five_harmonics_the_simulations_land_on_the_outer_branches():
    curve = _curve(points=60)
    # five harmonics against the untruncated periodic folds: 7e-8 off at the upper one (measured), 3e-11 below
    assert [f.omega for f in curve.folds] == pytest.approx(_periodic_folds(), abs=2e-7)
    w = np.array(curve.omega)
    stable_at = sorted(
        _at(1.8, curve, k)
        for k in range(len(w) - 1)
        if (w[k] - 1.8) * (w[k + 1] - 1.8) < 0 and curve.stable[k] and curve.stable[k + 1]
    )
    assert len(stable_at) == 2
    assert _settled_amplitude(1.8, [0.0, 0.0]) == pytest.approx(stable_at[0], rel=0.05)
    assert _settled_amplitude(1.8, [stable_at[1], 0.0]) == pytest.approx(stable_at[1], rel=0.05)


def test_a_to_that_cuts_the_overhang_is_said():
    curve = _curve(points=60, stop=2.0)
    assert [round(f.omega, 4) for f in curve.folds] == []
    assert curve.beyond == pytest.approx(_periodic_folds()[0], abs=1e-3)


def test_the_text_never_claims_one_steady_state(tmp_path, capsys):
    path = tmp_path / "duff.txt"
    path.write_text(DUFFING, encoding="utf-8")
    assert main(["response", str(path), "--nonlinear", "--points", "40", "--to", "2"]) == 0
    out = capsys.readouterr().out
    assert "one steady state at every frequency" not in out
    assert "turns back" in out and "2.21" in out
    assert main(["response", str(path), "--nonlinear", "--points", "40"]) == 0
    out = capsys.readouterr().out
    assert "one steady state at every frequency" not in out and "turns back" not in out


def test_fold_amplitudes_are_the_periodic_orbits_to_round_off():
    # a fold maximises Ω(c) along the branch, flat there (Ω − Ω* ∝ (c − c*)²): maximising Ω put the down fold's
    # amplitude 1.8e-8 off at 13 harmonics; the truth is the shooting fold's first harmonic, and at 13
    # harmonics the truncation is far below 1e-11 (residual 1e-7 of the forcing)
    curve = nonlinear_forced_response(load(DUFFING, "test"), harmonics=13).nonlinear
    for f in curve.folds:
        guess = min(_folds(), key=lambda w: abs(w - f.omega))
        w, amplitude = duffing.periodic_fold_amplitude(guess, f.amplitude[0], M, K, K3, C, F)
        assert f.omega == pytest.approx(w, rel=1e-12)
        assert f.amplitude[0] == pytest.approx(amplitude, rel=1e-11)
