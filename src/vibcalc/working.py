"""The working: the steps of the blackboard, built from the stages' plain results.

The physics stages write no prose; this module turns their results into
:class:`~vibcalc.steps.Step` data (title, formula, explanation, stage) that
the renderers draw. The order is textbook order, fixed by :data:`ORDER`
alone, so it does not depend on which result was computed or read first.
A stage that refuses (a :class:`~vibcalc.errors.VibcalcError`) ends the
working there: the steps before it stay.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Energies, LagrangesEquations, Mechanics, Reduction, tidy
from vibcalc.steps import Labelled, Step, ordered_sum, partial, symbol_text

if TYPE_CHECKING:
    from vibcalc import model as m
    from vibcalc.analysis import (
        Analysis,
        ClosedForms,
        Condensation,
        EquilibriumSearch,
        Linearization,
        Mode,
        StaticForms,
        SteadyMotion,
    )


def _plural(n: int, word: str) -> str:
    return f"{word}{'s' * (n != 1)}"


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
    if reduction.eliminated:
        steps.append(
            Step(
                "Eliminated by substitution",
                [sp.Eq(k, v) for k, v in reduction.eliminated.items()],
                "each explicit constraint removes its dependent coordinate",
                "constraints",
            )
        )
    explanation = "generalized coordinates: " + ", ".join(symbol_text(c.name) for c in reduction.generalized)
    if reduction.implicit:
        explanation += f"; {len(reduction.implicit)} implicit constraint(s) kept with Lagrange multipliers"
    steps.append(
        Step("Generalized coordinates", [sp.Symbol(c.name) for c in reduction.generalized], explanation, "constraints")
    )
    return steps


def element_steps(mech: Mechanics) -> list[Step]:
    """T and V element by element, as the note writes them before summing: ½ m (ẋ² + ẏ²), ½ k (r − l₀)²."""
    t = mech.t
    kinetic = [
        Labelled(part.element.text, tidy(part.weight * sum(c.diff(t) ** 2 for c in part.components) / 2, mech.deadline))
        for part in mech.inertial_parts
    ]
    kinetic += [Labelled(term.element.text, term.expr) for term in mech.kinetic_terms]
    potential = [Labelled(term.element.text, term.expr) for term in mech.potential_terms]
    steps = []
    if len(kinetic) > 1:
        steps.append(Step("Kinetic energy of each element", kinetic, "then summed: T = Σ T_i", "energies"))
    if len(potential) > 1:
        steps.append(Step("Potential energy of each element", potential, "then summed: V = Σ V_i", "energies"))
    return steps


def _energies_by_element(mech: Mechanics) -> list[Step]:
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
            sp.Eq(T, energies.kinetic_energy),
            "T = Σ ½ m v² + Σ ½ I φ̇² (+ terms written out)",
            "energies",
        ),
        Step(
            "Potential energy",
            sp.Eq(V, energies.potential_energy),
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
    steps.append(Step("Lagrangian", sp.Eq(sp.Symbol("L"), energies.lagrangian), "L = T − V", "energies"))
    return steps


def _labelled(label: tuple[str, str], expr: Any) -> Labelled:
    text, latex = label
    return Labelled(text, expr, latex)


def lagrange_steps(lagrange: LagrangesEquations, q: Iterable[Any] = ()) -> list[Step]:
    """∂L/∂q̇, d/dt(∂L/∂q̇), ∂L/∂q for each coordinate, then the equations."""
    steps = []
    for e in lagrange.per_coordinate:
        name = e.coordinate
        steps.append(
            Step(
                f"Lagrange's equation for {symbol_text(name)}",
                [
                    _labelled(partial("L", name, velocity=True), e.dL_dqdot),
                    _labelled(partial("L", name, velocity=True, time_derivative=True), e.ddt_dL_dqdot),
                    _labelled(partial("L", name), e.dL_dq),
                ],
                f"for the generalized coordinate {symbol_text(name)}",
                "lagrange",
            )
        )
    steps.append(
        Step(
            "Lagrange's equations",
            [textbook_order(eq, q) for eq in lagrange.equations],
            "d/dt(∂L/∂q̇) − ∂L/∂q + ∂D/∂q̇ = Q"
            + (" + λ ∂g/∂q" if lagrange.multipliers else "")
            + ", in full nonlinear form",
            "lagrange",
        )
    )
    return steps


def _element_name(text: str) -> str:
    """``spring k stretch r - l0`` → ``spring k``: the element, not the file's syntax."""
    return text.split(" stretch ")[0].split(" angle ")[0].strip()


