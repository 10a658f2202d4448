"""The working of a continuous member: its equation of motion, the ends, the frequency equation and
its bracketed roots, then the frequencies, or the finite elements that gave them."""

from __future__ import annotations

from typing import TYPE_CHECKING

import sympy as sp

from vibcalc.steps import Labelled, Step

if TYPE_CHECKING:
    from vibcalc.analysis.continuum import MemberAnalysis
    from vibcalc.analysis.continuum.exact import Equation

STAGE = "continuum"
_WAVE_WORDS = {"string": "transverse deflection", "rod": "axial displacement", "shaft": "twist"}
_BEAM_ENDS = {  # the derivatives of w that vanish at the end
    "clamped": ("w", "w'"),
    "fixed": ("w", "w'"),
    "pinned": ("w", "w''"),
    "sliding": ("w'", "w'''"),
    "free": ("w''", "w'''"),
}
_TIMOSHENKO_ENDS = {  # a Timoshenko beam's: w, the rotation ψ, the moment EI ψ', the shear force kGA(w' − ψ)
    "clamped": ("w", "ψ"),
    "fixed": ("w", "ψ"),
    "pinned": ("w", "ψ'"),
    "sliding": ("ψ", "w' − ψ"),
    "free": ("ψ'", "w' − ψ"),
}


def _ends(result: MemberAnalysis) -> list:
    """w(0) = 0, w'(0) = 0, ...: the conditions at x = 0 and x = L."""
    member = result.member
    out = []
    for end, at in zip(member.ends, (sp.Integer(0), sp.Symbol("L")), strict=True):
        names: tuple[str, ...] = (
            _TIMOSHENKO_ENDS[end]
            if member.shear
            else _BEAM_ENDS[end]
            if member.kind == "beam"
            else ("u'",)
            if end in ("free", "sliding")
            else ("u",)
        )
        # primes are x-derivatives here: labels, so that no printer turns w' into a time derivative ẇ
        elastic = _elastic_end(result, at)
        out += [elastic.get(name) or _held_label(name, at) for name in names]
    return out


def _held_label(name: str, at) -> Labelled:
    """``name(at) = 0``; a difference in parentheses, (w' − ψ)(L), and in LaTeX with a TeX minus and ψ's command."""
    if " − " in name:
        return Labelled(f"({name})({at})", sp.Integer(0), f"(w' - \\psi)({sp.latex(at)})")
    return Labelled(f"{name}({at})", sp.Integer(0), f"{name}({sp.latex(at)})")


def _elastic_end(result: MemberAnalysis, at) -> dict:
    """An end's force condition where the elastic ends' frequency equation holds: the carried spring and
    mass there balance the shear (EI w''' = ±(k − Mω²) w) or the axial force (EA u' = ∓(k − Mω²) u)."""
    member = result.member
    if result.equation is None or result.equation.form != "elastic":
        return {}
    omega = sp.Symbol("omega", positive=True)
    at_end = sp.Integer(0) if at == 0 else member.length
    stiffness = sp.Integer(0)
    rotary = sp.Integer(0)  # a beam's discs there: their moment Jω² w'
    for a in member.carried:
        if sp.simplify(a.position - at_end) == 0:
            if a.kind == "disc" and member.kind == "beam":
                rotary += a.value * omega**2
            else:
                stiffness += a.value if a.kind == "spring" else -a.value * omega**2
    if stiffness == 0 and rotary == 0:
        return {}
    k_name = member.properties[0][0]
    sign = 1 if at != 0 else -1
    if member.kind == "beam":
        out = {}
        if stiffness != 0:
            shown = sp.Symbol(f"w({at})")
            out["w'''"] = Labelled(f"{k_name}·w'''({at})", sign * stiffness * shown, f"{k_name} w'''({sp.latex(at)})")
        if rotary != 0:  # EI w''(L) = Jω² w'(L), EI w''(0) = −Jω² w'(0)
            slope = sp.Symbol(f"θ({at})")  # the slope w' (a primed symbol would print as a time derivative)
            out["w''"] = Labelled(f"{k_name}·w''({at})", sign * rotary * slope, f"{k_name} w''({sp.latex(at)})")
        return out
    shown = sp.Symbol(f"u({at})")
    return {"u'": Labelled(f"{k_name}·u'({at})", -sign * stiffness * shown, f"{k_name} u'({sp.latex(at)})")}


