"""Long sums built a term at a time: the very ``Add`` sympy builds, without re-sorting every term.

An N-link pendulum's point P[i] = P[i-1] + (l sin θᵢ, −l cos θᵢ) is a sum of i terms. sympy's
``Add(P[i-1], term)`` collects and sorts all i terms again (``Basic.compare``, a Python recursion per
pair), and so does every later rewrite of the points (q(t) → q, the values, V's −y): N² comparisons per
pass, the largest cost of reading and preparing a 160- or 320-link pendulum. When the new term cannot
merge with any term of the sum (no term has its part without a number factor) and nothing special is
about (numbers other than a finite coefficient, infinities, orders, non-commutative parts), the sum
sympy builds is the old terms with the new one at its sorted place, found here by bisection in
log₂ i comparisons; anything else is left to sympy.

:class:`SumMap` applies a map term by term to sums that extend each other by one term, reusing the
mapped shorter sum.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import sympy as sp
from sympy.core.basic import Basic

# the shortest sum worth the bookkeeping (below it sympy's own flattening is as quick)
SHORTEST = 8

# the sums whose terms' parts (without their number factor) are remembered, most recent last
_PARTS: OrderedDict = OrderedDict()
_PARTS_KEPT = 4096
_PRIORITY = sp.Expr._op_priority


def _parts(total: sp.Add) -> frozenset | None:
    """The terms' parts without their number factor (None when the sum holds anything special)."""
    known = _PARTS.get(total)
    if known is not None:
        _PARTS.move_to_end(total)
        return known
    args = total.args
    parts = []
    for k, a in enumerate(args):
        if a.is_Number:
            if k or not (a.is_Rational or (a.is_Float and a.is_finite)):
                return None
            continue
        if not _ordinary(a):
            return None
        parts.append(a.as_coeff_Mul()[1])
    if len(set(parts)) != len(parts):  # not a sum sympy built (its terms are collected)
        return None
    known = frozenset(parts)
    _PARTS[total] = known
    if len(_PARTS) > _PARTS_KEPT:
        _PARTS.popitem(last=False)
    return known


def _ordinary(term: Any) -> bool:
    """A term sympy's ``Add`` keeps as it is: an expression, commutative, not a number, a sum, an order,
    a matrix or tensor expression, nor a power of a number."""
    if not isinstance(term, sp.Expr) or term.is_Number or term.is_Add or term.is_Order:
        return False
    if (
        term is sp.S.ComplexInfinity
        or term.is_commutative is not True
        or (type(term).__module__ or "").startswith(("sympy.matrices", "sympy.tensor", "sympy.calculus"))
    ):
        return False
    if term.is_Pow and term.base.is_Number:
        return False
    return not _postprocessed(type(term))


_PLAIN_TYPES: dict = {}  # type -> whether sympy runs a constructor postprocessor for sums holding one


def _postprocessed(kind: type) -> bool:
    """Whether a sum holding a term of type ``kind`` goes through a constructor postprocessor (sympy's
    ``Basic._constructor_postprocessor_mapping``: matrix expressions, vectors, quantum states). A sum of
    terms none of which does is the sum ``Add._from_args`` makes, with nothing to run after it: asking each
    of a long sum's terms again (one cached call each) was the larger part of putting one term in."""
    mapping = Basic._constructor_postprocessor_mapping
    key = (kind, len(mapping))  # a module imported later may register more types
    known = _PLAIN_TYPES.get(key)
    if known is None:
        known = _PLAIN_TYPES[key] = any(cls in mapping for cls in kind.mro())
    return known


