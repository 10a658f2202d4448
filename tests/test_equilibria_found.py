"""The equilibria that are there, found and listed once, and not the ones that are not (issue 24, points 3
and 8), against statics and matrices worked out here by hand."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from conftest import ROOT

import vibcalc
from vibcalc.cli import app

G = 9.81

# a double pendulum on a cart that rolls freely, the angles measured from upright: the cart's coordinate q0
# is cyclic (nothing holds it), so every equilibrium is a line q0 = anything
DOUBLE_PENDULUM_ON_CART = ROOT / "problems" / "double-pendulum-on-cart.txt"


def _cart_matrices(q1: float, q2: float, m0=2.0, m1=1.0, m2=1.0, l0=1.0, l1=1.0):
    """M and K of the cart and double pendulum about (q1, q2), from the positions written here:
    P0 = (q0, 0), P1 = P0 + l0 (-sin q1, cos q1), P2 = P1 + l1 (-sin q2, cos q2)."""
    # the Jacobians of the three points with respect to (q0, q1, q2)
    j0 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    j1 = j0 + np.array([[0.0, -l0 * math.cos(q1), 0.0], [0.0, -l0 * math.sin(q1), 0.0]])
    j2 = j1 + np.array([[0.0, 0.0, -l1 * math.cos(q2)], [0.0, 0.0, -l1 * math.sin(q2)]])
    M = m0 * j0.T @ j0 + m1 * j1.T @ j1 + m2 * j2.T @ j2
    # V = g (m1 y1 + m2 y2), y1 = l0 cos q1, y2 = l0 cos q1 + l1 cos q2: its Hessian (diagonal)
    K = np.diag([0.0, -G * (m1 + m2) * l0 * math.cos(q1), -G * m2 * l1 * math.cos(q2)])
    return M, K


def test_the_hanging_double_pendulum_beside_a_free_cart_is_found_and_analysed():
    """q1 = q2 = π hangs: K is positive there (the two pendulum modes) and zero along the cart. The search
    must find it although q0 is free, and analyse it, with numpy's eigenvalues of M⁻¹K."""
    M, K = _cart_matrices(math.pi, math.pi)
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    assert lam[0] == pytest.approx(0.0, abs=1e-9) and lam[1] > 0 and lam[2] > 0  # the truth: stable
    result = vibcalc.load(str(DOUBLE_PENDULUM_ON_CART)).freq()
    chosen = result.to_dict()["equilibrium"]
    assert chosen["stability"] == "neutral"  # stable, with the cart's rigid-body mode
    assert chosen["values"]["q1"]["value"] == pytest.approx(math.pi)
    assert chosen["values"]["q2"]["value"] == pytest.approx(math.pi)
    omegas = sorted(w for w in result.frequencies if w is not None)
    assert omegas == pytest.approx([0.0, *np.sqrt(lam[1:])], rel=1e-9, abs=1e-9)
    assert not any("no stable equilibrium" in note for note in result.notes)


def test_every_equilibrium_beside_a_free_cart_is_found():
    """The four of the hand count (each angle up or down; q0 at the start, 0), each classified as its K says."""
    doc = vibcalc.load(str(DOUBLE_PENDULUM_ON_CART)).freq().to_dict()
    found = {
        (round(e["values"]["q1"]["value"] % (2 * math.pi), 9), round(e["values"]["q2"]["value"] % (2 * math.pi), 9)):
        (e["stability"], e["values"]["q0"]["value"])
        for e in doc["equilibria"]
    }  # fmt: skip
    expected = {}
    for q1 in (0.0, math.pi):
        for q2 in (0.0, math.pi):
            _, K = _cart_matrices(q1, q2)
            stability = "neutral" if K[1, 1] > 0 and K[2, 2] > 0 else "unstable"  # neutral: the cart's zero
            expected[(round(q1, 9), round(q2, 9))] = (stability, 0.0)
    assert found == expected
    assert len(doc["equilibria"]) == 4


def test_none_stable_is_said_only_as_far_as_the_search_can_tell():
    """V = -k x²/2 - k x⁴/4 (a nonlinear push away from 0): the only real equilibrium is x = 0, unstable.
    In symbols sympy's solve gives every root (x = 0, x = ±i): no stable equilibrium exists. In numbers the
    multi-start search cannot prove there is no other, and says only what it found."""
    text = "coordinates: x\nparameters: m{}, k{}\nmass m at x\npotential -k*x^2/2 - k*x^4/4\n"
    symbolic = vibcalc.parse(text.format("", ""), "push.txt").freq()
    assert any(note.startswith("no stable equilibrium exists") for note in symbolic.notes), symbolic.notes
    numeric = vibcalc.parse(text.format(" = 1", " = 1"), "push.txt").freq()
    assert not any(note.startswith("no stable equilibrium") for note in numeric.notes), numeric.notes
    assert any("cannot prove" in note for note in numeric.notes), numeric.notes


