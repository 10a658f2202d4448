"""Equilibrium, linearization and modal analysis on cases the library does not cover."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from conftest import PROBLEMS_DIR, load

from vibcalc import answers
from vibcalc.errors import VibcalcError


def test_velocity_dependent_force_acts_as_a_damper():
    damper = "coordinates: x\nparameters: m = 2, k = 200, c = 4\nmass m at x\nspring k stretch x\ndamper c rate x'\n"
    force = "coordinates: x\nparameters: m = 2, k = 200, c = 4\nmass m at x\nspring k stretch x\nforce -c*x' on x\n"
    a, b = answers.frequencies(load(damper)).modes[0], answers.frequencies(load(force)).modes[0]
    assert a.zeta == pytest.approx(4 / (2 * math.sqrt(200 * 2)))
    assert (b.omega, b.zeta) == pytest.approx((a.omega, a.zeta))


def test_negative_parameter_values_keep_symbolic_work_true():
    text = "coordinates: x\nparameters: m = 4, k = 400, P = -20\nmass m at x\nspring k stretch x\nforce P on x\n"
    result = answers.frequencies(load(text))
    assert result.findings.equilibrium.named()["x"].xreplace(
        {s: -20 for s in result.findings.equilibrium.named()["x"].free_symbols if s.name == "P"}
    ).xreplace({s: 400 for s in result.findings.equilibrium.named()["x"].free_symbols if s.name == "k"}) == sp.Rational(
        -1, 20
    )

    assert result.to_dict()["equilibrium"]["values"]["x"]["value"] == pytest.approx(-0.05)


def test_overdamped_mode():
    # ζ = 2.5 > 1: two real roots s = (−c ± √(c² − 4mk))/2m, each a mode of its own (not one merged
    # "mode" with ω = √(s₁s₂)), both with the one degree of freedom's ζ = c/(2√(km)) and ω_n = √(k/m)
    text = "coordinates: x\nparameters: m = 1, k = 100, c = 50\nmass m at x\nspring k stretch x\ndamper c rate x'\n"
    modes = answers.frequencies(load(text)).modes
    roots = sorted([(-50 + math.sqrt(2100)) / 2, (-50 - math.sqrt(2100)) / 2], key=abs)
    assert [md.kind for md in modes] == ["overdamped", "overdamped"]
    assert [md.eigenvalues[0].real for md in modes] == pytest.approx(roots, rel=1e-12)
    assert [md.time_constant for md in modes] == pytest.approx([-1 / s for s in roots], rel=1e-12)
    assert all(md.omega is None and md.closed_form is None for md in modes)
    assert [md.zeta for md in modes] == pytest.approx([50 / (2 * math.sqrt(100 * 1))] * 2, rel=1e-12)
    assert [md.omega_n for md in modes] == pytest.approx([math.sqrt(100 / 1)] * 2, rel=1e-12)


def test_singular_mass_matrix_is_a_clear_error():
    # y has neither inertia nor stiffness: nothing fixes it (a massless coordinate held by a spring is condensed)
    text = "coordinates: x, y\nparameters: m = 1, k = 1\nmass m at x\nspring k stretch x\npotential k*y^4\n"
    with pytest.raises(VibcalcError, match="no inertia and no stiffness along y"):
        answers.frequencies(load(text))


def test_dangling_massless_spring_carries_no_force():
    # y is massless and held only by the spring to x: it follows x, that spring stays unstretched, ω = √(k/m)
    text = "coordinates: x, y\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch y - x\nspring k stretch x\n"
    modes = answers.frequencies(load(text)).modes
    assert [md.kind for md in modes] == ["oscillatory", "massless"]
    assert modes[0].omega == pytest.approx(2.0, rel=1e-12)


def test_no_equilibrium_is_a_clear_error():
    text = "coordinates: x\nparameters: m = 1, F = 1\nmass m at x\nforce F on x\n"
    with pytest.raises(VibcalcError, match="no static equilibrium"):
        answers.frequencies(load(text))


def test_tilted_pendulum():
    # a pendulum pushed sideways by a constant force: tan(θ0) = F/(m g), ω² = √(g² + (F/m)²)/l
    text = (
        "coordinates: theta\nparameters: m = 1, l = 1, g = 9.81, F = 3\n"
        "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\n"
        "potential -F*P.x\n"
    )
    problem = load(text)
    result = answers.frequencies(problem)
    theta = float(sp.N(result.findings.equilibrium.named()["theta"].xreplace(problem.values)))
    assert theta == pytest.approx(math.atan(3 / 9.81))
    # ω² = (g/l)/cos θ0 for the tilted pendulum
    assert result.modes[0].omega == pytest.approx(math.sqrt(math.hypot(9.81, 3)))


def test_about_on_an_eliminated_coordinate_says_so():
    text = (
        "coordinates: x, theta\nparameters: m = 1, a = 1, k = 1\nmass m at x\nspring k stretch x\n"
        "constraint theta = x/a\nabout theta = 1\n"
    )
    with pytest.raises(VibcalcError, match="the constraint on line 5 eliminates"):
        answers.frequencies(load(text))


def test_time_dependent_stiffness_is_analysed_by_floquet_not_given_a_frequency():
    """A stiffness periodic in t (issue 23, point 4) has no natural frequency: the answer is the Floquet
    multipliers, which equal the eigenvalues of the monodromy of x'' + (2 + cos t) x = 0 integrated here."""
    import numpy as np
    from scipy.integrate import solve_ivp

    text = "coordinates: x\nparameters: m = 1, k = 1, w = 1\nmass m at x\nspring k*(2 + cos(w*t)) stretch x\n"
    import json

    from typer.testing import CliRunner

    from vibcalc.cli import app

    run = CliRunner().invoke(app, ["freq", "-", "--json"], input=text)
    assert run.exit_code == 0, run.stderr
    answer = json.loads(run.stdout)
    assert "modes" not in answer  # no natural frequency is claimed
    floquet = answer["floquet"]

    def rhs(t, y):
        return [y[1], -(2 + np.cos(t)) * y[0]]

    columns = [solve_ivp(rhs, (0, 2 * np.pi), e, rtol=1e-12, atol=1e-14).y[:, -1] for e in ([1, 0], [0, 1])]
    expected = np.sort_complex(np.linalg.eigvals(np.column_stack(columns)))
    got = np.sort_complex(np.array([complex(mu["re"], mu["im"]) for mu in floquet["multipliers"]]))
    assert np.allclose(got, expected, atol=1e-8)


def test_symbolic_limits_fall_back_to_numbers():
    """With values, the numbers come first: no symbolic limit changes the equilibria or the numbers."""
    from vibcalc.runtime.deadline import Deadline, Limits

    text = (
        "coordinates: theta\nparameters: m = 1, l = 2, g = 9.81\n"
        "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\n"
    )
    tiny = answers.frequencies(load(text), deadline=Deadline(60, Limits().none()))
    full = answers.frequencies(load(text))
    assert tiny.modes[0].omega == pytest.approx(math.sqrt(9.81 / 2), rel=1e-12)  # sqrt(g/l), by hand
    assert [e.numeric for e in tiny.findings.statics.equilibria] == [
        e.numeric for e in full.findings.statics.equilibria
    ]
    assert sorted(e.numeric["theta"] for e in full.findings.statics.equilibria) == pytest.approx([0.0, math.pi])


def test_numbers_first_when_solve_is_beyond_the_limits():
    """A spring pendulum in x, y whose statics are over the solve limit: both branches in numbers, a note."""
    from dataclasses import replace

    from vibcalc.runtime.deadline import Deadline, Limits

    text = (
        "coordinates: x, y\nparameters: m = 1, k = 100, L = 1, g = 9.81\nmass m at (x, y)\n"
        "spring k between O and (x, y) length L\ngravity g\n"
    )
    result = answers.frequencies(load(text), deadline=Deadline(60, replace(Limits(), solve_ops=0)))
    # y = -(L + mg/k) hanging, y = L - mg/k upside down (x = 0 for both)
    assert sorted(e.numeric["y"] for e in result.findings.statics.equilibria) == pytest.approx(
        [-1.0981, 0.9019], rel=1e-12
    )
    assert any(
        "closed forms" in n and "beyond the limits of symbolic work" in n for n in [note.text for note in result.notes]
    ), result.notes


def test_the_same_closed_forms_whatever_the_cpu_clock_says(monkeypatch):
    """The hoop's -acos(g/(Ω²R)) once depended on 0.3 s of CPU: with CPU clocks that race (each reading
    a second after the last, so every step would seem to take seconds), the answers are the same."""
    import itertools
    import time

    calm = answers.frequencies(load(PROBLEMS_DIR / "rotating-hoop.txt"))
    ticks = itertools.count()
    monkeypatch.setattr(time, "process_time", lambda: float(next(ticks)))
    monkeypatch.setattr(time, "perf_counter", lambda: float(next(ticks)))
    racing = answers.frequencies(load(PROBLEMS_DIR / "rotating-hoop.txt"))
    assert [str(e.values) for e in racing.findings.statics.equilibria] == [
        str(e.values) for e in calm.findings.statics.equilibria
    ]
    assert [str(md.closed_form) for md in racing.modes] == [str(md.closed_form) for md in calm.modes]
    assert "acos(g/(Omega**2*R))" in [str(v) for e in calm.findings.statics.equilibria for v in e.values.values()]


def test_modal_analysis_against_closed_forms():
    from vibcalc.analysis.modal.modes import modal_analysis

    # two equal masses, three equal springs: sqrt(k/m), sqrt(3k/m); shapes (1, 1), (1, -1)
    M, K = np.eye(2), np.array([[2.0, -1.0], [-1.0, 2.0]]) * 100
    modes = modal_analysis(M, K)
    assert [md.omega for md in modes] == pytest.approx([10.0, math.sqrt(300)])
    assert abs(modes[1].shape[0] + modes[1].shape[1]) < 1e-12
    for md in modes:
        assert md.shape_mass_normalised @ M @ md.shape_mass_normalised == pytest.approx(1.0)
    # rigid body and instability
    modes = modal_analysis(np.eye(2), np.diag([0.0, -4.0]))
    assert [md.kind for md in modes] == ["unstable", "rigid-body"]
    assert modes[0].growth_rate == pytest.approx(2.0)
    with pytest.raises(ValueError, match="singular"):
        modal_analysis(np.diag([1.0, 0.0]), np.eye(2))


def test_state_space_damped_single_dof():
    from vibcalc.analysis.modal.modes import modal_analysis

    (mode,) = modal_analysis(np.array([[2.0]]), np.array([[800.0]]), np.array([[8.0]]))
    wn, zeta = 20.0, 8.0 / (2 * math.sqrt(800 * 2))
    assert (mode.omega, mode.zeta, mode.omega_d) == pytest.approx((wn, zeta, wn * math.sqrt(1 - zeta**2)))


def test_an_exception_inside_sympy_falls_back_to_numbers_with_a_note(monkeypatch):
    import sympy

    def refuses(*args, **kwargs):
        raise NotImplementedError("no algorithm for this system")

    monkeypatch.setattr(sympy, "solve", refuses)
    # a pendulum under a constant moment: sin θ0 = M0/(m g l) is no snap-to value, so the closed form needs solve
    result = answers.frequencies(
        load(
            "coordinates: theta\nparameters: m = 1, l = 2, g = 9.81, M0 = 5\n"
            "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\npotential -M0*theta\n"
        )
    )
    assert any("failed (sympy raised NotImplementedError" in note for note in [note.text for note in result.notes]), (
        result.notes
    )
    # K = m g l cos θ0 = sqrt((m g l)^2 - M0^2), M = m l^2
    assert result.modes[0].omega == pytest.approx(math.sqrt(math.sqrt((9.81 * 2) ** 2 - 25) / 4), rel=1e-12)


def test_an_exception_in_the_characteristic_polynomial_leaves_numbers(monkeypatch):
    import sympy

    def refuses(*args, **kwargs):
        raise sympy.PolynomialError("not a polynomial")

    monkeypatch.setattr(sympy, "roots", refuses)
    from conftest import PROBLEMS_DIR

    result = answers.frequencies(load(PROBLEMS_DIR / "two-mass-three-springs.txt"))
    assert "the characteristic equation has no closed-form roots; frequencies are numeric" in [
        note.text for note in result.notes
    ]
    assert all(md.closed_form is None and md.omega > 0 for md in result.modes)


def test_the_analysis_in_a_worker_thread_gives_the_main_threads_answers():
    """Off the main thread every symbolic step runs in a forked child: same answers."""
    import threading

    from conftest import PROBLEMS_DIR

    problem = PROBLEMS_DIR / "pulley.txt"
    main = answers.frequencies(load(problem), show_steps=True)
    out = {}
    thread = threading.Thread(target=lambda: out.update(r=answers.frequencies(load(problem), show_steps=True)))
    thread.start()
    thread.join(120)
    worker = out["r"]
    assert [md.closed_form for md in worker.modes] == [md.closed_form for md in main.modes]
    assert [md.omega for md in worker.modes] == [md.omega for md in main.modes]
    assert [(s.title, str(s.formula)) for s in worker.steps] == [(s.title, str(s.formula)) for s in main.steps]
    assert worker.notes == main.notes


def test_a_spent_run_budget_is_an_error_for_people():
    from conftest import PROBLEMS_DIR

    with pytest.raises(VibcalcError, match="time budget of 0 s"):
        answers.frequencies(load(PROBLEMS_DIR / "pulley.txt"), timeout=0)


def test_equilibria_analysed_first_singular_marked_and_conditions():
    """Issue 9 item 6, spring pendulum in (r, theta), by hand: M = diag(m, m r^2) is singular at r = 0;
    at theta = pi, K = diag(k, -m g (l0 - m g/k)) is positive exactly when m g > k l0."""
    import sympy as sp

    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    text = (
        "coordinates: r, theta\nparameters: m, k, l0, g\n"
        "point P = (r*sin(theta), -r*cos(theta))\nmass m at P\nspring k stretch r - l0\ngravity g\n"
    )
    analysis = Analysis(Mechanics(load(text)))
    found = analysis.equilibria
    assert found[0].chosen and found[0].stability == "stable"
    singular = [e for e in found if e.values[sp.Symbol("r", real=True)] == 0]
    assert singular and all(e.stability == "singular" for e in singular)
    (upright,) = [e for e in found if e.values[sp.Symbol("theta", real=True)] == sp.pi]
    assert upright.stability == "conditional"
    names = {str(s): s for s in upright.condition.free_symbols}
    for m, k, l0, g, stable in [(1, 100, 0.05, 9.81, True), (1, 100, 0.2, 9.81, False)]:
        point = {names["m"]: m, names["k"]: k, names["l0"]: l0, names["g"]: g}
        assert bool(upright.condition.xreplace(point)) is (m * g > k * l0) is stable


def test_stability_condition_on_a_turning_rod():
    """A bead on a spring along a rod turning at Omega: V_eff = k x^2/2 - m Omega^2 x^2/2, stable iff k > m Omega^2."""
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    text = (
        "coordinates: x\nparameters: m, k, Omega\n"
        "point P = (x*cos(Omega*t), x*sin(Omega*t))\nmass m at P\nspring k stretch x\n"
    )
    (eq,) = Analysis(Mechanics(load(text))).equilibria
    assert eq.stability == "conditional"
    names = {str(s): s for s in eq.condition.free_symbols}
    assert bool(eq.condition.xreplace({names["m"]: 1, names["k"]: 5, names["Omega"]: 2})) is True
    assert bool(eq.condition.xreplace({names["m"]: 1, names["k"]: 3, names["Omega"]: 2})) is False


def test_a_coordinate_inside_sin_and_outside_is_not_wrapped_as_an_angle():
    """β in sin(β) and in β²: its equilibria are not 2π-periodic, so no root may be wrapped by 2π.
    By hand: V = −1000(β + 100) + β² + 50 sin²β, so every equilibrium has −1000 + 2β + 50 sin 2β = 0."""
    import math

    from vibcalc.answers import frequencies
    from vibcalc.lang.build import load

    text = (
        "coordinates: beta\nparameters: m1 = 1.5, m2 = 10, g3 = 100\nmass m1 at (0, beta)\n"
        "spring 100 stretch sin(beta)\nspring 1 between (0, beta) and (beta, 0)\nmass m2 at beta + 100\n"
        "gravity g3 along beta\n"
    )
    report = frequencies(load(text, "p.txt"))
    for eq in report.findings.statics.equilibria:
        beta = float(next(iter(eq.values.values())))
        assert abs(-1000 + 2 * beta + 50 * math.sin(2 * beta)) < 1e-6 * 1000


def test_closed_forms_not_sought_where_solve_cannot_finish(monkeypatch):
    """F·cosθ − mg·sinθ = 0 goes through tan(θ/2) in twice the closed forms' budget: not handed to solve; the
    numbers are the hand ones (tan θ0 = F/(m g), and the half-turn), and a note says why."""
    from vibcalc.analysis.equilibria.closed import ClosedFormBudget

    text = (
        "coordinates: theta\nparameters: m = 1, l = 2, g = 9.81, F = 5\n"
        "point P = (l*sin(theta), -l*cos(theta))\nmass m at P\ngravity g\npotential -F*l*sin(theta)\n"
    )
    solves = []
    real = ClosedFormBudget._solve
    monkeypatch.setattr(ClosedFormBudget, "_solve", lambda self, *a, **k: solves.append(a) or real(self, *a, **k))
    result = answers.frequencies(load(text))
    assert solves == []  # not handed to solve at all
    angles = sorted(e.numeric["theta"] for e in result.findings.statics.equilibria)
    assert angles == pytest.approx(sorted([math.atan2(5, 9.81), math.atan2(5, 9.81) - math.pi]), rel=1e-12)
    assert any("not sought" in n and "sin and cos of theta" in n for n in [note.text for note in result.notes]), (
        result.notes
    )
    assert result.modes[0].omega == pytest.approx(math.sqrt(math.hypot(9.81, 5) / 2), rel=1e-12)


def test_beyond_solve_reasons():
    import sympy as sp

    from vibcalc.analysis.equilibria.closed import beyond_solve

    x, y, th, R, k, g, m = sp.symbols("x y theta R k g m")
    assert "inside and outside" in beyond_solve([x + R * sp.sin(x / R)], [x], single=True)
    assert "sin and cos" in beyond_solve([g * sp.sin(th) - k * sp.cos(th)], [th], single=True)
    assert "square roots" in beyond_solve([k * x * (1 - 1 / sp.sqrt(x**2 + y**2)), y], [x, y], single=False)
    # what solve answers within the budget is still asked: a factor in cos θ alone, a polynomial system
    assert beyond_solve([g - R * k**2 * sp.cos(th)], [th], single=True) == ""
    assert beyond_solve([x**2 + y**2 - R**2, x * y], [x, y], single=False) == ""
    assert beyond_solve([g * m + k * y * (R - abs(y)) / abs(y)], [y], single=True) == ""


def _ziegler_at_a_root():
    import sympy as sp

    P0, l, k, m = sp.symbols("P0 l k m")
    M = sp.Matrix([[3 * l**2 * m, l**2 * m], [l**2 * m, l**2 * m]])
    K = sp.Matrix([[-P0 * l + 2 * k, P0 * l - k], [-k, k]])
    disc = sp.sqrt(4 * P0**2 * l**2 - 28 * P0 * k * l + 41 * k**2)
    return K - (-2 * P0 * l + 7 * k - disc) / (4 * l**2 * m) * M


def _small_matrices():
    import sympy as sp

    a, b, c, k1, k2, t = sp.symbols("a b c k1 k2 t")
    return [
        sp.Matrix([[0, 0], [0, k2 - k1]]),
        sp.Matrix([[a, b], [2 * a, 2 * b]]),
        sp.Matrix([[sp.sin(t) ** 2 + sp.cos(t) ** 2 - 1, a], [0, 0]]),
        sp.Matrix([[a + b, c, 1], [a, b, c], [2 * a + b, b + c, c + 1]]),
        sp.Matrix([[k1 / (k1 + k2) - 1 + k2 / (k1 + k2), a], [2 * (k1 / (k1 + k2) - 1 + k2 / (k1 + k2)), 2 * a]]),
    ]


@pytest.mark.parametrize("index", range(6))
def test_nullspace_simplified_is_sympys(index):
    """The null vectors of the mode shapes are exactly sympy's nullspace(simplify=True) (Ziegler's pendulum at a
    root of det(K − ω²M): sqrt entries, where sympy's pivot search reaches equals(0))."""
    import sympy as sp

    from vibcalc.analysis.support import nullspace_simplified

    A = _ziegler_at_a_root() if index == 0 else _small_matrices()[index - 1]
    ours = nullspace_simplified(A)
    theirs = A.nullspace(simplify=True)
    assert [list(v) for v in ours] == [list(v) for v in theirs]
    assert ours and all(sp.simplify(A * v) == sp.zeros(A.rows, 1) for v in ours)
