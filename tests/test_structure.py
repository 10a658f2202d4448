"""Several continuous members in one file, coupled by lumped elements at their points (issue 22, "a second
member").

The truths are independent of vibcalc's code, written here: the frequency equations of the coupled systems
solved by scanning and brentq (two equal members joined at their tips split, by symmetry, into each member's
own modes and the member with a spring 2k to the ground; the stepped rod's continuity determinant
tan(β₁L₁) tan(β₂L₂) = E₁A₁β₁/(E₂A₂β₂), the limit of a stiff joining spring); the interlacing of a rank-one
stiffening (Weyl: a spring between two members raises each ω, none past the next uncoupled one); and a dense
numpy finite-element model of two beams and a lumped mass assembled here from tests/reference/beams.py.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from reference.beams import held, hermite_beam
from scipy.linalg import eigh
from scipy.optimize import brentq

from vibcalc.cli import app
from vibcalc.errors import VibcalcError

CANTILEVERS = PROBLEMS_DIR / "two-cantilevers-spring.txt"
SCHEMA = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))

RODS = """parameters: EA1 = {EA1}, EA2 = {EA2}, L1 = {L1}, L2 = {L2}, k = {k}
rod a length L1 EA=EA1 rhoA=1 ends {ends_a}
rod b length L2 EA=EA2 rhoA=1 ends {ends_b}
spring k stretch a({at_a}) - b({at_b})
"""


def structure_omegas(text: str, count: int = 6) -> list[float]:
    from vibcalc import answers

    return [md.omega for md in answers.frequencies(load(text), modes=count).modes]


def scan_roots(f, top: float, count: int, points: int = 200_001) -> list[float]:
    grid = np.linspace(1e-6, top, points)
    values = [f(x) for x in grid]
    roots = [brentq(f, a, b, xtol=1e-15) for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]) if fa * fb < 0]
    return roots[:count]


def cantilever_tip_spring(kappa: float, count: int) -> list[float]:
    """ω of a cantilever (EI = ρA = L = 1) whose tip is held by a spring κ to the ground: w = A(cosh βx − cos βx)
    + B(sinh βx − sin βx) meets w(0) = w'(0) = 0; w''(1) = 0 and w'''(1) = κ w(1) give a 2 × 2 determinant
    (divided by cosh² x: no overflow), x = β."""

    def f(x):
        c, ch, s, sh = math.cos(x), math.cosh(x), math.sin(x), math.sinh(x)
        a11, a12 = ch + c, sh + s
        a21 = x**3 * (sh - s) - kappa * (ch - c)
        a22 = x**3 * (ch + c) - kappa * (sh - s)
        return (a11 * a22 - a12 * a21) / ch**2

    return [x * x for x in scan_roots(f, 12.0, count)]


# ---- the bundled problem: two cantilevers joined at their tips ------------------------------------------------


def test_two_cantilevers_header_is_the_symmetric_and_antisymmetric_roots():
    from conftest import expected_answers

    k = 10.0
    same = cantilever_tip_spring(0.0, 3)  # the tips move together: the spring is unstretched
    against = cantilever_tip_spring(2 * k, 3)  # against each other: the spring's middle stands still
    truth = sorted(same + against)
    assert same == pytest.approx([3.51601527, 22.0344916, 61.6972144], rel=1e-8)  # Blevins table 8-1
    assert expected_answers(CANTILEVERS).omega_numbers == pytest.approx(truth, rel=1e-8)
    got = structure_omegas(CANTILEVERS.read_text(encoding="utf-8"))
    assert got == pytest.approx(truth, rel=2e-8)


def test_two_cantilevers_json_and_the_working(runner):
    result = runner.invoke(app, ["freq", str(CANTILEVERS), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    jsonschema.validate(data, SCHEMA)
    structure = data["structure"]
    assert [m["name"] for m in structure["members"]] == ["a", "b"]
    assert [(p["name"], p["member"]) for p in structure["points"]] == [("a(L)", "a"), ("b(L)", "b")]
    assert structure["stiffness_matrix"] == [[10.0, -10.0], [-10.0, 10.0]]
    assert "continuum" not in data
    omegas = [m["omega_rad_s"] for m in data["modes"]]
    errors = structure["convergence"]["error_estimate_rad_s"]
    truth = sorted(cantilever_tip_spring(0.0, 3) + cantilever_tip_spring(20.0, 3))
    for w, e, t in zip(omegas, errors, truth, strict=True):
        assert abs(w - t) <= max(e, 1e-9 * t)  # the shown digits are within the table's bound
    steps = runner.invoke(app, ["derive", str(CANTILEVERS), "--show-steps", "--json"])
    assert steps.exit_code == 0, steps.output
    derived = json.loads(steps.stdout)
    jsonschema.validate(derived, SCHEMA)
    titles = [s["title"] for s in derived["steps"]]
    assert titles[:2] == ["The beam a", "The beam b"] and "Coupling" in titles
    assert len(derived["equations"]) == 2


# ---- independent truths ---------------------------------------------------------------------------------------


def test_two_equal_rods_split_into_own_and_grounded_modes():
    k = 2.0
    own = [(2 * n - 1) * math.pi / 2 for n in range(1, 4)]  # fixed–free rod, EA = ρA = L = 1
    grounded = scan_roots(lambda b: b * math.cos(b) + 2 * k * math.sin(b), 9.0, 3)  # EA u'(1) = −2k u(1)
    text = RODS.format(EA1=1, EA2=1, L1=1, L2=1, k=k, ends_a="fixed free", ends_b="fixed free", at_a="L1", at_b="L2")
    assert structure_omegas(text) == pytest.approx(sorted(own + grounded), rel=1e-6)


def dense_rod(n: int, length: float, EA: float) -> tuple[np.ndarray, np.ndarray]:
    """Dense K, M of n equal linear elements (ρA = 1), nothing held."""
    h = length / n
    K, M = np.zeros((n + 1, n + 1)), np.zeros((n + 1, n + 1))
    for e in range(n):
        K[e : e + 2, e : e + 2] += EA / h * np.array([[1, -1], [-1, 1]])
        M[e : e + 2, e : e + 2] += h / 6 * np.array([[2, 1], [1, 2]])
    return K, M


def stepped_rod(EA1: float, EA2: float, L1: float, L2: float, count: int) -> list[float]:
    """A fixed–free stepped rod (ρA = 1 in both parts, c = √EA): u₁ = sin β₁x, u₂ = C cos β₂(x − L₁ − L₂); u and
    the force EA u' continuous at the step give EA₁β₁ cos β₁L₁ cos β₂L₂ = EA₂β₂ sin β₁L₁ sin β₂L₂."""
    c1, c2 = math.sqrt(EA1), math.sqrt(EA2)

    def f(w):
        b1, b2 = w / c1, w / c2
        return EA1 * b1 * math.cos(b1 * L1) * math.cos(b2 * L2) - EA2 * b2 * math.sin(b1 * L1) * math.sin(b2 * L2)

    return scan_roots(f, 40.0, count, 400_001)


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.floats(0.5, 4.0),
    st.floats(0.5, 4.0),
    st.floats(0.5, 1.5),
    st.floats(0.5, 1.5),
)
def test_a_stiff_joining_spring_tends_to_the_stepped_rod(EA1, EA2, L1, L2):
    # a fixed–free rod a and a free–free rod b, a(L1) joined to b(0) by a spring 10⁶ times the rods' EA/L:
    # the stepped rod's continuity determinant, to O(EA/(kL)) and the elements' h²
    k = 1e6 * max(EA1, EA2) / min(L1, L2)
    text = RODS.format(EA1=EA1, EA2=EA2, L1=L1, L2=L2, k=k, ends_a="fixed free", ends_b="free free", at_a="L1", at_b=0)
    got = structure_omegas(text, 3)
    assert got == pytest.approx(stepped_rod(EA1, EA2, L1, L2, 3), rel=2e-5)


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(0.05, 50.0), st.floats(0.6, 1.4))
def test_a_joining_spring_interlaces_the_uncoupled_modes(k, L2):
    # K + k bbᵀ: each λ rises, none past the next uncoupled one (Weyl; rank one)
    text = RODS.format(EA1=1, EA2=1, L1=1, L2=L2, k=k, ends_a="fixed free", ends_b="fixed free", at_a="L1", at_b="L2")
    got = structure_omegas(text, 5)
    uncoupled = sorted(
        [(2 * n - 1) * math.pi / 2 for n in range(1, 7)] + [(2 * n - 1) * math.pi / (2 * L2) for n in range(1, 7)]
    )
    for i, w in enumerate(got):
        assert uncoupled[i] * (1 - 1e-6) <= w <= uncoupled[i + 1] * (1 + 1e-6)


