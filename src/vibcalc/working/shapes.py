"""The working of the mode shapes: (K − ωᵢ²M)φᵢ = 0, the amplitude ratios, the normalisation, orthogonality.

Undamped, non-gyroscopic systems of two or more degrees of freedom, in the linearization's own coordinates
(no implicit constraint's tangent space): there the shapes are real and M-orthogonal. A damped or gyroscopic
system's shapes are complex; its working is :mod:`vibcalc.working.damping`'s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import sympy as sp

from vibcalc.steps import Labelled, Step, shown_number, symbol_text

if TYPE_CHECKING:
    from vibcalc.analysis import Linearization, Mode

SYMBOLIC_SHAPE_DOF_LIMIT = 3
"""Above this many degrees of freedom the matrices K − ωᵢ²M are not written out (the shapes still are)."""


def number(x: float) -> Any:
    """A float as the working shows it (at most 10 significant digits), a sympy number of full precision.

    >>> print(number(0.1234567890123))
    0.123456789
    """
    return shown_number(x)


def numeric_matrix(matrix: sp.Matrix, values: dict) -> sp.Matrix | None:
    """``matrix`` with the problem's values, or None when a symbol has no value (or there is none to put)."""
    if not matrix.free_symbols:
        return None
    done = matrix.xreplace(values)
    return done if not done.free_symbols else None


def _chopped(matrix: Any, scale: float) -> sp.Matrix:
    """A numpy matrix as sympy numbers, entries below 1e-9 of ``scale`` shown as 0 (rounding noise)."""
    rows, cols = matrix.shape
    return sp.Matrix(rows, cols, lambda i, j: 0 if abs(matrix[i, j]) <= 1e-9 * scale else number(matrix[i, j]))


def shape_steps(lin: Linearization, modes: list[Mode], values: dict) -> list[Step]:
    """Per mode, (K − ωᵢ²M)φᵢ = 0 and its amplitude ratios; then φᵢᵀMφᵢ and the mass-normalised shapes;
    then ΦᵀMΦ and ΦᵀKΦ (orthogonality). None for one degree of freedom or a damped or gyroscopic system."""
    n = lin.mass_matrix.shape[0]
    if n < 2 or lin.damped or lin.tangent_basis is not None:
        return []
    shaped = [md for md in modes if md.shape is not None and md.kind == "oscillatory"]
    if not shaped:
        return []
    steps = [_one_shape(lin, md, values, list(lin.coordinates)) for md in shaped]
    steps += _exact_orthogonality(lin, shaped)
    steps += _normalisation_steps(lin, shaped, values)
    return steps


def _exact_orthogonality(lin: Linearization, shaped: list[Mode]) -> list[Step]:
    """φᵢᵀMφⱼ and φᵢᵀKφⱼ (i < j) with the closed-form shapes, simplified: 0 when sympy shows it."""
    if len(shaped) < 2 or lin.mass_matrix.shape[0] > SYMBOLIC_SHAPE_DOF_LIMIT:
        return []
    if any(md.shape_closed_form is None for md in shaped):
        return []
    formulas = []
    for a, md in enumerate(shaped):
        for other in shaped[a + 1 :]:
            u, v = sp.Matrix(md.shape_closed_form), sp.Matrix(other.shape_closed_form)
            i, j = _sub(md.index), _sub(other.index)
            for name, X in (("M", lin.mass_matrix), ("K", lin.stiffness_matrix)):
                product = sp.cancel((u.T * X * v)[0, 0])
                latex = rf"\phi_{{{md.index}}}^T {name} \phi_{{{other.index}}}"
                formulas.append(Labelled(f"φ{i}ᵀ{name}φ{j}", product, latex))
    return [
        Step(
            "Orthogonality of the shapes",
            formulas,
            "with the closed-form shapes: φᵢᵀMφⱼ = φᵢᵀKφⱼ = 0 for i ≠ j, shown by multiplying out",
            "shapes",
        )
    ]


