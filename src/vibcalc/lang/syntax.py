"""Parse problem text into a syntax tree of plain dataclasses with spans.

The text is never executed: lark's LALR parser reads it against
``grammar.lark`` and a transformer turns the parse tree into the nodes below.
Nothing here knows sympy or physics.
"""

from __future__ import annotations

import difflib
import re
import unicodedata
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from vibcalc.errors import Source, Span, VibcalcError

MAX_LINE_LENGTH = 1000
MAX_NESTING = 40

# --------------------------------------------------------------------------
# Syntax tree
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Node:
    span: Span


@dataclass(frozen=True)
class Number(Node):
    text: str


@dataclass(frozen=True)
class Name(Node):
    id: str


@dataclass(frozen=True)
class BinOp(Node):
    op: str  # one of + - * / ^
    left: Node
    right: Node


@dataclass(frozen=True)
class Neg(Node):
    operand: Node


@dataclass(frozen=True)
class Call(Node):
    func: str
    func_span: Span
    args: tuple[Node, ...]


@dataclass(frozen=True)
class Vector(Node):
    items: tuple[Node, ...]


@dataclass(frozen=True)
class Derivative(Node):
    operand: Node
    order: int


@dataclass(frozen=True)
class Component(Node):
    operand: Node
    axis: str
    axis_span: Span


@dataclass(frozen=True)
class Binding:
    """``name = expr`` (or a bare name) in parameters and about lists."""

    name: str
    span: Span
    value: Node | None


@dataclass(frozen=True)
class Statement:
    """One line of the problem file.

    ``kind`` is the statement keyword (``mass``, ``spring_between``, ...);
    ``parts`` holds its operands by role (``mass``, ``at``, ``stiffness``...).
    """

    kind: str
    span: Span
    parts: dict = field(default_factory=dict)


@dataclass
class Program:
    source: Source
    title: str | None
    title_span: Span | None
    statements: list[Statement]


STATEMENT_KEYWORDS = (
    "title",
    "coordinates",
    "parameters",
    "let",
    "point",
    "mass",
    "body",
    "rotor",
    "spring",
    "torsion",
    "damper",
    "cable",
    "gravity",
    "kinetic",
    "potential",
    "force",
    "constraint",
    "about",
)

# --------------------------------------------------------------------------
# Greek letters: accept Unicode, store the ASCII name sympy prints as Greek.
# --------------------------------------------------------------------------

_GREEK_FIXES = {"lamda": "lambda", "final sigma": "sigma"}


def _greek_name(char: str) -> str | None:
    try:
        uname = unicodedata.name(char)
    except ValueError:
        return None
    match = re.fullmatch(r"GREEK (SMALL|CAPITAL) LETTER ([A-Z ]+?)( SYMBOL)?", uname)
    if not match:
        match = re.fullmatch(r"GREEK (SMALL|CAPITAL)? ?([A-Z]+) SYMBOL", uname)
        if not match:
            return None
    word = match.group(2).lower()
    word = _GREEK_FIXES.get(word, word)
    if " " in word:
        return None
    return word.capitalize() if match.group(1) == "CAPITAL" else word


def normalise_name(name: str) -> str:
    """Spell Unicode Greek letters by name: ``θ1`` becomes ``theta1``."""
    if name.isascii():
        return name
    out = []
    for char in name:
        if char.isascii():
            out.append(char)
            continue
        greek = _greek_name(char)
        if greek is None:
            raise ValueError(char)
        out.append(greek)
    return "".join(out)


# --------------------------------------------------------------------------
# The parser
# --------------------------------------------------------------------------


def _cache_file(grammar: str) -> str | bool:
    """Where lark keeps the built LALR tables between runs (saves ~0.2 s a run).

    A file named by the grammar's hash and lark's version in the user cache
    directory; when that cannot be written, lark's default temp-dir cache."""
    import hashlib
    import os

    import lark

    key = hashlib.sha256((grammar + lark.__version__).encode()).hexdigest()[:16]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "vibcalc")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return True
    return os.path.join(folder, f"grammar-{key}.lark.cache")


@lru_cache(maxsize=1)
def _parser():
    from lark import Lark

    grammar = (Path(__file__).with_name("grammar.lark")).read_text(encoding="utf-8")
    return Lark(
        grammar,
        parser="lalr",
        lexer="contextual",
        propagate_positions=True,
        maybe_placeholders=True,
        start=["start", "expression"],
        cache=_cache_file(grammar),
    )


