"""The statements of velocity (nonholonomic) constraints: ``rolling`` (a disc rolling without slip on the
ground), ``knife`` (no velocity across a blade) and ``constraint`` with primes (a constraint written on the
velocities). Each becomes rows linear in the velocities q'(t) that vanish along every motion.

A disc of frame D with symmetry axis a (a column of R_D) and radius r touches the plane z = 0 at
P = G − r ĉ, ĉ = (e_z − a_z a)/s the unit vector in the disc's plane pointing up, s = |e_z − a_z a| =
√(1 − a_z²). No slip: v_P = v_G + ω × (P − G) = 0. Its horizontal rows, times s (so that no row divides
by s), are s v_G − r ω × (e_z − a_z a). The centre's height is r·s when the disc stands on the plane, so
s is taken as G_z/r (no square root); the file is refused unless G_z/r > 0, (G_z/r)² = 1 − a_z² and the
vertical row vanishes at the points checked. A knife edge at P along b: v_P · (e_z × b) = 0.
"""

from __future__ import annotations

import math

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.errors import ModelError, PhysicsError, codes
from vibcalc.lang import nodes as syn
from vibcalc.lang import velocity_nodes as vsyn
from vibcalc.lang.derivative import time_derivative
from vibcalc.lang.draft import Draft
from vibcalc.lang.evaluate import TIME
from vibcalc.lang.left_as_is import left_by_trigsimp
from vibcalc.lang.operations import count_operations
from vibcalc.lang.substitution import each_velocity_alone

_TOLERANCE = 1e-9
# fixed small offsets (never random) from the configuration studied, and generic rates, for the checks
_OFFSETS = (0.0731, -0.1317, 0.0543, 0.1902, -0.0887, 0.1154, -0.0624, 0.1449)
_RATES = (0.713, -1.291, 0.557, 1.873, -0.941, 1.207, 0.389, -1.512)


_TRIGSIMP_OPERATIONS = 120  # longer coefficients (a steered wheel on a pitching frame) stay as they are: expand
# and trigsimp of the bicycle's front wheel rows took over a minute, for a form only the working shows
_EXPANDED_OPERATIONS = 400  # a longer row has its coefficients taken by differentiation, without expanding it


_COLLECTED: dict = {}  # row -> its collected form: a function of the expression alone, asked again when the
# same file is loaded again (--set, a sweep's two ends: the parameters stay symbols in the rows)
_COLLECTED_SIZE = 256


def _collected(row):
    """Σ cᵢ q̇ᵢ with each short coefficient cᵢ trig-simplified (sin²φ + cos²φ of a spin cancels)."""
    if row in _COLLECTED:
        return _COLLECTED[row]
    if len(_COLLECTED) >= _COLLECTED_SIZE:
        del _COLLECTED[next(iter(_COLLECTED))]  # the oldest
    _COLLECTED[row] = found = _collected_now(row)
    return found


def _collected_now(row):
    if count_operations(row, above=_EXPANDED_OPERATIONS) > _EXPANDED_OPERATIONS:
        # linear in the velocities: each coefficient by substitution
        velocities = sorted(row.atoms(sp.Derivative), key=str)
        rest, moving = each_velocity_alone(row, velocities)
        return sum((((alone - rest) * v for v, alone in zip(velocities, moving, strict=True))), sp.expand(rest))
    row = sp.expand(row)
    velocities = sorted(row.atoms(sp.Derivative), key=str)
    rest = row - sum((row.coeff(v) * v for v in velocities), sp.Integer(0))
    return sum((_tidied(row.coeff(v)) * v for v in velocities), sp.expand(rest))


def _tidied(coefficient):
    if count_operations(coefficient, above=_TRIGSIMP_OPERATIONS) > _TRIGSIMP_OPERATIONS:
        return coefficient
    if pythagorean_zero(coefficient):
        return sp.Integer(0)  # what trigsimp makes of it, in milliseconds instead of 0.05-0.2 s
    factored = sp.factor_terms(coefficient)
    if left_by_trigsimp(factored):  # -r cos ψ cos θ: trigsimp returns it as it is, at 3-25 ms a call
        return factored
    return sp.trigsimp(factored)


