"""Malformed problem files: each gives its exact message, line, column and hint.

These strings were reviewed by hand; a change in wording is a change in
what users read, so it must be deliberate."""

import pytest

from vibcalc.errors import VibcalcError
from vibcalc.lang.build import load

H = "coordinates: x\nparameters: m = 1, k = 4\n"
P = "coordinates: theta\nparameters: m = 1, g = 9.81, l = 2\n"

CASES = [
    pytest.param(
        H + "mass m at x\ncable k between 0 and x",
        "p.txt:4:17: error: a cable joins two points [E202]\n  4 | cable k between 0 and x\n    |                 ^\n"
        "  hint: write its ends as points, e.g. 'cable Tn between (0, 0) and P'",
        id="cable-scalar-ends",
    ),
    pytest.param(
        "masss m at x",
        "p.txt:1:1: error: unknown statement 'masss' [E106]\n  1 | masss m at x\n    | ^^^^^\n  hint: did you mean 'mass'?",
        id="unknown-statement",
    ),
    pytest.param(
        H + "mass m at x\nspring kk stretch x",
        "p.txt:4:8: error: undefined name 'kk' [E201]\n  4 | spring kk stretch x\n    |        ^^\n  hint: did you mean 'k'?",
        id="undefined-name",
    ),
    pytest.param(
        "coordinates: x\nmass m at x\nparameters: m",
        "p.txt:2:6: error: 'm' is used before it is defined [E201]\n  2 | mass m at x\n    |      ^\n  hint: it is defined on line 3; move that line up",
        id="used-before-defined",
    ),
    pytest.param(
        "coordinates: x, x",
        "p.txt:1:17: error: 'x' is declared twice [E201]\n  1 | coordinates: x, x\n    |                 ^\n  hint: it is already a coordinate on line 1",
        id="declared-twice",
    ),
    pytest.param(
        "coordinates: x\nparameters: x",
        "p.txt:2:13: error: 'x' is declared twice [E201]\n  2 | parameters: x\n    |             ^\n  hint: it is already a coordinate on line 1",
        id="param-and-coordinate",
    ),
    pytest.param(
        "coordinates: x, y\nparameters: m\nmass m at x",
        "p.txt:1:17: error: nothing depends on the coordinate 'y' [E207]\n  1 | coordinates: x, y\n    |                 ^\n  hint: use it in a position, an element or a constraint, or remove it",
        id="unused-coordinate",
    ),
    pytest.param(
        "coordinates: x\nparameters: m = x",
        "p.txt:2:17: error: the value of 'm' refers to the coordinate 'x' [E202]\n  2 | parameters: m = x\n    |                 ^\n  hint: a value must be a constant expression of numbers and parameters",
        id="value-refers-to-coordinate",
    ),
    pytest.param(
        "coordinates: x\nparameters: d, J = pi*d^4/32",
        "p.txt:2:20: error: the value of 'J' refers to 'd', which has no value [E204]\n  2 | parameters: d, J = pi*d^4/32\n    |                    ^^^^^^^^^\n  hint: give 'd' a value first, or leave 'J' without one",
        id="value-refers-to-symbol",
    ),
    pytest.param(
        "coordinates: x\nparameters: m = sqrt(-1)",
        "p.txt:2:17: error: the value of 'm' is not a real number (I) [E204]\n  2 | parameters: m = sqrt(-1)\n    |                 ^^^^^^^^",
        id="value-not-real",
    ),
    pytest.param(
        H + "mass m at x\ndamper 1 rate x",
        "p.txt:4:15: error: the rate of a damper is a velocity [E202]\n  4 | damper 1 rate x\n    |               ^\n"
        "  hint: write the rate as a velocity, with a prime: damper c rate x' (x' is dx/dt)",
        id="damper-rate-not-a-velocity",
    ),
    pytest.param(
        "coordinates: x\nparameters: m\npoint P = (x, 0)\npoint Q = (x, 0, 1)",
        "p.txt:4:11: error: this point is 3-D but the problem is 2-D [E202]\n  4 | point Q = (x, 0, 1)\n    |           ^^^^^^^^^\n  hint: the first 2-D point is on line 3",
        id="wrong-dimension",
    ),
    pytest.param(
        "coordinates: x\nparameters: m\npoint P = (x)\nmass m at P + 1",
        "p.txt:3:12: error: point P must be a point or vector, not a number [E202]\n  3 | point P = (x)\n    |            ^\n  hint: a point is written (x, y) or (x, y, z), or named with 'point'",
        id="one-component",
    ),
    pytest.param(
        H + "mass m at x\ndamper k rate m'",
        "p.txt:4:15: error: derivative of a parameter ('m' is constant in time) [E202]\n  4 | damper k rate m'\n    |               ^^\n  hint: only coordinates and expressions of them change with time",
        id="derivative-of-parameter",
    ),
    pytest.param(
        H + "mass m at x\nabout k = 0",
        "p.txt:4:7: error: 'k' is not a coordinate [E202]\n  4 | about k = 0\n    |       ^\n  hint: 'about' gives starting values of coordinates: about theta = pi",
        id="about-not-coordinate",
    ),
    pytest.param(
        "coordinates: x\nparameters: O",
        "p.txt:2:13: error: 'O' is predefined (the origin) and cannot be redefined [E201]\n  2 | parameters: O\n    |             ^\n  hint: choose another name",
        id="redefine-origin",
    ),
    pytest.param(
        "coordinates: t",
        "p.txt:1:14: error: 't' is predefined (time) and cannot be redefined [E201]\n  1 | coordinates: t\n    |              ^\n  hint: choose another name",
        id="redefine-time",
    ),
    pytest.param(
        H + "spring 2k stretch x",
        "p.txt:3:9: error: unexpected 'k'; expected an operator, 'between' or 'stretch' [E101]\n  3 | spring 2k stretch x\n    |         ^\n  hint: write multiplication with '*': 2*x, not 2x",
        id="multiplication",
    ),
    pytest.param(
        H + "mass m x",
        "p.txt:3:8: error: unexpected 'x'; expected an operator, '(' or 'at' [E101]\n  3 | mass m x\n    |        ^\n"
        "  hint: a mass is written 'mass m at P' (P a point, or a scalar position such as x)",
        id="missing-at",
    ),
    pytest.param(
        H + "mass m at",
        "p.txt:3:10: error: unexpected end of line; expected an expression [E101]\n  3 | mass m at\n    |          ^\n"
        "  hint: a mass is written 'mass m at P' (P a point, or a scalar position such as x)",
        id="end-of-line",
    ),
    pytest.param(
        H + 'mass m at "x"',
        "p.txt:3:11: error: unexpected character '\"' [E102]\n  3 | mass m at \"x\"\n    |           ^\n  hint: vibcalc has no strings; ' after a name is a time derivative (x')",
        id="string-literal",
    ),
    pytest.param(
        H + "mass __import__('os').system('echo pwned') at x",
        "p.txt:3:17: error: unexpected \"'\"; expected an expression or ')' [E101]\n  3 | mass __import__('os').system('echo pwned') at x\n    |                 ^\n  hint: vibcalc has no strings; ' after a name is a time derivative (x')",
        id="injection-import",
    ),
    pytest.param(
        H + "mass m at x\npotential sinn(x)",
        "p.txt:4:11: error: unknown function 'sinn' [E203]\n  4 | potential sinn(x)\n    |           ^^^^\n  hint: did you mean 'sin'?",
        id="unknown-function",
    ),
    pytest.param(
        H + "mass m at x\npotential atan2(x)",
        "p.txt:4:11: error: atan2() takes 2 arguments, not 1 [E203]\n  4 | potential atan2(x)\n    |           ^^^^^^^^",
        id="function-wrong-arity",
    ),
    pytest.param(
        H + "mass m at x\npotential 9^9^9",
        "p.txt:4:13: error: exponent is too large (|exponent| ≤ 1000) [E205]\n  4 | potential 9^9^9\n    |             ^^^\n  hint: vibcalc bounds powers so that an expression cannot hang it",
        id="huge-exponent",
    ),
    pytest.param(
        H + "mass m at (x + 1",
        "p.txt:3:17: error: unexpected end of line; expected ')' or ',' [E101]\n  3 | mass m at (x + 1\n    |                 ^\n"
        "  hint: the '(' at column 11 is not closed",
        id="unbalanced",
    ),
    pytest.param(
        H + "mass m at x)",
        "p.txt:3:12: error: unexpected ')'; expected end of line [E101]\n  3 | mass m at x)\n    |            ^\n  hint: one statement per line; use '#' for comments",
        id="extra-paren",
    ),
    pytest.param(
        "coordinates: x\nparameters: m\npoint P = (x, 0)\nmass P at P",
        "p.txt:4:6: error: a mass must be a number, not a point or vector [E202]\n  4 | mass P at P\n    |      ^\n  hint: use P.x, norm(v) or dist(A, B) to get a number from points",
        id="vector-in-scalar",
    ),
    pytest.param(
        H + "mass m at x'",
        "p.txt:3:11: error: the position of a mass cannot depend on velocities [E202]\n  3 | mass m at x'\n    |           ^^\n  hint: velocities (x') belong in 'kinetic', 'damper ... rate' and forces",
        id="velocity-in-position",
    ),
    pytest.param(
        H + "mass m at x\npotential k*x'^2",
        "p.txt:4:11: error: a potential energy cannot depend on velocities [E202]\n  4 | potential k*x'^2\n    |           ^^^^^^\n  hint: velocities (x') belong in 'kinetic', 'damper ... rate' and forces",
        id="velocity-in-potential",
    ),
    pytest.param(
        H + "mass m at x\nforce 1 on k",
        "p.txt:4:12: error: 'k' is not a coordinate [E202]\n  4 | force 1 on k\n    |            ^\n  hint: a generalized force acts 'on' a coordinate",
        id="force-on-parameter",
    ),
    pytest.param(
        "coordinates: x\nparameters: m\npoint P = (x, 0)\nmass m at P.w",
        "p.txt:4:13: error: unknown component '.w' [E203]\n  4 | mass m at P.w\n    |             ^\n  hint: components are .x, .y and .z",
        id="bad-component",
    ),
    pytest.param(
        H + "mass m at x\ngravity 9.81 along x\ngravity 9.81 along x",
        "p.txt:5:1: error: gravity is given twice [E206]\n  5 | gravity 9.81 along x\n    | ^^^^^^^^^^^^^^^^^^^^\n  hint: the first is on line 4",
        id="gravity-twice",
    ),
    pytest.param(
        H + "mass m at x\nconstraint m = 1",
        "p.txt:4:1: error: this constraint involves no coordinate [E207]\n  4 | constraint m = 1\n    | ^^^^^^^^^^^^^^^^\n  hint: a constraint relates coordinates, e.g. 'constraint theta = x/a'",
        id="constraint-without-coordinate",
    ),
    pytest.param(
        H + "mass m at x\npotential k*x@2",
        "p.txt:4:14: error: unexpected character '@' [E102]\n  4 | potential k*x@2\n    |              ^\n  hint: only + - * / ^ ( ) , . and ' are operators here",
        id="bad-character",
    ),
    pytest.param(
        "coordinates: x\nparameters: m✓ = 1",
        "p.txt:2:14: error: unexpected character '✓' (U+2713 CHECK MARK) [E102]\n  2 | parameters: m✓ = 1\n    |              ^\n  hint: names use the letters a-z and A-Z, Greek letters, the digits 0-9 and '_'",
        id="bad-greek-char",
    ),
    pytest.param(
        "title: a\ntitle: b",
        "p.txt:2:1: error: the title is given twice [E107]\n  2 | title: b\n    | ^^^^^^^^\n  hint: the first title is on line 1",
        id="title-twice",
    ),
    pytest.param(
        "coordinates: x y",
        "p.txt:1:16: error: unexpected 'y'; expected ',' or end of line [E101]\n  1 | coordinates: x y\n    |                ^\n  hint: separate the items of a list with ','",
        id="comma-list",
    ),
    pytest.param(
        H + "mass m at x/0",
        "p.txt:3:13: error: division by zero [E204]\n  3 | mass m at x/0\n    |             ^",
        id="division-by-zero",
    ),
    pytest.param(
        H
        + "mass m at ((((((((((((((((((((((((((((((((((((((((((((((((((x))))))))))))))))))))))))))))))))))))))))))))))))))",
        "p.txt:3:51: error: brackets are nested too deeply (more than 40 levels) [E103]\n  3 | mass m at ((((((((((((((((((((((((((((((((((((((((((((((((((x))))))))))))))))))))))))))))))))))))))))))))))))))\n    |                                                   ^\n  hint: split the expression with 'let' definitions",
        id="deep-nesting",
    ),
    pytest.param(
        H + "mass m at lambda: x",
        "p.txt:3:17: error: unexpected ':'; expected end of line [E101]\n  3 | mass m at lambda: x\n    |                 ^\n  hint: one statement per line; use '#' for comments",
        id="lambda",
    ),
    pytest.param(
        H + "mass m at x.__class__",
        "p.txt:3:11: error: '.__class__' takes a point or vector, not a number [E202]\n  3 | mass m at x.__class__\n    |           ^",
        id="attribute-access",
    ),
    # beginner mistakes (issue 9, 8b): each gets the hint that says what to write instead
    pytest.param(
        P + "mass m at (l*sin theta, -l*cos(theta))",
        "p.txt:3:18: error: unexpected 'theta'; expected an operator, '(', ')' or ',' [E101]\n  3 | mass m at (l*sin theta, -l*cos(theta))\n    |                  ^^^^^\n  hint: a function's argument goes in brackets: sin(theta)",
        id="sin-without-brackets",
    ),
    pytest.param(
        "coordinates: x\nmass 2 kg at x",
        "p.txt:2:8: error: unexpected 'kg'; expected an operator or 'at' [E101]\n  2 | mass 2 kg at x\n    |        ^^\n  hint: units go on the values of parameters: 'parameters: m = 2 kg', then write the name here (a bare number in a statement is in SI units)",
        id="units-in-a-statement",
    ),
    pytest.param(
        P + "mass m at (l*sin(theta), -l*cos(theta))\ngravity 9.81 down",
        "p.txt:4:14: error: unexpected 'down'; expected an operator, 'along' or end of line [E101]\n  4 | gravity 9.81 down\n    |              ^^^^\n  hint: gravity acts along -y unless told otherwise: write 'gravity 9.81', or 'gravity 9.81 along (0, -1)'",
        id="gravity-down",
    ),
    pytest.param(
        "coordinates: x\nm: 1",
        "p.txt:2:1: error: unknown statement 'm' [E106]\n  2 | m: 1\n    | ^\n  hint: values are given in the parameters line: 'parameters: m = ...' (or 'let m = ...')",
        id="name-colon-value",
    ),
    pytest.param(
        H + "mass m at x\nkinetic m*diff(x,t)^2/2",
        "p.txt:4:11: error: unknown function 'diff' [E203]\n  4 | kinetic m*diff(x,t)^2/2\n    |           ^^^^\n  hint: time derivatives are written with a prime: x' for dx/dt, x'' for the second derivative",
        id="diff-for-derivative",
    ),
    pytest.param(
        H + "mass m at x\nkinetic m*x_dot^2/2",
        "p.txt:4:11: error: undefined name 'x_dot' [E201]\n  4 | kinetic m*x_dot^2/2\n    |           ^^^^^\n  hint: time derivatives are written with a prime: x' (and x'' for the acceleration)",
        id="x_dot-for-velocity",
    ),
    pytest.param(
        H + "point G = (x, 0)\nbody m at G",
        "p.txt:4:12: error: unexpected end of line; expected 'frame' [E101]\n  4 | body m at G\n    |            ^\n"
        "  hint: a body needs its mass, its moment of inertia about its centre, its centre and its angle: "
        "'body m, J at G angle phi' (in the plane), or its mass, centre, frame and inertia: "
        "'body m at G frame F inertia (I1, I2, I3)' (in 3-D)",
        id="body-without-inertia",
    ),
    pytest.param(  # fuzz long-run input 13064 (F24): a power of a velocity that is not whole
        H + "kinetic m*x'^(atan(10))/2\nspring k stretch x",
        "p.txt:3:9: error: a kinetic energy must be a polynomial in the velocities [E202]\n"
        "  3 | kinetic m*x'^(atan(10))/2\n    |         ^^^^^^^^^^^^^^^^^\n"
        "  hint: T = ½ q̇ᵀ M(q) q̇ (+ terms linear in q̇ for a moving frame): write velocities with whole, "
        "non-negative powers (x'^2), never inside a function, a root or a denominator",
        id="kinetic-not-polynomial-in-velocities",
    ),
    pytest.param(
        H + "kinetic m*sqrt(1 + x'^2)\nspring k stretch x",
        "p.txt:3:9: error: a kinetic energy must be a polynomial in the velocities [E202]\n"
        "  3 | kinetic m*sqrt(1 + x'^2)\n    |         ^^^^^^^^^^^^^^^^\n"
        "  hint: T = ½ q̇ᵀ M(q) q̇ (+ terms linear in q̇ for a moving frame): write velocities with whole, "
        "non-negative powers (x'^2), never inside a function, a root or a denominator",
        id="kinetic-velocity-in-a-root",
    ),
    pytest.param(  # fuzz long-run input 17139 (F25): a number written in place that is complex
        H + "mass m at x\nspring ((-8)^(1/3)) stretch x",
        "p.txt:4:9: error: a stiffness has a part that is not a real number (2*(-1)**(1/3)) [E204]\n"
        "  4 | spring ((-8)^(1/3)) stretch x\n    |         ^^^^^^^^^^\n"
        "  hint: sqrt or log of a negative number is complex, and so is a fractional power of one: "
        "(-8)^(1/3) is the principal, complex cube root; the real one is -8^(1/3)",
        id="complex-number-in-place",
    ),
    pytest.param(  # fuzz long-run input 28889 (F26): a number written in place beyond a float's range
        H + "kinetic m*x'^2/((1e-300)^2)\nspring k stretch x",
        "p.txt:3:9: error: a kinetic energy has a part too large to compute with (above 1e308) [E205]\n"
        "  3 | kinetic m*x'^2/((1e-300)^2)\n    |         ^^^^^^^^^^^^^^^^^^^\n"
        "  hint: values are in SI units; no physical value is this large",
        id="huge-number-in-place",
    ),
    pytest.param(
        "parameters: rhoA = 10, L = 3\nbeam b length L EI=2000 N*m^2 rhoA=rhoA ends pinned pinned",
        "p.txt:2:26: error: unexpected '*'; expected '=' [E101]\n"
        "  2 | beam b length L EI=2000 N*m^2 rhoA=rhoA ends pinned pinned\n    |                          ^\n"
        "  hint: units go on the values of parameters: 'parameters: EI = 2000 N*m^2', then 'EI=EI' on the beam's "
        "line (a bare number there is in SI units)",
        id="unit-on-a-member-line",
    ),
    pytest.param(
        "parameters: T = 1, L = 3\nstring s length L T=70 N rho=0.01 ends fixed fixed",
        "p.txt:2:26: error: unexpected 'rho'; expected '=' [E101]\n"
        "  2 | string s length L T=70 N rho=0.01 ends fixed fixed\n    |                          ^^^\n"
        "  hint: units go on the values of parameters: 'parameters: T = 70 N', then 'T=T' on the string's line "
        "(a bare number there is in SI units)",
        id="unit-name-on-a-member-line",
    ),
    pytest.param(
        "parameters: EI = 2000, rhoA = 10, L = 3\nbeam b length L EI=EI rhoA=rhoA",
        "p.txt:2:32: error: unexpected end of line; expected 'ends' or a name [E101]\n"
        "  2 | beam b length L EI=EI rhoA=rhoA\n    |                                ^\n"
        "  hint: a beam's line ends with the conditions at its two ends (at x = 0, then at x = L), e.g. "
        "'... ends clamped free'; an end is one of: clamped, fixed, pinned, sliding, free",
        id="member-without-ends",
    ),
    pytest.param(
        "parameters: EI = 2000 N*m^2, rhoA = 10 kg/m, L = 3000 mm, M = 15 kg\n"
        "beam b length L EI=EI rhoA=rhoA ends pinned pinned with mass M at 1500",
        "p.txt:2:67: error: the mass is at 1500 m, off the member (0 to 3 m) [E204]\n"
        "  2 | beam b length L EI=EI rhoA=rhoA ends pinned pinned with mass M at 1500\n"
        "    |                                                                   ^^^^\n"
        "  hint: a position is the distance from the member's first end in metres, as every value is once its unit "
        "is converted (a length of 3000 mm is 3 m): write L/2, or give the position a unit in 'parameters:' "
        "(a = 1500 mm)",
        id="member-position-in-metres",
    ),
]


