"""Symbolic parameters: the sign of a stiffness or ω² decided as the physics has it, never an imaginary ω.

Independent truths: the pendulum under a constant moment by hand (θ₀ = asin(M0/(m g l)), ω² = g cos θ₀ / l)
and sympy.physics.mechanics LagrangesMethod linearised at both equilibria; the bundled problems' values.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

import vibcalc
from vibcalc.errors import VibcalcError

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
VALUES = {"m": 1.0, "l": 1.0, "g": 9.81, "M0": 3.0}

MOMENT = """title: Pendulum under a constant moment
coordinates: theta
parameters: m, l, g, M0
point P = (l*sin(theta), -l*cos(theta))
mass m at P
gravity g
moment M0 on theta
"""


def _number(expr: str, values: dict) -> complex:
    symbols = {name: sp.Symbol(name, positive=True) for name in values}
    parsed = sp.sympify(expr, locals=symbols)
    return complex(sp.N(parsed.xreplace({symbols[n]: v for n, v in values.items()})))


def _lagrange_k_over_m(theta0: float) -> float:
    """K/M of the pendulum under a moment, linearised at θ₀ by LagrangesMethod with the values."""
    from sympy.physics import mechanics as me

    th = me.dynamicsymbols("theta")
    m, l, g, M0 = (VALUES[k] for k in ("m", "l", "g", "M0"))
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (th, N.z))
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", l * sp.sin(th) * N.x - l * sp.cos(th) * N.y)
    P.v2pt_theory(O, N, A)
    bob = me.Particle("bob", P, m)
    L = me.Lagrangian(N, bob) - m * g * P.pos_from(O).dot(N.y)
    lm = me.LagrangesMethod(L, [th], forcelist=[(A, M0 * N.z)], frame=N)
    lm.form_lagranges_equations()
    thd = th.diff()
    linear, _, _ = lm.linearize(q_ind=[th], qd_ind=[thd], A_and_B=True, op_point={th: theta0, thd: 0})
    return -float(sp.N(linear[1, 0]))  # ẍ = A[1,0] δθ: ω² = −A[1,0]


def test_the_moment_pendulum_analyses_its_stable_equilibrium_with_the_hand_omega():
    d = vibcalc.parse(MOMENT).freq().to_dict()
    theta0 = math.asin(VALUES["M0"] / (VALUES["m"] * VALUES["g"] * VALUES["l"]))
    chosen = _number(d["equilibrium"]["values"]["theta"]["expr"], VALUES).real
    assert chosen == pytest.approx(theta0, rel=1e-12)
    assert d["equilibrium"]["stability"] in ("stable", "conditional")
    (mode,) = d["modes"]
    assert mode["kind"] == "oscillatory"
    w2 = _number(mode["omega_squared"]["expr"], VALUES)
    by_hand = VALUES["g"] / VALUES["l"] * math.cos(theta0)
    assert w2.real == pytest.approx(by_hand, rel=1e-12) and w2.imag == 0
    assert w2.real == pytest.approx(_lagrange_k_over_m(theta0), rel=1e-9)
    other = next(e for e in d["equilibria"] if not e["chosen"])
    assert _number(other["values"]["theta"]["expr"], VALUES).real == pytest.approx(math.pi - theta0, rel=1e-12)
    assert other["stability"] == "unstable"


def test_the_moment_pendulum_about_its_top_equilibrium_is_unstable_not_an_imaginary_omega():
    d = vibcalc.parse(MOMENT).freq(about={"theta": 3}).to_dict()
    theta0 = math.asin(VALUES["M0"] / (VALUES["m"] * VALUES["g"] * VALUES["l"]))
    assert _number(d["equilibrium"]["values"]["theta"]["expr"], VALUES).real == pytest.approx(math.pi - theta0)
    assert d["equilibrium"]["stability"] == "unstable"
    (mode,) = d["modes"]
    assert mode["kind"] == "unstable" and mode["closed_form"] is None
    sigma = _number(mode["growth_rate_closed_form"]["expr"], VALUES)
    assert sigma.imag == 0
    assert -(sigma.real**2) == pytest.approx(_lagrange_k_over_m(math.pi - theta0), rel=1e-9)


def _symbolic_variant(name: str) -> str:
    """The bundled problem with every parameter's value removed."""
    text = (PROBLEMS / name).read_text()
    line = next(x for x in text.splitlines() if x.startswith("parameters:"))
    names = [part.split("=")[0].strip() for part in line[len("parameters:") :].split(",")]
    return text.replace(line, "parameters: " + ", ".join(names)), names


