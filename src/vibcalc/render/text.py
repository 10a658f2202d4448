"""Formatting of expressions, numbers and units shared by the renderers.

Why it is over 400 lines: the str, LaTeX and pretty printers' subclasses (the term order, derivatives, the
symbols' names) and the number and unit formatting they share are kept together, so that every renderer
prints an expression the same way.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import sympy as sp

from vibcalc.numeric.digits import Shown, number
from vibcalc.numeric.digits import in_unit as in_unit  # tx.in_unit, as the renderers and answers call it
from vibcalc.render.term_order import ordered_terms

GREEK = dict(
    zip(
        "alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi omicron pi rho sigma "
        "tau upsilon phi chi psi omega Gamma Delta Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega".split(),
        "αβγδεζηθικλμνξοπρστυφχψωΓΔΘΛΞΠΣΥΦΨΩ",
    )
)
SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")

UNIT_LABELS = {"rad/s": "ω [rad/s]", "hz": "f [Hz]", "rpm": "n [rpm]"}
UNIT_SHORT = {"rad/s": "rad/s", "hz": "Hz", "rpm": "rpm"}


def plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def value_text(value, fmt=None) -> str:
    """A parameter value: decimals as decimals (0.1, not 1/10), exact forms kept (π/6)."""
    fmt = fmt or compact
    if value is None:
        return "-"
    if value.is_Rational and not value.is_Integer:
        return number(float(value), 12)
    return fmt(value)


def _vector_printing() -> Any:
    """sympy's printers with x' and dots for time derivatives (``sympy.physics.vector.printing``),
    without importing ``sympy.physics``: that package's ``__init__`` loads ``sympy.physics.units``,
    whose unit systems cost as much start-up time as sympy itself (0.3–0.5 s) and are never used.
    The module imports only from sympy's core and printing, so its file is loaded on its own; its printing
    methods' one import of ``sympy.physics`` (``dynamicsymbols``, for its ``_t`` and ``_str``) gets
    :data:`_DYNAMICSYMBOLS`' two constants (see :func:`_printing_import`)."""
    import sys

    name = "sympy.physics.vector.printing"
    if name in sys.modules:
        return sys.modules[name]
    own = "vibcalc.render._vector_printing"
    if own not in sys.modules:
        import builtins
        import importlib.util

        import sympy

        path = Path(sympy.__file__).parent / "physics" / "vector" / "printing.py"
        spec = importlib.util.spec_from_file_location(own, path)
        if spec is None or spec.loader is None:  # an unusual install: import it the ordinary way
            import sympy.physics.vector.printing as module

            return module
        module = importlib.util.module_from_spec(spec)
        module.__dict__["__builtins__"] = {**vars(builtins), "__import__": _printing_import}
        spec.loader.exec_module(module)
        sys.modules[own] = module
    return sys.modules[own]


_DYNAMICSYMBOLS = "sympy.physics.vector.functions"


def _printing_import(name, globals=None, locals=None, fromlist=(), level=0):  # noqa: A002 (import's own names)
    """``__import__`` for the vector printers' own copy: ``from sympy.physics.vector.functions import
    dynamicsymbols`` (each printing method's first line, for ``dynamicsymbols._t`` and ``._str``) gets their
    values, ``Symbol("t")`` and ``'``, without loading sympy.physics (0.45 s CPU the first time an equation is
    printed); anything else it reads from ``dynamicsymbols`` fails loudly. Every other import is Python's.

    >>> _printing_import(_DYNAMICSYMBOLS, fromlist=("dynamicsymbols",)).dynamicsymbols._t
    t
    """
    import builtins

    if name == _DYNAMICSYMBOLS and level == 0 and tuple(fromlist or ()) == ("dynamicsymbols",):
        from types import SimpleNamespace

        return SimpleNamespace(dynamicsymbols=SimpleNamespace(_t=sp.Symbol("t"), _str="'"))
    return builtins.__import__(name, globals, locals, fromlist, level)


