"""Property tests (hypothesis): the parser never fails but with its own error,
and physics invariants hold on random spring chains.

The default run keeps the example counts small; `uv run pytest -m slow`
runs the same properties with many more examples.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import PROBLEMS, load
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vibcalc.errors import VibcalcError

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
PHYSICS_FAST = settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
PHYSICS_SLOW = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

VALID = [p.read_text(encoding="utf-8") for p in PROBLEMS]
ALPHABET = st.sampled_from(
    list("abxyzkmtO θ0123456789.+-*/^()',=:#_\n")
    + ["mass ", "spring ", " at ", "point ", "coordinates: ", "parameters: ", "constraint ", "'", "sqrt(", "dist("]
)


def _load_only_our_errors(text):
    try:
        load(text)
    except VibcalcError:
        pass


# ---- the parser ---------------------------------------------------------------------


@FAST
@given(st.text(max_size=200))
def test_arbitrary_text_raises_only_vibcalc_errors(text):
    _load_only_our_errors(text)


@FAST
@given(st.lists(ALPHABET, max_size=60).map("".join))
def test_token_soup_raises_only_vibcalc_errors(text):
    _load_only_our_errors(text)


CONTROL = st.sampled_from([chr(c) for c in [*range(0, 9), *range(11, 32), *range(127, 160)]] + ["\u2028", "\u202e"])


@FAST
@given(st.sampled_from(VALID), st.data())
def test_a_control_character_anywhere_is_refused_at_its_place(text, data):
    # the truth is where the character was put; lines as cat counts them (\n only in the bundled files)
    lines = text.split("\n")
    line = data.draw(st.integers(0, len(lines) - 1))
    col = data.draw(st.integers(0, len(lines[line])))
    char = data.draw(CONTROL)
    if char in "\r":
        return
    lines[line] = lines[line][:col] + char + lines[line][col:]
    with pytest.raises(VibcalcError) as info:
        load("\n".join(lines), "p.txt")
    assert (info.value.span.line, info.value.span.col) == (line + 1, col + 1)
    assert info.value.code == "E104"


@st.composite
def mutated_problem(draw):
    text = draw(st.sampled_from(VALID))
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        index = draw(st.integers(0, len(lines) - 1))
        line = lines[index]
        action = draw(st.sampled_from(["delete-char", "insert", "drop-line", "swap-lines", "duplicate"]))
        if action == "delete-char" and line:
            at = draw(st.integers(0, len(line) - 1))
            lines[index] = line[:at] + line[at + 1 :]
        elif action == "insert":
            at = draw(st.integers(0, len(line)))
            lines[index] = line[:at] + draw(ALPHABET) + line[at:]
        elif action == "drop-line":
            del lines[index]
            if not lines:
                lines = [""]
        elif action == "swap-lines":
            other = draw(st.integers(0, len(lines) - 1))
            lines[index], lines[other] = lines[other], lines[index]
        else:
            lines.insert(index, line)
    return "\n".join(lines)


@FAST
@given(mutated_problem())
def test_mutated_problems_raise_only_vibcalc_errors(text):
    _load_only_our_errors(text)


@pytest.mark.slow
@SLOW
@given(mutated_problem())
def test_mutated_problems_raise_only_vibcalc_errors_many(text):
    _load_only_our_errors(text)


@pytest.mark.slow
@SLOW
@given(st.text(max_size=400))
def test_arbitrary_text_raises_only_vibcalc_errors_many(text):
    _load_only_our_errors(text)


# ---- physics invariants on spring chains --------------------------------------------------


@st.composite
def chains(draw, max_n=8):
    n = draw(st.integers(1, max_n))
    masses = draw(st.lists(st.integers(1, 20), min_size=n, max_size=n))
    springs = draw(st.lists(st.integers(1, 500), min_size=n + 1, max_size=n + 1))
    right_wall = draw(st.booleans())
    return masses, springs, right_wall


def chain_text(masses, springs, right_wall, names=None, shuffle=None):
    n = len(masses)
    names = names or [f"x{i + 1}" for i in range(n)]
    params = [f"m{i + 1} = {m}" for i, m in enumerate(masses)] + [f"k{i + 1} = {k}" for i, k in enumerate(springs)]
    body = [f"mass m{i + 1} at {names[i]}" for i in range(n)]
    body.append(f"spring k1 stretch {names[0]}")
    for i in range(1, n):
        body.append(f"spring k{i + 1} stretch {names[i]} - {names[i - 1]}")
    if right_wall:
        body.append(f"spring k{n + 1} stretch -{names[-1]}")
    if shuffle is not None:
        body = [body[i] for i in shuffle(len(body))]
    return f"coordinates: {', '.join(names)}\nparameters: {', '.join(params)}\n" + "\n".join(body) + "\n"


def numpy_matrices(masses, springs, right_wall):
    """M and K assembled by hand: each spring adds k to its ends' diagonal and -k off it."""
    n = len(masses)
    M = np.diag(np.array(masses, dtype=float))
    K = np.zeros((n, n))
    K[0, 0] += springs[0]
    for i in range(1, n):
        k = springs[i]
        K[i, i] += k
        K[i - 1, i - 1] += k
        K[i, i - 1] -= k
        K[i - 1, i] -= k
    if right_wall:
        K[n - 1, n - 1] += springs[n]
    return M, K


