"""Closed forms of the modes: the roots ω² of det(K − ω²M) = 0, by factors and quadratics only (Cardano's
formulas are no textbook closed form), up to three degrees of freedom (six without parameter values), when
there is no gyroscopic coupling (and damping only with one degree of freedom); sorted by value where sympy
proves the order.

A gyroscopic system (a sleeping top, a rolling disc, an oscillator in a turning frame) has them too when
det(s²M + s(C + G) + K) holds only even powers of s: with s = iω it is a polynomial in ω², solved the same
way, and its roots are frequencies only where they are real, positive and distinct — the condition
(:attr:`ClosedForms.condition`) is stated, since M, G, K no longer make the roots real by themselves."""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.linear.linearize import Linearization
from vibcalc.analysis.modal.ordering import order_roots
from vibcalc.analysis.rational import is_rational_function
from vibcalc.analysis.tidy import tidy_signs
from vibcalc.numeric.freq import SYMBOLIC_DOF_LIMIT as SYMBOLIC_DOF_LIMIT  # read by the numeric route too
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline

# without values there are no numbers to fall back on: det(K − ω²M) is formed (and factored) up to this many
CHARACTERISTIC_DOF_LIMIT = 6
# a diagonal system's k/m of more operations is kept as written (a rule on the expression alone): at this size
# the trig simplification took seconds to find nothing shorter (a heavy top's V_R''/I1 at θ = 1/2, its sin(1/2)
# and a square root, already simplified as Routh's K: 6 s); every bundled problem's (at c35f9f2) is at most 90
RATIO_SIMPLIFY_OPS = 100
GYROSCOPIC_DOF_LIMIT = 3  # det(s²M + s(C + G) + K) is formed up to this many DOF (as derive's working does)


@frozen_record
class ClosedForms:
    """ω² of each mode in closed form (``roots`` None when there is none) and det(K − ω²M) = 0."""

    roots: tuple | None
    characteristic: sp.Eq | None  # shown with ω² for the unknown
    diagonal: bool  # M and K diagonal: the coordinates are already modal
    polynomial_failure: str = ""  # why det(K − ω²M) could not be formed ("" if it was, or was not tried)
    no_closed_roots: bool = False  # det(K − ω²M) = 0 was formed but has no roots in closed form
    ordered: bool = True  # the roots are sorted by value (False: sympy could not prove their order)
    # from det(s²M + s(C + G) + K) = 0 with s = iω (gyroscopic): the roots are frequencies only under ``condition``
    gyroscopic: bool = False
    # when every root ω² is real, nonnegative and (but for ω² = 0) simple: an And of relations, True when
    # sympy proves it, False when it proves it fails, None when it is not known (or not gyroscopic)
    condition: Any = None


def closed_forms(lin: Linearization, symbolic: bool, deadline: Deadline, roots: bool = True) -> ClosedForms:
    """ω² for each mode, symbolically, when the characteristic equation allows.

    ``roots`` False: det(K − ω²M) = 0 and whether it has closed-form roots (``no_closed_roots``,
    ``polynomial_failure``), but not the roots themselves (``roots`` None): what the modes' numbers and
    their notes need (``freq -q`` of a problem in numbers), without the roots' simplification and order.

    >>> M, K = sp.Matrix([[sp.Symbol("m")]]), sp.Matrix([[sp.Symbol("k")]])
    >>> z = sp.zeros(1, 1)
    >>> closed_forms(Linearization(("x",), M, z, z, K, K, z, None, False), True, Deadline()).roots
    (k/m,)
    """
    M, K = lin.mass_matrix, lin.stiffness_matrix
    n = M.shape[0]
    none = ClosedForms(None, None, False)
    if n == 0 or n > CHARACTERISTIC_DOF_LIMIT or not symbolic:
        return none
    # det(K − ω²M) gives the natural frequencies exactly only without
    # gyroscopic coupling, and with damping only for one degree of freedom
    if any(e != 0 for e in lin.gyroscopic_matrix) or (n > 1 and any(e != 0 for e in lin.damping_matrix)):
        return even_closed_forms(lin, deadline, roots) if n <= GYROSCOPIC_DOF_LIMIT else none
    w2 = sp.Dummy("omega2")  # ω², the unknown of det(K − ω²M) = 0
    shown = {w2: sp.Symbol("omega", positive=True) ** 2}
    if M.is_diagonal() and K.is_diagonal():
        product = sp.Mul(*[(K[i, i] - w2 * M[i, i]) for i in range(n)], evaluate=False)
        diagonal = sp.Eq(product.xreplace(shown), 0, evaluate=False)
        if not roots:
            return ClosedForms(None, diagonal, True)
        found = []
        for i in range(n):
            ratio = su.tidy_ratio(K[i, i], M[i, i])
            if ratio.has(sp.sin, sp.cos, sp.atan, sp.acos, sp.asin) and sp.count_ops(ratio) <= RATIO_SIMPLIFY_OPS:
                ratio = su.simplified(ratio, deadline, su.simplify_trig)
            found.append(tidy_signs(ratio))
        ordered, decided = order_roots(tuple(found), deadline)
        return ClosedForms(ordered, diagonal, True, ordered=decided)
    limits = deadline.limits
    outcome = deadline.attempt_within(lim.ops(K, M), limits.roots_ops, lambda: sp.factor((K - w2 * M).det()))
    char, ok = outcome
    if not ok:
        return ClosedForms(None, None, False, polynomial_failure=outcome.reason)
    characteristic = sp.Eq(char.xreplace(shown), 0, evaluate=False)  # ω > 0 must not decide it
    # factors and quadratics only: Cardano's formulas are no textbook closed form
    solved, ok = deadline.attempt(closed_roots, char, w2, roots)
    if not ok or solved is None or sum(solved.values()) != n:
        return ClosedForms(None, characteristic, False, no_closed_roots=True)
    if not roots:
        return ClosedForms(None, characteristic, False)
    out = []
    # two degrees of freedom: a quadratic in ω², its discriminant kept as written (with three, the roots of
    # such a form make the later steps, ordering and shapes, far slower than sympy's simplified ones)
    for root, multiplicity in solved.items():
        out.extend([tidy_signs(su.simplified(root, deadline, su.simplify_trig))] * multiplicity)
    quadratic = _quadratic_roots(char, w2) if n == 2 else None
    if quadratic is not None and sum(map(sp.count_ops, quadratic)) < sum(map(sp.count_ops, out)):
        out = list(quadratic)  # the discriminant as the textbook writes it, where that is the shorter form
    ordered, decided = order_roots(tuple(out), deadline)
    return ClosedForms(ordered, characteristic, False, ordered=decided)


