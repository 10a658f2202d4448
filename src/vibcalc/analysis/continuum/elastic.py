"""The frequency equation of a uniform member whose carried masses, discs and springs all sit at its
ends (elastic ends): a cantilever with a tip mass, a rod on an end spring, a string with an end mass.

In x = βL (a beam) or x = ωL/c (a string, rod, shaft), with the end's stiffness σ(x) = κ − μ·x⁴ (a beam:
κ = kL³/EI, μ = M/(ρA L)) or κ − μ·x² (κ = kL/EA, μ = M/(ρA L), J/(ρJ L) for a disc), the shape
φ = Σ Cᵢψᵢ(ξ) (ξ = x/L; ψ = cos xξ, sin xξ, e^(−xξ), e^(x(ξ−1)): bounded, no large cosh and sinh
cancel) meets the end conditions: a held degree of freedom is 0, a loose one has its end force
balanced, (B + σA)·C = 0 — the frequency equation is det = 0 of that 4 × 4 (2 × 2) matrix; for a
cantilever with a tip mass it is 1 + cos x cosh x + μx(cos x sinh x − sin x cosh x) = 0. A beam's disc
(rotary inertia J) at an end balances the end moment, EI w''(L) = Jω² w'(L) (EI w''(0) = −Jω² w'(0)):
σ_θ = −ȷx⁴ on the slope's row, ȷ = J/(ρA L³); a cantilever with a tip mass and a tip inertia gives
1 + cos x cosh x + μx(cos x sinh x − sin x cosh x) − ȷx³(sin x cosh x + cos x sinh x)
+ μȷx⁴(1 − cos x cosh x) = 0 (the 4 × 4 determinant in cosh, cos, sinh, sin divided by 2x⁶).

The roots are counted by the **Wittrick–Williams algorithm**: J(x) = J₀(x) + s{D(x)} natural
frequencies lie below x, J₀ those of the member with both ends clamped (the roots of its own bracketed
frequency equation), s{D} the negative eigenvalues of the end dynamic stiffness D = B A⁻¹ with σ added
(a point mass is the stiffness −Mω²). Each root's bracket is bisected until J rises by exactly one
across it, and the root is the one sign change of det inside: in order, none skipped.

>>> eq = equation("beam", ("clamped", "free"), (("mass", 1.0, 1.0),), 1.0, 1.0, 1.0)
>>> [round(x * x, 6) for x in eq.roots(3)]
[1.557298, 16.250085, 50.895843]
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from vibcalc.analysis.continuum import exact
from vibcalc.analysis.continuum.exact import WAVE, beam_end, wave_end

LOWEST = 1e-2  # x where the search starts: J there must be the rigid-body modes alone
PROOF = (
    "Wittrick–Williams: J(x) = J₀(x) + s{D(x)} modes lie below x — J₀ those of the member clamped at both "
    "ends (its frequency equation's bracketed roots), s{D} the negative eigenvalues of the end dynamic "
    "stiffness D = B·A⁻¹ with the carried spring and mass (k − Mω²) added; each bracket is bisected until "
    "J rises by exactly one across it, and the root is the sign change of the determinant inside"
)


def _held_dofs(kind: str, ends: tuple[str, str]) -> tuple[bool, ...]:
    """Per end degree of freedom (w₀, θ₀, w_L, θ_L; u₀, u_L): whether the end holds it."""
    if kind in WAVE:
        return tuple(wave_end(e) == "held" for e in ends)
    out: list[bool] = []
    for e in ends:
        c = beam_end(e)
        out += [c in ("clamped", "pinned"), c in ("clamped", "sliding")]
    return tuple(out)


@dataclass(frozen=True)
class ElasticEquation:
    """The frequency equation of a member with elastic ends; the interface of
    :class:`~vibcalc.analysis.continuum.exact.Equation` (``text``, ``proof``, ``root``, ``bracket``)."""

    kind: str
    ends: tuple[str, str]
    ends_stiffness: tuple[float, float]  # κ at x = 0 and x = L (nondimensional)
    ends_mass: tuple[float, float]  # μ at x = 0 and x = L
    text: str
    rigid: int
    rigid_words: str
    proof: str = PROOF
    form: str = "elastic"
    sign: int = 0
    closed: bool = False
    ends_rotary: tuple[float, float] = (0.0, 0.0)  # a beam's ȷ = J/(ρA L³) at x = 0 and x = L (its discs)

    # ---- the matrices, nondimensional, in the bounded basis
    def _basis(self, x: float, xi: float, k: int) -> list[float]:
        """d^k/dξ^k of the basis functions at ξ."""
        if self.kind in WAVE:
            return [x**k * math.cos(x * xi + k * math.pi / 2), x**k * math.sin(x * xi + k * math.pi / 2)]
        return [
            x**k * math.cos(x * xi + k * math.pi / 2),
            x**k * math.sin(x * xi + k * math.pi / 2),
            (-x) ** k * math.exp(-x * xi),
            x**k * math.exp(x * (xi - 1)),
        ]

    def _sigma(self, x: float) -> tuple[float, float]:
        p = 2 if self.kind in WAVE else 4
        return tuple(k - m * x**p for k, m in zip(self.ends_stiffness, self.ends_mass, strict=True))  # type: ignore[return-value]

    def _rows(self, x: float):
        """A (end displacements) and B (end forces) per degree of freedom, and σ per degree of freedom."""
        s0, s1 = self._sigma(x)
        if self.kind in WAVE:
            A = [self._basis(x, 0, 0), self._basis(x, 1, 0)]
            B = [[-v for v in self._basis(x, 0, 1)], self._basis(x, 1, 1)]
            return A, B, [s0, s1]
        A = [self._basis(x, 0, 0), self._basis(x, 0, 1), self._basis(x, 1, 0), self._basis(x, 1, 1)]
        B = [
            self._basis(x, 0, 3),
            [-v for v in self._basis(x, 0, 2)],
            [-v for v in self._basis(x, 1, 3)],
            self._basis(x, 1, 2),
        ]
        r0, r1 = (-j * x**4 for j in self.ends_rotary)  # a disc's moment: −Jω² w' in these units
        return A, B, [s0, r0, s1, r1]

    def conditions(self, x: float):
        """The end conditions' matrix at x: a held dof's displacement row, a loose one's (B + σA) row."""
        import numpy as np

        A, B, sigma = self._rows(x)
        held = _held_dofs(self.kind, self.ends)
        rows = [A[i] if held[i] else [b + sigma[i] * a for a, b in zip(A[i], B[i], strict=True)] for i in range(len(A))]
        return np.array(rows)

    def residual(self, x: float) -> float:
        """det of the end conditions at x: zero exactly at the roots, changing sign across a simple one."""
        import numpy as np

        return float(np.linalg.det(self.conditions(x)))

    def count(self, x: float) -> int:
        """J(x): the natural frequencies below x (Wittrick–Williams), rigid-body ones included."""
        import numpy as np

        j0 = 0
        while _clamped_root(self.kind, j0 + 1) < x:
            j0 += 1
        A, B, sigma = self._rows(x)
        D = np.array(B) @ np.linalg.inv(np.array(A))
        D = (D + D.T) / 2 + np.diag(sigma)
        free = [i for i, h in enumerate(_held_dofs(self.kind, self.ends)) if not h]
        if not free:
            return j0
        return j0 + int(np.sum(np.linalg.eigvalsh(D[np.ix_(free, free)]) < 0))

    def bracket(self, n: int) -> tuple[float, float]:
        """An interval across which J rises from rigid + n − 1 to rigid + n: it holds the n-th root alone."""
        return self._brackets(n)[n - 1]

    def _brackets(self, n: int) -> list[tuple[float, float]]:
        out = _BRACKETS.setdefault(self, [])  # the brackets found so far (the same numbers every time)
        if len(out) >= n:
            return out[:n]
        lo = out[-1][1] if out else LOWEST
        if not out and self._j(lo) != self.rigid:  # the basis is nearly dependent below it: no root looked for
            raise ArithmeticError(f"{self.text}: a root below x = {LOWEST:g} (the carried mass is too heavy)")
        for k in range(len(out) + 1, n + 1):
            target = self.rigid + k
            hi = max(lo * 2, math.pi * k)
            while self._j(hi) < target:
                hi *= 1.5
            while True:  # bisect until the interval holds exactly that one
                if self._j(lo) == target - 1 and self._j(hi) == target:
                    if self.residual(lo) * self.residual(hi) < 0:
                        break
                mid = 0.5 * (lo + hi)
                if hi - lo < 1e-12 * hi:
                    raise ArithmeticError(f"root {k} of {self.text}: no single sign change in its bracket")
                if self._j(mid) >= target:
                    hi = mid
                else:
                    lo = mid
            out.append((lo, hi))
            lo = hi
        return out[:n]

    def _j(self, x: float) -> int:
        """J away from the clamped–clamped roots (where D is undefined): nudged off them."""
        return self.count(x * (1 + 1e-13))

    def root(self, n: int) -> float:
        """The n-th root (n ≥ 1)."""
        return self.roots(n)[n - 1]

    def roots(self, count: int) -> list[float]:
        """The ``count`` lowest roots, lowest first (rigid-body modes not included)."""
        from vibcalc.brent import brentq  # scipy's steps without importing scipy.optimize

        return [
            float(brentq(self.residual, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=200))
            for lo, hi in self._brackets(count)
        ]

    def formula(self):
        """The equation as sympy writes it: the classic form for a cantilever's tip mass, else det = 0."""
        import sympy as sp

        x = sp.Symbol("x")
        if self.kind == "beam" and self._tip_mass():
            mu, j = sp.Float(self.ends_mass[1], 12), sp.Float(self.ends_rotary[1], 12)
            c, s_, ch, sh = sp.cos(x), sp.sin(x), sp.cosh(x), sp.sinh(x)
            rotary = -j * x**3 * (s_ * ch + c * sh) + mu * j * x**4 * (1 - c * ch) if self.ends_rotary[1] else 0
            return sp.Eq(1 + c * ch + mu * x * (c * sh - s_ * ch) + rotary, 0)
        if self.kind in WAVE:  # u = a cos xξ + b sin xξ: the 2 × 2 determinant, expanded
            rows = []
            for i, (held, xi) in enumerate(zip(_held_dofs(self.kind, self.ends), (0, 1), strict=True)):
                c, s_ = sp.cos(x * xi), sp.sin(x * xi)
                if held:
                    rows.append([c, s_])
                    continue
                sigma = sp.Float(self.ends_stiffness[i], 12) - sp.Float(self.ends_mass[i], 12) * x**2
                force = [x * s_, -x * c] if xi == 0 else [-x * s_, x * c]
                rows.append([f + sigma * a for f, a in zip(force, (c, s_), strict=True)])
            return sp.Eq(sp.expand(sp.Matrix(rows).det()), 0)
        return sp.Eq(sp.Function("det")(sp.Symbol("end_conditions")), 0)

    def _tip_mass(self) -> bool:
        return (
            tuple(beam_end(e) for e in self.ends) == ("clamped", "free")
            and self.ends_stiffness == (0.0, 0.0)
            and self.ends_mass[0] == 0.0
            and self.ends_rotary[0] == 0.0
        )


