"""Moving supports: the points that move with t alone, and the static forms with them at their mean.

The equilibrium search (:class:`~vibcalc.analysis.Analysis`) vibrates about the mean position of a support
moving harmonically; the excitation (:mod:`~vibcalc.analysis.response.excitation`) is its motion about it.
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
