"""The Floquet monodromy stays under the run's deadline and copes with a stiff A(t) (issue 27, point 1).

The shaft with stationary dampers, its second damper along (1, 1): in the turning frame
q = (x, y), w = q' + Ω J q is the inertial velocity seen in the frame (J the quarter turn), the springs
are diagonal there, and the dampers, fixed in space, give D = c/2 wᵀ S(t) w with S = Rᵀ(e₁e₁ᵀ + n nᵀ)R,
R the rotation by Ωt, n = (1, 1)/√2. Lagrange's equations, by hand:

    m q'' + (2mΩJ + c S) q' + (K − mΩ² I + cΩ S J) q = 0,

whose monodromy the tests integrate with numpy and scipy's LSODA, apart from vibcalc.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from typer.testing import CliRunner

from vibcalc.analysis.periodic import monodromy
from vibcalc.cli import app
from vibcalc.runtime.deadline import Deadline, DeadlineExpired

SHAFT = (Path(__file__).resolve().parent.parent / "problems" / "shaft-stationary-dampers.txt").read_text()


OMEGA = 0.5


def _hand_multipliers(c: float, period: float, m: float = 1.0, kx: float = 4.0, ky: float = 1.0, Omega=OMEGA):
    from scipy.integrate import solve_ivp

    J = np.array([[0.0, -1.0], [1.0, 0.0]])
    K = np.diag([kx, ky])
    n = np.array([1.0, 1.0]) / math.sqrt(2)
    P = np.outer([1.0, 0.0], [1.0, 0.0]) + np.outer(n, n)

    def A(t):
        R = np.array([[math.cos(Omega * t), -math.sin(Omega * t)], [math.sin(Omega * t), math.cos(Omega * t)]])
        S = R.T @ P @ R
        damping = 2 * m * Omega * J + c * S
        stiffness = K - m * Omega**2 * np.eye(2) + c * Omega * S @ J
        return np.block([[np.zeros((2, 2)), np.eye(2)], [-stiffness / m, -damping / m]])

    columns = [
        solve_ivp(lambda t, y: A(t) @ y, (0, period), e, method="LSODA", rtol=1e-12, atol=1e-14).y[:, -1]
        for e in np.eye(4)
    ]
    return np.linalg.eigvals(np.array(columns).T)


def _vibcalc_multipliers(tmp_path: Path, c: float):
    text = SHAFT.replace("c = 0.2", f"c = {c}").replace("along (0, 1)", "along (1, 1)")
    path = tmp_path / "shaft.txt"
    path.write_text(text, encoding="utf-8")
    done = CliRunner().invoke(app, ["freq", "--json", str(path)])
    assert done.exit_code == 0, done.output
    floquet = json.loads(done.stdout)["floquet"]
    return np.array([complex(mu["re"], mu["im"]) for mu in floquet["multipliers"]]), floquet


def _same_multipliers(found, expected, atol):
    # as sets: the pairing that matches best
    best = min(
        itertools.permutations(range(len(expected))),
        key=lambda p: max(abs(found[i] - expected[j]) for i, j in enumerate(p)),
    )
    return max(abs(found[i] - expected[j]) for i, j in enumerate(best)) <= atol


@pytest.mark.parametrize("c", [0.2, 1000.0], ids=["explicit", "stiff"])  # c/m·T: 1.3 and 6400 against STIFF
def test_the_monodromy_gives_the_multipliers_of_the_hand_built_equations(tmp_path, c):
    found, floquet = _vibcalc_multipliers(tmp_path, c)
    # A(t) repeats after π/Ω; any whole multiple of it is a period the multipliers may be taken over
    turns = floquet["period_s"] / (math.pi / OMEGA)
    assert turns >= 1 and math.isclose(turns, round(turns), rel_tol=1e-12)
    assert _same_multipliers(found, _hand_multipliers(c, floquet["period_s"]), atol=1e-7)


def test_the_monodromy_stops_at_the_runs_deadline():
    t = sp.Symbol("t")
    M, C, K = sp.Matrix([[1]]), sp.Matrix([[0]]), sp.Matrix([[1 + sp.cos(t) / 2]])
    ticks = itertools.count()
    deadline = Deadline(1.0, clock=lambda: next(ticks) * 0.01)  # over after ~100 looks at the clock
    with pytest.raises(DeadlineExpired):
        monodromy(M, C, K, t, 2 * math.pi, deadline)
    # the same integration with time to spare finishes: what stopped it was the deadline
    assert monodromy(M, C, K, t, 2 * math.pi, Deadline(60.0)).shape == (2, 2)


def _via_solve_ivp(fun, t_end, y0, rtol, atol, crossings=()):
    """What the monodromy's non-stiff branch called before vibcalc.dop853 (scipy's solve_ivp, DOP853)."""
    from scipy.integrate import solve_ivp

    from vibcalc.dop853 import Run

    assert not crossings
    solution = solve_ivp(fun, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=atol)
    return Run(solution.status, solution.message, [], [], solution.y[:, -1], solution.nfev)


def _periodic_systems():
    t = sp.Symbol("t")
    a, q = sp.Rational(3, 2), sp.Rational(1, 4)
    yield "mathieu", (sp.Matrix([[1]]), sp.Matrix([[0]]), sp.Matrix([[a - 2 * q * sp.cos(2 * t)]])), math.pi
    yield (
        "damped mathieu",
        (sp.Matrix([[1]]), sp.Matrix([[sp.Rational(1, 10)]]), sp.Matrix([[1 + sp.cos(t) / 2]])),
        2 * math.pi,
    )
    # two masses, a pumped coupling spring, a damper on the second, and a mass that varies (a kapitza-like M(t))
    M = sp.Matrix([[2 + sp.sin(3 * t) / 4, 0], [0, 1]])
    C = sp.Matrix([[0, 0], [0, sp.Rational(1, 20)]])
    K = sp.Matrix([[3 + sp.cos(3 * t), -1 - sp.cos(3 * t)], [-1 - sp.cos(3 * t), 2 + sp.cos(3 * t)]])
    yield "two masses", (M, C, K), 2 * math.pi / 3


@pytest.mark.parametrize("name, matrices, period", list(_periodic_systems()), ids=lambda v: str(v)[:14])
def test_the_monodromy_is_solve_ivp_s_dop853_to_the_last_bit(monkeypatch, name, matrices, period):
    """The non-stiff monodromy is integrated by vibcalc.dop853 (no scipy.integrate import); it must be the
    very Φ(T) scipy's solve_ivp(method="DOP853") gave on the same flow, bit for bit."""
    import vibcalc.dop853

    t = sp.Symbol("t")
    ours = monodromy(*matrices, t, period)
    monkeypatch.setattr(vibcalc.dop853, "integrate", _via_solve_ivp)
    theirs = monodromy(*matrices, t, period)
    assert ours.shape == theirs.shape
    assert np.array_equal(ours, theirs), np.max(np.abs(ours - theirs))


