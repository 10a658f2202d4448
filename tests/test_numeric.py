"""vibcalc.numeric: the sympy-free reader and its jets, against hand-built matrices, textbook closed forms,
Laguerre zeros (mpmath), and the general (sympy) route's own T and V differentiated by sympy."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vibcalc.errors import Source
from vibcalc.lang.syntax import parse
from vibcalc.numeric.energies import at
from vibcalc.numeric.reader import OutsideSubset, read

ROOT = Path(__file__).resolve().parent.parent
PENDULUM_FILE = ROOT / "problems" / "n-link-pendulum.txt"
PENDULUM = PENDULUM_FILE.read_text()
CHAIN = (ROOT / "problems" / "spring-chain-loop.txt").read_text()


def _read(text: str, overrides: dict[str, str] | None = None):
    return read(parse(Source("test", text)), overrides)


def _omega_squared(M, K):
    """The eigenvalues of M⁻¹K (M symmetric positive definite), by Cholesky in numpy."""
    L_inv = np.linalg.inv(np.linalg.cholesky(M))
    return np.linalg.eigvalsh(L_inv @ K @ L_inv.T)


@pytest.mark.parametrize("n", [1, 2, 5, 10, 40, 320])
def test_pendulum_matrices_are_the_hand_built_ones(n):
    m, l, g = 1.0, 1.0, 9.81
    problem = _read(PENDULUM, {"N": str(n)})
    M, gradient, K = at(problem, np.zeros(n))
    # equal masses m on equal rods l: M_ij = m l² (n − max(i, j) + 1), K = diag(m g l (n − i + 1)), i from 1
    i = np.arange(1, n + 1)
    M_hand = m * l**2 * (n - np.maximum.outer(i, i) + 1)
    K_hand = np.diag(m * g * l * (n - i + 1.0))
    np.testing.assert_allclose(M, M_hand, rtol=1e-14, atol=0)
    np.testing.assert_allclose(K, K_hand, rtol=1e-14, atol=1e-12)
    assert np.all(np.abs(gradient) <= 1e-12)  # hanging straight down is an equilibrium


@pytest.mark.parametrize("n", [4, 10, 20])
def test_pendulum_frequencies_are_laguerre_zeros(n):
    # ω_j² = λ_j g / l with λ_j the zeros of the Laguerre polynomial L_n, to 40 digits in mpmath
    mpmath.mp.dps = 60
    coefficients = [mpmath.binomial(n, k) * (-1) ** k / mpmath.factorial(k) for k in range(n, -1, -1)]
    zeros = sorted(float(mpmath.re(z)) for z in mpmath.polyroots(coefficients, maxsteps=400, extraprec=400))
    M, _, K = at(_read(PENDULUM, {"N": str(n), "g": "9.81", "l": "1"}), np.zeros(n))
    np.testing.assert_allclose(_omega_squared(M, K), 9.81 * np.array(zeros), rtol=1e-11)


def test_double_pendulum_away_from_equilibrium_is_the_textbook_one():
    text = (
        "parameters: m1 = 2, m2 = 3/2, l1 = 0.7, l2 = 1.3, g = 9.81\n"
        "coordinates: a, b\n"
        "point P = (l1*sin(a), -l1*cos(a))\n"
        "point Q = P + (l2*sin(b), -l2*cos(b))\n"
        "mass m1 at P\nmass m2 at Q\ngravity g\n"
    )
    m1, m2, l1, l2, g = 2.0, 1.5, 0.7, 1.3, 9.81
    a, b = 0.4, -1.1
    M, gradient, K = at(_read(text), [a, b])
    c = m2 * l1 * l2 * math.cos(a - b)
    np.testing.assert_allclose(M, [[(m1 + m2) * l1**2, c], [c, m2 * l2**2]], rtol=1e-14)
    # V = −(m1 + m2) g l1 cos a − m2 g l2 cos b
    np.testing.assert_allclose(gradient, [(m1 + m2) * g * l1 * math.sin(a), m2 * g * l2 * math.sin(b)], rtol=1e-14)
    np.testing.assert_allclose(K, np.diag([(m1 + m2) * g * l1 * math.cos(a), m2 * g * l2 * math.cos(b)]), rtol=1e-14)


def test_spring_chain_is_the_hand_built_tridiagonal_one():
    n = 7
    M, gradient, K = at(_read(CHAIN, {"N": str(n)}), np.zeros(n))
    k, m = 100.0, 1.0
    K_hand = k * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    np.testing.assert_allclose(M, m * np.eye(n), rtol=0, atol=0)
    np.testing.assert_allclose(K, K_hand, rtol=1e-15, atol=0)
    # the fixed-fixed chain: ω_j = 2 √(k/m) sin(j π / (2 (n + 1)))
    j = np.arange(1, n + 1)
    exact = 2 * np.sqrt(k / m) * np.sin(j * np.pi / (2 * (n + 1)))
    np.testing.assert_allclose(np.sqrt(_omega_squared(M, K)), exact, rtol=1e-13)


def test_a_spring_between_points_with_a_natural_length():
    # a mass on a spring from O, hanging at rest r = L0 + m g / k: K = diag(m g / r, k) (the sideways
    # stiffness is the tension over the length; gravity is linear, so its Hessian is zero)
    m, k, L0, g = 2.0, 50.0, 0.8, 9.81
    r = L0 + m * g / k
    text = (
        "parameters: m = 2, k = 50, L = 0.8, g = 9.81\ncoordinates: x, y\nmass m at (x, y)\n"
        "spring k between O and (x, y) length L\ngravity g\n"
    )
    M, gradient, K = at(_read(text), [0.0, -r])
    np.testing.assert_allclose(M, m * np.eye(2), rtol=0)
    np.testing.assert_allclose(gradient, [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(K, np.diag([m * g / r, k]), rtol=1e-14, atol=1e-12)


def test_a_spring_without_a_length_is_relaxed_in_the_reference_configuration():
    # natural length = the length with every coordinate 0: here |(1, 0) − O| = 1, so at x = 0 no force
    text = "coordinates: x\nmass 1 at x\npoint A = (1 + x, 0)\nspring 10 between O and A\n"
    M, gradient, K = at(_read(text), [0.0])
    assert float(gradient[0]) == 0.0
    assert float(K[0, 0]) == pytest.approx(10.0, rel=1e-15)
    assert float(M[0, 0]) == 1.0


@pytest.mark.parametrize(
    ("text", "line", "reason"),
    [
        ("coordinates: x\nmass 1 at x\ndamper 2 rate x'\n", 3, "'damper rate'"),
        ("coordinates: x, y\nmass 1 at x\nconstraint x' = y'\n", 3, "Derivative"),
        ("parameters: k\ncoordinates: x\nmass 1 at x\nspring k stretch x\n", 1, "has no value"),
        ("parameters: k = 2 kN/m\ncoordinates: x\nmass 1 at x\nspring k stretch x\n", 1, "WithUnit"),
        ("coordinates: x\nmass 1 at x\nspring 2 stretch asin(x)\n", 3, "asin"),
        ("coordinates: x, y\nmass 1 at (x, y)\ngravity 9.81 along (1, 0)\n", 3, "'along'"),
        ("coordinates: x\nmass 1 at x\nspring 2 stretch x\nabout x = 1\n", 4, "'about'"),
        ("coordinates: x\nbeam b length 1 EI=1 rhoA=1 ends pinned pinned\n", 2, "'member'"),
    ],
)
def test_what_it_does_not_read_it_refuses_with_the_line(text, line, reason):
    with pytest.raises(OutsideSubset) as refused:
        _read(text)
    assert refused.value.span is not None and refused.value.span.line == line
    assert reason in refused.value.reason


@pytest.mark.parametrize(
    "text",
    [
        "coordinates: x, theta\nmass 1 at x\nrotor 1 angle theta\nconstraint theta = x\nspring 2 stretch x\n",
        "coordinates: x\nmass 1 at x\nspring 2 stretch x\ngravity 9.81 along x\n",
    ],
    ids=["rotor-constraint", "along"],
)
def test_the_energies_refuse_what_the_reader_reads_for_the_linear_rule_alone(text):
    """Rotors, constraints and gravity along a name are read (vibcalc.numeric.linear uses them), but M(q) and V
    here know nothing of them: refused rather than M and V without them."""
    with pytest.raises(OutsideSubset, match="linear rule"):
        at(_read(text), [0.0])


def test_a_set_name_that_is_not_a_parameter_is_left_to_the_general_route():
    with pytest.raises(OutsideSubset, match="--set"):
        _read(PENDULUM, {"M": "3"})


def test_the_route_never_imports_sympy():
    script = (
        "import sys\n"
        "from vibcalc.errors import Source\nfrom vibcalc.lang.syntax import parse\n"
        "from vibcalc.numeric.reader import read\nfrom vibcalc.numeric.energies import at\n"
        f"p = read(parse(Source('p', open({str(PENDULUM_FILE)!r}).read())), {{'N': '10'}})\n"
        "at(p, [0.0] * 10)\n"
        "print('sympy' in sys.modules, 'scipy' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]


# ---- the two routes agree: the general route's T and V (sympy), differentiated by sympy ----------------


def _general_route_matrices(text: str, q0: list[float]):
    import sympy as sp

    from vibcalc.lang.build import load
    from vibcalc.mechanics import Mechanics, energies

    mech = Mechanics(load(text, "test"))
    totals = energies(mech)
    values = mech.problem.values
    plain = [sp.Symbol(f"_q{i}") for i in range(len(mech.q))]
    rates = [sp.Symbol(f"_v{i}") for i in range(len(mech.q))]
    to_plain = {**dict(zip(mech.qd, rates)), **dict(zip(mech.q, plain))}
    T = totals.kinetic_energy.xreplace(values).subs(to_plain)
    V = totals.potential_energy.xreplace(values).subs(to_plain)
    point = dict(zip(plain, q0))
    M = [[float(sp.diff(T, a, b).subs(point)) for b in rates] for a in rates]
    K = [[float(sp.diff(V, a, b).subs(point)) for b in plain] for a in plain]
    return np.array(M), np.array(K)


@settings(max_examples=12, deadline=None)
@given(
    masses=st.lists(st.floats(0.1, 10), min_size=1, max_size=3),
    data=st.data(),
)
def test_random_pendulums_agree_with_the_general_route(masses, data):
    n = len(masses)
    lengths = data.draw(st.lists(st.floats(0.1, 5), min_size=n, max_size=n))
    q0 = data.draw(st.lists(st.floats(-3, 3), min_size=n, max_size=n))
    lines = ["coordinates: " + ", ".join(f"a{i}" for i in range(1, n + 1)), "point P0 = O"]
    for i in range(1, n + 1):
        lines.append(f"point P{i} = P{i - 1} + ({lengths[i - 1]!r}*sin(a{i}), -{lengths[i - 1]!r}*cos(a{i}))")
        lines.append(f"mass {masses[i - 1]!r} at P{i}")
    lines.append("gravity 9.81")
    text = "\n".join(lines) + "\n"
    M, _, K = at(_read(text), q0)
    M_general, K_general = _general_route_matrices(text, q0)
    scale = max(1.0, float(np.abs(M_general).max()))
    np.testing.assert_allclose(M, M_general, rtol=1e-11, atol=1e-12 * scale)
    np.testing.assert_allclose(K, K_general, rtol=1e-11, atol=1e-11 * max(1.0, float(np.abs(K_general).max())))


@settings(max_examples=12, deadline=None)
@given(stiffnesses=st.lists(st.floats(0.5, 500), min_size=2, max_size=5), data=st.data())
def test_random_chains_agree_with_the_general_route(stiffnesses, data):
    n = len(stiffnesses) - 1
    masses = data.draw(st.lists(st.floats(0.1, 10), min_size=n, max_size=n))
    q0 = data.draw(st.lists(st.floats(-1, 1), min_size=n, max_size=n))
    lines = ["coordinates: x[1..N]".replace("N", str(n))]
    lines += [f"mass {mm!r} at x[{i}]" for i, mm in enumerate(masses, start=1)]
    lines.append(f"spring {stiffnesses[0]!r} stretch x[1]")
    lines += [f"spring {stiffnesses[i]!r} stretch x[{i + 1}] - x[{i}]" for i in range(1, n)]
    lines.append(f"spring {stiffnesses[n]!r} stretch -x[{n}]")
    text = "\n".join(lines) + "\n"
    M, _, K = at(_read(text), q0)
    M_general, K_general = _general_route_matrices(text, q0)
    np.testing.assert_allclose(M, M_general, rtol=1e-13)
    np.testing.assert_allclose(K, K_general, rtol=1e-12, atol=1e-12 * float(np.abs(K_general).max()))


def _bundled_in_the_subset() -> list[Path]:
    found = []
    for path in sorted((ROOT / "problems").glob("*.txt")):
        try:
            problem = _read(path.read_text())
        except OutsideSubset:
            continue
        if problem.rotors or problem.constraints or problem.gravity_along is not None:
            continue  # the linear rule's statements, which at() refuses (tests/test_numeric_linear.py reads them)
        found.append(path)
    return found


BUNDLED_IN_THE_SUBSET = _bundled_in_the_subset()


def test_the_subset_holds_the_bundled_pendulums_and_chains():
    names = {path.name for path in BUNDLED_IN_THE_SUBSET}
    assert {"n-link-pendulum.txt", "spring-chain-loop.txt", "double-pendulum.txt", "triple-pendulum.txt"} <= names


@pytest.mark.parametrize("path", BUNDLED_IN_THE_SUBSET, ids=lambda p: p.name)
def test_every_bundled_problem_it_reads_agrees_with_the_general_route(path):
    text = path.read_text()
    problem = _read(text)
    n = len(problem.coordinates)
    for q0 in ([0.0] * n, [0.3 - 0.17 * i for i in range(n)]):
        try:
            M, _, K = at(problem, q0)
        except OutsideSubset:
            # no derivative there (a spring of zero length at the reference configuration): nor has sympy's
            with pytest.raises(TypeError):  # sympy's second derivative there is zoo (complex infinity)
                _general_route_matrices(text, q0)
            continue
        M_general, K_general = _general_route_matrices(text, q0)
        np.testing.assert_allclose(M, M_general, rtol=1e-12, atol=1e-13 * max(1e-300, float(np.abs(M_general).max())))
        np.testing.assert_allclose(K, K_general, rtol=1e-11, atol=1e-12 * max(1e-300, float(np.abs(K_general).max())))


def _expressions(depth: int) -> st.SearchStrategy[str]:
    """Expression text over the coordinates x, y and a parameter c, whose functions stay real and finite."""
    leaves = st.sampled_from(["x", "y", "c", "2", "0.5", "3/4"])
    if depth == 0:
        return leaves
    inner = _expressions(depth - 1)
    return st.one_of(
        leaves,
        st.tuples(inner, st.sampled_from(["+", "-", "*"]), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        st.tuples(inner, inner).map(lambda t: f"({t[0]})/(({t[1]})^2 + 1)"),
        st.tuples(inner, st.sampled_from(["2", "3"])).map(lambda t: f"({t[0]})^{t[1]}"),
        st.tuples(st.sampled_from(["sin", "cos", "exp"]), inner).map(lambda t: f"{t[0]}({t[1]}/4)"),
        inner.map(lambda e: f"-sqrt(({e})^2 + 1)"),
        inner.map(lambda e: f"log(({e})^2 + 2)"),
    )


@settings(max_examples=25, deadline=None)
@given(stretch=_expressions(3), q0=st.tuples(st.floats(-1, 1), st.floats(-1, 1)))
def test_random_stretches_read_as_the_general_route_reads_them(stretch, q0):
    text = f"parameters: c = 1.5\ncoordinates: x, y\nmass 1 at x\nmass 2 at y\nspring 3 stretch {stretch}\n"
    _, K = _general_route_matrices(text, list(q0))
    M, _, K_numeric = at(_read(text), list(q0))
    np.testing.assert_allclose(M, np.diag([1.0, 2.0]), rtol=0)
    np.testing.assert_allclose(K_numeric, K, rtol=1e-9, atol=1e-9 * max(1.0, float(np.abs(K).max())))