def closed_roots(char: sp.Expr, w2: sp.Symbol, roots: bool = True) -> dict:
    """``sympy.roots`` of ``char`` in ``w2`` by factors and quadratics only (no Cardano): {root: multiplicity}.

    ``roots`` False asks only how many roots that finds (the count is all :func:`closed_forms` reads then): a
    polynomial of degree d ≤ 2 has all d, by the linear and the quadratic formula, so the answer is {w2: d},
    the roots left unformed (the quadratic formula's square root and its simplification: ~0.1 s of a heavy
    top's ``freq -q``), and so has a product of such factors (:func:`factors_of_degree_two`: a cubic
    det(K − ω²M) = 0 that factors, ~0.1 s of a double pendulum on a cart); else sympy's roots as with
    ``roots`` True.

    >>> w2, k, m = sp.symbols("w2 k m")
    >>> closed_roots(m * w2 - k, w2), closed_roots(m * w2**2 - k * w2, w2, roots=False)
    ({k/m: 1}, {w2: 2})
    """
    polynomial = sp.Poly(char, w2)
    if not roots and (polynomial.degree() <= 2 or factors_of_degree_two(char, w2)):
        return {w2: polynomial.degree()} if polynomial.degree() > 0 else {}
    return sp.roots(polynomial, cubics=False, quartics=False)


def factors_of_degree_two(char: sp.Expr, w2: sp.Symbol) -> bool:
    """Whether ``char``, a rational function of symbols written as a product (det(K − ω²M) factored), has
    no factor of degree above 2 in ``w2``: then ``sympy.roots`` (factors and quadratics only) finds every root.

    Each irreducible factor sympy's roots finds over Q(symbols)[w2] divides one of these (unique
    factorization), so it is of degree ≤ 2 too and solved by the linear or quadratic formula. Only symbols
    and rationals with integer powers (no √2, no cos(1/2): a ring where t² = 2 is not a free generator's);
    a factor of degree 3 or more: sympy's roots decide (a decomposition, Cardano over EX).

    >>> w2, k, m = sp.symbols("w2 k m")
    >>> factors_of_degree_two(w2 * (m * w2 - k) * (m**2 * w2**2 - 3 * k * m * w2 + k**2), w2)
    True
    """
    if not is_rational_function(char):
        return False
    for factor in sp.Mul.make_args(char):
        base, exp = factor.as_base_exp()
        if not base.has(w2):
            continue
        if not (exp.is_Integer and exp > 0 and sp.Poly(base, w2).degree() <= 2):
            return False
    return True


