"""The parser and the builder on valid input, and on attempts to run code."""

from __future__ import annotations

import pytest
import sympy as sp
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
    expected = (
        m
        * R**2
        * (sp.Rational(1, 12) + sp.Rational(1, 3) + sp.Rational(1, 2) * 2 + 1 + sp.Rational(2, 5) + sp.Rational(2, 3))
    )
    assert sp.simplify(problem.elements[0].inertia - expected) == 0


def test_points_add_and_the_origin_adapts():
    problem = load("coordinates: a, b\nparameters: m\npoint P = O + (a, 0, 0)\npoint Q = P + (0, b, 0)\nmass m at Q\n")
    assert problem.points[1].position.components == (problem.coordinates[0].symbol, problem.coordinates[1].symbol, 0)
    assert problem.dimension == 3


def test_time_derivatives_and_prescribed_motion():
    problem = load(
        "coordinates: x\nparameters: m, W\npoint P = (x*cos(W*t), x*sin(W*t))\nmass m at P\n"
        "kinetic m*x'^2/2\ndamper m rate x' + P.x'\n"
    )
    x = problem.coordinates[0].symbol
    t = problem.time
    assert problem.elements[1].expr == problem.parameters[0].symbol * x.diff(t) ** 2 / 2


def test_comments_blank_lines_and_title():
    problem = load(
        "# a comment\n\ntitle: A # title with a hash is cut at the hash? no: titles keep it\n"
        "coordinates: x   # trailing\nparameters: m\nmass m at x\n"
    )
    assert problem.title.startswith("A # title")


def test_gravity_directions():
    for along, direction in (("", None), (" along (1, -1)", (1, -1)), (" along -y", (0, -1))):
        problem = load(f"coordinates: x\nparameters: m, g\nmass m at (x, 0)\ngravity g{along}\n")
        gravity = problem.elements[-1]
        got = None if gravity.direction is None else gravity.direction.components
        assert got == direction


def test_gravity_that_cannot_act_is_reported():
    problem = load("coordinates: x, y\nparameters: m, g\nmass m at x\nmass m at (0, y)\ngravity g\n")
    assert len(problem.warnings) == 1
    assert "scalar position" in problem.warnings[0].message


def test_gravity_that_acts_on_nothing_is_an_error():
    with pytest.raises(VibcalcError, match="gravity acts on nothing") as info:
        load("coordinates: x\nparameters: m, g\nmass m at x\ngravity g\n")
    assert info.value.span.line == 4


def test_gravity_along_the_x_axis_points_lines_down():
    """'along x' with no coordinate x: a mass at a scalar position on a spring sags by m g/k (by hand)."""
    from vibcalc import answers

    result = answers.frequencies(
        load(
            "coordinates: u\nparameters: m = 2, k = 800, g = 9.81\nmass m at u\nspring k stretch u\ngravity g along x\n"
        )
    )
    assert result.findings.equilibrium.numeric["u"] == pytest.approx(2 * 9.81 / 800, rel=1e-12)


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
    assert info.value.format().startswith("--set k=2x:1:2: error: unexpected 'x' after a number")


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

    from vibcalc.lang import nodes, velocity_nodes

    grammar = Path(nodes.__file__).with_name("grammar.lark").read_text(encoding="utf-8")
    statement_rules = set(re.findall(r"-> (\w+)", grammar.split("name_list:")[0]))
    # 19 + steady, force_at, moment, point_item, for_loop, member; frame, rigid_body, steady_rate; rolling, knife
    assert len(statement_rules) == 30
    for rule in statement_rules:
        name = "".join(word.capitalize() for word in rule.split("_"))
        cls = getattr(nodes, name, None) or getattr(velocity_nodes, name)
        assert (
            issubclass(cls, nodes._Statement)
            and cls("span", *[None] * (len(cls.__dataclass_fields__) - 1)).kind == rule
        )


def test_statements_parse_to_typed_nodes_with_options_in_any_order():
    from vibcalc.errors import Source
    from vibcalc.lang import nodes
    from vibcalc.lang.syntax import parse

    program = parse(Source("p", "spring k between P and Q along (1, 0) length L\nforce F on x\nabout x = 1"))
    spring, force, about = program.statements
    assert (
        isinstance(spring, nodes.SpringBetween) and spring.length.id == "L" and isinstance(spring.along, nodes.Vector)
    )
    assert isinstance(force, nodes.Force) and force.on.id == "x" and force.on.span.col == 12
    assert isinstance(about, nodes.About) and about.bindings[0].name == "x"
    with pytest.raises(VibcalcError, match="'length' is given twice"):
        parse(Source("p", "spring k between P and Q length L length L"))


