"""Parse problem text into the syntax tree of :mod:`vibcalc.lang.nodes`.

The text is never executed: lark's LALR parser reads each line against
``grammar.lark``; :class:`ToSyntax` folds the expression rules and, as lark's
``ast_utils`` would, builds one typed class per statement. Nothing here knows sympy
or physics.
"""

from __future__ import annotations

import difflib
import re
import unicodedata

from vibcalc.errors import ParseError, Source, Span, VibcalcError, codes
from vibcalc.lang import frozen, nodes, velocity_nodes
from vibcalc.lang._lark_standalone import Token, Transformer_NonRecursive, UnexpectedInput, VisitError, v_args
from vibcalc.lang.diagnose import syntax_error
from vibcalc.lang.nodes import (
    STATEMENT_KEYWORDS,
    Attachment,
    Binding,
    BinOp,
    Call,
    Component,
    Derivative,
    Family,
    Ident,
    Index,
    Name,
    Neg,
    Number,
    Option,
    Program,
    Ranged,
    Statement,
    UnitName,
    UnitPower,
    UnitProduct,
    Vector,
    WithUnit,
)
from vibcalc.lang.reading import check_characters, check_line_size
from vibcalc.lang.tables import parser as _parser

__all__ = ["STATEMENT_KEYWORDS", "Program", "Statement", "normalise_name", "parse", "parse_expression", "parse_line"]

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
# Lark tree → syntax tree
# --------------------------------------------------------------------------


def _binop(op: str):
    @v_args(meta=True)
    def method(self, meta, children):
        left, right = (children[0], children[2]) if op == "^" else children
        return BinOp(self.span(meta), op, left, right)

    return method


def _option(key: str):
    def method(self, children):
        return Option(key, children[0])

    return method


class ToSyntax(Transformer_NonRecursive):
    """The expression rules; columns are those of the real line (``self.line``).

    Non-recursive, so a long chain of operators cannot exhaust Python's stack."""

    def __init__(self, line: int = 1):
        super().__init__()
        self.line = line

    def span(self, meta_or_token) -> Span:
        return Span(self.line, meta_or_token.column, meta_or_token.end_column)

    def NAME(self, token: Token) -> Ident:
        span = self.span(token)
        try:
            return Ident(normalise_name(str(token)), span)
        except ValueError as exc:
            raise ParseError(
                f"the character '{exc.args[0]}' cannot be part of a name",
                span,
                hint="names use letters, digits and '_'; Greek letters may be typed or spelled (theta)",
                code=codes.BAD_CHARACTER,
            ) from None

    @v_args(meta=True)
    def number(self, meta, children):
        return Number(self.span(meta), str(children[0]))

    def name(self, children):
        ident = children[0]
        return Name(ident.span, ident.id)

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
        ident = children[0]
        args = tuple(c for c in children[1:] if c is not None)
        return Call(self.span(meta), ident.id, ident.span, args)

    @v_args(meta=True)
    def vector(self, meta, children):
        return Vector(self.span(meta), tuple(children))

    @v_args(meta=True)
    def derivative(self, meta, children):
        operand, prime = children
        inner, order = operand, len(prime)
        if isinstance(operand, Derivative):
            inner, order = operand.operand, operand.order + order
        return Derivative(self.span(meta), inner, order)

    @v_args(meta=True)
    def component(self, meta, children):
        operand, ident = children
        return Component(self.span(meta), operand, ident.id, ident.span)

    @v_args(meta=True)
    def index(self, meta, children):
        ident, position = children
        return Index(self.span(meta), ident.id, ident.span, position)

    @v_args(meta=True)
    def family(self, meta, children):
        ident, first, last = children
        return Family(ident.id, self.span(meta), first, last)

    @v_args(meta=True)
    def rotation(self, meta, children):
        axis, angle = children
        return nodes.Rotation(self.span(meta), axis, angle)

    @v_args(meta=True)
    def ranged(self, meta, children):
        ident, relation, bound = children
        written = {"\u2265": ">=", "\u2264": "<="}.get(str(relation), str(relation))
        return Ranged(ident.id, self.span(meta), ident.span, written, bound)

    def name_list(self, children):
        return list(children)

    # ------------------------------------------------------------ units after values
    @staticmethod
    def _with_unit(value, unit):
        if unit is None:
            return value
        return WithUnit(Span(value.span.line, value.span.col, unit.span.end_col), value, unit)

    def param(self, children):
        ident = children[0]
        value = children[1] if len(children) > 1 else None
        unit = children[2] if len(children) > 2 else None
        return Binding(ident.id, ident.span, self._with_unit(value, unit))

    assignment = param
    length = _option("length")
    along = _option("along")

    def unit_name(self, children):
        ident = children[0]
        return UnitName(ident.span, ident.id)

    @v_args(meta=True)
    def unit_name_pow(self, meta, children):
        ident, _, exponent = children
        return UnitPower(self.span(meta), UnitName(ident.span, ident.id), exponent)

    @v_args(meta=True)
    def unit_pow(self, meta, children):
        base, _, exponent = children
        return UnitPower(self.span(meta), base, exponent)

    @v_args(meta=True)
    def unit_mul(self, meta, children):
        return UnitProduct(self.span(meta), "*", children[0], children[1])

    @v_args(meta=True)
    def unit_div(self, meta, children):
        return UnitProduct(self.span(meta), "/", children[0], children[1])

    def unit_exponent(self, children):
        token = children[0]
        if not re.fullmatch(r"[0-9]{1,2}", str(token)) or int(str(token)) == 0:
            raise ParseError(
                f"a unit's power is a whole number from 1 to 99, not {token}",
                self.span(token),
                hint="write m^2, s^-2 or (m/s)^2; a root of a unit is not supported",
                code=codes.BAD_UNIT,
            )
        return int(str(token))

    def unit_negative_exponent(self, children):
        return -self.unit_exponent(children)

    def member_kind(self, children):
        token = children[0]
        return Ident(str(token), self.span(token))

    def member_property(self, children):
        ident, value = children
        return Binding(ident.id, ident.span, value)

    def carried(self, children):
        return list(children)

    def attachment(self, children):
        kind, value, at = children
        return Attachment(kind, value, at)

    def start(self, children):
        return children[0]

    def expression(self, children):
        return self._with_unit(children[0], children[1] if len(children) > 1 else None)