def _collected(expr: sp.Expr) -> sp.Expr:
    """A sum with a common symbol taken out where that is shorter: M·g + g·m + k·l is (M + m)·g + k·l."""
    expr = sp.expand(expr)
    if not isinstance(expr, sp.Add):
        return sp.factor(expr)
    candidates = [expr, sp.factor(expr)] + [sp.collect(expr, x) for x in sorted(expr.free_symbols, key=str)]
    return min(candidates, key=lambda e: (sp.count_ops(e), sp.default_sort_key(e)))


def _quadratic_roots(char: sp.Expr, w2: sp.Symbol) -> list | None:
    """The roots of det(K − ω²M) when it is one irreducible quadratic aω⁴ + bω² + c times factors of
    degree 1 (a rigid-body ω² = 0) or free of ω²: the quadratic's by the formula (−b ± √(b² − 4ac))/(2a),
    with b collected and the discriminant kept as b² − 4ac (a textbook's ((M + m)g + kl)² − 4Mgkl, never
    its expansion), the others as they are. None otherwise (sympy's roots are used then)."""
    _, factors = sp.factor_list(char, w2)
    degrees = [(f, sp.Poly(f, w2).degree(), k) for f, k in factors if f.has(w2)]
    quadratics = [(f, k) for f, d, k in degrees if d == 2]
    if len(quadratics) != 1 or quadratics[0][1] != 1 or any(d > 2 for _, d, _ in degrees):
        return None
    out = []
    for f, degree, multiplicity in degrees:
        if degree == 1:
            b, c = sp.Poly(f, w2).all_coeffs()
            out += [sp.cancel(-c / b)] * multiplicity
    a, b, c = sp.Poly(quadratics[0][0], w2).all_coeffs()
    minus_b = _collected(-b)
    discriminant = minus_b**2 - 4 * sp.factor(a * c)
    if sp.expand(discriminant - (b**2 - 4 * a * c)) != 0:
        return None
    two_a = 2 * sp.factor(a)
    return out + [(minus_b - sp.sqrt(discriminant)) / two_a, (minus_b + sp.sqrt(discriminant)) / two_a]


