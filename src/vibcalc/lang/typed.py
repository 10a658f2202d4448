"""Typed evaluation: a value that must be a number, a point, or a constant.

The statement handlers ask for "a mass" or "the position of a body"; these
checks say in those words what is wrong (a vector where a number belongs, a
velocity in a stiffness, a coordinate in a parameter value).
"""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import Span, codes
from vibcalc.lang.evaluate import TIME, Evaluator

_HUGE = sp.Float(1e308)  # what ``size > 1e308`` sympifies the float to, made once (a loop body asks per pass)


class TypedEvaluator(Evaluator):
    """:class:`Evaluator` with the checks of what kind of value a place takes."""

    def scalar(self, node, what: str, *, velocities=False, coordinates=True, time=True, coordinate_hint=None):
        value = self.expr(node)
        if isinstance(value, m.Vec):
            raise self.error(
                f"{what} must be a number, not a point or vector",
                node.span,
                hint="use P.x, norm(v) or dist(A, B) to get a number from points",
                code=codes.WRONG_KIND,
            )
        self.check_dependence(node, value, what, velocities, coordinates, time, coordinate_hint)
        self.check_real(node, value, what)
        return value

    def check_real(self, node, value, what: str) -> None:
        """Refuses a constant part of ``value`` that is not real (``(-8)^(1/3)`` is the principal, complex
        cube root): a parameter's value is checked where it is given, a number written in place here.

        A subexpression checked before (in an earlier value) is not walked again: P[i] = P[i-1] + ... holds
        the whole of P[i-1], and walking every point's components anew made a 160-link pendulum's checks
        grow with n². Only a value whose every part passed is remembered."""
        found = self._found_real
        stack = [value]
        walked = []
        while stack:
            part = stack.pop()
            if part in found:
                continue
            walked.append(part)
            if part.is_number:
                if part.is_extended_real is False:
                    shown = sp.sstr(part) if len(sp.sstr(part)) < 60 else "a complex number"
                    raise self.error(
                        f"{what} has a part that is not a real number ({shown})",
                        node.span,
                        hint="sqrt or log of a negative number is complex, and so is a fractional power of one: "
                        "(-8)^(1/3) is the principal, complex cube root; the real one is -8^(1/3)",
                        code=codes.NOT_REAL,
                    )
                if part.is_Atom and not part.is_Float and not part.is_Rational:
                    continue  # pi, E: a name of a number
                size = abs(part) if part.is_Atom else sp.Abs(part).evalf(15)
                if size.is_comparable and size > _HUGE:
                    raise self.error(
                        f"{what} has a part too large to compute with (above 1e308)",
                        node.span,
                        hint="values are in SI units; no physical value is this large",
                        code=codes.TOO_LARGE,
                    )
                continue
            stack.extend(part.args)
        found.update(walked)

    def vector(self, node, what: str, *, time=True):
        value = self.expr(node)
        if not isinstance(value, m.Vec):
            raise self.error(
                f"{what} must be a point or vector, not a number",
                node.span,
                hint="a point is written (x, y) or (x, y, z), or named with 'point'",
                code=codes.WRONG_KIND,
            )
        for component in value.components:
            self.check_dependence(node, component, what, False, True, time)
            self.check_real(node, component, what)
        self.note_dimension(value, node.span)
        return value

    def position(self, node, what: str):
        value = self.expr(node)
        if isinstance(value, m.Vec):
            return self.vector(node, what)
        self.check_dependence(node, value, what, False, True, True)
        self.check_real(node, value, what)
        return value

    def _holds(self, value, kind: str) -> bool:
        """``value.has(sp.Derivative)`` (``kind`` "velocity") or ``value.has(TIME)`` ("time"), each
        subexpression found without it remembered: P[i] = P[i-1] + ... holds the whole of P[i-1], and asking
        every point's components anew walked a 320-link pendulum's 51,000 terms per point (n²)."""
        without = self._without[kind]
        stack, walked = [value], []
        while stack:
            part = stack.pop()
            if part in without:
                continue
            if isinstance(part, sp.Derivative) if kind == "velocity" else part == TIME:
                return True
            walked.append(part)
            stack.extend(a for a in part.args if isinstance(a, sp.Basic))
        without.update(walked)
        return False

    def check_dependence(self, node, value, what, velocities, coordinates, time, coordinate_hint=None):
        if not velocities and self._holds(value, "velocity"):
            raise self.error(
                f"{what} cannot depend on velocities",
                node.span,
                hint="velocities (x') belong in 'kinetic', 'damper ... rate' and forces",
                code=codes.WRONG_KIND,
            )
        if not coordinates:
            moving = [f for f in value.atoms(sp.core.function.AppliedUndef)]
            if moving:
                raise self.error(
                    f"{what} cannot depend on the coordinate '{moving[0].func.__name__}'",
                    node.span,
                    hint=coordinate_hint,
                    code=codes.WRONG_KIND,
                )
        if not time and self._holds(value, "time"):
            hint = None
            if what == "a stiffness":  # parametric excitation has a way in
                hint = (
                    "a stiffness varying with time is accepted on 'spring K stretch X' and 'torsion K angle X' "
                    "(periodic: Floquet), or write the energy as 'potential'"
                )
            raise self.error(f"{what} cannot depend on time", node.span, hint=hint, code=codes.WRONG_KIND)

    def note_dimension(self, vec: m.Vec, span: Span) -> None:
        dim = vec.dimension
        if dim is None:
            return
        if dim < 2:
            raise self.error(
                "a point has 2 or 3 components",
                span,
                hint="a position along one line is written as a number, e.g. 'mass m at x'",
                code=codes.WRONG_KIND,
            )
        if self.dimension is None:
            self.dimension, self.dimension_span = dim, span
        elif dim != self.dimension:
            raise self.error(
                f"this point is {dim}-D but the problem is {self.dimension}-D",
                span,
                hint=f"the first {self.dimension}-D point is on line {self.dimension_span.line}"
                if self.dimension_span
                else None,
                code=codes.WRONG_KIND,
            )

    def constant(self, node, what: str):
        """A parameter value or an 'about' value: no coordinates, no time."""
        value = self.expr(node)
        if isinstance(value, m.Vec):
            raise self.error(f"{what} must be a number, not a point", node.span, code=codes.WRONG_KIND)
        moving = value.atoms(sp.core.function.AppliedUndef)
        if moving or value.has(sp.Derivative):
            name = next(iter(moving)).func.__name__ if moving else "a velocity"
            raise self.error(
                f"{what} refers to the coordinate '{name}'",
                node.span,
                hint="a value must be a constant expression of numbers and parameters",
                code=codes.WRONG_KIND,
            )
        if value.has(TIME):
            raise self.error(f"{what} cannot depend on time", node.span, code=codes.WRONG_KIND)
        return value