# ---- hostile input (issue 14): every input ends quickly with a clean error ---------------------

HOSTILE_HEAD = "coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\n"


def _chain(first: str, step: str, count: int) -> str:
    return HOSTILE_HEAD + first + "\n" + "".join(step.format(i=i, j=i + 1) + "\n" for i in range(count))


@pytest.mark.parametrize(
    "text, message",
    [
        (_chain("let b0 = 10^200", "let b{j} = b{i}*b{i}", 18), "number is too large"),
        (_chain("let a0 = x", "let a{j} = (a{i}+x)*(a{i}-x)", 22), "expression is too large"),
        (_chain("let a0 = x", "let a{j} = sin(a{i})", 200), "nested more than"),
        (_chain("let a0 = x", "let a{j} = a{i}^2", 200), "exponent is too large"),
        (_chain("let a0 = x", "let a{j} = a{i} + x*a{i}", 200), "expression is too large"),
        (HOSTILE_HEAD + "potential " + "+".join(["x"] * 481), "too many operators"),
        (HOSTILE_HEAD + "potential " + "-" * 500 + "x", "too many operators"),
        (HOSTILE_HEAD + "potential " + "^".join(["x"] * 240), "expression is too large"),
        ("coordinates: x\nparameters: m = 9^999*9^999*9^999*9^999*9^999\n", "number is too large"),
        ("coordinates: x\nparameters: k = 800 + sqrt(-1)*1e-13\n", "not a real number"),
    ],
    ids=[
        "square-chain",
        "product-chain",
        "sin-200-deep",
        "power-chain",
        "sum-chain",
        "480-operators",
        "500-minus",
        "power-tower",
        "9^999-product",
        "tiny-imaginary",
    ],
)
def test_values_and_expressions_are_bounded(text, message):
    # the cap's own message: refused by the bound before the value is built, not by sympy giving up
    with pytest.raises(VibcalcError, match=message):
        load(text, "p.txt")


@pytest.mark.parametrize(
    "text",
    [
        "potential " + "+".join(["x"] * 240),
        "potential " + "-" * 240 + "x",
        "potential " + "*".join(["x"] * 240),
        "let a0 = x\n" + "".join(f"let a{i + 1} = -(a{i})\n" for i in range(200)),
    ],
    ids=["240-plus", "240-minus", "240-times", "200-let-nesting"],
)
def test_long_but_allowed_lines_build_without_recursion_errors(text):
    load(HOSTILE_HEAD + text, "p.txt")


@pytest.mark.parametrize(
    "about, message",
    [({"x": "1e300"}, "too large"), ({"x": "sqrt(-1)"}, "not a real number"), ({"x": "acos(2)"}, "not a real")],
)
def test_about_values_must_be_real_and_finite(about, message):
    with pytest.raises(VibcalcError, match=message) as info:
        load(HOSTILE_HEAD, "p.txt", about=about)
    assert info.value.format().startswith(f"--about x={about['x']}:1:1: error:")


def test_about_in_the_file_is_checked_the_same_way():
    with pytest.raises(VibcalcError, match="not a real number"):
        load(HOSTILE_HEAD + "about x = sqrt(-1)", "p.txt")


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_endless_devices_end_quickly_and_cleanly(device):
    import os

    from vibcalc.lang.reading import MAX_FILE_BYTES, read_bounded

    if not os.path.exists(device):
        pytest.skip(f"no {device} here")
    asked = []

    class Counted:  # the device, counting what is read from it: one read, of the limit and a byte
        def __init__(self, handle):
            self.handle = handle

        def read(self, size=-1):
            asked.append(size)
            return self.handle.read(size)

    with open(device, "rb") as handle, pytest.raises(VibcalcError) as info:
        read_bounded(Counted(handle), device)
    assert asked == [MAX_FILE_BYTES + 1]
    assert info.value.format().startswith(f"{device}: error: ")


