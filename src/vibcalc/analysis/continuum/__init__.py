"""Continuous members — strings, rods, shafts and beams: their natural frequencies, exact where a
frequency equation exists (:mod:`~vibcalc.analysis.continuum.exact`: a uniform member with classical
ends), by finite elements otherwise (:mod:`~vibcalc.analysis.continuum.fe`: a member carrying point
masses, discs or springs), each number labelled with the method that gave it.

:func:`analyse` reads a :class:`~vibcalc.model.Member` with the parameters' values and returns a
frozen :class:`MemberAnalysis`: the modes (:class:`~vibcalc.analysis.modal.modes.Mode`, rigid-body
ones first at ω = 0), the frequency equation and its bracketed roots, and the finite elements'
convergence table (elements against ω, with the change per refinement).

Why it is over 400 lines: it is the one route from a member to its analysis, and each kind's branch
(the frequency equation, the finite elements, a Timoshenko beam uniform or tapered) reads the shared
:class:`MemberAnalysis`, :class:`Convergence` and mesh rules defined here; the parts that stand alone
(the equation, the elements, the tapered quadrature, the Timoshenko determinant) are modules of their own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import sympy as sp

from vibcalc import model as m
from vibcalc.analysis.continuum import exact, fe
from vibcalc.analysis.continuum.fe import element_name, element_order
from vibcalc.analysis.modal.modes import Mode
from vibcalc.errors import PhysicsError, Source, codes

DEFAULT_MODES = 6  # modes listed when --modes is not given (rigid-body ones included)
EXACT = "frequency equation"
ELEMENTS = "finite elements"
RIGID = "rigid body"
# the meshes of the convergence table: Hermite cubics converge as h⁴ (ω), linear elements as h²; the
# finest stops before round-off (≈ ε·N⁴ for a beam) outgrows the discretisation error
BEAM_MESHES = (4, 8, 16, 32, 64, 128)
TIMOSHENKO_MESHES = (4, 8, 16, 32, 64, 128, 256, 512)  # its constant shear strain an element: ω error as h²
WAVE_MESHES = (16, 32, 64, 128, 256, 512, 1024, 2048, 4096)


@dataclass(frozen=True)
class Convergence:
    """ω of each listed mode on each mesh (rigid-body modes left out), finest last; ``order`` p: the
    error falls as hᵖ, so the finest ω is within about |last change|/(2ᵖ − 1) of the limit
    (:attr:`error_estimates` allows two to three times that)."""

    elements: tuple[int, ...]
    omegas: tuple[tuple[float, ...], ...]  # [mesh][mode]
    order: int
    element: str  # "Hermite cubic" or "linear"

    @property
    def changes(self) -> tuple[tuple[float | None, ...], ...]:
        """ω's change from the coarser mesh ([mesh][mode]; None on the first)."""
        out: list[tuple[float | None, ...]] = [tuple(None for _ in self.omegas[0])]
        for before, now in zip(self.omegas, self.omegas[1:], strict=False):
            out.append(tuple(b - a for a, b in zip(before, now, strict=True)))
        return tuple(out)

    @property
    def error_estimates(self) -> tuple[float, ...]:
        """The finest mesh's error bound per mode: |last change|/(2ᵖ⁻¹ − 1) (Richardson's |last change|/(2ᵖ − 1)
        with the rate allowed to be half hᵖ's, as it is before the asymptotic range), at least the
        round-off of the quotient (10 ε N² ω, N the finest mesh's elements)."""
        last = self.changes[-1]
        return tuple(
            error_bound(c or 0.0, self.order, self.elements[-1], w) for c, w in zip(last, self.omegas[-1], strict=True)
        )