@pytest.mark.parametrize("text, expected", CASES)
def test_error_message(text, expected):
    with pytest.raises(VibcalcError) as info:
        load(text, "p.txt")
    assert info.value.format() == expected


def test_there_are_enough_cases():
    assert len(CASES) >= 25


def test_errors_serialise_to_a_dict():
    with pytest.raises(VibcalcError) as info:
        load(H + "spring kk stretch x", "p.txt")
    assert info.value.to_dict() == {
        "severity": "error",
        "code": "E201",
        "message": "undefined name 'kk'",
        "file": "p.txt",
        "line": 3,
        "col": 8,
        "expected": None,
        "hint": "did you mean 'k'?",
    }


@pytest.mark.parametrize(
    "text, kw, cls, code",
    [
        (H + "mass m at", {}, "ParseError", "E101"),
        (H + "mass m at $", {}, "ParseError", "E102"),
        (H + "masss m at x", {}, "ParseError", "E106"),
        (H + "mass m at x # \x1b", {}, "ParseError", "E104"),
        (H + "mass mm at x", {}, "ModelError", "E201"),
        (H + "mass (1, 2) at x", {}, "ModelError", "E202"),
        (H + "mass m at x\nspring k stretch x", {"overrides": {"kk": "1"}}, "UsageError", "E401"),
        (H + "mass m at x\nspring k stretch x", {"about": {"y": "1"}}, "UsageError", "E402"),
    ],
)
def test_errors_have_a_class_and_a_stable_code(text, kw, cls, code):
    import vibcalc.errors as errors

    with pytest.raises(getattr(errors, cls)) as info:
        load(text, "p.txt", **kw)
    assert info.value.code == code and info.value.to_dict()["code"] == code
    assert f"[{code}]" in info.value.format().splitlines()[0]
    assert issubclass(getattr(errors, cls), VibcalcError)


