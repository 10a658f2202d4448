"""The force method beside Lagrange's: Newton's equation from the free-body forces (issue 9, item 11)."""

from __future__ import annotations

from vibcalc.mechanics import Mechanics
from vibcalc.steps import Labelled, Step, symbol_text

TITLE = "Force method (cross-check)"


def force_method_steps(mech: Mechanics) -> list[Step]:
    """Each element's force projected on δq, Newton's equation, and whether it equals Lagrange's.

    Where the model does not allow it, one step says why; equality is claimed only when sympy showed it."""
    from vibcalc.mechanics.newton import force_method

    fm = force_method(mech)
    if not fm.available:
        return [Step(TITLE, [], f"not available here: {fm.reason}", "lagrange")]
    q = symbol_text(fm.coordinate)

    def label(term) -> Labelled:
        return Labelled(f"{term.what.replace('∂q', '∂' + q)} ({term.element})", term.projected)

    inertia = [label(term) for term in fm.terms if term.kind == "inertia"]
    forces = [label(term) for term in fm.terms if term.kind == "force"]
    if fm.agrees is True:
        verdict = f"it equals Lagrange's equation for {q}: {fm.how}"
    elif fm.agrees is False:
        verdict = f"it does NOT equal Lagrange's equation for {q}: {fm.how}"
    else:
        verdict = f"whether it equals Lagrange's equation for {q} is not decided: {fm.how}"
    return [
        Step(
            f"{TITLE}: free-body forces along {q}",
            inertia + forces,
            f"Newton's law ΣF = m·r̈ for each mass (ΣM = I·φ̈ for each rotor), projected on the direction "
            f"∂r/∂{q} in which it moves when {q} does; constraint forces do no work along it and drop out",
            "lagrange",
        ),
        Step(f"{TITLE}: Newton's equation", [fm.equation], verdict, "lagrange"),
    ]