def error_bound(change: float, order: float, elements: int, scale: float) -> float:
    """The error bound of a finite-element number from its change against half the elements: |change|/(2ᵖ⁻¹ − 1)
    for an error that falls as hᵖ (Richardson's |change|/(2ᵖ − 1) with the rate allowed to be half hᵖ's), at
    least the round-off 10 ε N² of ``scale`` (N the finer mesh's elements). ``freq``'s ω and ``response``'s
    amplitudes and phases alike.

    >>> error_bound(7e-9, 4, 128, 1.0)
    1e-09
    """
    return max(abs(change) / (2 ** (order - 1) - 1), 10 * 2.2e-16 * elements**2 * abs(scale))


@dataclass(frozen=True)
class MemberAnalysis:
    """What :func:`analyse` found for one member."""

    member: m.Member
    values: tuple[tuple[str, float], ...]  # length and the two properties, in numbers
    modes: tuple[Mode, ...]
    methods: tuple[str, ...]  # per mode: EXACT, ELEMENTS or RIGID
    rigid: int
    equation: exact.Equation | None
    roots: tuple[tuple[int, float, tuple[float, float]], ...]  # (n, x_n, bracket)
    convergence: Convergence | None
    sturm: tuple[float, int] | None = None  # (σ, eigenvalues below it) of the finest mesh
    carried: tuple[tuple[str, float, float], ...] = ()  # (kind, value, position) in numbers
    profile: tuple[Any, Any] | None = None  # a tapered member's stiffness and mass per length, functions of x
    rayleigh: Any = None  # a tapered member's Rayleigh quotient (tapered.Rayleigh), None with rigid-body modes
    coupling: Any = None  # the lumped elements beside the member (coupled.Coupling), None when alone
    shear_profile: tuple[Any, Any] | None = None  # a tapered Timoshenko beam's κGA and ρI, functions of x

    @property
    def method(self) -> str:
        """The method of the flexible modes' numbers."""
        return EXACT if self.equation is not None else ELEMENTS


def _number(expr, values: dict, what: str, member: m.Member, source: Source | None) -> float:
    value = expr.xreplace(values) if values else expr  # a sympy expression the language built
    if value.free_symbols:
        names = ", ".join(sorted(str(s) for s in value.free_symbols))
        raise PhysicsError(
            f"{what} of the {member.kind} '{member.name}' needs a value for {names}",
            member.span,
            hint="give the parameters values (in the file or with --set): the frequencies are numbers",
            source=source,
            code=codes.PHYSICS,
        )
    return float(value)


def member_number(expr, values: dict, what: str, member: m.Member, source: Source | None) -> float:
    """A member's value (its length, a property, a position) in numbers at the parameters' ``values``, or
    a refusal at the member's line naming the parameters without one."""
    return _number(expr, values, what, member, source)


def doing_work(member: m.Member, carried: tuple, length: float) -> tuple:
    """The carried items that take part in the motion: a mass or spring on an end that holds the
    displacement (a pinned beam's mass at x = 0), or a beam's disc on an end that holds the slope (a
    clamped or sliding one), does no work and leaves the frequency equation as it is."""
    ends = ((0.0, member.ends[0]), (length, member.ends[1]))

    def held(what: str, end: str) -> bool:
        if what == "disc" and member.kind == "beam":
            return exact.beam_end(end) in ("clamped", "sliding")
        return exact.holds_displacement(member.kind, end)

    return tuple(c for c in carried if not any(abs(c[2] - x) <= 1e-12 * length and held(c[0], e) for x, e in ends))


