"""Small algebra and number helpers shared by the analysis stages.

Why it is over 400 lines: it is the one home of the simplifications and sign tests that several stages use
alike (the remembered simplify, the conditions under which a root is real and positive); each helper is
short, and moving some elsewhere would give the stages two places to look for the same kind of step."""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import sympy as sp

from vibcalc.analysis import limits, rational
from vibcalc.analysis.tidy import tidy_signs
from vibcalc.errors import PhysicsError, VibcalcError, codes
from vibcalc.lang.left_as_is import left_by_trigsimp
from vibcalc.mechanics.tidy import pythagorean_pair
from vibcalc.runtime.deadline import Deadline


def simplify_trig(expr: sp.Expr) -> sp.Expr:
    """simplify, after expanding trig functions of sums and multiples (cos(2·atan(u)) becomes rational in u).

    A rational times symbols to integer powers (a Routh reduction's −Ωmr²/2, a mass l²m) is simplify's own
    result: returned as it is, without simplify's ~10 ms (:func:`~vibcalc.analysis.limits.plain_simplify`)."""
    if expr.has(sp.sin, sp.cos, sp.tan):
        candidate = sp.simplify(expanded := sp.expand_trig(expr))
        plain_simplified = candidate if expanded == expr else sp.simplify(expr)  # nothing expanded: one simplify
        return min((candidate, plain_simplified), key=sp.count_ops)
    return limits.plain_simplify(expr)


def simplified(expr: Any, deadline: Deadline, fn: Any = sp.simplify) -> Any:
    """``fn(expr)`` when ``expr`` is within the simplify limit (:func:`attempt_simplify`), else ``expr`` unchanged.

    A simplification that finished is kept (:data:`~vibcalc.analysis.limits.SIMPLIFIED`, shared with every
    :func:`~vibcalc.analysis.limits.attempt_simplify`): the stages ask for the same ones again (the trig of
    the time in the forms and in each linearization, a symmetric matrix's twin entries, the files of a
    batch), and a simplifier is a function of its expression alone."""
    key = limits.simplified_key(fn, expr)
    if key is not None and key in limits.SIMPLIFIED:
        return limits.SIMPLIFIED[key]
    value, ok = limits.attempt_simplify(deadline, expr, fn)
    return value if ok else expr


_TEST_POINT = (2.7182818, 3.1415927, 1.4142136, 1.7320508, 2.2360680, 2.6457513)


