"""Long formulas broken into lines that fit an article's text width, as a person breaks them by hand.

TeX does not break a displayed equation: one wider than the page runs off it (an "Overfull \\hbox").
:func:`width` estimates the width of a LaTeX formula in points (10 pt Computer Modern, generously), and
:func:`broken` cuts a sympy expression into line fragments that each fit: a sum at its plus and minus
signs, a product with a long sum in it inside big brackets ``\\biggl( … \\biggr)`` (which, unlike
``\\left( … \\right)``, may be split across lines), a fraction with a long numerator as ``\\frac{1}{…}``
times it. The renderer (:mod:`vibcalc.render.latex`) sets each fragment on a line of its own.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import sympy as sp

from vibcalc.render.term_order import ordered_terms

TEXT_WIDTH = 345.0  # pt: LaTeX's article class at 10 pt
LINE = 290.0  # pt: what one line of a displayed formula may take (the equation's number and margins beside it)

_TOKEN = re.compile(r"\\[A-Za-z]+\*?|\\.|[{}^_&]|[^\\{}^_&]")
_GREEK_OR_SYMBOL = 6.0
_OPERATORS = {"sin", "cos", "tan", "cot", "sec", "csc", "log", "ln", "exp", "det", "sinh", "cosh", "tanh", "max"}
_SPACES = {",": 1.7, ";": 2.8, ":": 2.2, "!": -1.7, " ": 3.3, "quad": 10.0, "qquad": 20.0}
_BINARY = {"cdot": 7.8, "times": 12.2, "pm": 12.2, "mp": 12.2}
_RELATIONS = {"to": 13.4, "rightarrow": 13.4, "le": 13.4, "ge": 13.4, "leq": 13.4, "geq": 13.4, "approx": 13.4}
_ONE_ARGUMENT = {"dot", "ddot", "hat", "bar", "tilde", "vec", "mathrm", "mathbf", "mathit", "boldsymbol", "mathcal"}
_DELIMITER = 5.0


class _Reader:
    def __init__(self, tex: str):
        self.tokens = _TOKEN.findall(tex)
        self.i = 0

    def peek(self) -> str | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self) -> str | None:
        token = self.peek()
        self.i += token is not None
        return token

    def group(self) -> float:
        """The width of one argument: a braced group or a single token."""
        if self.peek() == "{":
            self.take()
            return self.sequence(stop="}")
        return self.atom()

    def text_group(self) -> float:
        """A \\text{…} argument: words at about 5 pt a character, math inside it as math."""
        if self.peek() != "{":
            return 5.0
        self.take()
        depth, out = 1, 0.0
        math: list[str] = []
        while (token := self.take()) is not None:
            if token == "{":
                depth += 1
            elif token == "}":
                depth -= 1
                if depth == 0:
                    break
            if token == "$":
                if math:
                    out += width("".join(math[1:]))
                    math = []
                else:
                    math = ["$"]
                continue
            if math:
                math.append(token)
            else:
                out += 5.0 if len(token) == 1 else 6.0
        return out

    def sequence(self, stop: str | None = None) -> float:
        total = 0.0
        while (token := self.peek()) is not None:
            if token == stop:
                self.take()
                break
            if token in ("^", "_"):
                self.take()
                script = 0.72 * self.group()
                if self.peek() in ("^", "_"):
                    self.take()
                    script = max(script, 0.72 * self.group())
                total += script
                continue
            total += self.atom()
        return total

    def atom(self) -> float:
        token = self.take()
        if token is None or token in ("}", "&"):
            return 0.0
        if token == "{":
            return self.sequence(stop="}")
        if token.startswith("\\"):
            return self.command(token[1:])
        if token.isspace():
            return 0.0
        if token in "+-":
            return 12.2
        if token in "=<>":
            return 13.4
        if token in ",;":
            return 4.5
        if token in "()[]|":
            return 3.9
        if token.isdigit():
            return 5.0
        if token == "'":
            return 2.8
        return 5.8  # a letter in math italic, generously

    def command(self, name: str) -> float:
        if name in _SPACES:
            return _SPACES[name]
        if name == "frac" or name in ("dfrac", "tfrac"):
            return max(self.group(), self.group()) + 2.0
        if name == "sqrt":
            return self.group() + 9.0
        if name in ("left", "right", "bigl", "bigr", "Bigl", "Bigr", "biggl", "biggr", "Biggl", "Biggr", "big"):
            self.take()  # the delimiter
            return _DELIMITER if name not in ("left", "right") else _DELIMITER + 1.0
        if name == "text" or name == "textrm" or name == "mbox":
            return self.text_group()
        if name == "operatorname":
            return self.group() + 3.4
        if name in _ONE_ARGUMENT:
            return self.group()
        if name in _OPERATORS:
            return 5.0 * len(name) + 1.7
        if name in _BINARY:
            return _BINARY[name]
        if name in _RELATIONS:
            return _RELATIONS[name]
        if name == "begin":
            return self.environment()
        if name in ("phantom",):
            return self.group()
        if name in ("notag", "nonumber", "displaystyle", "textstyle", "limits", "end"):
            if name == "end":
                self.group()
            return 0.0
        return _GREEK_OR_SYMBOL

    def environment(self) -> float:
        """A matrix (``\\begin{matrix} a & b \\\\ c & d \\end{matrix}``): its widest column each, 10 pt apart."""
        self.group()  # the environment's name
        rows: list[list[float]] = [[]]
        cell = _Reader("")
        cell_tokens: list[str] = []
        while (token := self.take()) is not None:
            if token == "\\end":
                self.group()
                break
            if token == "&" or token == "\\\\":
                cell = _Reader("")
                cell.tokens = cell_tokens
                rows[-1].append(cell.sequence())
                cell_tokens = []
                if token == "\\\\":
                    rows.append([])
                continue
            cell_tokens.append(token)
        cell = _Reader("")
        cell.tokens = cell_tokens
        rows[-1].append(cell.sequence())
        columns = max(len(r) for r in rows)
        widest = [max((r[j] for r in rows if j < len(r)), default=0.0) for j in range(columns)]
        return sum(widest) + 10.0 * (columns - 1)


def width(tex: str) -> float:
    """An estimate of the width of a LaTeX formula in points, on the generous side.

    >>> width(r"\\frac{k}{m}") < width(r"k + m")
    True
    """
    return _Reader(tex.replace("\\\\", " \\\\ ")).sequence()


def _terms(expr) -> list:
    """A sum's terms in the order sympy's LaTeX printer writes them (an ordered sum's in its own order)."""
    if type(expr).__name__ == "OrderedSum":
        return list(expr.args)
    return ordered_terms(expr)


def _signed(term) -> tuple[str, object]:
    """(sign, term without it): the sign a sum writes before the term."""
    if term.could_extract_minus_sign():
        return "-", -term
    return "+", term


def broken(expr, budget: float, latex: Callable[[object], str]) -> list[str]:
    """``expr`` as line fragments of at most about ``budget`` points each: the first as it starts the
    line, each next one starting with its operator (``+ …``, ``- …``), so that joined with spaces they are
    the whole formula. One fragment when it fits or cannot be broken."""
    whole = latex(expr)
    if width(whole) <= budget or not isinstance(expr, sp.Basic):
        return [whole]
    if isinstance(expr, sp.Add) or type(expr).__name__ == "OrderedSum":
        pieces: list[str] = []
        for k, term in enumerate(_terms(expr)):
            sign, magnitude = _signed(term)
            parts = _term(magnitude, budget - 15.0, latex)
            first = parts[0] if sign == "+" and k == 0 else f"{sign} {parts[0]}"
            pieces += [first, *parts[1:]]
        return _packed(pieces, budget)
    if expr.could_extract_minus_sign() and isinstance(-expr, (sp.Mul, sp.Pow)):
        parts = _term(-expr, budget - 15.0, latex)
        return [f"- {parts[0]}", *parts[1:]]
    return _term(expr, budget, latex)


def _packed(pieces: list[str], budget: float) -> list[str]:
    """Neighbouring fragments put back on one line as long as they fit."""
    lines: list[str] = []
    for piece in pieces:
        if lines and width(lines[-1] + " " + piece) <= budget:
            lines[-1] += " " + piece
        else:
            lines.append(piece)
    return lines


def _term(term, budget: float, latex: Callable[[object], str]) -> list[str]:
    """One product (no sign in front) in fragments: its long sum (or the square, root... of one) in
    big brackets across the lines, the other factors before it."""
    whole = latex(term)
    if width(whole) <= budget:
        return [whole]
    if isinstance(term, sp.Pow) and term.exp.is_Rational and term.exp > 0:
        return _bracketed("", term.base, _exponent(term.exp, latex), budget, latex)
    if not isinstance(term, sp.Mul):
        return [whole]
    numerator, denominator = sp.fraction(term)
    factors = sp.Mul.make_args(numerator)
    candidates = [
        f
        for f in factors
        if isinstance(f, sp.Add) or (isinstance(f, sp.Pow) and isinstance(f.base, sp.Add) and f.exp.is_Rational)
    ]
    if not candidates:
        if isinstance(denominator, sp.Add) and width(latex(denominator)) > budget - 40.0:
            # a long denominator: the numerator times its reciprocal, the sum across the lines
            return _bracketed(latex(numerator), denominator, "^{-1}", budget, latex)
        return [whole]
    big = max(candidates, key=lambda f: width(latex(f)))
    rest = sp.Mul(*[f for f in factors if f is not big])
    prefix = latex(rest / denominator) if (rest != 1 or denominator != 1) else ""
    if isinstance(denominator, sp.Add) and width(prefix) > budget / 3:
        # a long sum over a long sum: the numerator's bracket, then the denominator's to the power −1
        top = (
            _bracketed("", numerator, "", budget, latex)
            if isinstance(numerator, sp.Add)
            else _term(numerator, budget, latex)
        )
        bottom = _bracketed("", denominator, "^{-1}", budget, latex)
        return _packed(top + [rf"\cdot {bottom[0]}", *bottom[1:]], budget)
    if isinstance(big, sp.Pow):
        exponent = _exponent(big.exp, latex)
        base = big.base
    else:
        exponent, base = "", big
    return _bracketed(prefix, base, exponent, budget, latex)


def _exponent(exponent, latex: Callable[[object], str]) -> str:
    """A bracket's exponent: none for 1, 1/2 on one line (a square root split across lines)."""
    if exponent == 1:
        return ""
    if exponent.is_Rational and not exponent.is_Integer:
        return f"^{{{exponent.p}/{exponent.q}}}"
    return "^{" + latex(exponent) + "}"


def _bracketed(prefix: str, inner, exponent: str, budget: float, latex: Callable[[object], str]) -> list[str]:
    """``prefix \\biggl( inner \\biggr)^exponent`` with ``inner`` broken across lines."""
    opening = (prefix + " " if prefix else "") + r"\biggl("
    room = budget - width(opening) - 20.0
    if isinstance(inner, sp.Add):
        parts = broken(inner, max(room, 80.0), latex)
    else:
        parts = _term(inner, max(room, 80.0), latex)
    parts = [f"{opening} {parts[0]}", *parts[1:]]
    parts[-1] = parts[-1] + r" \biggr)" + exponent
    return _packed(parts, budget) if len(parts) > 1 else parts