def analyse(
    member: m.Member,
    values: dict,
    count: int | None = None,
    source: Source | None = None,
    convergence: bool = False,
) -> MemberAnalysis:
    """The ``count`` lowest modes (default :data:`DEFAULT_MODES`) of ``member`` with the parameters'
    ``values`` (symbol → number). Exact where a frequency equation exists, else finite elements;
    ``convergence``: the finite elements' table also where the exact roots gave the numbers."""
    from vibcalc.runtime.blas import one_thread

    one_thread()  # as Analysis does: the API's and the tests' numpy would otherwise spin BLAS threads
    count = DEFAULT_MODES if count is None else count
    if member.shear:  # a Timoshenko beam: its own equation and elements
        return _timoshenko(member, values, count, source)
    length = _number(member.length, values, "the length", member, source)
    (stiff_name, stiff_expr), (mass_name, mass_expr) = member.properties
    profile = None
    if member.tapered:  # properties along x: finite elements with Gauss quadrature, no frequency equation
        from vibcalc.analysis.continuum import tapered

        profile = tapered.profiles(member, values, source)
        stiffness: Any = profile[0]
        mass: Any = profile[1]
    else:
        stiffness = _number(stiff_expr, values, stiff_name, member, source)
        mass = _number(mass_expr, values, mass_name, member, source)
    carried = tuple(
        (
            a.kind,
            _number(a.value, values, f"the {a.kind}", member, source),
            _number(a.position, values, "a position", member, source),
        )
        for a in member.carried  # the forces are excitation (vibcalc response), not free vibration
    )
    springs = tuple(p for kind, _, p in carried if kind == "spring")
    rigid = fe.rigid_modes(member.kind, member.ends, length, springs)
    flexible = max(count - rigid, 0)
    shown_rigid = min(rigid, count)
    if profile:
        equation: Any = None
    elif working := doing_work(member, carried, length):  # all at ends: the elastic ends' equation, else FE
        from vibcalc.analysis.continuum import elastic

        equation = elastic.equation(member.kind, member.ends, working, length, stiffness, mass)
    else:
        equation = exact.equation(member.kind, member.ends)
    if profile:
        ends = {"(0)": 0.0, "(L)": length}
        numbers = (("L", length),) + tuple(
            (f"{name}{at}", float(f(where)))
            for name, f in zip((stiff_name, mass_name), profile, strict=True)
            for at, where in ends.items()
        )
    else:
        numbers = (("L", length), (stiff_name, stiffness), (mass_name, mass))
    zero = sp.Integer(0) if equation is not None and equation.closed else None  # beside closed forms only
    modes: list[Mode] = [Mode(i + 1, "rigid-body", 0.0, zero, zero) for i in range(shown_rigid)]
    methods = [RIGID] * shown_rigid
    roots: list = []
    table = None
    sturm = None
    if equation is not None:
        assert equation.rigid == rigid, (equation.text, rigid)  # two counts of the same null space
        found = equation.roots(flexible)  # lowest first (an elastic-end equation brackets them all at once)
        for n in range(1, flexible + 1):
            x = found[n - 1]
            roots.append((n, x, equation.bracket(n)))
            omega, closed = _frequency(
                member, x, equation.closed_root(n) if equation.closed else None, length, stiffness, mass
            )
            modes.append(
                Mode(len(modes) + 1, "oscillatory", omega, None if closed is None else sp.expand(closed**2), closed)
            )
            methods.append(EXACT)
    if (equation is None or convergence) and flexible:  # only rigid-body modes asked for: no table to show
        table, finest, sturm = converge(member.kind, length, stiffness, mass, member.ends, carried, rigid, flexible)
        if equation is None:
            for omega in finest:
                modes.append(Mode(len(modes) + 1, "oscillatory", omega))
                methods.append(ELEMENTS)
    bound = None
    if profile and not rigid:
        from vibcalc.analysis.continuum import tapered

        bound = tapered.rayleigh(member, length, profile[0], profile[1], carried)
    return MemberAnalysis(
        member,
        numbers,
        tuple(modes),
        tuple(methods),
        rigid,
        equation,
        tuple(roots),
        table,
        sturm,
        carried,
        profile,
        bound,
    )


def _frequency(member: m.Member, x: float, closed_x, length: float, stiffness: float, mass: float):
    """ω from the root x (ω = xc/L, or x²√(EI/ρA)/L² for a beam), and its closed form when x has one."""
    (_, k_expr), (_, m_expr) = member.properties
    if member.kind in exact.WAVE:
        omega = x / length * math.sqrt(stiffness / mass)
        closed = None if closed_x is None else closed_x / member.length * sp.sqrt(k_expr / m_expr)
    else:
        omega = x * x / length**2 * math.sqrt(stiffness / mass)
        closed = None if closed_x is None else closed_x**2 / member.length**2 * sp.sqrt(k_expr / m_expr)
    return omega, closed