def _formula(equation: Equation):
    if equation.form in ("elastic", "timoshenko"):  # elastic ends, a Timoshenko beam: the equation writes itself
        return equation.formula()  # type: ignore[attr-defined]
    x = sp.Symbol("x")
    if equation.form == "sin":
        return sp.Eq(sp.sin(x), 0)
    if equation.form == "cos":
        return sp.Eq(sp.cos(x), 0)
    if equation.form == "coscosh":
        return sp.Eq(sp.cos(x) * sp.cosh(x), equation.sign)
    return sp.Eq(sp.tan(x), equation.sign * sp.tanh(x))


def member_steps(result: MemberAnalysis) -> list[Step]:
    """The member's working, in the order a textbook gives it."""
    member = result.member
    x, t = sp.Symbol("x"), sp.Symbol("t")
    (k_name, _), (m_name, _) = member.properties
    k, rho = sp.Symbol(k_name), sp.Symbol(m_name)
    if member.kind == "beam":
        w = sp.Function("w")(x, t)
        motion = sp.Eq(k * sp.Derivative(w, x, 4) + rho * sp.Derivative(w, t, 2), 0)
        what = "Euler–Bernoulli beam, deflection w(x, t)"
        if member.shear:  # Timoshenko: the deflection w and the section's rotation ψ
            psi = sp.Function("psi")(x, t)
            kga, rhoi = sp.Symbol("kGA"), sp.Symbol("rhoI")
            motion = [
                sp.Eq(
                    k * sp.Derivative(psi, x, 2) + kga * (sp.Derivative(w, x) - psi) - rhoi * sp.Derivative(psi, t, 2),
                    0,
                ),
                sp.Eq(kga * (sp.Derivative(w, x, 2) - sp.Derivative(psi, x)) - rho * sp.Derivative(w, t, 2), 0),
            ]
            what = (
                "Timoshenko beam, deflection w(x, t) and section rotation ψ(x, t); moment EI ψ', shear force "
                "kGA(w' − ψ); cut-off frequency ω_c = √(kGA/ρI)"
            )
    else:
        u = sp.Function("u")(x, t)
        motion = sp.Eq(rho * sp.Derivative(u, t, 2), k * sp.Derivative(u, x, 2))
        what = f"{member.kind}, {_WAVE_WORDS[member.kind]} u(x, t), c = √({k_name}/{m_name})"
    values = ", ".join(f"{name} = {value:.12g}" for name, value in result.values)
    if result.profile is not None:  # tapered: (EI(x) w'')'' + ρA(x) ẅ = 0, (k(x) u')' = m(x) ü
        if member.shear:  # (EI(x) ψ')' + κGA(x)(w' − ψ) = ρI(x) ψ̈, (κGA(x)(w' − ψ))' = ρA(x) ẅ
            kga_x, rhoi_x = (sp.Function(name)(x) for name, _ in member.shear)
            shear = sp.Function("Q")(x, t)  # the shear force, so that its x-derivative stays one term
            motion = [
                sp.Eq(
                    sp.Derivative(sp.Function(k_name)(x) * sp.Derivative(psi, x), x)
                    + shear
                    - rhoi_x * sp.Derivative(psi, t, 2),
                    0,
                ),
                sp.Eq(sp.Derivative(shear, x) - sp.Function(m_name)(x) * sp.Derivative(w, t, 2), 0),
                sp.Eq(shear, kga_x * (sp.Derivative(w, x) - psi)),
            ]
        elif member.kind == "beam":
            motion = sp.Eq(
                sp.Derivative(sp.Function(k_name)(x) * sp.Derivative(w, x, 2), x, 2)
                + sp.Function(m_name)(x) * sp.Derivative(w, t, 2),
                0,
            )
        else:
            motion = sp.Eq(
                sp.Function(m_name)(x) * sp.Derivative(u, t, 2),
                sp.Derivative(sp.Function(k_name)(x) * sp.Derivative(u, x), x),
            )
        laws = ", ".join(f"{name}(x) = {sp.sstr(expr)}" for name, expr in (*member.properties, *member.shear))
        steps = [Step("Equation of motion", motion, f"{what}, tapered: {laws}; {values}", STAGE)]
    else:
        steps = [Step("Equation of motion", motion, f"{what}, uniform: {values}", STAGE)]
    ends = f"{member.ends[0]} at x = 0, {member.ends[1]} at x = L"
    carried = "; it carries " + ", ".join(
        f"a {a.kind} {a.value} at x = {a.position}"
        + (" (a rotary inertia on the slope θ = w')" if a.kind == "disc" and member.kind == "beam" else "")
        for a in member.carried
    )
    steps.append(Step("Boundary conditions", _ends(result), ends + (carried if member.carried else ""), STAGE))
    if result.coupling is not None:
        from vibcalc.working.coupled import coupling_steps

        steps += coupling_steps(result)
    equation = result.equation
    if equation is not None:
        parameter = "x = βL, β⁴ = ρAω²/EI" if member.kind == "beam" else "x = ωL/c"
        if member.shear:
            parameter = "the roots ω listed as x = L(ρAω²/EI)^(1/4), Euler–Bernoulli's βL"
        rigid = f"{result.rigid} rigid-body mode(s)" + (f" ({equation.rigid_words})" if result.rigid else "")
        steps.append(Step("Frequency equation", _formula(equation), f"{equation.text}; {parameter}; {rigid}", STAGE))
        brackets = [
            Labelled(f"x_{n} in ({lo:.6g}, {hi:.6g})", sp.Float(root, 15)) for n, root, (lo, hi) in result.roots
        ]
        if brackets:
            steps.append(Step("Roots, each bracketed", brackets, equation.proof, STAGE))
        omega = "ω_n = x_n·c/L" if member.kind != "beam" else "ω_n = x_n²·√(EI/ρA)/L²"
        labels = getattr(equation, "labels", ())
        if labels:  # a Timoshenko beam's roots: each one's branch (pinned–pinned) or side of the cut-off
            omega += "; " + ", ".join(f"ω_{i + 1 + result.rigid}: {label}" for i, label in enumerate(labels))
        lines = [
            Labelled(f"ω_{md.index}", md.closed_form if md.closed_form is not None else sp.Float(md.omega, 15))
            for md in result.modes
            if md.kind == "oscillatory"
        ]
        if lines:
            steps.append(
                Step("Natural frequencies", lines, omega + (" (closed form)" if equation.closed else ""), STAGE)
            )
    table = result.convergence
    if table is not None:
        sigma, below = result.sturm or (0.0, 0)
        finest = [
            Labelled(f"ω_{i + 1 + result.rigid} ({table.elements[-1]} elements)", sp.Float(w, 12))
            for i, w in enumerate(table.omegas[-1])
        ]
        steps.append(
            Step(
                "Finite elements",
                finest,
                f"{table.element} elements, consistent mass; {below} eigenvalues below σ = {sigma:.6g} "
                + (
                    "(the negative pivots of the element block of K − σM plus the negative eigenvalues of its "
                    "Schur complement on the lumped coordinates: none skipped)"
                    if result.coupling is not None
                    else "(the negative pivots of K − σM: none skipped)"
                )
                + f"; the error falls as h^{table.order}"
                + (
                    "; each element's K and M by 6-point Gauss–Legendre quadrature of the properties"
                    if result.profile
                    else ""
                ),
                STAGE,
            )
        )
    if result.rayleigh is not None:
        bound = result.rayleigh
        order = "φ''" if member.kind == "beam" else "φ'"
        rotary = f" + ∫{member.shear[1][0]}(x) φ'² dx" if member.shear else ""
        trial = f"the pair {bound.trial}" if member.shear else f"φ = {bound.trial}"
        steps.append(
            Step(
                "Rayleigh quotient",
                [Labelled("R", sp.Float(bound.quotient, 12)), Labelled("√R", sp.Float(bound.omega, 12))],
                f"R = ∫{k_name}(x) {order}² dx / (∫{m_name}(x) φ² dx{rotary}) (+ the carried springs and masses) with "
                f"{trial}: it meets every end condition, so ω₁² ≤ R",
                STAGE,
            )
        )
    return steps


