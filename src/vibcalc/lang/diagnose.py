"""Turn lark's exceptions into messages for people: what was expected, and a hint.

The hints come from the mistakes people make (checked in tests/test_errors.py);
lark's own sets of allowed terminals are translated into words.

Why it is over 400 lines: one table of mistakes and their hints, one entry for each mistake people make.
"""

from __future__ import annotations

import re
import unicodedata

from vibcalc.errors import ParseError, Span, codes

_TERMINAL_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "PRIME": "'",
    "POW": "'^'",
    "RELATION": "'>' or '<' (a coordinate's sign: r > 0)",
    "$END": "end of line",
}

_EXPRESSION_START = {"NAME", "NUMBER", "LPAR", "MINUS", "PLUS"}

# the names of lang/functions.py (a test keeps the two equal; parsing stays free of sympy)
FUNCTION_NAMES = frozenset(
    {
        "sqrt",
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
        "sinh",
        "cosh",
        "tanh",
        "exp",
        "log",
        "abs",
        "atan2",
        "rod",
        "rod_end",
        "disc",
        "cylinder",
        "ring",
        "sphere",
        "shell",
        "dist",
        "norm",
        "dot",
    }
)
# words people write after a number expecting a unit
UNIT_WORDS = frozenset(
    {
        "kg",
        "g",
        "mg",
        "t",
        "m",
        "cm",
        "mm",
        "km",
        "um",
        "s",
        "ms",
        "min",
        "h",
        "N",
        "kN",
        "MN",
        "mN",
        "Pa",
        "kPa",
        "MPa",
        "GPa",
        "J",
        "kJ",
        "W",
        "kW",
        "Hz",
        "rad",
        "deg",
        "degree",
        "degrees",
        "rpm",
        "lb",
        "lbs",
        "in",
        "ft",
        "kgm",
        "Nm",
    }
)
DIRECTION_WORDS = frozenset(
    {"down", "up", "downward", "downwards", "upward", "upwards", "vertical", "horizontal", "left", "right"}
)

# how each statement is written, for a syntax error with nothing more specific to say
STATEMENT_FORMS = {
    "mass": "a mass is written 'mass m at P' (P a point, or a scalar position such as x)",
    "body": "a body needs its mass, its moment of inertia about its centre, its centre and its angle: "
    "'body m, J at G angle phi' (in the plane), or its mass, centre, frame and inertia: "
    "'body m at G frame F inertia (I1, I2, I3)' (in 3-D)",
    "frame": "a frame is written 'frame F rotations x alpha, y beta, z gamma' (body-fixed rotations about x, y, "
    "z), or 'frame B in F rotations z phi' to turn from the frame F",
    "rotor": "a rotor is written 'rotor J angle phi'",
    "spring": "a spring is written 'spring k between A and B' (optionally 'length l0', 'along (1, 0)') "
    "or 'spring k stretch x - l0'",
    "torsion": "a torsion spring is written 'torsion kt angle theta1 - theta2'",
    "damper": "a damper is written 'damper c between A and B', or on a rate: damper c rate x'",
    "cable": "a cable is written 'cable Tn between A and B'",
    "gravity": "gravity is written 'gravity g' (along -y) or 'gravity g along (0, -1)'",
    "force": "a force is written 'force F on x' (x a coordinate), 'force (Fx, Fy) at P' "
    "or 'force F0 at P along (A - P)'",
    "moment": "a moment is written 'moment M0 on phi' (phi the angle it turns)",
    "constraint": "a constraint is written 'constraint lhs = rhs' (on positions); with primes, on velocities: "
    "constraint x' = r*phi'",
    "rolling": "a rolling disc is written 'rolling D axis y radius r on ground' (D the frame of its body, y its "
    "axis of symmetry, r its radius; the ground is the plane z = 0)",
    "knife": "a knife edge is written 'knife at P along F.x' (P a point of the body, F.x the blade's direction)",
    "about": "starting values are written 'about x = 0, theta = pi'",
    "steady": "a steady motion names its cyclic coordinates: 'steady phi' (with 'about theta = 0.6'), or a "
    "cyclic coordinate and its rate: steady gamma' = w3",
    "point": "a point is written 'point P = (x, y)'",
    "let": "a definition is written 'let name = expression'",
    "coordinates": "coordinates are listed as 'coordinates: x, theta'; a sign or a bound follows a name: "
    "'coordinates: r > 0, theta'",
    "parameters": "parameters are listed as 'parameters: m = 1.5, k, g = 9.81'",
}
_OPERATORS = {"PLUS", "MINUS", "STAR", "SLASH", "POW", "PRIME", "DOT"}