def _statement_factory(inline: bool, meta: bool):
    """ast_utils' decorator: every statement class gets its span and its children."""

    def decorate(cls):
        def build(self, meta, children):
            return cls.from_children(self.span(meta), children)

        return v_args(meta=True)(build)

    return decorate


def transformer(line: int = 1) -> ToSyntax:
    """A transformer for one parse (it keeps the current line number)."""
    worker = ToSyntax(line)
    # lark's ast_utils.create_transformer (which needs the lark package itself): a method per statement class
    for name, obj in [*vars(nodes).items(), *vars(velocity_nodes).items()]:
        if not name.startswith("_") and isinstance(obj, type) and issubclass(obj, frozen.Ast):
            wrapper = _statement_factory(
                inline=not issubclass(obj, frozen.AsList), meta=issubclass(obj, frozen.WithMeta)
            )
            setattr(worker, frozen.camel_to_snake(name), wrapper(obj).__get__(worker))
    return worker


# --------------------------------------------------------------------------
# Lines and files
# --------------------------------------------------------------------------

_TITLE = re.compile(r"\s*title\s*:(?P<text>.*)$")
_LEADING_WORD = re.compile(r"\s*([^\s:(=,]+)")


def _strip_comment(text: str) -> str:
    index = text.find("#")
    return text if index < 0 else text[:index]


def _unknown_statement(text: str, line: int) -> VibcalcError | None:
    match = _LEADING_WORD.match(text)
    if not match:
        return None
    word = match.group(1)
    if word in STATEMENT_KEYWORDS:
        return None
    close = difflib.get_close_matches(word, STATEMENT_KEYWORDS, n=1, cutoff=0.6)
    rest = text[match.end(1) :].lstrip()
    if rest.startswith((":", "=")) and not close:
        name = word.rstrip(":")
        hint = f"values are given in the parameters line: 'parameters: {name} = ...' (or 'let {name} = ...')"
    elif close:
        hint = f"did you mean '{close[0]}'?"
    else:
        hint = "a line starts with one of: " + ", ".join(STATEMENT_KEYWORDS)
    col = match.start(1) + 1
    return ParseError(
        f"unknown statement '{word}'", Span(line, col, col + len(word)), hint=hint, code=codes.UNKNOWN_STATEMENT
    )


def _transform(tree, line: int, source: Source | None, with_transformer: ToSyntax | None = None):
    worker = with_transformer or transformer(line)
    worker.line = line
    try:
        return worker.transform(tree)
    except VisitError as exc:
        if isinstance(exc.orig_exc, VibcalcError):
            error = exc.orig_exc
            raise (error.with_source(source) if source else error) from None
        raise


def parse_line(text: str, line: int, *, worker: ToSyntax | None = None) -> Statement:
    """Parse one non-blank, comment-free line."""
    check_line_size(text, line)
    unknown = _unknown_statement(text, line)
    if unknown is not None:
        raise unknown
    try:
        tree = _parser().parse(text, start="start")
    except UnexpectedInput as exc:
        raise syntax_error(exc, line, text, _parser()) from None
    return _transform(tree, line, None, worker)


def parse_expression(text: str, source: Source):
    """Parse a lone expression (a ``--set`` value) into a syntax node."""
    try:
        check_characters(source)
        check_line_size(text, 1)
        tree = _parser().parse(text, start="expression")
    except UnexpectedInput as exc:
        raise syntax_error(exc, 1, text, _parser(), "expression").with_source(source) from None
    except VibcalcError as exc:
        raise exc.with_source(source) from None
    return _transform(tree, 1, source)


def parse(source: Source) -> Program:
    """Parse a whole problem file into a :class:`Program`."""
    check_characters(source)
    title = None
    title_span = None
    statements: list[Statement] = []
    worker = transformer()
    for number, raw in enumerate(source.lines, start=1):
        title_match = _TITLE.match(raw)
        if title_match:
            if title_span is not None:
                raise ParseError(
                    "the title is given twice",
                    Span(number, 1, len(raw) + 1),
                    hint=f"the first title is on line {title_span.line}",
                    source=source,
                    code=codes.TITLE_TWICE,
                )
            title = title_match.group("text").strip()
            title_span = Span(number, 1, len(raw) + 1)
            continue
        text = _strip_comment(raw)
        if not text.strip():
            continue
        try:
            statements.append(parse_line(text, number, worker=worker))
        except VibcalcError as exc:
            raise exc.with_source(source) from None
    return Program(source, title, title_span, statements)
