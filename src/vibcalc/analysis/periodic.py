"""Time-varying linearizations: forced, periodic (Floquet) or refused — never frozen.

When the system depends on t explicitly (prescribed motion, time-dependent
forces), the linearized equations about an equilibrium q0 are

    M(t) q̈ + C(t) q̇ + K(t) q = r(t),

taken here straight from Lagrange's equations in the plain symbols of
:class:`~vibcalc.analysis.forms.StaticForms` (with p = ∂L/∂q̇,
f = ṗ − ∂L/∂q + ∂D/∂q̇ − Q; M = ∂f/∂q̈, C = ∂f/∂q̇, K = ∂f/∂q at q0, at rest).
That includes the term ∂p/∂t, which the time-free matrices leave out. Then

* M, C, K constant (a steady rotation, or excitation that only forces the
  system): the time-free analysis stands — ``kind`` "steady" or "forced";
* periodic in t (every t inside sin/cos of commensurate frequencies): the
  monodromy matrix Φ(T) of x' = A(t) x over one period T is integrated
  (vibcalc.dop853; scipy's Radau where stiff), its eigenvalues are the Floquet
  multipliers μ, the characteristic exponents are ln(μ)/T, and the equilibrium
  is stable when every |μ| ≤ 1;
* otherwise a refusal that names the line bringing in t.

Why it is over 400 lines: it is one job, the linearization in t and its verdict (steady, forced, periodic or
refused), with the period's detection and the monodromy they need.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import replace
from fractions import Fraction
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.equilibria.search import EquilibriumSearch
from vibcalc.analysis.forms import StaticForms, inertia_holds
from vibcalc.analysis.multipliers import LOOSER, Floquet, multiplier_errors
from vibcalc.analysis.support import complex_entries, lambdify_numeric, numpy_modules, test_values
from vibcalc.errors import VibcalcError
from vibcalc.records import frozen_record
from vibcalc.runtime.deadline import Deadline

SAMPLE_TIMES = (0.0, 0.3183099, 0.7071068, 1.4142136, 2.7182818, 4.1231056)
MULTIPLIER_TOLERANCE = 1e-6  # |μ| above 1 + this: a growing solution
MAX_PERIOD_RATIO = 200  # a common period longer than this many of the shortest: quasi-periodic


@frozen_record
class TimeVariation:
    """How the linearization depends on t: "none", "steady", "forced" or "periodic"."""

    kind: str
    floquet: tuple[Floquet | None, ...] = ()  # per equilibrium of the search, when periodic
    frequencies: tuple[float, ...] = ()  # angular frequencies of the coefficients, rad/s
    constant: tuple = ()  # steady or forced: (M, C, K) at t = 0 per equilibrium, to check the time-free ones

    @property
    def periodic(self) -> bool:
        return self.kind == "periodic"


def depends_on_time(forms: StaticForms) -> bool:
    """Whether anything in the system contains t explicitly."""
    t = forms.t
    if inertia_holds(forms, t):  # m(t) too
        return True
    parts = (forms.kinetic_user, forms.potential, forms.dissipation, *forms.forces)
    return any(hasattr(e, "has") and e.has(t) for e in parts)


def linear_time_varying(forms: StaticForms, point: dict) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """M(t), C(t), K(t) and the residual r(t) of Lagrange's equations linearized at ``point``."""
    rows, (dM, dC, dK), rest = _lagrange_rows(forms)
    n = len(forms.q)

    def at(expr):
        return expr.xreplace(rest).xreplace(point)

    M = sp.Matrix(n, n, lambda i, j: at(dM[i][j]))
    C = sp.Matrix(n, n, lambda i, j: at(dC[i][j]))
    K = sp.Matrix(n, n, lambda i, j: at(dK[i][j]))
    r = sp.Matrix(n, 1, lambda i, _: at(rows[i]))
    return M, C, K, r


_ROWS: list = []  # [(forms, rows)]: the last few systems' Lagrange rows (every equilibrium asks for the same)


def lagrange_rows(forms: StaticForms) -> tuple[list, tuple]:
    """The nonlinear Lagrange rows f_i = 0 of ``forms`` (as :func:`_lagrange_rows`) and the accelerations'
    symbols a_i they hold, built once per system."""
    rows, _, rest = _lagrange_rows(forms)
    return rows, tuple(s for s in rest if s not in set(forms.v))