def test_two_beams_and_a_lumped_mass_match_a_dense_numpy_model():
    # beam a clamped–free (EI 2), beam b pinned–free (EI 1, ρA 0.5, L 1.5); a(1) joined to b(0.75) by k1,
    # a mass m on z joined to a(0.5) by k2 and to b(1.5) by k3
    text = """coordinates: z
parameters: m = 0.3, k1 = 40, k2 = 25, k3 = 15
beam a length 1 EI=2 rhoA=1 ends clamped free
beam b length 1.5 EI=1 rhoA=0.5 ends pinned free
mass m at z
spring k1 stretch a(1) - b(0.75)
spring k2 stretch z - a(0.5)
spring k3 stretch z - b(1.5)
"""
    n = 64
    Ka, Ma = hermite_beam(n, 1.0, 2.0, 1.0)
    Kb, Mb = hermite_beam(n, 1.5, 1.0, 0.5)
    na, nb = Ka.shape[0], Kb.shape[0]
    size = na + nb + 1
    K, M = np.zeros((size, size)), np.zeros((size, size))
    K[:na, :na], M[:na, :na] = Ka, Ma
    K[na : na + nb, na : na + nb], M[na : na + nb, na : na + nb] = Kb, Mb
    z = size - 1
    M[z, z] = 0.3

    def w(member: str, x: float, length: float) -> int:  # the deflection dof of the node at x
        node = round(x / length * n)
        return 2 * node if member == "a" else na + 2 * node

    for k, i, j in ((40, w("a", 1.0, 1.0), w("b", 0.75, 1.5)), (25, z, w("a", 0.5, 1.0)), (15, z, w("b", 1.5, 1.5))):
        K[np.ix_([i, j], [i, j])] += k * np.array([[1, -1], [-1, 1]])
    gone = set(held(("clamped", "free"), na)) | {na + d for d in held(("pinned", "free"), nb)}
    keep = [i for i in range(size) if i not in gone]
    truth = np.sqrt(eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)[:6])
    assert structure_omegas(text) == pytest.approx(list(truth), rel=1e-7)


