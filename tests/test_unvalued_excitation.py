"""A forcing whose frequency w (or amplitude F0) has no value: the free vibration still has numbers.

Independent truths: the damped oscillator's ω_n = √(k/m), ζ = c/(2√(km)), ω_d = ω_n√(1 − ζ²), and the
steady amplitude X = F₀/√((k − mΩ²)² + (cΩ)²), all written here by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import load

from vibcalc.errors import VibcalcError

M, C, K, F0 = 1.0, 0.4, 4.0, 1.0

FORCED = """
coordinates: x
parameters: m = 1, c = 0.4, k = 4, F0 = 1, w
mass m at x
spring k stretch x
damper c rate x'
force F0*cos(w*t) on x
"""


def test_freq_gives_numbers_though_w_has_none():
    from vibcalc.answers import frequencies

    (mode,) = frequencies(load(FORCED)).modes
    omega_n = math.sqrt(K / M)
    zeta = C / (2 * math.sqrt(K * M))
    assert mode.omega == pytest.approx(omega_n, rel=1e-12)
    assert mode.zeta == pytest.approx(zeta, rel=1e-12)
    assert mode.omega_d == pytest.approx(omega_n * math.sqrt(1 - zeta**2), rel=1e-12)


def test_modes_and_verify_give_numbers_though_w_has_none():
    from vibcalc.answers import mode_shapes, verification

    (mode,) = mode_shapes(load(FORCED)).modes
    assert mode.omega == pytest.approx(math.sqrt(K / M), rel=1e-12)
    report = verification(load(FORCED), timeout=600)
    (check,) = report.checks
    assert report.passed is True
    assert check.simulated == pytest.approx(math.sqrt(K / M) * math.sqrt(1 - 0.1**2), rel=1e-6)


def test_response_sweeps_w_without_its_value():
    from vibcalc.analysis import Analysis
    from vibcalc.analysis.response import forced_response
    from vibcalc.mechanics import Mechanics

    r = forced_response(Analysis(Mechanics(load(FORCED))))
    w = np.array(r.omega)
    assert np.allclose(r.amplitude[0], F0 / np.sqrt((K - M * w**2) ** 2 + (C * w) ** 2), rtol=1e-12)
    assert r.omega[0] == pytest.approx(0.2) and r.omega[-1] == pytest.approx(20.0)  # a decade about ω_n = 2


def test_response_names_an_amplitude_without_value():
    from vibcalc.analysis import Analysis
    from vibcalc.analysis.response import forced_response
    from vibcalc.mechanics import Mechanics

    with pytest.raises(VibcalcError, match="need values for: F0") as caught:
        forced_response(Analysis(Mechanics(load(FORCED.replace("F0 = 1", "F0")))))
    assert "--set F0=..." in (caught.value.hint or "")


def test_verify_still_needs_what_the_free_vibration_uses():
    from vibcalc.answers import verification

    with pytest.raises(VibcalcError, match="missing: k ") as caught:
        verification(load(FORCED.replace("k = 4", "k")))
    assert "--set k=..." in (caught.value.hint or "")


def test_simulate_names_w_and_how_to_give_it(runner):
    from vibcalc.cli import app

    result = runner.invoke(app, ["simulate", "-", "--until", "1"], input=FORCED)
    assert result.exit_code == 1 and result.stdout == ""
    assert "missing: w" in result.stderr and "--set w=..." in result.stderr
