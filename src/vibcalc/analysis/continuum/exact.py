"""The frequency equations of a uniform member with classical ends, and their roots, each bracketed in
an interval that holds exactly one (so none is skipped and they come in order).

x is the frequency parameter: x = βL for a beam (β⁴ = ρAω²/EI, ω = x²√(EI/ρA)/L²), x = ωL/c for a
string, rod or shaft (c = √(T/ρ), √(EA/ρA), √(GJ/ρJ); ω = xc/L).

>>> [round(x, 6) for x in equation("beam", ("clamped", "free")).roots(3)]
[1.875104, 4.694091, 7.854757]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

WAVE = ("string", "rod", "shaft")
HELD, LOOSE = "held", "loose"  # a wave member's end: u = 0, or u' = 0 (free, sliding)


def wave_end(name: str) -> str:
    """A string's, rod's or shaft's end: held (fixed, clamped, pinned: u = 0) or loose (free, sliding: u' = 0)."""
    return LOOSE if name in ("free", "sliding") else HELD


def beam_end(name: str) -> str:
    """A beam's end: clamped (fixed is clamped), pinned, sliding or free."""
    return "clamped" if name == "fixed" else name


def member_motions(kind: str, ends: tuple[str, str], carried, length: float) -> Any:  # numpy array
    """The member's rigid motions that its ends and carried springs allow: columns (c₀, c₁) of
    w = c₀ + c₁ x/L for a beam, (c,) of u = c for a string, rod or shaft (no column: none)."""
    import numpy as np

    if kind in WAVE:
        free = not any(wave_end(e) == "held" for e in ends) and not any(k == "spring" for k, _, _ in carried)
        return np.eye(1) if free else np.zeros((1, 0))
    rows = []
    for end, where in zip(ends, ("start", "end"), strict=True):
        condition = beam_end(end)
        x = 0.0 if where == "start" else 1.0
        if condition in ("clamped", "pinned"):
            rows.append([1.0, x])
        if condition in ("clamped", "sliding"):
            rows.append([0.0, 1.0])
    rows += [[1.0, p / length] for k, _, p in carried if k == "spring"]
    if not rows:
        return np.eye(2)
    _, sv, vt = np.linalg.svd(np.array(rows))
    rank = int(np.sum(sv > 1e-12 * sv[0]))
    return vt[rank:].T  # (2, free motions): c₀, c₁ per column


def holds_displacement(kind: str, end: str) -> bool:
    """Whether the end condition holds the displacement (a beam's w, a string's, rod's or shaft's u):
    a mass, spring or force there does no work.

    >>> holds_displacement("beam", "pinned"), holds_displacement("beam", "sliding"), holds_displacement("rod", "fixed")
    (True, False, True)
    """
    return wave_end(end) == HELD if kind in WAVE else beam_end(end) in ("clamped", "pinned")


@dataclass(frozen=True)
class Equation:
    """A frequency equation in x, its rigid-body modes and how its n-th root is found.

    ``form``: sin, cos (closed: x = nπ, (n − ½)π), coscosh (cos x cosh x = sign), tantanh
    (tan x = sign·tanh x). ``text`` is the equation as written in the working; ``proof`` says why
    each bracket holds exactly one root."""

    text: str
    form: str
    sign: int
    rigid: int  # rigid-body modes (ω = 0) before the roots
    rigid_words: str
    proof: str

    @property
    def closed(self) -> bool:
        """Whether the n-th root has a closed form (nπ or (n − ½)π)."""
        return self.form in ("sin", "cos")

    def closed_root(self, n: int):
        """The n-th root as a sympy number (closed forms only)."""
        import sympy as sp

        return n * sp.pi if self.form == "sin" else (n - sp.Rational(1, 2)) * sp.pi

    def bracket(self, n: int) -> tuple[float, float]:
        """An interval holding exactly the n-th root (n ≥ 1) and no other."""
        pi = math.pi
        if self.form == "sin":
            return (n - 0.5) * pi, (n + 0.5) * pi
        if self.form == "cos":
            return (n - 1) * pi, n * pi
        if self.form == "coscosh":
            return ((n - 1) * pi, n * pi) if self.sign < 0 else (n * pi, (n + 1) * pi)
        # φ(x) − nπ is < 0 at the low end and > 0 at the high end (|arctan tanh| < π/4 < π/2)
        return (n * pi, (n + 0.5) * pi) if self.sign > 0 else ((n - 0.5) * pi, n * pi)

    def residual(self, x: float) -> float:
        """A function of x whose zeros in the brackets are the roots, and which changes sign across each."""
        if self.form == "sin":
            return math.sin(x)
        if self.form == "cos":
            return math.cos(x)
        if self.form == "coscosh":  # cos x − sign·sech x: cosh never overflows
            return math.cos(x) - self.sign * _sech(x)
        # tan x = ±tanh x ⇔ φ(x) = x ∓ arctan(tanh x) is a multiple of π; φ increases strictly
        phase = x - self.sign * math.atan(math.tanh(x))
        return math.sin(phase)

    def root(self, n: int) -> float:
        """The n-th root (n ≥ 1), to the last digit a double holds."""
        if self.closed:
            return float(self.closed_root(n))
        from vibcalc.brent import brentq  # scipy's steps without importing scipy.optimize

        lo, hi = self.bracket(n)
        if self.form == "tantanh":
            # φ(x) − nπ is increasing: its one zero in the bracket
            def phase(x: float) -> float:
                return x - self.sign * math.atan(math.tanh(x)) - n * math.pi

            f = phase
        else:
            f = self.residual
        a, b = f(lo), f(hi)
        if not a * b < 0:  # the bracket's proof says this cannot happen; never return an unproved root
            raise ArithmeticError(f"root {n} of {self.text}: no sign change on [{lo}, {hi}]")
        return float(brentq(f, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200))

    def roots(self, count: int) -> list[float]:
        """The ``count`` lowest roots, lowest first (rigid-body modes not included)."""
        return [self.root(n) for n in range(1, count + 1)]


