"""Hypothesis strategies that write well-formed vibcalc problem files.

Every generated piece is a pair: the text vibcalc reads and the sympy
expression *this module* builds for it, independently of vibcalc. So a
generated :class:`Generated` knows its own kinetic energy T(q, q') and
potential V(q) — ½ m |ṗ|², ½ k stretch², m g height — from the elements it
emitted, and the tests can build M and K without vibcalc's mechanics.

The grammar and meanings follow src/vibcalc/lang/grammar.lark and
docs/format.md. ``oracle`` is True only for the subset where T and V are the
whole story: every value given, no constraints, dampers, forces, prescribed
motion, cables or gravity whose effect the docs leave to the implementation.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import sympy as sp
from hypothesis import strategies as _st


class _Memoized:
    """``hypothesis.strategies`` with ``sampled_from``, ``booleans`` and ``integers`` memoized: making and
    validating a fresh strategy object for every draw cost more than the draw itself, and the long run
    (tests/fuzz/bulk.py) draws millions. The draws, and so the generated problems, are the same."""

    def __getattr__(self, name):
        return getattr(_st, name)

    @staticmethod
    @functools.lru_cache(maxsize=4096)
    def _sampled(options: tuple):
        return _st.sampled_from(options)

    def sampled_from(self, options):
        try:
            return self._sampled(tuple(options))
        except TypeError:  # unhashable options (points): a fresh strategy
            return _st.sampled_from(options)

    @staticmethod
    @functools.cache
    def booleans():
        return _st.booleans()

    @staticmethod
    @functools.lru_cache(maxsize=256)
    def integers(min_value, max_value):
        return _st.integers(min_value, max_value)


st = _Memoized()

# ---- the pieces -----------------------------------------------------------------------

NUMBERS = ["1", "2", "3", "0.5", "1.5", "0.25", "10", "9.81", "100", "4"]
EDGE_NUMBERS = ["0", "1e-3", "1e3", "1e-9", "1e9", "0.1", "1000", "2.5e2"]
LENGTH_NAMES = ["x", "y", "s", "r", "z1", "x2", "u"]
ANGLE_NAMES = ["theta", "phi", "psi", "alpha1", "beta"]
POINT_FEATURES = {
    "O": "point at O",
    "(0,q)": "vertical point",
    "(q,q)": "collinear point",
    "(q1,q2)": "point of two coordinates",
    "polar": "polar point",
    "chain": "chain",
}
TRANSCENDENTAL = ["sin", "atan", "abs", "exp", "tanh", "sinh", "cos", "log", "sqrt", "asin", "cosh"]


@dataclass
class Ex:
    """A generated expression: vibcalc's text and our own sympy meaning."""

    text: str
    sym: object

    def __add__(self, other: Ex) -> Ex:
        return Ex(f"{self.text} + {other.text}", self.sym + other.sym)

    def __sub__(self, other: Ex) -> Ex:
        return Ex(f"{self.text} - ({other.text})", self.sym - other.sym)

    def __mul__(self, other: Ex) -> Ex:
        return Ex(f"({self.text})*({other.text})", self.sym * other.sym)


@dataclass
class Point:
    text: str  # a name or a written vector
    comps: tuple | None  # (x, y) sympy, or None for a scalar position
    scalar: object = None


@dataclass
class Generated:
    """A problem file and what we know about it."""

    text: str
    coordinates: list  # (name, "length" | "angle")
    kinetic: object  # T(q, qd), sympy, our own
    potential: object  # V(q), sympy, our own
    oracle: bool  # T and V above are the whole system and every value is given
    about: dict = field(default_factory=dict)  # coordinate name -> float start
    features: set = field(default_factory=set)

    def symbols(self):
        q = [sp.Symbol(n, real=True) for n, _ in self.coordinates]
        qd = [sp.Symbol(n + "_dot", real=True) for n, _ in self.coordinates]
        return q, qd