def test_the_monodromy_of_constant_coefficients_is_the_rotation():
    """x'' + ω²x = 0: Φ(T) = [[cos ωT, sin ωT/ω], [−ω sin ωT, cos ωT]] (the closed form)."""
    t = sp.Symbol("t")
    w, T = 1.7, 2.3
    found = monodromy(sp.Matrix([[1]]), sp.Matrix([[0]]), sp.Matrix([[sp.Float(w) ** 2]]), t, T)
    exact = np.array([[math.cos(w * T), math.sin(w * T) / w], [-w * math.sin(w * T), math.cos(w * T)]])
    np.testing.assert_allclose(found, exact, rtol=0, atol=1e-10)


def test_freq_of_a_floquet_problem_imports_no_scipy_integrate():
    """The monodromy of the bundled Mathieu equation is vibcalc.dop853's: scipy.integrate (with scipy.optimize
    and scipy.special, ≈ 0.3 s of imports) is not loaded."""
    import subprocess
    import sys

    mathieu = Path(__file__).resolve().parent.parent / "problems" / "mathieu.txt"
    code = (
        "import sys\n"
        "from vibcalc import api\n"
        f"answer = api.load({str(mathieu)!r}).freq()\n"
        "print(answer.to_dict()['floquet']['stability'], 'scipy.integrate' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["unstable", "False"]  # the file sits in the principal tongue
