"""The working of the model: constraints and reduction, the elements, T, V, D and L."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.mechanics import Energies, Mechanics, Reduction, tidy
from vibcalc.steps import Labelled, Step, dotted, symbol_text
from vibcalc.working.shown import shown_energy

if TYPE_CHECKING:
    from vibcalc import model as m


def _plural(n: int, word: str) -> str:
    return f"{word}{'s' * (n != 1)}"


CONSTRAINT_NAMES = ("g", "f", "h", "Phi")


def constraint_name(problem: m.Problem) -> str:
    """The letter of the constraint function (g = 0, λ ∂g/∂q) in the working: the first of g, f, h, Φ that
    no parameter, coordinate or symbol of the problem uses (g is often gravity), else g_c."""
    used = {p.name for p in problem.parameters} | {c.name for c in problem.coordinates}
    for c in problem.constraints:
        used |= {str(s) for s in (c.lhs - c.rhs).free_symbols}
    return next((name for name in CONSTRAINT_NAMES if name not in used), "g_c")


# ---- one function per stage, from its plain results -------------------------------------------


def constraint_steps(problem: m.Problem, reduction: Reduction) -> list[Step]:
    """Coordinates and constraints, what they eliminate, the generalized coordinates."""
    n, mm = len(problem.coordinates), len(problem.constraints)
    names = ", ".join(symbol_text(c.name) for c in problem.coordinates)
    s = reduction.degrees_of_freedom
    steps = [
        Step(
            "Coordinates and constraints",
            [sp.Eq(c.lhs, c.rhs) for c in problem.constraints],
            f"n = {n} {_plural(n, 'coordinate')} ({names}), m = {mm} holonomic {_plural(mm, 'constraint')}: "
            f"s = n − m = {s} {_plural(s, 'degree')} of freedom",
            "constraints",
        )
    ]
    steps += parametrization_steps(problem, reduction)
    if reduction.eliminated:
        steps.append(
            Step(
                "Eliminated by substitution",
                [sp.Eq(k, v) for k, v in reduction.eliminated.items()],
                "each explicit constraint removes its dependent coordinate",
                "constraints",
            )
        )
    # the step's title and its list name the coordinates; the explanation says what they are, once
    if reduction.implicit:
        count = len(reduction.implicit)
        explanation = f"the coordinates kept, tied by {count} {_plural(count, 'constraint')} with " + (
            "a Lagrange multiplier λ" if count == 1 else "Lagrange multipliers"
        )
    else:
        explanation = _independent(problem, reduction)
    explanation += _declared_signs(reduction.generalized)
    steps.append(
        Step("Generalized coordinates", [sp.Symbol(c.name) for c in reduction.generalized], explanation, "constraints")
    )
    return steps


_SIGN_WORDS = {
    "positive": "positive",
    "nonnegative": "not negative",
    "negative": "negative",
    "nonpositive": "not positive",
}


def _declared_signs(coordinates) -> str:
    """ "; r > 0 as declared on line 2: r is taken positive in the algebra" for each coordinate declared with a
    sign (its equilibria outside the range are left out); "" for none."""
    said = ""
    for c in coordinates:
        if c.range is None:
            continue
        sign = next((_SIGN_WORDS[a] for a in c.assumptions if a in _SIGN_WORDS), None)
        taken = f": {c.name} is taken {sign} in the algebra" if sign else ""
        said += f"; {c.range.text} as declared on line {c.range.span.line}{taken}"
    return said


def no_motion(reduction: Reduction) -> bool:
    """Whether the constraints fix every coordinate: they eliminate them, or tie those kept by as many implicit
    constraints as there are of them (s = n − m = 0), so nothing can move."""
    return bool(reduction.coordinates) and reduction.degrees_of_freedom == 0


NO_MOTION = (
    "the constraints fix every coordinate: 0 degrees of freedom, so there is no motion to analyse: no equation "
    "of motion, no equilibrium to classify, no natural frequency or mode"
)
PRESCRIBED = (
    "the constraints prescribe every coordinate as a function of time: 0 degrees of freedom, so there is no free "
    "motion to analyse: no equation of motion, no equilibrium to classify, no natural frequency or mode"
)


def no_motion_reason(fixed) -> str:
    """Why a system that cannot move is not analysed: :data:`NO_MOTION`, or :data:`PRESCRIBED` where the
    equations that hold it (:func:`fixed_equations`) depend on time (``constraint x = sin(t)``: it moves, but
    as written, with nothing left free).

    >>> no_motion_reason([sp.Eq(sp.Symbol("x"), sp.sin(sp.Symbol("t")))]) == PRESCRIBED
    True
    """
    moving = any(s.name == "t" for eq in fixed for s in eq.free_symbols)
    return PRESCRIBED if moving else NO_MOTION


def no_motion_steps(reduction: Reduction) -> list[Step]:
    """Where the constraints fix every coordinate: their values, and that nothing is left to analyse."""
    fixed = list(fixed_equations(reduction))
    return [Step("No motion", fixed, no_motion_reason(fixed), "constraints")]


def fixed_equations(reduction: Reduction) -> tuple:
    """Where a system that cannot move is held: each eliminated coordinate's value, then each implicit
    constraint in the coordinates kept (y² − 4 = 0 once x = 1 is put into x² + y² = 5)."""
    names = {q: sp.Symbol(q.func.__name__) for q in (*reduction.eliminated, *_kept(reduction))}
    fixed = [sp.Eq(names[q], value.xreplace(names), evaluate=False) for q, value in reduction.eliminated.items()]
    return (*fixed, *(sp.Eq(g.xreplace(names), 0) for g, _ in reduction.implicit))


def _kept(reduction: Reduction) -> set:
    from vibcalc.mechanics import applied_functions

    return set().union(*(applied_functions(g) for g, _ in reduction.implicit))


def _circle(g, coordinates) -> tuple | None:
    """(x, y, a, b, R) when g = (x − a)² + (y − b)² − R² in two coordinates x, y, else None."""
    from vibcalc.mechanics import applied_functions

    moving = sorted(applied_functions(g), key=str)
    if len(moving) != 2:
        return None
    x, y = moving
    X, Y = sp.Dummy("x", real=True), sp.Dummy("y", real=True)
    try:
        poly = sp.Poly(sp.expand(g.xreplace({x: X, y: Y})), X, Y)
    except sp.PolynomialError:
        return None
    if poly.total_degree() != 2:
        return None
    c = poly.coeff_monomial(X**2)
    if c == 0 or poly.coeff_monomial(Y**2) != c or poly.coeff_monomial(X * Y) != 0:
        return None
    a, b = -poly.coeff_monomial(X) / (2 * c), -poly.coeff_monomial(Y) / (2 * c)
    R2 = sp.expand(a**2 + b**2 - poly.coeff_monomial(1) / c)
    if R2.free_symbols & {X, Y} or R2.is_positive is not True:
        return None
    return x, y, a, b, sp.sqrt(R2)


def _independent(problem: m.Problem, reduction: Reduction) -> str:
    """Why the generalized coordinates are independent: no holonomic constraint, or each one eliminated
    a coordinate; velocity constraints tie only the speeds."""
    s, eliminated = reduction.degrees_of_freedom, len(reduction.eliminated)
    left = "one coordinate for the one degree of freedom" if s == 1 else "one coordinate for each degree of freedom"
    if not eliminated:
        text = f"independent: no holonomic constraint ties them: {left}"
    else:
        order = [c.name for c in problem.coordinates]
        gone = sorted(
            (str(getattr(q, "func", q)) for q in reduction.eliminated),
            key=lambda n: (n not in order, order.index(n) if n in order else 0, n),
        )
        names = [symbol_text(n) for n in gone]
        shown = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
        which = "the holonomic constraint" if eliminated == 1 else f"the {eliminated} holonomic constraints"
        text = f"independent: {which} eliminated {shown}, leaving {left}"
    rows = sum(len(c.rows) for c in problem.velocity_constraints)
    if rows:
        text += (
            f"; {rows} velocity-constraint {_plural(rows, 'row')} {'ties' if rows == 1 else 'tie'} the speeds, "
            f"not the coordinates: {s - rows} independent {_plural(s - rows, 'speed')}"
        )
    return text


def parametrization_steps(problem: m.Problem, reduction: Reduction) -> list[Step]:
    """One implicit constraint tying two coordinates to a circle: the note's Example 1 parametrization
    x = R cos φ, y = R sin φ, and what vibcalc keeps instead (x, y, and the constraint with a multiplier)."""
    if len(reduction.implicit) != 1:
        return []
    g, _ = reduction.implicit[0]
    circle = _circle(g, reduction.generalized)
    if circle is None:
        return []
    x, y, a, b, R = circle
    phi = sp.Symbol("phi")
    name = constraint_name(problem)
    letter = symbol_text(name)
    xs, ys = sp.Symbol(x.func.__name__), sp.Symbol(y.func.__name__)
    return [
        Step(
            "Parametrization",
            [
                sp.Eq(xs, a + R * sp.cos(phi)),
                sp.Eq(ys, b + R * sp.sin(phi)),
                sp.Eq(sp.Symbol(name), g.xreplace({x: xs, y: ys})),
            ],
            "the constraint holds for every φ: one "
            "coordinate, φ, describes the motion (1 degree of freedom, as in the note's Example 1); vibcalc keeps "
            f"{symbol_text(str(xs))} and {symbol_text(str(ys))} instead and the constraint {letter} = 0 with a "
            f"Lagrange multiplier λ, whose force λ ∂{letter}/∂q enters Lagrange's equations",
            "constraints",
        )
    ]


def element_steps(mech: Mechanics) -> list[Step]:
    """T and V element by element, as the note writes them before summing: ½ m (ẋ² + ẏ²), ½ k (r − l₀)²."""
    t = mech.t
    from vibcalc import model as m

    parts = mech.inertial_parts
    # a body gives two terms (its centre's translation, then its rotation): each label says which
    last = {id(part.element): i for i, part in enumerate(parts)}

    def label(i: int) -> str:
        element = parts[i].element
        if isinstance(element, m.RigidBody):  # its two formulas already differ, and its line is long (LaTeX page)
            return f"{element.text} (½ m v_G·v_G)"
        if not isinstance(element, m.Body):
            return element.text
        if last[id(element)] != i:
            return f"{element.text} (translation: ½ m v_G·v_G)"
        angle = element.angle
        from sympy.core.function import AppliedUndef

        name = (
            str(angle)
            if isinstance(angle, sp.Symbol)
            else angle.func.__name__
            if isinstance(angle, AppliedUndef)
            else ""
        )
        rate = dotted(name) if name else "ω"
        return f"{element.text} (rotation: ½ I_G {rate}²)"

    kinetic = [
        Labelled(label(i), tidy(part.weight * sum(c.diff(t) ** 2 for c in part.components) / 2, mech.deadline))
        for i, part in enumerate(parts)
    ]
    kinetic += [
        Labelled(
            term.element.text + " (½ ω·I_G·ω)" if isinstance(term.element, m.RigidBody) else term.element.text,
            term.expr,
        )
        for term in mech.kinetic_terms
    ]
    potential = [Labelled(_potential_label(term), shown_energy(term.expr)) for term in mech.potential_terms]
    steps = []
    if len(kinetic) > 1:
        steps.append(Step("Kinetic energy of each element", kinetic, "then summed: T = Σ T_i", "energies"))
    if len(potential) > 1:
        steps.append(Step("Potential energy of each element", potential, "then summed: V = Σ V_i", "energies"))
    return steps


def _potential_label(term) -> str:
    """The statement a term of V comes from; gravity's terms (one for each mass) also name their mass:
    "gravity g (on mass m at P)"."""
    if term.acts_on is None:
        return term.element.text
    return f"{term.element.text} (on {term.acts_on.text})"


def energies_by_element(mech: Mechanics) -> list[Step]:
    """Each element's T before the total T, each element's V before the total V."""
    totals = energy_steps(mech.energies, [q.func.__name__ for q in mech.q])
    parts = {step.title.split(" of ")[0]: step for step in element_steps(mech)}
    out = []
    for step in totals:
        if step.title in parts:
            out.append(parts[step.title])
        out.append(step)
    return out


def energy_steps(energies: Energies, coordinates: Iterable[str]) -> list[Step]:
    """T, V, D (if any), Q (if any) and L = T − V."""
    T, V, D = sp.Symbol("T"), sp.Symbol("V"), sp.Symbol("D")
    steps = [
        Step(
            "Kinetic energy",
            sp.Eq(T, shown_energy(energies.kinetic_energy)),
            "T = Σ ½ m v² + Σ ½ I φ̇² (+ terms written out)",
            "energies",
        ),
        Step(
            "Potential energy",
            sp.Eq(V, shown_energy(energies.potential_energy)),
            "gravity, springs, torsion springs, cables and written-out terms",
            "energies",
        ),
    ]
    if energies.dissipation != 0:
        steps.append(
            Step(
                "Rayleigh dissipation function", sp.Eq(D, energies.dissipation_tidied), "D = Σ c/2 (rate)²", "energies"
            )
        )
    if any(f != 0 for f in energies.generalized_forces):
        steps.append(
            Step(
                "Generalized forces",
                [sp.Eq(sp.Symbol(f"Q_{name}"), f) for name, f in zip(coordinates, energies.generalized_forces)],
                "Q_i = Σ F ∂x/∂q_i (virtual work of the non-conservative forces)",
                "energies",
            )
        )
    steps.append(Step("Lagrangian", sp.Eq(sp.Symbol("L"), shown_energy(energies.lagrangian)), "L = T − V", "energies"))
    return steps