def equilibrium_steps(forms: StaticForms, search: EquilibriumSearch, tidy_with: Callable[[Any], Any]) -> list[Step]:
    """The static equations, every equilibrium with its stability, the static deflections."""
    V = sp.Symbol("V_eff") if forms.T0 != 0 else sp.Symbol("V")
    statics = [_labelled(partial(str(V), str(q)), tidy_with(g)) for q, g in zip(forms.q, forms.gradient)]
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
            return f"stable if {_words(eq.condition)}"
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


def _words(expr: Any) -> str:
    """A short condition as a sentence writes it (g·m > k·l₀), on one line."""
    text = sp.pretty(expr, use_unicode=True)
    return text.replace("⋅", "·") if "\n" not in text else sp.sstr(expr)


def steady_steps(steady: SteadyMotion, tidy_with: Callable[[Any], Any]) -> list[Step]:
    """Routh's procedure: the conserved momentum, the Routhian, the steady motion it allows."""
    p, name = steady.momentum_symbol, steady.cyclic
    rate = sp.Symbol(f"{name}'")
    kept = ", ".join(steady.kept)
    velocities = {sp.Symbol(f"_v_{n}", real=True): sp.Symbol(f"{n}'") for n in (name, *steady.kept)}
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


def textbook_order(expr: Any, q: Iterable[Any]) -> Any:
    """The terms of an equation's left side as a textbook orders them: inertia (q̈),
    then velocity terms (q̇), stiffness (q), loads — ``m·r̈ − m·r·θ̇² + k·r − k·l₀ − m·g·cos θ``."""
    if isinstance(expr, sp.Equality):
        return sp.Eq(textbook_order(expr.lhs, q), expr.rhs, evaluate=False)
    t = sp.Symbol("t")
    q = list(q)
    accelerations = {c.diff(t, 2) for c in q}
    velocities = {c.diff(t) for c in q}

    def rank(term: Any) -> int:
        derivatives = term.atoms(sp.Derivative)
        if derivatives & accelerations:
            return 0
        if derivatives & velocities:
            return 1
        if any(term.has(c) for c in q):
            return 2
        return 3

    terms = sp.Add.make_args(expr)
    if len(terms) < 2:
        return expr
    ordered = sorted(sp.Add(*terms).as_ordered_terms(), key=rank)  # stable: within a group, sympy's order
    return ordered_sum(ordered)


def deviation_steps(lin: Linearization, equilibrium: Any) -> list[Step]:
    """The equilibrium substitution q = q₀ + δq and the deviations the linear equations are written in
    (the note's ρ = r − l₀ − mg/k), when the matrices' rows are the generalized coordinates."""
    if lin.tangent_basis is not None or equilibrium is None:
        return []
    values = equilibrium.named()
    formulas = []
    for name in lin.coordinates:
        value = values.get(name, 0)
        if value != 0:
            deviation = ordered_sum([sp.Symbol(name), *sp.Add(-value).as_ordered_terms()])  # r − l₀ − mg/k
            formulas.append(sp.Eq(sp.Symbol(f"delta_{name}"), deviation, evaluate=False))
    if not formulas:
        return []
    return [
        Step(
            "Deviation from the equilibrium",
            formulas,
            "the coordinates measured from the equilibrium (one whose equilibrium value is 0 is its own deviation)",
            "linearization",
        )
    ]


def _deviation_name(name: str, equilibrium: Any) -> str:
    value = equilibrium.named().get(name, 0) if equilibrium is not None else 0
    return f"delta_{name}" if value != 0 else name


def _common_factor(coefficients: list) -> Any:
    """The factor every coefficient of a row shares (a row may be divided by it, as the note's
    Eq. 13 is by m(l₀ + mg/k)); 1 when there is none to take out."""
    import functools

    try:
        common = functools.reduce(sp.gcd, [sp.factor(c) for c in coefficients])
    except (sp.PolynomialError, TypeError, ValueError):
        return sp.Integer(1)
    if common == 0 or not common.free_symbols and not common.is_positive:
        return sp.Integer(1)
    return common