def _file_values(name: str) -> dict:
    line = next(x for x in (PROBLEMS / name).read_text().splitlines() if x.startswith("parameters:"))
    out = {}
    for i, part in enumerate(line[len("parameters:") :].split(",")):
        key, _, value = (s.strip() for s in part.partition("="))
        out[key] = float(value) if value else 1.0 + 0.37 * i  # a file without values: distinct positive ones
    return out


def _holds(condition: str, values: dict) -> bool:
    symbols = {name: sp.Symbol(name, positive=True) for name in values}
    relation = sp.sympify(condition, locals=symbols)
    return bool(relation.xreplace({symbols[n]: v for n, v in values.items()}))


@pytest.mark.parametrize(
    "name",
    [
        "pendulum-constant-moment.txt",
        "rotating-hoop.txt",
        "spring-pendulum.txt",
        "inverted-pendulum.txt",
        "simple-pendulum.txt",
        "pendulum-horizontal-force.txt",
    ],
)
def test_no_omega_is_imaginary_where_the_condition_holds(name):
    text, _ = _symbolic_variant(name)
    values = _file_values(name)
    d = vibcalc.parse(text).freq().to_dict()
    eq = d["equilibrium"]
    if eq["stability"] == "conditional":
        if not _holds(eq["condition"]["expr"], values):
            return
    for mode in d["modes"]:
        for key in ("closed_form", "growth_rate_closed_form"):
            if mode[key] is not None:
                number = _number(mode[key]["expr"], values)
                assert abs(number.imag) <= 1e-12 * max(1.0, abs(number.real)), (name, mode)
        assert "DiracDelta" not in str(mode)


SPRING = """title: a spring of free length l0 from the origin
coordinates: x
parameters: m, k, l0
point P = (x, 0)
mass m at P
spring k between O and P length l0
"""
POTENTIAL = "coordinates: x\nparameters: m, k, l0\nmass m at x\npotential k*(abs(x) - l0)^2/2\n"
SPRING_VALUES = {"m": 2.0, "k": 50.0, "l0": 0.3}


@pytest.mark.parametrize("text", [SPRING, POTENTIAL])
def test_a_spring_from_the_origin_rests_at_plus_and_minus_its_free_length_with_k_over_m(text):
    """By hand: V = k(|x| − l₀)²/2 is smooth off x = 0, V' = 0 at x = ±l₀, V'' = k there: ω² = k/m."""
    d = vibcalc.parse(text).freq().to_dict()
    assert "DiracDelta" not in repr(d)
    found = sorted(_number(e["values"]["x"]["expr"], SPRING_VALUES).real for e in d["equilibria"])
    assert found == pytest.approx([-0.3, 0.3], rel=1e-12)
    assert all(e["stability"] == "stable" for e in d["equilibria"])
    (mode,) = d["modes"]
    assert mode["kind"] == "oscillatory"
    assert _number(mode["omega_squared"]["expr"], SPRING_VALUES) == pytest.approx(50.0 / 2.0, rel=1e-12)


def test_a_rest_only_on_a_kink_is_refused_with_symbols_as_with_values():
    """A cable T·|x| has no smooth rest: x = 0 is its kink (δ(0) in K), refused as E302, never a number."""
    text = "coordinates: x\nparameters: m, T\npoint P = (x, 0)\nmass m at P\ncable T between O and P\n"
    with pytest.raises(VibcalcError) as refused:
        vibcalc.parse(text).freq()
    assert refused.value.code == "E302" and "kink" in str(refused.value)


@given(
    st.integers(-3, 3).filter(bool),
    st.integers(0, 2),
    st.floats(0.1, 10),
    st.floats(0.1, 10),
    st.floats(0.1, 10),
)
def test_a_sign_decided_with_its_root_positive_is_the_sign_of_the_number(c, p, a, b, k):
    """Where the root's base is positive (the equilibrium exists), the decided sign is the float's."""
    from vibcalc.analysis.signs import real_roots_positive

    A, B, K = sp.symbols("A B K", positive=True)
    expr = c * K ** (p - 1) * sp.sqrt(A - B) + (K if p == 2 else 0) * sp.sqrt(A - B) ** 3
    rooted, bases = real_roots_positive(expr)
    assert bases == (A - B,)
    assume(a > b)
    number = float(expr.xreplace({A: a, B: b, K: k}))
    if rooted.is_positive:
        assert number > 0
    if rooted.is_negative:
        assert number < 0


def test_two_different_roots_are_left_undecided():
    """√B₁·√B₂ is real and positive with both B < 0 (√−1·√−1 = −1 is not): nothing is assumed."""
    from vibcalc.analysis.signs import real_roots_positive

    A, B = sp.symbols("A B", positive=True)
    expr = sp.sqrt(A - B) * sp.sqrt(B - 2 * A)
    assert real_roots_positive(expr) == (expr, ())