def describe_expected(expected: set[str], parser) -> str:
    """``{'NAME', 'NUMBER', ...}`` as words: "an expression or ')'"."""
    expected = set(expected)
    words = []
    if _EXPRESSION_START <= expected:
        words.append("an expression")
        expected -= _EXPRESSION_START
    # an index bracket (x[i]) may follow any name: noise next to other words
    if "LSQB" in expected and len(expected) > 1:
        expected.discard("LSQB")
    # so may a coordinate's sign (r > 0): noise next to ',' or the end of the line
    if "RELATION" in expected and len(expected) > 1:
        expected.discard("RELATION")
    # operators that may continue an expression are noise next to other words
    has_ops = bool(expected & _OPERATORS) and len(expected - _OPERATORS) > 0
    if has_ops:
        expected -= _OPERATORS
    for name in sorted(expected):
        if name in _TERMINAL_WORDS:
            words.append(_TERMINAL_WORDS[name])
            continue
        try:
            pattern = parser.get_terminal(name).pattern
            words.append(f"'{pattern.value}'")
        except KeyError:
            words.append(name.lower())
    if has_ops:
        words.append("an operator")
    words = sorted(set(words), key=lambda w: (not w.startswith("an "), w))
    if len(words) > 1:
        return ", ".join(words[:-1]) + " or " + words[-1]
    return words[0] if words else "something else"


def _token_text(token) -> str:
    if token.type == "$END":
        return "end of line"
    if "'" in str(token):
        return f'"{token}"'
    return f"'{token}'"


def _character_hint(char: str) -> str | None:
    if char in "\"'":
        return "vibcalc has no strings; ' after a name is a time derivative (x')"
    if char == "|":
        return "write the length of a vector as norm(v) and a distance as dist(A, B)"
    if char in "[]{}":
        return "vectors and points are written with round brackets: (x, y)"
    if char == "=":
        return "'==' is not needed: a constraint is written 'constraint lhs = rhs'"
    if char in "@$!?`~;&%<>\\":
        return "only + - * / ^ ( ) , . and ' are operators here"
    if not char.isascii() and unicodedata.category(char) == "Nd":
        return "numbers are written with the digits 0-9 only: this character only looks like one"
    if not char.isascii() and char.isalpha():  # é, ß, ж: a letter, but not one a name may hold
        return "names use the letters a-z and A-Z, Greek letters (θ or theta), the digits 0-9 and '_'"
    if not char.isascii():
        return "names use the letters a-z and A-Z, Greek letters, the digits 0-9 and '_'"
    return None


def character_text(char: str) -> str:
    """``char`` quoted for a message, with its Unicode name where it is not ASCII (a Bengali ৪ looks like 8).

    >>> character_text("৪")
    "'৪' (U+09EA BENGALI DIGIT FOUR)"
    """
    if char.isascii() or not char:
        return f"'{char}'"
    return f"'{char}' (U+{ord(char):04X} {unicodedata.name(char, 'unnamed character')})"


def _unclosed_bracket(text: str) -> str | None:
    opened = []
    for index, char in enumerate(text):
        if char == "(":
            opened.append(index)
        elif char == ")" and opened:
            opened.pop()
    if opened:
        return f"the '(' at column {opened[-1] + 1} is not closed"
    return None


def _after_value(before: str) -> bool:
    """``m = 2 kg`` so far: a number, a space and a name after the last '='."""
    tail = before.rsplit("=", 1)[-1]
    return bool(re.fullmatch(r"\s*[\d.]+(?:[eE][+-]?\d+)?\s+[A-Za-z_]\w*", tail))


_MEMBER_KINDS = ("string", "rod", "shaft", "beam")


def _ends_hint(before: str) -> str | None:
    """``beam b ... ends clamped`` so far: a member's ``ends`` stopped short of its two conditions."""
    words = before.split("#")[0].split()
    if not words or words[0] not in _MEMBER_KINDS or "ends" not in words:
        return None
    conditions = words[words.index("ends") + 1 :]
    if len(conditions[: conditions.index("with")] if "with" in conditions else conditions) >= 2:
        return None
    from vibcalc.model import END_CONDITIONS

    return (
        "'ends' takes two conditions, one per end (at x = 0, then at x = L), e.g. 'ends clamped free'; "
        "an end is one of: " + ", ".join(END_CONDITIONS)
    )


def _no_ends_hint(text: str) -> str | None:
    """``beam b length L EI=EI rhoA=rhoA`` so far: a member's line without its ``ends``."""
    words = text.split("#")[0].split()
    if not words or words[0] not in _MEMBER_KINDS or "ends" in words:
        return None
    from vibcalc.model import END_CONDITIONS

    return (
        f"a {words[0]}'s line ends with the conditions at its two ends (at x = 0, then at x = L), "
        f"e.g. '... ends clamped free'; an end is one of: " + ", ".join(END_CONDITIONS)
    )


