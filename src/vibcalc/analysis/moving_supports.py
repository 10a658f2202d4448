"""Moving supports: the points that move with t alone, and the static forms with them at their mean.

The equilibrium search (:class:`~vibcalc.analysis.Analysis`) vibrates about the mean position of a support
moving harmonically; the excitation (:mod:`~vibcalc.analysis.response.excitation`) is its motion about it.
``verify`` simulates the free vibration with the supports held there (:func:`support_arguments`,
:func:`held_still`).
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from vibcalc.analysis.forms import StaticForms


def support_points(problem: Any, t: sp.Symbol) -> list:
    """(point, components) of the points that move with t and hold no coordinate: moving supports."""
    moving = []
    coordinates = {c.symbol for c in problem.coordinates}
    for point in problem.points:
        comps = point.position.components if hasattr(point.position, "components") else (point.position,)
        if any(hasattr(c, "has") and c.has(t) for c in comps):
            if not any(c.has(*coordinates) for c in comps if hasattr(c, "has")):
                moving.append((point, comps))
    return moving


def mean_forms(forms: StaticForms, problem: Any) -> StaticForms | None:
    """The forms with the moving supports held at their mean positions (None without moving supports).

    A support ``point S = (Y*cos(w*t), 0)`` moves the static equations with t: the equilibrium to vibrate
    about is the one of the mean support (every sin and cos of t alone replaced by its mean, 0), and the
    motion about it is the excitation. The energies stay the file's own (a spring's natural length is the
    one of the file's reference configuration); the analysis then checks that Lagrange's equations
    linearized there have constant M, C, K (else it refuses).
    """
    from dataclasses import fields, replace

    t = forms.t
    if not support_points(problem, problem.time):
        return None
    q = set(forms.q)
    mapping: dict = {}

    def collect(value: Any) -> None:
        if isinstance(value, (tuple, list)):
            for v in value:
                collect(v)
        elif hasattr(value, "atoms"):
            for f in value.atoms(sp.sin, sp.cos):
                if f.has(t) and not f.free_symbols & q:
                    mapping[f] = sp.Integer(0)

    def still(value: Any) -> Any:
        if isinstance(value, tuple):
            return tuple(still(v) for v in value)
        if isinstance(value, dict):
            return {k: still(v) for k, v in value.items()}
        return value.xreplace(mapping) if hasattr(value, "xreplace") else value

    changed: tuple[str, ...] = ("inertial", "kinetic_user", "T0", "linear_b", "potential", "dissipation")
    changed += ("static_loads", "forces", "gradient", "hessian", "jacobians")
    for name in changed:
        collect(getattr(forms, name))
    if not mapping:
        return None
    names = {f.name for f in fields(forms)}
    return replace(forms, **{name: still(getattr(forms, name)) for name in changed if name in names})


def support_arguments(problem: Any) -> frozenset:
    """The arguments (``w*t``) of the sin and cos that move the supports: those in a term free of the
    coordinates of a position (a point, an element's end, a spring's stretch, a damper's rate), and
    those in an energy term written out with t. A turning frame's sin and cos multiply coordinates
    (``x*cos(Omega*t)``) and are not among them; a force's are not either (the free vibration leaves
    the forces that depend on t out anyway).

    >>> from vibcalc.lang.build import load
    >>> sorted(map(str, support_arguments(load(
    ...     "coordinates: x\\nparameters: m, k, Y, w\\npoint S = (Y*cos(w*t), 0)\\nmass m at (x, 0)\\n"
    ...     "spring k between S and (x, 0) along (1, 0)"))))
    ['t*w']
    """
    from vibcalc import model as m

    t = problem.time
    coordinates = {c.symbol for c in problem.coordinates}
    found: set = set()

    def harmonic(expr: Any) -> None:
        for f in expr.atoms(sp.sin, sp.cos):
            if f.has(t) and not f.has(*coordinates):
                found.add(f.args[0])

    def position(value: Any) -> None:
        for c in value.components if isinstance(value, m.Vec) else (value,):
            if hasattr(c, "has") and c.has(t):
                for term in sp.Add.make_args(sp.expand(c)):
                    if not term.has(*coordinates):
                        harmonic(term)

    for point in problem.points:
        position(point.position)
    for element in problem.elements:
        if isinstance(element, m.EnergyTerm):
            if element.expr.has(t):
                harmonic(element.expr)
            continue
        if isinstance(element, (m.Force, m.Moment)):
            continue
        for name, value in vars(element).items():
            if name in ("force", "span", "text"):
                continue
            if isinstance(value, m.Vec) or isinstance(value, sp.Expr):
                position(value)
    return frozenset(found)


def held_still(expr: Any, arguments: frozenset) -> Any:
    """``expr`` with every sin and cos of these arguments at its mean, 0: a support moving as
    ``Y*cos(w*t)`` held at its mean position, at rest (its velocity and acceleration are sin and cos of
    the same argument), where :func:`mean_forms` holds it for the equilibrium.

    >>> w, t, Y = sp.symbols("w t Y")
    >>> held_still(1 + Y*sp.cos(w*t) - Y*w*sp.sin(w*t), frozenset({w*t}))
    1
    """
    if not arguments or not hasattr(expr, "atoms"):
        return expr
    mapping = {f: sp.Integer(0) for f in expr.atoms(sp.sin, sp.cos) if f.args[0] in arguments}
    return expr.xreplace(mapping) if mapping else expr
