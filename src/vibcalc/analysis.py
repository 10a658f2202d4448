"""Analysis: equilibrium, linearization (M, C, G, K) and modal analysis.

Reads :class:`~vibcalc.mechanics.Mechanics`. The small-oscillation matrices
are built directly from the quadratic forms at the equilibrium — M = Σ w JᵀJ
with J the Jacobian of each position, K the Hessian of the effective
potential, C from the Rayleigh function — without deriving the nonlinear
equations of motion. This is exact for small oscillations and cheap.

Coordinates are plain real symbols here (``x`` for ``x(t)``), velocities are
internal symbols.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

from vibcalc import model as m
from vibcalc.budget import attempt
from vibcalc.errors import VibcalcError
from vibcalc.mechanics import Mechanics, tidy
from vibcalc.steps import Labelled, partial

SYMBOLIC_DOF_LIMIT = 3  # closed forms are sought up to this many DOF
SOLVE_SECONDS = 4.0
ROOTS_SECONDS = 4.0
SIMPLIFY_SECONDS = 2.0


@dataclass
class Equilibrium:
    values: dict  # static coordinate symbol -> expression
    multipliers: dict = field(default_factory=dict)
    stability: str = "unknown"  # stable, unstable, neutral, unknown
    numeric: dict | None = None  # name -> float, when parameter values are known
    chosen: bool = False
    how: str = ""  # symbolic, numeric, linear, start

    def named(self) -> dict:
        return {str(k): v for k, v in self.values.items()}


@dataclass
class Mode:
    index: int
    kind: str  # oscillatory, rigid-body, unstable, overdamped
    omega: float | None = None  # natural frequency ω_n [rad/s]
    omega_squared: sp.Expr | None = None  # closed form of ω² (undamped)
    closed_form: sp.Expr | None = None  # closed form of ω
    zeta: float | None = None
    zeta_closed_form: sp.Expr | None = None
    omega_d: float | None = None
    growth_rate: float | None = None  # for unstable modes: e^{σt}
    shape: list | None = None  # largest component 1
    shape_mass_normalised: list | None = None
    initial_state: list | None = None  # (q, q') in the generalized coordinates
    shape_closed_form: list | None = None  # null vector of K − ω²M, first nonzero entry 1

    @property
    def frequency_hz(self) -> float | None:
        return None if self.omega is None else self.omega / (2 * math.pi)

    @property
    def period(self) -> float | None:
        if self.omega is None or self.omega <= 0:
            return None
        return 2 * math.pi / self.omega


class Analysis:
    """Equilibria, linearization and modes of a problem."""

    def __init__(self, mechanics: Mechanics, about: dict | None = None, symbolic: bool | None = None):
        self.mech = mechanics
        self.problem = mechanics.problem
        self.steps = mechanics.steps
        self.notes: list[str] = []
        self.about_override = about  # name -> sympy value, from --about
        dof = mechanics.reduction.degrees_of_freedom
        if symbolic is None:
            symbolic = dof <= SYMBOLIC_DOF_LIMIT or not self.problem.fully_numeric
        self.symbolic = symbolic
        self.values = self.problem.values
        self._mass_cache: dict = {}  # per equilibrium (by id): the matrices before projection
        self._stiffness_cache: dict = {}

    # ---- static symbols ------------------------------------------------------------
    @cached_property
    def q(self) -> list:
        return [sp.Symbol(c.name, real=True) for c in self.mech.reduction.generalized]

    @cached_property
    def v(self) -> list:
        return [sp.Symbol(f"_v_{c.name}", real=True) for c in self.mech.reduction.generalized]

    @cached_property
    def _replacements(self):
        t = self.mech.t
        velocity = {qt.diff(t): v for qt, v in zip(self.mech.q, self.v)}
        position = dict(zip(self.mech.q, self.q))
        return velocity, position

    def static(self, expr):
        if not hasattr(expr, "xreplace"):
            if isinstance(expr, int):
                return sp.Integer(expr)
            return sp.Float(expr) if isinstance(expr, float) else expr
        velocity, position = self._replacements
        out = expr.xreplace(velocity).xreplace(position)
        if not self.symbolic and self.values:
            out = out.xreplace(self.values)
        if out.has(sp.Derivative):
            raise VibcalcError(
                "accelerations or higher derivatives appear in an energy or force",
                hint="energies may contain coordinates and their first derivatives only",
                source=self.problem.source,
            )
        return out

    # ---- quadratic forms -------------------------------------------------------------
    @cached_property
    def inertial(self) -> list:
        """(weight, components r(q, t)) with plain symbols."""
        out = []
        for part in self.mech.inertial_parts:
            weight = self.static(part.weight)
            out.append((weight, [self.static(c) for c in part.components]))
        return out

    @cached_property
    def kinetic_user(self) -> sp.Expr:
        return sp.Add(*[self.static(term.expr) for term in self.mech.kinetic_terms])

    @cached_property
    def velocity_free(self):
        """T0 (the part of T without velocities) and b (coefficients of the linear part)."""
        t = self.mech.t
        T0 = sp.Integer(0)
        b = [sp.Integer(0)] * len(self.q)
        zero_v = {v: 0 for v in self.v}
        for weight, comps in self.inertial:
            rates = [c.diff(t) for c in comps]
            if any(r != 0 for r in rates):
                T0 += weight * sum(r**2 for r in rates) / 2
                for i, qi in enumerate(self.q):
                    b[i] += weight * sum(c.diff(qi) * r for c, r in zip(comps, rates) if c.has(qi))
        if self.kinetic_user != 0:
            T0 += self.kinetic_user.xreplace(zero_v)
            for i, vi in enumerate(self.v):
                b[i] += self.kinetic_user.diff(vi).xreplace(zero_v)
        T0 = _trig_time(T0, t)
        b = [_trig_time(x, t) for x in b]
        return T0, b

    @cached_property
    def potential(self) -> sp.Expr:
        return self.static(self.mech.potential_energy)

    @cached_property
    def effective_potential(self) -> sp.Expr:
        T0, _ = self.velocity_free
        return self.potential - T0

    @cached_property
    def forces(self):
        """Static loads Q0(q), and the full Q(q, v) for the linear terms."""
        t = self.mech.t
        static_loads = []
        full = []
        excitation = False
        for f in self.mech.generalized_forces:
            f = self.static(f)
            full.append(f)
            zero_v = f.xreplace({v: 0 for v in self.v})
            constant_part = sp.Add(*[a for a in sp.Add.make_args(sp.expand(zero_v)) if not a.has(t)])
            if sp.expand(zero_v - constant_part) != 0:
                excitation = True
            static_loads.append(constant_part)
        if excitation:
            self.notes.append(
                "time-dependent forces are excitation: they do not change the natural "
                "frequencies and are left out of the free-vibration analysis"
            )
        return static_loads, full

    @cached_property
    def constraint_functions(self) -> list:
        out = []
        for g, constraint in self.mech.reduction.implicit:
            gs = self.static(g)
            if gs.has(self.mech.t):
                raise VibcalcError(
                    "an implicit constraint that moves with time is not supported",
                    constraint.span,
                    hint="write it explicitly, solved for one coordinate",
                    source=self.problem.source,
                )
            out.append(gs)
        return out

    @cached_property
    def lam(self) -> list:
        return [sp.Symbol(f"lambda{j + 1}" if len(self.constraint_functions) > 1 else "lambda")
                for j in range(len(self.constraint_functions))]

    @cached_property
    def gradient(self) -> list:
        """Static equations: ∂V_eff/∂q − Q0 − Σ λ ∂g/∂q."""
        loads, _ = self.forces
        V = self.effective_potential
        grad = []
        for i, qi in enumerate(self.q):
            gi = V.diff(qi) - loads[i]
            for lam, g in zip(self.lam, self.constraint_functions):
                gi -= lam * g.diff(qi)
            grad.append(gi)
        return grad

    @cached_property
    def hessian(self) -> sp.Matrix:
        """∂(gradient)/∂q, differentiating only where a coordinate appears."""
        n = len(self.q)
        H = sp.zeros(n, n)
        for i, gi in enumerate(self.gradient):
            present = gi.free_symbols
            for j, qj in enumerate(self.q):
                if qj in present:
                    H[i, j] = gi.diff(qj)
        return H

    # ---- equilibrium ------------------------------------------------------------------
    def start(self) -> dict:
        about = dict(self.problem.about)
        if self.about_override:
            about.update(self.about_override)
        names = {str(q): q for q in self.q}
        start = {q: sp.Integer(0) for q in self.q}
        for name, value in about.items():
            if name not in names:
                coordinate = self.problem.coordinate(name)
                eliminated = coordinate is not None and coordinate.symbol in self.mech.reduction.eliminated
                if eliminated:
                    constraint = self.mech.reduction.eliminated_by[coordinate.symbol]
                    raise VibcalcError(
                        f"'about' names '{name}', which the constraint on line "
                        f"{constraint.span.line} eliminates",
                        self.problem.about_span,
                        hint="give the starting value of a generalized coordinate: "
                        + ", ".join(names),
                        source=self.problem.source,
                    )
                raise VibcalcError(
                    f"'about' names '{name}', which is not a coordinate",
                    self.problem.about_span,
                    source=self.problem.source,
                )
            start[names[name]] = value
        return start

    @cached_property
    def equilibria(self) -> list[Equilibrium]:
        found = self._find_equilibria()
        for eq in found:
            self._classify(eq)
        self._choose(found)
        self._record_equilibria(found)
        return found

    @property
    def equilibrium(self) -> Equilibrium:
        return next(e for e in self.equilibria if e.chosen)

    def _residual_zero(self, point: dict) -> bool:
        equations = [g.xreplace(point) for g in self.gradient]
        equations += [c.xreplace(point) for c in self.constraint_functions]
        for e in equations:
            if e == 0:
                continue
            simplified, ok = attempt(SIMPLIFY_SECONDS, sp.simplify, e)
            if not ok or simplified != 0:
                return False
        return True

    def _find_equilibria(self) -> list[Equilibrium]:
        start = self.start()
        unknowns = list(self.q) + list(self.lam)
        equations = list(self.gradient) + list(self.constraint_functions)
        # 1. linear statics (springs and loads): one equilibrium, solved exactly
        if not self.lam and not any(h.free_symbols & set(self.q) for h in self.hessian):
            return [self._linear_equilibrium(start)]
        # 2. a few coordinates: all equilibria symbolically, within a time budget
        if len(unknowns) <= 4 and self.symbolic:
            solutions, ok = attempt(SOLVE_SECONDS, sp.solve, equations, unknowns, dict=True)
            if ok and solutions:
                result = self._from_solutions(solutions, start)
                if result:
                    return result + self._half_turn_equilibria(result)
            timed_out = not ok
        else:
            timed_out = False
        found = self._start_or_numeric_equilibrium(start)
        if timed_out:
            how = "at the starting point" if found.how == "start" else "numerically"
            self.notes.append(f"the symbolic search for every equilibrium ran out of time; one was found {how}")
        return [found]

    def _start_or_numeric_equilibrium(self, start: dict) -> Equilibrium:
        # 3. the starting point itself (hanging pendulums, symmetric systems)
        if not self.lam:
            if self._residual_zero(start):
                return Equilibrium(dict(start), how="start")
        else:
            point = dict(start)
            lam_solution = self._multipliers_at(point)
            if lam_solution is not None and self._residual_zero({**point, **lam_solution}):
                return Equilibrium(point, lam_solution, how="start")
        # 4. numbers from the start
        if self.problem.fully_numeric:
            return self._numeric_equilibrium(start)
        raise VibcalcError(
            "could not find an equilibrium symbolically",
            hint="give the parameters values (in the file or with --set) so it can be found "
            "numerically, or say where to start with 'about'",
            source=self.problem.source,
        )

    @cached_property
    def angle_coordinates(self) -> list:
        """Coordinates that appear inside sin or cos of the static equations."""
        return [q for q in self.q if any(f.has(q) for g in self.gradient for f in g.atoms(sp.sin, sp.cos))]

    def _half_turn_equilibria(self, found: list[Equilibrium]) -> list[Equilibrium]:
        """Equilibria that differ from a found one by half a turn of an angle.

        sympy's solve reaches trigonometric equations through tan(θ/2), which
        cannot represent θ = π, so the hoop's top would be lost; try each
        numeric angle shifted by π and keep the shift if the statics hold."""
        angles = self.angle_coordinates
        known = {tuple(sp.srepr(v) for v in eq.values.values()) for eq in found}
        extra = []
        for eq in found:
            for q in angles:
                value = eq.values[q]
                if not (value / sp.pi).is_rational:
                    continue
                shifted = value + sp.pi if (value / sp.pi) <= 0 else value - sp.pi
                point = {**eq.values, q: shifted}
                key = tuple(sp.srepr(v) for v in point.values())
                if key in known:
                    continue
                multipliers = self._multipliers_at(point)
                if multipliers is None or not self._residual_zero({**point, **multipliers}):
                    continue
                known.add(key)
                extra.append(Equilibrium(point, multipliers, how="symbolic"))
        return extra

    def _multipliers_at(self, point: dict):
        if not self.lam:
            return {}
        equations = [g.xreplace(point) for g in self.gradient]
        solution, ok = attempt(SOLVE_SECONDS, sp.solve, equations, self.lam, dict=True)
        if ok and solution:
            return solution[0]
        return None

    def _linear_equilibrium(self, start: dict) -> Equilibrium:
        H = self.hessian
        zero = {q: 0 for q in self.q}
        rhs = sp.Matrix([-g.xreplace(zero) for g in self.gradient])
        n = len(self.q)
        rank = H.rank() if n <= 12 else _numeric_rank(H, self.values)
        if rank < n:
            values = self._least_squares_statics(H, rhs, start)
            return Equilibrium(values, how="linear")
        if n <= 12 or self.symbolic:
            solution = H.LUsolve(rhs)
            values = {q: sp.factor(sp.cancel(s)) if s.free_symbols else s for q, s in zip(self.q, solution)}
        else:
            import numpy as np

            Hn = np.array(H.xreplace(self.values).evalf(), dtype=float)
            bn = np.array(rhs.xreplace(self.values).evalf(), dtype=float).ravel()
            solution = np.linalg.solve(Hn, bn)
            values = {q: sp.Float(s, 15) for q, s in zip(self.q, solution)}
        return Equilibrium(values, how="linear")

    def _least_squares_statics(self, H, rhs, start):
        """Singular statics: keep free directions at their start, solve the rest."""
        n = len(self.q)
        values = dict(start)
        pivots = H.rref()[1]
        free = [j for j in range(n) if j not in pivots]
        known = {self.q[j]: start[self.q[j]] for j in free}
        unknowns = [self.q[j] for j in pivots]
        equations = [g.xreplace(known) for g in self.gradient]
        solution, ok = attempt(SOLVE_SECONDS, sp.solve, equations, unknowns, dict=True)
        if not ok or (not solution and any(sp.simplify(e) != 0 for e in equations)):
            raise VibcalcError(
                "there is no static equilibrium: a load acts along a direction nothing resists",
                hint="check the springs and constraints, or the direction of gravity",
                source=self.problem.source,
            )
        if solution:
            values.update(solution[0])
        return values

    def _from_solutions(self, solutions, start) -> list[Equilibrium]:
        out = []
        seen = set()
        for solution in solutions:
            point = {q: solution.get(q, start[q]) for q in self.q}
            free = {s for v in point.values() for s in v.free_symbols} & set(self.q)
            if free:
                point = {q: v.xreplace({f: start[f] for f in free}) for q, v in point.items()}
            lam = {l_: solution[l_].xreplace(point) for l_ in self.lam if l_ in solution}
            if len(lam) < len(self.lam):
                extra = self._multipliers_at(point)
                if extra is None:
                    continue
                lam.update(extra)
            if not all(_maybe_real(v, self.values) for v in point.values()):
                continue
            point = {q: _wrap_angle(_prettier_angle(v, self.values), self.values)
                     if q in self.angle_coordinates else v for q, v in point.items()}
            key = tuple(sp.srepr(v) for v in point.values())
            if key in seen:
                continue
            seen.add(key)
            out.append(Equilibrium(point, lam, how="symbolic"))
        return out

    def _numeric_equilibrium(self, start) -> Equilibrium:
        import numpy as np
        from scipy.optimize import root

        unknowns = list(self.q) + list(self.lam)
        equations = [e.xreplace(self.values) for e in list(self.gradient) + list(self.constraint_functions)]
        f = sp.lambdify([unknowns], equations, modules="numpy")
        jac = sp.lambdify([unknowns], sp.Matrix(equations).jacobian(unknowns), modules="numpy")
        x0 = [float(start[q].xreplace(self.values)) for q in self.q] + [0.0] * len(self.lam)
        result = root(lambda x: np.asarray(f(x), dtype=float), x0,
                      jac=lambda x: np.asarray(jac(x), dtype=float), method="hybr", tol=1e-12)
        residual = np.max(np.abs(np.asarray(f(result.x), dtype=float))) if len(x0) else 0.0
        if not result.success and residual > 1e-8:
            raise VibcalcError(
                "no equilibrium was found near the starting point",
                hint="give a better start with 'about' (or --about), or check the forces",
                source=self.problem.source,
            )
        values = {q: sp.Float(x, 15) for q, x in zip(self.q, result.x)}
        lam = {l_: sp.Float(x, 15) for l_, x in zip(self.lam, result.x[len(self.q):])}
        return Equilibrium(values, lam, how="numeric")

    # ---- stability --------------------------------------------------------------------
    def _tangent_basis(self, eq: Equilibrium):
        if not self.constraint_functions:
            return None
        A = sp.Matrix([[g.diff(q) for q in self.q] for g in self.constraint_functions]).xreplace(eq.values)
        A = A.applyfunc(lambda e: sp.simplify(e) if e.free_symbols else e)
        rank = A.rank(simplify=True)
        if rank < len(self.constraint_functions):
            lines = ", ".join(str(c.span.line) for _, c in self.mech.reduction.implicit)
            raise VibcalcError(
                f"the constraints on lines {lines} are not independent at the equilibrium",
                hint="one of them is redundant there (their gradients are parallel)",
                source=self.problem.source,
            )
        basis = A.nullspace(simplify=True)
        return sp.Matrix.hstack(*basis) if basis else sp.zeros(len(self.q), 0)

    def stiffness_at(self, eq: Equilibrium) -> sp.Matrix:
        key = id(eq)
        if key not in self._stiffness_cache:
            self._stiffness_cache[key] = self._stiffness_at(eq)
        return self._stiffness_cache[key]

    def _stiffness_at(self, eq: Equilibrium) -> sp.Matrix:
        point = {**eq.values, **eq.multipliers}
        K = self.hessian.xreplace(point)
        _, full = self.forces
        zero_v = {v: 0 for v in self.v}
        for i, Qi in enumerate(full):
            for j, qj in enumerate(self.q):
                if Qi.has(qj):
                    K[i, j] -= Qi.diff(qj).xreplace(zero_v).xreplace(point)
        return K.applyfunc(lambda e: _trig_time(e, self.mech.t))

    def _classify(self, eq: Equilibrium) -> None:
        K = self.stiffness_at(eq)
        N = self._tangent_basis(eq)
        if N is not None:
            K = N.T * K * N
        M = self.mass_matrix_at(eq, N)
        if not (K.xreplace(self.values).free_symbols | M.xreplace(self.values).free_symbols):
            import numpy as np

            Kn = _to_numpy(K, self.values)
            Mn = _to_numpy(M, self.values)
            try:
                lam = np.linalg.eigvals(np.linalg.solve(Mn, Kn)).real if len(Kn) else np.array([])
            except np.linalg.LinAlgError:
                lam = np.linalg.eigvalsh(Kn) if len(Kn) else np.array([])
            scale = max(1.0, float(np.max(np.abs(lam)))) if len(lam) else 1.0
            if np.any(lam < -1e-9 * scale):
                eq.stability = "unstable"
            elif np.any(np.abs(lam) <= 1e-9 * scale):
                eq.stability = "neutral"
            else:
                eq.stability = "stable"
            eq.numeric = {str(q): float(v.xreplace(self.values)) for q, v in eq.values.items()
                          if not v.xreplace(self.values).free_symbols}
            return
        minors = [K[:k, :k].det() for k in range(1, K.shape[0] + 1)]
        signs = []
        for minor in minors:
            simplified, ok = attempt(SIMPLIFY_SECONDS, sp.simplify, minor)
            signs.append(simplified.is_positive if ok else None)
        if all(s is True for s in signs):
            eq.stability = "stable"
        elif minors and (sp.simplify(minors[-1]).is_negative or any(
                sp.simplify(K[i, i]).is_negative for i in range(K.shape[0]))):
            eq.stability = "unstable"
        elif minors and sp.simplify(minors[-1]) == 0:
            eq.stability = "neutral"
        else:
            eq.stability = "unknown"

    def _choose(self, found: list[Equilibrium]) -> None:
        about = dict(self.problem.about)
        if self.about_override:
            about.update(self.about_override)
        if about and len(found) > 1:
            start = self.start()
            best = min(found, key=lambda e: _distance(e.values, start, self.values))
            best.chosen = True
            return
        # among equals, prefer the equilibrium whose coordinates are not negative
        ordered = sorted(found, key=lambda e: _negativity(e.values, self.values))
        for preference in ("stable", "neutral", "unknown"):
            for eq in ordered:
                if eq.stability == preference:
                    eq.chosen = True
                    return
        found[0].chosen = True
        self.notes.append(
            "no stable equilibrium was found; the one analysed is unstable"
        )

    def _record_equilibria(self, found: list[Equilibrium]) -> None:
        formulas = []
        V = sp.Symbol("V_eff") if self.velocity_free[0] != 0 else sp.Symbol("V")
        self.steps.add(
            "equilibrium",
            "Static equations",
            lambda: [_partial_label(str(V), str(q), tidy(g)) for q, g in zip(self.q, self.gradient)]
            + [sp.Eq(g, 0) for g in self.constraint_functions],
            "the equilibrium makes the effective potential stationary"
            + (" (V_eff = V − T₀, T₀ the velocity-free part of T)" if str(V) == "V_eff" else "")
            + (" on the constraints" if self.lam else ""),
        )
        for eq in found:
            formulas.append([sp.Eq(q, v) for q, v in eq.values.items()])
        explanation = "; ".join(
            f"{i + 1}: {eq.stability}{' (analysed)' if eq.chosen else ''}" for i, eq in enumerate(found)
        )
        self.steps.add("equilibrium", "Equilibria", formulas, explanation)
        chosen = next(e for e in found if e.chosen)
        deflections = self.static_deflections(chosen)
        if deflections:
            self.steps.add(
                "equilibrium",
                "Static deflection",
                [Labelled(f"stretch of '{text}'", value) for text, value in deflections],
                "how far each spring is stretched at the equilibrium",
            )

    def static_deflections(self, eq: Equilibrium) -> list[tuple[str, sp.Expr]]:
        """(spring, stretch at the equilibrium) for every spring."""
        out = []
        for element in self.problem.elements_of(m.Spring):
            stretch = self.static(self.mech.substitute(self.mech.spring_stretch(element)))
            value = stretch.xreplace(eq.values)
            if value.has(self.mech.t):
                continue
            simplified, ok = attempt(SIMPLIFY_SECONDS, sp.simplify, value)
            out.append((element.text, simplified if ok else value))
        return out

    # ---- linearization ------------------------------------------------------------------
    def mass_matrix_at(self, eq: Equilibrium, N=None) -> sp.Matrix:
        key = id(eq)
        if key not in self._mass_cache:
            self._mass_cache[key] = self._mass_matrix_at(eq)
        M = self._mass_cache[key]
        return N.T * M * N if N is not None else M

    def _mass_matrix_at(self, eq: Equilibrium) -> sp.Matrix:
        n = len(self.q)
        M = sp.zeros(n, n)
        point = eq.values
        for weight, comps in self.inertial:
            for c in comps:
                row = [c.diff(q).xreplace(point) if c.has(q) else 0 for q in self.q]
                nz = [(i, r) for i, r in enumerate(row) if r != 0]
                for i, ri in nz:
                    for j, rj in nz:
                        M[i, j] += weight * ri * rj
        if self.kinetic_user != 0:
            for i, vi in enumerate(self.v):
                dTi = self.kinetic_user.diff(vi)
                for j, vj in enumerate(self.v):
                    if dTi.has(vj):
                        M[i, j] += dTi.diff(vj).xreplace({v: 0 for v in self.v}).xreplace(point)
        return M.applyfunc(lambda e: _trig_time(e, self.mech.t))

    @cached_property
    def tangent_basis(self):
        return self._tangent_basis(self.equilibrium)

    @cached_property
    def mass_matrix(self) -> sp.Matrix:
        return self.mass_matrix_at(self.equilibrium, self.tangent_basis)

    @cached_property
    def stiffness_matrix(self) -> sp.Matrix:
        K = self.stiffness_at(self.equilibrium)
        N = self.tangent_basis
        return N.T * K * N if N is not None else K

    @cached_property
    def damping_matrix(self) -> sp.Matrix:
        n = len(self.q)
        C = sp.zeros(n, n)
        point = self.equilibrium.values
        zero_v = {v: 0 for v in self.v}
        D = self.static(self.mech.dissipation)
        if D != 0:
            for i, vi in enumerate(self.v):
                dDi = D.diff(vi)
                for j, vj in enumerate(self.v):
                    if dDi.has(vj):
                        C[i, j] += dDi.diff(vj).xreplace(zero_v).xreplace(point)
        _, full = self.forces
        for i, Qi in enumerate(full):
            for j, vj in enumerate(self.v):
                if Qi.has(vj):
                    C[i, j] -= Qi.diff(vj).xreplace(zero_v).xreplace(point)
        C = C.applyfunc(lambda e: _trig_time(e, self.mech.t))
        N = self.tangent_basis
        return N.T * C * N if N is not None else C

    @cached_property
    def gyroscopic_matrix(self) -> sp.Matrix:
        _, b = self.velocity_free
        n = len(self.q)
        B = sp.zeros(n, n)
        point = self.equilibrium.values
        for i, bi in enumerate(b):
            for j, qj in enumerate(self.q):
                if bi.has(qj):
                    B[i, j] = bi.diff(qj).xreplace(point)
        G = (B - B.T).applyfunc(lambda e: _trig_time(sp.expand(e), self.mech.t))
        N = self.tangent_basis
        return N.T * G * N if N is not None else G

    def check_autonomous(self) -> None:
        t = self.mech.t
        for name, matrix in (("mass", self.mass_matrix), ("stiffness", self.stiffness_matrix),
                             ("damping", self.damping_matrix), ("gyroscopic", self.gyroscopic_matrix)):
            if matrix.has(t):
                raise VibcalcError(
                    f"the linearized {name} matrix depends on time",
                    hint="prescribed motion must be steady (e.g. constant rotation) for natural frequencies to exist",
                    source=self.problem.source,
                )

    def record_linearization(self) -> None:
        self.steps.add(
            "linearization",
            "Mass matrix",
            sp.Eq(sp.Symbol("M"), self.mass_matrix, evaluate=False),
            "M = Σ m JᵀJ + Σ I ∇φ∇φᵀ at the equilibrium (J: Jacobian of each position)"
            + (", on the constraint's tangent space" if self.tangent_basis is not None else ""),
        )
        self.steps.add(
            "linearization",
            "Stiffness matrix",
            sp.Eq(sp.Symbol("K"), self.stiffness_matrix, evaluate=False),
            "K = ∂²V_eff/∂q∂q at the equilibrium"
            + (" (+ λ ∂²g/∂q∂q)" if self.lam else ""),
        )
        if self.damping_matrix != sp.zeros(*self.damping_matrix.shape):
            self.steps.add(
                "linearization",
                "Damping matrix",
                sp.Eq(sp.Symbol("C"), self.damping_matrix, evaluate=False),
                "C = ∂²D/∂q'∂q' at the equilibrium",
            )
        if self.gyroscopic_matrix != sp.zeros(*self.gyroscopic_matrix.shape):
            self.steps.add(
                "linearization",
                "Gyroscopic matrix",
                sp.Eq(sp.Symbol("G"), self.gyroscopic_matrix, evaluate=False),
                "from the terms of T linear in the velocities",
            )

    # ---- modes --------------------------------------------------------------------------
    @cached_property
    def damped(self) -> bool:
        return any(e != 0 for e in self.damping_matrix) or any(e != 0 for e in self.gyroscopic_matrix)

    @cached_property
    def closed_forms(self) -> list[sp.Expr] | None:
        """ω² for each mode, symbolically, when the characteristic equation allows."""
        M, K = self.mass_matrix, self.stiffness_matrix
        n = M.shape[0]
        if n == 0 or n > SYMBOLIC_DOF_LIMIT or not self.symbolic:
            return None
        # det(K − ω²M) gives the natural frequencies exactly only without
        # gyroscopic coupling, and with damping only for one degree of freedom
        if any(e != 0 for e in self.gyroscopic_matrix):
            return None
        if n > 1 and any(e != 0 for e in self.damping_matrix):
            return None
        w2 = sp.Dummy("omega2")  # ω², the unknown of det(K − ω²M) = 0
        shown = {w2: sp.Symbol("omega", positive=True) ** 2}
        if M.is_diagonal() and K.is_diagonal():
            roots = []
            for i in range(n):
                ratio = _tidy_ratio(K[i, i], M[i, i])
                if ratio.has(sp.sin, sp.cos, sp.atan, sp.acos, sp.asin):
                    simplified, ok = attempt(SIMPLIFY_SECONDS, _simplify_trig, ratio)
                    ratio = simplified if ok else ratio
                roots.append(ratio)
            product = sp.Mul(*[(K[i, i] - w2 * M[i, i]) for i in range(n)], evaluate=False)
            self.steps.add(
                "modes",
                "Characteristic equation",
                sp.Eq(product.xreplace(shown), 0),
                "det(K − ω²M) = 0; M and K are diagonal, so the coordinates are already modal",
            )
            return roots
        char, ok = attempt(ROOTS_SECONDS, lambda: sp.factor((K - w2 * M).det()))
        if not ok:
            self.notes.append("the characteristic polynomial took too long; frequencies are numeric")
            return None
        self.steps.add("modes", "Characteristic equation", sp.Eq(char.xreplace(shown), 0), "det(K − ω²M) = 0")
        # factors and quadratics only: Cardano's formulas are no textbook closed form
        roots, ok = attempt(ROOTS_SECONDS, sp.roots, sp.Poly(char, w2), cubics=False, quartics=False)
        if not ok or roots is None or sum(roots.values()) != n:
            self.notes.append("the characteristic equation has no closed-form roots; frequencies are numeric")
            return None
        out = []
        for root, multiplicity in roots.items():
            simplified, ok = attempt(SIMPLIFY_SECONDS, _simplify_trig, root)
            out.extend([simplified if ok else root] * multiplicity)
        return out

    @cached_property
    def modes(self) -> list[Mode]:
        self.check_autonomous()
        self.record_linearization()
        n = self.mass_matrix.shape[0]
        closed = self.closed_forms
        numeric = self.problem.fully_numeric or not (
            self.mass_matrix.free_symbols | self.stiffness_matrix.free_symbols
            | self.damping_matrix.free_symbols | self.gyroscopic_matrix.free_symbols
        )
        if numeric:
            modes = self._numeric_modes()
            if closed is not None:
                self._attach_closed_forms(modes, closed)
        elif closed is not None:
            modes = [self._symbolic_mode(i, w2) for i, w2 in enumerate(closed)]
        else:
            raise VibcalcError(
                f"no closed form was found for this {n}-degree-of-freedom system",
                hint="give the parameters values (in the file or with --set) to get numbers",
                source=self.problem.source,
            )
        if closed is not None:
            self._attach_symbolic_shapes(modes)
        if n == 1 and self.damped and closed is not None:
            C = self.damping_matrix[0, 0]
            if self.gyroscopic_matrix[0, 0] == 0:
                zeta = sp.simplify(C / (2 * sp.sqrt(self.stiffness_matrix[0, 0] * self.mass_matrix[0, 0])))
                modes[0].zeta_closed_form = zeta
        self._record_modes(modes)
        return modes

    def _attach_symbolic_shapes(self, modes: list[Mode]) -> None:
        """Closed-form shapes: the null vector of K − ω²M for each closed-form ω²,
        mapped to the coordinates (through the tangent basis for implicit
        constraints), scaled so that the first nonzero entry is 1."""
        M, K = self.mass_matrix, self.stiffness_matrix
        N = self.tangent_basis
        for mode in modes:
            if mode.omega_squared is None:
                continue
            basis, ok = attempt(SIMPLIFY_SECONDS, lambda: (K - mode.omega_squared * M).nullspace(simplify=True))
            if not ok or len(basis) != 1:
                continue  # repeated frequencies have no single shape
            vector = N * basis[0] if N is not None else basis[0]
            pivot = next((x for x in vector if x != 0), None)
            if pivot is None:
                continue
            shape, ok = attempt(SIMPLIFY_SECONDS, lambda: [sp.simplify(x / pivot) for x in vector])
            if ok:
                mode.shape_closed_form = shape

    def _symbolic_mode(self, index: int, w2) -> Mode:
        if w2 == 0:
            return Mode(index + 1, "rigid-body", omega=0.0, omega_squared=w2, closed_form=sp.Integer(0))
        kind = "unstable" if w2.is_negative else "oscillatory"
        omega = sp.sqrt(w2, evaluate=False) if not w2.is_negative else sp.sqrt(_negated(w2), evaluate=False)
        return Mode(index + 1, kind, omega_squared=w2, closed_form=omega)

    def _attach_closed_forms(self, modes: list[Mode], closed: list) -> None:
        values = []
        for w2 in closed:
            number = complex(sp.N(w2.xreplace(self.values)))
            values.append((number.real, w2))
        values.sort(key=lambda pair: pair[0])
        by_kind = sorted(modes, key=lambda md: _signed_w2(md))
        for mode, (number, w2) in zip(by_kind, values):
            mode.omega_squared = w2
            if w2 == 0:
                mode.closed_form = sp.Integer(0)
            elif number < 0:
                mode.closed_form = sp.sqrt(_negated(w2), evaluate=False)
            else:
                mode.closed_form = sp.sqrt(w2, evaluate=False)

    def _numeric_modes(self) -> list[Mode]:
        from vibcalc.modal import modal_analysis

        M = _to_numpy(self.mass_matrix, self.values)
        K = _to_numpy(self.stiffness_matrix, self.values)
        C = _to_numpy(self.damping_matrix, self.values)
        G = _to_numpy(self.gyroscopic_matrix, self.values)
        try:
            results = modal_analysis(M, K, C + G if self.damped else None)
        except ValueError as exc:
            raise VibcalcError(str(exc), hint="every coordinate must carry inertia (a mass, body, rotor or kinetic term)",
                               source=self.problem.source) from None
        import numpy as np

        N = self.tangent_basis
        modes = []
        for i, r in enumerate(results):
            shape = r.shape
            state = r.initial_state
            if N is not None and shape is not None:
                Nn = _to_numpy(N, self.values)
                shape = Nn @ np.asarray(shape)
                scale = shape[np.argmax(np.abs(shape))]
                shape = shape / scale
                half = len(state) // 2
                state = np.concatenate([Nn @ state[:half], Nn @ state[half:]]) / scale
            modes.append(
                Mode(
                    i + 1,
                    r.kind,
                    omega=r.omega,
                    zeta=r.zeta,
                    omega_d=r.omega_d,
                    growth_rate=r.growth_rate,
                    shape=None if shape is None else [float(x) for x in shape],
                    shape_mass_normalised=None if r.shape_mass_normalised is None or N is not None
                    else [float(x) for x in r.shape_mass_normalised],
                    initial_state=None if state is None else [float(x) for x in state],
                )
            )
        return modes

    def _record_modes(self, modes: list[Mode]) -> None:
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
        self.steps.add(
            "modes",
            "Natural frequencies",
            formulas,
            "; ".join(words) or "ω = √(ω²) for each root of the characteristic equation",
        )

    @property
    def coordinate_names(self) -> list[str]:
        return [str(q) for q in self.q]


# ---- helpers ---------------------------------------------------------------------------


def _simplify_trig(expr):
    """simplify, after expanding trig functions of sums and multiples
    (cos(2·atan(u)) becomes rational in u)."""
    if expr.has(sp.sin, sp.cos, sp.tan):
        candidate = sp.simplify(sp.expand_trig(expr))
        plain_simplified = sp.simplify(expr)
        return min((candidate, plain_simplified), key=sp.count_ops)
    return sp.simplify(expr)


_TEST_POINT = (2.7182818, 3.1415927, 1.4142136, 1.7320508, 2.2360680, 2.6457513)


def _test_values(expr, values):
    """Numbers for the symbols of ``expr``: the problem's values, else a fixed
    generic positive point (for checking that two forms agree)."""
    point = dict(values or {})
    for i, symbol in enumerate(sorted(expr.free_symbols - set(point), key=str)):
        point[symbol] = _TEST_POINT[i % len(_TEST_POINT)] * (1 + i // len(_TEST_POINT))
    return point


def _prettier_angle(value, values):
    """An angle found as ``-2·atan(u)`` is often ``-acos(c)`` with a simple c."""
    if not value.free_symbols or not value.has(sp.atan, sp.asin):
        return value
    cosine, ok = attempt(SIMPLIFY_SECONDS, lambda: sp.simplify(sp.expand_trig(sp.cos(value))))
    if not ok or cosine.has(sp.sin, sp.cos, sp.tan, sp.atan):
        return value
    point = _test_values(value, values)
    number = complex(sp.N(value.xreplace(point)))
    candidate = sp.acos(cosine) if number.real >= 0 else -sp.acos(cosine)
    if abs(complex(sp.N(candidate.xreplace(point))) - number) > 1e-9 * max(1.0, abs(number)):
        return value
    return candidate if sp.count_ops(candidate) < sp.count_ops(value) else value


def _partial_label(of: str, wrt: str, expr) -> Labelled:
    text, latex = partial(of, wrt)
    return Labelled(text, expr, latex)


def _trig_time(expr, t):
    if hasattr(expr, "has") and expr.has(t):
        return sp.trigsimp(sp.expand(expr))
    return expr


def _tidy_ratio(k, mass):
    """k/m in the shape a textbook prints: the fewer operations, as written on a tie."""
    ratio = k / mass
    if ratio.count_ops() < 60:
        cancelled = sp.cancel(ratio)
        if cancelled.count_ops() < ratio.count_ops():
            return cancelled
    return ratio


def _negated(w2):
    """−ω² (the squared growth rate of an unstable mode) in its simplest form."""
    candidates = [-w2, sp.expand(-w2), sp.cancel(-w2)]
    return min(candidates, key=sp.count_ops)


def _signed_w2(mode: Mode) -> float:
    if mode.kind == "rigid-body":
        return 0.0
    if mode.kind == "unstable":
        return -(mode.growth_rate or 0.0) ** 2
    return (mode.omega or 0.0) ** 2


def _maybe_real(value, values) -> bool:
    if value.is_real is False:
        return False
    if values:
        number = complex(sp.N(value.xreplace(values)))
        if abs(number.imag) > 1e-9 * max(1.0, abs(number.real)):
            return False
    return True


def _wrap_angle(value, values):
    """The same angle in (−π, π]: −acos(c) + 2π becomes −acos(c)."""
    number = complex(sp.N(value.xreplace(_test_values(value, values)))).real
    turns = math.floor((number + math.pi) / (2 * math.pi) - 1e-12) if number > math.pi else (
        math.ceil((number - math.pi) / (2 * math.pi)) if number <= -math.pi else 0)
    return value - 2 * sp.pi * turns if turns else value


def _negativity(point: dict, values) -> int:
    count = 0
    for v in point.values():
        number = complex(sp.N(v.xreplace(_test_values(v, values))))
        count += number.real < -1e-12
    return count


def _distance(point: dict, start: dict, values) -> float:
    total = 0.0
    for q, v in point.items():
        expr = (v - start[q]).xreplace(values or {})
        expr = expr.xreplace({s: 1 for s in expr.free_symbols})
        total += abs(complex(sp.N(expr))) ** 2
    return total


def _to_numpy(matrix: sp.Matrix, values):
    import numpy as np

    if matrix.shape[0] == 0:
        return np.zeros((0, 0))
    numeric = matrix.xreplace(values) if values else matrix
    try:
        return np.array(numeric.evalf(), dtype=float)
    except TypeError:
        missing = sorted(str(s) for s in numeric.free_symbols)
        raise VibcalcError(
            "numbers need values for: " + ", ".join(missing),
            hint="give them values in 'parameters:' or with --set",
        ) from None


def _numeric_rank(H, values) -> int:
    import numpy as np

    return int(np.linalg.matrix_rank(_to_numpy(H, values)))