def plain(expr) -> str:
    """One-line form with x' for time derivatives: ``T = m*x'**2/2``."""
    return _one_line(expr, ascii=True)


def _one_line(expr, ascii: bool) -> str:
    if isinstance(expr, sp.Equality):
        return f"{_one_line(expr.lhs, ascii)} = {_one_line(expr.rhs, ascii)}"
    if isinstance(expr, sp.MatrixBase):
        rows = [", ".join(_one_line(expr[i, j], ascii) for j in range(expr.shape[1])) for i in range(expr.shape[0])]
        return "[" + ", ".join(f"[{row}]" for row in rows) + "]"
    return _str_printer(ascii).doprint(expr)


_STR_PRINTERS: dict[bool, Any] = {}


def _str_printer(ascii: bool) -> Any:
    """sympy's vector string printer (x' for d/dt) that writes an absolute value as |r| and a field's derivative
    in space as a person does: ``∂⁴w/∂x⁴``, ``∂²w/∂x∂t``, ``∂(EA(x)·∂u/∂x)/∂x`` (``ascii``: ``d^4w/dx^4``), not
    ``Derivative(w(x, t), (x, 4))``."""
    if ascii in _STR_PRINTERS:
        return _STR_PRINTERS[ascii]
    base = _vector_printing().VectorStrPrinter
    time = sp.Symbol("t")

    class Printer(base):  # type: ignore[misc, valid-type]
        def _as_ordered_terms(self, expr, order=None):
            return ordered_terms(expr) if (order or self.order) is None else super()._as_ordered_terms(expr, order)

        def _print_Abs(self, e):  # |r|, as LaTeX and HTML write it (--ascii too: | is ASCII), not Abs(r)
            return f"|{self._print(e.args[0])}|"

        def _print_Derivative(self, e):
            field = e.expr
            if all(v == time for v in e.variables):
                return super()._print_Derivative(e)
            d = "d" if ascii else "∂"
            if isinstance(field, sp.core.function.AppliedUndef):
                name = field.func.__name__
            else:  # ∂(EA(x)·∂u/∂x)/∂x of a tapered rod
                name = f"({self._print(field)})"

            def power(n: int) -> str:
                return "" if n == 1 else (f"^{n}" if ascii else str(n).translate(SUPERSCRIPTS))

            order = sum(int(n) for _, n in e.variable_count)
            below = "".join(f"{d}{self._print(v)}{power(int(n))}" for v, n in e.variable_count)
            return f"{d}{power(order)}{name}/{below}"

    _STR_PRINTERS[ascii] = Printer()
    return _STR_PRINTERS[ascii]


def sympy_string(expr) -> str:
    """The JSON ``expr`` form: reads back exactly with the document's ``symbols`` table (render/exact.py)."""
    from vibcalc.render.exact import sympy_string as exact

    return exact(expr)


_MARK = "ZQXUNDERSCOREZQX"


_LITERALS: dict[str, str] = {}  # stand-in → the name as LaTeX writes it


def _literal(name: str) -> str:
    stand_in = "ZQXLIT" + "".join(chr(ord("a") + int(d)) for d in str(len(_LITERALS))) + "ZQX"
    stand_in = next((k for k, v in _LITERALS.items() if v == name.replace("_", r"\_")), stand_in)
    _LITERALS[stand_in] = name.replace("_", r"\_")
    return stand_in


def _underscored(expr):
    """Names that start with "_" (``_v_x``) or hold "__" (``k__2``) renamed so the printer reads no
    subscript or superscript in them."""
    if not isinstance(expr, sp.Basic):
        return expr
    swap: dict = {}
    for atom in expr.atoms(sp.Symbol):
        if "__" in atom.name:  # k__2 is a name, not k²: a letters-only stand-in, put back after printing
            swap[atom] = sp.Symbol(_literal(atom.name), **atom.assumptions0)
        elif atom.name.startswith("_"):
            swap[atom] = sp.Symbol(_MARK + atom.name[1:], **atom.assumptions0)
    for call in expr.atoms(sp.core.function.AppliedUndef):
        name = call.func.__name__
        if "__" in name:
            swap[call] = sp.Function(_literal(name))(*call.args)
        elif name.startswith("_"):
            swap[call] = sp.Function(_MARK + name[1:])(*call.args)
    if not swap:
        return expr
    with sp.evaluate(False):  # a renamed symbol must not re-evaluate the form shown (√(k/m) stays whole)
        return expr.xreplace(swap)


