"""A mode whose entries are not in phase (a gyroscopic whirl, non-proportional damping) is reported as signed
magnitudes with phases, φₖ = shapeₖ·e^(i·phaseₖ): the real part alone showed a circular whirl (1, i) as
(1, 0), a motion of x only. Checked against the eigenvectors of (s²M + sG + K)φ = 0 built by hand in numpy."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import load

W, k = 2.0, 9.0
# T = ½(x'² + y'²) + W(x y' − y x'), V = ½k(x² + y²): ẍ − 2Wẏ + kx = 0, ÿ + 2Wẋ + ky = 0
GYRO = (
    f"coordinates: x, y\nparameters: W = {W}, k = {k}\n"
    "kinetic (x'^2 + y'^2)/2 + W*(x*y' - y*x')\npotential k*(x^2 + y^2)/2\n"
)


def _phi(md):
    return np.asarray(md.shape, dtype=float) * np.exp(1j * np.radians(md.shape_phase_deg))


def test_a_whirl_has_equal_magnitudes_and_a_quarter_period_between_them():
    from vibcalc.answers import mode_shapes

    M, G, K = np.eye(2), np.array([[0.0, -2 * W], [2 * W, 0.0]]), k * np.eye(2)
    modes = mode_shapes(load(GYRO)).modes
    assert [md.omega for md in modes] == pytest.approx([np.sqrt(W**2 + k) - W, np.sqrt(W**2 + k) + W], rel=1e-12)
    for md in modes:
        assert np.abs(md.shape) == pytest.approx([1.0, 1.0], rel=1e-9)  # a circle, not x alone
        assert sorted(abs(p) for p in md.shape_phase_deg) == pytest.approx([0.0, 90.0], abs=1e-7)
        s = 1j * md.omega
        residual = (s**2 * M + s * G + K) @ _phi(md)
        assert np.max(np.abs(residual)) < 1e-8 * k


def test_non_proportional_damping_shapes_are_the_state_matrix_eigenvectors():
    from vibcalc.answers import mode_shapes

    # wall –k1– m1 –k2– m2, a damper c on m1 only: C M⁻¹K ≠ K M⁻¹C
    text = (
        "coordinates: x1, x2\nmass 1 at (x1, 0)\nmass 2 at (x2, 0)\nspring 150 stretch x1\n"
        "spring 50 stretch x2 - x1\ndamper 3 rate x1'\n"
    )
    M, K, C = np.diag([1.0, 2.0]), np.array([[200.0, -50.0], [-50.0, 50.0]]), np.diag([3.0, 0.0])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    s, vectors = np.linalg.eig(A)
    modes = mode_shapes(load(text)).modes
    for md in modes:
        [upper] = [e for e in md.eigenvalues if e.imag > 0]
        j = int(np.argmin(np.abs(s - upper)))
        v = vectors[:2, j]
        v = v / v[np.argmax(np.abs(v))]
        assert md.shape_phase_deg is not None
        assert np.max(np.abs(_phi(md) - v)) < 1e-9
        residual = (upper**2 * M + upper * C + K) @ _phi(md)
        assert np.max(np.abs(residual)) < 1e-7 * 200


def test_in_phase_shapes_have_no_phases_and_json_carries_them():
    from vibcalc.answers import frequencies, mode_shapes
    from vibcalc.render import RenderOptions, render

    undamped = (
        "coordinates: x1, x2\nmass 1 at (x1, 0)\nmass 1 at (x2, 0)\nspring 1 stretch x1\nspring 1 stretch x2 - x1\n"
    )
    assert all(md.shape_phase_deg is None for md in mode_shapes(load(undamped)).modes)
    options = RenderOptions(unit="rad/s", quiet=False, color=False, width=100)
    data = json.loads(render(frequencies(load(GYRO)), "json", options))
    for mode in data["modes"]:
        assert len(mode["shape_phase_deg"]) == 2
    data = json.loads(render(frequencies(load(undamped)), "json", options))
    assert all(mode["shape_phase_deg"] is None for mode in data["modes"])


def test_the_api_gives_the_complex_shape():
    import vibcalc

    result = vibcalc.parse(GYRO).modes()
    for mode in result.modes:
        phi = mode.shape_complex
        assert np.iscomplexobj(phi) and np.abs(phi) == pytest.approx([1.0, 1.0], rel=1e-9)


def test_to_pandas_gives_the_phases_beside_the_shapes():
    import vibcalc

    frame = vibcalc.parse(GYRO).modes().to_pandas()
    assert list(frame.columns[-4:]) == ["shape[x]", "shape[y]", "phase_deg[x]", "phase_deg[y]"]
    for _, row in frame.iterrows():
        phi = np.array([row["shape[x]"], row["shape[y]"]]) * np.exp(
            1j * np.radians([row["phase_deg[x]"], row["phase_deg[y]"]])
        )
        s = 1j * row["omega_rad_s"]
        M, G, K = np.eye(2), np.array([[0.0, -2 * W], [2 * W, 0.0]]), k * np.eye(2)
        assert np.max(np.abs((s**2 * M + s * G + K) @ phi)) < 1e-8 * k