def _unit_on_member_line(token, text: str) -> str | None:
    """``beam b length L EI=2000 N*m^2 ...``: a unit on a member's line, read as the next property's name."""
    before = text[: (token.column or 1) - 1].rstrip()
    words = before.split()
    if not words or words[0] not in _MEMBER_KINDS or token.type == "EQUAL" or not _after_value(before):
        return None
    name = re.search(r"([A-Za-z_]\w*)\s*=\s*[\d.]+(?:[eE][+-]?\d+)?\s+[A-Za-z_]\w*$", before)
    if name is None:  # pragma: no cover - _after_value found a number and a name after the last '='
        return None
    written = re.compile(r"([A-Za-z_]\w*)\s*=\s*(\S+)\s+(\S+)").match(text, name.start())
    assert written is not None  # the text before the token already matched
    prop, value, unit = written.groups()
    return (
        f"units go on the values of parameters: 'parameters: {prop} = {value} {unit}', then '{prop}={prop}' on "
        f"the {words[0]}'s line (a bare number there is in SI units)"
    )


def _property_after_ends(token, text: str) -> str | None:
    """``beam b ... ends pinned pinned zeta=0.02``: a member's property (``name=value``) after its ends."""
    words = text[: (token.column or 1) - 1].split("#")[0].split()
    if not words or words[0] not in _MEMBER_KINDS or "ends" not in words:
        return None
    after = text[(token.column or 1) - 1 :]
    name = re.match(r"([A-Za-z_]\w*)\s*=", after) if token.type == "NAME" else None
    if token.type == "EQUAL" and re.search(r"[A-Za-z_]\w*\s*$", text[: (token.column or 1) - 1]):
        name = re.search(r"([A-Za-z_]\w*)\s*$", text[: (token.column or 1) - 1])
    if name is None:
        return None
    return (
        "a member's properties (EI=, rhoA=, zeta=, alpha=, beta=, ...) come before "
        f"'ends': {words[0]} {words[1] if len(words) > 1 else 'b'} length ... {name.group(1)}=... ends ... with ..."
    )


def _form_hint(text: str) -> str | None:
    """At the end of a line: an unclosed bracket, else how the statement is written."""
    keyword = text.split()[0].rstrip(":") if text.split() else ""
    return _unclosed_bracket(text) or _ends_hint(text) or _no_ends_hint(text) or STATEMENT_FORMS.get(keyword)


def _relation_hint(keyword: str) -> str:
    """A comparison where none is read: only a coordinate is declared with a sign, in its own line."""
    said = "a sign or a bound is declared for a coordinate, in the coordinates line: 'coordinates: r > 0, theta'"
    if keyword.rstrip(":") == "parameters":
        return said + "; parameters without values are taken positive"
    if keyword.rstrip(":") == "coordinates":
        return "one comparison per coordinate, with a number after it: 'coordinates: r > 0'"
    return said