def shape_steps(shapes) -> list[Step]:
    """The working of ``modes`` of a member (:class:`~vibcalc.analysis.continuum.shapes.MemberShapes`): each
    analytic shape with its constants, or how the finite elements' shapes were found; the normalisations."""
    x = sp.Symbol("x")
    result = shapes.analysis
    beam = result.member.kind == "beam"
    lines = []
    for shape, (_, root, _) in zip(
        [s for s in shapes.shapes if s.coefficients is not None], result.roots, strict=False
    ):
        k = sp.Float(root / shapes.stations[-1], 12)  # β_n, or ω_n/c
        basis = (
            (sp.cosh(k * x), sp.cos(k * x), sp.sinh(k * x), sp.sin(k * x)) if beam else (sp.cos(k * x), sp.sin(k * x))
        )
        terms = [
            (sp.Integer(int(c)) if c in (1.0, -1.0) else sp.Float(c, 10)) * f
            for c, f in zip(shape.coefficients, basis, strict=True)
            if c != 0
        ]
        lines.append(Labelled(f"φ_{shape.index}(x)", sp.Add(*terms)))
    timoshenko = bool(shapes.shapes) and shapes.shapes[0].rotation is not None
    if timoshenko:
        lines = _timoshenko_lines(shapes, x)
    rigid = [Labelled(f"φ_{s.index}", sp.Float(s.scale, 12)) for s in shapes.shapes if s.kind == "rigid-body"]
    how = (
        f"{shapes.formula}; the constants are the null vector of the end conditions at the root (one shape: the "
        "next singular value is not small), the first one 1"
        if shapes.basis
        else shapes.formula
    )
    steps = []
    if lines:
        steps.append(Step("Mode shapes", lines, how, STAGE))
    elif not shapes.basis:
        steps.append(Step("Mode shapes", [], how, STAGE))
    factors = [Labelled(f"mode {s.index}", sp.Float(s.scale, 12)) for s in shapes.shapes]
    steps.append(
        Step(
            "Normalisation",
            factors,
            (
                "largest |w| over the span = 1 (that value positive; of equal ones, the nearest x = 0), ψ with the "
                "same factor (where w = 0 everywhere, largest |ψ| = 1); mass-normalised ŵ, ψ̂ = factor·(w, ψ) with "
                "∫(ρA ŵ² + ρI ψ̂²) dx + Σ Mᵢ ŵ(xᵢ)² = 1"
                if timoshenko
                else "largest |φ| over the span = 1 (that value positive; of equal ones, the nearest x = 0); "
                "mass-normalised φ̂ = factor·φ with ∫ρA φ̂² dx + Σ Mᵢ φ̂(xᵢ)²"
                + (
                    f" + q̂ᵀ M q̂ = 1 (q: the lumped coordinates {', '.join(shapes.coordinates)} in the same mode, "
                    "scaled with φ)"
                    if shapes.coordinates
                    else " = 1"
                )
            )
            + (
                f"; rigid-body modes ({', '.join(s.words for s in shapes.shapes if s.words)}) orthogonal in the mass"
                if rigid
                else ""
            ),
            STAGE,
        )
    )
    return steps


def _timoshenko_lines(shapes, x) -> list:
    """A pinned–pinned Timoshenko beam's w and ψ of each mode in closed form (largest |w| = 1)."""
    equation = shapes.analysis.equation
    if equation is None or not equation.pinned:
        return []
    length = shapes.stations[-1]
    flexible = [s for s in shapes.shapes if s.kind != "rigid-body"]
    lines = []
    for shape, (n, branch) in zip(flexible, equation.pinned, strict=False):
        if branch == "cutoff":
            lines += [Labelled(f"w_{shape.index}(x)", sp.Integer(0)), Labelled(f"ψ_{shape.index}(x)", sp.Integer(1))]
            continue
        k = n * sp.pi / sp.Float(length, 12) if length != 1 else n * sp.pi
        ratio = sp.Float(shape.rotation[0], 10)  # ψ(0): the amplitude C of ψ = C cos kx
        lines += [
            Labelled(f"w_{shape.index}(x)", sp.sin(k * x)),
            Labelled(f"ψ_{shape.index}(x)", ratio * sp.cos(k * x)),
        ]
    return lines
