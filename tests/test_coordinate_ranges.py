"""A coordinate declared with a sign (``coordinates: r > 0``): the parser, the sympy sign, the equilibria
left out, and the spring pendulum's frequencies against the lecture note's closed form and against
sympy.physics.mechanics (LagrangesMethod, linearized), with and without the declaration."""

from __future__ import annotations

import json
import math
import operator
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me
from hypothesis import given, settings
from hypothesis import strategies as st

import vibcalc
from vibcalc.analysis.equilibria.ranges import enters_as_magnitude, inside
from vibcalc.cli import app
from vibcalc.errors import Source, VibcalcError
from vibcalc.lang import nodes as syn
from vibcalc.lang.build import load
from vibcalc.lang.syntax import parse

# MECH4426 Dynamics Lecture Note 2, Tutorial 2.2, with the spring between the pivot and the mass: its length
# is √(x² + y²) = |r|, which the note writes r - l0 (r is a length)
SPRING_BETWEEN = """title: Spring pendulum, spring between two points
coordinates: {r}, theta
parameters: {parameters}
point P = (r*sin(theta), -r*cos(theta))
mass m at P
spring k between O and P length l0
gravity g
"""
NUMBERS = {"m": 1.0, "k": 100.0, "l0": 0.5, "g": 9.81}
WITH_NUMBERS = "m = 1, k = 100, l0 = 0.5, g = 9.81"

OPERATORS = {">": operator.gt, ">=": operator.ge, "<": operator.lt, "<=": operator.le}


def problem(declared: bool, parameters: str = WITH_NUMBERS) -> str:
    return SPRING_BETWEEN.format(r="r > 0" if declared else "r", parameters=parameters)


# ---- the parser ------------------------------------------------------------------------------------------


def test_the_coordinates_line_reads_a_sign_beside_plain_names_and_families():
    statement = parse(Source("p.txt", "coordinates: x[1..2], r > 0, theta, s ≤ -1.5\n")).statements[0]
    kinds = [type(item).__name__ for item in statement.names]
    assert kinds == ["Family", "Ranged", "Ident", "Ranged"]
    r, s = statement.names[1], statement.names[3]
    assert (r.id, r.relation, r.span.col, r.span.end_col, r.id_span.end_col) == ("r", ">", 23, 28, 24)
    assert (s.id, s.relation) == ("s", "<=")  # ≤ as written is read as <=
    assert isinstance(s.bound, syn.Neg)


@settings(max_examples=60, deadline=None)
@given(
    relation=st.sampled_from(sorted(OPERATORS)),
    bound=st.fractions(min_value=-50, max_value=50, max_denominator=8),
    value=st.fractions(min_value=-60, max_value=60, max_denominator=8),
)
def test_a_declared_range_admits_what_the_comparison_admits_and_its_sign_never_contradicts_it(relation, bound, value):
    written = f"{float(bound):.6f}"  # a decimal the parser reads back exactly enough for the test
    bound = Fraction(written)
    built = load(f"coordinates: x {relation} {written}\nparameters: m, k\nmass m at x\nspring k stretch x\n")
    coordinate = built.coordinates[0]
    declared = coordinate.range
    assert declared is not None and declared.relation == relation
    assert sp.Rational(declared.bound) == sp.Rational(bound.numerator, bound.denominator)
    holds = OPERATORS[relation](value, bound)
    assert inside(declared, sp.Rational(value.numerator, value.denominator), {}) is holds
    # sympy's sign of x(t) is implied by the range: every value the range admits has that sign
    x = coordinate.symbol
    if holds:
        if x.is_positive:
            assert value > 0
        if x.is_nonnegative:
            assert value >= 0
        if x.is_negative:
            assert value < 0
        if x.is_nonpositive:
            assert value <= 0
    # and the sign is used wherever it is implied: r > 0 (or r > 2) is positive, so √(x²) = x
    assert bool(x.is_positive) == (relation in (">", ">=") and (bound > 0 or (relation == ">" and bound == 0)))


def test_a_positive_coordinate_takes_roots_and_magnitudes_of_itself_as_itself():
    r = load(problem(True)).coordinates[0].symbol
    assert sp.sqrt(r**2) == r and sp.Abs(r) == r
    plain = load(problem(False)).coordinates[0].symbol
    assert sp.sqrt(plain**2) != plain  # without the declaration nothing changes