_NAMES = {  # the stiffness, the mass per length and what is carried, by kind
    "string": ("T", "ρ", "M"),
    "rod": ("EA", "ρA", "M"),
    "shaft": ("GJ", "ρJ", "J"),
    "beam": ("EI", "ρA", "M"),
}
_BRACKETS: dict = {}  # ElasticEquation -> its brackets, lowest first


@functools.lru_cache(maxsize=512)
def _clamped_root(kind: str, n: int) -> float:
    """The n-th root of the member clamped at both ends (J₀'s frequencies)."""
    return exact.equation(kind, ("clamped", "clamped")).root(n)


def at_ends(carried, length: float) -> bool:
    """Whether everything carried sits at x = 0 or x = L (and something is carried)."""
    return bool(carried) and all(abs(p) <= 1e-12 * length or abs(p - length) <= 1e-12 * length for _, _, p in carried)


def equation(kind: str, ends: tuple[str, str], carried, length: float, stiffness: float, mass: float):
    """The elastic-end frequency equation, or None when something is carried inside the span."""
    if not at_ends(carried, length):
        return None
    from vibcalc.analysis.continuum.fe import rigid_modes

    springs = tuple(p for k, _, p in carried if k == "spring")
    rigid = rigid_modes(kind, ends, length, springs)
    kappa, mu, rotary = [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]
    power = 1 if kind in WAVE else 3
    for what, value, p in carried:
        end = 0 if abs(p) <= 1e-12 * length else 1
        if what == "spring":
            kappa[end] += value * length**power / stiffness
        elif what == "disc" and kind == "beam":  # a rotary inertia on the slope
            rotary[end] += value / (mass * length**3)
        else:
            mu[end] += value / (mass * length)
    stiff, per_length, carried_mass = _NAMES[kind]
    parts = []
    for end, where in ((0, "x = 0"), (1, "x = L")):
        pieces = (
            ([f"κ = {kappa[end]:.6g}"] if kappa[end] else [])
            + ([f"μ = {mu[end]:.6g}"] if mu[end] else [])
            + ([f"ȷ = {rotary[end]:.6g}"] if rotary[end] else [])
        )
        if pieces:
            parts.append(f"at {where} {', '.join(pieces)}")
    exponent = "⁴" if kind == "beam" else "²"
    cube = "³" if kind == "beam" else ""
    parameter = f"σ = κ − μx{exponent}, κ = kL{cube}/{stiff}, μ = {carried_mass}/({per_length}L)"
    if any(rotary):
        parameter += ", the slope's σ_θ = −ȷx⁴, ȷ = J/(ρAL³)"
    rigid_words = "the member moving as a whole" if rigid else ""
    tip = tuple(beam_end(e) for e in ends) == ("clamped", "free") and not any(kappa) and not mu[0] and not rotary[0]
    if kind == "beam" and tip and rotary[1]:
        m1, j1 = f"{mu[1]:.6g}", f"{rotary[1]:.6g}"
        text = (
            f"1 + cos x cosh x + {m1}·x(cos x sinh x − sin x cosh x) − {j1}·x³(sin x cosh x + cos x sinh x) + "
            f"{mu[1] * rotary[1]:.6g}·x⁴(1 − cos x cosh x) = 0 (tip mass M/ρAL = {m1}, tip inertia J/ρAL³ = {j1})"
        )
    elif kind == "beam" and tip:
        text = f"1 + cos x cosh x + {mu[1]:.6g}·x(cos x sinh x − sin x cosh x) = 0 (tip mass M/ρAL = {mu[1]:.6g})"
    else:
        text = f"det(end conditions) = 0, elastic ends {'; '.join(parts)} ({parameter})"
    return ElasticEquation(
        kind, ends, (kappa[0], kappa[1]), (mu[0], mu[1]), text, rigid, rigid_words, ends_rotary=(rotary[0], rotary[1])
    )