def test_reading_is_capped_and_checked():
    import io

    from vibcalc.lang.reading import MAX_FILE_BYTES, read_bounded

    class Counting(io.BytesIO):
        asked: list[int] = []

        def read(self, size=-1):
            self.asked.append(size)
            return super().read(size)

    big = Counting(b"# " + b"x" * MAX_FILE_BYTES)
    with pytest.raises(VibcalcError, match="larger than 10 MB") as info:
        read_bounded(big, "-")
    assert big.asked == [MAX_FILE_BYTES + 1]
    assert info.value.format().startswith("<stdin>: error: is larger than 10 MB")
    with pytest.raises(VibcalcError, match=r"not UTF-8 text \(byte 4, line 2\)"):
        read_bounded(io.BytesIO(b"a\nb\xff"), "p.txt")
    assert read_bounded(io.StringIO("coordinates: x\n"), "-") == "coordinates: x\n"
    assert read_bounded(io.BytesIO("θ\n".encode()), "p.txt") == "θ\n"


def test_the_first_over_long_line_stops_the_parse():
    text = "coordinates: " + ", ".join(f"q{i}" for i in range(1000))
    with pytest.raises(VibcalcError) as info:
        load(text + "\n" + "x" * 10**6, "p.txt")
    message = info.value.format()
    assert message.startswith("p.txt:1:1001: error: line is too long (5901 characters, at most 1000)")
    first, caret = message.splitlines()[1:3]
    assert len(first) < 140 and first.count("\u2026") == 2
    assert first[caret.index("^")] == text[1000]  # the caret still points at column 1001


@pytest.mark.parametrize(
    "text, line, col, char",
    [
        (HOSTILE_HEAD + "# from the catalogue\x1cspring 1e6 stretch x\n", 5, 21, "\\x1c"),
        (HOSTILE_HEAD + "# a comment\x85spring 1e6 stretch x\n", 5, 12, "\\x85"),
        ("title: a\x1b]0;owned\x07\n" + HOSTILE_HEAD, 1, 9, "\\x1b"),
        (HOSTILE_HEAD + "spring k\x0bstretch x\n", 5, 9, "\\x0b"),
        (HOSTILE_HEAD + "# ok \u2028spring 1e6 stretch x\n", 5, 6, "\\u2028"),
        (HOSTILE_HEAD + "potential x # \u202e hidden\n", 5, 15, "\\u202e"),
    ],
    ids=["x1c-in-comment", "nel-in-comment", "esc-bel-in-title", "vertical-tab", "line-separator", "bidi-override"],
)
def test_control_characters_are_refused_where_they_stand(text, line, col, char):
    with pytest.raises(VibcalcError) as info:
        load(text, "p.txt")
    message = info.value.format()
    assert message.startswith(f"p.txt:{line}:{col}: error: control character {char} in the text")
    assert "\x1b" not in message and "\x07" not in message and "\x85" not in message


def test_lines_are_counted_as_cat_counts_them():
    # \n, \r\n and \r end lines; the error on the last line is reported at line 6 of `cat -A`
    text = (
        "coordinates: x\r\nparameters: m = 1, k = 4\rmass m at x\nspring k stretch x\r\n# note\nspring kk stretch x\n"
    )
    with pytest.raises(VibcalcError) as info:
        load(text, "p.txt")
    assert info.value.format().startswith("p.txt:6:8: error: undefined name 'kk'")


def test_echoed_option_text_is_escaped():
    with pytest.raises(VibcalcError) as info:
        load(HOSTILE_HEAD, "p.txt", overrides={"k": "\x1b]0;owned\x07"})
    message = info.value.format()
    assert "\x1b" not in message and "\x07" not in message
    assert message.startswith("--set k=\\x1b]0;owned\\x07:1:1: error: control character \\x1b")


def test_long_lines_are_shown_as_a_window_around_the_caret():
    from vibcalc.errors import Source, Span
    from vibcalc.errors import VibcalcError as Error

    line = "a" * 300 + "BAD" + "b" * 300
    message = Error("bad", Span(1, 301, 304), source=Source("p.txt", line)).format()
    shown, caret = message.splitlines()[1:]
    assert shown.startswith("  1 | \u2026") and shown.endswith("\u2026")
    assert len(shown) <= 6 + 2 + 120
    assert shown[caret.index("^") : caret.index("^") + 3] == "BAD" and caret.count("^") == 3
    short = Error("bad", Span(1, 3, 4), source=Source("p.txt", "ab\x1bc")).format()
    assert short.splitlines()[1:] == ["  1 | ab\\x1bc", "    |   ^^^^"]


