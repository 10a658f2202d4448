r"""Steps of the working: plain data built by :mod:`vibcalc.working`, drawn by the renderers.

Why it is over 400 lines: besides the steps themselves it holds how a name and a number are written
(θ̇, l₀, ``\mathit{th}_{1}``, R·W², digits to their bound), which the working and every renderer share; this
is the one layer below both.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import Any

from vibcalc.records import frozen_record


@frozen_record
class Step:
    """One line of the blackboard: a title, a formula (sympy object, or a list
    of them shown one per line) and a one-line explanation."""

    title: str
    formula: Any
    explanation: str = ""
    stage: str = ""  # e.g. "constraints", "energies", "lagrange", "equilibrium"


@frozen_record
class Labelled:
    """``label = expr`` where the label is not an expression: words, or a
    partial derivative written as a person writes it. ``latex`` is the
    label's LaTeX form (the text form, escaped, when not given)."""

    label: str
    expr: Any
    latex: str | None = None


_ORDERED: list = []


def ordered_sum(terms: list) -> Any:
    """A sum printed in the order given (textbook order: inertia, damping, stiffness, loads),
    which sympy's printers would otherwise sort. It reads back (``sstr``) as an ordinary sum."""
    if len(terms) == 1:
        return terms[0]
    if not _ORDERED:
        _ORDERED.append(_ordered_class())
    return _ORDERED[0](*terms)


def _ordered_class() -> type:
    import sympy as sp
    from sympy.printing.pretty.stringpict import prettyForm

    def split(term):
        coeff, _ = term.as_coeff_Mul()
        if not coeff.is_negative:
            return (" + ", term)
        if _SHOWN and isinstance(term, _SHOWN[0]):  # a number shown to its digits keeps them
            return (" - ", _displayed(-float(term), term._text().removeprefix("-")))
        return (" - ", -term)

    class OrderedSum(sp.Expr):
        def doit(self, **hints):
            return sp.Add(*self.args)

        def _eval_subs(self, old, new):
            return None

        def _sympystr(self, printer):
            out = printer._print(self.args[0])
            for term in self.args[1:]:
                sign, shown = split(term)
                text = printer._print(shown)
                out += sign + (f"({text})" if isinstance(shown, sp.Add) else text)
            return out

        def _latex(self, printer):
            out = printer._print(self.args[0])
            for term in self.args[1:]:
                sign, shown = split(term)
                out += sign + printer._print(shown)
            return out

        def _pretty(self, printer):
            out = printer._print(self.args[0])
            for term in self.args[1:]:
                sign, shown = split(term)
                out = prettyForm(*out.right(sign, printer._print(shown)))
            return out

    return OrderedSum


_SHOWN: list = []


def shown_number(x: Any) -> Any:
    """A number as the working writes it: an integer as it is, else a float printed with the digits it needs
    (at most 10 significant: 981/100 → 9.81, 1/3 → 0.3333333333) that keeps a double's full precision, so
    that arithmetic on it (a reader's, a test's) is not done with the rounded digits.

    >>> print(shown_number(__import__("sympy").Rational(981, 100)))
    9.81
    """
    import sympy as sp

    if isinstance(x, sp.Basic) and x.is_Integer:
        return x
    value = float(x)
    if value == int(value) and abs(value) < 1e15:
        return sp.Integer(int(value))
    if not _SHOWN:
        _SHOWN.append(_shown_class())
    return _SHOWN[0](value, 15)


def _shown_class() -> type:
    import sympy as sp
    from sympy.printing.pretty.stringpict import prettyForm

    class ShownFloat(sp.Float):
        """A Float of full precision printed with at most 10 significant digits, or as ``shown`` where that is
        set (:func:`bounded_number`: the digits its bound supports)."""

        shown: str | None = None

        def _text(self) -> str:
            return self.shown or f"{float(self):.10g}"

        def _sympystr(self, printer):
            return self._text()

        def _latex(self, printer):
            number, _, bound = self._text().partition(" (± ")  # 2e-12 (± 1e-09): no digit of it is known
            text = _power_of_ten(number)
            return text + rf" \; (\pm {_power_of_ten(bound[:-1])})" if bound else text

        def _pretty(self, printer):
            return prettyForm(self._text())

    return ShownFloat