def _transformer_class():
    from lark import Token, Transformer, v_args

    class ToSyntax(Transformer):
        """Lark tree → syntax nodes; columns are shifted to the real line."""

        def __init__(self, line: int):
            super().__init__()
            self.line = line

        def span(self, meta_or_token) -> Span:
            return Span(self.line, meta_or_token.column, meta_or_token.end_column)

        def name_token(self, token: Token) -> tuple[str, Span]:
            span = self.span(token)
            try:
                return normalise_name(str(token)), span
            except ValueError as exc:
                raise VibcalcError(
                    f"the character '{exc.args[0]}' cannot be part of a name",
                    span,
                    hint="names use letters, digits and '_'; Greek letters may be typed or spelled (theta)",
                ) from None

        # ---- expressions -------------------------------------------------
        @v_args(meta=True)
        def number(self, meta, children):
            return Number(self.span(meta), str(children[0]))

        @v_args(meta=True)
        def name(self, meta, children):
            ident, span = self.name_token(children[0])
            return Name(span, ident)

        def _binop(op):
            @v_args(meta=True)
            def method(self, meta, children):
                if op == "^":
                    left, _, right = children
                else:
                    left, right = children
                return BinOp(self.span(meta), op, left, right)

            return method

        add = _binop("+")
        sub = _binop("-")
        mul = _binop("*")
        div = _binop("/")
        pow = _binop("^")

        @v_args(meta=True)
        def neg(self, meta, children):
            return Neg(self.span(meta), children[0])

        def pos(self, children):
            return children[0]

        @v_args(meta=True)
        def call(self, meta, children):
            ident, span = self.name_token(children[0])
            args = tuple(c for c in children[1:] if c is not None)
            return Call(self.span(meta), ident, span, args)

        @v_args(meta=True)
        def vector(self, meta, children):
            return Vector(self.span(meta), tuple(children))

        @v_args(meta=True)
        def derivative(self, meta, children):
            operand, prime = children
            inner = operand
            order = len(prime)
            if isinstance(operand, Derivative):
                inner, order = operand.operand, operand.order + order
            return Derivative(self.span(meta), inner, order)

        @v_args(meta=True)
        def component(self, meta, children):
            operand, token = children
            return Component(self.span(meta), operand, str(token), self.span(token))

        # ---- statement parts ---------------------------------------------
        def name_list(self, children):
            return [self.name_token(tok) for tok in children]

        def param(self, children):
            ident, span = self.name_token(children[0])
            return Binding(ident, span, children[1] if len(children) > 1 else None)

        assignment = param

        def length(self, children):
            return ("length", children[0])

        def along(self, children):
            return ("along", children[0])

        # ---- statements ---------------------------------------------------
        def _stmt(kind, *roles):
            @v_args(meta=True)
            def method(self, meta, children):
                parts = {}
                options = []
                for role, child in zip(roles, children):
                    parts[role] = child
                for child in children[len(roles):]:
                    options.append(child)
                for child in options:
                    if isinstance(child, tuple):
                        key, value = child
                        if key in parts:
                            raise VibcalcError(
                                f"'{key}' is given twice", value.span
                            )
                        parts[key] = value
                return Statement(kind, self.span(meta), parts)

            return method

        mass = _stmt("mass", "mass", "at")
        body = _stmt("body", "mass", "inertia", "at", "angle")
        rotor = _stmt("rotor", "inertia", "angle")
        spring_between = _stmt("spring_between", "stiffness", "a", "b")
        spring_stretch = _stmt("spring_stretch", "stiffness", "stretch")
        torsion = _stmt("torsion", "stiffness", "angle")
        damper_between = _stmt("damper_between", "coefficient", "a", "b")
        damper_rate = _stmt("damper_rate", "coefficient", "rate")
        cable = _stmt("cable", "tension", "a", "b")
        gravity = _stmt("gravity", "g")
        kinetic = _stmt("kinetic", "expr")
        potential = _stmt("potential", "expr")
        constraint = _stmt("constraint", "lhs", "rhs")

        @v_args(meta=True)
        def coordinates(self, meta, children):
            return Statement("coordinates", self.span(meta), {"names": children[0]})

        @v_args(meta=True)
        def parameters(self, meta, children):
            return Statement("parameters", self.span(meta), {"bindings": children})

        @v_args(meta=True)
        def about(self, meta, children):
            return Statement("about", self.span(meta), {"bindings": children})

        def _named(kind):
            @v_args(meta=True)
            def method(self, meta, children):
                ident, span = self.name_token(children[0])
                return Statement(kind, self.span(meta), {"name": (ident, span), "expr": children[1]})

            return method

        let = _named("let")
        point = _named("point")

        @v_args(meta=True)
        def force(self, meta, children):
            ident, span = self.name_token(children[1])
            return Statement(
                "force", self.span(meta), {"amplitude": children[0], "on": (ident, span)}
            )

        def start(self, children):
            return children[0]

        expression = start

    return ToSyntax