class _Writer:
    """Collects the lines and the energies while a strategy draws."""

    def __init__(self, draw, all_values: bool, edge: bool):
        self.draw = draw
        self.all_values = all_values
        self.edge = edge
        self.params: list[tuple[str, str | None]] = []
        self.lines: list[str] = []
        self.T = sp.Integer(0)
        self.V = sp.Integer(0)
        self.oracle = all_values
        self.features: set[str] = set()
        self.points: list[Point] = []
        self.coords: list[tuple[str, str, sp.Symbol, sp.Symbol]] = []
        self.masses: list[tuple[object, Point]] = []  # for gravity
        self.has_inertia = False
        self.exclude: frozenset = frozenset()

    # -- parameters and numbers
    def number(self) -> Ex:
        pool = NUMBERS + (EDGE_NUMBERS if self.edge else [])
        text = self.draw(st.sampled_from(pool))
        return Ex(text, sp.Rational(text) if "e" not in text else sp.Rational(sp.Float(text, 30)))

    def positive(self, stem: str) -> Ex:
        """A positive quantity: a literal or a parameter (with or without a value)."""
        choice = self.draw(st.sampled_from(["literal", "param", "param"]))
        if choice == "literal":
            return self.number()
        name = f"{stem}{len(self.params) + 1}"
        if self.all_values or self.draw(st.booleans()):
            value = self.number()
            self.params.append((name, value.text))
            return Ex(name, value.sym)
        self.params.append((name, None))
        self.oracle = False
        self.features.add("symbolic")
        return Ex(name, sp.Symbol(name, positive=True))

    def velocity(self, expr):
        return sum((sp.diff(expr, q) * qd for _, _, q, qd in self.coords), sp.Integer(0))

    # -- coordinates and positions
    def coordinate(self, kind: str | None = None):
        options = [c for c in self.coords if kind is None or c[1] == kind]
        return self.draw(st.sampled_from(options)) if options else self.draw(st.sampled_from(self.coords))

    def coord_ex(self, c) -> Ex:
        return Ex(c[0], c[2])

    def scalar_position(self) -> Ex:
        c = self.coord_ex(self.coordinate())
        form = self.draw(st.sampled_from(["q", "q", "q+c", "a*q", "q1-q2", "L*th"]))
        if form == "q+c":
            return c + self.number()
        if form == "a*q":
            n = self.number()
            return Ex(f"{n.text}*{c.text}", n.sym * c.sym)
        if form == "q1-q2":
            d = self.coord_ex(self.coordinate())
            return c - d
        if form == "L*th":
            L = self.positive("R")
            th = self.coord_ex(self.coordinate("angle"))
            return Ex(f"{L.text}*{th.text}", L.sym * th.sym)
        return c

    def point_expr(self) -> Point:
        """A 2-D point built from the coordinates (collinear, vertical, at O...)."""
        forms = [
            "O",
            "const",
            "(q,0)",
            "(0,q)",
            "(q,c)",
            "(c,q)",
            "(q,q)",
            "(q1,q2)",
            "pendulum",
            "chain",
            "polar",
            "pendulum",
            "chain",
        ]
        forms = [f for f in forms if POINT_FEATURES.get(f) not in self.exclude]
        form = self.draw(st.sampled_from(forms))
        if form in POINT_FEATURES:
            self.features.add(POINT_FEATURES[form])
        if form == "O":
            return Point("O", (sp.Integer(0), sp.Integer(0)))
        if form == "const":
            a, b = self.number(), self.number()
            if self.draw(st.booleans()):
                b = Ex(f"-{b.text}", -b.sym)
            return Point(f"({a.text}, {b.text})", (a.sym, b.sym))
        if form in ("pendulum", "chain", "polar"):
            th = self.coord_ex(self.coordinate("angle"))
            L = self.coord_ex(self.coordinate("length")) if form == "polar" else self.positive("l")
            vec_text = f"({L.text}*sin({th.text}), -{L.text}*cos({th.text}))"
            comps = (L.sym * sp.sin(th.sym), -L.sym * sp.cos(th.sym))
            if form == "chain" and self.points:
                base = self.draw(st.sampled_from(self.points))
                return Point(f"{base.text} + {vec_text}", (base.comps[0] + comps[0], base.comps[1] + comps[1]))
            return Point(vec_text, comps)
        q = self.coord_ex(self.coordinate())
        if form == "(q,0)":
            return Point(f"({q.text}, 0)", (q.sym, sp.Integer(0)))
        if form == "(0,q)":
            return Point(f"(0, {q.text})", (sp.Integer(0), q.sym))
        if form == "(q,q)":
            return Point(f"({q.text}, {q.text})", (q.sym, q.sym))
        if form == "(q1,q2)":
            r = self.coord_ex(self.coordinate())
            return Point(f"({q.text}, {r.text})", (q.sym, r.sym))
        c = self.number()
        if form == "(q,c)":
            return Point(f"({q.text}, {c.text})", (q.sym, c.sym))
        return Point(f"({c.text}, {q.text})", (c.sym, q.sym))

    def named_point(self) -> Point:
        p = self.point_expr()
        name = f"P{len(self.points) + 1}"
        self.lines.append(f"point {name} = {p.text}")
        named = Point(name, p.comps)
        self.points.append(named)
        return named

    def some_point(self) -> Point:
        if self.points and self.draw(st.booleans()):
            return self.draw(st.sampled_from(self.points))
        if self.draw(st.booleans()):
            return self.named_point()
        return self.point_expr()

    def stretch(self) -> Ex:
        """A spring's stretch written directly, sometimes transcendental."""
        c = self.coord_ex(self.coordinate())
        forms = ["q", "q-c", "q1-q2", "fn", "fn", "fn-c", "q^2", "th*R"]
        if "transcendental" in self.exclude:
            forms = [f for f in forms if not f.startswith("fn")]
        form = self.draw(st.sampled_from(forms))
        if form == "q":
            return c
        if form == "q-c":
            return c - self.number()
        if form == "q1-q2":
            return c - self.coord_ex(self.coordinate())
        if form == "q^2":
            return Ex(f"{c.text}^2", c.sym**2)
        if form == "th*R":
            R = self.positive("R")
            return Ex(f"{R.text}*{c.text}", R.sym * c.sym)
        fn = self.draw(st.sampled_from(TRANSCENDENTAL))
        self.features.add("transcendental")
        inner = c
        if fn in ("log", "sqrt"):  # keep them defined around 0
            inner = Ex(f"1 + {c.text}^2", 1 + c.sym**2)
        if fn == "asin":
            inner = Ex(f"{c.text}/2", c.sym / 2)
        out = Ex(f"{fn}({inner.text})", getattr(sp, "Abs" if fn == "abs" else fn)(inner.sym))
        if form == "fn-c":
            out = out - self.number()
        return out

    # -- elements
    def mass(self):
        m = self.positive("m")
        if self.draw(st.integers(0, 2)) == 0:
            pos = self.scalar_position()
            self.lines.append(f"mass {m.text} at {pos.text}")
            self.T += m.sym * self.velocity(pos.sym) ** 2 / 2
            self.masses.append((m.sym, Point(pos.text, None, pos.sym)))
            self.features.add("scalar mass")
        else:
            p = self.some_point()
            self.lines.append(f"mass {m.text} at {p.text}")
            self.T += m.sym * sum(self.velocity(c) ** 2 for c in p.comps) / 2
            self.masses.append((m.sym, p))
        self.has_inertia = True

    def body(self):
        m = self.positive("m")
        R = self.positive("R")
        kind = self.draw(st.sampled_from(["disc", "rod", "rod_end", "ring", "sphere", "shell", "cylinder", "I"]))
        factors = {
            "disc": sp.Rational(1, 2),
            "rod": sp.Rational(1, 12),
            "rod_end": sp.Rational(1, 3),
            "ring": 1,
            "sphere": sp.Rational(2, 5),
            "shell": sp.Rational(2, 3),
            "cylinder": sp.Rational(1, 2),
        }
        if kind == "I":
            inertia = self.positive("I")
        else:
            inertia = Ex(f"{kind}({m.text}, {R.text})", factors[kind] * m.sym * R.sym**2)
        p = self.some_point()
        angle = self.coord_ex(self.coordinate("angle"))
        self.lines.append(f"body {m.text}, {inertia.text} at {p.text} angle {angle.text}")
        self.T += m.sym * sum(self.velocity(c) ** 2 for c in p.comps) / 2
        self.T += inertia.sym * self.velocity(angle.sym) ** 2 / 2
        self.masses.append((m.sym, p))
        self.has_inertia = True
        self.features.add("body")

    def rotor(self):
        inertia = self.positive("I")
        angle = self.coord_ex(self.coordinate())
        if self.draw(st.booleans()):
            a = self.positive("a")
            angle = Ex(f"{angle.text}/{a.text}", angle.sym / a.sym)
        self.lines.append(f"rotor {inertia.text} angle {angle.text}")
        self.T += inertia.sym * self.velocity(angle.sym) ** 2 / 2
        self.has_inertia = True

    def kinetic(self):
        m = self.positive("m")
        c = self.coord_ex(self.coordinate())
        qd = next(x[3] for x in self.coords if x[0] == c.text)
        self.lines.append(f"kinetic {m.text}*{c.text}'^2/2")
        self.T += m.sym * qd**2 / 2
        self.has_inertia = True
        self.features.add("kinetic")

    def spring_between(self, word: str = "spring"):
        if word == "spring" and "spring_between" in self.exclude:
            return self.spring_stretch()
        k = self.positive("k" if word == "spring" else "c")
        if "scalar between" not in self.exclude and self.draw(st.integers(0, 2)) == 0:  # along a line
            self.features.add("scalar between")
            a = self.draw(st.sampled_from(["O", "0", "pos"]))
            a_ex = (
                Ex("O", sp.Integer(0)) if a == "O" else Ex("0", sp.Integer(0)) if a == "0" else self.scalar_position()
            )
            b_ex = self.scalar_position()
            line = f"{word} {k.text} between {a_ex.text} and {b_ex.text}"
            length = b_ex.sym - a_ex.sym
            along = None
        else:
            a, b = self.some_point(), self.some_point()
            line = f"{word} {k.text} between {a.text} and {b.text}"
            diff = [bb - aa for aa, bb in zip(a.comps, b.comps)]
            along = None
            if "along" not in self.exclude and self.draw(st.integers(0, 3)) == 0:
                along = self.draw(st.sampled_from([(1, 0), (0, 1), (1, 1), (3, -4)]))
                length = (diff[0] * along[0] + diff[1] * along[1]) / sp.sqrt(along[0] ** 2 + along[1] ** 2)
                self.features.add("along")
            else:
                length = sp.sqrt(diff[0] ** 2 + diff[1] ** 2)
        if word == "damper":
            if along is not None:
                line += f" along {along}".replace(" ", " ")
            self.lines.append(line)
            self.oracle = False
            self.features.add("damper")
            return
        if along is not None:
            line += f" along ({along[0]}, {along[1]})"
        reference = length.subs({q: 0 for _, _, q, _ in self.coords})
        if self.draw(st.integers(0, 2)) == 0:
            L0 = self.positive("L")
            line += f" length {L0.text}"
            natural = L0.sym
        else:
            natural = reference
        self.lines.append(line)
        self.V += k.sym * (length - natural) ** 2 / 2
        self.features.add("between")

    def spring_stretch(self):
        k = self.positive("k")
        s = self.stretch()
        self.lines.append(f"spring {k.text} stretch {s.text}")
        self.V += k.sym * s.sym**2 / 2

    def torsion(self):
        k = self.positive("kt")
        a = self.coord_ex(self.coordinate("angle"))
        if len(self.coords) > 1 and self.draw(st.booleans()):
            a = a - self.coord_ex(self.coordinate())
        self.lines.append(f"torsion {k.text} angle {a.text}")
        self.V += k.sym * a.sym**2 / 2

    def potential(self):
        k = self.positive("k")
        c = self.coord_ex(self.coordinate())
        form = self.draw(st.sampled_from(["quad", "cos", "quartic", "fn"]))
        if form == "quad":
            e = Ex(f"{k.text}*{c.text}^2/2", k.sym * c.sym**2 / 2)
        elif form == "cos":
            e = Ex(f"-{k.text}*cos({c.text})", -k.sym * sp.cos(c.sym))
        elif form == "quartic":
            e = Ex(f"{k.text}*({c.text}^2 + {c.text}^4)", k.sym * (c.sym**2 + c.sym**4))
        else:
            s = self.stretch()
            e = Ex(f"{k.text}*({s.text})^2", k.sym * s.sym**2)
        self.lines.append(f"potential {e.text}")
        self.V += e.sym
        self.features.add("potential")

    def cable(self):
        tension = self.positive("Tn")
        a, b = self.some_point(), self.some_point()
        self.lines.append(f"cable {tension.text} between {a.text} and {b.text}")
        self.oracle = False  # |B - A| at a slack (zero-length) cable is not smooth
        self.features.add("cable")

    def damper(self):
        if self.draw(st.booleans()):
            self.spring_between("damper")
            return
        c = self.positive("c")
        q = self.coord_ex(self.coordinate())
        self.lines.append(f"damper {c.text} rate {q.text}'")
        self.oracle = False
        self.features.add("damper")

    def force(self):
        F = self.positive("F")
        q = self.coord_ex(self.coordinate())
        form = self.draw(st.sampled_from(["const", "harmonic", "viscous"]))
        if form == "harmonic":
            w = self.positive("w")
            amp = f"{F.text}*cos({w.text}*t)"
        elif form == "viscous":
            amp = f"-{F.text}*{q.text}'"
        else:
            amp = F.text
        self.lines.append(f"force {amp} on {q.text}")
        self.oracle = False
        self.features.add("force")

    def gravity(self):
        g = self.positive("g")
        scalar_masses = [mp for mp in self.masses if mp[1].comps is None]
        choice = self.draw(st.sampled_from(["plain", "plain", "-y", "(0,-1)", "x"]))
        if choice == "x" or (scalar_masses and self.draw(st.booleans())):
            c = self.coord_ex(self.coordinate("length"))
            sign = self.draw(st.sampled_from(["", "-"]))
            self.lines.append(f"gravity {g.text} along {sign}{c.text}")
            s = -1 if sign else 1
            # a coordinate named x or y names the axis for points too (docs/format.md); z fits no plane point
            axis = {"x": 0, "y": 1}.get(c.text)
            for m, p in self.masses:
                if p.comps is None:
                    self.V += -m * g.sym * s * p.scalar
                elif axis is not None and axis < len(p.comps):
                    self.V += -m * g.sym * s * p.comps[axis]
            if axis is None and any(p.comps is not None for _, p in self.masses):
                self.features.add("gravity on points ignored")
            self.features.add("gravity along coordinate")
            return
        suffix = {"plain": "", "-y": " along -y", "(0,-1)": " along (0, -1)"}[choice]
        self.lines.append(f"gravity {g.text}{suffix}")
        named_y = choice == "-y" and any(c[0] == "y" for c in self.coords)
        for m, p in self.masses:
            if p.comps is not None:
                self.V += m * g.sym * p.comps[1]
            elif named_y:  # `along -y` names the coordinate y too: lines point down along it (docs/format.md)
                self.V += m * g.sym * p.scalar
        self.features.add("gravity")

    def constraint(self):
        self.oracle = False
        self.features.add("constraint")
        lengths = [c for c in self.coords]
        a = self.coord_ex(self.draw(st.sampled_from(lengths)))
        b = self.coord_ex(self.draw(st.sampled_from(lengths)))
        form = self.draw(st.sampled_from(["explicit", "rope", "implicit", "same"]))
        if form == "explicit":
            r = self.positive("a")
            self.lines.append(f"constraint {a.text} = {b.text}/{r.text}")
        elif form == "rope":
            L = self.positive("L")
            self.lines.append(f"constraint {a.text} + {b.text} = {L.text}")
        elif form == "same":
            self.lines.append(f"constraint {a.text} = {a.text}")
        else:
            R = self.positive("R")
            self.lines.append(f"constraint {a.text}^2 + {b.text}^2 = {R.text}^2")

    def about(self, about: dict):
        c = self.coordinate()
        value = self.draw(st.sampled_from(["pi", "0", "0.3", "-1", "pi/2", "1"]))
        about[c[0]] = value
        self.lines.append(f"about {c[0]} = {value}")