def test_too_many_lines_are_refused_before_parsing():
    from vibcalc.lang.reading import MAX_LINES

    with pytest.raises(VibcalcError, match=f"more than {MAX_LINES} lines") as info:
        load("coordinates: x\n" * (MAX_LINES + 1), "p.txt")
    assert info.value.span.line == MAX_LINES + 1


# ---- parser tables (issue 11): shipped in the package, never a pickle -----------------------------


def test_shipped_parser_tables_match_the_grammar_and_lark():
    import lark

    from vibcalc.lang import _grammar_tables as shipped
    from vibcalc.lang import tables

    assert shipped.GRAMMAR_SHA256 == tables.grammar_digest(), "grammar.lark changed: run python -m vibcalc.lang.tables"
    assert shipped.LARK_VERSION == lark.__version__, "lark changed: run python -m vibcalc.lang.tables"
    # (lark numbers its states differently from run to run, so the text itself is not compared;
    # the next test compares what the tables do)


def test_the_shipped_parser_parses_as_one_built_from_the_grammar():
    from conftest import PROBLEMS
    from lark import Lark

    from vibcalc.lang import tables

    fresh = Lark(tables.GRAMMAR.read_text(encoding="utf-8"), cache=False, **tables.OPTIONS)
    lines = [
        "spring k between (0, 0) and P along -y length l0",
        "about x = -2^-3^2, theta = pi/2",
        "kinetic m*(x'^2 + (r*theta')**2)/2 + P.x",
        "force F*cos(Omega*t) on x",
    ]
    for problem in PROBLEMS:
        lines += [
            line.split("#")[0]
            for line in problem.read_text(encoding="utf-8").splitlines()
            if line.split("#")[0].strip() and not line.startswith("title")
        ]
    for line in lines:
        assert tables.parser().parse(line, start="start") == fresh.parse(line, start="start")
    for bad in ["mass m at", "spring 2k stretch x", "mass m at (x, y"]:
        errors = []
        for parser in (tables.parser(), fresh):
            try:
                parser.parse(bad, start="start")
            except Exception as exc:  # noqa: BLE001 - comparing lark's own exceptions
                # the shipped code's classes are lark's, from its own module
                errors.append((type(exc).__name__, getattr(exc, "column", None), sorted(getattr(exc, "expected", ()))))
        assert len(errors) == 2 and errors[0] == errors[1]


def test_shipped_parser_code_is_what_lark_generates():
    """_lark_standalone.py is exactly lark's standalone generator's code for the installed lark (its
    tables stay in _grammar_tables.py, compared above), so regenerating gives the committed file."""
    from vibcalc.lang import tables

    assert tables.STANDALONE.read_text(encoding="utf-8") == tables.generate_standalone(), (
        "lark changed: run python -m vibcalc.lang.tables"
    )


