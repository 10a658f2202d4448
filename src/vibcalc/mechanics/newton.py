"""The force method: Newton's equation from the free-body forces, checked against Lagrange's.

For one degree of freedom q, each particle's equation m r̈ = ΣF (and each
rotor's I θ̈ = ΣM about its fixed axle) is projected on the direction in
which the particle moves when q does, ∂r/∂q — d'Alembert's principle, the
virtual-work form of Newton's law:

    Σ m r̈·∂r/∂q + Σ I θ̈ ∂θ/∂q = Σ F·∂r/∂q + Σ M ∂θ/∂q.

The forces are drawn from the elements as forces (a spring pulls with k·e
along its line, gravity is m·g downward, a damper resists with c·ė), never
from T or V, and the accelerations are the positions differentiated twice,
so the result is an independent check of Lagrange's equation: the two are
compared by sympy (their difference simplified to 0 within the run's
deadline) and said to agree only when that succeeds. The forces of
eliminated constraints (a rope's tension, a rod's thrust) do no virtual
work and drop out of the projection, as in the lecture note's Solution 2.

Not available (with the reason): more than one degree of freedom, rigid
bodies with a centre and an inertia (their Euler equation and any rolling
contact force are not drawn here), constraints kept with multipliers,
cables, and energy terms written out in the file (no force to draw).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from vibcalc import model as m
from vibcalc.mechanics.energies import Mechanics, vector_components, vector_norm
from vibcalc.mechanics.tidy import tidy


@dataclass(frozen=True)
class ForceTerm:
    """One element's part of Newton's equation, projected on δq."""

    element: str  # the statement, as written
    kind: str  # "inertia" or "force"
    projected: sp.Expr  # m r̈·∂r/∂q, or F·∂r/∂q
    what: str = "F·∂r/∂q"  # how the term is made: m·r̈·∂r/∂q, I·φ̈·∂φ/∂q, F·∂r/∂q, M·∂φ/∂q


@dataclass(frozen=True)
class ForceMethod:
    """Newton's equation along q and whether it equals Lagrange's (``agrees`` None: not decided)."""

    available: bool
    reason: str = ""  # why the cross-check is not available
    coordinate: str = ""
    terms: tuple[ForceTerm, ...] = ()
    equation: sp.Eq | None = None  # Σ inertia = Σ forces
    agrees: bool | None = None
    how: str = ""


def _unavailable(reason: str) -> ForceMethod:
    return ForceMethod(False, reason)


REFUSED = {
    m.Body: "it has a rigid body with a centre and an inertia (its Euler equation and any rolling contact "
    "force are not drawn here)",
    m.Cable: "it has a cable, whose tension acts only while it is taut",
    m.EnergyTerm: "it has an energy term written out in the file, which has no force to draw",
}


WHAT = {
    m.Mass: "m·r̈·∂r/∂q",
    m.Rotor: "I·φ̈·∂φ/∂q",
    m.Torsion: "M·∂φ/∂q",
    m.Moment: "M·∂φ/∂q",
}


def _dot(a, b) -> sp.Expr:
    return sp.Add(*[x * y for x, y in zip(a, b)])


def _line(a, b, along) -> tuple[tuple, tuple, sp.Expr]:
    """(a, b components, unit vector along the line) of a spring or damper between a and b."""
    if not isinstance(a, m.Vec) and not isinstance(b, m.Vec):  # along one line: the signed length b − a
        return (a,), (b,), (sp.Integer(1),)
    a_c, b_c = vector_components(a), vector_components(b)
    dim = max(len(a_c), len(b_c))
    a_c = a_c or (0,) * dim
    b_c = b_c or (0,) * dim
    if along is not None:
        u = along.components
        unit = tuple(c / vector_norm(u) for c in u)
    else:
        diff = tuple(bb - aa for aa, bb in zip(a_c, b_c))
        length = vector_norm(diff)
        unit = tuple(d / length for d in diff)
    return a_c, b_c, unit


def force_method(mech: Mechanics) -> ForceMethod:
    """Newton's equation from the free-body forces along the one generalized coordinate, checked
    against Lagrange's equation (see the module's text).

    >>> from vibcalc.lang.build import load
    >>> text = "coordinates: x\\nparameters: m, k, g\\nmass m at x\\nspring k stretch x\\ngravity g along x"
    >>> fm = force_method(Mechanics(load(text)))
    >>> fm.equation, fm.agrees
    (Eq(m*Derivative(x(t), (t, 2)), g*m - k*x(t)), True)
    """
    problem = mech.problem
    reduction = mech.reduction
    if reduction.implicit:
        return _unavailable("a constraint is kept with a multiplier: its force is unknown, not a free-body force")
    if len(mech.q) != 1:
        return _unavailable(f"it has {len(mech.q)} degrees of freedom (the cross-check is for one)")
    for element in problem.elements:
        for kind, reason in REFUSED.items():
            if isinstance(element, kind):
                return _unavailable(reason)
    q, t = mech.q[0], mech.t
    sub = mech.substitute

    def moves(position) -> sp.Expr:  # ∂r/∂q of a scalar position
        return sub(position).diff(q)

    terms: list[ForceTerm] = []

    def add(element: m.Element, kind: str, value) -> None:
        value = tidy(sp.expand(value), mech.deadline) if value != 0 else sp.Integer(0)
        if value != 0:
            terms.append(ForceTerm(element.text, kind, value, WHAT.get(type(element), "F·∂r/∂q")))

    gravity = mech.gravity
    for element in problem.elements:
        if isinstance(element, m.Mass):
            r = mech.substitute_all(vector_components(element.position))
            if not r:
                continue
            add(element, "inertia", element.mass * _dot([c.diff(t, 2) for c in r], [c.diff(q) for c in r]))
            if gravity is not None:
                if isinstance(element.position, m.Vec):
                    down = mech.down(len(r))
                    if down is not None:
                        add(gravity, "force", element.mass * gravity.g * _dot(down, [c.diff(q) for c in r]))
                elif gravity.line_axis is not None:
                    sign = -1 if gravity.line_axis.could_extract_minus_sign() else 1
                    add(gravity, "force", sign * element.mass * gravity.g * r[0].diff(q))
        elif isinstance(element, m.Rotor):
            angle = sub(element.angle)
            add(element, "inertia", element.inertia * angle.diff(t, 2) * angle.diff(q))
        elif isinstance(element, m.Spring):
            if element.stretch is not None:  # the spring pulls back on what stretches it: −k·s along δs
                s = sub(element.stretch)
                add(element, "force", -element.stiffness * s * s.diff(q))
                continue
            a_c, b_c, unit = _line(element.a, element.b, element.along)
            stretch = sub(mech.spring_stretch(element))
            pull = tuple(-element.stiffness * stretch * u for u in unit)  # on b; on a the opposite
            b_moves = [sub(c).diff(q) for c in b_c]
            a_moves = [sub(c).diff(q) for c in a_c]
            add(element, "force", sub(_dot(pull, b_moves) - _dot(pull, a_moves)))
        elif isinstance(element, m.Torsion):
            angle = sub(element.angle)
            add(element, "force", -element.stiffness * angle * angle.diff(q))
        elif isinstance(element, m.Damper):
            if element.rate is not None:
                rate = sub(element.rate)
                add(element, "force", -element.coefficient * rate * rate.diff(q.diff(t)))
                continue
            a_c, b_c, unit = _line(element.a, element.b, element.along)
            separation = [sub(bb) - sub(aa) for aa, bb in zip(a_c, b_c)]
            unit_q = [sub(u) for u in unit]
            closing = _dot([c.diff(t) for c in separation], unit_q)  # ė along the line
            push = [-element.coefficient * closing * u for u in unit_q]
            add(element, "force", _dot(push, [c.diff(q) for c in separation]))
        elif isinstance(element, m.Force):
            add(element, "force", sub(element.amplitude) * moves(element.coordinate.symbol))
        elif isinstance(element, m.PointForce):
            forces = mech.substitute_all(vector_components(element.force))
            point = mech.substitute_all(vector_components(element.point))
            add(element, "force", _dot(forces, [c.diff(q) for c in point]))
        elif isinstance(element, m.Moment):
            add(element, "force", sub(element.moment) * moves(element.angle))
    inertia = sp.Add(*[x.projected for x in terms if x.kind == "inertia"])
    forces = sp.Add(*[x.projected for x in terms if x.kind == "force"])
    equation = sp.Eq(tidy(inertia, mech.deadline), tidy(forces, mech.deadline))
    lagrange = mech.equations_of_motion[0]
    difference = (inertia - forces) - (lagrange.lhs - lagrange.rhs)
    name = reduction.generalized[0].name
    if sp.expand(difference) == 0:
        agrees, how = True, "their difference simplifies to 0"
    else:
        limit = mech.deadline.limits.simplify_ops
        result, ok = mech.deadline.attempt_within(sp.count_ops(difference), limit, sp.simplify, difference)
        if ok and result == 0:
            agrees, how = True, "their difference simplifies to 0"
        elif ok:
            agrees, how = False, f"their difference simplifies to {sp.sstr(result)}, not 0"
        else:
            agrees, how = None, "sympy could not decide whether their difference is 0 (too large, or no algorithm)"
    return ForceMethod(True, "", name, tuple(terms), equation, agrees, how)