def _token_hint(token, expected: set[str], text: str) -> str | None:
    previous = text[: (token.column or 1) - 1]
    before = previous.rstrip()
    word_match = re.search(r"[A-Za-z_]\w*$", before)
    last_word = word_match.group() if word_match else ""
    keyword = text.split()[0] if text.split() else ""
    if token.type == "NAME" and before and before[-1].isdigit() and str(token) in UNIT_WORDS:
        return (
            "units go on the values of parameters: 'parameters: m = 2 kg', then write the name here "
            "(a bare number in a statement is in SI units)"
        )
    if _unit_on_member_line(token, text):
        return _unit_on_member_line(token, text)
    if keyword in ("parameters:", "parameters", "about") and token.type == "EQUAL" and _after_value(before):
        # 'm = 1 k = 1': k was read as a unit of 1 until its '='
        item = before[len(keyword) : -len(last_word)].rsplit(",", 1)[-1].lstrip(" :").strip()
        return f"a ',' is missing: items of a list are separated by ',' ({item}, {last_word} = ...)"
    if keyword in ("parameters:", "parameters", "about") and before and token.type in ("NAME", "LPAR"):
        if token.type == "NAME" and last_word and before.endswith(last_word) and _after_value(before):
            return f"units are joined with '*' or '/': {last_word}*{token}; items of a list are separated by ','"
        if token.type == "LPAR" and before[-1].isdigit():
            return "a unit after a value starts with a name (2 kg/(m*s)); to multiply write 2*(...)"
    if token.type == "NAME" and previous and (previous[-1].isdigit() or previous[-1] == ")"):
        return "write multiplication with '*': 2*x, not 2x"
    if token.type in ("NAME", "NUMBER") and previous != before and last_word in FUNCTION_NAMES:
        return f"a function's argument goes in brackets: {last_word}({token})"
    if keyword == "gravity" and token.type == "NAME" and str(token).lower() in DIRECTION_WORDS:
        return "gravity acts along -y unless told otherwise: write 'gravity 9.81', or 'gravity 9.81 along (0, -1)'"
    if token.type in ("NAME", "EQUAL") and _property_after_ends(token, text):
        return _property_after_ends(token, text)
    if token.type == "NAME" and "COMMA" in expected:
        return "separate the items of a list with ','"
    if token.type == "LPAR" and previous and previous[-1].isdigit():
        return "write multiplication with '*': 2*(x + y)"
    if token.type == "RELATION" and keyword.rstrip(":") == "coordinates" and before.endswith("]"):
        return "a family x[1..N] takes no sign: list its coordinates one by one to declare one (x1 > 0, x2 > 0)"
    if token.type == "RELATION":
        return _relation_hint(keyword)
    if keyword.rstrip(":") == "coordinates" and before.endswith(("<", ">", "=", "\u2264", "\u2265")):
        return "a number follows the comparison: 'coordinates: r > 0, theta'"
    if token.type == "PRIME":
        return "vibcalc has no strings; ' after a name is a time derivative (x')"
    if token.type != "$END" and _ends_hint(before):
        return _ends_hint(before)
    if token.type == "EQUAL" and keyword == "steady" and last_word:
        rate = text[token.end_column - 1 :].split("#")[0].strip() or "..."
        return f"the rate of a cyclic coordinate is written with a prime: steady {last_word}' = {rate}"
    if token.type == "EQUAL":
        return "an equation belongs in 'constraint lhs = rhs'; values go in 'parameters: k = 100'"
    if token.type == "COMMA" and "RPAR" not in expected:
        return "a list of several values or a vector needs round brackets: (x, y)"
    if "$END" in expected and token.type != "$END":
        return "one statement per line; use '#' for comments"
    if token.type == "$END":
        return _form_hint(text)
    return STATEMENT_FORMS.get(keyword)


def _accepted_before(token, text: str, parser, start: str) -> set[str]:
    """What the parser accepts just before ``token``, before the reductions it made on seeing it.

    A name may follow a value (its unit: ``m = 2 kg``), so on a name LALR reduces a finished
    expression before it finds that the statement takes no unit; asked before that token, the
    parser still says that an operator could continue the expression."""
    if token.type != "NAME":
        return set()
    from vibcalc.lang._lark_standalone import UnexpectedInput

    interactive = parser.parse_interactive(text, start=start)
    try:
        for seen in interactive.iter_parse():
            if seen.start_pos == token.start_pos and seen.type == token.type:
                return set(interactive.accepts())
    except UnexpectedInput:  # the lexer of this state has no name at all: lark's own set is right
        pass
    return set()


def syntax_error(exc, line: int, text: str, parser, start: str = "start") -> ParseError:
    """The :class:`ParseError` for lark's exception ``exc`` on line ``line``."""
    from vibcalc.lang._lark_standalone import UnexpectedCharacters, UnexpectedEOF, UnexpectedToken

    if isinstance(exc, UnexpectedCharacters):
        char = text[exc.column - 1] if exc.column - 1 < len(text) else ""
        # lark's set of allowed terminals here is that of a merged LALR state,
        # too broad to help; the hint says what to write instead
        return ParseError(
            f"unexpected character {character_text(char)}",
            Span(line, exc.column, exc.column + 1),
            hint=_character_hint(char),
            code=codes.BAD_CHARACTER,
        )
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        expected = set(exc.expected)
        interactive = getattr(exc, "interactive_parser", None)
        if interactive is not None:
            try:
                expected = (_accepted_before(token, text, parser, start) | set(interactive.accepts())) or expected
            except Exception:  # noqa: BLE001, S110  # pragma: no cover - fall back to lark's own set
                pass
        if token.type == "$END":
            col = len(text.rstrip()) + 1
            span = Span(line, col, col + 1)
        else:
            span = Span(line, token.column, token.end_column)
        return ParseError(
            f"unexpected {_token_text(token)}",
            span,
            expected=describe_expected(expected, parser),
            hint=_token_hint(token, expected, text),
            code=codes.UNEXPECTED,
        )
    if isinstance(exc, UnexpectedEOF):
        col = len(text.rstrip()) + 1
        return ParseError(
            "unexpected end of line",
            Span(line, col, col + 1),
            expected=describe_expected(set(exc.expected), parser),
            hint=_form_hint(text),
            code=codes.UNEXPECTED,
        )
    raise exc  # pragma: no cover - lark raises only the three above