def test_parsing_does_not_import_the_lark_package():
    """The shipped standalone parser replaces the lark package at run time (≈ 20 ms of every run)."""
    import subprocess
    import sys

    code = (
        "import sys\nfrom vibcalc.lang.build import load\n"
        "load('coordinates: x\\nmass 1 at x\\nspring 1 stretch x\\n')\n"
        "print(sorted(m for m in sys.modules if m == 'lark' or m.startswith('lark.')))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_no_pickle_and_no_cache_file_anywhere(tmp_path, monkeypatch):
    import re
    import subprocess
    import sys
    from pathlib import Path

    import vibcalc.lang

    for path in Path(vibcalc.lang.__file__).parent.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert not re.search(r"import pickle|pickle\.load|cache=True|cache=_", text), path.name
    # a fresh process that parses writes nothing in the cache or temporary directories
    env = {
        "XDG_CACHE_HOME": str(tmp_path / "cache"),
        "HOME": str(tmp_path),
        "TMPDIR": str(tmp_path / "tmp"),
        "PATH": "/usr/bin:/bin",
    }
    (tmp_path / "tmp").mkdir()
    code = "from vibcalc.lang.build import load; load('coordinates: x\\nmass 1 at x\\nspring 1 stretch x\\n')"
    subprocess.run([sys.executable, "-c", code], env=env, check=True)
    assert list((tmp_path / "tmp").iterdir()) == [] and not (tmp_path / "cache").exists()


@pytest.mark.parametrize(
    "value, message",
    [
        ("1e300*1e300", "too large to compute with"),
        ("exp(1000)", "too large to compute with"),
        ("log(-1)", r"not a real number \(I\*pi\)"),
        ("acos(2)", "not a real number"),
    ],
)
def test_parameter_values_must_be_real_and_representable(value, message):
    with pytest.raises(VibcalcError, match=message) as info:
        load(HOSTILE_HEAD, "p.txt", overrides={"k": value})
    assert info.value.format().startswith(f"--set k={value}:1:1: error:")


def test_gravity_along_minus_y_pulls_points_down_when_a_coordinate_is_named_y_too():
    """Coordinates x, y of a point and 'gravity g along -y' mean the axis (it used to read y as the
    coordinate, pull no point, and stop with "gravity acts on nothing"). By hand: a mass m on a spring k of
    natural length l to the origin hangs at y = −(l + m g/k); it swings at ω² = g/L (L = l + m g/k, the
    tension m g over L as stiffness, m as inertia) and bounces at ω² = k/m."""
    import math

    from vibcalc import answers

    m, k, g, l = 1.0, 100.0, 9.81, 1.0
    text = (
        f"coordinates: x, y\nparameters: m = {m}, k = {k}, g = {g}, l = {l}\nmass m at (x, y)\n"
        "spring k between (x, y) and (0, 0) length l\ngravity g along -y\nabout y = -1\n"
    )
    result = answers.frequencies(load(text))
    L = l + m * g / k
    assert result.findings.equilibrium.numeric["y"] == pytest.approx(-L, rel=1e-12)
    assert sorted(md.omega for md in result.modes) == pytest.approx([math.sqrt(g / L), math.sqrt(k / m)], rel=1e-12)


def test_gravity_along_a_coordinate_named_y_still_points_lines_down():
    """A mass on a line at the scalar position y, 'gravity g along -y': V = m g y, so a spring k sags to
    y = −m g/k (by hand); 'along y' pulls the other way."""
    from vibcalc import answers

    for along, sag in (("-y", -1), ("y", 1)):
        text = (
            "coordinates: y\nparameters: m = 2, k = 800, g = 9.81\nmass m at y\nspring k stretch y\n"
            f"gravity g along {along}\n"
        )
        result = answers.frequencies(load(text))
        assert result.findings.equilibrium.numeric["y"] == pytest.approx(sag * 2 * 9.81 / 800, rel=1e-12)


@pytest.mark.parametrize("axis, coordinate", [("-x", "x"), ("-y", "y")])
def test_gravity_along_an_axis_written_before_3d_points_fits_them(axis, coordinate):
    """'gravity g along -x' on the line before a 3-D point was taken as a 2-D direction, and the point then
    refused ("this point is 3-D but the problem is 2-D", naming the gravity line as a point). By hand: a mass
    m held by springs k on each coordinate sags by m g/k along the axis; ω = √(k/m) twice."""
    import math

    from vibcalc import answers

    text = (
        f"coordinates: x, y\nparameters: m = 2, k = 800, g = 9.81\ngravity g along {axis}\n"
        "mass m at (x, y, 0)\nspring k stretch x\nspring k stretch y\n"
    )
    result = answers.frequencies(load(text))
    assert result.findings.equilibrium.numeric[coordinate] == pytest.approx(-2 * 9.81 / 800, rel=1e-12)
    other = "y" if coordinate == "x" else "x"
    assert result.findings.equilibrium.numeric[other] == 0
    assert [md.omega for md in result.modes] == pytest.approx([math.sqrt(400)] * 2, rel=1e-12)


def test_gravity_along_a_coordinate_named_z_pulls_lines_and_warns_for_plane_points():
    """A coordinate named z is a line's, and 'along -z' points it down (the mass at z sags by m g/k = 0.1,
    by hand); a point in the plane cannot be pulled along z: a warning, not a silent zero."""
    from vibcalc import answers

    text = (
        "coordinates: x, z\nmass 1 at (x, 0)\nmass 1 at z\nspring 100 stretch x\nspring 100 stretch z\n"
        "gravity 10 along -z\n"
    )
    problem = load(text)
    assert [w.message for w in problem.warnings] == ["gravity along z cannot act on a point in the plane"]
    assert problem.warnings[0].span.line == 2
    result = answers.frequencies(problem)
    assert result.findings.equilibrium.numeric == pytest.approx({"x": 0.0, "z": -0.1}, rel=1e-12)