def _one_shape(lin: Linearization, md: Mode, values: dict, names: list[str]) -> Step:
    M, K = lin.mass_matrix, lin.stiffness_matrix
    i = md.index
    formulas: list[Any] = []
    exact = md.shape_closed_form is not None and md.omega_squared is not None
    if M.shape[0] <= SYMBOLIC_SHAPE_DOF_LIMIT:
        if exact:
            dynamic = (K - md.omega_squared * M).applyfunc(sp.cancel)  # reads back from the JSON as itself
            formulas.append(Labelled(f"K − ω{_sub(i)}²M", dynamic, rf"K - \omega_{{{i}}}^{{2}} M"))
        elif md.omega is not None:
            Mn, Kn = M.xreplace(values), K.xreplace(values)
            if not (Mn.free_symbols | Kn.free_symbols):
                dynamic = (Kn - sp.Float(md.omega, 15) ** 2 * Mn).applyfunc(lambda e: number(e) if e else 0)
                formulas.append(Labelled(f"K − ω{_sub(i)}²M", dynamic, rf"K - \omega_{{{i}}}^{{2}} M"))
    phi = sp.Symbol(f"phi_{i}")
    first = 0
    if exact:
        closed = list(md.shape_closed_form or [])
        first = next(j for j, c in enumerate(closed) if c != 0)
        formulas.append(sp.Eq(phi, sp.Matrix(closed), evaluate=False))
        for j, c in enumerate(closed):
            if j != first:
                formulas.append(_ratio(names, j, first, c))
    shape = list(md.shape or [])
    if not exact or any(isinstance(c, sp.Basic) and c.free_symbols for c in md.shape_closed_form or []):
        big = max(range(len(shape)), key=lambda j: abs(shape[j]))
        formulas.append(sp.Eq(phi, sp.Matrix([number(c) for c in shape]), evaluate=False))
        if not exact:
            for j, c in enumerate(shape):
                if j != big:
                    formulas.append(_ratio(names, j, big, number(c)))
    explanation = (
        f"(K − ω{_sub(i)}²M)φ{_sub(i)} = 0 with ω{_sub(i)}² a root of the characteristic equation: "
        "its rows are dependent (the determinant is 0), so they fix only the ratios of the amplitudes"
    )
    explanation += (
        f"; the first component set to 1 ({symbol_text(names[first])})"
        if exact
        else "; in numbers, the largest component set to 1"
    )
    return Step(f"Mode shape {i}", formulas, explanation, "shapes")


def _ratio(names: list[str], j: int, of: int, value: Any) -> Labelled:
    text = f"{symbol_text(names[j])}/{symbol_text(names[of])}"
    latex = rf"{sp.latex(sp.Symbol(names[j]))} / {sp.latex(sp.Symbol(names[of]))}"
    return Labelled(f"amplitude ratio {text}", value, rf"\text{{amplitude ratio }} {latex}")


