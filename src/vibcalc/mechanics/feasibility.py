"""Constraints that no real configuration satisfies, refused at their line where that is provable.

Two proofs, both exact: one constraint g = 0 whose g is a sum of squares plus a positive number (or the
negative of one) — completed squares of a quadratic, or even powers with coefficients of one sign — and
several polynomial constraints whose Gröbner basis holds a polynomial of the parameters alone that the
parameters' signs keep from 0 (``1`` when they contradict outright). Anything else is left to the
equilibrium search, which names the constraints when it finds nothing.

>>> import sympy as sp
>>> x, y = sp.symbols("x y", real=True)
>>> never_zero(x**2 + y**2 + 1, [x, y])
True
"""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import VibcalcError
from vibcalc.runtime.deadline import Deadline


def _sign(expr: sp.Expr) -> int:
    """+1 or −1 when the parameters' assumptions prove ``expr`` of that sign, 0 when it is 0, else 2."""
    expr = sp.factor(sp.cancel(expr)) if expr.free_symbols else expr
    if expr == 0:
        return 0
    if expr.is_positive:
        return 1
    if expr.is_negative:
        return -1
    return 2


def _completed_squares(g: sp.Expr, coordinates: list) -> int | None:
    """The sign (+1, −1) a quadratic g keeps for every real value of ``coordinates``, proved by completing the
    squares (g = Σ dₖ(zₖ + …)² + r with every dₖ and r of one sign); None where that does not prove it."""
    poly = sp.Poly(g, *coordinates)
    if poly.total_degree() > 2:
        return None
    n = len(coordinates)
    matrix = sp.zeros(n + 1, n + 1)  # g = [z, 1]ᵀ M [z, 1]
    for monomial, c in poly.terms():
        places = [i for i, p in enumerate(monomial) for _ in range(p)] + [n, n]
        i, j = places[0], places[1]
        if i == j:
            matrix[i, i] += c
        else:
            matrix[i, j] += c / 2
            matrix[j, i] += c / 2
    signs = set()
    for k in range(n):
        pivot = matrix[k, k]
        s = _sign(pivot)
        if s == 0:
            if any(_sign(matrix[k, j]) != 0 for j in range(k + 1, n + 1)):
                return None  # g is linear along this direction: it takes every value
            continue
        if s == 2:
            return None
        signs.add(s)
        for i in range(k + 1, n + 1):
            for j in range(k + 1, n + 1):
                matrix[i, j] = matrix[i, j] - matrix[i, k] * matrix[k, j] / pivot
    rest = _sign(matrix[n, n])
    if rest not in (1, -1) or signs - {rest}:
        return None
    return rest


def _even_powers(g: sp.Expr, coordinates: list) -> int | None:
    """The sign g keeps when every term is an even power of the coordinates with a coefficient of one sign
    and the constant term is nonzero; else None."""
    poly = sp.Poly(g, *coordinates)
    signs = set()
    constant = None
    for monomial, c in poly.terms():
        if any(p % 2 for p in monomial):
            return None
        s = _sign(c)
        if s not in (1, -1):
            return None
        signs.add(s)
        if not any(monomial):
            constant = s
    return constant if constant is not None and len(signs) == 1 else None


def never_zero(g: sp.Expr, coordinates: list) -> bool:
    """Whether the polynomial ``g`` is provably nonzero for every real value of ``coordinates``."""
    present = [q for q in coordinates if g.has(q)]
    if not present or not g.is_polynomial(*present):
        return False
    return _completed_squares(g, present) is not None or _even_powers(g, present) is not None


def _written(expr: sp.Expr) -> str:
    return sp.sstr(expr).replace("**", "^")


def undecided(implicit) -> str:
    """What a failed equilibrium search adds about the constraints kept with multipliers (``implicit``:
    (g, Constraint)): their lines, which may have no real solution that vibcalc could not prove; "" if none.

    >>> undecided([])
    ''
    """
    if not implicit:
        return ""
    constraints = [c for _, c in implicit]
    which = f"the constraint{'' if len(constraints) == 1 else 's'} on {lines_of(constraints)}"
    return f"; or check {which}: vibcalc could not decide whether they have a real solution"


def lines_of(constraints) -> str:
    """Where the constraints stand: "line 7", "lines 7 and 8"."""
    numbers = [str(c.span.line) for c in constraints]
    if len(numbers) == 1:
        return f"line {numbers[0]}"
    return "lines " + ", ".join(numbers[:-1]) + " and " + numbers[-1]


def refuse_unsatisfiable(problem: m.Problem, implicit: list, deadline: Deadline) -> None:
    """Raise at its line a constraint (or the last of several) that no real configuration satisfies, where
    :func:`never_zero` or a Gröbner basis proves it; ``implicit``: (g, Constraint) with g in q(t)."""
    if not implicit:
        return
    from sympy.core.function import AppliedUndef

    functions = sorted(set().union(*(g.atoms(AppliedUndef) for g, _ in implicit)), key=str)
    names = {f: sp.Symbol(f.func.__name__, real=True) for f in functions}
    coordinates = list(names.values())
    plain = [(sp.expand(g.xreplace(problem.values).xreplace(names)), c) for g, c in implicit]
    for g, constraint in plain:
        if never_zero(g, coordinates):
            raise VibcalcError(
                "this constraint has no real solution: no configuration satisfies it",
                constraint.span,
                hint=f"with the constraints above it substituted it says {_written(g)} = 0, a sum of squares "
                "and a number of one sign, never 0 for real coordinates; check the signs (a circle is "
                "x^2 + y^2 = R^2)",
                source=problem.source,
            )
    if len(plain) < 2 or not all(g.is_polynomial(*coordinates) for g, _ in plain):
        return
    parameters = sorted(set().union(*(g.free_symbols for g, _ in plain)) - set(coordinates), key=str)
    size = sum(sp.count_ops(g) for g, _ in plain)
    outcome = deadline.attempt_within(
        size, deadline.limits.solve_ops, sp.groebner, [g for g, _ in plain], *coordinates, *parameters, order="lex"
    )
    if not outcome.ok:
        return
    for p in outcome.value.exprs:
        if not p.free_symbols & set(coordinates) and _sign(p) in (1, -1):
            constraints = [c for _, c in plain]
            raise VibcalcError(
                f"the constraints on {lines_of(constraints)} have no real solution together",
                constraints[-1].span,
                hint=f"together they imply {_written(p)} = 0, which cannot hold"
                + (" for positive parameters" if p.free_symbols else "")
                + "; correct or remove one",
                source=problem.source,
            )