def test_the_root_error_stays_constructible_as_before():
    from vibcalc.errors import PhysicsError, Span

    plain = VibcalcError("no equilibrium found", Span(1, 1, 2), hint="give 'about'")
    assert plain.code is None and plain.format() == "error: no equilibrium found\n  hint: give 'about'"
    assert PhysicsError("singular mass matrix").format() == "error: singular mass matrix [E300]"
    assert PhysicsError("x", code="E301").to_dict()["code"] == "E301"


PENDULUM = P + "mass m at (l*sin(theta), -l*cos(theta))\ngravity g\n"


@pytest.mark.parametrize(
    "text, about, expected",
    [
        (
            PENDULUM + "about theta = 180",
            {},
            "p.txt:5:15: warning: about theta = 180: angles are in radians (180 rad is 28.6 turns) [W202]\n"
            "  5 | about theta = 180\n    |               ^^^\n  hint: for 180° write pi, or 180 deg",
        ),
        (
            PENDULUM,
            {"theta": "90"},
            "--about theta=90:1:1: warning: about theta = 90: angles are in radians (90 rad is 14.3 turns) [W202]\n"
            "  1 | 90\n    | ^^\n  hint: for 90° write pi/2, or 90 deg",
        ),
        (
            PENDULUM + "potential m*g*l*sin(30)*theta",
            {},
            "p.txt:5:17: warning: sin(30): the argument is in radians (30 rad is 4.8 turns) [W202]\n"
            "  5 | potential m*g*l*sin(30)*theta\n    |                 ^^^^^^^\n  hint: for 30° write sin(pi/6), or name the angle: 'parameters: alpha = 30 deg'",
        ),
    ],
    ids=["about-180", "--about-90", "sin-30"],
)
def test_degrees_used_as_radians_get_a_warning(text, about, expected):
    problem = load(text, "p.txt", about=about)
    assert [w.format() for w in problem.warnings] == [expected]