ELEMENTS = [
    "mass",
    "mass",
    "mass",
    "body",
    "rotor",
    "kinetic",
    "spring_between",
    "spring_between",
    "spring_stretch",
    "spring_stretch",
    "torsion",
    "potential",
    "gravity",
    "cable",
    "damper",
    "force",
    "constraint",
    "about",
]
ORACLE_ELEMENTS = [
    "mass",
    "mass",
    "mass",
    "body",
    "rotor",
    "kinetic",
    "spring_between",
    "spring_between",
    "spring_stretch",
    "spring_stretch",
    "torsion",
    "potential",
    "gravity",
    "about",
]


@st.composite
def problems(
    draw, oracle: bool = False, max_coordinates: int = 3, max_elements: int = 7, exclude: frozenset = frozenset()
) -> Generated:
    """A well-formed problem file. With ``oracle``, every value is given and only
    elements whose T and V this module writes down are used. ``exclude`` names
    features (see ``Generated.features``) never to generate."""
    all_values = oracle or "symbolic" in exclude or draw(st.booleans())
    edge = (not oracle) and "edge numbers" not in exclude and draw(st.integers(0, 3)) == 0
    w = _Writer(draw, all_values, edge)
    w.exclude = exclude
    if edge:
        w.features.add("edge numbers")
    n = draw(st.integers(1, max_coordinates))
    lengths = list(LENGTH_NAMES)
    angles = list(ANGLE_NAMES)
    for _i in range(n):
        kind = draw(st.sampled_from(["length", "angle"]))
        pool = lengths if kind == "length" else angles
        name = draw(st.sampled_from(pool))
        pool.remove(name)
        w.coords.append((name, kind, sp.Symbol(name, real=True), sp.Symbol(name + "_dot", real=True)))
    about: dict = {}
    kinds = [k for k in (ORACLE_ELEMENTS if oracle else ELEMENTS) if k not in exclude]
    chosen = draw(st.lists(st.sampled_from(kinds), min_size=1, max_size=max_elements))
    # something to move and something to restore, in the usual order: inertia, springs, gravity last
    chosen = ["mass"] + chosen if draw(st.integers(0, 5)) else chosen
    gravity_done = about_done = False
    for kind in chosen:
        if kind == "gravity":
            if gravity_done:
                continue
            gravity_done = True
            continue  # written after the masses
        if kind == "about":
            if about_done:
                continue
            about_done = True
            continue
        getattr(w, kind)()
    if draw(st.integers(0, 3)):  # mostly: every coordinate moves something and is held by something
        for c in w.coords:
            if c[3] not in w.T.free_symbols:
                k = w.positive("m")
                w.lines.append(f"kinetic {k.text}*{c[0]}'^2/2")
                w.T += k.sym * c[3] ** 2 / 2
            if c[2] not in w.V.free_symbols and c[2] not in w.T.free_symbols:
                k = w.positive("k")
                w.lines.append(f"spring {k.text} stretch {c[0]}")
                w.V += k.sym * c[2] ** 2 / 2
    if gravity_done:
        w.gravity()
    if about_done:
        w.about(about)
    header = [
        f"title: generated ({', '.join(sorted(w.features)) or 'plain'})",
        "coordinates: " + ", ".join(c[0] for c in w.coords),
    ]
    if w.params:
        header.append("parameters: " + ", ".join(n if v is None else f"{n} = {v}" for n, v in w.params))
    text = "\n".join(header + w.lines) + "\n"
    {c[0]: c[2] for c in w.coords}
    about_values = {}
    for name, value in about.items():
        about_values[name] = float(sp.pi if value == "pi" else sp.pi / 2 if value == "pi/2" else sp.Rational(value))
    return Generated(
        text=text,
        coordinates=[(c[0], c[1]) for c in w.coords],
        kinetic=w.T,
        potential=w.V,
        oracle=w.oracle and oracle,
        about=about_values,
        features=w.features,
    )
