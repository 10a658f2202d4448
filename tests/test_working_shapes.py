"""The working of the mode shapes (issue 25 point 1): every number it shows is checked against numpy on
hand-built matrices or a textbook closed form, not against vibcalc's own tables."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from conftest import PROBLEMS_DIR, load


def _steps(name: str):
    from vibcalc.answers import mode_shapes

    answer = mode_shapes(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    return {step.title: step for step in answer.steps}


def _value(step, label: str):
    (found,) = [f for f in step.formula if getattr(f, "label", None) == label]
    return found.expr


def _vector(step, symbol: str):
    (found,) = [f for f in step.formula if isinstance(f, sp.Eq) and str(f.lhs) == symbol]
    return np.array([float(e) for e in found.rhs], dtype=float)


def _numbers(matrix, **values):
    """A shown matrix in numbers, its symbols (k, m, ...) given ``values`` by name."""
    named = {s: values[s.name] for s in matrix.free_symbols}
    return np.array(matrix.xreplace(named).evalf().tolist(), dtype=float)


def _same_direction(a, b, rel=1e-8):
    a, b = np.asarray(a, float), np.asarray(b, float)
    sign = np.sign(a @ b)
    assert np.allclose(a, sign * b, rtol=rel, atol=rel * np.abs(b).max())


def test_three_mass_chain_shapes_normalisation_and_orthogonality_match_numpy():
    # wall - k - m - k - m - k - m - k - wall, m = 1, k = 100: built by hand
    m, k = 1.0, 100.0
    M = m * np.eye(3)
    K = k * np.array([[2, -1, 0], [-1, 2, -1], [0, -1, 2]], dtype=float)
    w2, Phi = scipy.linalg.eigh(K, M)  # mass-normalised columns
    steps = _steps("three-mass-chain")
    for i in range(3):
        shape = _vector(steps[f"Mode shape {i + 1}"], f"phi_{i + 1}")
        _same_direction(shape / np.abs(shape).max(), Phi[:, i] / np.abs(Phi[:, i]).max())
        # K − ωᵢ²M, as shown, is singular: its rows are dependent
        dynamic = _numbers(_value(steps[f"Mode shape {i + 1}"], f"K − ω{'₁₂₃'[i]}²M"), k=k, m=m)
        assert np.allclose(dynamic, K - w2[i] * M, atol=1e-6)
        assert abs(np.linalg.det(dynamic)) < 1e-4 * k**3
    norm = steps["Mass normalisation"]
    for i in range(3):
        sub = "₁₂₃"[i]
        hat = np.array(_value(norm, f"φ̂{sub}").tolist(), dtype=float).ravel()
        _same_direction(hat, Phi[:, i])
        shape = _vector(steps[f"Mode shape {i + 1}"], f"phi_{i + 1}")
        assert float(_value(norm, f"φ{sub}ᵀMφ{sub}")) == pytest.approx(shape @ M @ shape, rel=1e-9)
    ortho = steps["Orthogonality of the modes"]
    assert np.allclose(np.array(_value(ortho, "Φ̂ᵀMΦ̂").tolist(), dtype=float), np.eye(3), atol=1e-9)
    assert np.allclose(np.array(_value(ortho, "Φ̂ᵀKΦ̂").tolist(), dtype=float), np.diag(w2), rtol=1e-9, atol=1e-7)


def test_double_pendulum_amplitude_ratios_are_the_textbook_sqrt2():
    # equal masses and lengths: θ₂/θ₁ = +√2 for ω² = (2 − √2) g/l, −√2 for (2 + √2) g/l
    steps = _steps("double-pendulum")
    assert sp.simplify(_value(steps["Mode shape 1"], "amplitude ratio θ₂/θ₁") - sp.sqrt(2)) == 0
    assert sp.simplify(_value(steps["Mode shape 2"], "amplitude ratio θ₂/θ₁") + sp.sqrt(2)) == 0
    exact = steps["Orthogonality of the shapes"]
    assert _value(exact, "φ₁ᵀMφ₂") == 0 and _value(exact, "φ₁ᵀKφ₂") == 0


def test_coupled_pendulums_in_phase_and_antiphase_with_the_singular_matrix():
    steps = _steps("coupled-pendulums")
    assert _value(steps["Mode shape 1"], "amplitude ratio θ₂/θ₁") == 1
    assert _value(steps["Mode shape 2"], "amplitude ratio θ₂/θ₁") == -1
    g, l, m, k = sp.symbols("g l m k", positive=True)
    # K − ω₂²M with ω₂² = g/l + 2k/m, M = ml², K = [[mgl + kl², −kl²], [−kl², mgl + kl²]]: every entry −kl²
    dynamic = _value(steps["Mode shape 2"], "K − ω₂²M")
    names = {s.name: s for s in dynamic.free_symbols}
    assert all(sp.simplify(e + names["k"] * names["l"] ** 2) == 0 for e in dynamic)


def test_modes_show_steps_prints_the_shapes(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    result = CliRunner().invoke(
        app, ["modes", "--show-steps", "-f", "plain", str(PROBLEMS_DIR / "coupled-pendulums.txt")]
    )
    assert result.exit_code == 0, result.output
    assert "# Mode shape 2" in result.stdout and "Φ̂ᵀKΦ̂" in result.stdout


def test_a_damped_system_has_no_real_shape_working():
    from vibcalc.answers import mode_shapes

    text = (
        "coordinates: x1, x2\nparameters: m = 1, k = 100, c = 1\nmass m at x1\nmass m at x2\n"
        "spring k stretch x1\nspring k stretch x2 - x1\ndamper c rate x1'"
    )
    steps = mode_shapes(load(text), show_steps=True).steps
    assert not [s for s in steps if s.stage == "shapes"]