_LATEX_PRINTER: list = []


def _latex_printer() -> Any:
    r"""sympy's vector LaTeX printer, with three changes: a condition's "and" ("or") in words, not ∧ (∨); a name
    of several letters that sympy does not read
    (``kGA``, ``rhoA``, ``knl``; not ``theta``, ``x_1``, ``xdot``) is one italic word, ``\mathit{kGA}``,
    not the product of juxtaposed letters, and a product holding one is written with ``\cdot``; and the
    dots of a time derivative of a field ``w(x, t)`` go over its name, ``\ddot{w}{\left(x,t \right)}``
    (sympy puts them over the whole ``w(x, t)``)."""
    if _LATEX_PRINTER:
        return _LATEX_PRINTER[0]
    from vibcalc.steps import latex_word

    base = _vector_printing().VectorLatexPrinter
    time = sp.Symbol("t")

    class Printer(base):  # type: ignore[misc, valid-type]
        def _as_ordered_terms(self, expr, order=None):
            return ordered_terms(expr) if (order or self.order) is None else super()._as_ordered_terms(expr, order)

        def _print_Symbol(self, expr, style="plain"):
            name = expr.name
            if not name.startswith(("ZQX", "_")) and (word := latex_word(name)).startswith(r"\mathit"):
                return word
            return super()._print_Symbol(expr, style)

        def _print_Mul(self, expr):
            words = [a.base if isinstance(a, sp.Pow) else a for a in expr.args]
            if not any(isinstance(w, sp.Symbol) and self._print_Symbol(w).startswith(r"\mathit") for w in words):
                return super()._print_Mul(expr)
            separator = self._settings["mul_symbol_latex"]
            self._settings["mul_symbol_latex"] = r" \cdot "  # EI·kGA, as the prose writes it, not EIkGA
            try:
                return super()._print_Mul(expr)
            finally:
                self._settings["mul_symbol_latex"] = separator

        def _print_And(self, expr):
            return self._joined(expr, r" \text{ and } ")

        def _print_Or(self, expr):
            return self._joined(expr, r" \text{ or } ")

        def _joined(self, expr, word):  # a condition in words, as the text formats write it (not ∧, ∨)
            nested = [a for a in expr.args if isinstance(a, (sp.And, sp.Or)) and type(a) is not type(expr)]
            return word.join(rf"\left({self._print(a)}\right)" if a in nested else self._print(a) for a in expr.args)

        def _print_Derivative(self, der_expr):
            field = der_expr.expr
            dots = {1: "dot", 2: "ddot", 3: "dddot", 4: "ddddot"}.get(len(der_expr.variables))
            if (
                isinstance(field, sp.core.function.AppliedUndef)
                and len(field.args) > 1
                and dots is not None
                and all(v == time for v in der_expr.variables)
            ):
                name = self._deal_with_super_sub(field.func.__name__)
                args = ",".join(self._print(a) for a in field.args)
                return rf"\{dots}{{{name}}}{{\left({args} \right)}}"
            return super()._print_Derivative(der_expr)

    _LATEX_PRINTER.append(Printer({"mul_symbol": None}))
    return _LATEX_PRINTER[0]


def latex(expr) -> str:
    r"""LaTeX with dots for time derivatives; a name with ``__`` is written as it is
    (sympy would make ``k__2`` a superscript: k²); a name of several letters as one word.

    >>> import sympy as sp
    >>> print(latex(sp.Symbol("kGA") * sp.Symbol("x")))
    \mathit{kGA} \cdot x
    """
    text = _latex_printer().doprint(_underscored(expr))
    for stand_in, literal in _LITERALS.items():
        text = text.replace(stand_in, literal)
    return text.replace(_MARK, r"\_")


