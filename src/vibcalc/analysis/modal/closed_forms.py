"""Closed forms of the modes: the roots ω² of det(K − ω²M) = 0, by factors and quadratics only (Cardano's
formulas are no textbook closed form), up to three degrees of freedom (six without parameter values), when
there is no gyroscopic coupling (and damping only with one degree of freedom); sorted by value where sympy
proves the order."""

from __future__ import annotations

import sympy as sp

from vibcalc.analysis import limits as lim
from vibcalc.analysis import support as su
from vibcalc.analysis.linear.linearize import Linearization
from vibcalc.analysis.modal.ordering import order_roots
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


@frozen_record
class ClosedForms:
    """ω² of each mode in closed form (``roots`` None when there is none) and det(K − ω²M) = 0."""

    roots: tuple | None
    characteristic: sp.Eq | None  # shown with ω² for the unknown
    diagonal: bool  # M and K diagonal: the coordinates are already modal
    polynomial_failure: str = ""  # why det(K − ω²M) could not be formed ("" if it was, or was not tried)
    no_closed_roots: bool = False  # det(K − ω²M) = 0 was formed but has no roots in closed form
    ordered: bool = True  # the roots are sorted by value (False: sympy could not prove their order)


def closed_forms(lin: Linearization, symbolic: bool, deadline: Deadline) -> ClosedForms:
    """ω² for each mode, symbolically, when the characteristic equation allows.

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
    if any(e != 0 for e in lin.gyroscopic_matrix):
        return none
    if n > 1 and any(e != 0 for e in lin.damping_matrix):
        return none
    w2 = sp.Dummy("omega2")  # ω², the unknown of det(K − ω²M) = 0
    shown = {w2: sp.Symbol("omega", positive=True) ** 2}
    if M.is_diagonal() and K.is_diagonal():
        roots = []
        for i in range(n):
            ratio = su.tidy_ratio(K[i, i], M[i, i])
            if ratio.has(sp.sin, sp.cos, sp.atan, sp.acos, sp.asin) and sp.count_ops(ratio) <= RATIO_SIMPLIFY_OPS:
                ratio = su.simplified(ratio, deadline, su.simplify_trig)
            roots.append(tidy_signs(ratio))
        product = sp.Mul(*[(K[i, i] - w2 * M[i, i]) for i in range(n)], evaluate=False)
        ordered, decided = order_roots(tuple(roots), deadline)
        return ClosedForms(ordered, sp.Eq(product.xreplace(shown), 0, evaluate=False), True, ordered=decided)
    limits = deadline.limits
    outcome = deadline.attempt_within(lim.ops(K, M), limits.roots_ops, lambda: sp.factor((K - w2 * M).det()))
    char, ok = outcome
    if not ok:
        return ClosedForms(None, None, False, polynomial_failure=outcome.reason)
    characteristic = sp.Eq(char.xreplace(shown), 0, evaluate=False)  # ω > 0 must not decide it
    # factors and quadratics only: Cardano's formulas are no textbook closed form
    roots, ok = deadline.attempt(lambda: sp.roots(sp.Poly(char, w2), cubics=False, quartics=False))
    if not ok or roots is None or sum(roots.values()) != n:
        return ClosedForms(None, characteristic, False, no_closed_roots=True)
    out = []
    # two degrees of freedom: a quadratic in ω², its discriminant kept as written (with three, the roots of
    # such a form make the later steps, ordering and shapes, far slower than sympy's simplified ones)
    for root, multiplicity in roots.items():
        out.extend([tidy_signs(su.simplified(root, deadline, su.simplify_trig))] * multiplicity)
    quadratic = _quadratic_roots(char, w2) if n == 2 else None
    if quadratic is not None and sum(map(sp.count_ops, quadratic)) < sum(map(sp.count_ops, out)):
        out = list(quadratic)  # the discriminant as the textbook writes it, where that is the shorter form
    ordered, decided = order_roots(tuple(out), deadline)
    return ClosedForms(ordered, characteristic, False, ordered=decided)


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
