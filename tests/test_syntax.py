"""The parser and the builder on valid input, and on attempts to run code."""

from __future__ import annotations

import sympy as sp

import pytest

from conftest import load
from vibcalc.errors import VibcalcError
from vibcalc.lang.syntax import normalise_name


def test_greek_input_is_spelled_by_name():
    assert normalise_name("θ1") == "theta1"
    assert normalise_name("Ω") == "Omega"
    assert normalise_name("λ") == "lambda"
    problem = load("coordinates: θ\nparameters: m, l, g\nmass m at (l*sin(θ), -l*cos(θ))\ngravity g\n")
    assert problem.coordinates[0].name == "theta"


def test_operators_and_precedence():
    problem = load("coordinates: x\nparameters: a = 2^3^2, b = -2^2, c = 2**3, d = 1e-3, e = .5\nmass a at x\n")
    values = {p.name: p.value for p in problem.parameters}
    assert values == {"a": 2**9, "b": -4, "c": 8, "d": sp.Rational(1, 1000), "e": sp.Rational(1, 2)}


def test_parameter_values_are_constant_expressions():
    problem = load("coordinates: x\nparameters: d = 0.02, J = pi*d^4/32, G = 79.3e9, alpha = pi/6\nmass J at x\n")
    values = {p.name: p.value for p in problem.parameters}
    assert values["J"] == sp.pi * sp.Rational(1, 50) ** 4 / 32
    assert values["G"] == 79_300_000_000
    assert values["alpha"] == sp.pi / 6


def test_geometry_helpers():
    problem = load(
        "coordinates: x\nparameters: m, L\npoint A = (0, 0)\npoint B = (x, L)\n"
        "let l = dist(A, B)\nlet n = norm(B - A)\nlet d = dot(B, (1, 0))\nmass m at B\n"
        "potential l - n + d - B.x + B.y - L\n"
    )
    energy = problem.elements[-1].expr
    assert sp.simplify(energy) == 0


def test_inertia_helpers():
    problem = load(
        "coordinates: x\nparameters: m, R\n"
        "let I = rod(m, R) + rod_end(m, R) + disc(m, R) + cylinder(m, R) + ring(m, R) + sphere(m, R) + shell(m, R)\n"
        "rotor I angle x\n"
    )
    m, R = sp.symbols("m R", positive=True)
    expected = m * R**2 * (sp.Rational(1, 12) + sp.Rational(1, 3) + sp.Rational(1, 2) * 2 + 1
                           + sp.Rational(2, 5) + sp.Rational(2, 3))
    assert sp.simplify(problem.elements[0].inertia - expected) == 0


def test_points_add_and_the_origin_adapts():
    problem = load("coordinates: a, b\nparameters: m\npoint P = O + (a, 0, 0)\npoint Q = P + (0, b, 0)\n"
                   "mass m at Q\n")
    assert problem.points[1].position.components == (problem.coordinates[0].symbol, problem.coordinates[1].symbol, 0)
    assert problem.dimension == 3


def test_time_derivatives_and_prescribed_motion():
    problem = load("coordinates: x\nparameters: m, W\npoint P = (x*cos(W*t), x*sin(W*t))\nmass m at P\n"
                   "kinetic m*x'^2/2\ndamper m rate x' + P.x'\n")
    x = problem.coordinates[0].symbol
    t = problem.time
    assert problem.elements[1].expr == problem.parameters[0].symbol * x.diff(t) ** 2 / 2


def test_comments_blank_lines_and_title():
    problem = load("# a comment\n\ntitle: A # title with a hash is cut at the hash? no: titles keep it\n"
                   "coordinates: x   # trailing\nparameters: m\nmass m at x\n")
    assert problem.title.startswith("A # title")


def test_gravity_directions():
    for along, direction in (("", None), (" along (1, -1)", (1, -1)), (" along -y", (0, -1))):
        problem = load(f"coordinates: x\nparameters: m, g\nmass m at (x, 0)\ngravity g{along}\n")
        gravity = problem.elements[-1]
        got = None if gravity.direction is None else gravity.direction.components
        assert got == direction


def test_gravity_that_cannot_act_is_reported():
    problem = load("coordinates: x\nparameters: m, g\nmass m at x\ngravity g\n")
    assert len(problem.warnings) == 1
    assert "scalar position" in problem.warnings[0].message


