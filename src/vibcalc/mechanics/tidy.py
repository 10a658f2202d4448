"""Writing an expression of q(t) the way a person would (for the working)."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import sympy as sp

from vibcalc.lang.left_as_is import plain_angle, plain_factor
from vibcalc.lang.operations import count_operations
from vibcalc.mechanics.polynomials import Atoms, NotPolynomial, difference_of_coordinates, times_motion, total, trig_of
from vibcalc.runtime.deadline import Deadline, unlimited


def tidy(expr: Any, deadline: Deadline | None = None) -> Any:
    """Group ``expr`` by its velocity and acceleration monomials (ẍ, ẋ², ẋθ̇, ...),
    each coefficient simplified on its own.

    Simplifying the small coefficients separately is what keeps a 10-link
    pendulum's equations quick. A coefficient over ``Limits.tidy_ops`` operations, and every one
    once those simplified reach ``Limits.tidy_total_ops`` for the whole expression, is left expanded.

    >>> t = sp.Symbol("t"); x = sp.Function("x")(t)
    >>> tidy(sp.sin(x)**2 * x.diff(t) + sp.cos(x)**2 * x.diff(t))
    Derivative(x(t), t)
    """
    if not isinstance(expr, sp.Expr) or expr == 0:
        return expr
    atoms = Atoms()
    try:
        polynomial = atoms.polynomial(expr)
    except NotPolynomial:
        polynomial = None
    if polynomial is not None:
        return tidy_polynomial(polynomial, atoms, deadline)
    groups = motion_groups(sp.expand(expr), lambda base: isinstance(base, sp.Derivative))
    return _tidy_groups(groups, deadline or unlimited())


def motion_groups(expanded: sp.Expr, moving: Any) -> dict:
    """The terms of an expanded sum by their monomial in the factors whose base is ``moving`` (a
    predicate): {monomial: [the rest of each term]}.

    >>> v, p, a = sp.symbols("v p a")
    >>> motion_groups(sp.expand(a * v**2 + 3 * v**2 + p * a), lambda base: base in (v, p))
    {v**2: [3, a], p: [a]}
    """
    groups: dict = {}
    for term in sp.Add.make_args(expanded):
        motion: list = []
        rest: list = []
        for factor in sp.Mul.make_args(term):
            base = factor.base if factor.is_Pow else factor
            (motion if moving(base) else rest).append(factor)
        groups.setdefault(sp.Mul(*motion), []).append(sp.Mul(*rest))
    return groups


def tidy_polynomial(polynomial: dict, atoms: Atoms, deadline: Deadline | None = None) -> Any:
    """:func:`tidy` of the expression ``atoms`` hold as ``polynomial`` (its terms are the expanded
    expression's: grouped without building it).

    >>> t = sp.Symbol("t"); x = sp.Function("x")(t); atoms = Atoms()
    >>> tidy_polynomial(atoms.polynomial(sp.sin(x)**2 * x.diff(t) + sp.cos(x)**2 * x.diff(t)), atoms)
    Derivative(x(t), t)
    """
    if not polynomial:
        return sp.Integer(0)
    motion = [isinstance(a, sp.Derivative) for a in atoms.atoms]
    groups: dict = {}
    for monomial, c in polynomial.items():
        moving = tuple((a, p) for a, p in monomial if motion[a])
        rest = tuple((a, p) for a, p in monomial if not motion[a])
        groups.setdefault(moving, []).append(atoms.term(rest, c))
    # each group's terms are of different monomials: their sum without Add's flattening (polynomials.total)
    groups = {atoms.term(m, 1): [total(rest)] for m, rest in groups.items()}
    return _tidy_groups(groups, deadline or unlimited(), canonical=True)


def _tidy_groups(groups: dict, deadline: Deadline, canonical: bool = False) -> Any:
    """Each monomial's coefficient simplified within the limits, the pieces added up (``canonical``: the
    monomials products of q̇ and q̈, the coefficients free of them, of a polynomial: each piece and their sum
    built in sympy's order without its flattening, :func:`times_motion` and :func:`total`)."""
    left = deadline.limits.tidy_total_ops
    pieces = []
    for monomial in sorted(groups, key=_motion_order):
        coefficient = sp.Add(*groups[monomial])
        if coefficient.has(sp.sin, sp.cos):
            size = _operations(coefficient)  # counted only where it decides something: a coefficient with trig
            if size <= min(deadline.limits.tidy_ops, left):
                left -= size
                simplified, ok = deadline.attempt(_simplify_trig, coefficient)
                if ok and simplified is not coefficient and _operations(simplified) <= size:
                    coefficient = simplified
        pieces.append(times_motion(coefficient, monomial) if canonical else coefficient * monomial)
    if canonical and not any(piece.is_Add or piece is sp.S.Zero for piece in pieces):
        return total(pieces)  # different monomials: no two pieces share the part beside their number
    return sp.Add(*pieces)


@lru_cache(maxsize=4096)
def _operations(coefficient: sp.Expr) -> int:
    """``coefficient.count_ops()``, remembered: the same coefficients come back as often as
    :func:`_simplify_trig`'s (a 20-link pendulum: 4,700 counts of 1,800 coefficients)."""
    return count_operations(coefficient)


@lru_cache(maxsize=4096)
def _simplify_trig(coefficient: sp.Expr) -> sp.Expr:
    """``coefficient`` with its trigonometric products combined, expanded.

    Remembered (a pure function of the coefficient): the same coefficients come back in one problem's
    equations, their derivatives, the velocity constraints' equations and the working (a rolling disc:
    83 coefficients, 22 of them different; trigsimp of each costs 10-100 ms).

    ``trigsimp`` is what costs the time of a large derivation (a 10-link pendulum's
    equations: 550 calls, 85 % of the run), mostly on coefficients it cannot improve.
    A coefficient whose terms each hold at most one sine or cosine of a different
    argument is already as a person writes it; sums of products of the kind
    sin a·sin b + cos a·cos b (what |v|² of a chain of links is made of) are combined by
    ``fu.TR10i`` alone, k sin²a + k cos²a by ``fu.TR5``; only what is left with a product, a power or two terms whose
    sum formulas meet goes through ``trigsimp``.
    """
    if _trig_linear(coefficient):
        return coefficient
    if _product_of_distinct_angles(coefficient):
        return sp.expand(coefficient)  # what trigsimp leaves it as, expanded
    from sympy.simplify.fu import TR5, TR10i

    combined = _cosine_of_difference(coefficient)
    if combined is None:
        combined = _sine_or_square(coefficient)
    if combined is None:
        combined = sp.expand(TR10i(coefficient))
    if _trig_linear(combined):
        return combined
    # k sin²a + k cos²a (a link's own |v|²): sin² = 1 − cos² leaves no square
    pythagorean = sp.expand(TR5(combined))
    if _trig_linear(pythagorean):
        return pythagorean
    return sp.expand(sp.trigsimp(coefficient))


def _cosine_of_difference(coefficient: sp.Expr) -> sp.Expr | None:
    """c·sin a·sin b + c·cos a·cos b (c free of sines and cosines, a ≠ b) as c·cos(a − b), expanded: what
    ``fu.TR10i`` makes of it, expanded, without its search over pairs of terms (a chain of links' |v|²
    has one such coefficient for each pair of links: 159 of a 20-link pendulum's T, 3 ms each); None for
    any other coefficient.

    >>> a, b, c = sp.symbols("a b c")
    >>> _cosine_of_difference(3*c*sp.sin(a)*sp.sin(b) + 3*c*sp.cos(a)*sp.cos(b))
    3*c*cos(a - b)
    """
    pair = _two_terms(coefficient)
    if pair is None:
        return None
    split = []
    for factors in pair:
        trig = [f for f in factors if isinstance(f, (sp.sin, sp.cos))]
        if len(trig) != 2 or trig[0].func is not trig[1].func:
            return None
        rest = sp.Mul(*[f for f in factors if not isinstance(f, (sp.sin, sp.cos))])
        if rest.has(sp.sin, sp.cos):
            return None
        split.append((trig[0].func, {trig[0].args[0], trig[1].args[0]}, rest))
    (f1, arguments, c), (f2, others, c2) = split
    if f1 is f2 or c != c2 or arguments != others or len(arguments) != 2:
        return None
    a, b = sorted(arguments, key=sp.default_sort_key)
    return _expanded_product(c, trig_of(sp.cos, a - b))


def _expanded_product(c: sp.Expr, trig: sp.Expr) -> sp.Expr:
    """``sp.expand(c * trig)``: ``c * trig`` itself when ``c`` is a product of a rational and powers of symbols
    and ``trig`` ±sin or ±cos of a difference of two coordinates, where expand finds nothing to do (a chain of
    links: one for each pair of links in T and in the equations); expand's otherwise.

    >>> t, k = sp.Symbol("t"), sp.Symbol("k"); a, b = sp.Function("a")(t), sp.Function("b")(t)
    >>> _expanded_product(3 * k**2, sp.cos(a - b)) == sp.expand(3 * k**2 * sp.cos(a - b))
    True
    """
    function = -trig if trig.could_extract_minus_sign() else trig
    plain = all(
        f.is_Rational or f.is_Symbol or (f.is_Pow and f.base.is_Symbol and f.exp.is_Integer and f.exp > 0)
        for f in sp.Mul.make_args(c)
    )
    if plain and isinstance(function, (sp.sin, sp.cos)) and difference_of_coordinates(function.args[0]):
        return c * trig
    return sp.expand(c * trig)


def _two_terms(coefficient: sp.Expr) -> list | None:
    """The factors of each of a coefficient's two terms; None when it has another number of terms."""
    terms = sp.Add.make_args(coefficient)
    return [sp.Mul.make_args(term) for term in terms] if len(terms) == 2 else None


def _sine_or_square(coefficient: sp.Expr) -> sp.Expr | None:
    """c·sin a·cos b ∓ c·cos a·sin b as c·sin(a ∓ b), and c·sin²a + c·cos²a as c (c free of sines and
    cosines, a ≠ b), expanded: what ``fu.TR10i`` (then ``fu.TR5`` for the squares) makes of them, without
    TR10i's search over pairs of terms (a chain of links' Lagrange equations: one of each for each pair of
    links and each link); None for any other coefficient.

    >>> a, b, c = sp.symbols("a b c")
    >>> _sine_or_square(3*c*sp.sin(a)*sp.cos(b) - 3*c*sp.cos(a)*sp.sin(b))
    3*c*sin(a - b)
    >>> _sine_or_square(c*sp.sin(a)**2 + c*sp.cos(a)**2)
    c
    """
    pair = _two_terms(coefficient)
    if pair is None:
        return None
    split = []
    for factors in pair:
        trig = [f for f in factors if f.has(sp.sin, sp.cos)]
        rest = sp.Mul(*[f for f in factors if not f.has(sp.sin, sp.cos)])
        if len(trig) == 1 and trig[0].is_Pow and trig[0].exp == 2 and isinstance(trig[0].base, (sp.sin, sp.cos)):
            split.append(("square", trig[0].base.func, trig[0].base.args[0], rest))
        elif len(trig) == 2 and all(isinstance(f, (sp.sin, sp.cos)) for f in trig) and trig[0].func is not trig[1].func:
            sine, cosine = trig if isinstance(trig[0], sp.sin) else trig[::-1]
            split.append(("product", sine.args[0], cosine.args[0], rest))
        else:
            return None
    (kind, x1, y1, c1), (kind2, x2, y2, c2) = split
    if kind != kind2 or y1.has(sp.sin, sp.cos) or y2.has(sp.sin, sp.cos):
        return None
    if kind == "square":
        return sp.expand(c1) if x1 is not x2 and y1 == y2 and c1 == c2 else None
    if x1 == y1 or x1 != y2 or y1 != x2 or x1.has(sp.sin, sp.cos):
        return None
    if c1 == c2:
        return sp.expand(c1 * sp.sin(x1 + y1))
    if c1 == -c2:
        return _expanded_product(c1, trig_of(sp.sin, x1 - y1))
    return None


def _product_of_distinct_angles(coefficient: sp.Expr) -> bool:
    """Whether ``coefficient`` is one term c·f₁(a₁)·f₂(a₂)··· (each fᵢ a sine or cosine to the first power, the
    aᵢ different coordinates or symbols, c of symbols, numbers and coordinates' rates only): no sum or
    product formula applies and ``trigsimp`` returns it as it is, at 15-35 ms a call (a rolling disc's
    m·r·sin ψ·cos θ, the coefficients of its rolling rows' equations).

    >>> x, y, m = sp.symbols("x y m")
    >>> _product_of_distinct_angles(m * sp.sin(x) * sp.cos(y)), _product_of_distinct_angles(sp.sin(x) * sp.cos(x))
    (True, False)
    """
    from sympy.core.function import AppliedUndef

    if coefficient.is_Add:
        return False
    angles = []
    for factor in sp.Mul.make_args(coefficient):
        if isinstance(factor, (sp.sin, sp.cos)):
            angles.append(factor.args[0])
        elif factor.atoms(sp.Function) - factor.atoms(AppliedUndef):
            return False  # another function (sympy's own tan, exp, ...) is trigsimp's to judge
    return all(isinstance(angle, (sp.Symbol, AppliedUndef)) for angle in angles) and len(set(angles)) == len(angles) > 1


def _trig_linear(expr: sp.Expr) -> bool:
    """Each term holds at most one sin/cos (to the first power), and no two of them could be
    combined by a sum formula (cos(a+b) + cos(a−b) = 2 cos a cos b: arguments that differ
    by the sign of one part)."""
    arguments = []
    for term in sp.Add.make_args(expr):
        trig = [f for f in sp.Mul.make_args(term) if f.has(sp.sin, sp.cos)]
        if not trig:
            continue
        if len(trig) > 1 or not isinstance(trig[0], (sp.sin, sp.cos)) or trig[0].args[0].has(sp.sin, sp.cos):
            return False
        arguments.append(trig[0].args[0])
    for i, first in enumerate(arguments):
        parts = set(sp.Add.make_args(first))
        for second in arguments[i + 1 :]:
            others = set(sp.Add.make_args(second))
            if first != second and parts - others and len(parts ^ others) <= 4 and _signed_alike(parts, others):
                return False
    return True


def _signed_alike(parts: set, others: set) -> bool:
    """Whether two sums' parts are the same up to the sign of some of them (a + b and a − b)."""
    return {sp.Abs(p) if p.is_number else p.as_coeff_Mul()[1] for p in parts} == {
        sp.Abs(p) if p.is_number else p.as_coeff_Mul()[1] for p in others
    }


@lru_cache(maxsize=4096)
def _motion_order(monomial: sp.Expr) -> tuple:
    """Accelerations first, then velocities, then the rest (as a person writes).

    Remembered (a pure function of the monomial): the same few monomials (q̈ᵢ, q̇ᵢq̇ⱼ) are sorted in every
    tidied expression (a 20-link pendulum: 2,970 keys of 232 monomials)."""
    orders = [d.derivative_count for d in monomial.atoms(sp.Derivative)]
    return (-max(orders, default=0), sp.default_sort_key(monomial))


def pythagorean_pair(expanded: sp.Expr) -> sp.Expr | None:
    """c for c·sin²a + c·cos²a, two terms, c a product of a rational and powers of symbols, a a symbol, a
    coordinate or a rational times a product of them: what ``trigsimp`` returns for it, at 40 ms a call (a
    rotating frame's m sin²Ωt + m cos²Ωt); None for anything else.

    >>> W, t, c = sp.symbols("Omega t c")
    >>> pythagorean_pair(-W*c*sp.sin(W*t)**2 - W*c*sp.cos(W*t)**2), pythagorean_pair(sp.sin(t)**2 + sp.cos(W*t)**2)
    (-Omega*c, None)
    """
    pair = _two_terms(expanded)
    if pair is None:
        return None
    split = []
    for factors in pair:
        squares = [f for f in factors if f.is_Pow and f.exp == 2 and isinstance(f.base, (sp.sin, sp.cos))]
        rest = [f for f in factors if f not in squares]
        if len(squares) != 1 or not all(plain_factor(f) for f in rest):
            return None
        split.append((squares[0].base, sp.Mul(*rest)))
    (first, c), (second, c2) = split
    angle = first.args[0]
    if first.func is second.func or angle != second.args[0] or c != c2 or not plain_angle(angle):
        return None
    return c
