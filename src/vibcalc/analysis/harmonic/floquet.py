"""The stability of a periodic motion by its Floquet multipliers: the eigenvalues of the monodromy matrix
Φ(T) of the perturbation's equations M(t)p̈ + C(t)ṗ + K(t)p = 0, the coefficients the equations'
derivatives along the motion. Φ is integrated over one period by the classical Runge–Kutta scheme at a
fixed step in τ = Ωt (``STEPS`` a period), all the curve's points at once. Stable: every |μ| < 1.
"""

from __future__ import annotations

import math
from typing import Any

STEPS = 256  # Runge-Kutta steps a period


def multipliers(mass: Any, damping: Any, stiffness: Any, omega: Any) -> Any:
    """The Floquet multipliers of each motion: ``mass`` etc. of shape (P, n, n, 2S) at τ = 2πk/(2S) (the
    steps' ends and middles), ``omega`` (P,). Returns (P, 2n) complex, largest modulus first."""
    import numpy as np

    P, n, _, samples = mass.shape
    steps = samples // 2
    Minv = np.linalg.inv(np.moveaxis(mass, -1, 1))  # (P, 2S, n, n)
    A = np.zeros((P, samples, 2 * n, 2 * n))
    A[:, :, :n, n:] = np.eye(n)
    A[:, :, n:, :n] = -Minv @ np.moveaxis(stiffness, -1, 1)
    A[:, :, n:, n:] = -Minv @ np.moveaxis(damping, -1, 1)
    A /= np.asarray(omega, dtype=float)[:, None, None, None]  # d/dτ = (1/Ω) d/dt
    h = 2 * math.pi / steps
    Phi = np.broadcast_to(np.eye(2 * n), (P, 2 * n, 2 * n)).copy()
    for k in range(steps):
        A0, Am = A[:, 2 * k], A[:, 2 * k + 1]
        A1 = A[:, (2 * k + 2) % samples]
        k1 = A0 @ Phi
        k2 = Am @ (Phi + 0.5 * h * k1)
        k3 = Am @ (Phi + 0.5 * h * k2)
        k4 = A1 @ (Phi + h * k3)
        Phi = Phi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    mu = np.linalg.eigvals(Phi)
    order = np.argsort(-np.abs(mu), axis=1)
    return np.take_along_axis(mu, order, axis=1)