def analysed(text):
    from vibcalc.analysis import Analysis, to_numpy
    from vibcalc.mechanics import Mechanics

    problem = load(text)
    analysis = Analysis(Mechanics(problem))
    values = problem.values
    return analysis, to_numpy(analysis.mass_matrix, values), to_numpy(analysis.stiffness_matrix, values)


def omegas(text):
    from vibcalc import report

    return [md.omega for md in report.frequencies(load(text)).modes]


def _check_against_numpy(chain):
    from scipy.linalg import eigh

    masses, springs, right_wall = chain
    _, M, K = analysed(chain_text(*chain))
    M_ref, K_ref = numpy_matrices(*chain)
    assert np.allclose(M, M_ref) and np.allclose(K, K_ref)
    w2 = eigh(K_ref, M_ref, eigvals_only=True)
    assert omegas(chain_text(*chain)) == pytest.approx(np.sqrt(np.clip(w2, 0, None)), rel=1e-8, abs=1e-9)


@PHYSICS_FAST
@given(chains())
def test_chain_matrices_match_numpy_assembly(chain):
    _check_against_numpy(chain)


@pytest.mark.slow
@PHYSICS_SLOW
@given(chains())
def test_chain_matrices_match_numpy_assembly_many(chain):
    _check_against_numpy(chain)


@pytest.mark.parametrize("n", [1, 2, 4, 6, 8])
def test_equal_chain_closed_form(n):
    m, k = 3, 270
    text = chain_text([m] * n, [k] * (n + 1), True)
    expected = [2 * math.sqrt(k / m) * math.sin(j * math.pi / (2 * (n + 1))) for j in range(1, n + 1)]
    assert omegas(text) == pytest.approx(expected, rel=1e-9)


@PHYSICS_FAST
@given(chains(max_n=5), st.sampled_from([2, 3, 4, 9]))
def test_scaling_masses_divides_omega_by_sqrt_s(chain, s):
    masses, springs, right_wall = chain
    base = omegas(chain_text(masses, springs, right_wall))
    scaled = omegas(chain_text([s * m for m in masses], springs, right_wall))
    assert scaled == pytest.approx([w / math.sqrt(s) for w in base], rel=1e-9, abs=1e-9)


@PHYSICS_FAST
@given(chains(max_n=5), st.randoms(use_true_random=False))
def test_renaming_and_reordering_change_nothing(chain, rng):
    masses, springs, right_wall = chain
    n = len(masses)
    renamed = [f"q_{chr(97 + i)}" for i in range(n)]

    def shuffle(count):
        order = list(range(count))
        rng.shuffle(order)
        return order

    base = omegas(chain_text(masses, springs, right_wall))
    other = omegas(chain_text(masses, springs, right_wall, names=renamed, shuffle=shuffle))
    assert other == pytest.approx(base, rel=1e-10, abs=1e-10)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_elements_and_written_energies_give_the_same_equations(n):
    """A chain written with elements and the same chain written with kinetic/potential terms."""
    import sympy as sp

    from vibcalc.mechanics import Mechanics

    masses, springs = list(range(1, n + 1)), [10 * (i + 1) for i in range(n + 1)]
    elements = chain_text(masses, springs, True)
    names = [f"x{i + 1}" for i in range(n)]
    params = [f"m{i + 1} = {m}" for i, m in enumerate(masses)] + [f"k{i + 1} = {k}" for i, k in enumerate(springs)]
    kinetic = " + ".join(f"m{i + 1}*{x}'^2/2" for i, x in enumerate(names))
    stretches = [names[0]] + [f"({names[i]} - {names[i - 1]})" for i in range(1, n)] + [f"(-{names[-1]})"]
    potential = " + ".join(f"k{i + 1}*{s}^2/2" for i, s in enumerate(stretches))
    energies = (
        f"coordinates: {', '.join(names)}\nparameters: {', '.join(params)}\nkinetic {kinetic}\npotential {potential}\n"
    )
    a = [eq.lhs - eq.rhs for eq in Mechanics(load(elements)).equations_of_motion]
    b = [eq.lhs - eq.rhs for eq in Mechanics(load(energies)).equations_of_motion]
    assert all(sp.expand(x - y) == 0 for x, y in zip(a, b))
    assert omegas(elements) == pytest.approx(omegas(energies), rel=1e-12)