@lru_cache(maxsize=1)
def _transformer():
    return _transformer_class()


# ---- turning lark's exceptions into messages for people ---------------------

_TERMINAL_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "PRIME": "'",
    "POW": "'^'",
    "$END": "end of line",
}

_EXPRESSION_START = {"NAME", "NUMBER", "LPAR", "MINUS", "PLUS"}


def _describe_expected(expected: set[str]) -> str:
    parser = _parser()
    expected = set(expected)
    words = []
    if _EXPRESSION_START <= expected:
        words.append("an expression")
        expected -= _EXPRESSION_START
        # operators that may continue an expression are noise next to it
    operators = {"PLUS", "MINUS", "STAR", "SLASH", "POW", "PRIME", "DOT"}
    if expected & operators and len(expected - operators) > 0:
        has_ops = True
        expected -= operators
    else:
        has_ops = False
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


def _syntax_error(exc, line: int, text: str) -> VibcalcError:
    from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedToken

    if isinstance(exc, UnexpectedCharacters):
        char = text[exc.column - 1] if exc.column - 1 < len(text) else ""
        span = Span(line, exc.column, exc.column + 1)
        hint = None
        if char in "\"'":
            hint = "vibcalc has no strings; ' after a name is a time derivative (x')"
        elif char == "|":
            hint = "write the length of a vector as norm(v) and a distance as dist(A, B)"
        elif char in "[]{}":
            hint = "vectors and points are written with round brackets: (x, y)"
        elif char == "=":
            hint = "'==' is not needed: a constraint is written 'constraint lhs = rhs'"
        elif char in "@$!?`~;&%<>\\":
            hint = "only + - * / ^ ( ) , . and ' are operators here"
        elif not char.isascii():
            hint = "names use letters (Latin or Greek), digits and '_'"
        # lark's set of allowed terminals here is that of a merged LALR state,
        # too broad to help; the hint says what to write instead
        return VibcalcError(f"unexpected character '{char}'", span, hint=hint)
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        expected = set(exc.expected)
        interactive = getattr(exc, "interactive_parser", None)
        if interactive is not None:
            try:
                expected = set(interactive.accepts()) or expected
            except Exception:  # pragma: no cover - fall back to lark's own set
                pass
        if token.type == "$END":
            col = len(text.rstrip()) + 1
            span = Span(line, col, col + 1)
        else:
            span = Span(line, token.column, token.end_column)
        hint = None
        previous = text[: (token.column or 1) - 1]
        if token.type == "NAME" and previous and (previous[-1].isdigit() or previous[-1] == ")"):
            hint = "write multiplication with '*': 2*x, not 2x"
        elif token.type == "NAME" and "COMMA" in expected:
            hint = "separate the items of a list with ','"
        elif token.type == "LPAR" and previous and previous[-1].isdigit():
            hint = "write multiplication with '*': 2*(x + y)"
        elif token.type == "PRIME":
            hint = "vibcalc has no strings; ' after a name is a time derivative (x')"
        elif token.type == "EQUAL":
            hint = "an equation belongs in 'constraint lhs = rhs'; values go in 'parameters: k = 100'"
        elif token.type == "COMMA" and "RPAR" not in expected:
            hint = "a list of several values or a vector needs round brackets: (x, y)"
        elif "$END" in expected and token.type != "$END":
            hint = "one statement per line; use '#' for comments"
        return VibcalcError(
            f"unexpected {_token_text(token)}",
            span,
            expected=_describe_expected(expected),
            hint=hint,
        )
    if isinstance(exc, UnexpectedEOF):
        col = len(text.rstrip()) + 1
        return VibcalcError(
            "unexpected end of line",
            Span(line, col, col + 1),
            expected=_describe_expected(set(exc.expected)),
        )
    raise exc  # pragma: no cover - lark raises only the three above