def timoshenko_meshes(length: float, EI: Any, kGA: Any) -> tuple[int, ...]:
    """A Timoshenko beam's meshes: K's condition grows as min(N⁴, sN²), s = κGA L²/EI (a tapered beam's
    largest along the span), so the finest stays within the Hermite meshes' round-off budget."""
    from vibcalc.analysis.continuum.tapered import largest_ratio

    s = largest_ratio(kGA, EI, length) * length**2
    return tuple(n for n in TIMOSHENKO_MESHES if min(n**4, s * n * n) <= BEAM_MESHES[-1] ** 4)


def cutoff(result: MemberAnalysis) -> float:
    """An analysed Timoshenko beam's cut-off frequency √(κGA/ρI) [rad/s]; a tapered beam's lowest along the span."""
    length, _, _, kGA, rhoI = timoshenko_properties(result)
    if result.shear_profile is None:
        return kGA**0.5 / rhoI**0.5
    from vibcalc.analysis.continuum.tapered import largest_ratio

    return 1 / math.sqrt(largest_ratio(rhoI, kGA, length))


def timoshenko_properties(result: MemberAnalysis) -> tuple[float, Any, Any, Any, Any]:
    """An analysed Timoshenko beam's length, EI, ρA, κGA and ρI: numbers, or a tapered beam's functions of x."""
    values = dict(result.values)
    if result.shear_profile is not None:
        assert result.profile is not None
        return (values["L"], *result.profile, *result.shear_profile)
    return values["L"], values["EI"], values["rhoA"], values["kGA"], values["rhoI"]


def member_mesh(result: MemberAnalysis, beam: int, wave: int) -> int:
    """The elements of the forced and time-domain models of the analysed member: ``wave`` for a string, rod
    or shaft, ``beam`` for an Euler–Bernoulli beam, a Timoshenko beam's finest mesh (its error falls as h²)."""
    member = result.member
    if member.kind in exact.WAVE:
        return wave
    if not member.shear:
        return beam
    length, EI, _, kGA, _ = timoshenko_properties(result)
    return timoshenko_meshes(length, EI, kGA)[-1]


def member_properties(result: MemberAnalysis) -> tuple[float, Any, Any]:
    """The analysed member's length and its stiffness and mass per length (numbers, or a tapered member's
    integrated profile)."""
    length = dict(result.values)["L"]
    stiffness, mass = result.profile if result.profile is not None else (result.values[1][1], result.values[2][1])
    return length, stiffness, mass


def member_model(result: MemberAnalysis, points, elements: int) -> fe.Model:
    """The ``elements``-element model of the analysed member with what it carries and a node at each of
    ``points``: its own elements (a Timoshenko beam's interdependent ones with κGA and ρI, a tapered member's
    integrated properties), the one place the forced, transient and verify models are built."""
    member = result.member
    length, stiffness, mass = member_properties(result)
    shear = timoshenko_properties(result)[3:] if member.shear else None
    split = tuple(("mass", 0.0, x) for x in sorted(set(points)))  # a node there
    return fe.assemble(member.kind, length, stiffness, mass, member.ends, result.carried + split, elements, shear)


def converge(kind, length, stiffness, mass, ends, carried, rigid, flexible, shear=None):
    """The convergence table over the meshes, the finest mesh's ω and its Sturm count (σ = λ, the count
    below it); ``shear`` (κGA, ρI): Timoshenko elements."""
    meshes = WAVE_MESHES if kind in exact.WAVE else BEAM_MESHES
    if shear is not None:
        meshes = timoshenko_meshes(length, stiffness, shear[0])
    rows, used = [], []
    eigen = None
    for n in meshes:  # the finest mesh's count is proved (the numbers reported are its)
        model = fe.assemble(kind, length, stiffness, mass, ends, carried, n, shear)
        if n != meshes[-1] and model.stiffness.shape[0] < rigid + flexible + 2:
            continue  # too coarse to hold that many modes (and the one above them): not a row of the table
        eigen = fe.lowest(model, rigid + flexible, rigid, prove=n == meshes[-1])
        rows.append(tuple(eigen.omegas[rigid:]))
        used.append(n)
    assert eigen is not None
    element = element_name(kind, shear is not None)
    table = Convergence(tuple(used), tuple(rows), element_order(kind, shear is not None), element)
    return table, rows[-1], (eigen.sigma, eigen.below)


