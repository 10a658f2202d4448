"""``freq -q`` of linear lumped problems by the numeric route's linear rule (vibcalc.numeric.linear).

Two references: the general (sympy) route run on the same file with the same options is the reference for
the bytes (stdout, stderr, exit code: the route must print exactly what it prints, or not answer), and
hand-built numpy M and K (each element's coefficients written out here, the generalized symmetric
eigenproblem solved by numpy) the independent truth for the numbers. Random chains with rational values
(hypothesis) go through both; the bundled problems the rule takes are named, so that a rule that answers
nothing cannot pass; what it doubts is shown to be left to the general route; a fresh process shows that the
pulley's ``freq -q`` imports no sympy.
"""

from __future__ import annotations

import subprocess
import sys
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_numeric_freq import _run, _same

from vibcalc.errors import Source, VibcalcError
from vibcalc.lang.syntax import parse
from vibcalc.numeric import linear
from vibcalc.numeric.reader import OutsideSubset, read

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
TAKEN = [
    "geared-rotors.txt",
    "gravity-along-x.txt",
    "gravity-along-x1.txt",
    "hanging-mass.txt",
    "mems-resonator.txt",
    "pulley.txt",
    "spring-chain-loop.txt",
    "two-mass-three-springs.txt",
]


def _answer(text: str):
    program = parse(Source("p", text))
    try:
        return linear.frequencies(read(program), program, "p")
    except linear.Doubt:
        return None


def _omegas(M, K) -> list[float]:
    """ω of K φ = ω² M φ, by numpy's Cholesky reduction and symmetric eigensolver."""
    L = np.linalg.cholesky(np.asarray(M, dtype=float))
    Li = np.linalg.inv(L)
    return sorted(np.sqrt(np.linalg.eigvalsh(Li @ np.asarray(K, dtype=float) @ Li.T)).tolist())


def test_the_rule_takes_these_bundled_problems_and_prints_the_general_routes_bytes(monkeypatch):
    taken = []
    for path in sorted(PROBLEMS.glob("*.txt")):
        try:
            answer = _answer(path.read_text())
        except (OutsideSubset, VibcalcError):  # a file the reader does not read (or parse): not the rule's
            answer = None
        if answer is not None:
            taken.append(path.name)
    assert taken == TAKEN
    for name in TAKEN:
        assert _same(["freq", "-q", str(PROBLEMS / name)], monkeypatch)


@pytest.mark.parametrize(
    "args",
    [["--set", "k=1200"], ["--unit", "hz"], ["--unit", "rpm"], ["--set", "a=0.05", "--set", "I_c=0.03"]],
    ids=["set-k", "hz", "rpm", "set-a"],
)
def test_the_pulley_with_options_prints_the_same(args, monkeypatch):
    assert _same(["freq", "-q", *args, str(PROBLEMS / "pulley.txt")], monkeypatch)


def test_the_pulley_against_its_closed_form():
    """ω = √(k/(m + I_c/a²)) (the lecture note's energy method), here √(800/(2 + 0.02/0.01)) = √200."""
    answer = _answer((PROBLEMS / "pulley.txt").read_text())
    assert answer is not None
    (line,) = answer.quiet("rad/s")
    assert float(line) == pytest.approx((800 / (2 + 0.02 / 0.1**2)) ** 0.5, rel=1e-11)


def test_the_geared_rotors_against_hand_built_matrices():
    """θ₂ = −r₁θ₁/r₂: M = I₁ + I₂ (r₁/r₂)², K = k_t."""
    answer = _answer((PROBLEMS / "geared-rotors.txt").read_text())
    assert answer is not None
    expected = _omegas([[0.5 + 2 * (0.05 / 0.1) ** 2]], [[1600.0]])
    assert [float(x) for x in answer.quiet("rad/s")] == pytest.approx(expected, rel=1e-11)


def test_the_spring_chain_against_its_closed_form():
    """A fixed-fixed chain of N equal masses: ω_j = 2√(k/m) sin(jπ/(2(N + 1)))."""
    answer = _answer((PROBLEMS / "spring-chain-loop.txt").read_text())
    assert answer is not None
    expected = [2 * 10 * np.sin(j * np.pi / 14) for j in range(1, 7)]
    assert [float(x) for x in answer.quiet("rad/s")] == pytest.approx(expected, rel=1e-11)


