"""The statement of a continuous member (``beam b length L EI=EI rhoA=rhoA ends clamped free``): its
properties, its ends and what it carries, checked where they are written (:class:`MemberStatements`)."""

from __future__ import annotations

import sympy as sp

from vibcalc import model as m
from vibcalc.errors import Span, codes
from vibcalc.lang import nodes as syn
from vibcalc.lang.draft import Draft
from vibcalc.lang.evaluate import TIME

POSITION = sp.Symbol("x", real=True)
"""The position along a member, from its first end, in a tapered member's properties (``EI=EI0*(1-x/L)``)."""

MEANING = {
    "T": "the tension of a string",
    "rho": "the mass per length of a string",
    "EA": "the axial stiffness EA of a rod",
    "rhoA": "the mass per length ρA",
    "GJ": "the torsional stiffness GJ of a shaft",
    "rhoJ": "the polar inertia per length ρJ of a shaft",
    "EI": "the bending stiffness EI of a beam",
    "kGA": "the shear stiffness κGA of a Timoshenko beam",
    "rhoI": "the rotary inertia per length ρI of a Timoshenko beam",
    "zeta": "the modal damping ratio ζ",
    "alpha": "Rayleigh's mass factor α (C = αM + βK)",
    "beta": "Rayleigh's stiffness factor β (C = αM + βK)",
}
"""What each property of a member is, in words, for messages (its unit:
:data:`vibcalc.lang.dimensions.MEMBER_UNITS`)."""


_POSITION_HINT = (
    "a position is the distance from the member's first end in metres, as every value is once its unit is "
    "converted (a length of 3000 mm is 3 m): write L/2, or give the position a unit in 'parameters:' (a = 1500 mm)"
)


