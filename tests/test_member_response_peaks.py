"""The peaks of a member's ``response`` against the exact receptance of the continuum: a pinned beam
(EI = ρA = L = 1) with a tuned-mass damper at mid-span, forced at L/4. The truth is written here: the
pinned-pinned beam's closed-form Green's function, 1/(D⁴ − β⁴) = (1/2β²)(1/(D² − β²) − 1/(D² + β²)),

    α(x, a) = [sin βx sin β(L − a)/sin βL − sinh βx sinh β(L − a)/sinh βL] / (2β³EI),  x ≤ a,

(checked against the modal series Σ 2 sin nπx sin nπa/((nπ)⁴ − Ω²)), the damper's mass joined at L/2 by its
dynamic stiffness D = −mΩ²(k + iΩc)/(k + iΩc − mΩ²): w(L/2) = α(L/2, a)F/(1 + α(L/2, L/2)D). The
antisymmetric modes (nπ)², n even, have a node at L/2: no damper reaches them, and where the force and the
station move they are unbounded resonances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import load
from scipy.optimize import minimize_scalar

TMD = """title: pinned beam with a tuned-mass damper at mid-span, forced at L/4
coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = 0.05, k = 4, c = 0.05, F0 = 1, w = 5
beam b length L EI=EI rhoA=rhoA ends pinned pinned with force F0*cos(w*t) at L/4
mass m at z
spring k stretch z - b(L/2)
damper c rate z' - b(L/2)'
"""
M, K, C, A = 0.05, 4.0, 0.05, 0.25  # the damper's mass, spring, dashpot; the force's point


def receptance(x: float, a: float, omega):
    """w(x) of the pinned-pinned beam under a unit force cos(Ωt) at a (closed form, any x, a)."""
    x, a = (x, a) if x <= a else (a, x)
    b = np.sqrt(np.asarray(omega, dtype=float))  # β⁴ = ρAΩ²/EI
    with np.errstate(all="ignore"):
        trig = np.sin(b * x) * np.sin(b * (1 - a)) / np.sin(b)
        hyp = np.sinh(b * x) * np.sinh(b * (1 - a)) / np.sinh(b)
    return (trig - hyp) / (2 * b**3)


def truth(x: float, omega) -> np.ndarray:
    """w(x) of the beam with the damper at L/2 (complex); x = None: the damper's mass z."""
    w = np.asarray(omega, dtype=float)
    spring = K + 1j * w * C
    D = -M * w**2 * spring / (spring - M * w**2)
    middle = receptance(0.5, A, w) / (1 + receptance(0.5, 0.5, w) * D)
    if x is None:
        return spring * middle / (spring - M * w**2)
    return receptance(x, A, w) - receptance(x, 0.5, w) * D * middle


def series(x: float, a: float, omega: float, terms: int = 20000) -> float:
    n = np.arange(1, terms + 1)
    return float(np.sum(2 * np.sin(n * np.pi * x) * np.sin(n * np.pi * a) / ((n * np.pi) ** 4 - omega**2)))


@pytest.fixture(scope="module")
def answer():
    from vibcalc.answers.response import member_forced_response

    return member_forced_response(load(TMD))


def stations(answer) -> dict[str, float | None]:
    xs = answer.forced.stations
    names = answer.response.coordinates
    return {name: (xs[j] if j < len(xs) else None) for j, name in enumerate(names)}


def test_the_closed_form_receptance_is_the_modal_series():
    for x, a, omega in ((0.25, 0.25, 7.0), (0.5, 0.25, 60.0), (0.75, 0.5, 300.0), (0.5, 0.5, 1000.0)):
        assert float(receptance(x, a, omega)) == pytest.approx(series(x, a, omega), rel=1e-8, abs=1e-13)


def test_a_mode_no_damper_reaches_is_an_unbounded_resonance(answer):
    r = answer.response
    lo, hi = r.omega[0], r.omega[-1]
    for name, x in stations(answer).items():
        # the truth's poles: the beam modes (nπ)² where |w| grows as 1/(Ω − ωₙ) (10× from 1e-5 to 1e-6 off)
        poles = []
        for n in range(1, 40):
            wn = (n * math.pi) ** 2
            if lo < wn < hi:
                near, nearer = (abs(complex(truth(x, wn * (1 + d)))) for d in (1e-5, 1e-6))
                if nearer > 5 * near:
                    poles.append(wn)
        listed = [p for p in r.peaks if p.coordinate == name and not math.isfinite(p.amplitude)]
        assert [p.omega for p in listed] == pytest.approx(poles, rel=1e-5), name
        assert all(p.kind == "resonance" for p in listed)
        # no finite maximum is refined across a pole
        assert not any(
            p.kind in ("resonance", "peak") and math.isfinite(p.amplitude) and abs(p.omega - wn) < 0.01 * wn
            for p in r.peaks
            if p.coordinate == name
            for wn in poles
        ), name
    assert any(not math.isfinite(p.amplitude) for p in r.peaks if p.coordinate == "w(L/4)")
    assert not any(not math.isfinite(p.amplitude) for p in r.peaks if p.coordinate in ("w(L/2)", "z"))


def minima_of_truth(x: float | None, lo: float, hi: float) -> list[float]:
    """Every local minimum of |w(x)| in [lo, hi], from a grid 100 times finer than vibcalc's, refined."""
    grid = np.geomspace(lo, hi, 40000)
    a = np.abs(truth(x, grid))
    out = []
    for k in range(1, len(grid) - 1):
        if a[k] < a[k - 1] and a[k] <= a[k + 1]:
            found = minimize_scalar(
                lambda w: abs(complex(truth(x, w))),
                bounds=(grid[k - 1], grid[k + 1]),
                method="bounded",
                options={"xatol": 1e-12 * grid[k]},
            )
            out.append(float(found.x))
    return out


def test_every_local_minimum_is_listed_with_the_lumped_rule(answer):
    r = answer.response
    bounds = answer.forced.bounds.peaks
    lo, hi = r.omega[0], r.omega[-1]
    for name, x in stations(answer).items():
        truths = minima_of_truth(x, lo, hi)
        minima = ("minimum", "anti-resonance")
        listed = [(p, bounds[k]) for k, p in enumerate(r.peaks) if p.coordinate == name and p.kind in minima]
        assert len(listed) == len(truths), (name, [p.omega for p, _ in listed], truths)
        for (p, (omega_error, amplitude_error, _)), w in zip(listed, truths, strict=True):
            assert abs(p.omega - w) <= omega_error, (name, p.omega, w, omega_error)
            size = abs(complex(truth(x, w)))
            assert abs(p.amplitude - size) <= amplitude_error, (name, p.omega, p.amplitude, size)
            # the rule: 0 within its bound is an anti-resonance, any other minimum is a minimum
            assert (p.kind == "anti-resonance") == (p.amplitude <= amplitude_error), (name, p)
    # the damped dips the old half-amplitude rule left out (w(L/4) at 9.0 rad/s: 0.014 between 0.08 and 0.11)
    assert any(p.coordinate == "w(L/4)" and p.kind == "minimum" and 8.5 < p.omega < 9.5 for p in r.peaks)