def matrix_latex(grid: list[list]) -> str:
    r"""The LaTeX of the matrix with rows ``grid``, each distinct entry printed once by :func:`latex` (sympy's
    matrix printer prints every entry: minutes for the 10⁶ entries of a 1000-mass chain's M). The layout is
    sympy's: ``matrix`` up to 10 columns, else ``array`` with a ``c`` per column, in ``\left[ \right]``.

    >>> import sympy as sp
    >>> print(matrix_latex([[sp.Symbol("m"), 0], [0, 2 * sp.Symbol("m")]]))
    \left[\begin{matrix}m & 0\\0 & 2 m\end{matrix}\right]
    """
    printed = {id(e): latex(e) for e in {id(e): e for row in grid for e in row}.values()}  # the grid keeps each id
    columns = len(grid[0]) if grid else 0
    body = r"\\".join(" & ".join([printed[id(e)] for e in row]) for row in grid)
    if columns <= 10:
        return r"\left[\begin{matrix}" + body + r"\end{matrix}\right]"
    return r"\left[\begin{array}{" + "c" * columns + "}" + body + r"\end{array}\right]"


_PRETTY_PRINTER: list = []


def _pretty_printer() -> type:
    """sympy's vector pretty printer, with a name as :func:`~vibcalc.steps.symbol_text` writes it (δ_θ) and a rate
    as :func:`~vibcalc.steps.dotted` does: the dot over the letter, before a subscript (ẋ₁, δ̇_θ; sympy puts it
    over the middle character, x₁̇), and a name of several letters in primes, ``zs'`` (not ``zṡ``)."""
    if _PRETTY_PRINTER:
        return _PRETTY_PRINTER[0]
    from sympy.printing.pretty.stringpict import prettyForm

    from vibcalc.steps import dotted, several_letters, symbol_text

    time = sp.Symbol("t")

    class Printer(_vector_printing().VectorPrettyPrinter):  # type: ignore[misc, name-defined]
        def _print_Symbol(self, e, bold_name=False):
            return super()._print_Symbol(e, bold_name) if bold_name else prettyForm(symbol_text(e.name))

        def _print_Derivative(self, deriv):
            rate = deriv.expr
            if (
                isinstance(rate, sp.core.function.AppliedUndef)
                and rate.args == (time,)
                and all(v == time for v in deriv.variables)
                and (
                    several_letters(name := rate.func.__name__)
                    or (len(deriv.variables) <= 2 and len(symbol_text(name)) > 1)  # ẋ₁, δ̇_θ; sympy: x₁̇
                )
            ):
                return prettyForm(dotted(name, len(deriv.variables)))
            return super()._print_Derivative(deriv)

    _PRETTY_PRINTER.append(Printer)
    return Printer


def pretty(expr) -> str:
    """sympy's 2-D Unicode form, with dots for time derivatives."""
    from sympy.printing.pretty.pretty_symbology import pretty_use_unicode

    Printer = _pretty_printer()

    # the symbol names (θ, ω₁) follow sympy's global flag, which sympy set from
    # sys.stdout at import time; say Unicode explicitly, whatever stdout was then
    previous = pretty_use_unicode(True)
    try:
        return Printer({"use_unicode": True, "wrap_line": False}).doprint(expr)
    finally:
        pretty_use_unicode(previous)


def compact(expr) -> str:
    """A one-line Unicode form for tables: √(k/(m + I_c/a²)), θ̇, 2·m, l₀."""
    if isinstance(expr, sp.Equality):
        return f"{compact(expr.lhs)} = {compact(expr.rhs)}"
    if isinstance(expr, sp.Mul) and sp.I in expr.args:
        rest = sp.Mul(*[a for a in expr.args if a != sp.I])
        return "i·" + compact(rest)
    from vibcalc.steps import one_line_text

    return one_line_text(_one_line(expr, ascii=False))