def with_term(total: Any, term: Any) -> Any:
    """``total + term``: the same expression sympy builds, the term put in its place by bisection when
    ``total`` is a long sum and ``term`` merges with none of its terms (or the two in their order when
    ``total`` is a single term, :func:`_pair`).

    >>> x = sp.symbols("x1:20")
    >>> total = sp.Add(*(sp.sin(xi) for xi in x[:-1]))
    >>> with_term(total, 2 * sp.cos(x[-1])) == total + 2 * sp.cos(x[-1])
    True
    """
    if not isinstance(total, sp.Add):
        return _pair(total, term)
    if len(total.args) < SHORTEST or not _ordinary(term):
        return total + term
    parts = _parts(total)
    part = term.as_coeff_Mul()[1]
    if parts is None or part in parts:
        return total + term
    args = total.args
    lo = 1 if args[0].is_Number else 0
    hi = len(args)
    while lo < hi:  # the first term that sorts after ``term`` (sympy's order is a total order)
        mid = (lo + hi) // 2
        if Basic.compare(term, args[mid]) < 0:
            hi = mid
        else:
            lo = mid + 1
    # every term ordinary (no postprocessor for any of them): the sum needs no postprocessing
    out = sp.Add._from_args((*args[:lo], term, *args[lo:]), True)
    _PARTS[out] = parts | {part}
    if len(_PARTS) > _PARTS_KEPT:
        _PARTS.popitem(last=False)
    return out


def _pair(first: Any, second: Any) -> Any:
    """``first + second`` of two single terms: the two in sympy's order when neither merges with the other
    (a chain's stretch x[i+1] − x[i]); sympy's flattening of a two-term sum takes ≈ 4× as long, most of it
    hashing each coordinate's class again (its rebuild of −xᵢ, its cache). Anything else is sympy's.

    >>> x1, x2 = sp.Function("x1")(sp.Symbol("t")), sp.Function("x2")(sp.Symbol("t"))
    >>> sp.srepr(_pair(x2, -x1)) == sp.srepr(x2 - x1)
    True
    """
    if (
        not (_ordinary(first) and _ordinary(second))
        or first._op_priority != _PRIORITY  # an operand whose own __radd__ answers (sympy's priority rule)
        or second._op_priority != _PRIORITY
        or first.as_coeff_Mul()[1] == second.as_coeff_Mul()[1]
    ):
        return first + second
    pair = (first, second) if Basic.compare(first, second) < 0 else (second, first)
    return sp.Add._from_args(pair, True)  # both ordinary: no postprocessor, as in with_term


class SumMap:
    """Maps sums term by term, a sum that extends a sum mapped before by one term from that one's image.

    ``term_map(term)`` is the image of one term; the image of a sum is the sum of its terms' images, as
    ``Add(*images)`` builds it. A sum found again, or one of a family P[i] = P[i-1] + tᵢ, costs a lookup
    and one insertion instead of rebuilding its i terms.

    >>> x = sp.symbols("x1:20")
    >>> negate = SumMap(lambda a: -a)
    >>> total = sp.Add(*(sp.sin(xi) for xi in x))
    >>> negate(total) == -total
    True
    """

    def __init__(self, term_map: Callable[[Any], Any]):
        self._map = term_map
        self._images: dict = {}  # sum -> its image
        self._by_length: dict = {}  # number of terms -> [(sum of their hashes, sum)]

    def __call__(self, total: Any) -> Any:
        if not isinstance(total, sp.Add):
            return self._map(total)
        done = self._images.get(total)
        if done is not None:
            return done
        args = total.args
        hashes = [hash(a) for a in args]
        whole = sum(hashes)
        image = None
        if len(args) > SHORTEST:
            image = self._extended(args, hashes, whole)
        if image is None:
            image = sp.Add(*[self._map(a) for a in args])
        self._images[total] = image
        self._by_length.setdefault(len(args), []).append((whole, total))
        return image

    def _extended(self, args: tuple, hashes: list, whole: int) -> Any:
        """The image of the sum of ``args`` from a sum of all but one of them mapped before, or None: the
        term left over has the hash the sums' hashes differ by (found by ``list.index``, not a Python loop)."""
        for known_whole, known in reversed(self._by_length.get(len(args) - 1, ())):
            try:
                k = hashes.index(whole - known_whole)
            except ValueError:
                continue
            if known.args == args[:k] + args[k + 1 :]:
                return with_term(self._images[known], self._map(args[k]))
        return None
