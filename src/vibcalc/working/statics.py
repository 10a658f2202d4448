"""The working of the statics: the equilibria and their stability, the steady motion, Floquet multipliers."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.steps import Labelled, Step, partial, symbol_text
from vibcalc.working.lagrange import labelled

if TYPE_CHECKING:
    from vibcalc.analysis import (
        Analysis,
        EquilibriumSearch,
        StaticForms,
        SteadyMotion,
    )


def _element_name(text: str) -> str:
    """``spring k stretch r - l0`` → ``spring k``: the element, not the file's syntax."""
    return text.split(" stretch ")[0].split(" angle ")[0].strip()


def equilibrium_steps(
    forms: StaticForms, search: EquilibriumSearch, tidy_with: Callable[[Any], Any], constraint: str = "g"
) -> list[Step]:
    """The static equations, every equilibrium with its stability, the static deflections (``constraint``:
    the constraint function's letter, :func:`~vibcalc.working.model.constraint_name`)."""
    V = sp.Symbol("V_eff") if forms.T0 != 0 else sp.Symbol("V")
    if forms.lam:  # the gradient holds the constraint's force: ∂(V − λ·g)/∂q, not ∂V/∂q
        letter, letter_latex = symbol_text(constraint), sp.latex(sp.Symbol(constraint))
        # the multiplier by its name (μ when a coordinate is called lambda), several as a sum
        lam = forms.lam[0]
        of = f"({V} − {symbol_text(str(lam))}·{letter})" if len(forms.lam) == 1 else f"({V} − Σλ·{letter})"
        of_latex = (
            rf"({sp.latex(V)} - {sp.latex(lam)} {letter_latex})"
            if len(forms.lam) == 1
            else rf"({sp.latex(V)} - \sum \lambda {letter_latex})"
        )
        statics = [
            Labelled(
                f"∂{of}/∂{symbol_text(str(q))}",
                tidy_with(g),
                rf"\frac{{\partial {of_latex}}}{{\partial {sp.latex(q)}}}",
            )
            for q, g in zip(forms.q, forms.gradient)
        ]
    else:
        statics = [labelled(partial(str(V), str(q)), tidy_with(g)) for q, g in zip(forms.q, forms.gradient)]
    statics += [sp.Eq(g, 0) for g in forms.constraint_functions]
    steps = [
        Step(
            "Static equations",
            statics,
            "the equilibrium makes the effective potential stationary"
            + (" (V_eff = V − T₀, T₀ the velocity-free part of T)" if str(V) == "V_eff" else "")
            + (" on the constraints" if forms.lam else ""),
            "equilibrium",
        )
    ]
    formulas = [[sp.Eq(q, v) for q, v in eq.values.items()] for eq in search.equilibria]

    def stability(eq: Any) -> str:
        if eq.stability == "conditional" and eq.condition is not None:
            return f"stable if {condition_words(eq.condition)}"
        if eq.stability == "singular":
            return "at a coordinate singularity (the mass matrix is singular there)"
        return eq.stability

    explanation = "; ".join(
        f"{i + 1}: {stability(eq)}{' (analysed)' if eq.chosen else ''}" for i, eq in enumerate(search.equilibria)
    )
    steps.append(Step("Equilibria", formulas, explanation, "equilibrium"))
    if search.deflections:
        steps.append(
            Step(
                "Static deflection",
                [Labelled(f"stretch of {_element_name(text)}", value) for text, value in search.deflections],
                "how far each spring is stretched at the equilibrium",
                "equilibrium",
            )
        )
    return steps


def condition_words(expr: Any) -> str:
    """A short condition as a sentence writes it (g·m > k·l₀), on one line."""
    text = sp.pretty(expr, use_unicode=True)
    return text.replace("⋅", "·") if "\n" not in text else sp.sstr(expr)


def steady_steps(steady: SteadyMotion, tidy_with: Callable[[Any], Any]) -> list[Step]:
    """Routh's procedure: the conserved momentum, the Routhian, the steady motion it allows."""
    p, name = steady.momentum_symbol, steady.cyclic
    rate = sp.Symbol(f"{name}'")
    kept = ", ".join(steady.kept)
    velocities = {sp.Symbol(f"_v_{n}", real=True): sp.Symbol(f"{n}'") for n in (name, *steady.kept)}
    assert steady.routhian is not None, "a question that shows the working asks for the Routhian"
    return [
        Step(
            "Conserved momentum",
            sp.Eq(p, tidy_with(steady.momentum).xreplace(velocities)),
            f"{name} is cyclic (L contains only its velocity), so p_{name} = ∂L/∂{name}' is constant",
            "equilibrium",
        ),
        Step(
            "Routhian",
            [
                sp.Eq(sp.Symbol("R"), tidy_with(steady.routhian).xreplace(velocities)),
                sp.Eq(sp.Symbol("V_R"), tidy_with(steady.effective_potential)),
            ],
            f"R = L − p_{name} {name}' with {name}' eliminated through p_{name}; Lagrange's equations of R "
            f"govern {kept}, with the effective potential V_R",
            "equilibrium",
        ),
        Step(
            "Steady motion",
            [
                *(sp.Eq(sp.Symbol(str(q)), v) for q, v in steady.search.chosen.values.items() if str(q) != name),
                sp.Eq(p**2, steady.momentum_squared),
                sp.Eq(rate, steady.rate),
            ],
            f"V_R is stationary at the given {kept}: that fixes p_{name}², and {name} turns at a steady rate; "
            f"{kept} then oscillate with p_{name} held fixed ({steady.search.chosen.stability})",
            "equilibrium",
        ),
    ]


def floquet_steps(analysis: Analysis) -> list[Step]:
    """Periodic coefficients: the monodromy matrix's eigenvalues over one period (none otherwise)."""
    result = analysis.floquet
    if result is None:
        return []
    formulas = [
        Labelled(f"μ_{i + 1}", sp.Float(mu.real, 10) + sp.I * sp.Float(mu.imag, 10), rf"\mu_{i + 1}")
        for i, mu in enumerate(result.multipliers)
    ]
    return [
        Step(
            "Floquet multipliers",
            formulas,
            f"the linearized equations have coefficients of period T = {result.period:.6g} s: the eigenvalues μ of "
            f"the monodromy matrix (x' = A(t) x integrated over one period) decide stability; "
            f"largest |μ| = {result.largest_multiplier:.6g}, {result.stability}",
            "equilibrium",
        )
    ]