@pytest.mark.parametrize(
    ("line", "column", "words"),
    [
        ("coordinates: r > , theta", 18, "a number follows the comparison"),
        ("coordinates: r >", 17, "a sign or a bound follows a name"),
        ("coordinates: r > k, theta", 18, "'k' is defined on line 3, so it has no value here"),
        ("coordinates: r > theta, theta", 18, "'theta' is a coordinate"),
        ("coordinates: r > (1, 2), theta", 18, "is a point or vector, not a number"),
        ("coordinates: r > sqrt(-1), theta", 18, "must be a real number"),
        ("coordinates: x[1..2] > 0, r, theta", 22, "a family x[1..N] takes no sign"),
        ("parameters: m > 0", 15, "parameters without values are taken positive"),
        ("about r > 0", 9, "declared for a coordinate, in the coordinates line"),
        ("steady r > 0", 8, "the sign of 'r' is declared in the coordinates line"),
    ],
)
def test_bad_declarations_are_refused_at_their_column_with_a_hint(line, column, words):
    text = f"title: t\n{line}\nparameters: m, k, g\nmass m at (r*sin(theta), -r*cos(theta))\nspring k stretch r\n"
    if not line.startswith("coordinates"):
        text = text.replace("parameters: m, k, g", "coordinates: r, theta\nparameters: m, k, g")
    with pytest.raises(VibcalcError) as caught:
        load(text, "p.txt")
    error = caught.value
    shown = str(error)
    assert error.span is not None and error.span.line == 2 and error.span.col == column, shown
    assert words in shown and "hint:" in shown and "^" in shown


def test_a_bound_with_a_parameter_of_unknown_size_is_refused_and_one_with_a_value_is_read():
    text = "coordinates: r > k\nparameters: m, k\nmass m at r\nspring k stretch r\n"
    with pytest.raises(VibcalcError, match="'k' is defined on line 2, so it has no value here"):
        load(text)
    above = "parameters: m, k\ncoordinates: r > k\nmass m at r\nspring k stretch r\n"
    with pytest.raises(VibcalcError, match="'k' has no value"):
        load(above)
    valued = load("parameters: m = 1, k = 2\ncoordinates: r > k\nmass m at r\nspring k stretch r\n")
    assert valued.coordinates[0].range.bound == 2 and valued.coordinates[0].symbol.is_positive


# ---- the spring pendulum: independent truths ---------------------------------------------------------------


def _lagranges_method_frequencies(values: dict) -> list[float]:
    """ω of the spring pendulum linearized by sympy.physics.mechanics about the hanging equilibrium: the spring's
    length is the distance |OP|, as vibcalc's 'between' has it, with r and θ polar coordinates."""
    r, theta = me.dynamicsymbols("r theta")
    m, k, l0, g = sp.symbols("m k l0 g", positive=True)
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", r * sp.sin(theta) * N.x - r * sp.cos(theta) * N.y)
    P.set_vel(N, P.pos_from(O).dt(N))
    bob = me.Particle("bob", P, m)
    length = sp.sqrt(P.pos_from(O).dot(N.x) ** 2 + P.pos_from(O).dot(N.y) ** 2)
    bob.potential_energy = m * g * P.pos_from(O).dot(N.y) + k * (length - l0) ** 2 / 2
    method = me.LagrangesMethod(me.Lagrangian(N, bob), [r, theta], frame=N)
    method.form_lagranges_equations()
    subs = {m: values["m"], k: values["k"], l0: values["l0"], g: values["g"]}
    rest = {r: values["l0"] + values["m"] * values["g"] / values["k"], theta: 0}
    rest.update({q.diff(me.dynamicsymbols._t, n): 0 for q in (r, theta) for n in (1, 2)})
    A, *_ = method.linearize(q_ind=[r, theta], qd_ind=[r.diff(), theta.diff()], A_and_B=True, op_point=rest)
    A = np.array(sp.Matrix(A).xreplace(subs).evalf(30), dtype=float)
    return sorted(abs(complex(s).imag) for s in np.linalg.eigvals(A) if complex(s).imag > 0)


def _note_frequencies(values: dict) -> list[float]:
    """The note's Eqs. (12) and (13): √(k/m) in r, √(g/(l0 + mg/k)) in θ."""
    m, k, l0, g = values["m"], values["k"], values["l0"], values["g"]
    return sorted([math.sqrt(k / m), math.sqrt(g / (l0 + m * g / k))])


@pytest.mark.parametrize("declared", [False, True], ids=["plain", "r>0"])
def test_spring_pendulum_frequencies_against_the_note_and_lagranges_method(declared):
    result = vibcalc.parse(problem(declared)).freq()
    found = sorted(result.frequencies.tolist())
    np.testing.assert_allclose(found, _note_frequencies(NUMBERS), rtol=1e-12)
    np.testing.assert_allclose(found, _lagranges_method_frequencies(NUMBERS), rtol=1e-12)
    equilibrium = result.to_dict()["equilibrium"]["values"]
    assert equilibrium["r"]["value"] == pytest.approx(0.5 + 9.81 / 100, rel=1e-14)
    assert equilibrium["theta"]["value"] == 0


@pytest.mark.parametrize("declared", [False, True], ids=["plain", "r>0"])
def test_spring_pendulum_closed_forms_are_the_notes(declared):
    result = vibcalc.parse(problem(declared, "m, k, l0, g")).freq()
    m, k, l0, g = sp.symbols("m k l0 g", positive=True)
    expected = [sp.sqrt(k / m), sp.sqrt(g / (l0 + m * g / k))]
    closed = [mode.closed_form.xreplace({s: sp.Symbol(str(s), positive=True) for s in mode.closed_form.free_symbols})
              for mode in result.modes]  # fmt: skip
    for want in expected:
        assert any(sp.simplify(c - want) == 0 for c in closed), (closed, want)