def test_about_takes_the_comma_form(runner):
    """--about q1=pi,q2=pi is --about q1=pi --about q2=pi (a comma inside brackets stays in the value)."""
    both = runner.invoke(app, ["freq", str(DOUBLE_PENDULUM_ON_CART), "--json", "--about", "q1=pi,q2=pi"])
    apart = runner.invoke(app, ["freq", str(DOUBLE_PENDULUM_ON_CART), "--json", "--about", "q1=pi", "-a", "q2=pi"])
    assert both.exit_code == 0, both.output
    assert both.stdout == apart.stdout
    double = str(ROOT / "problems" / "double-pendulum.txt")
    sets = runner.invoke(app, ["freq", double, "-q", "--set", "m=2, l=atan2(0, -3)"])
    alone = runner.invoke(app, ["freq", double, "-q", "-s", "m=2", "-s", "l=pi"])
    assert sets.exit_code == 0, sets.output
    assert sets.stdout == alone.stdout


# ---- point 8: each physically distinct equilibrium once, all of them ---------------------------------

STIFF_JOINT = """coordinates: a, b
parameters: m = 1, l = 1, g = 9.81, k = {k}
point P1 = (l*sin(a), -l*cos(a))
point P2 = P1 + (l*sin(b), -l*cos(b))
mass m at P1
mass m at P2
gravity g
torsion k angle b - a
"""


def _configuration(a: float, twist: float) -> tuple:
    """A configuration of the jointed pendulum: a modulo a turn (a turn of the whole pendulum, a and b
    together, is the same configuration), the twist b - a of the spring as it is."""
    return (round(math.cos(a), 6) + 0.0, round(math.sin(a), 6) + 0.0, round(twist, 6) + 0.0)


def _joint_equilibria(k: float) -> set:
    """Every equilibrium of the double pendulum with a torsion spring k at the joint, by hand:
    V = -m g l (2 cos a + cos b) + k δ²/2 with δ = b - a, so sin a = k δ/(2 m g l) and
    m g l sin(a + δ) + k δ = 0; |δ| ≤ 2 m g l/k. For each of the two branches of a(δ) (asin and π - asin)
    the second equation is one function of δ on a bounded interval: every sign change on a fine grid,
    refined by bisection (brentq), is a root."""
    from scipy.optimize import brentq

    mgl = G
    bound = 2 * mgl / k
    found: set = set()
    for branch in (0, 1):

        def a_of(d, branch=branch):
            s = math.asin(max(-1.0, min(1.0, k * d / (2 * mgl))))
            return s if branch == 0 else math.pi - s

        def g(d, a_of=a_of):
            return mgl * math.sin(a_of(d) + d) + k * d

        grid = np.linspace(-bound, bound, 200001)
        values = [g(d) for d in grid]
        for i in range(len(grid) - 1):
            if values[i] == 0 or values[i] * values[i + 1] < 0:
                d = brentq(g, grid[i], grid[i + 1], xtol=1e-14)
                found.add(_configuration(a_of(d), d))
    return found


@pytest.mark.parametrize("k", [50.0, 2.0])
def test_a_turn_of_the_whole_pendulum_is_the_same_equilibrium(k):
    """With the spring at the joint the angles are not wrapped one by one (a turn of a alone twists it),
    but a and b turned together are the same configuration: each is listed once, and all are listed
    (2 of them for k = 50, 8 for k = 2)."""
    truth = _joint_equilibria(k)
    assert len(truth) == {50.0: 2, 2.0: 8}[k]
    doc = vibcalc.parse(STIFF_JOINT.format(k=k), "joint.txt").freq().to_dict()
    listed = []
    for e in doc["equilibria"]:
        a, b = e["values"]["a"]["value"], e["values"]["b"]["value"]
        listed.append(_configuration(a, b - a))
    assert len(listed) == len(set(listed)), listed  # no configuration twice
    assert set(listed) == truth


CARTESIAN_DOUBLE = """coordinates: x1, y1, x2, y2
parameters: m = 1, l = 1, g = 9.81
mass m at (x1, y1)
mass m at (x2, y2)
constraint x1^2 + y1^2 = l^2
constraint (x2 - x1)^2 + (y2 - y1)^2 = l^2
gravity g
"""


def test_the_cartesian_double_pendulum_lists_all_four():
    """By hand: each link hangs or stands, P1 = (0, ±l), P2 = P1 + (0, ±l), so (y1, y2) is (-1, -2),
    (-1, 0), (1, 0) or (1, 2), with x1 = x2 = 0; only the first is stable."""
    doc = vibcalc.parse(CARTESIAN_DOUBLE, "cartesian.txt").freq().to_dict()
    listed = sorted(
        (round(e["values"]["y1"]["value"], 9), round(e["values"]["y2"]["value"], 9), e["stability"])
        for e in doc["equilibria"]
    )
    for e in doc["equilibria"]:
        assert e["values"]["x1"]["value"] == pytest.approx(0, abs=1e-12)
        assert e["values"]["x2"]["value"] == pytest.approx(0, abs=1e-12)
    assert listed == [(-1, -2, "stable"), (-1, 0, "unstable"), (1, 0, "unstable"), (1, 2, "unstable")]


# ---- point 2: never an equilibrium that the equations of motion do not have ---------------------------