def _lagrange_rows(forms: StaticForms) -> tuple[list, tuple, dict]:
    """f_i = d/dt ∂L/∂q̇_i − ∂L/∂q_i + ∂D/∂q̇_i − Q_i (− Σ λ ∂g/∂q_i) with q̈ = a, the accelerations, their
    derivatives by a, q̇ and q, and the substitution of rest (q̇ = q̈ = 0); built once per system, whatever
    the point."""
    for known, rows in _ROWS:
        if known is forms:
            return rows
    built = _build_lagrange_rows(forms)
    _ROWS.append((forms, built))
    del _ROWS[:-4]
    return built


def _build_lagrange_rows(forms: StaticForms) -> tuple[list, tuple, dict]:
    t, q, v = forms.t, forms.q, forms.v
    n = len(q)
    a = tuple(sp.Dummy(f"a_{qi}") for qi in q)
    L = forms.kinetic_user - forms.potential
    for weight, comps in forms.inertial:
        for c in comps:
            rate = sum((c.diff(qj) * vj for qj, vj in zip(q, v)), c.diff(t))
            L += weight * rate**2 / 2
    rows = []
    for i in range(n):
        p = L.diff(v[i])
        f = p.diff(t) + sum(p.diff(q[j]) * v[j] + p.diff(v[j]) * a[j] for j in range(n))
        f += -L.diff(q[i]) + forms.dissipation.diff(v[i]) - forms.forces[i]
        f -= sum((lam * g.diff(q[i]) for lam, g in zip(forms.lam, forms.constraint_functions)), sp.Integer(0))
        rows.append(f)
    rest = {**{vi: 0 for vi in v}, **{ai: 0 for ai in a}}
    derivatives = tuple([[f.diff(x[j]) for j in range(n)] for f in rows] for x in (a, v, q))
    return rows, derivatives, rest


def varies_with_time(matrix: sp.Matrix, t: sp.Symbol, values: dict) -> bool:
    """Whether ``matrix`` changes with t (numbers at sample times; symbols at a generic point)."""
    if not matrix.has(t):
        return False
    numeric = matrix.xreplace(values)
    numeric = numeric.xreplace(test_values(numeric.xreplace({t: 1}), {}))
    samples = complex_entries(numeric.xreplace({t: SAMPLE_TIMES[0]}))
    scale = max([abs(x) for x in samples] + [1e-300])
    for time in SAMPLE_TIMES[1:]:
        other = complex_entries(numeric.xreplace({t: time}))
        if any(abs(x - y) > 1e-9 * scale for x, y in zip(samples, other)):
            return True
    return False


def _numbers(matrix: sp.Matrix, t: sp.Symbol, values: dict, time: float) -> list[complex]:
    numeric = matrix.xreplace(values)
    numeric = numeric.xreplace(test_values(numeric.xreplace({t: 1}), {}))
    return complex_entries(numeric.xreplace({t: time}))


def excitation_at(forms: StaticForms, point: dict) -> sp.Matrix:
    """The forces' part that depends on t at rest at ``point`` (excitation, left out of the free vibration):
    the residual less it is what the motion of the system itself leaves at rest."""
    rest = {vi: sp.Integer(0) for vi in forms.v}
    return sp.Matrix([(f.xreplace(rest) - load).xreplace(point) for f, load in zip(forms.forces, forms.static_loads)])


def _nonzero(r: sp.Matrix, t: sp.Symbol, values: dict, scale: sp.Matrix) -> bool:
    """Whether the residual r(t) at the equilibrium is not zero at some sample time (relative to K)."""
    if all(e == 0 for e in r):
        return False
    size = max([abs(x) for time in SAMPLE_TIMES for x in _numbers(scale, t, values, time)] + [1.0])
    return any(abs(x) > 1e-9 * size for time in SAMPLE_TIMES for x in _numbers(r, t, values, time))


