"""The Timoshenko beam (shear deformation and rotary inertia): its finite elements and its frequency
equation.

The equations of motion, w the deflection and ψ the rotation of the section:
EI ψ'' + κGA(w' − ψ) − ρI ψ̈ = 0 and κGA(w'' − ψ') − ρA ẅ = 0; the bending moment is EI ψ', the shear
force κGA(w' − ψ). A clamped end holds w and ψ, a pinned one w and EI ψ', a sliding one ψ and the shear,
a free one the moment and the shear.

**Elements** (:func:`elements`): the interdependent-interpolation element (Friedman & Kosmatka 1993),
cubic w and quadratic ψ sharing Φ = 12EI/(κGA h²), which solves the static equations exactly and so
has no shear locking; consistent mass (ρA w² + ρI ψ²), integrated by 4-point Gauss–Legendre (exact for
its degree-6 products). The element is conforming, so its frequencies are upper bounds; its shear
strain is constant along it, so ω's error falls as h² (not h⁴ as Hermite cubics' for Euler–Bernoulli).

**Frequency equation** of a uniform beam with classical ends (Huang 1961; Han, Benaroya & Wei 1999):
w = e^{λx} with EI κGA λ⁴ + (EI ρA + ρI κGA) ω² λ² + ρA ω²(ρI ω² − κGA) = 0. Below the cut-off frequency
ω_c = √(κGA/ρI) one λ² is positive (α²) and one negative (−β²): the basis cos βx, sin βx, e^(−αx),
e^(α(x − L)); above it both are negative: cos βx, sin βx, cos α'x, sin α'x. The determinant of the four
end conditions in that basis (each column scaled to its largest entry) is the frequency equation; its
sign changes are found on a grid finer than the gaps of the finite elements' frequencies, each root
refined by bisection, and the count is checked against the finest mesh's Sturm count (its frequencies
are upper bounds, within the convergence table's error of the roots): every root is matched to one
element frequency, or the answer is refused. A pinned–pinned beam has the closed form (w = sin(nπx/L),
ψ = cos(nπx/L)): ρAρI ω⁴ − (ρA κGA + (EI ρA + ρI κGA) k²) ω² + EI κGA k⁴ = 0, k = nπ/L, a bending root and
a second-spectrum root (above ω_c) for each n, and ω = ω_c itself (w = 0, ψ uniform).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc.analysis.continuum.exact import beam_end

MAX_GRID = 400_000  # points of the determinant's scan; more (nearly equal frequencies) is refused
WINDOW = 1e-9  # the scan stays this fraction off the cut-off frequency, where the basis changes


def interpolation(s, H, phi):
    """The interdependent element's w (N), w' (dN), ψ (G) and ψ' (dG) functions of the degrees of freedom
    w₁, ψ₁, w₂, ψ₂ at s ∈ [0, 1] along elements of lengths H (Φ = 12EI/(κGA H²)): four arrays each,
    broadcast over s and H; derivatives per x."""
    d = 1 + phi
    N = [
        (2 * s**3 - 3 * s**2 - phi * s + 1 + phi) / d,
        H * (s**3 - (2 + phi / 2) * s**2 + (1 + phi / 2) * s) / d,
        (-2 * s**3 + 3 * s**2 + phi * s) / d,
        H * (s**3 - (1 - phi / 2) * s**2 - (phi / 2) * s) / d,
    ]
    dN = [
        (6 * s**2 - 6 * s - phi) / d / H,
        (3 * s**2 - (4 + phi) * s + (1 + phi / 2)) / d,
        (-6 * s**2 + 6 * s + phi) / d / H,
        (3 * s**2 - (2 - phi) * s - phi / 2) / d,
    ]
    G = [
        6 * (s**2 - s) / (d * H),
        (3 * s**2 - (4 + phi) * s + 1 + phi) / d,
        -6 * (s**2 - s) / (d * H),
        (3 * s**2 - (2 - phi) * s) / d,
    ]
    dG = [
        6 * (2 * s - 1) / (d * H**2),
        (6 * s - (4 + phi)) / d / H,
        -6 * (2 * s - 1) / (d * H**2),
        (6 * s - (2 - phi)) / d / H,
    ]
    return N, dN, G, dG


def elements(h, EI, rhoA, kGA, rhoI, starts=None):
    """Every element's K and M (elements, 4, 4) for lengths ``h``; the degrees of freedom w₁, ψ₁, w₂, ψ₂.
    A tapered beam (``starts``: the elements' first nodes; the properties vectorised functions of x): each
    energy's property at 6 Gauss points an element, Φ from the element's mean EI and κGA (:func:`phis`).

    >>> import numpy as np
    >>> k, _ = elements(np.array([1.0]), 1.0, 1.0, 1e12, 1e-12)
    >>> [round(float(v), 6) for v in k[0, 0]]
    [12.0, 6.0, -12.0, 6.0]
    """
    import numpy as np

    H = np.asarray(h, dtype=float)[:, None]  # (elements, 1)
    t, wt = np.polynomial.legendre.leggauss(4 if starts is None else TAPERED_POINTS)
    s = (t + 1) / 2
    if starts is None:
        phi = 12 * EI / (kGA * H**2)
    else:
        points = np.asarray(starts, dtype=float)[:, None] + H * s[None, :]
        ei, rhoa, kga, rhoi = (np.broadcast_to(f(points), points.shape) for f in (EI, rhoA, kGA, rhoI))
        phi = phis(np.asarray(h, dtype=float), np.asarray(starts, dtype=float), EI, kGA)[:, None]
    N, dN, G, dG = interpolation(s, H, phi)
    one = np.ones_like(s)
    Nn, dNn, Gn, dGn = (
        np.stack([np.broadcast_to(f * one, (len(H), len(s))) for f in fs], axis=1) for fs in (N, dN, G, dG)
    )
    shear = dNn - Gn  # w' − ψ
    w = wt / 2 * H  # (elements, points): dx = h ds
    if starts is None:  # constants outside the sums
        ke = EI * np.einsum("eip,ejp,ep->eij", dGn, dGn, w) + kGA * np.einsum("eip,ejp,ep->eij", shear, shear, w)
        me = rhoA * np.einsum("eip,ejp,ep->eij", Nn, Nn, w) + rhoI * np.einsum("eip,ejp,ep->eij", Gn, Gn, w)
        return ke, me
    ke = np.einsum("eip,ejp,ep->eij", dGn, dGn, ei * w) + np.einsum("eip,ejp,ep->eij", shear, shear, kga * w)
    me = np.einsum("eip,ejp,ep->eij", Nn, Nn, rhoa * w) + np.einsum("eip,ejp,ep->eij", Gn, Gn, rhoi * w)
    return ke, me


TAPERED_POINTS = 6  # Gauss points an element of a tapered beam: exact for integrands of degree 11 (the mass's
# degree-6 products with a property of degree 5), as fe.GAUSS_POINTS for Euler–Bernoulli


def phis(h, starts, EI, kGA):
    """The interdependent element's Φ = 12 EĪ/(κḠA h²) of each element, EĪ and κḠA the means of the
    properties over it (a uniform beam's Φ, exactly, where they are constants); numbers or functions of x.

    >>> import numpy as np
    >>> [round(float(v), 6) for v in phis(np.array([0.5]), np.array([0.0]), lambda x: 1 + x, lambda x: 0 * x + 4)]
    [15.0]
    """
    import numpy as np

    if not callable(EI) and not callable(kGA):
        h = np.asarray(h, dtype=float)
        return 12 * EI / (kGA * h * h)
    t, wt = np.polynomial.legendre.leggauss(TAPERED_POINTS)
    points = np.asarray(starts, dtype=float)[:, None] + np.asarray(h, dtype=float)[:, None] * ((t + 1) / 2)[None, :]

    def mean(f):
        return np.broadcast_to(f(points) if callable(f) else float(f), points.shape) @ (wt / 2)

    return 12 * mean(EI) / (mean(kGA) * np.asarray(h, dtype=float) ** 2)


@dataclass(frozen=True)
class TimoshenkoEquation:
    """A uniform Timoshenko beam's frequency equation (the interface of
    :class:`~vibcalc.analysis.continuum.exact.Equation` the working and the answers read)."""

    text: str
    rigid: int
    rigid_words: str
    proof: str
    closed: bool  # pinned–pinned: the quadratic in ω² for each n
    cutoff: float  # ω_c = √(κGA/ρI) [rad/s]
    labels: tuple[str, ...] = ()  # per root: its branch (pinned–pinned) or whether it is above ω_c
    form: str = "timoshenko"
    pinned: tuple[tuple[int, str], ...] = ()  # pinned–pinned: per root its n and branch (bending, shear, cutoff)
    sign: int = 0

    def formula(self):
        """The equation as sympy writes it."""
        if self.closed:
            w, k = sp.Symbol("omega"), sp.Symbol("k_n")
            EI, rhoA, kGA, rhoI = sp.symbols("EI rhoA kGA rhoI")
            return sp.Eq(
                rhoA * rhoI * w**4 - (rhoA * kGA + (EI * rhoA + rhoI * kGA) * k**2) * w**2 + EI * kGA * k**4, 0
            )
        return sp.Eq(sp.Function("Delta")(sp.Symbol("omega")), 0)


def _columns(omega, length: float, EI: float, rhoA: float, kGA: float, rhoI: float, at: float):
    """The four solutions' w/L, ψ, ψ'L and (w' − ψ)κGA L²/EI at x = ``at`` (arrays over ω: (ω, 4 rows, 4))."""
    import numpy as np

    o2 = omega**2
    a = EI * kGA
    b = (EI * rhoA + rhoI * kGA) * o2
    c = rhoA * o2 * (rhoI * o2 - kGA)
    root = omega * np.sqrt(o2 * (EI * rhoA - rhoI * kGA) ** 2 + 4 * EI * kGA**2 * rhoA)  # √(b² − 4ac) > 0
    beta = np.sqrt((b + root) / (2 * a))
    other = np.sqrt(np.abs(c) / (a * beta**2))  # α below the cut-off, α' above (product of the λ² is c/a)
    r = rhoA * o2 / kGA
    q = kGA * length**2 / EI

    def trig(k):
        g = k - r / k
        cs, sn = np.cos(k * at), np.sin(k * at)
        cos_col = [cs / length, -g * sn, -g * k * cs * length, -(r / k) * sn * q]
        sin_col = [sn / length, g * cs, -g * k * sn * length, (r / k) * cs * q]
        return cos_col, sin_col

    def exps(k):
        ca = k + r / k
        e1, e2 = np.exp(-k * at), np.exp(k * (at - length))
        return (
            [e1 / length, -ca * e1, k * ca * e1 * length, (r / k) * e1 * q],
            [e2 / length, ca * e2, k * ca * e2 * length, -(r / k) * e2 * q],
        )

    above = rhoI * o2 > kGA
    first = trig(beta)
    second = np.where(above, np.array(trig(other)), np.array(exps(other)))
    cols = np.array([*first, *second])  # (4 columns, 4 rows, ω)
    return np.moveaxis(cols, -1, 0).transpose(0, 2, 1)  # (ω, rows, columns)


_ROWS = {"clamped": (0, 1), "pinned": (0, 2), "sliding": (1, 3), "free": (2, 3)}  # of w, ψ, ψ'(M), w' − ψ (Q)


def determinant(omega, ends, length: float, EI: float, rhoA: float, kGA: float, rhoI: float):
    """The end conditions' determinant at each ω (columns scaled to their largest entry): zero at a
    natural frequency, continuous on each side of the cut-off frequency."""
    import numpy as np

    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    rows = []
    for end, at in zip(ends, (0.0, length), strict=True):
        values = _columns(omega, length, EI, rhoA, kGA, rhoI, at)
        rows += [values[:, i, :] for i in _ROWS[beam_end(end)]]
    A = np.stack(rows, axis=1)  # (ω, 4, 4)
    A = A / np.max(np.abs(A), axis=1, keepdims=True)
    return np.linalg.det(A)


def pinned_spectrum(count: int, length: float, EI: float, rhoA: float, kGA: float, rhoI: float):
    """The ``count`` lowest (ω, label, n, branch) of a pinned–pinned beam: both branches of the quadratic and
    ω_c, in order.

    >>> [round(w, 6) for w, *_ in pinned_spectrum(2, 1.0, 1.0, 1.0, 1e12, 1e-12)]
    [9.869604, 39.478418]
    """
    out: list[tuple[float, str, int, str]] = [
        (math.sqrt(kGA / rhoI), "second spectrum, n = 0 (w = 0, ψ uniform)", 0, "cutoff")
    ]
    n = 0
    while True:
        n += 1
        low, high = _pinned_pair(n, length, EI, rhoA, kGA, rhoI)
        out += [(low, f"bending, n = {n}", n, "bending"), (high, f"second spectrum, n = {n}", n, "shear")]
        out.sort()
        if len(out) >= count + 2 and low > out[count - 1][0] and high > out[count - 1][0]:
            return out[:count]


def _pinned_pair(n: int, length: float, EI: float, rhoA: float, kGA: float, rhoI: float) -> tuple[float, float]:
    k2 = (n * math.pi / length) ** 2
    A, B, C = rhoA * rhoI, rhoA * kGA + (EI * rhoA + rhoI * kGA) * k2, EI * kGA * k2 * k2
    disc = math.sqrt(B * B - 4 * A * C)
    return math.sqrt(2 * C / (B + disc)), math.sqrt((B + disc) / (2 * A))


def pinned_closed(n: int, branch: str, length, EI, rhoA, kGA, rhoI):
    """ω of a pinned–pinned beam's mode as a sympy expression of the member's values."""
    if branch == "cutoff":
        return sp.sqrt(kGA / rhoI)
    k2 = (n * sp.pi / length) ** 2
    A, B, C = rhoA * rhoI, rhoA * kGA + (EI * rhoA + rhoI * kGA) * k2, EI * kGA * k2**2
    disc = sp.sqrt(B**2 - 4 * A * C)
    return sp.sqrt((B - disc) / (2 * A)) if branch == "bending" else sp.sqrt((B + disc) / (2 * A))


def roots(ends, count: int, upper: float, length: float, EI: float, rhoA: float, kGA: float, rhoI: float, guide):
    """The roots of :func:`determinant` below ``upper``, lowest first, with their brackets: a grid of step a
    64th of the smallest gap of the ``guide`` frequencies (the finest mesh's), on each side of the cut-off."""
    import numpy as np

    from vibcalc.brent import brentq  # scipy's steps without importing scipy.optimize

    cutoff = math.sqrt(kGA / rhoI)
    marks = [0.0, *guide, upper]
    step = min(b - a for a, b in zip(marks, marks[1:], strict=False)) / 64
    if step <= 0 or upper / step > MAX_GRID:
        raise ArithmeticError("the frequencies are too close together for the frequency equation's scan")
    spans = [(upper * 1e-9, min(upper, cutoff * (1 - WINDOW)))]
    if upper > cutoff * (1 + WINDOW):
        spans.append((cutoff * (1 + WINDOW), upper))
    found: list[tuple[float, tuple[float, float]]] = []

    def f(w: float) -> float:
        return float(determinant(w, ends, length, EI, rhoA, kGA, rhoI)[0])

    for lo, hi in spans:
        if hi <= lo:
            continue
        grid = np.linspace(lo, hi, max(3, int(math.ceil((hi - lo) / step)) + 1))
        values = determinant(grid, ends, length, EI, rhoA, kGA, rhoI)
        for i in np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0)[0]:
            a, b = float(grid[i]), float(grid[i + 1])
            if values[i] == 0:
                found.append((a, (a, a)))
                continue
            if values[i + 1] == 0:
                continue  # the next interval's left end
            found.append((float(brentq(f, a, b, xtol=1e-15 * b, rtol=1e-15, maxiter=200)), (a, b)))
    return found


def matched(found: list[float], finest: list[float], errors: tuple[float, ...]) -> str | None:
    """Why the roots do not match the finest mesh's frequencies one to one (None when they do): as many, and
    each at most its element frequency (an upper bound) and within the convergence table's error of it."""
    if len(found) != len(finest):
        return f"the frequency equation has {len(found)} roots where the finite elements count {len(finest)}"
    for n, (r, w, e) in enumerate(zip(found, finest, errors, strict=True), start=1):
        slack = max(100 * e, 1e-8 * w)
        if not (w - slack <= r <= w * (1 + 1e-8)):  # 1e-8: the finest mesh's round-off (its K's condition)
            return f"root {n}, ω = {r:.10g}, is not within {slack:.2g} below the finite elements' {w:.10g}"
    return None


def omega_x(omega: float, length: float, EI: float, rhoA: float) -> float:
    """The Euler–Bernoulli frequency parameter x = βL, β⁴ = ρAω²/EI, of ω (the roots are listed in it)."""
    return length * (rhoA * omega * omega / EI) ** 0.25


def describe(ends, rigid: int, rigid_words: str, cutoff: float, labels: tuple[str, ...], pinned: tuple = ()) -> Any:
    """The equation's text and proof for the working; ``pinned``: a pinned–pinned beam's (n, branch) per root."""
    closed = frozenset(beam_end(e) for e in ends) == {"pinned"}
    counted = (
        "each root matched one to one to the finest mesh's frequencies (upper bounds, within the convergence "
        "table's error), their number the Sturm count of K − σM below σ: none skipped"
    )
    if closed:
        text = "ρAρI ω⁴ − (ρA·kGA + (EI·ρA + ρI·kGA)(nπ/L)²) ω² + EI·kGA (nπ/L)⁴ = 0"
        proof = (
            f"w = sin(nπx/L), ψ = cos(nπx/L): two roots for each n, the bending one and the second spectrum's "
            f"(above ω_c = √(kGA/ρI) = {cutoff:.10g}), and ω_c itself (w = 0, ψ uniform); all listed in order; "
            + counted
        )
    else:
        text = "Δ(ω) = det of the end conditions (Timoshenko) = 0"
        proof = (
            "w = C₁ cos βx + C₂ sin βx + C₃ e^(−αx) + C₄ e^(α(x−L)) below ω_c = √(kGA/ρI) = "
            f"{cutoff:.10g}, C₃ cos α'x + C₄ sin α'x above it (ω_c itself left out of the scan); sign changes of Δ "
            "on a grid finer than the gaps, refined by bisection; " + counted
        )
    return TimoshenkoEquation(text, rigid, rigid_words, proof, closed, cutoff, labels, pinned=pinned)


def end_conditions(omega: float, ends, length: float, EI: float, rhoA: float, kGA: float, rhoI: float):
    """The 4 × 4 end conditions at one ω (rows as in :func:`determinant`, columns not scaled): their null
    vector is a mode's constants in the basis of :func:`fields`."""
    import numpy as np

    rows = []
    for end, at in zip(ends, (0.0, length), strict=True):
        values = _columns(np.array([float(omega)]), length, EI, rhoA, kGA, rhoI, at)[0]
        rows += [values[i, :] for i in _ROWS[beam_end(end)]]
    return np.array(rows)


def fields(omega: float, constants, length: float, EI: float, rhoA: float, kGA: float, rhoI: float):
    """The deflection w(x) and rotation ψ(x) of the ``constants`` (of the basis cos βx, sin βx and
    e^(−αx), e^(α(x − L)) below ω_c, cos α'x, sin α'x above) at ω: two vectorised functions of x."""
    import numpy as np

    c = np.asarray(constants, dtype=float)

    def at(x, row: int):
        x = np.atleast_1d(np.asarray(x, dtype=float))
        values = _columns(np.array([float(omega)]), length, EI, rhoA, kGA, rhoI, x)  # (x, rows, columns)
        return values[:, row, :] @ c

    return (lambda x: length * at(x, 0)), (lambda x: at(x, 1))