def _divided(c: Any, common: Any) -> Any:
    quotient = sp.cancel(c / common)
    return min((quotient, sp.expand(quotient)), key=sp.count_ops)


def linear_equation_steps(lin: Linearization, equilibrium: Any) -> list[Step]:
    """M q̈ + C q̇ + K q = 0 written out, one equation a row, in the deviations."""
    t = sp.Symbol("t")
    tangent = lin.tangent_basis is not None
    q = [sp.Function(name if tangent else _deviation_name(name, equilibrium))(t) for name in lin.coordinates]
    velocity = lin.damping_matrix + lin.gyroscopic_matrix
    n = len(q)
    formulas = []
    for i in range(n):
        row = [(lin.mass_matrix[i, j], q[j].diff(t, 2)) for j in range(n) if lin.mass_matrix[i, j] != 0]
        row += [(velocity[i, j], q[j].diff(t)) for j in range(n) if velocity[i, j] != 0]
        row += [(lin.stiffness_matrix[i, j], q[j]) for j in range(n) if lin.stiffness_matrix[i, j] != 0]
        if row:
            common = _common_factor([c for c, _ in row])
            terms = [(c if common == 1 else _divided(c, common)) * x for c, x in row]
            formulas.append(sp.Eq(ordered_sum(terms), 0, evaluate=False))
    gyro = " + G" if any(e != 0 for e in lin.gyroscopic_matrix) else ""
    return [
        Step(
            "Linearized equations of motion",
            formulas,
            f"M q̈ + (C{gyro}) q̇ + K q = 0: Lagrange's equations to first order in the deviations",
            "linearization",
        )
    ]


def linearization_steps(lin: Linearization) -> list[Step]:
    """M and K, and C and G where they are not zero."""
    steps = [
        Step(
            "Mass matrix",
            sp.Eq(sp.Symbol("M"), lin.mass_matrix, evaluate=False),
            "M = Σ m JᵀJ + Σ I ∇φ∇φᵀ at the equilibrium (J: Jacobian of each position)"
            + (", on the constraint's tangent space" if lin.with_multipliers else ""),
            "linearization",
        ),
        Step(
            "Stiffness matrix",
            sp.Eq(sp.Symbol("K"), lin.stiffness_matrix, evaluate=False),
            "K = ∂²V_eff/∂q∂q at the equilibrium" + (" (+ λ ∂²g/∂q∂q)" if lin.with_multipliers else ""),
            "linearization",
        ),
    ]
    if lin.damping_matrix != sp.zeros(*lin.damping_matrix.shape):
        steps.append(
            Step(
                "Damping matrix",
                sp.Eq(sp.Symbol("C"), lin.damping_matrix, evaluate=False),
                "C = ∂²D/∂q̇∂q̇ at the equilibrium",
                "linearization",
            )
        )
    if lin.gyroscopic_matrix != sp.zeros(*lin.gyroscopic_matrix.shape):
        steps.append(
            Step(
                "Gyroscopic matrix",
                sp.Eq(sp.Symbol("G"), lin.gyroscopic_matrix, evaluate=False),
                "from the terms of T linear in the velocities",
                "linearization",
            )
        )
    return steps


def condensation_steps(condensation: Condensation | None) -> list[Step]:
    """The coordinates without inertia, fixed statically by the others (Guyan's static condensation)."""
    if condensation is None:
        return []
    where = "at every configuration" if condensation.everywhere else "at this configuration"
    reduced = condensation.reduced
    return [
        Step(
            "Static condensation",
            [
                *condensation.relations,
                sp.Eq(sp.Symbol("M_c"), reduced.mass_matrix, evaluate=False),
                sp.Eq(sp.Symbol("K_c"), reduced.stiffness_matrix, evaluate=False),
            ],
            f"M is singular {where}: {', '.join(condensation.condensed)} carries no inertia along "
            "its direction, so its equation is static, Zᵀ K q = 0 (M Z = 0); it fixes "
            f"{', '.join(condensation.condensed)} through {', '.join(condensation.kept)} (q = T u), and "
            "M_c = Tᵀ M T, K_c = Tᵀ K T remain",
            "linearization",
        )
    ]