def test_overrides_change_values_and_their_dependents():
    problem = load("coordinates: x\nparameters: d = 1, J = 2*d\nmass J at x\n", overrides={"d": "3"})
    assert {p.name: p.value for p in problem.parameters} == {"d": 3, "J": 6}


def test_override_of_an_unknown_parameter():
    with pytest.raises(VibcalcError, match="'kk' is not a parameter") as info:
        load("coordinates: x\nparameters: k = 1\nmass k at x\n", overrides={"kk": "3"})
    assert info.value.hint == "did you mean 'k'?"


def test_override_with_a_bad_value_points_into_the_option():
    with pytest.raises(VibcalcError) as info:
        load("coordinates: x\nparameters: k = 1\nmass k at x\n", overrides={"k": "2x"})
    assert info.value.format().startswith("--set k=2x:1:2: error: unexpected 'x'")


@pytest.mark.parametrize(
    "payload",
    [
        "__import__('os').system('echo pwned')",
        "().__class__.__bases__[0].__subclasses__()",
        "lambda: 1",
        "'echo pwned'",
        '"text"',
        "exec('1')",
        "eval('1')",
        "open('x')",
        "x.__dict__",
        "[1, 2]",
        "{1: 2}",
        "x if x else x",
        "x; import os",
    ],
)
def test_injection_attempts_are_errors_and_run_nothing(payload, tmp_path, monkeypatch):
    import os

    called = []
    monkeypatch.setattr(os, "system", lambda *a: called.append(a))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(VibcalcError):
        load(f"coordinates: x\nparameters: m\nmass m at x\npotential {payload}\n")
    assert called == []
    assert list(tmp_path.iterdir()) == []


def test_no_eval_of_user_text_in_the_source():
    """The package never hands user text to eval, exec, sympify or parse_expr."""
    import re
    from pathlib import Path

    import vibcalc

    root = Path(vibcalc.__file__).parent
    for path in root.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        for banned in (r"\beval\(", r"\bexec\(", r"sympify\(", r"parse_expr\(", r"\bS\("):
            found = re.search(banned, text)
            assert found is None, f"{path.name} calls {banned}"


def test_byte_order_mark_and_crlf_are_accepted():
    problem = load("\ufeffcoordinates: x\r\nparameters: m = 1, k = 1\r\nmass m at x\r\nspring k stretch x\r\n")
    assert [c.name for c in problem.coordinates] == ["x"]


@pytest.mark.parametrize("text", ["", "title: only a title\n", "parameters: m = 1\n", "# just a comment\n"])
def test_a_problem_needs_coordinates(text):
    with pytest.raises(VibcalcError, match="declares no coordinates") as info:
        load(text, "p.txt")
    assert info.value.format().startswith("p.txt: error: the problem declares no coordinates")


def test_every_statement_rule_has_its_typed_class():
    import re
    from pathlib import Path

    from vibcalc.lang import nodes

    grammar = Path(nodes.__file__).with_name("grammar.lark").read_text(encoding="utf-8")
    statement_rules = set(re.findall(r"-> (\w+)", grammar.split("name_list:")[0]))
    assert len(statement_rules) == 19
    for rule in statement_rules:
        cls = getattr(nodes, "".join(word.capitalize() for word in rule.split("_")))
        assert issubclass(cls, nodes._Statement) and cls("span", *[None] * (len(cls.__dataclass_fields__) - 1)).kind == rule


def test_statements_parse_to_typed_nodes_with_options_in_any_order():
    from vibcalc.errors import Source
    from vibcalc.lang import nodes
    from vibcalc.lang.syntax import parse

    program = parse(Source("p", "spring k between P and Q along (1, 0) length L\nforce F on x\nabout x = 1"))
    spring, force, about = program.statements
    assert isinstance(spring, nodes.SpringBetween) and spring.length.id == "L" and isinstance(spring.along, nodes.Vector)
    assert isinstance(force, nodes.Force) and force.on.id == "x" and force.on.span.col == 12
    assert isinstance(about, nodes.About) and about.bindings[0].name == "x"
    with pytest.raises(VibcalcError, match="'length' is given twice"):
        parse(Source("p", "spring k between P and Q length L length L"))