def _sech(x: float) -> float:
    e = math.exp(-abs(x))
    return 2 * e / (1 + e * e)


_COSCOSH_PROOF = (
    "f(x) = cos x − ({s})·sech x: on [kπ, (k+1)π], k ≥ 1, f changes sign (|sech x| ≤ sech π < 1), and at any "
    "zero |sin x| = tanh x > sech x·tanh x = |(sech x)'|, so f' has the sign of −sin x there: every zero "
    "crosses the same way, hence exactly one in each such interval; on (0, π] {low}"
)
_TANTANH_PROOF = (
    "tan x = {s}tanh x ⇔ φ(x) = x {op} arctan(tanh x) = nπ; φ' = 1 {op} sech²x/(1 + tanh²x) > 0 for x > 0 and "
    "φ(0) = 0, so φ is increasing onto [0, ∞): exactly one root for each n ≥ 1, in {interval}"
)


def _coscosh(sign: int, rigid: int, rigid_words: str) -> Equation:
    if sign < 0:
        low = (
            "f(0) = 2 > 0 > f(π) and f' = −tanh x(1 + sech x) < 0 at any zero: exactly one root; "
            "root n lies in ((n − 1)π, nπ)"
        )
        text = "cos βL·cosh βL = −1"
    else:
        low = (
            "f(0) = 0 and f ≈ −x⁴/6 < 0 just after it, and f' = −tanh x(1 − sech x) < 0 at any zero: no root "
            "(the root x = 0 is trivial); root n lies in (nπ, (n + 1)π)"
        )
        text = "cos βL·cosh βL = 1"
    proof = _COSCOSH_PROOF.format(s="+1" if sign > 0 else "−1", low=low)
    return Equation(text, "coscosh", sign, rigid, rigid_words, proof)


def _tantanh(sign: int, rigid: int, rigid_words: str) -> Equation:
    if sign > 0:
        proof = _TANTANH_PROOF.format(s="", op="−", interval="(nπ, (n + ½)π), tending to (n + ¼)π")
        return Equation("tan βL = tanh βL", "tantanh", 1, rigid, rigid_words, proof)
    proof = _TANTANH_PROOF.format(s="−", op="+", interval="((n − ½)π, nπ), tending to (n − ¼)π")
    return Equation("tan βL = −tanh βL", "tantanh", -1, rigid, rigid_words, proof)


def _closed(form: str, text: str, rigid: int = 0, rigid_words: str = "") -> Equation:
    proof = "x = nπ, n = 1, 2, …" if form == "sin" else "x = (n − ½)π, n = 1, 2, …"
    return Equation(text, form, 0, rigid, rigid_words, proof)


def equation(kind: str, ends: tuple[str, str]) -> Equation:
    """The frequency equation of a uniform ``kind`` (string, rod, shaft, beam) with these ends (by name)."""
    if kind in WAVE:
        a, b = sorted(wave_end(e) for e in ends)
        arg = "ωL/c"
        if a == b == HELD:
            return _closed("sin", f"sin({arg}) = 0")
        if a == b == LOOSE:
            return _closed("sin", f"sin({arg}) = 0", 1, "the member moving as a whole")
        return _closed("cos", f"cos({arg}) = 0")
    pair = frozenset(beam_end(e) for e in ends)
    both = len(pair) == 1
    if pair == {"pinned"}:
        return _closed("sin", "sin βL = 0")
    if pair == {"sliding"}:
        return _closed("sin", "sin βL = 0", 1, "the beam translating as a whole")
    if pair == {"pinned", "sliding"}:
        return _closed("cos", "cos βL = 0")
    if pair == {"clamped"}:
        return _coscosh(1, 0, "")
    if pair == {"free"} and both:
        return _coscosh(1, 2, "the beam translating and rotating as a whole")
    if pair == {"clamped", "free"}:
        return _coscosh(-1, 0, "")
    if pair == {"clamped", "pinned"}:
        return _tantanh(1, 0, "")
    if pair == {"free", "pinned"}:
        return _tantanh(1, 1, "the beam rotating about its pin")
    if pair == {"clamped", "sliding"}:
        return _tantanh(-1, 0, "")
    if pair == {"free", "sliding"}:
        return _tantanh(-1, 1, "the beam translating as a whole")
    raise ValueError(ends)  # every pair of the four ends is above
