"""One configuration or two: whether two roots of the static equations place the system alike.

Angles are wrapped one by one only where the static equations are periodic in each; a double
pendulum with a torsion spring at its joint is periodic in a and b turned together only, so the
search meets one configuration again at every such turn. :func:`same_configuration` tells them
apart from the equations and the model's geometry, never from the coordinates alone (a bead moved
by 2π along a corrugated track is somewhere else).
"""

from __future__ import annotations

import math
from typing import Any

import sympy as sp

from vibcalc.analysis import support as su

# ``system`` below is the search's NumericStatics (equilibria.newton, which imports this module): typed Any
# so that neither module imports the other both ways


def _configuration(system: Any) -> Any:
    """q -> the numbers that place the system: every point and mass position, every spring's stretch, every
    body's and rotor's orientation (its sine and cosine). Two roots with the same numbers are one
    configuration."""
    from vibcalc import model as m
    from vibcalc.analysis.forms import to_static

    if system.geometry is None:
        ctx = system.ctx
        forms, mech = ctx.forms, ctx.mech
        problem = mech.problem
        exprs: list = [c for p in problem.points for c in p.position.components]
        exprs += [mech.spring_stretch(e) for e in problem.elements_of(m.Spring)]
        for element in problem.elements:
            if isinstance(element, (m.Mass, m.Body)) and isinstance(element.position, m.Vec):
                exprs += list(element.position.components)
            elif isinstance(element, (m.Mass, m.Body)):
                exprs.append(element.position)
            if isinstance(element, (m.Body, m.Rotor)):
                exprs += [sp.sin(element.angle), sp.cos(element.angle)]
        static = [to_static(mech, mech.substitute(e), forms.symbolic) for e in exprs if hasattr(e, "has")]
        internal = [sp.Dummy(f"q{i}") for i in range(system.n)]  # no name of the file can shadow these
        renamed = dict(zip(forms.q, internal))
        ready = [su.numeric_ready(e.xreplace(forms.values).xreplace(renamed)) for e in static]
        system.geometry = su.lambdify_numeric([internal], ready, modules=su.numeric_modules(), docstring_limit=0)
    return system.geometry


def same_configuration(system: Any, r: Any, w: Any) -> bool:
    """Whether the roots r and w are one equilibrium: w is r shifted by whole turns of some coordinates that
    are not wrapped one by one (a and b turned together, where a spring at the joint twists with b - a), the
    static equations are the same function after the shift, and every point, stretch and orientation is
    where it was."""
    import numpy as np

    n = system.n
    if system.ctx is None or not n:
        return False
    turns = (w[:n] - r[:n]) / (2 * math.pi)
    whole = np.round(turns)
    if not np.any(whole) or float(np.max(np.abs(turns - whole))) > 1e-7 * (1.0 + float(np.max(np.abs(w[:n])))):
        return False
    shift = np.concatenate([2 * math.pi * whole, np.zeros(len(w) - n)])
    rng = np.random.default_rng(31)  # fixed: the same test on every run
    with np.errstate(all="ignore"):
        for p in [r, *rng.uniform(-2.0, 2.0, (3, len(w)))]:
            a = np.asarray(system.f(p), dtype=float).ravel()
            b = np.asarray(system.f(p + shift), dtype=float).ravel()
            if not (np.all(np.isfinite(a)) and np.allclose(a, b, rtol=1e-9, atol=1e-9 * (1.0 + np.abs(a).max()))):
                return False
        try:
            here = np.asarray(_configuration(system)(r[:n]), dtype=float).ravel()
            there = np.asarray(_configuration(system)(w[:n]), dtype=float).ravel()
        except (ArithmeticError, TypeError, ValueError, NameError):
            return False
    return bool(np.all(np.isfinite(here)) and np.allclose(here, there, rtol=1e-9, atol=1e-9))