def has_explicit_time(expr: Any, t: sp.Symbol) -> bool:
    """Whether ``expr`` contains t other than through the coordinates q(t) and their rates q'(t) (a damper's
    ``x'`` is not time).

    >>> t = sp.Symbol("t"); x = sp.Function("x")(t)
    >>> has_explicit_time(x.diff(t), t), has_explicit_time(x * sp.cos(t), t)
    (False, True)
    """
    if not hasattr(expr, "has") or not expr.has(t):
        return False
    rates = {d: sp.Dummy() for d in expr.atoms(sp.Derivative)}
    expr = expr.xreplace(rates) if rates else expr
    moving = {f: sp.Dummy() for f in expr.atoms(sp.core.function.AppliedUndef)}
    return expr.xreplace(moving).has(t) if moving else expr.has(t)


def time_line(problem: m.Problem, t: sp.Symbol) -> Any:
    """The span of the first point, element or constraint that brings t in explicitly (for refusals)."""
    for point in problem.points:
        if any(has_explicit_time(c, t) for c in point.position.components):
            return point.span
    for element in problem.elements:
        for value in vars(element).values():
            items = value.components if isinstance(value, m.Vec) else (value,)
            if any(has_explicit_time(c, t) for c in items):
                return element.span
    for constraint in problem.constraints:
        if has_explicit_time(constraint.lhs - constraint.rhs, t):
            return constraint.span
    return None


def _frequencies(matrices: list[sp.Matrix], t: sp.Symbol) -> list[float] | None:
    """The angular frequencies of every sin/cos of t in the matrices, or None if t appears otherwise.

    Products and powers are first written as sums of single sinusoids (cos²(Ωt) = (1 + cos 2Ωt)/2): an
    asymmetric rotor's stiffness seen from the inertial frame turns at 2Ω, and its period is π/Ω, not 2π/Ω.

    >>> t = sp.Symbol("t")
    >>> _frequencies([sp.Matrix([[sp.cos(3 * t) ** 2, sp.sin(3 * t) * sp.cos(3 * t)]])], t)
    [6.0, 6.0]
    """
    from sympy.simplify.fu import TR8

    found: list[float] = []
    for matrix in matrices:
        for entry in matrix:
            if not entry.has(t):
                continue
            entry = sp.expand(TR8(entry))  # products of sinusoids as sums: the harmonics A(t) holds
            trig = [f for f in entry.atoms(sp.sin, sp.cos, sp.tan) if f.has(t)]
            for f in trig:
                arg = sp.expand(f.args[0])
                rate = arg.diff(t)
                if rate.free_symbols or arg.diff(t, 2) != 0 or rate == 0:
                    return None
                found.append(abs(float(rate)))
            replaced = entry.xreplace({f: sp.Dummy() for f in trig})
            if replaced.has(t):
                return None
    return found


def common_period(frequencies: list[float]) -> float | None:
    """The common period of sinusoids at these angular frequencies (None if incommensurate)."""
    base = min(frequencies)
    ratios = []
    for w in frequencies:
        ratio = Fraction(w / base).limit_denominator(MAX_PERIOD_RATIO)
        if abs(float(ratio) - w / base) > 1e-9 * (w / base):
            return None
        ratios.append(ratio)
    numerator = 0
    denominator = 1
    for r in ratios:
        numerator = math.gcd(numerator, r.numerator)
        denominator = denominator * r.denominator // math.gcd(denominator, r.denominator)
    fundamental = base * numerator / denominator
    period = 2 * math.pi / fundamental
    if period * max(frequencies) / (2 * math.pi) > MAX_PERIOD_RATIO:
        return None
    return period


# A(t) is stiff over a period when its fastest rate times the period passes this: an explicit method
# would then take steps the size of the fastest decay (a damper of c = 1e4 took DOP853 a minute), so
# the monodromy is integrated by Radau with A(t) as its Jacobian. Decided from A at fixed sample times,
# a function of the problem alone; every bundled problem stays far below it (DOP853, as before).
STIFF = 1000.0
STIFF_SAMPLES = 16