def ascii_plain(expr) -> str:
    """Pure ASCII: ``m*r**2*theta'**2/2`` (for ``--ascii``)."""
    return plain(expr)


def matrix_rows(matrix, fmt=compact) -> list[list[str]]:
    return [[fmt(matrix[i, j]) for j in range(matrix.shape[1])] for i in range(matrix.shape[0])]


def mode_kind_short(mode) -> str:
    """'oscillatory', or 'unstable (grows as e^(3.13·t))' with the growth rate."""
    if mode.kind == "unstable" and mode.growth_rate is not None:
        return f"unstable (grows as e^({number(mode.growth_rate)}·t))"
    if mode.kind == "flutter" and mode.growth_rate is not None:
        return f"flutter (grows as e^({number(mode.growth_rate)}·t) at ω_d = {number(mode.omega_d)} rad/s)"
    return mode.kind


def damped_mode_text(mode) -> str:
    """'s = -1.676 ± 7.514i (ω = modulus 7.699), ζ = 0.2177, ω_d = 7.514 rad/s, ω_n = 7.623 rad/s
    (undamped)' for a damped mode ('' otherwise)."""
    if mode.modulus is None:
        return ""
    if mode.omega_d is not None and mode.zeta is not None:
        s = f"s = {number(-mode.zeta * mode.modulus)} ± {number(mode.omega_d)}i (ω = modulus {number(mode.modulus)})"
    else:
        s = f"ω = modulus of s = {number(mode.modulus)}"
    parts = [s, f"ζ = {number(mode.zeta)}", f"ω_d = {number(mode.omega_d)} rad/s"]
    if mode.omega_n is not None:
        parts.append(f"ω_n = {number(mode.omega_n)} rad/s (undamped)")
    return ", ".join(parts)


def eigenvalues_text(values: tuple, digits: int = 6) -> str:
    """A mode's eigenvalues as one field without spaces: '-0.775342±4.46487i' (a pair s, s̄), '-14.0784'
    (a real root), '±3.13164' (s = ±σ), '-2,-3' (two real roots); a real one rounded to its bound
    (:class:`~vibcalc.document.Shown`) to its digits."""
    if len(values) == 1:
        return number(_real(values[0]), digits)
    first, second = values[0], values[1]
    if first.imag == 0 and second.imag == 0:
        if first.real == -second.real:
            return f"±{number(abs(first.real), digits)}"
        return ",".join(number(_real(s), digits) for s in values)
    imaginary = f"{number(abs(first.imag), digits)}i"
    return imaginary if first.real == 0 else f"{number(first.real, digits)}±{imaginary}"


def _real(value):
    """The real part of an eigenvalue, a rounded one (:class:`~vibcalc.document.Shown`) as it is."""
    return value if isinstance(value, Shown) else value.real


def cell_text(column, value, expr_fmt=compact, digits: int | None = None) -> str:
    """One table cell as text: numbers to ``column.digits`` (or ``digits``), a tuple of eigenvalues by
    :func:`eigenvalues_text`, expressions by ``expr_fmt``."""
    if value is None:
        return "-"
    if isinstance(value, tuple):
        return eigenvalues_text(value, digits or column.digits)
    if column.kind == "number":
        if isinstance(value, sp.Basic) and not value.is_number:
            return expr_fmt(value)
        return number(value if isinstance(value, Shown) else float(value), digits or column.digits)
    if column.kind == "expr":
        if isinstance(value, float):
            return number(value, 12)
        return expr_fmt(value)
    return str(value)


def beside(value: float | None, sign: str = " ≈ ", digits: int = 6) -> str:
    """A closed form's number after it, to the tables' digits (`` ≈ 0.1962``), or nothing.

    >>> beside(0.19619999999999999)
    ' ≈ 0.1962'
    """
    return "" if value is None else f"{sign}{number(value, digits)}"
