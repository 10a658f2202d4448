"""A damping coefficient and a mass periodic in t (issue 23, point 4) go to the Floquet analysis, as a
stiffness does: the multipliers against monodromy matrices integrated here by hand from the equations
m(t)x'' + (ṁ(t) + c(t))x' + kx = 0, Liouville's det Φ(T) = exp(−∫c/m dt), and the refusals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vibcalc.answers import frequencies
from vibcalc.errors import VibcalcError
from vibcalc.lang.build import load

DAMPER = (
    "coordinates: x\nparameters: m = 1, k = 1, c = {c}, eps = {eps}, W = {W}\nmass m at x\nspring k stretch x\n"
    "damper c*(1 + eps*cos(W*t)) rate x'\n"
)
MASS = (
    "coordinates: x\nparameters: m = 1, k = 1, eps = {eps}, W = {W}\nmass m*(1 + eps*cos(W*t)) at x\n"
    "spring k stretch x\n"
)


def _multipliers(mass, dmass, damping, W: float) -> np.ndarray:
    """The Floquet multipliers of m(t)x'' + (m'(t) + c(t))x' + x = 0 over T = 2π/W, largest first."""

    def rhs(t, y):
        return [y[1], -((dmass(t) + damping(t)) * y[1] + y[0]) / mass(t)]

    period = 2 * math.pi / W
    columns = [
        solve_ivp(rhs, (0, period), start, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
        for start in ([1.0, 0.0], [0.0, 1.0])
    ]
    mu = np.linalg.eigvals(np.array(columns).T)
    return mu[np.argsort(-np.abs(mu))]


def _floquet(text: str):
    return frequencies(load(text, "parametric")).findings.linear.floquet


@pytest.mark.parametrize(("c", "eps", "W"), [(0.1, 0.5, 2.0), (0.05, 0.9, 1.0), (0.2, 0.3, 3.0)])
def test_a_pulsating_damper_against_a_hand_monodromy_and_liouville(c, eps, W):
    floquet = _floquet(DAMPER.format(c=c, eps=eps, W=W))
    expected = _multipliers(lambda t: 1.0, lambda t: 0.0, lambda t: c * (1 + eps * math.cos(W * t)), W)
    assert floquet.period == pytest.approx(2 * math.pi / W, rel=1e-12)
    assert sorted(abs(m) for m in floquet.multipliers) == pytest.approx(sorted(np.abs(expected)), rel=1e-8)
    product = floquet.multipliers[0] * floquet.multipliers[1]
    assert product.real == pytest.approx(math.exp(-c * 2 * math.pi / W), rel=1e-8)  # ∫cos over a period = 0
    assert floquet.stability == "stable"


@pytest.mark.parametrize(
    ("eps", "W", "stability"), [(0.1, 2.0, "unstable"), (0.1, 3.0, "stable"), (0.3, 1.9, "unstable")]
)
def test_a_pulsating_mass_against_a_hand_monodromy(eps, W, stability):
    floquet = _floquet(MASS.format(eps=eps, W=W))
    expected = _multipliers(lambda t: 1 + eps * math.cos(W * t), lambda t: -eps * W * math.sin(W * t), lambda t: 0.0, W)
    assert sorted(abs(m) for m in floquet.multipliers) == pytest.approx(sorted(np.abs(expected)), rel=1e-8)
    assert floquet.stability == stability  # W = 2ω₀: the principal parametric resonance
    # the same system written as a kinetic energy
    kinetic = MASS.format(eps=eps, W=W).replace("mass m*(1 + eps*cos(W*t)) at x", "kinetic m*(1 + eps*cos(W*t))*x'^2/2")
    assert _floquet(kinetic).multipliers == pytest.approx(floquet.multipliers, rel=1e-9)


def test_a_mass_that_vanishes_at_some_time_is_refused_at_its_line():
    with pytest.raises(VibcalcError) as caught:
        load(MASS.format(eps=2, W=2), "vanishing")
    message = caught.value.args[0]
    assert "must be positive at every t" in message and caught.value.span.line == 3


def test_a_damping_growing_with_time_is_not_periodic():
    text = DAMPER.format(c=0.1, eps=1, W=1).replace("cos(W*t)", "t")
    with pytest.raises(VibcalcError, match="not periodically"):
        frequencies(load(text, "growing"))