def pythagorean_zero(expr) -> bool:
    """Whether ``expr`` is 0 by sin²a + cos²a = 1 alone: each cosᵏa (k ≥ 2) written with (1 − sin²a), expanded.

    A rolling disc's rows are full of such coefficients (ω × ĉ of a spinning, leaning disc). The rewrite is an
    identity, so True means 0; False means only that this rewrite does not show it (arguments that are related,
    a and 2a, or a cosine in a denominator), and the caller simplifies as before.

    >>> a = sp.Symbol("a")
    >>> pythagorean_zero(sp.sin(a)**2 * sp.cos(a)**2 + sp.cos(a)**4 - sp.cos(a)**2), pythagorean_zero(sp.sin(a))
    (True, False)
    """
    trig = expr.atoms(sp.sin, sp.cos)
    if not trig:
        return False
    pairs = []
    plain = {}
    for argument in {f.args[0] for f in trig}:
        s, c = sp.Dummy(), sp.Dummy()
        plain[sp.sin(argument)], plain[sp.cos(argument)] = s, c
        pairs.append((s, c))
    rewritten = expr.xreplace(plain)
    if rewritten.has(sp.sin, sp.cos):  # a sine inside an argument: not this rewrite's case
        return False
    for s, c in pairs:
        rewritten = rewritten.replace(
            lambda e, c=c: e.is_Pow and e.base == c and e.exp.is_Integer and e.exp >= 2,
            lambda e, s=s, c=c: c ** (e.exp % 2) * (1 - s**2) ** (e.exp // 2),
        )
    return sp.expand(rewritten) == 0


class VelocityStatements(Draft):
    """The handlers of ``rolling``, ``knife`` and ``constraint`` on velocities."""

    velocity_constraints: list[m.VelocityConstraint]

    def _velocity_list(self) -> list[m.VelocityConstraint]:
        if not hasattr(self, "velocity_constraints"):
            self.velocity_constraints = []
        return self.velocity_constraints

    def _check_point(self, exprs: list, shift: int) -> dict:
        """Numbers near the configuration studied: every coordinate at its 'about' value (else 0) plus a small
        fixed offset, every velocity generic, parameters at their values (else generic)."""
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        point: dict = {}
        for i, c in enumerate(self.coordinates):
            base = self.about.get(c.name, sp.Integer(0))
            point[sp.Derivative(c.symbol, TIME)] = _RATES[(i + shift) % len(_RATES)]
            point[c.symbol] = base + _OFFSETS[(i + shift) % len(_OFFSETS)]
        symbols: set = set()
        for e in exprs:
            symbols |= e.free_symbols
        for j, s in enumerate(sorted(symbols - set(values) - {TIME}, key=str)):
            values[s] = 0.7 + 0.137 * j
        values[TIME] = 0.31
        return {**point, **values}

    @staticmethod
    def _value(expr, point: dict) -> float:
        """The real number at ``point``; infinite where there is none (a pole, a complex value), so that a
        check fails rather than passes on a NaN."""
        derivatives = {k: v for k, v in point.items() if isinstance(k, sp.Derivative)}
        rest = {k: v for k, v in point.items() if not isinstance(k, sp.Derivative)}
        try:
            number = float(sp.N(sp.Add(expr).xreplace(derivatives).xreplace(rest)))
        except (TypeError, ValueError, ZeroDivisionError):
            return float("inf")
        return number if math.isfinite(number) else float("inf")

    def _linear_in_velocities(self, row, span) -> None:
        """A row must be linear in the velocities, free of accelerations and of terms without velocities."""
        derivatives = row.atoms(sp.Derivative)
        if any(d.derivative_count > 1 for d in derivatives):
            raise self.error(
                "a velocity constraint cannot hold an acceleration",
                span,
                hint="write it on the velocities: constraint x' = r*phi'",
                code=codes.VELOCITY_CONSTRAINT,
            )
        velocities = sorted(derivatives, key=str)
        free = row.xreplace({v: sp.Integer(0) for v in velocities})
        if sp.simplify(free) != 0:
            raise self.error(
                f"a velocity constraint must be linear in the velocities; this one has a term without any: "
                f"{sp.sstr(free)}",
                span,
                hint="a term free of velocities prescribes a motion; a constraint on positions is written without "
                "primes (constraint x = r*phi)",
                code=codes.VELOCITY_CONSTRAINT,
            )
        for a in velocities:
            for b in velocities:
                if sp.expand(row.diff(a).diff(b)) != 0:
                    raise self.error(
                        "a velocity constraint must be linear in the velocities (no squares or products of them)",
                        span,
                        hint="the constraints vibcalc handles are A(q) q' = 0: rolling, knife edges, "
                        "constraint x' = r*phi'",
                        code=codes.VELOCITY_CONSTRAINT,
                    )

    # ---------------------------------------------------------------- constraint x' = r phi'
    def written_velocity_constraint(self, st: syn.Constraint) -> bool:
        """``constraint lhs = rhs`` with primes: one row lhs − rhs = 0 (False, nothing added: no primes)."""
        lhs = self.scalar(st.lhs, "a velocity constraint", velocities=True)
        rhs = self.scalar(st.rhs, "a velocity constraint", velocities=True)
        if not (lhs.has(sp.Derivative) or rhs.has(sp.Derivative)):
            return False
        row = sp.expand(lhs - rhs)
        self._linear_in_velocities(row, st.span)
        if not row.atoms(sp.Derivative):
            raise self.error("this velocity constraint cancels out", st.span, code=codes.VELOCITY_CONSTRAINT)
        self._velocity_list().append(m.VelocityConstraint("velocity", (row,), ("lhs − rhs",), st.span, self.text(st)))
        return True

    # ---------------------------------------------------------------- knife at P along b
    def stmt_knife(self, st: vsyn.Knife) -> None:
        point = self.vector(st.at, "the point of a knife edge")
        blade = self.vector(st.along, "the direction of a knife edge's blade")
        p, b = list(point.components), list(blade.components)
        if len(p) != len(b) or len(p) not in (2, 3):
            raise self.error(
                "a knife edge's point and blade direction are both 2-D or both 3-D",
                st.span,
                hint="write knife at P along F.x (P a point of the body, F.x an axis of its frame)",
                code=codes.VELOCITY_CONSTRAINT,
            )
        if len(b) == 3 and sp.simplify(b[2]) != 0:
            raise self.error(
                "the blade of a knife edge on the ground lies in the plane z = 0: its direction has a vertical part",
                st.along.span,
                hint="give a horizontal axis of the body (a sleigh turned by 'rotations z theta': F.x)",
                code=codes.VELOCITY_CONSTRAINT,
            )
        velocity = [time_derivative(c) for c in p]
        row = sp.expand(-velocity[0] * b[1] + velocity[1] * b[0])  # v_P · (e_z × b)
        if not row.atoms(sp.Derivative):
            raise self.error(
                "this knife edge constrains nothing: its point does not move across the blade",
                st.span,
                code=codes.VELOCITY_CONSTRAINT,
            )
        self._linear_in_velocities(row, st.span)
        self._velocity_list().append(
            m.VelocityConstraint("knife", (row,), ("v_P · (e_z × b)",), st.span, self.text(st))
        )

    def _stands_on_ground(self, s, a, radius, centre) -> bool:
        """Whether the centre is at r·s above the plane for every configuration (placed from the contact point),
        s = G_z/r the cosine of the lean: checked at two points near the configuration studied."""
        for shift in (0, 3):
            point = self._check_point([s, radius, *centre], shift)
            height, tilt = self._value(s, point), self._value(1 - a[2] ** 2, point)
            if height <= 0 or abs(height**2 - tilt) > 1e-9:
                return False
        return True

    def _off_the_ground(self, st: vsyn.Rolling, more: str) -> ModelError:
        return self.error(
            "the disc's centre is not at the height its radius and tilt put it above the plane z = 0 "
            "(r times the cosine of its lean), so its lowest point is not on the ground",
            st.span,
            hint="place the centre from the contact point: point G = (x, y, 0) + r*L.z, with L the disc's frame "
            "before its spin" + more,
            code=codes.VELOCITY_CONSTRAINT,
        )

    def _contact_written(self, contact) -> bool:
        """Whether a position constraint above says ``contact`` = 0 (its two sides differ by ±``contact``, the same
        sign at each of two points near the configuration studied, where ``contact`` is not 0)."""
        for constraint in self.constraints:
            difference = constraint.lhs - constraint.rhs
            signs = set()
            for shift in (0, 3):
                point = self._check_point([difference, contact], shift)
                value, target = self._value(difference, point), self._value(contact, point)
                if not math.isfinite(target) or abs(target) < 1e-6:
                    break
                signs.add(round(value / target, 9))
            if signs in ({1.0}, {-1.0}):
                return True
        return False

    # ---------------------------------------------------------------- rolling D axis y radius r on ground
    def stmt_rolling(self, st: vsyn.Rolling) -> None:
        entry = self.names.get(st.frame.id)
        if entry is None:
            raise self.undefined(st.frame.id, st.frame.span)
        if entry.kind != "frame":
            raise self.error(
                f"'{st.frame.id}' is not a frame",
                st.frame.span,
                hint="'rolling' names the frame of the disc's body: body m at G frame D ..., then rolling D ...",
                code=codes.WRONG_KIND,
            )
        frame = entry.value
        body = next((e for e in self.elements if isinstance(e, m.RigidBody) and e.frame is frame), None)
        if body is None:
            raise self.error(
                f"no body has the frame '{st.frame.id}' (above this line)",
                st.frame.span,
                hint=f"write the disc's body first: body m at G frame {st.frame.id} inertia (I1, I2, I3)",
                code=codes.VELOCITY_CONSTRAINT,
            )
        axis = st.axis.id
        if axis not in rotations.AXIS_INDEX:
            raise self.error(
                f"unknown axis '{axis}'",
                st.axis.span,
                hint="the disc's axis of symmetry is one of its frame's axes x, y or z",
                code=codes.UNKNOWN_AXIS,
            )
        if st.on is not None and st.on.id != "ground":
            raise self.error(
                f"rolling on '{st.on.id}' is not supported yet: a disc rolls on the ground (the plane z = 0)",
                st.on.span,
                hint="write 'on ground', or leave it out",
                code=codes.VELOCITY_CONSTRAINT,
            )
        radius = self.scalar(st.radius, "the radius of a disc", coordinates=False, time=False)
        R = rotations.orientation(frame)
        a = R[:, rotations.AXIS_INDEX[axis]]
        omega = R * rotations.angular_velocity(frame, TIME)
        up = sp.Matrix([0, 0, 1]) - a[2] * a  # e_z − a_z a = s ĉ, s = √(1 − a_z²)
        centre = sp.Matrix(body.position.components)
        s = centre[2] / radius  # the centre's height is r·s: s without a square root (checked below)
        placed = self._stands_on_ground(s, a, radius, centre)
        if not placed:
            # a centre placed from a frame whose pitch only the contact fixes (a bicycle's front wheel): the file
            # states that contact as a position constraint above, G_z = r √(1 − a_z²), kept implicit
            s = sp.sqrt(1 - a[2] ** 2)
            if not self._contact_written(centre[2] - radius * s):
                raise self._off_the_ground(
                    st,
                    "; or, where the contact fixes a coordinate (a front wheel, the frame's pitch), write it above: "
                    f"constraint G.z = r*sqrt(1 - dot({st.frame.id}.{axis}, (0, 0, 1))^2)",
                )
        v_G = centre.applyfunc(time_derivative)
        no_slip = s * v_G - radius * omega.cross(up)
        # the vertical row only checks a placed centre: a wheel placed by a position constraint skips it
        rows = [_collected(no_slip[i]) for i in ((0, 1, 2) if placed else (0, 1))]
        for shift in (0, 3) if placed else ():
            point = self._check_point([*rows, radius, s], shift)
            vertical = self._value(rows[2], point)
            scale = max(1.0, *(abs(self._value(rows[i], point)) for i in (0, 1)))
            if abs(vertical) > 1e-7 * scale:
                raise self._off_the_ground(st, "")
        self._velocity_list().append(
            m.VelocityConstraint(
                "rolling",
                (rows[0], rows[1]),
                ("s v_P · x", "s v_P · y"),
                st.span,
                self.text(st),
                wheel=(frame, axis, radius, tuple(body.position.components)),
            )
        )


def position_form(constraint: m.VelocityConstraint) -> str | None:
    """The position constraint a written velocity constraint integrates to, as it would be written, or None:
    a row Σ cᵢ qᵢ' whose coefficients hold no coordinate and no t is d/dt(Σ cᵢ qᵢ) = 0, so Σ cᵢ qᵢ is
    constant (rolling written as x' = R·phi' is x = R·phi + a constant).

    >>> x, phi = sp.Function("x")(TIME), sp.Function("phi")(TIME)
    >>> row = sp.Derivative(x, TIME) - sp.Symbol("R") * sp.Derivative(phi, TIME)
    >>> position_form(m.VelocityConstraint("velocity", (row,), ("lhs − rhs",), None, "constraint x' = R*phi'"))
    'x = R*phi'
    """
    if constraint.kind != "velocity" or len(constraint.rows) != 1:
        return None
    row = sp.expand(constraint.rows[0])
    velocities = sorted(row.atoms(sp.Derivative), key=str)
    if not velocities or any(v.derivative_count != 1 or v.variables != (TIME,) for v in velocities):
        return None
    coefficients = [row.diff(v) for v in velocities]
    if any(c.has(sp.Derivative) or c.has(TIME) or c.atoms(sp.core.function.AppliedUndef) for c in coefficients):
        return None  # a coefficient that moves: not this exact differential
    names = {v: sp.Symbol(v.expr.func.__name__) for v in velocities}
    # solved for a coordinate with a number for coefficient where there is one (x' = R·phi': x, not phi)
    first, c0 = min(zip(velocities, coefficients), key=lambda vc: (not vc[1].is_Number, not vc[1].is_positive))
    rest = sp.expand(-(row - c0 * first) / c0).xreplace(names)
    return f"{names[first]} = {sp.sstr(rest)}"


def all_integrable(problem: m.Problem) -> list[tuple[m.VelocityConstraint, str]]:
    """Each velocity constraint with its position form, when every one of them is integrable
    (:func:`position_form`); else empty: written as positions, they need no steady motion."""
    forms = [(c, position_form(c)) for c in problem.velocity_constraints]
    return [(c, form) for c, form in forms if form is not None] if all(f for _, f in forms) and forms else []


def integrable_instead(problem: m.Problem, message: str, span, hint: str) -> tuple[str, object, str]:
    """A refusal's message, line and hint; when every velocity constraint is integrable (x' = R·phi' is
    x = R·phi + a constant), at the first one's line, saying so and showing the position form to write,
    which needs no steady motion (:func:`position_form`)."""
    forms = all_integrable(problem)
    if not forms:
        return message, span, hint
    constraint, form = forms[0]
    rows = ", ".join(f"constraint {f}" for _, f in forms)
    written = constraint.text.removeprefix("constraint ").strip()
    return (
        f"{message}. But {written} is integrable: it says {form} + a constant, a position constraint "
        "written on the velocities",
        constraint.span,
        f"write it as the position constraint it is: {rows} (with its constant where the start is not 0); "
        "then no steady motion is needed",
    )


def velocity_refusal(problem: m.Problem, message: str, hint: str = "", span=None) -> PhysicsError:
    """The analysis's refusal of a problem with velocity constraints, at ``span`` (else the first one's
    line), or at an integrable one's with its position form (:func:`integrable_instead`)."""
    message, span, hint = integrable_instead(problem, message, span or problem.velocity_constraints[0].span, hint)
    return PhysicsError(message, span, hint=hint, source=problem.source)