def even_closed_forms(lin: Linearization, deadline: Deadline, roots: bool = True) -> ClosedForms:
    """ω² of each mode of M q̈ + (C + G) q̇ + K q = 0 when det(s²M + s(C + G) + K) has only even powers of s
    (a gyroscopic system, or velocity constraints' C that acts like G): with s = iω it is a polynomial in ω²,
    whose roots are found by factors and quadratics only, with the condition for them to be frequencies
    (``roots`` False: as :func:`closed_forms`, the equation and whether they exist, not them).

    >>> I1, I3, w, m, g, l = sp.symbols("I1 I3 w3 m g l", positive=True)
    >>> M, G, K = sp.diag(I1, I1), sp.Matrix([[0, I3 * w], [-I3 * w, 0]]), sp.diag(-m * g * l, -m * g * l)
    >>> z = sp.zeros(2)
    >>> even_closed_forms(Linearization(("a", "b"), M, z, G, K, K, z, None, False), Deadline()).condition
    I3**2*w3**2 > 4*I1*g*l*m
    """
    M, C, G, K = lin.mass_matrix, lin.damping_matrix, lin.gyroscopic_matrix, lin.stiffness_matrix
    none = ClosedForms(None, None, False, gyroscopic=True)
    s, w2 = sp.Dummy("s"), sp.Dummy("omega2")
    matrix = s**2 * M + s * (C + G) + K
    outcome = deadline.attempt_within(lim.ops(M, C, G, K), deadline.limits.roots_ops, lambda: sp.expand(matrix.det()))
    determinant, ok = outcome
    if not ok:
        return ClosedForms(None, None, False, polynomial_failure=outcome.reason, gyroscopic=True)
    terms = sp.Poly(determinant, s).terms()
    if any(degree % 2 for (degree,), _ in terms):  # odd powers of s: damping, no real frequencies
        return none
    # s² = −ω²: sᵈ = (−ω²)^(d/2)
    char = sp.factor(sp.Add(*[coefficient * (-w2) ** (degree // 2) for (degree,), coefficient in terms]))
    shown = {w2: sp.Symbol("omega", positive=True) ** 2}
    characteristic = sp.Eq(char.xreplace(shown), 0, evaluate=False)
    n = M.shape[0]
    solved, ok = deadline.attempt(closed_roots, char, w2, roots)
    if not ok or solved is None or sum(solved.values()) != n:
        return ClosedForms(None, characteristic, False, no_closed_roots=True, gyroscopic=True)
    if not roots:
        return ClosedForms(None, characteristic, False, gyroscopic=True)
    out = []
    for root, multiplicity in solved.items():
        out.extend([tidy_signs(su.simplified(root, deadline, su.simplify_trig))] * multiplicity)
    quadratic = _quadratic_roots(char, w2)
    if quadratic is not None and sum(map(sp.count_ops, quadratic)) < sum(map(sp.count_ops, out)):
        out = list(quadratic)
    ordered, decided = order_roots(tuple(out), deadline)
    condition = frequency_condition(char, w2, deadline)
    return ClosedForms(ordered, characteristic, False, ordered=decided, gyroscopic=True, condition=condition)


def frequency_condition(char: sp.Expr, w2: sp.Symbol, deadline: Deadline) -> Any:
    """When every root ω² of ``char`` (a polynomial in ω²) is real, nonnegative and, but for ω² = 0, simple —
    every motion a bounded oscillation or a free drift: each factor bω² + c has −c/b ≥ 0, each aω⁴ + bω² + c
    has b² − 4ac > 0, −b/a > 0 and c/a > 0 (two distinct positive roots). An And of relations; True / False
    where sympy decides it; None where it cannot (a factor of higher degree, a repeated nonzero root).

    >>> k, m, W = sp.symbols("k m Omega", positive=True)
    >>> w2 = sp.Symbol("w2")
    >>> frequency_condition((m * w2 - k + m * W**2) * w2, w2, Deadline())
    k > Omega**2*m
    """
    _, factors = sp.factor_list(char, w2)
    positive = []  # expressions that must be > 0
    for factor, multiplicity in factors:
        if not factor.has(w2):
            continue
        coefficients = sp.Poly(factor, w2).all_coeffs()
        if len(coefficients) == 2 and coefficients[1] == 0:
            continue  # ω² = 0: a free drift (rigid-body), of any multiplicity
        if multiplicity > 1 or len(coefficients) > 3:
            return None  # a repeated frequency of a gyroscopic system may grow (a Jordan block): not decided here
        if len(coefficients) == 2:
            b, c = coefficients
            positive.append(-b * c)
        else:
            a, b, c = coefficients
            positive += [b**2 - 4 * a * c, -a * b, a * c]
    relations: list = []
    for expr in positive:
        relation = su.positive_relation(expr, lambda e: lim.attempt_simplify(deadline, e), factored=True)
        if relation is None:
            return None
        if relation is False:
            return False
        if relation is not True:
            relations += [r for r in sp.And.make_args(relation) if r not in relations]
    relations = [r for r in relations if not any(_implies(other, r) for other in relations if other is not r)]
    if not relations:
        return True
    return relations[0] if len(relations) == 1 else sp.And(*relations, evaluate=False)


def gyroscopic_omega(w2: Any) -> Any:
    """ω = √(ω²) of a gyroscopic root, denested where ω² = A + B√D with A² − B²D a perfect square r²:
    √(A ± √C) = √((A + r)/2) ± √((A − r)/2). That holds wherever both roots A ± √C are real and positive (then
    A > √C ≥ 0, so A > r ≥ 0), the condition under which they are frequencies at all; elsewhere the
    frequencies are not real and ω means nothing. The sleeping top's ω = (I₃ω₃ ∓ √(I₃²ω₃² − 4I₁mgl))/(2I₁).

    >>> k, m = sp.symbols("k m", positive=True)
    >>> gyroscopic_omega(k**2 * (3 - 2 * sp.sqrt(2)) / m**2)
    -k/m + sqrt(2)*k/m
    """
    plain = sp.sqrt(w2, evaluate=False)
    expanded = sp.expand(w2)
    radicals = [p for p in expanded.atoms(sp.Pow) if p.exp == sp.S.Half]
    for radical in sorted(radicals, key=sp.default_sort_key):
        B = expanded.coeff(radical)
        A = sp.expand(expanded - B * radical)
        if A.has(radical) or B.has(radical) or B == 0:
            continue
        sign = 1 if B.is_positive else -1 if B.is_negative else 0
        r = sp.sqrt(sp.factor(A**2 - B**2 * radical.base))
        if sign == 0 or r.has(sp.Abs) or any(p.exp.is_Rational and not p.exp.is_Integer for p in r.atoms(sp.Pow)):
            continue
        first, second = sp.sqrt(sp.factor((A + r) / 2)), sp.sqrt(sp.factor((A - r) / 2))
        omega = first + sign * second
        if sp.count_ops(omega) < sp.count_ops(plain):
            return omega
    return plain


def _implies(stronger: Any, weaker: Any) -> bool:
    """p > a implies p > b when a ≥ b is provable (the sleeping top's I₃²ω₃² > 4I₁mgl gives > 2I₁mgl)."""
    if not (isinstance(stronger, sp.StrictGreaterThan) and isinstance(weaker, sp.StrictGreaterThan)):
        return False
    if stronger.lhs != weaker.lhs or stronger.rhs == weaker.rhs:
        return False
    return bool(sp.factor(stronger.rhs - weaker.rhs).is_nonnegative)