def _power_of_ten(text: str) -> str:
    """1.5e-07 as LaTeX writes it, 1.5 \\cdot 10^{-7}."""
    mantissa, _, exponent = text.partition("e")
    return mantissa + (rf" \cdot 10^{{{int(exponent)}}}" if exponent else "")


_PAIR: list = []


def eigenvalue_text(value: float, error: float | None) -> str:
    """One part of an eigenvalue as the modes table writes it: to the digits its bound supports, trailing zeros
    kept (:func:`~vibcalc.numeric.digits.rounded`); with its bound where not even the first digit is known.

    >>> eigenvalue_text(-0.1382861513, 1e-6), eigenvalue_text(6.181560618, None), eigenvalue_text(2e-12, 1e-9)
    ('-0.13829', '6.181560618', '2e-12 (± 1e-09)')
    """
    from vibcalc.numeric.digits import number, rounded

    if error is None:
        return number(value, 10)
    shown = rounded(value, error)
    return f"{value:.1g} (± {error:.1g})" if shown is None else number(shown, 10)


def subscript(n: int) -> str:
    """An index as a subscript: 12 → ₁₂."""
    return str(n).translate(str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉"))


def supported_number(value: Any, error: float | None) -> Any:
    """A numeric root's ``value`` (a Float: an equilibrium's coordinate, a spring's stretch there) printed to
    the digits its ``error`` bound supports (at most 15), never the double rounded again to sympy's 15: the
    root 0.9176537565060614947… (the double 0.91765375650606151) is 0.91765375650606, not 0.917653756506062.
    Anything else as it is.

    >>> print(supported_number(__import__("sympy").Float(0.9176537565060615, 15), 2.2e-16))
    0.91765375650606
    """
    import sympy as sp

    from vibcalc.numeric.digits import Shown, number, shown_digits

    if error is None or not isinstance(value, sp.Float) or value == 0:
        return value
    x = float(value)
    if not math.isfinite(error) or error >= abs(x):
        return value  # no digit is sure: the number as found (the search's own tolerance)
    digits = shown_digits(abs(x), error, most=15)
    return _displayed(x, number(Shown(float(f"{x:.{digits}g}"), digits), 15))


def _displayed(value: float, text: str) -> Any:
    """The double ``value`` as a sympy number every printer writes as ``text`` (LaTeX too, trailing zeros
    kept); read back (the JSON's ``expr``) the double. Zero is sympy's own 0.0 (a subclass of its zero
    does not read back as one)."""
    import sympy as sp

    if value == 0:
        return sp.Float(0.0, 10)
    if not _SHOWN:
        _SHOWN.append(_shown_class())
    shown = _SHOWN[0](value, 15)
    shown.shown = text
    return shown


def bounded_number(value: float, error: float | None) -> Any:
    """A real number (a lone real eigenvalue, a Floquet multiplier) as one value of the working, printed as
    :func:`eigenvalue_text` writes it, to the digits its bound ``error`` supports; read back (the JSON's
    ``expr``) the double it is.

    >>> print(bounded_number(-0.45861873485089, 1e-9)), print(bounded_number(2e-12, 1e-9))
    -0.4586187
    2e-12 (± 1e-09)
    (None, None)
    """
    return _displayed(value, eigenvalue_text(value, error))


def eigenvalue_texts(values: tuple[complex, ...], errors: tuple[float, ...]) -> list[str]:
    """Eigenvalues (Floquet multipliers) as words write them, each to the digits its bound supports: a pair
    μ, μ̄ one ``a ± bi`` (as :func:`conjugate_pair`), a real one alone.

    >>> eigenvalue_texts((0.95496314 + 0.29672445j, 0.95496314 - 0.29672445j, -0.5), (1e-9, 1e-9, 1e-9))
    ['0.95496314 ± 0.29672445i', '-0.50000000']
    """
    texts = []
    rest = list(zip(values, errors, strict=True))
    while rest:
        z, error = rest.pop(0)
        partner = next((r for r in rest if z.imag and r[0] == z.conjugate()), None)
        if partner is not None:
            rest.remove(partner)
            error = max(error, partner[1])
            real = eigenvalue_text(z.real, error) if z.real else ""
            imaginary = eigenvalue_text(abs(z.imag), error) + "i"
            texts.append(f"{real} ± {imaginary}" if real else f"±{imaginary}")
        elif z.imag:
            sign = "+" if z.imag > 0 else "−"
            texts.append(f"{eigenvalue_text(z.real, error)} {sign} {eigenvalue_text(abs(z.imag), error)}i")
        else:
            texts.append(eigenvalue_text(z.real, error))
    return texts


def conjugate_pair(s: complex, error: float | None) -> Any:
    """An eigenvalue s and its conjugate as one value, ``-0.1382862 ± 6.181561i`` (the modes table's
    sign and imaginary unit), each part to the digits the eigenvalue's bound ``error`` supports. Read back
    (the JSON's ``expr``) it is the set of both, ``FiniteSet(a + b*I, a - b*I)``."""
    import sympy as sp

    if not _PAIR:
        _PAIR.append(_pair_class())
    bound = sp.Float(-1.0 if error is None else error, 15)  # −1: no bound known
    return _PAIR[0](sp.Float(s.real, 15), sp.Float(abs(s.imag), 15), bound)


def _pair_class() -> type:
    import sympy as sp
    from sympy.printing.pretty.stringpict import prettyForm

    class ConjugatePair(sp.Expr):
        """a ± bi: the two roots s, s̄ of a damped mode (args: a, b ≥ 0 and the bound, −1 when none)."""

        @property
        def texts(self) -> tuple[str, str]:
            a, b, bound = (float(x) for x in self.args)
            error = None if bound < 0 else bound
            return (eigenvalue_text(a, error) if a else ""), eigenvalue_text(b, error) + "i"

        def doit(self, **hints):
            return self.roots

        @property
        def roots(self) -> Any:
            a, b = self.args[0], self.args[1]
            return sp.FiniteSet(a + b * sp.I, a - b * sp.I)

        def _text(self, plus_minus: str) -> str:
            real, imaginary = self.texts
            return f"{real} {plus_minus} {imaginary}" if real else f"{plus_minus}{imaginary}"

        def _sympystr(self, printer):
            return self._text("±")

        def _latex(self, printer):
            real, imaginary = self.texts
            mantissa = imaginary[:-1].replace("(± ", r"(\pm ")
            return (f"{real} " if real else "") + rf"\pm {mantissa} i"

        def _pretty(self, printer):
            return prettyForm(self._text("±"))

    return ConjugatePair


def with_values(expr: Any, values: dict, keep: Any = ()) -> Any:
    """``expr`` (an expression or a matrix) with the file's values put in, exactly (rationals stay rationals);
    None when a symbol other than ``keep`` (the unknown, s or ω) has no value, or when there is nothing to put in.
    Round the numbers for the eye (:func:`shown_number`) only after the last operation on them."""
    if not (getattr(expr, "free_symbols", set()) - set(keep)) or not values:
        return None
    done = expr.xreplace(values)
    return None if done.free_symbols - set(keep) else done


def shown_numbers(expr: Any, values: dict) -> Any:
    """:func:`with_values`, its numbers then written as :func:`shown_number` writes them (for display only:
    a number rounded so is not computed with again)."""
    import sympy as sp

    done = with_values(expr, values)
    if done is None:
        return None
    done = done.xreplace({n: shown_number(n) for n in done.atoms(sp.Number) if not n.is_Integer})
    return shown_floats(done)  # sin(0.3)² + cos(0.3)²: a new Float from the shown ones, shown in turn


def shown_floats(expr: Any) -> Any:
    """``expr`` (a number, a matrix) with each Float written as :func:`shown_number` writes it (a matrix at an
    equilibrium found in numbers: ``48.6231028``, not ``48.6231027981693``); exact numbers as they are. A
    product built from it afterwards holds a plain Float again.

    >>> print(shown_floats(__import__("sympy").Matrix([[48.6231027981693, 2]])))
    Matrix([[48.6231028, 2]])
    """
    import sympy as sp

    floats = {n for n in expr.atoms(sp.Float) if not isinstance(n, _SHOWN[0] if _SHOWN else ())}
    return expr.xreplace({n: shown_number(n) for n in floats}) if floats else expr


@lru_cache(maxsize=4096)
def symbol_text(name: str) -> str:
    """A coordinate or parameter name as a person writes it: ``theta`` → θ, ``l0`` → l₀, ``omega_1`` → ω₁.

    Remembered (a pure function of the name): the renderers ask it of every name of every expression they
    write (a 20-link pendulum's equations: 4,720 names, 40 different, each a call of sympy's pretty printer).

    >>> symbol_text("l0") == "l\u2080"
    True
    """
    import sympy as sp
    from sympy.printing.pretty.pretty_symbology import pretty_use_unicode

    previous = pretty_use_unicode(True)  # whatever sympy decided from stdout at import time
    try:
        return _greek_subscript(name) or sp.pretty(sp.Symbol(name), use_unicode=True)
    finally:
        pretty_use_unicode(previous)


def _greek_subscript(name: str) -> str | None:
    """A name whose subscript is a Greek letter that Unicode has no subscript for, written with the letter after
    an underscore, ``delta_theta`` → δ_θ, ``delta_theta1`` → δ_θ₁, as LaTeX's δ_{θ} reads (sympy spells the
    letter's name in subscript letters, δₜₕₑₜₐ); None for any other name (ω₁, δᵣ, φᵦ: sympy's own form)."""
    from sympy.printing.conventions import split_super_sub
    from sympy.printing.pretty.pretty_symbology import greek_unicode, pretty_symbol, sub

    base, supers, subs = split_super_sub(name)
    letters_digits = [re.fullmatch(r"([A-Za-z]*)(\d*)", s) for s in subs]
    split = [(m[1], m[2]) for m in letters_digits if m is not None]
    if supers or len(split) < len(subs) or not any(a in greek_unicode and a not in sub for a, _ in split):
        return None
    out = pretty_symbol(base)
    for i, (letters, digits) in enumerate(split):
        out += ("_" if letters or i == 0 else "") + (pretty_symbol(letters) if letters else "")
        out += digits.translate(_SUBSCRIPT_DIGITS)
    return out


_SUBSCRIPT_DIGITS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _base(name: str) -> str:
    """The letters of a name before its subscript: ``x1`` → x, ``I_c`` → I, ``zs`` → zs."""
    shown = symbol_text(name)
    return shown[: shown.index("_")] if "_" in shown else shown.rstrip("₀₁₂₃₄₅₆₇₈₉ₐₑₒₓₕₖₗₘₙₚₛₜᵢⱼᵣᵤᵥ")


def several_letters(name: str) -> bool:
    """Whether a name is written with more (or fewer) than one letter before its subscript (``zs``, ``xa``,
    ``arctan``; not ``x1``, ``theta``, ``I_c``): a dot over its last letter would read as that letter's rate
    (``zṡ``), so its rate is written with primes, ``zs'``, as the problem file writes it (docs/steps.md).

    >>> several_letters("zs"), several_letters("x1"), several_letters("theta")
    (True, False, False)
    """
    return len(_base(name)) != 1


def dotted(name: str, order: int = 1) -> str:
    """``x`` → ``ẋ``, ``theta`` → ``θ̇`` (combining dots), for labels; a name of several letters with primes,
    ``zs`` → ``zs'`` (:func:`several_letters`).

    >>> dotted("x") == "\u1e8b" and dotted("x1") == "\u1e8b\u2081" and dotted("zs") == "zs'"
    True
    """
    import unicodedata

    shown = symbol_text(name)
    if several_letters(name):
        return shown + "'" * order
    # the dot sits on the base letter, before a subscript: ẋ₁, I_c → İ_c
    split = len(_base(name))
    dot = "\u0307" if order == 1 else "\u0308"
    return unicodedata.normalize("NFC", shown[:split] + dot + shown[split:])


def latex_word(name: str) -> str:
    r"""A name's LaTeX as the renderers write it in formulas: a word of several letters that LaTeX does not
    know (``zs``, ``kGA``) as one italic word, ``\mathit{zs}``, not the product z·s, also before a subscript
    (``th1``: ``\mathit{th}_{1}``); a name starting with ``_`` escaped.

    >>> print(latex_word("zs"), latex_word("theta"), latex_word("x1"), latex_word("th1"))
    \mathit{zs} \theta x_{1} \mathit{th}_{1}
    """
    import sympy as sp
    from sympy.printing.conventions import split_super_sub
    from sympy.printing.latex import translate

    if name.startswith("_"):  # it would start a subscript in LaTeX
        return r"\_" + sp.latex(sp.Symbol(name[1:]))
    if len(name) > 1 and name.isalpha() and name.isascii() and translate(name) == name:
        return rf"\mathit{{{name}}}"
    base, supers, subs = split_super_sub(name)
    if subs and not supers and len(base) > 1 and base.isalpha() and base.isascii() and translate(base) == base:
        return rf"\mathit{{{base}}}_{{{' '.join(translate(sub) for sub in subs)}}}"
    return sp.latex(sp.Symbol(name))


def partial(of: str, wrt: str, velocity: bool = False, time_derivative: bool = False) -> tuple[str, str]:
    """Text and LaTeX of ∂of/∂wrt (∂L/∂ẋ), optionally inside d/dt( ).

    >>> print(partial("L", "x")[1])
    \\frac{\\partial L}{\\partial x}
    """
    wrt_text = dotted(wrt) if velocity else symbol_text(wrt)
    wrt_latex = latex_word(wrt)
    if velocity:
        wrt_latex = rf"\dot{{{wrt_latex}}}"
    text = f"∂{of}/∂{wrt_text}"
    latex = rf"\frac{{\partial {of}}}{{\partial {wrt_latex}}}"
    if time_derivative:
        text = f"d/dt({text})"
        latex = rf"\frac{{d}}{{dt}} {latex}"
    return text, latex


_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*('*)")
_FUNCTIONS = {"sqrt", "sin", "cos", "tan", "exp", "log", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "Abs"}
_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def _name(match: re.Match) -> str:
    word = match.group(0)
    primes = len(match.group(1))
    name = word[: len(word) - primes]
    if name in _FUNCTIONS:
        return word
    if primes in (1, 2):
        return dotted(name, primes)
    return symbol_text(name) + "'" * primes


def _bars(text: str) -> str:
    """``Abs(…)`` written ``|…|`` (the brackets matched: Abs(sin(x)) is |sin(x)|)."""
    start = text.find("Abs(")
    while start >= 0:
        if start == 0 or not (text[start - 1].isalnum() or text[start - 1] == "_"):  # not a name ending in Abs
            depth = 0
            for end in range(start + 3, len(text)):
                depth += {"(": 1, ")": -1}.get(text[end], 0)
                if depth == 0:
                    text = f"{text[:start]}|{text[start + 4 : end]}|{text[end + 1 :]}"
                    break
        start = text.find("Abs(", start + 1)
    return text


def one_line_text(text: str) -> str:
    """sympy's one-line string as the tables write it: powers as superscripts, products with ·, √, |r| for
    Abs(r), and names as symbols (θ̇ for theta').

    >>> one_line_text("g > R*W**2") == "g > R·W²", one_line_text("k*Abs(x - 1)")
    (True, 'k·|x - 1|')
    """
    import unicodedata

    text = _bars(text)
    text = re.sub(r"\*\*(-?\d+)\b", lambda mm: mm.group(1).translate(_SUPERSCRIPTS), text)
    text = text.replace("**", "^").replace("*", "·")
    text = text.replace("sqrt(", "√(")
    text = _NAME.sub(_name, text)
    return unicodedata.normalize("NFC", text)  # ṙ as one character where Unicode has one