@pytest.mark.parametrize(
    "text",
    [
        PENDULUM + "about theta = pi",
        PENDULUM + "potential sin(3)*theta",
        "coordinates: x\nparameters: m = 1, k = 1\nmass m at x\nspring k stretch x\nabout x = 180",
    ],
)
def test_radians_and_non_angles_get_no_degree_warning(text):
    assert load(text, "p.txt").warnings == []


def test_the_parser_knows_every_function_name():
    from vibcalc.lang.diagnose import FUNCTION_NAMES
    from vibcalc.lang.functions import ALL_FUNCTIONS

    assert set(FUNCTION_NAMES) == ALL_FUNCTIONS


MEMBER = "parameters: EI = 1, rhoA = 1, L = 1, F0 = 1, w = 2\n"
AFTER_ENDS = "a member's properties (EI=, rhoA=, zeta=, alpha=, beta=, ...) come before 'ends'"


@pytest.mark.parametrize(
    "line, column",
    [
        ("beam b length L EI=EI rhoA=rhoA ends pinned pinned zeta=0.02 with force F0*cos(w*t) at 0.3", 52),
        ("beam b length L EI=EI rhoA=rhoA ends pinned pinned with force F0*cos(w*t) at 0.3 zeta=0.02", 82),
        ("beam b length L EI=EI rhoA=rhoA ends pinned zeta=0.02 pinned", 49),
        ("rod r length L EA=EI rhoA=rhoA ends fixed free alpha=0.1", 48),
    ],
)
def test_a_member_property_after_ends_says_where_it_goes(line, column):
    """A damping property written after a member's ends (docs/format.md: it is one of the line's properties)
    is told where it goes, not 'one statement per line'."""
    from vibcalc.errors import VibcalcError

    with pytest.raises(VibcalcError) as caught:
        load(MEMBER + line, "p.txt")
    text = caught.value.format()
    assert f"p.txt:2:{column}: error:" in text
    assert AFTER_ENDS in text and "one statement per line" not in text
