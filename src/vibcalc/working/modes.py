"""The working of the modes: the characteristic equation and the frequencies."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.steps import Labelled, Step, bounded_number, conjugate_pair, subscript, with_values

if TYPE_CHECKING:
    from vibcalc.analysis import (
        ClosedForms,
        Mode,
    )


def characteristic_steps(closed: ClosedForms, values: dict | None = None) -> list[Step]:
    """det(K − ω²M) = 0, when it was formed, and in numbers (falling powers of ω) when ``values`` give them."""
    if closed.characteristic is None:
        return []
    explanation = "det(K − ω²M) = 0"
    if closed.gyroscopic:
        from vibcalc.working.statics import condition_words

        explanation = (
            "det(s²M + s(C + G) + K) = 0 with s = iω: only even powers of s, so a polynomial in ω²; its roots are "
            "frequencies where they are real, positive and distinct"
        )
        if closed.condition is True:
            explanation += " (they are, for every value of the parameters)"
        elif closed.condition is False:
            explanation += " (they are not: the equilibrium is unstable)"
        elif closed.condition is not None:
            explanation += f": stable if {condition_words(closed.condition)}, unstable otherwise"
    if closed.diagonal:
        explanation += "; M and K are diagonal, so the coordinates are already modal"
    omega = [x for x in closed.characteristic.free_symbols if x.name == "omega"]
    formula: Any = shown_characteristic(closed.characteristic, omega[0]) if omega else closed.characteristic
    numbers = with_values(closed.characteristic.lhs, values or {}, omega)
    if numbers is not None and omega and numbers.free_symbols == set(omega):
        from vibcalc.working.damping import in_powers

        formula = [closed.characteristic, sp.Eq(in_powers(sp.expand(numbers), omega[0]), 0, evaluate=False)]
    title = "Characteristic equation in ω²" if closed.gyroscopic else "Characteristic equation"
    return [Step(title, formula, explanation, "modes")]


def shown_characteristic(characteristic: sp.Eq, omega: sp.Symbol) -> sp.Eq:
    """det(K − ω²M) = 0 with each factor's coefficient of each power of ω in the working's shortest form
    (:func:`~vibcalc.working.shown.shown_form`, as the matrices M and K above it are shown): a factor reads
    k − m·ω², not the Hessian's three terms of k. Equal to it.

    >>> k, m, l = sp.symbols("k m l", positive=True); w = sp.Symbol("omega", positive=True)
    >>> print(shown_characteristic(sp.Eq(k * (l + k) / (l + k) - m * w**2, 0, evaluate=False), w).lhs)
    k - m*omega**2
    """
    from vibcalc.steps import ordered_sum
    from vibcalc.working.shown import shown_form

    def shown(factor: Any, alone: bool = False) -> Any:
        if factor.is_Pow and factor.exp.is_Integer:
            return sp.Pow(shown(factor.base), factor.exp, evaluate=False)
        if not factor.is_Add or not factor.has(omega):
            return factor
        powers: dict = {}
        for term in factor.args:
            coefficient, power = term.as_coeff_exponent(omega)
            powers.setdefault(power, []).append(coefficient)
        if not all(p.is_Integer for p in powers):
            return factor
        terms = [shown_form(sp.Add(*powers[p])) * omega**p for p in sorted(powers)]
        # alone, in rising powers (K's part first: l·(g·m + k·l) − l²·m·ω²); a factor of a product is an Add,
        # which its printer brackets
        return ordered_sum([t for t in terms if t != 0]) if alone else sp.Add(*terms)

    lhs = characteristic.lhs
    if not lhs.is_Mul:
        return sp.Eq(shown(lhs, alone=True), 0, evaluate=False)
    return sp.Eq(sp.Mul(*[shown(f) for f in lhs.args], evaluate=False), 0, evaluate=False)


def frequency_steps(modes: Iterable[Mode]) -> list[Step]:
    """ω of each mode, closed form where there is one, with the rigid-body and unstable modes in words."""
    modes = list(modes)
    formulas = []
    for mode in modes:
        symbol = sp.Symbol(f"omega_{mode.index}")
        if mode.closed_form is not None:
            formulas.append(sp.Eq(symbol, mode.closed_form))
        elif mode.growth_rate_closed_form is not None:  # a divergence s = ±σ: its growth rate, named σ
            formulas.append(sp.Eq(sp.Symbol(f"sigma_{mode.index}"), mode.growth_rate_closed_form))
        elif mode.omega is not None:
            formulas.append(sp.Eq(symbol, sp.Float(mode.omega, 6)))
    words = []
    for mode in modes:
        if mode.kind == "rigid-body":
            words.append(f"mode {mode.index} is a rigid-body mode (ω = 0): the system moves freely along it")
        elif mode.kind == "unstable":
            words.append(f"mode {mode.index} is unstable (ω² < 0): small motions grow as e^(σ·t), σ = √(−ω²)")
    return [
        Step(
            "Natural frequencies",
            formulas,
            "; ".join(words)
            or (
                "ω = |s| of each pair of roots s of det(s²M + s(C + G) + K) = 0 (below)"
                if any(md.modulus is not None for md in modes)
                else "ω = √(ω²) for each root of the characteristic equation"
            ),
            "modes",
        ),
        *eigenvalue_steps(modes),
    ]


def eigenvalue_steps(modes: list[Mode]) -> list[Step]:
    """The eigenvalues s₁, s₂, … of the state matrix, each once, mode by mode in the table's order, when the
    modes come from it (damped, gyroscopic or circulatory systems)."""
    if not any(md.modulus is not None or len(md.eigenvalues) == 1 for md in modes):
        return []
    formulas: list[Any] = []
    count = 0
    for mode in modes:
        error = mode.eigenvalue_error
        roots = list(mode.eigenvalues)
        while roots:
            s = roots.pop(0)
            partner = next((r for r in roots if s.imag and r == s.conjugate()), None)
            if partner is not None:  # s and s̄ of one mode: one line, s₁,₂ = −ζω ± iω_d
                roots.remove(partner)
                names = (f"s{subscript(count + 1)},{subscript(count + 2)}", rf"s_{{{count + 1},{count + 2}}}")  # s₁,₂
                formulas.append(Labelled(names[0], conjugate_pair(s, error), names[1]))
                count += 2
                continue
            count += 1
            if s.imag:  # ±iω without its partner: a sign in front, not i·-ω; to the digits its bound supports
                value = sp.Mul(bounded_number(s.imag, error), sp.I, evaluate=False)
            else:
                value = bounded_number(s.real, error)
            formulas.append(sp.Eq(sp.Symbol(f"s_{count}"), value, evaluate=False))
    return [
        Step(
            "Eigenvalues of the state matrix",
            formulas,
            "det(s²M + s(C + G) + K) = 0: a pair s = −ζω ± iω_d with ω = |s|; a real s is a mode of its own, "
            "decaying with the time constant τ = −1/s (s < 0) or growing as e^(s·t) (s > 0)",
            "modes",
        )
    ]