def characteristic_steps(closed: ClosedForms) -> list[Step]:
    """det(K − ω²M) = 0, when it was formed."""
    if closed.characteristic is None:
        return []
    explanation = "det(K − ω²M) = 0"
    if closed.diagonal:
        explanation += "; M and K are diagonal, so the coordinates are already modal"
    return [Step("Characteristic equation", closed.characteristic, explanation, "modes")]


def frequency_steps(modes: Iterable[Mode]) -> list[Step]:
    """ω of each mode, closed form where there is one, with the rigid-body and unstable modes in words."""
    modes = list(modes)
    formulas = []
    for mode in modes:
        symbol = sp.Symbol(f"omega_{mode.index}")
        if mode.closed_form is not None:
            formulas.append(sp.Eq(symbol, mode.closed_form))
        elif mode.omega is not None:
            formulas.append(sp.Eq(symbol, sp.Float(mode.omega, 6)))
    words = []
    for mode in modes:
        if mode.kind == "rigid-body":
            words.append(f"mode {mode.index} is a rigid-body mode (ω = 0): the system moves freely along it")
        elif mode.kind == "unstable":
            words.append(f"mode {mode.index} is unstable (ω² < 0): small motions grow")
    return [
        Step(
            "Natural frequencies",
            formulas,
            "; ".join(words) or "ω = √(ω²) for each root of the characteristic equation",
            "modes",
        )
    ]


# ---- the notes under the answers ---------------------------------------------------------------


def notes(analysis: Analysis) -> list[str]:
    """What the reader should know about how the answers were found, from the stages that have run, in order."""
    from vibcalc.deadline import TIMED_OUT

    out = []
    if analysis.has("forms") and analysis.forms.excitation:
        out.append(
            "time-dependent forces are excitation: they do not change the natural "
            "frequencies and are left out of the free-vibration analysis"
        )
    if analysis.has("search"):
        search = analysis.search
        if search.symbolic_failure and search.numbers_first:
            why = "ran out of time" if search.symbolic_failure == TIMED_OUT else f"failed ({search.symbolic_failure})"
            out.append(f"the symbolic solve for the equilibria's closed forms {why}; they are given in numbers")
        elif search.symbolic_failure:
            how = "at the starting point" if search.equilibria[0].how == "start" else "numerically"
            if search.symbolic_failure == TIMED_OUT:
                out.append(f"the symbolic search for every equilibrium ran out of time; one was found {how}")
            else:
                out.append(
                    f"the symbolic search for every equilibrium failed ({search.symbolic_failure}); one was found {how}"
                )
        if search.none_stable and analysis.equilibrium.stability != "stable":
            out.append("no stable equilibrium was found; the one analysed is unstable")
        out.extend(time_notes(analysis))
    if analysis.problem.steady and analysis.has("steady") and (steady := analysis.steady) is not None:
        out.append(
            f"{steady.cyclic} is cyclic: it is eliminated through its conserved momentum (Routh's procedure) "
            f"and the steady motion turns at {steady.cyclic}' = {sp.sstr(steady.rate)}; mode shapes show "
            f"{', '.join(steady.kept)} ({steady.cyclic} follows from p_{steady.cyclic}), and {steady.cyclic} "
            "itself is a rigid-body mode"
        )
    if analysis.has("condensation") and (condensation := analysis.condensation) is not None:
        out.append(
            "the mass matrix is singular"
            + (" (at every configuration)" if condensation.everywhere else " at this configuration")
            + f": a direction moves no mass, so {', '.join(condensation.condensed)} is condensed out statically "
            "(springs in series); that direction has no vibration of its own (an infinite frequency in the "
            "limit of a vanishing mass)"
        )
    if analysis.has("closed_forms"):
        closed = analysis.closed_forms
        if closed.polynomial_failure == TIMED_OUT:
            out.append("the characteristic polynomial took too long; frequencies are numeric")
        elif closed.polynomial_failure:
            out.append(
                f"the characteristic polynomial could not be formed ({closed.polynomial_failure}); "
                "frequencies are numeric"
            )
        if closed.no_closed_roots:
            out.append("the characteristic equation has no closed-form roots; frequencies are numeric")
    return out