def test_the_declaration_takes_the_magnitude_out_of_lagranges_equations():
    def first_equation(declared: bool) -> sp.Expr:
        equation = vibcalc.parse(problem(declared, "m, k, l0, g")).derive().equations[0]
        # by name: r(t) is positive in one and not the other, the parameters are positive symbols in both
        names = {f: sp.Function(f.func.__name__)(t) for f in equation.atoms(sp.core.function.AppliedUndef)}
        return (equation.lhs - equation.rhs).xreplace(names)

    t = sp.Symbol("t")
    r, theta = sp.Function("r")(t), sp.Function("theta")(t)
    m, k, l0, g = sp.symbols("m k l0 g", positive=True)
    # the note's Eq. (9), r the spring's length: m r'' - m r θ'² + m g (-cos θ) + k (r - l0) = 0
    note = m * r.diff(t, 2) - m * r * theta.diff(t) ** 2 - m * g * sp.cos(theta) + k * (r - l0)
    assert sp.expand(first_equation(True) - note) == 0
    plain = first_equation(False)
    assert sp.expand(plain - note) == k * l0 - k * l0 * r / sp.sqrt(r**2)  # k·l0·r/√(r²) without the declaration


# ---- the equilibria left out ---------------------------------------------------------------------------------


def test_without_the_declaration_the_roots_at_negative_r_are_listed_with_a_hint():
    result = vibcalc.parse(problem(False)).freq()
    values = [eq["values"]["r"]["value"] for eq in result.to_dict()["equilibria"]]
    assert min(values) < 0  # the configuration seen through θ + π, unchanged behaviour
    assert any("declare it, 'coordinates: r > 0'" in note for note in result.notes)
    assert "excluded_equilibria" not in result.to_dict()


def test_with_the_declaration_the_roots_at_negative_r_are_named_in_a_note_and_in_json():
    result = vibcalc.parse(problem(True)).freq()
    data = result.to_dict()
    listed = [(eq["values"]["r"]["value"], eq["values"]["theta"]["value"]) for eq in data["equilibria"]]
    # r = l0 ± mg/k at θ = 0, π: the hanging one and the inverted one on a compressed spring (l0 > mg/k here)
    expected = sorted([(0.5 + 0.0981, 0.0), (0.5 - 0.0981, math.pi)])
    np.testing.assert_allclose(sorted(listed), expected, rtol=1e-12)
    excluded = data["excluded_equilibria"]
    assert [x["outside"] for x in excluded] == ["r > 0", "r > 0"] and {x["line"] for x in excluded} == {2}
    outside = sorted((x["values"]["r"]["value"], x["values"]["theta"]["value"]) for x in excluded)
    # the same two configurations seen through θ + π: r = -(l0 ± mg/k)
    np.testing.assert_allclose(outside, sorted([(-(0.5 + 0.0981), math.pi), (-(0.5 - 0.0981), 0.0)]), rtol=1e-12)
    notes = [n for n in result.notes if "is outside r > 0, declared at line 2" in n]
    assert len(notes) == 2 and any("r = -0.5981" in n for n in notes)
    assert not any("declare it" in note for note in result.notes)


def test_the_excluded_equilibria_are_in_the_text_on_stderr_and_in_the_json_on_stdout(runner, tmp_path):
    path = tmp_path / "spring.txt"
    path.write_text(problem(True), encoding="utf-8")
    text = runner.invoke(app, ["freq", str(path)])
    assert text.exit_code == 0
    assert "the root r = -0.5981, theta = pi of the static equations is not listed as an equilibrium" in text.stderr
    assert "-0.5981" not in text.stdout
    out = runner.invoke(app, ["freq", str(path), "--json"])
    data = json.loads(out.stdout)
    assert len(data["excluded_equilibria"]) == 2


def test_a_problem_whose_only_equilibrium_is_outside_is_refused_at_the_declaration(runner, tmp_path):
    path = tmp_path / "hanging.txt"
    path.write_text(
        "coordinates: y > 0\nparameters: m = 1, k = 100, g = 9.81\nmass m at (0, y)\nspring k stretch y\ngravity g\n",
        encoding="utf-8",
    )
    result = runner.invoke(app, ["freq", str(path)])
    assert result.exit_code == 1 and result.stdout == ""
    assert "hanging.txt:1:14: error: no equilibrium lies in the declared range" in result.stderr
    assert "y = -g*m/k = -0.0981 is outside y > 0, declared at line 1" in result.stderr
    assert "Traceback" not in result.stderr


def test_magnitude_detection_needs_the_coordinate_squared_under_the_root():
    r, theta, x = sp.symbols("r theta x", real=True)
    assert enters_as_magnitude(sp.Abs(r) * 3, r)
    assert enters_as_magnitude(sp.sqrt(4 * r**2), r)
    assert not enters_as_magnitude(sp.sqrt(x**2 + r**2), r)  # a Cartesian distance: r may be negative
