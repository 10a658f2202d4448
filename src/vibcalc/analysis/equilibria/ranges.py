"""The declared ranges of the coordinates (``coordinates: r > 0``): equilibria outside them are left out.

A spring pendulum in polar coordinates has, besides r = l₀ + mg/k, a root of its static equations at
r = −(l₀ + mg/k), θ = π: the same configuration seen through θ + π, not a second equilibrium. With r declared
positive such a root is no equilibrium of the problem: it is set aside here with the declaration it breaks
(the answers name it in a note), and a problem whose every equilibrium is outside is refused at the declaration.
A root whose side of the bound cannot be decided (a closed form in parameters without values) is kept.
"""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.equilibria.problem import Equilibrium, ExcludedEquilibrium
from vibcalc.errors import VibcalcError

_HOLDS = {">": sp.Gt, ">=": sp.Ge, "<": sp.Lt, "<=": sp.Le}


def inside(declared: m.CoordinateRange, value: sp.Expr, values: dict) -> bool | None:
    """Whether ``value`` (at the parameters' ``values``) is on the declared side of the bound; None when that
    cannot be decided.

    >>> from vibcalc.errors import Span
    >>> r_positive = m.CoordinateRange("r", ">", sp.Integer(0), Span(1, 14, 19))
    >>> inside(r_positive, sp.Float(-0.5981), {}), inside(r_positive, sp.Integer(1), {})
    (False, True)
    """
    at = value.xreplace(values)
    holds = _HOLDS[declared.relation](at, declared.bound)
    if holds is sp.true:
        return True
    if holds is sp.false:
        return False
    return None


def broken_range(problem: m.Problem, eq: Equilibrium, values: dict) -> m.CoordinateRange | None:
    """The first declared range ``eq`` is certainly outside of (None: inside every one, or undecided)."""
    for q, value in eq.values.items():
        coordinate = problem.coordinate(str(q))
        if coordinate is None or coordinate.range is None:
            continue
        if inside(coordinate.range, value, values) is False:
            return coordinate.range
    return None


def within_ranges(
    problem: m.Problem, found: list[Equilibrium], values: dict
) -> tuple[list[Equilibrium], tuple[ExcludedEquilibrium, ...]]:
    """The equilibria inside the declared ranges, and those outside with the range each breaks; refused when
    every one is outside."""
    if not any(c.range is not None for c in problem.coordinates):
        return found, ()
    kept: list[Equilibrium] = []
    excluded: list[ExcludedEquilibrium] = []
    for eq in found:
        broken = broken_range(problem, eq, values)
        if broken is None:
            kept.append(eq)
        else:
            excluded.append(ExcludedEquilibrium(eq, broken))
    if not kept:
        first = excluded[0]
        raise VibcalcError(
            f"no equilibrium lies in the declared range: {outside_text(first, values)}"
            + (f" (and {len(excluded) - 1} more equilibria are outside)" if len(excluded) > 1 else ""),
            first.range.span,
            hint=f"check the declaration '{first.range.text}' and the signs of the springs and loads; without it "
            "every root of the static equations is listed",
            source=problem.source,
        )
    return kept, tuple(excluded)


def value_text(value: sp.Expr, values: dict) -> str:
    """A coordinate's value as the note writes it: its closed form, and its number beside one that is not.

    >>> l0, k = sp.symbols("l0 k", positive=True)
    >>> value_text(-l0 - 1/k, {l0: sp.Float(0.5), k: sp.Integer(100)})
    '-l0 - 1/k = -0.51'
    """
    shown = sp.sstr(value, full_prec=False) if value.has(sp.Float) else sp.sstr(value)
    number = value.xreplace(values)
    if number.is_Number and not value.is_Number:
        return f"{shown} = {float(number):.10g}"
    if value.is_Float:
        return f"{float(value):.10g}"
    return shown


def outside_text(excluded: ExcludedEquilibrium, values: dict | None = None) -> str:
    """ "r = -0.5981 is outside r > 0, declared at line 2"."""
    declared = excluded.range
    value = next(v for q, v in excluded.equilibrium.values.items() if str(q) == declared.name)
    return f"{declared.name} = {value_text(value, values or {})} is outside {declared.text}, declared at line " + str(
        declared.span.line
    )


def enters_as_magnitude(expr: sp.Expr, q: sp.Symbol, roots: list | None = None) -> bool:
    """Whether ``q`` enters ``expr`` through |q|: an ``Abs(q)``, or a root √(q²·…) whose radicand over q² is
    free of q (a distance r·√(sin²θ + cos²θ) in polar coordinates). ``roots``: :func:`magnitudes` of ``expr``,
    when asked for several coordinates.

    >>> r, theta = sp.symbols("r theta", real=True)
    >>> enters_as_magnitude((sp.sqrt(r**2 * sp.sin(theta) ** 2 + r**2 * sp.cos(theta) ** 2) - 1) ** 2, r)
    True
    >>> enters_as_magnitude(sp.sqrt(r**2 + 1), r)
    False
    """
    for atom in magnitudes(expr) if roots is None else roots:
        if isinstance(atom, sp.Abs):
            if atom.args[0] == q:
                return True
        elif atom.base.has(q) and not sp.expand(atom.base / q**2).has(q):
            return True
    return False


def magnitudes(expr: sp.Expr) -> list:
    """The ``Abs`` and the square roots (any power with a half-integer exponent) in ``expr``."""
    return [a for a in expr.atoms(sp.Abs, sp.Pow) if isinstance(a, sp.Abs) or (a.exp.is_Rational and a.exp.q == 2)]


def undeclared_signs(problem: m.Problem, forms, equilibria) -> tuple[str, ...]:
    """The coordinates without a declared range that are negative at an equilibrium listed and enter the
    potential as |q|: a length written in polar coordinates, whose negative roots a declaration
    ``r > 0`` would leave out (the answers suggest it)."""
    negative = []
    for q in forms.q:
        coordinate = problem.coordinate(str(q))
        if coordinate is None or coordinate.range is not None:
            continue
        for eq in equilibria:
            value = eq.values.get(q, sp.Integer(0)).xreplace(forms.values)
            if value.is_Number and value < 0:
                negative.append(q)
                break
    if not negative:
        return ()
    roots = magnitudes(forms.potential)  # once: a long V is walked once, not once per coordinate
    return tuple(str(q) for q in negative if enters_as_magnitude(forms.potential, q, roots))