def time_notes(analysis: Analysis) -> list[str]:
    """What the time dependence of the linearization means for the answers."""
    variation = analysis.time_variation
    if variation.kind == "forced" and not analysis.forms.excitation:
        return [
            "the prescribed motion forces the system without changing its coefficients: forced vibration; "
            "the natural frequencies are those of the free part"
        ]
    result = analysis.floquet
    if result is None:
        return []
    multipliers = ", ".join(_complex(mu) for mu in result.multipliers)
    exponents = ", ".join(_complex(e) for e in result.exponents)
    growth = f"{result.growth_rate:.6g}"
    verdict = (
        f"unstable: small motions grow like exp({growth} t)"
        if result.stability == "unstable"
        else "stable: every |μ| ≤ 1"
    )
    return [
        f"Floquet analysis: the linearized coefficients are periodic in t (period T = {result.period:.6g} s), "
        "so there are no natural frequencies; "
        f"multipliers μ = {multipliers}; characteristic exponents ln(μ)/T = {exponents} 1/s; {verdict}"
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


def _complex(z: complex) -> str:
    if abs(z.real) <= 1e-9 * max(1.0, abs(z)):
        z = complex(0.0, z.imag)  # round-off of an undamped system
    if abs(z.imag) <= 1e-12 * max(1.0, abs(z)):
        return f"{z.real:.6g}"
    sign = "+" if z.imag >= 0 else "−"
    return f"{z.real:.6g} {sign} {abs(z.imag):.6g}i"


# ---- the order --------------------------------------------------------------------------------

Builder = Callable[["Mechanics", "Analysis | None"], list[Step]]


def _analysis(analysis: Analysis | None) -> Analysis:
    if analysis is None:
        raise VibcalcError("no analysis")  # a derivation without the small-oscillation analysis ends here
    return analysis


def _statics(analysis: Analysis) -> list[Step]:
    """The equilibrium's steps, or with 'steady' those of the steady motion (Routh)."""
    steady = analysis.steady
    if steady is not None:
        return steady_steps(steady, lambda g: tidy(g, analysis.deadline))
    return equilibrium_steps(analysis.forms, analysis.search, lambda g: tidy(g, analysis.deadline))


ORDER: tuple[tuple[str, Builder], ...] = (
    ("constraints", lambda mech, a: constraint_steps(mech.problem, mech.reduction)),
    ("energies", lambda mech, a: _energies_by_element(mech)),
    ("lagrange", lambda mech, a: lagrange_steps(mech.lagrange, mech.q)),
    (
        "equilibrium",
        lambda mech, a: _statics(_analysis(a)),
    ),
    ("equilibrium", lambda mech, a: floquet_steps(_analysis(a))),
    ("linearization", lambda mech, a: deviation_steps(_analysis(a).linearization, _analysis(a).equilibrium)),
    ("linearization", lambda mech, a: linearization_steps(_analysis(a).linearization)),
    ("linearization", lambda mech, a: condensation_steps(_analysis(a).condensation)),
    ("linearization", lambda mech, a: linear_equation_steps(_analysis(a).linearization, _analysis(a).equilibrium)),
    ("modes", lambda mech, a: characteristic_steps(_analysis(a).closed_forms)),
    ("modes", lambda mech, a: frequency_steps(_analysis(a).modes)),
)
"""The textbook order of the working: (stage, builder) pairs."""

STAGES = tuple(dict.fromkeys(stage for stage, _ in ORDER))


def working(mech: Mechanics, analysis: Analysis | None = None, stages: Iterable[str] = STAGES) -> list[Step]:
    """The steps of ``stages`` in textbook order, up to the first stage that refuses.

    >>> from vibcalc.lang.build import load
    >>> mech = Mechanics(load("coordinates: x\\nparameters: m, k\\nmass m at x\\nspring k stretch x"))
    >>> [step.title for step in working(mech, stages=["energies"])]
    ['Kinetic energy', 'Potential energy', 'Lagrangian']
    """
    wanted = set(stages)
    steps: list[Step] = []
    for stage, build in ORDER:
        if stage not in wanted:
            continue
        try:
            steps.extend(build(mech, analysis))
        except VibcalcError:
            break
    return steps