WHEEL = """coordinates: theta
parameters: m = 1, l = 1, g = 9.81, a = 0.1, W = 3
point S = (a*cos(W*t), a*sin(W*t))
point P = S + (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
"""


def test_a_pivot_turning_on_a_circle_has_no_equilibrium(runner, tmp_path):
    """By hand: P = S + l (sin θ, −cos θ) with S = a (cos Wt, sin Wt), so m l² θ'' + m g l sin θ
    + m l (S_x'' cos θ + S_y'' sin θ) = 0, and at rest at θ = 0 the residual is m l S_x'' = −m l a W² cos Wt:
    the pivot forces θ directly, so θ = 0 (or π) is no rest state. It must not be printed as one."""
    residual = [-1 * 1 * 0.1 * 9 * math.cos(3 * t) for t in (0.0, 0.37, 1.13)]
    assert max(abs(r) for r in residual) > 0.5  # the truth: θ = 0 does not rest
    path = tmp_path / "wheel.txt"
    path.write_text(WHEEL)
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1
    assert "equilibrium" not in result.stdout
    assert "wheel.txt:3:" in result.stderr and "no equilibrium" in result.stderr, result.stderr
    # the pivot shaken up and down (Kapitza) leaves θ = 0 and π at rest: S_y'' sin θ = 0 there
    kapitza = WHEEL.replace("point S = (a*cos(W*t), a*sin(W*t))", "point S = (0, a*cos(W*t))")
    doc = vibcalc.parse(kapitza, "kapitza.txt").freq().to_dict()
    assert sorted(round(e["values"]["theta"]["value"], 9) for e in doc["equilibria"]) == [0.0, round(math.pi, 9)]


MOVING = sorted(p for p in (ROOT / "problems").glob("*.txt") if re.search(r"\bt\)", p.read_text()))


@pytest.mark.parametrize("path", MOVING, ids=[p.stem for p in MOVING])
def test_every_claimed_equilibrium_rests_in_the_equations_of_motion(path):
    """Every bundled problem with t: Lagrange's equations of motion (the mechanics' own, derived from L,
    not the static forms the search solves), at the claimed equilibrium with q' = q'' = 0, less the forces
    that depend on t (excitation, left out by design), vanish at every sample time; where the report says
    the system is forced by a support with constant coefficients, the mean over a period vanishes (the
    equilibrium is the mean position)."""
    import sympy as sp

    from vibcalc import answers
    from vibcalc.lang.build import load
    from vibcalc.mechanics import Mechanics

    problem = load(path.read_text(encoding="utf-8"), str(path))
    result = answers.frequencies(problem)
    mech = Mechanics(problem)
    t = problem.time
    chosen = next(e for e in result.findings.statics.equilibria if e.chosen)
    by_name = {str(k): v for k, v in chosen.values.items()}
    rest = {}
    for q in mech.q:
        value = by_name.get(q.func.__name__)
        if value is None:
            continue
        rest[q.diff(t, 2)] = 0
        rest[q.diff(t)] = 0
        rest[q] = value
    values = problem.values
    for eq, force in zip(mech.equations_of_motion, mech.generalized_forces):
        # the explicit excitation: the terms of Q with t and without a coordinate
        terms = sp.Add.make_args(sp.expand(force))
        explicit = sp.Add(*(a for a in terms if a.has(t) and not a.atoms(sp.core.function.AppliedUndef)))
        r = (eq.lhs - eq.rhs + explicit).subs(rest).xreplace(values)
        samples = [complex(sp.N(r.xreplace({t: s}))) for s in (0.0, 0.37, 1.13, 2.71, 5.3)]
        if result.findings.linear.time_variation == "forced":
            grid = np.linspace(0.0, 200.0, 20001)
            f = sp.lambdify(t, r, "numpy")
            mean = float(np.mean(np.broadcast_to(f(grid), grid.shape)))
            assert abs(mean) < 1e-2 * max(1.0, max(abs(s) for s in samples)), (path.name, mean)
        else:
            assert max(abs(s) for s in samples) < 1e-9, (path.name, samples)


@pytest.mark.parametrize("about", ["", "about theta = 0.3\n"])
def test_a_lone_coordinate_nothing_holds_is_a_rigid_body_mode(about):
    """Fuzz long-run input 12501 (F23): one coordinate, and nothing in V depends on it (the spring joins two
    points of the same rod, |l9 − 4| apart whatever θ is). The search's rank test of the held columns met
    none: an internal error. By hand: T = ½·3·2²·θ'², V constant: every θ rests, one rigid-body mode, and
    the equilibrium analysed is the start."""
    text = (
        "coordinates: theta\nparameters: l9 = 9.81, L10 = 2, k8 = 1.5\nmass 3 at (2*sin(theta), -2*cos(theta))\n"
        "spring k8 between (l9*sin(theta), -l9*cos(theta)) and (4*sin(theta), -4*cos(theta)) length L10\n" + about
    )
    result = vibcalc.parse(text).freq()
    assert result.frequencies == pytest.approx([0.0], abs=1e-12)
    start = 0.3 if about else 0.0
    assert result.to_dict()["equilibrium"]["values"]["theta"]["value"] == pytest.approx(start, abs=1e-12)