class MemberStatements(Draft):
    """The handler of the member statement; a member's values are checked as they are read."""

    def stmt_member(self, st: syn.Member) -> None:
        kind, name = st.member.id, st.name.id
        self.declare(name, st.name.span, "member", None)
        length = self._positive(st.length, "the length of a member")
        wanted = m.MEMBER_PROPERTIES[kind]
        given: dict[str, sp.Expr] = {}
        spans: dict[str, Span] = {}
        # x is the position along the member in its properties (unless the file names something x)
        position = "x" not in self.names
        if position:
            self.declare("x", st.span, "position", POSITION)
        try:
            self._properties(st, kind, name, wanted, given, spans)
        finally:
            if position:
                del self.names["x"]
        missing = [p for p in wanted if p not in given]
        if missing:
            raise self.error(
                f"the {kind} '{name}' has no {missing[0]} ({MEANING[missing[0]]})",
                st.span,
                hint=f"write it on the line: {missing[0]}=...",
                code=codes.INCOMPLETE,
            )
        ends = []
        for ident in st.ends:
            if ident.id not in m.END_CONDITIONS:
                raise self.error(
                    f"unknown boundary condition '{ident.id}'",
                    ident.span,
                    hint="an end is one of: " + ", ".join(m.END_CONDITIONS),
                    code=codes.NAME,
                )
            ends.append(ident.id)
        attachments = tuple(self._attachment(kind, a, length) for a in st.carries)
        values = tuple((p, given[p]) for p in wanted)
        shear = self._shear(kind, name, st, given, spans)
        damping = tuple((p, given[p]) for p in m.MEMBER_DAMPING if p in given)
        self.members.append(
            m.Member(
                st.span,
                self.text(st),
                kind,
                name,
                length,
                values,
                (ends[0], ends[1]),
                attachments,
                tuple(spans[p] for p in wanted),
                any(POSITION in value.free_symbols for _, value in (*values, *shear)),
                damping,
                shear,
                tuple(spans[p] for p, _ in shear),
            )
        )

    def _shear(self, kind: str, name: str, st: syn.Member, given: dict, spans: dict) -> tuple:
        """A Timoshenko beam's kGA and rhoI (both; constants or, for a tapered beam, expressions of x), or ()
        for an Euler–Bernoulli one."""
        have = [p for p in m.TIMOSHENKO if p in given]
        if not have:
            return ()
        if len(have) == 1:
            other = next(p for p in m.TIMOSHENKO if p not in given)
            raise self.error(
                f"the Timoshenko beam '{name}' has {have[0]} but no {other} ({MEANING[other]})",
                spans[have[0]],
                hint="a Timoshenko beam takes both: kGA= (κ·G·A, the shear stiffness) and rhoI= (ρ·I, the rotary "
                "inertia per length); leave both out for an Euler–Bernoulli beam",
                code=codes.INCOMPLETE,
            )
        return tuple((p, given[p]) for p in m.TIMOSHENKO)

    def _properties(self, st: syn.Member, kind: str, name: str, wanted, given: dict, spans: dict) -> None:
        """The ``name=value`` properties of the line, each checked where it is written."""
        for binding in st.properties:
            assert binding.value is not None  # the grammar's 'NAME = expr'
            if binding.name in m.MEMBER_DAMPING:
                if binding.name in given:
                    raise self.error(f"'{binding.name}' is given twice", binding.span, code=codes.GIVEN_TWICE)
                given[binding.name] = self._positive(binding.value, MEANING[binding.name])
                spans[binding.name] = binding.value.span
                continue
            if binding.name not in wanted and not (kind == "beam" and binding.name in m.TIMOSHENKO):
                raise self.error(
                    f"a {kind} has no property '{binding.name}'",
                    binding.span,
                    hint=f"a {kind}'s properties are {wanted[0]} and {wanted[1]}, e.g. "
                    f"'{kind} {name} length 1 {wanted[0]}=1 {wanted[1]}=1 ends ...', and its damping "
                    "zeta= (modal ratio) or alpha=, beta= (Rayleigh, C = αM + βK)"
                    + ("; a Timoshenko beam adds kGA= and rhoI=" if kind == "beam" else ""),
                    code=codes.NAME,
                )
            if binding.name in given:
                raise self.error(f"'{binding.name}' is given twice", binding.span, code=codes.GIVEN_TWICE)
            given[binding.name] = self._positive(binding.value, MEANING.get(binding.name, binding.name))
            spans[binding.name] = binding.value.span

    def _positive(self, node, what: str) -> sp.Expr:
        """A member's value: a constant, and positive where it is a number (a negative EI or a zero
        mass per length has no vibration to find)."""
        value = self.scalar(node, what, coordinates=False, time=False)
        number = self.real_number(value, node, what)
        if number is not None and number <= 0:
            raise self.error(
                f"{what} must be positive, not {number:g}{self.from_set(value)}",
                node.span,
                hint="a member's length, stiffness and mass per length are positive numbers",
                code=codes.NOT_REAL,
            )
        return value

    def from_set(self, value: sp.Expr) -> str:
        """' (L = -1 from --set)' when names in ``value`` take their values from ``--set``, else ''."""
        names = sorted(p.name for p in self.parameters if p.symbol in value.free_symbols and p.name in self.overrides)
        given = ", ".join(f"{name} = {self.overrides[name]}" for name in names)
        return f" ({given} from --set)" if given else ""

    def _attachment(self, kind: str, node: syn.Attachment, length: sp.Expr) -> m.Attachment:
        allowed = m.ATTACHMENTS[kind]
        what = node.kind.id
        if what not in allowed:
            raise self.error(
                f"a {kind} cannot carry a '{what}'",
                node.kind.span,
                hint=f"a {kind} carries: " + ", ".join(allowed) + f" (e.g. 'with {allowed[0]} M at L')",
                code=codes.NAME,
            )
        frequency, sine = None, False
        if what in m.EXCITING:
            value, frequency, sine = self._harmonic(node.value, what)
        else:
            value = self._positive(node.value, f"the {what}'s value")
        position = self.scalar(node.at, f"the position of the {what}", coordinates=False, time=False)
        at = self.real_number(position, node.at, f"the position of the {what}")
        span_length = self.real_number(length, node.at, "the member's length")
        if at is not None and span_length is not None and not (0 <= at <= span_length):
            raise self.error(
                f"the {what} is at {at:g} m, off the member (0 to {span_length:g} m){self.from_set(position + length)}",
                node.at.span,
                hint=_POSITION_HINT,
                code=codes.NOT_REAL,
            )
        return m.Attachment(what, value, position, node.kind.span, frequency, sine)

    def _harmonic(self, node, what: str) -> tuple[sp.Expr, sp.Expr, bool]:
        """A force on a member, ``F0*cos(w*t)`` or ``F0*sin(w*t)``: its amplitude F0, the frequency
        symbol w (the one ``vibcalc response`` sweeps) and whether it is a sine."""
        from vibcalc.lang.evaluate import TIME

        value = self.scalar(node, f"the {what}", coordinates=False, time=True)
        amplitude, wave = value.as_independent(TIME, as_Add=False)
        frequency = None
        if isinstance(wave, sp.cos | sp.sin):
            rate, rest = wave.args[0].as_independent(TIME, as_Add=False)
            if rest == TIME and isinstance(rate, sp.Symbol):
                frequency = rate
        if frequency is None or amplitude.has(TIME) or amplitude == 0:
            raise self.error(
                f"a {what} on a member is harmonic: F0*cos(w*t) or F0*sin(w*t)",
                node.span,
                hint="w is a parameter, the frequency 'vibcalc response' sweeps (give it a value for the steady "
                "state at it); a constant load on a member is not supported yet",
                code=codes.NOT_REAL,
            )
        return amplitude, frequency, isinstance(wave, sp.sin)

    def member_point(self, node: syn.Call):
        """``b(a)`` in a lumped element: the member b's displacement (a shaft's twist) at x = a, a function
        of time like a coordinate; one symbol for each position (``b(L)`` twice is the same point)."""
        member = next(mb for mb in self.members if mb.name == node.func)
        if len(node.args) != 1:
            raise self.error(
                f"a point of the {member.kind} '{member.name}' is written {member.name}(x), one position",
                node.span,
                hint=f"e.g. '{member.name}(L)' for its displacement at x = L",
                code=codes.FUNCTION,
            )
        (at,) = node.args
        position = self.scalar(at, f"the position on the {member.kind} '{member.name}'", coordinates=False, time=False)
        number = self.real_number(position, at, "the position")
        span_length = self.real_number(member.length, at, "the member's length")
        if number is not None and span_length is not None and not (0 <= number <= span_length):
            raise self.error(
                f"{member.name}({number:g}) is off the {member.kind} (0 to {span_length:g} m)"
                f"{self.from_set(position + member.length)}",
                at.span,
                hint=_POSITION_HINT,
                code=codes.NOT_REAL,
            )
        for known in self.member_points:
            if known.member == member.name and sp.simplify(known.position - position) == 0:
                return known.symbol
        written = self.source.line(at.span.line)[at.span.col - 1 : at.span.end_col - 1] if at.span.end_col else ""
        symbol = sp.Function(f"{member.name}({written.strip() or sp.sstr(position)})")(TIME)
        self.member_points.append(m.MemberPoint(member.name, position, symbol, node.span))
        return symbol
