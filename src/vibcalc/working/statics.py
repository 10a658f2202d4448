"""The working of the statics: the equilibria and their stability, the steady motion, Floquet multipliers."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.steps import Labelled, Step, eigenvalue_text, partial, supported_number, symbol_text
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
    forms: StaticForms,
    search: EquilibriumSearch,
    tidy_with: Callable[[Any], Any],
    constraint: str = "g",
    equilibria: Sequence[Any] | None = None,
) -> list[Step]:
    """The static equations, every equilibrium with its stability, the static deflections (``constraint``:
    the constraint function's letter, :func:`~vibcalc.working.model.constraint_name`).

    ``equilibria`` are the answer's (:attr:`~vibcalc.analysis.Analysis.equilibria`: the analysed one's word from
    the full linear system, gyroscopic terms included), so that the step says what the answer says; where that
    word is not K's (Sylvester's test on K is sufficient for stability, not necessary), the step says so."""
    answered = list(search.equilibria if equilibria is None else equilibria)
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
    # a root found in numbers to the digits its bound supports, as the answer's equilibria print it
    formulas = [[sp.Eq(q, supported_number(v, eq.errors.get(q))) for q, v in eq.values.items()] for eq in answered]

    def stability(eq: Any) -> str:
        if eq.stability == "conditional" and eq.condition is not None:
            return f"stable if {condition_words(eq.condition)}"
        if eq.stability == "singular":
            return "at a coordinate singularity (the mass matrix is singular there)"
        return eq.stability

    def from_k(eq: Any, by_k: Any) -> str:
        """Where the answer's word is not K's: what K alone says, and that the full system decides."""
        if (eq.stability, eq.condition) == (by_k.stability, by_k.condition):
            return ""
        return (
            " — from the eigenvalues of M·s² + (C + G)·s + K, as the answer gives it; K alone (Sylvester's test) "
            f"would give {stability(by_k)}, which the velocity terms C and G overrule"
        )

    explanation = "; ".join(
        f"{i + 1}: {stability(eq)}{' (analysed)' if eq.chosen else ''}{from_k(eq, by_k)}"
        for i, (eq, by_k) in enumerate(zip(answered, search.equilibria, strict=True))
    )
    steps.append(Step("Equilibria", formulas, explanation, "equilibrium"))
    if search.deflections:
        steps.append(
            Step(
                "Static deflection",
                [
                    Labelled(f"stretch of {_element_name(text)}", supported_number(value, error))
                    for (text, value), error in zip(
                        search.deflections, search.deflection_errors or (None,) * len(search.deflections), strict=True
                    )
                ],
                "how far each spring is stretched at the equilibrium",
                "equilibrium",
            )
        )
    return steps


def condition_words(expr: Any) -> str:
    """A condition as a sentence writes it, on one line: a relation with its sign between its sides
    (g·m > k·l₀, Ω²·m ≠ k; not sympy's ``Ne(Ω²·m, k)``), several joined by "and" ("or"), a negation as "not".

    >>> k, m, W, a = sp.symbols("k m Omega a", positive=True)
    >>> condition_words(sp.And(sp.Ne(m * W**2, k), a > 1, evaluate=False))
    'a > 1 and Ω²·m ≠ k'
    """
    if isinstance(expr, (sp.And, sp.Or)):
        word = " and " if isinstance(expr, sp.And) else " or "
        return word.join(_bracketed(condition_words(arg), arg, type(expr)) for arg in expr.args)
    if isinstance(expr, sp.Not):
        return f"not ({condition_words(expr.args[0])})"
    if isinstance(expr, sp.Rel) and expr.rel_op in _RELATION_SIGNS:
        return f"{_one_line(expr.lhs)} {_RELATION_SIGNS[expr.rel_op]} {_one_line(expr.rhs)}"
    return _one_line(expr)


_RELATION_SIGNS = {">": ">", "<": "<", ">=": "≥", "<=": "≤", "!=": "≠", "==": "="}


def _bracketed(text: str, arg: Any, joined: type) -> str:
    """An And inside an Or (an Or inside an And) in brackets, so that the words keep the tree."""
    return f"({text})" if isinstance(arg, (sp.And, sp.Or)) and not isinstance(arg, joined) else text


def _one_line(expr: Any) -> str:
    """A side of a relation as the sentence writes it (g·m, R·W², |x|): sympy's pretty form where it is one line,
    else its string form with superscripts and symbols."""
    from vibcalc.steps import one_line_text

    text = sp.pretty(expr, use_unicode=True)
    if "\n" in text:
        return one_line_text(sp.sstr(expr))
    return text.replace("⋅", "·").replace("│", "|")


def steady_steps(steady: SteadyMotion, tidy_with: Callable[[Any], Any], word: str | None = None) -> list[Step]:
    """Routh's procedure: the conserved momentum, the Routhian, the steady motion it allows; ``word`` is the
    answer's stability of it (from the full linear system), where it is known, else V_R's."""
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
            f"{kept} then oscillate with p_{name} held fixed ({word or steady.search.chosen.stability})",
            "equilibrium",
        ),
    ]


def floquet_steps(analysis: Analysis) -> list[Step]:
    """Periodic coefficients: the monodromy matrix's eigenvalues over one period (none otherwise)."""
    result = analysis.floquet
    if result is None:
        return []
    formulas = multiplier_formulas(result.multipliers, result.multiplier_errors)
    return [
        Step(
            "Floquet multipliers",
            formulas,
            f"the linearized equations have coefficients of period T = {eigenvalue_text(result.period, None)} s: "
            f"the eigenvalues μ of the monodromy matrix (x' = A(t) x integrated over one period) decide stability; "
            f"largest |μ| = {eigenvalue_text(result.largest_multiplier, result.largest_multiplier_error)}, "
            f"{result.stability}",
            "equilibrium",
        )
    ]


def multiplier_formulas(multipliers: tuple[complex, ...], errors: tuple[float, ...]) -> list[Labelled]:
    """μ₁ = −1.0816815519, or a pair μ₁,₂ = a ± bi (as the state matrix's s₁,₂), each part to the digits its
    bound supports (:func:`~vibcalc.steps.bounded_number`, :func:`~vibcalc.steps.conjugate_pair`)."""
    from vibcalc.steps import bounded_number, conjugate_pair, subscript

    out: list[Labelled] = []
    bounds: tuple[float | None, ...] = errors or (None,) * len(multipliers)
    rest = list(zip(multipliers, bounds, strict=True))
    count = 0
    while rest:
        mu, error = rest.pop(0)
        partner = next((r for r in rest if mu.imag and r[0] == mu.conjugate()), None)
        if partner is not None:  # μ and μ̄: one line
            rest.remove(partner)
            bound = None if error is None or partner[1] is None else max(error, partner[1])
            label = (f"μ{subscript(count + 1)},{subscript(count + 2)}", rf"\mu_{{{count + 1},{count + 2}}}")
            out.append(Labelled(label[0], conjugate_pair(mu, bound), label[1]))
            count += 2
            continue
        count += 1
        value = bounded_number(mu.real, error)
        if mu.imag:  # no partner (a real Φ(T) always has one): both parts
            value = value + sp.I * bounded_number(mu.imag, error)
        out.append(Labelled(f"μ{subscript(count)}", value, rf"\mu_{{{count}}}"))
    return out