def _sub(i: int) -> str:
    return str(i).translate(str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉"))


def _shown_shape(md: Mode, values: dict) -> Any:
    """The φᵢ the working shows, in numbers: the closed form (first component 1) where there is one, else the
    numeric shape (largest component 1)."""
    import numpy as np

    if md.shape_closed_form is not None and md.omega_squared is not None:
        closed = [(sp.Integer(1) * c).xreplace(values) for c in md.shape_closed_form]
        if not any(c.free_symbols for c in closed):
            return np.array([float(c) for c in closed], dtype=float)
    return np.array(md.shape, dtype=float)


def _normalisation_steps(lin: Linearization, shaped: list[Mode], values: dict) -> list[Step]:
    """φᵢᵀMφᵢ, φ̂ᵢ = φᵢ/√(φᵢᵀMφᵢ), and Φ̂ᵀMΦ̂ = I, Φ̂ᵀKΦ̂ = diag(ωᵢ²), in numbers."""
    import numpy as np

    Mn, Kn = lin.mass_matrix.xreplace(values), lin.stiffness_matrix.xreplace(values)
    if Mn.free_symbols or Kn.free_symbols or any(md.shape_mass_normalised is None for md in shaped):
        return []
    M = np.array(Mn.tolist(), dtype=float)
    K = np.array(Kn.tolist(), dtype=float)
    formulas: list[Any] = []
    for md in shaped:
        i = md.index
        phi = _shown_shape(md, values)
        formulas.append(Labelled(f"φ{_sub(i)}ᵀMφ{_sub(i)}", number(phi @ M @ phi), rf"\phi_{{{i}}}^T M \phi_{{{i}}}"))
        hat = md.shape_mass_normalised or []
        formulas.append(Labelled(f"φ̂{_sub(i)}", sp.Matrix([number(c) for c in hat]), rf"\hat\phi_{{{i}}}"))
    Phi = np.array([md.shape_mass_normalised for md in shaped], dtype=float).T
    modal_mass, modal_stiffness = Phi.T @ M @ Phi, Phi.T @ K @ Phi
    scale = max(1.0, float(np.abs(modal_stiffness).max()))
    checks = [
        Labelled("Φ̂ᵀMΦ̂", _chopped(modal_mass, 1.0), r"\hat\Phi^T M \hat\Phi"),
        Labelled("Φ̂ᵀKΦ̂", _chopped(modal_stiffness, scale), r"\hat\Phi^T K \hat\Phi"),
    ]
    return [
        Step(
            "Mass normalisation",
            formulas,
            "φ̂ᵢ = φᵢ/√(φᵢᵀMφᵢ), so that φ̂ᵢᵀMφ̂ᵢ = 1 (the sign is free)",
            "shapes",
        ),
        Step(
            "Orthogonality of the modes",
            checks,
            "Φ̂ = [φ̂₁ φ̂₂ …]: φ̂ᵢᵀMφ̂ⱼ = φ̂ᵢᵀKφ̂ⱼ = 0 for i ≠ j (entries below 10⁻⁹ shown as 0), "
            "and the diagonal of Φ̂ᵀKΦ̂ is ωᵢ²: the modes uncouple the equations",
            "shapes",
        ),
    ]


def _complex_number(z: complex) -> Any:
    """z as the working shows it: real and imaginary parts to 10 significant digits (a complex sum of
    full-precision floats would print the part it negates with all 15), rounding noise (1e-12) as 0."""
    scale = max(1.0, abs(z)) * 1e-12
    re, im = (0.0 if abs(x) <= scale else x for x in (z.real, z.imag))
    if not im:
        return number(re)

    def short(x: float) -> Any:
        return sp.Integer(int(x)) if x == int(x) else sp.Float(f"{x:.10g}")

    return short(re) + short(im) * sp.I if re else short(im) * sp.I


def constrained_shape_steps(lin: Linearization, modes: list[Mode], values: dict, every: list[str]) -> list[Step]:
    """Under velocity constraints: the linearized constraints P δq + R δq̇ = 0 over every coordinate, then
    per mode its eigenvalue s, the independent entries (the reduced M, D, K's eigenvector) and the dependent
    ones solving (P_D + s R_D)φ_D = −(P_I + s R_I)φ_I (:mod:`vibcalc.analysis.modal.dependent`); ``every``:
    every coordinate's name, in the file's order."""
    import cmath
    import math

    import numpy as np

    from vibcalc.analysis.modal.dependent import kinematic_numbers

    assert lin.kinematics is not None
    P, R = kinematic_numbers(lin.kinematics, values)
    scale = max(1.0, float(np.max(np.abs(np.vstack([P, R]))))) if P.size else 1.0
    dependent = [every[i] for i in lin.undetermined]
    independent = [name for i, name in enumerate(every) if i not in lin.undetermined]
    steps = [
        Step(
            "Linearized constraints",
            [
                Labelled("P", _chopped(P, scale)),
                Labelled("R", _chopped(R, scale)),
            ],
            "P δq + R δq̇ = 0 over every coordinate ("
            + ", ".join(symbol_text(name) for name in every)
            + "): the position constraints' rows Φ_q (R = 0 there), and A(q) q̇ = 0 about the steady rates "
            "q̇*: R = A, P = ∂(A q̇*)/∂q; in a mode δq = φ e^(s·t) they fix the dependent entries "
            + ", ".join(symbol_text(name) for name in dependent),
            "shapes",
        )
    ]
    for md in modes:
        if md.shape is None or not md.eigenvalues:
            continue
        i = md.index
        phases = [0.0] * len(md.shape) if md.shape_phase_deg is None else list(md.shape_phase_deg)
        phi = [
            complex("nan") if math.isnan(a) else a * cmath.exp(1j * math.radians(b if not math.isnan(b) else 0.0))
            for a, b in zip(md.shape, phases)
        ]
        s = 0j if md.kind == "rigid-body" else complex(md.eigenvalues[0])
        known = [z for k, z in enumerate(phi) if k not in lin.undetermined]
        fixed = [(every[k], phi[k]) for k in lin.undetermined if not cmath.isnan(phi[k])]
        loose = [every[k] for k in lin.undetermined if cmath.isnan(phi[k])]
        formulas: list[Any] = [
            Labelled(f"s{_sub(i)}", _complex_number(s), rf"s_{{{i}}}"),
            sp.Eq(
                sp.Matrix([sp.Symbol(name) for name in independent]),
                sp.Matrix([_complex_number(z) for z in known]),
                evaluate=False,
            ),
        ]
        if fixed:
            formulas.append(
                sp.Eq(
                    sp.Matrix([sp.Symbol(name) for name, _ in fixed]),
                    sp.Matrix([_complex_number(z) for _, z in fixed]),
                    evaluate=False,
                )
            )
        explanation = (
            f"the independent entries: the eigenvector of s{_sub(i)}²M + s{_sub(i)}D + K (largest 1); the dependent "
            f"ones from (P_D + s{_sub(i)}R_D)φ_D = −(P_I + s{_sub(i)}R_I)φ_I"
        )
        if loose:
            explanation += (
                f"; {', '.join(symbol_text(name) for name in loose)} not fixed: at s = 0 the velocity constraints "
                "fix their rates, not their positions"
            )
        steps.append(Step(f"Mode shape {i}", formulas, explanation, "shapes"))
    return steps