# ---- located refusals -----------------------------------------------------------------------------------------


def refused(text: str, command: str = "freq"):
    from vibcalc import answers

    problem = load(text)
    with pytest.raises(VibcalcError) as caught:
        if command == "freq":
            answers.frequencies(problem)
        elif command == "modes":
            answers.mode_shapes(problem)
        elif command == "response":
            answers.forced_response(problem)
        elif command == "simulate":
            answers.simulation(problem)
        elif command == "verify":
            answers.verification(problem)
    return caught.value


JOINED = RODS.format(EA1=1, EA2=1, L1=1, L2=1, k=2, ends_a="fixed free", ends_b="fixed free", at_a="L1", at_b="L2")


def test_two_members_with_one_name_are_refused_at_the_second():
    with pytest.raises(VibcalcError) as caught:
        load(JOINED.replace("rod b length", "rod a length").replace("b(L2)", "a(0)"))
    assert caught.value.span.line == 3 and "declared twice" in caught.value.message


def test_a_coupling_point_off_its_member_is_refused_at_the_position():
    with pytest.raises(VibcalcError) as caught:
        load(JOINED.replace("b(L2)", "b(2)"))
    assert caught.value.span.line == 4 and "off the rod" in caught.value.message


def test_a_structure_with_rigid_body_modes_is_refused_at_the_free_member():
    error = refused(
        JOINED.replace("ends fixed free\nspring", "ends free free\nspring").replace(
            "rod a length L1 EA=EA1 rhoA=1 ends fixed free", "rod a length L1 EA=EA1 rhoA=1 ends free free"
        )
    )
    assert error.span.line == 2 and "rigid-body modes: nothing holds the rod 'a'" in error.message


def test_a_member_joined_to_nothing_is_refused_at_its_line():
    error = refused(JOINED.replace("spring k stretch a(L1) - b(L2)\n", "spring k stretch a(L1)\n"))
    assert error.span.line == 3 and "not joined" in error.message


@pytest.mark.parametrize("command", ["modes", "response", "simulate", "verify"])
def test_questions_not_built_for_two_members_refuse_the_second(command):
    error = refused(JOINED, command)
    assert error.span.line == 3 and "second one" in error.message


def test_the_refusal_is_for_people_on_the_command_line(runner, tmp_path):
    path = tmp_path / "two.txt"
    path.write_text(JOINED, encoding="utf-8")
    result = runner.invoke(app, ["modes", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    assert f"{path}:3:1: error: 'vibcalc modes' analyses one continuous member a file yet" in result.stderr
    assert "^^^" in result.stderr and "hint:" in result.stderr and "Traceback" not in result.stderr


def test_a_timoshenko_beam_among_several_is_refused_at_its_line():
    text = """parameters: k = 5
beam a length 1 EI=1 rhoA=1 ends clamped free
beam b length 1 EI=1 rhoA=1 kGA=100 rhoI=0.01 ends clamped free
spring k stretch a(1) - b(1)
"""
    error = refused(text)
    assert error.span.line == 3 and "Timoshenko" in error.message