def test_the_pulleys_freq_imports_no_sympy():
    script = (
        "import sys\nfrom vibcalc.cli import app\n"
        f"sys.argv = ['vibcalc', 'freq', '-q', {str(PROBLEMS / 'pulley.txt')!r}]\n"
        "try:\n    app()\nexcept SystemExit:\n    pass\n"
        "print('sympy' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["14.1421356237"]
    assert done.stderr.split() == ["False"]


DOUBTED = {
    # p = 0 multiplies a coordinate away here; sympy keeps p*x2 (and x2 in the constraint)
    "zero": "coordinates: x1, x2\nparameters: m = 1, k = 4, p = 0\nmass m at x1\nmass m at x2\n"
    "spring k stretch x1\nspring k stretch x2 + p*x1\n",
    # three coupled coordinates: whether the cubic has closed-form roots (and the note) is sympy's to say
    "three": "coordinates: x1, x2, x3\nparameters: m = 1, k = 4\nmass m at x1\nmass 2*m at x2\nmass 3*m at x3\n"
    "spring k stretch x1\nspring k stretch x2 - x1\nspring k stretch x3 - x2\n",
    # the second constraint's right side names a coordinate the first eliminates
    "chained": "coordinates: x, y, z\nparameters: m = 1, k = 4\nmass m at x\nmass m at y\nmass m at z\n"
    "spring k stretch x\nconstraint y = x\nconstraint z = 2*y\n",
    # p*theta with p = 1 folds to theta here, but sympy's side is p*theta: it eliminates x (the other side)
    "folded": "coordinates: theta, x\nparameters: m = 1, k = 4, I = 1/2, p = 1\nmass m at x\nrotor I angle theta\n"
    "spring k stretch x\nconstraint p*theta = x\n",
    # a damper: the general route's
    "damper": "coordinates: x\nparameters: m = 1, k = 4, c = 1\nmass m at x\nspring k stretch x\ndamper c rate x'\n",
    # gravity with no direction for a mass on a line: the general route warns
    "down": "coordinates: x\nparameters: m = 1, k = 4, g = 9.81\nmass m at x\nspring k stretch x\ngravity g\n",
    # no spring on x2: a free direction, a rigid-body mode
    "free": "coordinates: x1, x2\nparameters: m = 1, k = 4\nmass m at x1\nmass m at x2\nspring k stretch x1\n",
    # a value that is not an exact number
    "pi": "coordinates: x\nparameters: m = pi, k = 4\nmass m at x\nspring k stretch x\n",
}


@pytest.mark.parametrize("name", sorted(DOUBTED))
def test_what_the_rule_doubts_is_left_to_the_general_route(name, tmp_path, monkeypatch):
    path = tmp_path / f"{name}.txt"
    path.write_text(DOUBTED[name])
    code, out, err, answered = _run(["freq", "-q", str(path)], True, monkeypatch)
    assert not answered
    assert (code, out, err) == _run(["freq", "-q", str(path)], False, monkeypatch)[:3]


# ---- random chains: the general route's bytes, and numpy's numbers ---------------------------------

_values = st.fractions(min_value=Fraction(1, 10), max_value=Fraction(50), max_denominator=20)


@st.composite
def chains(draw):
    """A chain of masses x1..xn between springs (to the ground at either end, or not), perhaps a pulley's
    rotor turning with x1 (theta = x1/r) and gravity along x: the text, and numpy's M and K for it."""
    n = draw(st.integers(1, 4))
    masses = [draw(_values) for _ in range(n)]
    springs = [draw(_values) for _ in range(n + 1)]
    ends = draw(st.sampled_from([(True, True), (True, False), (False, True)]))
    rotor = draw(st.none() | st.tuples(_values, _values))  # (I, r)
    gravity = draw(st.booleans())
    names = [f"x{i + 1}" for i in range(n)]
    values = {f"m{i + 1}": m for i, m in enumerate(masses)} | {f"k{i}": k for i, k in enumerate(springs)}
    lines = []
    M = np.diag([float(m) for m in masses])
    K = np.zeros((n, n))
    for i in range(n):
        lines.append(f"mass m{i + 1} at x{i + 1}")
    if ends[0]:
        lines.append("spring k0 stretch x1")
        K[0, 0] += float(springs[0])
    for i in range(n - 1):
        lines.append(f"spring k{i + 1} stretch x{i + 2} - x{i + 1}")
        a = np.zeros(n)
        a[i], a[i + 1] = -1.0, 1.0
        K += float(springs[i + 1]) * np.outer(a, a)
    if ends[1]:
        lines.append(f"spring k{n} stretch -x{n}")
        K[n - 1, n - 1] += float(springs[n])
    used = {f"m{i + 1}" for i in range(n)} | {f"k{i + 1}" for i in range(n - 1)}
    used |= ({"k0"} if ends[0] else set()) | ({f"k{n}"} if ends[1] else set())
    coordinates = list(names)
    if rotor is not None:
        values |= {"I": rotor[0], "r": rotor[1]}
        used |= {"I", "r"}
        coordinates.append("theta")
        lines += ["rotor I angle theta", "constraint theta = x1/r"]
        M[0, 0] += float(rotor[0]) / float(rotor[1]) ** 2
    if gravity:
        values["g"] = Fraction(981, 100)
        used.add("g")
        lines.append("gravity g along x")
    parameters = ", ".join(f"{name} = {_written(v)}" for name, v in values.items() if name in used)
    text = f"coordinates: {', '.join(coordinates)}\nparameters: {parameters}\n" + "\n".join(lines) + "\n"
    return text, M, K


def _written(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(chain=chains())
def test_random_chains_print_the_general_routes_bytes_and_numpys_numbers(chain, tmp_path, monkeypatch):
    text, M, K = chain
    path = tmp_path / "chain.txt"
    path.write_text(text)
    _same(["freq", "-q", str(path)], monkeypatch)
    answer = _answer(text)
    if answer is not None:
        lines = answer.quiet("rad/s")
        truths = _omegas(M, K)
        assert len(lines) == len(truths)
        for line, truth in zip(lines, truths, strict=True):  # every printed digit right: within half its last unit
            shown = Decimal(line)
            assert len(shown.as_tuple().digits) >= 6, line  # and enough of them to say something
            last = float(Decimal(1).scaleb(shown.as_tuple().exponent))
            assert abs(float(shown) - truth) <= last / 2 + 1e-13 * abs(truth), (line, truth)


def test_a_chain_of_two_is_taken_and_a_chain_of_three_is_not():
    """The hypothesis test above compares whatever the rule takes; here, that it takes something."""
    two = "coordinates: x1, x2\nparameters: m = 1, k = 4\nmass m at x1\nmass m at x2\nspring k stretch x1\n"
    two += "spring k stretch x2 - x1\n"
    assert _answer(two) is not None
    assert _answer(DOUBTED["three"]) is None