_TITLE = re.compile(r"\s*title\s*:(?P<text>.*)$")
_LEADING_WORD = re.compile(r"\s*([^\s:(=,]+)")


def _strip_comment(text: str) -> str:
    index = text.find("#")
    return text if index < 0 else text[:index]


def _nesting(text: str) -> int:
    depth = deepest = 0
    for char in text:
        if char == "(":
            depth += 1
            deepest = max(deepest, depth)
        elif char == ")":
            depth -= 1
    return deepest


def _unknown_statement(text: str, line: int) -> VibcalcError | None:
    match = _LEADING_WORD.match(text)
    if not match:
        return None
    word = match.group(1)
    if word in STATEMENT_KEYWORDS:
        return None
    close = difflib.get_close_matches(word, STATEMENT_KEYWORDS, n=1, cutoff=0.6)
    hint = f"did you mean '{close[0]}'?" if close else (
        "a line starts with one of: " + ", ".join(STATEMENT_KEYWORDS)
    )
    col = match.start(1) + 1
    return VibcalcError(
        f"unknown statement '{word}'", Span(line, col, col + len(word)), hint=hint
    )


def parse_line(text: str, line: int) -> Statement:
    """Parse one non-blank, comment-free line."""
    from lark.exceptions import UnexpectedInput

    if len(text) > MAX_LINE_LENGTH:
        raise VibcalcError(
            f"line is too long ({len(text)} characters, at most {MAX_LINE_LENGTH})",
            Span(line, MAX_LINE_LENGTH + 1, MAX_LINE_LENGTH + 2),
            hint="split the expression with 'let' definitions",
        )
    if _nesting(text) > MAX_NESTING:
        col = 1
        depth = 0
        for index, char in enumerate(text):
            depth += char == "("
            depth -= char == ")"
            if depth > MAX_NESTING:
                col = index + 1
                break
        raise VibcalcError(
            f"brackets are nested too deeply (more than {MAX_NESTING} levels)",
            Span(line, col, col + 1),
            hint="split the expression with 'let' definitions",
        )
    unknown = _unknown_statement(text, line)
    if unknown is not None:
        raise unknown
    try:
        tree = _parser().parse(text, start="start")
    except UnexpectedInput as exc:
        raise _syntax_error(exc, line, text) from None
    return _transformer()(line).transform(tree)


def parse_expression(text: str, source: Source):
    """Parse a lone expression (a ``--set`` value) into a syntax node."""
    from lark.exceptions import UnexpectedInput, VisitError

    if len(text) > MAX_LINE_LENGTH or _nesting(text) > MAX_NESTING:
        raise VibcalcError("expression is too long or too deeply nested", Span(1, 1, 2), source=source)
    try:
        tree = _parser().parse(text, start="expression")
        return _transformer()(1).transform(tree)
    except UnexpectedInput as exc:
        raise _syntax_error(exc, 1, text).with_source(source) from None
    except VisitError as exc:
        if isinstance(exc.orig_exc, VibcalcError):
            raise exc.orig_exc.with_source(source) from None
        raise


def parse(source: Source) -> Program:
    """Parse a whole problem file into a :class:`Program`."""
    from lark.exceptions import VisitError

    title = None
    title_span = None
    statements: list[Statement] = []
    for number, raw in enumerate(source.lines, start=1):
        title_match = _TITLE.match(raw)
        if title_match:
            text = title_match.group("text").strip()
            if title is not None:
                raise VibcalcError(
                    "the title is given twice",
                    Span(number, 1, len(raw) + 1),
                    hint=f"the first title is on line {title_span.line}",
                    source=source,
                )
            title = text
            title_span = Span(number, 1, len(raw) + 1)
            continue
        text = _strip_comment(raw)
        if not text.strip():
            continue
        try:
            statements.append(parse_line(text, number))
        except VibcalcError as exc:
            raise exc.with_source(source) from None
        except VisitError as exc:
            original = exc.orig_exc
            if isinstance(original, VibcalcError):
                raise original.with_source(source) from None
            raise
    return Program(source, title, title_span, statements)