def _timoshenko(member: m.Member, values: dict, count: int, source: Source | None) -> MemberAnalysis:
    """A Timoshenko beam's ``count`` lowest modes (:class:`~vibcalc.analysis.continuum.MemberAnalysis`):
    exact where it carries nothing that does work, else finite elements; the convergence table always
    (the roots are checked against its finest mesh)."""
    from vibcalc.analysis.continuum.timoshenko import (
        beam_end,
        describe,
        matched,
        omega_x,
        pinned_closed,
        pinned_spectrum,
        roots,
    )

    def number(expr, what: str) -> float:
        return member_number(expr, values, what, member, source)

    length = number(member.length, "the length")
    if member.tapered:
        return _tapered_timoshenko(member, values, count, source)
    (_, ei_expr), (_, rhoa_expr) = member.properties
    (_, kga_expr), (_, rhoi_expr) = member.shear
    EI, rhoA, kGA, rhoI = (
        number(e, n) for e, n in ((ei_expr, "EI"), (rhoa_expr, "rhoA"), (kga_expr, "kGA"), (rhoi_expr, "rhoI"))
    )
    carried = tuple(
        (a.kind, number(a.value, f"the {a.kind}"), number(a.position, "a position")) for a in member.carried
    )
    rigid = fe.rigid_modes("beam", member.ends, length, tuple(p for kind, _, p in carried if kind == "spring"))
    flexible = max(count - rigid, 0)
    shown_rigid = min(rigid, count)
    numbers = (("L", length), ("EI", EI), ("rhoA", rhoA), ("kGA", kGA), ("rhoI", rhoI))
    cutoff = math.sqrt(kGA / rhoI)
    elastic = bool(doing_work(member, carried, length))
    table, finest, sturm = (
        converge("beam", length, EI, rhoA, member.ends, carried, rigid, flexible, shear=(kGA, rhoI))
        if flexible
        else (None, [], None)
    )
    words = exact.equation("beam", member.ends).rigid_words
    closed_pair = frozenset(beam_end(e) for e in member.ends) == {"pinned"}
    modes: list = []
    methods: list[str] = []
    roots_out: list = []
    equation = None
    if elastic or not flexible:
        zero = None
        found: list[float] = list(finest)
        kinds = [ELEMENTS] * len(found)
        closed: list = [None] * len(found)
    else:
        assert sturm is not None and table is not None  # flexible modes: the table was built
        upper = math.sqrt(sturm[0])
        errors = table.error_estimates
        if closed_pair:
            spectrum = pinned_spectrum(flexible + 1, length, EI, rhoA, kGA, rhoI)
            found = [w for w, *_ in spectrum[:flexible]]
            labels = tuple(label for _, label, _, _ in spectrum[:flexible])
            why = matched(found, list(finest), errors) or (
                None if spectrum[-1][0] > upper else "a closed-form root lies below the finite elements' Sturm shift"
            )
            brackets = [(w, w) for w in found]
            shown = (member.length, ei_expr, rhoa_expr, kga_expr, rhoi_expr)
            closed = [pinned_closed(n, branch, *shown) for _, _, n, branch in spectrum[:flexible]]
            pinned = tuple((n, branch) for _, _, n, branch in spectrum[:flexible])
        else:
            try:
                pairs = roots(member.ends, flexible, upper, length, EI, rhoA, kGA, rhoI, list(finest))
            except ArithmeticError as reason:  # frequencies too close together for the scan
                pairs, why = [], str(reason)
            else:
                why = None
            found = [w for w, _ in pairs]
            brackets = [b for _, b in pairs]
            labels = tuple("above ω_c" if w > cutoff else "below ω_c" for w in found)
            why = why or matched(found, list(finest), errors)
            closed = [None] * len(found)
            pinned = ()
        if why is not None:
            raise PhysicsError(
                f"the Timoshenko frequency equation of the beam '{member.name}' is not solved reliably: {why}",
                member.span,
                hint="a wrong number is worse than none; the finite elements alone would give them (report this)",
                source=source,
                code=codes.PHYSICS,
            )
        equation = describe(member.ends, rigid, words if rigid else "", cutoff, labels, pinned)
        zero = sp.Integer(0) if closed_pair else None
        kinds = [EXACT] * len(found)
        for n, (w, (lo, hi)) in enumerate(zip(found, brackets, strict=True), start=1):
            roots_out.append(
                (n, omega_x(w, length, EI, rhoA), (omega_x(lo, length, EI, rhoA), omega_x(hi, length, EI, rhoA)))
            )
    modes = [Mode(i + 1, "rigid-body", 0.0, zero, zero) for i in range(shown_rigid)]
    methods = [RIGID] * shown_rigid
    for w, kind, c in zip(found, kinds, closed, strict=True):
        modes.append(Mode(len(modes) + 1, "oscillatory", w, None if c is None else c**2, c))
        methods.append(kind)
    return MemberAnalysis(
        member, numbers, tuple(modes), tuple(methods), rigid, equation, tuple(roots_out), table, sturm, carried
    )