def monodromy(
    M: sp.Matrix,
    C: sp.Matrix,
    K: sp.Matrix,
    t: sp.Symbol,
    period: float,
    deadline: Deadline | None = None,
    looser: float = 1.0,
) -> Any:
    """Φ(T) of x' = A(t) x, x = (q, q̇), A = [[0, I], [−M⁻¹K, −M⁻¹C]], integrated over one period (the
    tolerances ``looser`` times the usual: the second integration :func:`floquet` bounds the first by).

    The run's ``deadline`` is checked at every evaluation of A (the integration stops with
    :class:`~vibcalc.runtime.deadline.DeadlineExpired`, which the run reports as E301).
    """
    import numpy as np

    n = M.shape[0]
    fM, fC, fK = (lambdify_numeric(t, X, numpy_modules()) for X in (M, C, K))

    def A(time: float):
        if deadline is not None:
            deadline.check()
        Mt = np.array(fM(time), dtype=float)
        rhs = -np.linalg.solve(Mt, np.hstack([np.array(fK(time), dtype=float), np.array(fC(time), dtype=float)]))
        top = np.hstack([np.zeros((n, n)), np.eye(n)])
        return np.vstack([top, rhs])

    def flow(time, y):
        return (A(time) @ y.reshape(2 * n, 2 * n)).ravel()

    samples = np.linspace(0.0, period, STIFF_SAMPLES, endpoint=False)
    fastest = max(float(np.max(np.abs(np.linalg.eigvals(A(s))))) for s in samples)
    start = np.eye(2 * n).ravel()
    if fastest * period > STIFF:
        from scipy.integrate import solve_ivp

        def jacobian(time, y):
            return np.kron(A(time), np.eye(2 * n))  # y is Φ row by row: d(AΦ)/dΦ

        solution = solve_ivp(
            flow, (0.0, period), start, method="Radau", jac=jacobian, rtol=1e-10 * looser, atol=1e-12 * looser
        )
        if not solution.success:
            raise VibcalcError(f"the Floquet monodromy could not be integrated ({solution.message})")
        return solution.y[:, -1].reshape(2 * n, 2 * n)
    # solve_ivp's DOP853 step for step, without importing scipy.integrate (≈ 0.3 s with scipy.optimize)
    from vibcalc.dop853 import integrate

    run = integrate(flow, period, start, 1e-11 * looser, 1e-13 * looser)
    if run.status != 0:
        raise VibcalcError(f"the Floquet monodromy could not be integrated ({run.message})")
    return run.y.reshape(2 * n, 2 * n)


def floquet(
    M: sp.Matrix, C: sp.Matrix, K: sp.Matrix, t: sp.Symbol, period: float, deadline: Deadline | None = None
) -> Floquet:
    """Multipliers, characteristic exponents and stability of the periodic linearization, each multiplier
    with a bound on its error (:func:`multiplier_errors`)."""
    import numpy as np

    phi = monodromy(M, C, K, t, period, deadline)
    multipliers = tuple(complex(mu) for mu in np.linalg.eigvals(phi))
    coarse = tuple(complex(mu) for mu in np.linalg.eigvals(monodromy(M, C, K, t, period, deadline, LOOSER)))
    errors = multiplier_errors(multipliers, coarse, float(np.linalg.norm(phi, 2)))
    exponents = tuple(cmath.log(mu) / period if mu != 0 else complex(-math.inf) for mu in multipliers)
    unstable = max(abs(mu) for mu in multipliers) > 1 + MULTIPLIER_TOLERANCE
    order = sorted(range(len(multipliers)), key=lambda i: -abs(multipliers[i]))
    return Floquet(
        period,
        tuple(multipliers[i] for i in order),
        tuple(exponents[i] for i in order),
        "unstable" if unstable else "stable",
        tuple(errors[i] for i in order),
    )


