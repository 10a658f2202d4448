"""A tapered member: its properties as functions of the position x (checked positive along the whole
span, else a refusal at the property), and the Rayleigh quotient of a stated trial function, an upper
bound of ω₁ independent of the finite elements (here 4.3258 above ω₁ = 4.3152, the finite elements' and a
Ritz series' value).

>>> from vibcalc.lang.build import load
>>> p = load("beam b length 1 EI=1-x/2 rhoA=1-x/2 ends clamped free")
>>> stiffness, mass = profiles(p.members[0], p.values)
>>> round(float(stiffness(0.5)), 6), round(rayleigh(p.members[0], 1.0, stiffness, mass, ()).omega, 4)
(0.75, 4.3258)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.errors import PhysicsError, Source, codes

CHECKS = 4001  # points along the span at which a property must be positive (and the Gauss points of every mesh)


@dataclass(frozen=True)
class Rayleigh:
    """R = (∫ k φ'ᵖ² dx + Σ kᵢ φ(xᵢ)²) / (∫ m φ² dx + Σ Mᵢ φ(xᵢ)²) of the ``trial`` function (p = 1 for a
    string, rod or shaft, 2 for a beam): ω₁ ≤ √R (``omega``) for any trial that meets the held ends."""

    trial: str
    quotient: float
    omega: float


def profiles(
    member: m.Member, values: dict, source: Source | None = None, shear: bool = False
) -> tuple[Callable, Callable]:
    """The member's stiffness and mass per length as vectorised functions of x (``shear``: a Timoshenko
    beam's κGA and ρI), each checked finite and positive at :data:`CHECKS` points along the span (a
    PhysicsError at the property otherwise)."""
    import numpy as np

    from vibcalc.analysis.support import lambdify_numeric
    from vibcalc.lang.members import POSITION

    length = float(member.length.xreplace(values))
    grid = np.linspace(0.0, length, CHECKS)
    out = []
    spans = member.shear_spans if shear else member.property_spans
    for i, (name, expr) in enumerate(member.shear if shear else member.properties):
        span = spans[i] if spans else member.span
        value = expr.xreplace(values) if values else expr
        missing = value.free_symbols - {POSITION}
        if missing:
            raise PhysicsError(
                f"{name} of the {member.kind} '{member.name}' needs a value for "
                + ", ".join(sorted(str(s) for s in missing)),
                span,
                hint="give the parameters values (in the file or with --set): the frequencies are numbers",
                source=source,
                code=codes.PHYSICS,
            )
        f = lambdify_numeric([POSITION], value)

        def along(s, f=f):
            s = np.asarray(s, dtype=float)
            with np.errstate(all="ignore"):
                return np.broadcast_to(np.asarray(f(s), dtype=float), s.shape)

        numbers = along(grid)
        bad = np.flatnonzero(~np.isfinite(numbers) | (numbers <= 0))
        if bad.size:
            at = float(grid[bad[0]])
            shown = f"{numbers[bad[0]]:g}" if np.isfinite(numbers[bad[0]]) else "not a finite number"
            raise PhysicsError(
                f"{name} of the {member.kind} '{member.name}' is {shown} at x = {at:g}: it must be positive "
                f"along the whole span (0 to {length:g})",
                span,
                hint="a tapered member's stiffness and mass per length stay positive from end to end "
                "(a taper to zero at an end has no finite-element answer here)",
                source=source,
                code=codes.PHYSICS,
            )
        out.append(along)
    return out[0], out[1]


def rayleigh(
    member: m.Member, length: float, stiffness: Callable, mass: Callable, carried: tuple, rotary: Callable | None = None
) -> Rayleigh | None:
    """The Rayleigh quotient of the uniform member's first mode with the same ends (it meets every end
    condition), by 64 panels of 12-point Gauss–Legendre; None where the member has rigid-body modes
    (the trial is then not orthogonal to them and bounds nothing). ``rotary``: a Timoshenko beam's ρI(x),
    the trial pair w = φ, ψ = φ' (no shear strain, and ψ meets the ends that hold it), so the quotient is
    ∫EI φ''² / (∫ρA φ² + ∫ρI φ'²), again an upper bound of ω₁."""
    import numpy as np

    from vibcalc.analysis.continuum.exact import WAVE
    from vibcalc.analysis.continuum.fields import uniform_mode

    trial = uniform_mode(member.kind, member.ends, length)
    t, w = np.polynomial.legendre.leggauss(12)
    edges = np.linspace(0.0, length, 65)
    h = np.diff(edges)
    points = (edges[:-1, None] + (t[None, :] + 1) * h[:, None] / 2).ravel()
    weights = (w[None, :] * h[:, None] / 2).ravel()
    order = 1 if member.kind in WAVE else 2
    top = float(np.sum(weights * stiffness(points) * trial(points, order) ** 2))
    bottom = float(np.sum(weights * mass(points) * trial(points) ** 2))
    if rotary is not None:
        bottom += float(np.sum(weights * rotary(points) * trial(points, 1) ** 2))
    for kind, value, at in carried:  # a beam's disc: J φ'² (a rotary inertia on the slope)
        phi = float(trial(np.array([at]), 1 if kind == "disc" and order == 2 else 0)[0])
        if kind == "spring":
            top += value * phi**2
        else:
            bottom += value * phi**2
    quotient = top / bottom
    ends = f"{member.ends[0]}–{member.ends[1]}"
    words = f"the first mode of the uniform {ends} {member.kind}" + (" (φ'' in the numerator)" if order == 2 else "")
    if rotary is not None:
        words = f"w = φ, ψ = φ' (no shear strain), φ the first mode of the uniform {ends} Euler–Bernoulli beam"
    return Rayleigh(words, quotient, math.sqrt(quotient))


def largest_ratio(top: Any, bottom: Any, length: float) -> float:
    """max top/bottom along the span (numbers, or functions of x sampled at the tapered checks' points)."""
    if not callable(top) and not callable(bottom):
        return float(top) / float(bottom)
    import numpy as np

    x = np.linspace(0.0, length, CHECKS)
    return float(np.max(along(top, x) / along(bottom, x)))


def along(value: Any, x) -> Any:
    """A property at the points x: a function of x evaluated there, or a number broadcast."""
    import numpy as np

    return np.broadcast_to(value(x) if callable(value) else float(value), x.shape)