def _tapered_timoshenko(member: m.Member, values: dict, count: int, source: Source | None) -> MemberAnalysis:
    """A tapered Timoshenko beam's ``count`` lowest modes: no frequency equation, so its own elements with
    the four properties integrated over each (Gauss), the convergence table, the finest mesh's count
    proved; the Rayleigh bound of the uniform beam's mode with ψ = w' (no shear strain) where nothing is
    free to move rigidly."""
    from vibcalc.analysis.continuum import tapered

    length = member_number(member.length, values, "the length", member, source)
    EI, rhoA = tapered.profiles(member, values, source)
    kGA, rhoI = tapered.profiles(member, values, source, shear=True)
    carried = tuple(
        (
            a.kind,
            member_number(a.value, values, f"the {a.kind}", member, source),
            member_number(a.position, values, "a position", member, source),
        )
        for a in member.carried
    )
    rigid = fe.rigid_modes("beam", member.ends, length, tuple(p for kind, _, p in carried if kind == "spring"))
    flexible = max(count - rigid, 0)
    shown_rigid = min(rigid, count)
    names = (*(n for n, _ in member.properties), *(n for n, _ in member.shear))
    numbers = (("L", length),) + tuple(
        (f"{name}{at}", float(f(where)))
        for name, f in zip(names, (EI, rhoA, kGA, rhoI), strict=True)
        for at, where in (("(0)", 0.0), ("(L)", length))
    )
    table, finest, sturm = (
        converge("beam", length, EI, rhoA, member.ends, carried, rigid, flexible, shear=(kGA, rhoI))
        if flexible
        else (None, [], None)
    )
    modes = [Mode(i + 1, "rigid-body", 0.0) for i in range(shown_rigid)]
    methods = [RIGID] * shown_rigid
    for omega in finest:
        modes.append(Mode(len(modes) + 1, "oscillatory", omega))
        methods.append(ELEMENTS)
    return MemberAnalysis(
        member=member,
        values=numbers,
        modes=tuple(modes),
        methods=tuple(methods),
        rigid=rigid,
        equation=None,
        roots=(),
        convergence=table,
        sturm=sturm,
        carried=carried,
        profile=(EI, rhoA),
        rayleigh=None if rigid else tapered.rayleigh(member, length, EI, rhoA, carried, rotary=rhoI),
        shear_profile=(kGA, rhoI),
    )