def test_values(expr: sp.Expr, values: dict | None) -> dict:
    """Numbers for the symbols of ``expr``: the problem's values, else a fixed generic positive point."""
    point = dict(values or {})
    for i, symbol in enumerate(sorted(expr.free_symbols - set(point), key=str)):
        point[symbol] = _TEST_POINT[i % len(_TEST_POINT)] * (1 + i // len(_TEST_POINT))
    return point


test_values.__test__ = False  # type: ignore[attr-defined]  # not a pytest test


def prettier_angle(value: sp.Expr, values: dict | None, deadline: Deadline) -> sp.Expr:
    """An angle found as ``-2·atan(u)`` is often ``-acos(c)`` with a simple c."""
    if not value.free_symbols or not value.has(sp.atan, sp.asin):
        return value
    cosine, ok = limits.attempt_simplify(deadline, sp.expand_trig(sp.cos(value)))
    if not ok or cosine.has(sp.sin, sp.cos, sp.tan, sp.atan):
        return value
    point = test_values(value, values)
    number = complex(sp.N(value.xreplace(point)))
    candidate = sp.acos(cosine) if number.real >= 0 else -sp.acos(cosine)
    if abs(complex(sp.N(candidate.xreplace(point))) - number) > 1e-9 * max(1.0, abs(number)):
        return value
    return candidate if sp.count_ops(candidate) < sp.count_ops(value) else value


def trig_time(expr: Any, t: sp.Symbol, deadline: Deadline) -> Any:
    """Trig functions of the time combined (sin²Ωt + cos²Ωt = 1): steady rotation leaves no t; or unchanged."""
    if hasattr(expr, "has") and expr.has(t):
        return simplified(expr, deadline, _trigsimp_expanded)
    return expr


def _trigsimp_expanded(expr: sp.Expr) -> sp.Expr:
    """``trigsimp(expand(expr))``; c·sin²Ωt + c·cos²Ωt is c, and one term trigsimp leaves as it is is itself,
    without trigsimp (:func:`~vibcalc.mechanics.tidy.pythagorean_pair`,
    :func:`~vibcalc.lang.left_as_is.left_by_trigsimp`)."""
    expanded = sp.expand(expr)
    if left_by_trigsimp(expanded):
        return expanded
    pair = pythagorean_pair(expanded)
    return pair if pair is not None else sp.trigsimp(expanded)


def tidy_ratio(k: sp.Expr, mass: sp.Expr) -> sp.Expr:
    """k/m in the shape a textbook prints: the fewer operations, as written on a tie."""
    ratio = k / mass
    if ratio.count_ops() < 60:
        cancelled = sp.cancel(ratio)
        if cancelled.count_ops() < ratio.count_ops():
            return cancelled
    return ratio


def negated(w2: sp.Expr) -> sp.Expr:
    """−ω² (the squared growth rate of an unstable mode) in its simplest form."""
    candidates = [-w2, sp.expand(-w2), sp.cancel(-w2)]
    return tidy_signs(min(candidates, key=sp.count_ops))


def _delta(x: Any, *order: Any) -> Any:
    import numpy as np

    return np.zeros_like(np.asarray(x, dtype=float))


# lambdify's modules: the derivatives of |x| and sign(x) (kinks) have no numpy printer; off the kink DiracDelta is 0
def numpy_modules() -> list:
    """lambdify's modules for numpy: the numpy module itself and the names sympy's "numpy" adds.

    The string "numpy" makes lambdify run ``from numpy import *`` (with numpy.linalg's names) on every
    call, which loads numpy.ma, numpy.testing and 160 more modules: ~90 ms of a run. The module object is
    read from its ``__dict__`` instead; the generated code and the functions it calls are the same.
    """
    import numpy

    names: dict = {name: getattr(numpy.linalg, name) for name in numpy.linalg.__all__}
    names.update({"I": 1j, "Heaviside": numpy.heaviside})  # sympy's NUMPY_DEFAULT and NUMPY_TRANSLATIONS
    return [names, numpy]


def numeric_modules() -> list:
    """lambdify's modules for the numeric paths (:func:`numpy_modules` with DiracDelta)."""
    return [{"DiracDelta": _delta}, *numpy_modules()]


def floats_for_numpy(expr: Any) -> Any:
    """``expr`` with its exact numbers past 64 bits (edge values such as 1e-9 squared) as floats:
    numpy has no sqrt of a Python int that large."""
    if hasattr(expr, "atoms"):
        huge = {r: sp.Float(r) for r in expr.atoms(sp.Rational) if max(abs(r.p), r.q) > 2**62}
        if huge:
            expr = expr.xreplace(huge)
    return expr


def lambdify_numeric(args: Any, expr: Any, modules: Any = None, **options: Any) -> Any:
    """:func:`sympy.lambdify` for every numeric path: the exact numbers past 64 bits in ``expr`` (an
    expression, a Matrix, or a list or tuple of them) made floats first, since numpy has no log, atan or
    sqrt of a Python int that large (``W = log(1e26)`` reaches lambdify as ``log(10**26)``); ``modules``
    defaults to :func:`numpy_modules`. The one place vibcalc calls lambdify (tests/test_numeric_paths.py checks).

    >>> import sympy as sp
    >>> x = sp.Symbol("x")
    >>> round(float(lambdify_numeric([x], x * sp.log(sp.Integer(10) ** 26))(1.0)), 6)
    59.867212
    """
    if isinstance(expr, list | tuple):
        expr = type(expr)(floats_for_numpy(e) for e in expr)
    else:
        expr = floats_for_numpy(expr)
    from vibcalc.analysis.lambdify_names import plain_arguments

    plain = plain_arguments(args, expr, options)
    if plain is not None:
        args, expr = plain
        options = {**options, "dummify": False}
    return sp.lambdify(args, expr, modules=numpy_modules() if modules is None else modules, **options)


def numeric_ready(expr: Any) -> Any:
    """``expr`` ready for lambdify: unevaluated derivatives of kinks (d sign(x)/dx) done, and what
    is left of them 0 — away from the kink, where every numeric search and simulation runs."""
    expr = floats_for_numpy(expr)
    if not (hasattr(expr, "has") and expr.has(sp.Derivative)):
        return expr
    expr = expr.doit()
    return expr.replace(lambda e: isinstance(e, sp.Derivative), lambda e: sp.Integer(0))


def maybe_real(value: sp.Expr, values: dict | None) -> bool:
    """False if ``value`` is certainly not real (or not real with the problem's numbers)."""
    if value.is_real is False:
        return False
    if values:
        value = value.xreplace(values)
        if value.free_symbols:  # a parameter without a value: cannot be decided here
            return True
        if value.has(sp.zoo, sp.nan, sp.oo, -sp.oo):  # -sqrt(-1/k) at k = 0: no number at all
            return False
        number = complex(sp.N(value))
        if abs(number.imag) > 1e-9 * max(1.0, abs(number.real)):
            return False
    return True


def wrap_angle(value: sp.Expr, values: dict | None) -> sp.Expr:
    """The same angle in (−π, π]: −acos(c) + 2π becomes −acos(c)."""
    number = complex(sp.N(value.xreplace(test_values(value, values)))).real
    turns = (
        math.floor((number + math.pi) / (2 * math.pi) - 1e-12)
        if number > math.pi
        else (math.ceil((number - math.pi) / (2 * math.pi)) if number <= -math.pi else 0)
    )
    return value - 2 * sp.pi * turns if turns else value


def negativity(point: dict, values: dict | None) -> int:
    """How many coordinates of ``point`` are negative (at a generic test point)."""
    count = 0
    for v in point.values():
        # the equilibria of a big system share a few closed values (0, π): each is evaluated once
        number = _closed_number(v) if not v.free_symbols else complex(sp.N(v.xreplace(test_values(v, values))))
        count += number.real < -1e-12
    return count


@lru_cache(maxsize=1024)
def _closed_number(value: sp.Expr) -> complex:
    """``complex(sp.N(value))`` of a value without symbols (what :func:`negativity` computes for it)."""
    return complex(sp.N(value))


def distance(point: dict, start: dict, values: dict | None, angles: set | frozenset = frozenset()) -> float:
    """Squared distance of an equilibrium from the starting point (unknown symbols taken as 1;
    angles compared modulo a turn, so that θ = 2π is θ = 0)."""
    total = 0.0
    for q, v in point.items():
        expr = (v - start[q]).xreplace(values or {})
        expr = expr.xreplace({s: 1 for s in expr.free_symbols})
        number = complex(sp.N(expr))
        if q in angles:
            number = complex(math.remainder(number.real, 2 * math.pi), number.imag)
        total += abs(number) ** 2
    return total


def to_numpy(matrix: sp.Matrix, values: dict | None) -> Any:
    """A numeric matrix with the values (sp.Add makes a Python number a sympy one); refuses if a symbol has none.

    >>> to_numpy(sp.Matrix([[sp.Symbol("k"), 0], [0, 1]]), {sp.Symbol("k"): 2}).tolist()
    [[2.0, 0.0], [0.0, 1.0]]
    """
    import numpy as np

    if matrix.shape[0] == 0:
        return np.zeros((0, 0))
    if (numbers := rational.rational_array(matrix)) is not None:  # numbers already: each rounded once, as below
        return numbers
    entries = {ij: e if e.is_Number or not values else sp.Add(e.xreplace(values)) for ij, e in matrix.todok().items()}
    if all(e.is_Number for e in entries.values()):
        out = np.zeros(matrix.shape)
        for (i, j), e in entries.items():
            out[i, j] = float(e.p) if e.is_Integer and abs(e.p) < 2**53 else float(e)
        return out
    numeric = matrix.xreplace(values) if values else matrix
    try:
        return np.array(numeric.evalf(), dtype=float)
    except TypeError:
        missing = sorted(str(s) for s in numeric.free_symbols)
        if not missing:  # every value is given, yet an entry is no number: δ(0) at a kink of |x|, or worse
            raise not_a_number(numeric) from None
        raise VibcalcError(
            "numbers need values for: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set",
        ) from None


_KINK = ("a kink (|x|, a cable through its end point) sits there", "move the equilibrium off the kink (a spring of "
         "|x| or a cable whose two ends meet there)", codes.NOT_SMOOTH)  # fmt: skip
_NAN = ("an entry is not a number", "check the expressions for a division by zero at the equilibrium", None)


def not_a_number(numeric: sp.Matrix) -> PhysicsError:
    """The refusal of a matrix at the equilibrium, every value given, whose entry is no number (δ(0) at a kink)."""
    what, hint, code = _KINK if numeric.has(sp.DiracDelta) else _NAN
    return PhysicsError(f"the linearized equations are not defined at the equilibrium: {what}", hint=hint, code=code)


def complex_entries(numeric: sp.Matrix) -> list[complex]:
    """The entries of a matrix of numbers as complex numbers (:func:`not_a_number` where one is none)."""
    try:
        return [complex(x) for x in numeric.evalf()]
    except TypeError:
        raise not_a_number(numeric) from None


def numeric_rank(H: sp.Matrix, values: dict | None) -> int:
    """The rank of ``H`` with the problem's numbers."""
    import numpy as np

    return int(np.linalg.matrix_rank(to_numpy(H, values)))


def symbolic_power_of_coordinate(mech: Any) -> bool:
    """Whether an energy or force raises a coordinate to a power that is a symbol (``x^n``)."""
    from vibcalc.mechanics.constraints import applied_functions

    parts = [mech.potential_energy, mech.dissipation, *mech.generalized_forces]
    parts += [term.expr for term in mech.kinetic_terms]
    for expr in parts:
        if not hasattr(expr, "atoms"):
            continue
        for power in expr.atoms(sp.Pow):
            if power.exp.free_symbols and applied_functions(power.base):
                return True
    return False


# ---- the null space of K − ω²M, as sympy's nullspace(simplify=True) gives it, in less time -------------------


def nullspace_simplified(A: sp.Matrix) -> list:
    """``A.nullspace(simplify=True)``, the same vectors, in less time.

    sympy (1.14) row-reduces with a pivot search that asks ``simplify`` and
    then ``equals(0)`` of every entry it cannot decide; ``equals`` only counts
    when it proves a zero, and it is most of the time spent on a 2-DOF mode
    shape (0.17 of 0.33 s for Ziegler's pendulum). Here an entry that is clearly
    not 0 at a generic point (exact numbers, 30 digits) skips it: it cannot be
    proved 0, so every pivot, every entry and the vectors are sympy's own. The
    row reduction below is sympy's ``_row_reduce_list`` and
    ``_find_reasonable_pivot`` with that one change.
    """
    try:
        from sympy.matrices.utilities import _dotprodsimp, _get_intermediate_simp
    except ImportError:  # another sympy: its own nullspace
        return A.nullspace(simplify=True)
    if A.rows == 0 or A.cols == 0 or not A.free_symbols or A.has(sp.Float):
        return A.nullspace(simplify=True)  # numbers go through sympy's own domain arithmetic
    isimp = _get_intermediate_simp(_dotprodsimp)
    rows, cols = A.shape
    mat = list(A)

    def row_swap(i: int, j: int) -> None:
        mat[i * cols : (i + 1) * cols], mat[j * cols : (j + 1) * cols] = (
            mat[j * cols : (j + 1) * cols],
            mat[i * cols : (i + 1) * cols],
        )

    def cross_cancel(a: Any, i: int, b: Any, j: int) -> None:
        q = (j - i) * cols
        for p in range(i * cols, (i + 1) * cols):
            mat[p] = isimp(a * mat[p] - b * mat[p + q])

    piv_row, piv_col = 0, 0
    pivot_cols = []
    while piv_col < cols and piv_row < rows:
        offset, pivot_val, newly = _reasonable_pivot(mat[piv_col::cols][piv_row:])
        for off, val in newly:
            mat[(off + piv_row) * cols + piv_col] = val
        if offset is None:
            piv_col += 1
            continue
        pivot_cols.append(piv_col)
        if offset != 0:
            row_swap(piv_row, offset + piv_row)
        for row in range(rows):
            if row == piv_row:
                continue
            val = mat[row * cols + piv_col]
            if val.is_zero:
                continue
            cross_cancel(pivot_val, row, val, piv_row)
        piv_row += 1
    for piv_i, piv_j in enumerate(pivot_cols):
        pivot_val = mat[piv_i * cols + piv_j]
        mat[piv_i * cols + piv_j] = sp.S.One
        for p in range(piv_i * cols + piv_j + 1, (piv_i + 1) * cols):
            mat[p] = isimp(mat[p] / pivot_val)
    basis = []
    for free in (c for c in range(cols) if c not in pivot_cols):
        vec = [sp.S.Zero] * cols
        vec[free] = sp.S.One
        for r, c in enumerate(pivot_cols):
            vec[c] -= mat[r * cols + free]
        basis.append(sp.Matrix(cols, 1, vec))
    return basis


def _reasonable_pivot(col: list) -> tuple:
    """sympy's ``_find_reasonable_pivot`` (is_zero, then simplify, then equals(0)), with equals skipped where a
    generic point shows the entry is not 0. Returns (offset or None, pivot value, newly determined entries)."""
    newly: list = []
    possible = []  # (sympy's partial pivoting of a column of Floats is not needed: no Floats come here)
    for i, x in enumerate(col):
        is_zero = x.is_zero
        if is_zero is False:
            return i, x, newly
        possible.append(is_zero)
    if all(possible):
        return None, None, newly
    for i, x in enumerate(col):
        if possible[i] is not None:
            continue
        simped = sp.simplify(x)
        is_zero = simped.is_zero
        if is_zero in (True, False):
            newly.append((i, simped))
        if is_zero is False:
            return i, simped, newly
        possible[i] = is_zero
    if all(possible):
        return None, None, newly
    for i, x in enumerate(col):
        if possible[i] is not None or _clearly_nonzero(x):
            continue
        if x.equals(sp.S.Zero):
            possible[i] = True
            newly.append((i, sp.S.Zero))
    if all(possible):
        return None, None, newly
    i = possible.index(None)
    return i, col[i], newly


def _clearly_nonzero(x: sp.Expr) -> bool:
    """Whether x is certainly not identically 0: far from 0 at a generic point, evaluated to 30 digits."""
    point = {s: sp.Rational(str(v)) for s, v in test_values(x, None).items()}
    try:
        value = complex(sp.N(x.xreplace(point), 30))
    except (TypeError, ValueError, ZeroDivisionError):
        return False
    return value == value and abs(value) > 1e-12


def positive_relation(expr: Any, simplify: Any, factored: bool = False) -> Any:
    """``expr > 0`` as a textbook writes it (k > m·Ω², not k − m·Ω² > 0): the factors known positive dropped;
    True or False where that decides it, None where ``simplify`` (an expression to an outcome) gave up.
    ``factored``: a product of several factors kept as one ((kx − mΩ²)(ky − mΩ²) > 0), a square as ≠ 0.

    >>> k, m, W = sp.symbols("k m Omega", positive=True)
    >>> positive_relation(m * (k - m * W**2), lambda e: (e, True))
    k > Omega**2*m
    """
    expr, ok = simplify(sp.factor(expr))
    if not ok:
        return None
    kept = [f for f in sp.Mul.make_args(expr) if not f.is_positive]
    expr = sp.Mul(*kept)
    if expr.is_positive:
        return True
    if expr.is_nonpositive:
        return False
    if expr.is_number:
        return None
    return _factored_relation(kept) if factored else _split(expr, sp.StrictGreaterThan)


def _factored_relation(factors: list) -> Any:
    """∏ fᵢ > 0 with each even power fⁿ as f ≠ 0 and one remaining factor written as p > n."""
    relations: list = []
    odd = []
    for f in factors:
        base, exponent = f.as_base_exp()
        if exponent.is_Integer and exponent % 2 == 0:
            relations.append(_split(base, sp.Unequality))
        else:
            odd.append(f)
    if len(odd) == 1:
        relations.append(_split(odd[0], sp.StrictGreaterThan))
    elif odd:
        relations.append(sp.StrictGreaterThan(sp.Mul(*odd), 0, evaluate=False))
    return relations[0] if len(relations) == 1 else sp.And(*relations, evaluate=False)


def _split(expr: Any, relation: Any) -> Any:
    """``expr`` (> or ≠) 0 as its positive terms against its negative ones: k > m·Ω², k ≠ m·Ω²."""
    terms = sp.Add.make_args(sp.expand(expr))
    positive = sp.Add(*[t for t in terms if not t.could_extract_minus_sign()])
    negative = sp.Add(*[-t for t in terms if t.could_extract_minus_sign()])
    return relation(positive, negative, evaluate=False)
