"""Expressions as polynomials in the atoms ``expand`` leaves alone: sparse, rational coefficients.

A Lagrangian of masses and springs is a polynomial in its parameters, q(t), q̇(t) and the sines and
cosines of its angles; so are its derivatives. Held as a dictionary {monomial: coefficient} (a monomial a
sorted tuple of (atom number, power)), its products, sums and derivatives cost no sympy objects and no
assumption queries, and its expanded terms come out as ``sp.expand`` gives them (a polynomial's expanded
form is one). What is not such a polynomial (a square root, a quotient, a float) raises
:class:`NotPolynomial` and is left to sympy.

>>> import sympy as sp
>>> x, y = sp.symbols("x y")
>>> atoms = Atoms()
>>> atoms.expression(atoms.polynomial((x + y) ** 2 - x * (x + 2 * y)))
y**2
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from typing import Any

import sympy as sp
from sympy.core.function import AppliedUndef

Monomial = tuple  # ((atom number, power), ...) sorted by atom number
Polynomial = dict  # {Monomial: int | Fraction}, no zero coefficients


class NotPolynomial(Exception):
    """An expression that is not a polynomial with rational coefficients in atoms ``expand`` leaves alone."""


def add(*polynomials: Polynomial) -> Polynomial:
    """The sum of ``polynomials``."""
    out: Polynomial = {}
    for p in polynomials:
        for monomial, c in p.items():
            total = out.get(monomial, 0) + c
            if total:
                out[monomial] = total
            else:
                out.pop(monomial, None)
    return out


def _monomial_product(a: Monomial, b: Monomial) -> Monomial:
    if not a:
        return b
    if not b:
        return a
    powers = dict(a)
    for atom, power in b:
        powers[atom] = powers.get(atom, 0) + power
    return tuple(sorted(powers.items()))


def multiply(p: Polynomial, q: Polynomial) -> Polynomial:
    """The product of two polynomials."""
    out: Polynomial = {}
    for a, ca in p.items():
        for b, cb in q.items():
            monomial = _monomial_product(a, b)
            total = out.get(monomial, 0) + ca * cb
            if total:
                out[monomial] = total
            else:
                out.pop(monomial, None)
    return out


def scale(p: Polynomial, factor: Any) -> Polynomial:
    """``factor`` (a rational) times ``p``."""
    return {m: c * factor for m, c in p.items()} if factor else {}


ONE: Polynomial = {(): 1}


class Atoms:
    """The atoms of a family of polynomials, numbered in the order they are met, and each atom's
    derivatives (by a generalized coordinate q(t), its rate q̇(t), and time) as polynomials.

    ``coordinates`` are the q(t) a derivative is taken by, ``t`` the time; a function of t that is
    not a coordinate, a derivative of higher order than q̈ or a sine of a rate make a derivative
    :class:`NotPolynomial`.
    """

    def __init__(self, coordinates: tuple = (), t: Any = None) -> None:
        self.atoms: list = []
        self.number: dict = {}
        self.coordinates = tuple(coordinates)
        self._coordinates = frozenset(self.coordinates)  # ``in`` by hash: a tuple's compares each one's class
        self.t = t
        self._partials: dict = {}
        self._rates: dict = {}
        self._arguments: dict = {}

    def atom(self, expr: Any) -> int:
        """The number of an atom (numbered when first met)."""
        number = self.number.get(expr)
        if number is None:
            if not _left_by_expand(expr):
                raise NotPolynomial(expr)
            number = self.number[expr] = len(self.atoms)
            self.atoms.append(expr)
        return number

    def polynomial(self, expr: Any) -> Polynomial:
        """``expr`` as a polynomial in atoms."""
        if expr in self.number:
            return {((self.number[expr], 1),): 1}
        if expr.is_Add:
            return add(*[self.polynomial(arg) for arg in expr.args])
        if expr.is_Mul:
            out = ONE
            for arg in expr.args:
                out = multiply(out, self.polynomial(arg))
            return out
        if expr.is_Pow:
            if not (expr.exp.is_Integer and expr.exp > 0):
                raise NotPolynomial(expr)
            base = self.polynomial(expr.base)
            if len(base) == 1:
                ((monomial, c),) = base.items()
                n = int(expr.exp)
                return {tuple((a, p * n) for a, p in monomial): c**n}
            out = base
            for _ in range(int(expr.exp) - 1):
                out = multiply(out, base)
            return out
        if expr.is_Integer:
            return {(): int(expr)} if expr else {}
        if expr.is_Rational:
            return {(): Fraction(int(expr.p), int(expr.q))}
        return {((self.atom(expr), 1),): 1}

    def expression(self, p: Polynomial) -> sp.Expr:
        """``p`` as a sympy expression (its terms as ``expand`` writes them)."""
        return sp.Add(*[self.term(m, c) for m, c in p.items()])

    def term(self, monomial: Monomial, coefficient: Any) -> sp.Expr:
        """One term c·Π atomᵖ as a sympy expression (an atom to the first power is the atom itself, as
        ``atom ** 1`` gives it, without the call: a 20-link pendulum's equations build 6,300 terms)."""
        atoms = self.atoms
        return product(_rational(coefficient), [atoms[a] if p == 1 else atoms[a] ** p for a, p in monomial])

    # derivatives

    def _atom_derivative(self, number: int, by: Any) -> Polynomial:
        """∂atom/∂``by`` (a coordinate q(t), a rate q̇(t)) or, with ``by`` None, d(atom)/dt."""
        atom = self.atoms[number]
        if isinstance(atom, (sp.sin, sp.cos)):
            argument = atom.args[0]
            inner = self._argument(number)
            inner = self.rate(inner) if by is None else self.partial(inner, by)
            if not inner:
                return {}
            outer = trig_of(sp.cos, argument) if isinstance(atom, sp.sin) else -trig_of(sp.sin, argument)
            return multiply(self.polynomial(outer), inner)
        if atom.is_Symbol or atom is sp.pi:
            return ONE if by is None and atom == self.t else {}
        if isinstance(atom, sp.Derivative):
            if atom.expr not in self._coordinates or atom.derivative_count > 1 + (by is not None):
                raise NotPolynomial(atom)
            if by is None:
                return self.polynomial(atom.expr.diff(self.t, atom.derivative_count + 1))
            return ONE if _same(atom, by) else {}
        if atom in self._coordinates:
            if by is None:
                return self.polynomial(atom.diff(self.t))
            return ONE if _same(atom, by) else {}
        raise NotPolynomial(atom)

    def _argument(self, number: int) -> Polynomial:
        """The argument of a sine or cosine atom as a polynomial, found once (an N-link chain asks for it
        by each of its 2N coordinates and rates)."""
        if number not in self._arguments:
            argument = self.atoms[number].args[0]
            if argument.has(sp.Derivative):
                raise NotPolynomial(self.atoms[number])
            self._arguments[number] = self.polynomial(argument)
        return self._arguments[number]

    def _derivative_of(self, number: int, by: Any) -> Polynomial:
        cache = self._rates if by is None else self._partials.setdefault(by, {})
        if number not in cache:
            cache[number] = self._atom_derivative(number, by)
        return cache[number]

    def partial(self, p: Polynomial, by: Any) -> Polynomial:
        """∂p/∂``by``: by a coordinate q(t) or a rate q̇(t) (the others held)."""
        return self._derivative(p, by)

    def rate(self, p: Polynomial) -> Polynomial:
        """dp/dt along the motion (q̇ = dq/dt, q̈ = dq̇/dt)."""
        return self._derivative(p, None)

    def _derivative(self, p: Polynomial, by: Any) -> Polynomial:
        parts: Polynomial = {}
        for monomial, c in p.items():
            for position, (number, power) in enumerate(monomial):
                inner = self._derivative_of(number, by)
                if not inner:
                    continue
                rest = monomial[:position] + monomial[position + 1 :]
                if power > 1:
                    rest = _monomial_product(rest, ((number, power - 1),))
                for m, ci in inner.items():
                    product = _monomial_product(rest, m)
                    total = parts.get(product, 0) + c * power * ci
                    if total:
                        parts[product] = total
                    else:
                        parts.pop(product, None)
        return parts


def product(coefficient: sp.Rational, factors: list) -> sp.Expr:
    """``sp.Mul(coefficient, *factors)`` of a nonzero rational and powers of different atoms (each an atom
    or an atom to a positive integer power): the same expression, without Mul's flattening. Of such factors
    nothing combines, nothing is a number, a sum or noncommutative, and no constructor postprocessor applies
    (sympy's registered ones are for matrix, vector and quantum expressions), so sympy's product is the
    rational (left out when it is 1) followed by the factors in sympy's canonical order (``Basic.compare``),
    or the one factor alone (a 20-link pendulum's equations build 6,300 such terms).

    >>> x, y = sp.symbols("x y")
    >>> product(sp.Integer(-3), [y, x**2]) == sp.Mul(-3, y, x**2), product(sp.Integer(1), [y])
    (True, y)
    """
    args = sorted(factors, key=_CANONICAL) if len(factors) > 1 else list(factors)
    if coefficient is not sp.S.One:
        args.insert(0, coefficient)
    if len(args) == 1:
        return args[0]
    return sp.Mul._from_args(args, True)


def times_motion(coefficient: sp.Expr, motion: sp.Expr) -> sp.Expr:
    """``coefficient * motion`` of a coefficient none of whose factors has the base of one of the powers of
    derivatives q̇, q̈ ``motion`` is made of (or 1): the same expression, without Mul's flattening. Nothing
    combines, so sympy's product is the coefficient's number (if any) followed by both's factors in
    canonical order. A number, an infinite coefficient or a factor on a motion's base is sympy's product.

    >>> t = sp.Symbol("t"); x = sp.Function("x")(t); c = sp.Symbol("c")
    >>> times_motion(3 * c * sp.cos(x), x.diff(t) ** 2) == 3 * c * sp.cos(x) * x.diff(t) ** 2
    True
    """
    if motion is sp.S.One:
        return coefficient
    split = _motion_factors(motion)
    if split is None or coefficient.is_Number:
        return coefficient * motion
    moving, bases = split
    factors = list(coefficient.args) if coefficient.is_Mul else [coefficient]
    number = [factors.pop(0)] if factors[0].is_Number else []
    if number and not number[0].is_finite:
        return coefficient * motion
    if any(f is sp.S.ComplexInfinity or f.as_base_exp()[0] in bases for f in factors):
        return coefficient * motion
    return sp.Mul._from_args(number + sorted(factors + moving, key=_CANONICAL), True)


@lru_cache(maxsize=4096)
def _motion_factors(motion: sp.Expr) -> tuple[list, frozenset] | None:
    """A product of derivatives q̇, q̈ of undefined functions to positive integer powers as (its factors, their
    bases); None for anything else."""
    moving = list(motion.args) if motion.is_Mul else [motion]
    bases = []
    for factor in moving:
        base, exponent = factor.as_base_exp()
        if not (isinstance(base, sp.Derivative) and exponent.is_Integer and exponent > 0):
            return None
        bases.append(base)
    return moving, frozenset(bases)


def total(terms: list) -> sp.Expr:
    """``sp.Add(*terms)`` of :func:`product`'s terms of different monomials (at most one of them a number): the
    same expression without Add's flattening. No two such terms share the part beside their rational, so
    nothing combines, and sympy's sum is the number (if any) followed by the other terms in canonical order.

    >>> x, y = sp.symbols("x y")
    >>> total([3 * y, sp.Integer(2), x**2]) == x**2 + 3 * y + 2
    True
    """
    numbers = [term for term in terms if term.is_Number]
    others = sorted((term for term in terms if not term.is_Number), key=_CANONICAL)
    args = numbers + others
    if len(args) <= 1:
        return args[0] if args else sp.S.Zero
    return sp.Add._from_args(args, True)


def _canonical_key() -> Any:
    from functools import cmp_to_key

    from sympy.core.basic import Basic

    return cmp_to_key(Basic.compare)


_CANONICAL = _canonical_key()


def _same(a: Any, b: Any) -> bool:
    """``a == b`` of two expressions, their hashes first (sympy's are remembered, and equal expressions have
    equal ones): sympy's ``==`` of two coordinates q₁(t), q₂(t) compares their classes by their sort keys,
    17,000 times in a 20-link pendulum's derivatives.

    >>> t = sp.Symbol("t")
    >>> _same(sp.Function("a")(t), sp.Function("a")(t)), _same(sp.Function("a")(t), sp.Function("b")(t))
    (True, False)
    """
    return hash(a) == hash(b) and a == b


def trig_of(function: Any, argument: Any) -> sp.Expr:
    """``function(argument)`` (sin or cos) as sympy gives it, without its evaluation where it is known to
    leave the call alone: the argument a difference q₁(t) − q₂(t) of two coordinates (undefined functions of
    symbols, no assumptions) from which no minus sign comes out. sin/cos then find no number, no π, no i,
    no infinity and no inverse function in it, so ``function(argument)`` is the unevaluated call; its
    evaluation asked the assumptions of the argument's parts (a 20-link pendulum's T and equations: 190
    cos(θᵢ − θⱼ) and 190 sin(θᵢ − θⱼ), 2.5 ms each).

    >>> t = sp.Symbol("t"); a, b = sp.Function("a")(t), sp.Function("b")(t)
    >>> trig_of(sp.cos, a - b), trig_of(sp.sin, b - a)
    (cos(a(t) - b(t)), -sin(a(t) - b(t)))
    """
    if difference_of_coordinates(argument) and not _minus_comes_out(argument):
        return function(argument, evaluate=False)
    return function(argument)


@lru_cache(maxsize=4096)
def _minus_comes_out(difference: Any) -> bool:
    """``difference.could_extract_minus_sign()`` of a difference of two coordinates, remembered (a pure
    function of it; sympy compares the sort keys of ±difference, and a chain of links asks it of each pair's
    difference four times: in T, the derivatives of its sines and cosines and the equations' sines)."""
    return bool(difference.could_extract_minus_sign())


def difference_of_coordinates(argument: Any) -> bool:
    """Whether ``argument`` is f(s…) − g(s…): two undefined functions of symbols, no assumptions."""
    if not (isinstance(argument, sp.Add) and len(argument.args) == 2):
        return False
    first, second = argument.args
    negative = [term for term in (first, second) if term.is_Mul]
    if len(negative) != 1 or negative[0].args[0] is not sp.S.NegativeOne or len(negative[0].args) != 2:
        return False
    return all(_coordinate(g) for g in (first, second, negative[0].args[1]) if not g.is_Mul)


def _coordinate(g: Any) -> bool:
    """An undefined function of symbols with no assumptions (a coordinate q(t))."""
    return (
        isinstance(g, AppliedUndef) and not type(g)._explicit_class_assumptions and all(arg.is_Symbol for arg in g.args)
    )


def _rational(c: Any) -> sp.Rational:
    if isinstance(c, Fraction):
        return sp.Rational(c.numerator, c.denominator)
    return sp.Integer(c)


@lru_cache(maxsize=4096)
def _left_by_expand(atom: Any) -> bool:
    """Whether ``expand`` leaves ``atom`` as it is and polynomial arithmetic may treat it as a variable:
    a commutative symbol, π, f(t), a derivative of f(t), a sine or cosine of an expanded polynomial."""
    if not isinstance(atom, sp.Expr) or not atom.is_commutative:
        return False
    if atom.is_Symbol or atom is sp.pi:
        return True
    if isinstance(atom, AppliedUndef):
        return all(arg.is_Symbol for arg in atom.args)
    if isinstance(atom, sp.Derivative):
        return isinstance(atom.expr, AppliedUndef) and all(arg.is_Symbol for arg in atom.expr.args)
    if isinstance(atom, (sp.sin, sp.cos)):
        argument = atom.args[0]
        try:
            Atoms().polynomial(argument)
        except NotPolynomial:
            return False
        return sp.expand(argument) == argument
    return False