def time_variation(
    forms: StaticForms, search: EquilibriumSearch, problem: m.Problem, deadline: Deadline | None = None
) -> TimeVariation:
    """How the linearizations at the equilibria found depend on time (see the module docstring).

    Refuses (naming the line that brings in t) when they vary but not periodically, or when
    a Floquet analysis would need numbers that are not given.
    """
    if not depends_on_time(forms):
        return TimeVariation("none")
    t = forms.t
    values = forms.values
    linear = []
    for eq in search.equilibria:
        if any(hasattr(v, "has") and v.has(t) for v in eq.values.values()):
            raise VibcalcError(
                "the system has no equilibrium: the rest position found moves with time",
                time_line(problem, t),
                hint="prescribed motion or a moving constraint forces the system; "
                "vibcalc analyses free vibration about a fixed equilibrium",
                source=problem.source,
            )
        linear.append(linear_time_varying(forms, {**eq.values, **eq.multipliers}))
    varying = [any(varies_with_time(X, t, values) for X in (M, C, K)) for M, C, K, _ in linear]
    if not any(varying):
        forced = any(_nonzero(r, t, values, scale=K) for _, _, K, r in linear)
        constant = tuple(tuple(X.xreplace({t: 0}) for X in (M, C, K)) for M, C, K, _ in linear)
        return TimeVariation("forced" if forced else "steady", constant=constant)
    line = time_line(problem, t)
    for eq, (_, _, K, r) in zip(search.equilibria, linear):
        if _nonzero(r + excitation_at(forms, {**eq.values, **eq.multipliers}), t, values, scale=K):
            where = ", ".join(f"{q} = {sp.sstr(v)}" for q, v in eq.values.items())
            raise VibcalcError(
                f"the prescribed motion forces the system directly: at {where} the equations of motion do not "
                "hold at rest at every t, so there is no equilibrium",
                line,
                hint="a pivot moving on a circle drives the pendulum at every angle; vibcalc analyses vibration "
                "about an equilibrium (a pivot shaken along the line of a rest position, as in Kapitza's "
                "pendulum, keeps one)",
                source=problem.source,
            )
    if forms.lam:
        raise VibcalcError(
            "the linearization varies with time and the problem has an implicit constraint",
            line,
            hint="a Floquet analysis needs explicit constraints: solve the constraint for one coordinate",
            source=problem.source,
        )
    numeric = [tuple(X.xreplace(values) for X in (M, C, K)) for M, C, K, _ in linear]
    symbols = set().union(*(X.free_symbols for mats in numeric for X in mats)) - {t}
    if symbols:
        missing = ", ".join(sorted(str(s) for s in symbols))
        raise VibcalcError(
            "the linearization varies periodically with time: a Floquet analysis needs numbers for " + missing,
            line,
            hint="give the parameters values (in the file or with --set)",
            source=problem.source,
        )
    frequencies = _frequencies([X for mats in numeric for X in mats], t)
    period = common_period(frequencies) if frequencies else None
    if frequencies is None or period is None:
        raise VibcalcError(
            "the linearized equations depend on time but not periodically",
            line,
            hint="natural frequencies need time-independent coefficients, Floquet analysis periodic ones "
            "(sin and cos of commensurate multiples of t)",
            source=problem.source,
        )
    results = tuple(floquet(M, C, K, t, period, deadline) for M, C, K in numeric)
    return TimeVariation("periodic", results, tuple(sorted(set(frequencies))))


def with_floquet_stability(search: EquilibriumSearch, variation: TimeVariation) -> EquilibriumSearch:
    """The search with each equilibrium's stability from its Floquet multipliers."""
    if not variation.periodic:
        return search
    equilibria = tuple(
        replace(eq, stability=result.stability) if result is not None else eq
        for eq, result in zip(search.equilibria, variation.floquet)
    )
    none_stable = all(eq.stability != "stable" for eq in equilibria)
    return replace(search, equilibria=equilibria, none_stable=none_stable)


def check_time_free(lin: Any, variation: TimeVariation, index: int, values: dict, problem: m.Problem) -> None:
    """Refuse when the time-free M, C + G, K miss a term that Lagrange's equations with t have
    (e.g. the inertia of a uniformly accelerated pivot): a wrong number is worse than no number."""
    if not variation.constant or lin.tangent_basis is not None:
        return
    import numpy as np

    M, C, K = variation.constant[index]
    pairs = ((M, lin.mass_matrix), (C, lin.damping_matrix + lin.gyroscopic_matrix), (K, lin.stiffness_matrix))
    for ours, theirs in pairs:
        difference = (ours - theirs).xreplace(values)
        both = (ours.xreplace(values), difference)
        point = test_values(sp.Matrix.hstack(*both), {})
        scale, gap = (np.abs(np.array(X.xreplace(point).evalf(), dtype=complex)).max(initial=0.0) for X in both)
        if gap > 1e-8 * max(scale, 1e-300):
            raise VibcalcError(
                "the prescribed motion adds terms to the linearized equations that this analysis leaves out",
                time_line(problem, problem.time),
                hint="this combination of prescribed motion and forces is not supported yet; "
                "the time-free matrices would give a wrong answer",
                source=problem.source,
            )
