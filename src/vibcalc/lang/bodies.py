"""The statements of 3-D rigid bodies: ``frame``, ``body … frame … inertia …`` and ``steady φ' = w``, the
axes of a frame as vectors (``F.z``), and the checks of the whole model they need (an inertia that no
body can have, a rotation sequence singular where the system is studied).

The kinematics (rotation matrices, ω) is :mod:`vibcalc.rotations`'; the energies are the mechanics'.
"""

from __future__ import annotations

import difflib

import sympy as sp

from vibcalc import model as m
from vibcalc import rotations
from vibcalc.errors import ProblemWarning, Span, codes
from vibcalc.lang import nodes as syn
from vibcalc.lang.draft import Draft
from vibcalc.lang.evaluate import TIME

_AXES = tuple(rotations.AXIS_INDEX)
_TOLERANCE = 1e-9
# fixed generic values (never random: output is a function of the input) for the symbols a check meets
_GENERIC = (0.7310, 1.3172, 0.5429, 1.9021, 0.8867, 1.1537, 0.6243, 1.4489)


def _generic_point(exprs, values: dict, shift: int = 0) -> dict:
    """Numbers for every symbol and coordinate of ``exprs``: the parameters' values, else generic ones."""
    point: dict = dict(values)
    symbols: set = set()
    functions: set = set()
    for e in exprs:
        symbols |= e.free_symbols
        functions |= e.atoms(sp.core.function.AppliedUndef)
    names = sorted(symbols - set(point), key=str) + sorted(functions, key=str)
    for i, s in enumerate(names):
        point[s] = _GENERIC[(i + shift) % len(_GENERIC)] * (1 + (i + shift) // len(_GENERIC))
    return point


def _number(expr, point: dict) -> float:
    return float(sp.N(sp.Add(expr).xreplace(point)))


def _own_moving(frame: m.Frame, coordinate_symbols: set) -> list:
    """The frame's own rotations whose angles hold a coordinate."""
    return [angle for _, angle in frame.rotations if angle.atoms(sp.core.function.AppliedUndef) & coordinate_symbols]


def _independent_rates(columns: sp.Matrix, inherited: int) -> bool:
    """Whether the axis rates of a frame's chain (columns, the parent's first) can follow every small
    rotation: independent when there are at most three; with more (a wheel on a leaning, pitching frame),
    spanning all three axes, with the frame's own rotations independent of each other."""

    def regular(block: sp.Matrix) -> bool:
        gram = block.T * block if block.cols <= 3 else block * block.T
        return float(abs(gram.evalf(30).det())) > 1e-10

    if columns.cols <= 3:
        return regular(columns)
    own = columns[:, inherited:]
    return regular(columns) and (own.cols < 2 or regular(own))


class BodyStatements(Draft):
    """The handlers of ``frame``, the 3-D ``body`` and ``steady φ' = w``."""

    frames: list[m.Frame]
    steady_rate: sp.Expr | None

    def _frames(self) -> list[m.Frame]:
        if not hasattr(self, "frames"):
            self.frames = []
        return self.frames

    # ---------------------------------------------------------------- frames
    def stmt_frame(self, st: syn.Frame) -> None:
        parent = None
        if st.parent is not None:
            entry = self.names.get(st.parent.id)
            if entry is None:
                raise self.undefined(st.parent.id, st.parent.span)
            if entry.kind != "frame":
                raise self.error(
                    f"'{st.parent.id}' is not a frame",
                    st.parent.span,
                    hint="'in' names a frame defined before: frame B in A rotations z phi",
                    code=codes.WRONG_KIND,
                )
            parent = entry.value
        turns = []
        for rotation in st.rotations:
            axis = rotation.axis.id
            if axis not in _AXES:
                close = difflib.get_close_matches(axis.lower(), _AXES, n=1, cutoff=0.1)
                raise self.error(
                    f"unknown axis '{axis}'",
                    rotation.axis.span,
                    hint="a rotation is about an axis x, y or z of the frame as turned so far, e.g. 'z psi'"
                    + (f"; did you mean '{close[0]}'?" if close else ""),
                    code=codes.UNKNOWN_AXIS,
                )
            angle = self.scalar(rotation.angle, "the angle of a rotation")
            turns.append((axis, angle))
        frame = m.Frame(st.name.id, tuple(turns), parent, st.span, tuple(r.span for r in st.rotations))
        self.declare(st.name.id, st.name.span, "frame", frame)
        self._frames().append(frame)

    def _expr_Name(self, node: syn.Name):
        entry = self.names.get(node.id)
        if entry is not None and entry.kind == "frame":
            raise self.error(
                f"'{node.id}' is a frame, not a value",
                node.span,
                hint=f"its axes are the vectors {node.id}.x, {node.id}.y and {node.id}.z (ground components)",
                code=codes.WRONG_KIND,
            )
        return super()._expr_Name(node)

    def _expr_Component(self, node: syn.Component):
        if isinstance(node.operand, syn.Name):
            entry = self.names.get(node.operand.id)
            if entry is not None and entry.kind == "frame":
                if node.axis not in _AXES:
                    raise self.error(
                        f"a frame has no axis '.{node.axis}'",
                        node.axis_span,
                        hint="its axes are .x, .y and .z",
                        code=codes.UNKNOWN_AXIS,
                    )
                column = rotations.orientation(entry.value)[:, rotations.AXIS_INDEX[node.axis]]
                return m.Vec(tuple(column))
        return super()._expr_Component(node)

    # ---------------------------------------------------------------- bodies
    def stmt_rigid_body(self, st: syn.RigidBody) -> None:
        mass = self.scalar(st.mass, "a mass", coordinates=False, time=False)
        centre = self.vector(st.at, "the centre of a body")
        if not centre.components:  # O
            centre = m.Vec((sp.Integer(0),) * 3)
            self.note_dimension(centre, st.at.span)
        if len(centre.components) != 3:
            raise self.error(
                "the centre of a body with a frame is a 3-D point",
                st.at.span,
                hint="write it with three components, e.g. l*F.z, or use the planar 'body m, J at G angle phi'",
                code=codes.WRONG_KIND,
            )
        entry = self.names.get(st.frame.id)
        if entry is None:
            raise self.undefined(st.frame.id, st.frame.span)
        if entry.kind != "frame":
            raise self.error(
                f"'{st.frame.id}' is not a frame",
                st.frame.span,
                hint="define the body's axes first: frame F rotations x alpha, y beta, z gamma",
                code=codes.WRONG_KIND,
            )
        frame = entry.value
        if st.inertia is None:
            end = st.span.end_col or st.span.col
            raise self.error(
                "a 3-D body needs its inertia",
                Span(st.span.line, end, end + 1),
                hint=f"give its principal moments along {st.frame.id}'s axes, e.g. 'inertia (I1, I2, I3)', or the "
                "tensor 'inertia ((Ixx, Ixy, Ixz), (Ixy, Iyy, Iyz), (Ixz, Iyz, Izz))' (about G, or 'about P')",
                code=codes.BODY_INERTIA,
            )
        written = self._inertia(st.inertia)
        about = offset = None
        inertia = written
        if st.about is not None:
            point = self.vector(st.about, "the point an inertia is about") if not self._is_origin(st.about) else None
            where = point.components if point is not None else (0, 0, 0)
            if len(where) != 3:
                raise self.error("the point an inertia is about is a 3-D point", st.about.span, code=codes.WRONG_KIND)
            offset = self._body_offset(centre, where, frame, st.about)
            d = sp.Matrix(offset)
            shift = mass * ((d.T * d)[0, 0] * sp.eye(3) - d * d.T)
            inertia = tuple(tuple(sp.expand(written[i][j] - shift[i, j]) for j in range(3)) for i in range(3))
            about = st.about.id if isinstance(st.about, syn.Name) else "P"
        self._check_inertia(inertia, written, st, about)
        self.elements.append(
            m.RigidBody(
                st.span,
                self.text(st),
                mass,
                centre,
                frame,
                inertia,
                written=written if about is not None else None,
                about=about,
                offset=offset,
            )
        )

    @staticmethod
    def _is_origin(node) -> bool:
        return isinstance(node, syn.Name) and node.id == "O"

    def _inertia(self, node) -> tuple:
        """Rows of the tensor: ``(I1, I2, I3)`` principal, or three rows of three."""
        usage = (
            "the inertia of a 3-D body is its principal moments along the body's axes, (I1, I2, I3), or its "
            "tensor ((Ixx, Ixy, Ixz), (Ixy, Iyy, Iyz), (Ixz, Iyz, Izz)) in those axes"
        )
        if not isinstance(node, syn.Vector) or len(node.items) != 3:
            raise self.error(usage, node.span, code=codes.BODY_INERTIA)
        rows = list(node.items)
        if all(isinstance(row, syn.Vector) for row in rows):
            tensor = [row for row in rows if isinstance(row, syn.Vector)]
            if any(len(row.items) != 3 for row in tensor):
                raise self.error(usage, node.span, code=codes.BODY_INERTIA)
            values = [
                [self.scalar(x, "a moment of inertia", coordinates=False, time=False) for x in row.items]
                for row in tensor
            ]
            for i in range(3):
                for j in range(i + 1, 3):
                    if sp.expand(values[i][j] - values[j][i]) != 0:
                        raise self.error(
                            f"the inertia tensor is not symmetric: row {i + 1}, column {j + 1} is "
                            f"{sp.sstr(values[i][j])} and row {j + 1}, column {i + 1} is {sp.sstr(values[j][i])}",
                            tensor[j].items[i].span,
                            hint="a product of inertia appears twice, equal: I_xy in row 1 and in row 2",
                            code=codes.BODY_INERTIA,
                        )
            return tuple(tuple(row) for row in values)
        if any(isinstance(row, syn.Vector) for row in rows):
            raise self.error(usage, node.span, code=codes.BODY_INERTIA)
        moments = [self.scalar(x, "a moment of inertia", coordinates=False, time=False) for x in rows]
        zero = sp.Integer(0)
        return tuple(tuple(moments[i] if i == j else zero for j in range(3)) for i in range(3))

    def _body_offset(self, centre: m.Vec, where, frame: m.Frame, node) -> tuple:
        """d = G − P in the body's axes; P must be fixed in the body (d the same in every configuration)."""
        R = rotations.orientation(frame)
        d = R.T * sp.Matrix([g - p for g, p in zip(centre.components, where)])
        zero = {c.symbol: sp.Integer(0) for c in self.coordinates}
        reference = tuple(sp.simplify(x.xreplace(zero).xreplace({TIME: sp.Integer(0)})) for x in d)
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        for shift in (0, 3, 5):
            point = _generic_point(list(d), values, shift)
            point[TIME] = _GENERIC[(shift + 2) % len(_GENERIC)]
            for moving, fixed in zip(d, reference):
                a, b = _number(moving, point), _number(fixed, point)
                if abs(a - b) > _TOLERANCE * max(1.0, abs(a), abs(b)):
                    raise self.error(
                        "the point the inertia is about is not fixed in the body: seen from the body's axes it moves",
                        node.span,
                        hint="give the inertia about a point of the body (its centre, a fixed tip), or about G",
                        code=codes.NOT_IN_BODY,
                    )
        return reference

    def _check_inertia(self, inertia: tuple, written: tuple, st: syn.RigidBody, about: str | None) -> None:
        """Positive principal moments that satisfy the triangle inequality (A + B ≥ C), as written and about G."""
        span = st.inertia.span if st.inertia is not None else st.span
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        cases = [(written, "as written" if about else "")]
        if about is not None:
            cases.append((inertia, "about the centre G (after the parallel-axis shift)"))
        for tensor, where in cases:
            entries = [x.xreplace(values) for row in tensor for x in row]
            if any(e.free_symbols for e in entries):
                diagonal = [tensor[i][i].xreplace(values) for i in range(3)]
                if any(x.is_negative or x.is_zero for x in diagonal):
                    raise self.error(
                        f"the inertia {where} is not positive definite: a moment of inertia is not positive",
                        span,
                        hint="moments of inertia are positive; parameters without values are taken positive",
                        code=codes.BODY_INERTIA,
                    )
                self.warnings.append(
                    ProblemWarning(
                        "the inertia cannot be checked to be positive definite: give the parameters values",
                        span,
                        hint="with values, vibcalc checks the principal moments and the triangle inequality",
                        source=self.source,
                        code=codes.SIGN_UNDECIDED,
                    )
                )
                return
            import numpy as np

            matrix = np.array([[float(x) for x in row] for row in (entries[0:3], entries[3:6], entries[6:9])])
            moments = np.linalg.eigvalsh(matrix)
            scale = max(1e-300, float(np.max(np.abs(moments))))
            shown = ", ".join(f"{x:.6g}" for x in moments)
            suffix = f" {where}" if where else ""
            if moments[0] <= _TOLERANCE * scale:
                raise self.error(
                    f"the inertia{suffix} is not positive definite: its principal moments are {shown}",
                    span,
                    hint="every principal moment of a body is positive"
                    + ("; the moments about P must exceed the shift m|d|² of the centre" if about else ""),
                    code=codes.BODY_INERTIA,
                )
            a, b, c = moments
            if a + b < c * (1 - 1e-12):
                raise self.error(
                    f"the inertia{suffix} is not a body's: its principal moments {shown} break the triangle "
                    f"inequality ({a:.6g} + {b:.6g} < {c:.6g})",
                    span,
                    hint="for any body the sum of two principal moments is at least the third (equal for a flat body)",
                    code=codes.BODY_INERTIA,
                )

    # ---------------------------------------------------------------- steady spin
    def stmt_steady_rate(self, st: syn.SteadyRate) -> None:
        if len(st.primes) != 1:
            raise self.error(
                "a steady motion gives a rate, with one prime",
                st.name.span,
                hint=f"write steady {st.name.id}' = w",
                code=codes.WRONG_KIND,
            )
        self.stmt_steady(syn.Steady(st.span, [syn.Ident(st.name.id, st.name.span)]))  # type: ignore[attr-defined]
        self.steady_rate = self.scalar(st.rate, "the rate of a steady motion", coordinates=False, time=False)

    # ---------------------------------------------------------------- checks of the whole model
    def check_rotations(self) -> None:
        """Each frame's rotations, at the configuration studied (the ``about`` values, else every coordinate
        0), must give independent axis rates: Euler's z-x-z at θ = 0 turns about one axis twice."""
        about = {c.symbol: self.about.get(c.name, sp.Integer(0)) for c in self.coordinates}
        values = {p.symbol: p.value for p in self.parameters if p.value is not None}
        coordinate_symbols = {c.symbol for c in self.coordinates}
        for frame in self._frames():
            terms = [
                (axis, angle)
                for _, axis, angle in rotations.rate_terms(frame, TIME)
                if angle.atoms(sp.core.function.AppliedUndef) & coordinate_symbols
            ]
            if len(terms) < 2:
                continue
            columns = sp.Matrix.hstack(*[axis for axis, _ in terms]).xreplace(about).xreplace({TIME: 0})
            columns = columns.xreplace(values)
            if columns.free_symbols:
                point = _generic_point(list(columns), {})
                columns = columns.xreplace(point)
            if _independent_rates(columns, len(terms) - len(_own_moving(frame, coordinate_symbols))):
                continue
            where = ", ".join(f"{c.name} = {sp.sstr(self.about.get(c.name, 0))}" for c in self.coordinates)
            first = frame.spans[0] if frame.spans else frame.span
            last = frame.spans[-1] if frame.spans else frame.span
            raise self.error(
                f"the rotations of frame '{frame.name}' are singular at {where}: two of them turn about the same "
                "axis there, so the angles cannot describe every small rotation (gimbal lock)",
                Span(first.line, first.col, last.end_col),
                hint="choose a sequence that is regular there: about an upright position, three different axes "
                "(Tait–Bryan 'rotations x a, y b, z c', singular only at b = ±pi/2) instead of Euler's z-x-z "
                "(singular at x's angle 0)",
                code=codes.SINGULAR_ROTATIONS,
            )
