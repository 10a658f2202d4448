"""tidy's remembered trig simplification gives what simplifying afresh gives; tidy's result equals its input in
value, and sympy's own simplification of the same input (collect by the rates, trigsimp of each coefficient):
in value at random points, and to the letter where sympy leaves a coefficient with no trig."""

from __future__ import annotations

import random
import sys

import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import vibcalc.analysis.support  # noqa: F401
import vibcalc.mechanics.tidy  # noqa: F401  (the module; the package exports its function under the same name)
from vibcalc.lang import left_as_is

tidy_module = sys.modules["vibcalc.mechanics.tidy"]
support_module = sys.modules["vibcalc.analysis.support"]
t = sp.Symbol("t")
m, k = sp.symbols("m k", positive=True)
a, b, c = (sp.Function(n)(t) for n in ("a", "b", "c"))
ANGLES = (a, b, c, a - b, b - c, a + b)
FACTORS = (sp.Integer(1), sp.Integer(2), sp.Rational(1, 2), m, k, m * k)


@st.composite
def coefficients(draw):
    """A sum of a few products of sines and cosines of the coordinates (what |v|² of linked bodies holds)."""
    terms = []
    for _ in range(draw(st.integers(1, 4))):
        term = draw(st.sampled_from(FACTORS)) * draw(st.sampled_from((1, -1)))
        for _ in range(draw(st.integers(0, 2))):
            trig = draw(st.sampled_from((sp.sin, sp.cos)))
            term *= trig(draw(st.sampled_from(ANGLES))) ** draw(st.integers(1, 2))
        terms.append(term)
    return sp.Add(*terms)


@st.composite
def expressions(draw):
    """Coefficients times velocity and acceleration monomials."""
    motion = (a.diff(t), b.diff(t), a.diff(t) ** 2, a.diff(t) * b.diff(t), a.diff(t, 2), sp.Integer(1))
    return sp.Add(*[draw(coefficients()) * draw(st.sampled_from(motion)) for _ in range(draw(st.integers(1, 3)))])


SLOW = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SLOW
@given(coefficients())
def test_remembered_simplification_is_the_fresh_one(coefficient):
    fresh = tidy_module._simplify_trig.__wrapped__(coefficient)
    assert tidy_module._simplify_trig(coefficient) == fresh
    assert tidy_module._simplify_trig(coefficient) == fresh  # asked again: from the memo


RATES = (a.diff(t, 2), a.diff(t), b.diff(t))


def _plain(expr):
    """``expr`` with the rates and the coordinates put as plain symbols (rates first: they hold a, b)."""
    rates = dict(zip(RATES, sp.symbols("a2 a1 b1")))
    return expr.xreplace(rates).xreplace({f: sp.Symbol(str(f.func)) for f in (a, b, c)})


def _by_rates(expr) -> dict:
    """The coefficient of each rate monomial, grouped by sympy's own ``collect`` (not tidy's grouping)."""
    return sp.collect(sp.expand(_plain(expr)), sp.symbols("a2 a1 b1"), evaluate=False)


def _sympy_reference(expr) -> dict:
    """The independent truth: each rate monomial's coefficient by sympy alone, trigsimp then expand."""
    return {monomial: sp.expand(sp.trigsimp(coefficient)) for monomial, coefficient in _by_rates(expr).items()}


def _value(expr, point) -> complex:
    return complex(expr.evalf(subs=point))


@SLOW
@given(expressions(), st.randoms(use_true_random=False))
def test_tidy_is_sympys_simplification_and_keeps_the_value(expr, rng: random.Random):
    tidied = tidy_module.tidy(expr)
    reference = _sympy_reference(expr)
    point = {s: rng.uniform(-2, 2) for s in _plain(expr + tidied).free_symbols}
    # in value: tidy's result equals its input and the sympy-only simplification, at a random point
    assert abs(_value(_plain(tidied - expr), point)) < 1e-9
    assert abs(_value(_plain(tidied) - sum(c * mono for mono, c in reference.items()), point)) < 1e-9
    # in form, where sympy's coefficient has no trig left: tidy's is the same expression, to the letter
    # (an identity such as sin² + cos² = 1 combined away, not left for the reader)
    got = _by_rates(tidied)
    for monomial, coefficient in reference.items():
        if coefficient == 0:
            assert got.get(monomial, 0) == 0, monomial
        elif not coefficient.has(sp.sin, sp.cos):
            assert sp.expand(got.get(monomial, 0)) == coefficient, (monomial, got.get(monomial), coefficient)


_ARGUMENTS = (a, b, c, a - b, a + b, 2 * a, b - c + a, t)
_PLAIN = (sp.Integer(1), sp.Integer(11), sp.Rational(3, 2), sp.Integer(-4), m, m * k**2, a, a.diff(t))


@given(st.sampled_from(_PLAIN), st.sampled_from(_PLAIN), st.sampled_from(_ARGUMENTS), st.sampled_from(_ARGUMENTS))
def test_cosine_of_a_difference_is_tr10is(c1, c2, first, second):
    """c·sin x·sin y + c·cos x·cos y is taken to c·cos(x − y) without TR10i: what TR10i gives, expanded,
    to the letter; anything else (other coefficients, one angle, other products) is left to TR10i."""
    from sympy.simplify.fu import TR10i

    coefficient = c1 * sp.sin(first) * sp.sin(second) + c2 * sp.cos(first) * sp.cos(second)
    fast = tidy_module._cosine_of_difference(coefficient)
    if fast is not None:
        assert sp.srepr(fast) == sp.srepr(sp.expand(TR10i(coefficient)))
    else:
        assert c1 != c2 or sp.expand(first) == sp.expand(second) or len(sp.Add.make_args(coefficient)) != 2


def test_cosine_of_a_difference_is_found_in_a_chain():
    coefficient = 11 * m * sp.sin(a) * sp.sin(b) + 11 * m * sp.cos(a) * sp.cos(b)
    assert tidy_module._cosine_of_difference(coefficient) == 11 * m * sp.cos(a - b)
    assert tidy_module._cosine_of_difference(m * sp.sin(a) * sp.cos(b) - m * sp.cos(a) * sp.sin(b)) is None


def _tr10i_route(coefficient):
    """What _simplify_trig made of a coefficient before its shortcuts: TR10i, then TR5, then trigsimp."""
    from sympy.simplify.fu import TR5, TR10i

    if tidy_module._trig_linear(coefficient):
        return coefficient
    combined = sp.expand(TR10i(coefficient))
    if tidy_module._trig_linear(combined):
        return combined
    pythagorean = sp.expand(TR5(combined))
    if tidy_module._trig_linear(pythagorean):
        return pythagorean
    return sp.expand(sp.trigsimp(coefficient))


_FUNCTIONS = (sp.sin, sp.cos)


@settings(deadline=None)  # the TR10i route's trigsimp of what the shortcut leaves can take a second
@given(
    st.sampled_from(_PLAIN),
    st.sampled_from(_PLAIN),
    st.sampled_from(_FUNCTIONS),
    st.sampled_from(_FUNCTIONS),
    st.sampled_from(_ARGUMENTS),
    st.sampled_from(_ARGUMENTS),
    st.sampled_from(_ARGUMENTS),
    st.sampled_from(_ARGUMENTS),
    st.booleans(),
    st.sampled_from((None, 1, -1)),
)
def test_sine_of_a_sum_and_squares_are_tr10is(c1, c2, f1, f2, x1, y1, x2, y2, squares, pattern):
    """c·sin x·cos y ± c·cos x·sin y is taken to c·sin(x ± y), c·sin²x + c·cos²x to c, without TR10i's
    search: what TR10i (and TR5) give, expanded, to the letter; the value kept; anything else left to TR10i."""
    if pattern is not None:  # the chain's shape (mostly): the same coefficient up to sign, the angles swapped
        c2, x2, y2 = pattern * c1, y1 if not squares else x1, x1
    if squares:
        coefficient = c1 * f1(x1) ** 2 + c2 * f2(x2) ** 2
    else:
        coefficient = c1 * f1(x1) * f2(y1) + c2 * f2(x2) * f1(y2)
    fast = tidy_module._sine_or_square(coefficient)
    if fast is None:
        return
    assert sp.srepr(fast) == sp.srepr(_tr10i_route(coefficient))
    assert sp.srepr(tidy_module._simplify_trig.__wrapped__(coefficient)) == sp.srepr(_tr10i_route(coefficient))
    point = {s: 0.3 + 0.17 * i for i, s in enumerate(sorted(_plain(coefficient).free_symbols, key=str))}
    assert abs(_value(_plain(fast - coefficient), point)) < 1e-9


def test_sine_of_a_difference_and_squares_are_found_in_a_chain():
    difference = 7 * m * sp.sin(a) * sp.cos(b) - 7 * m * sp.cos(a) * sp.sin(b)
    assert tidy_module._sine_or_square(difference) == 7 * m * sp.sin(a - b)
    assert tidy_module._sine_or_square(-difference) == -7 * m * sp.sin(a - b)
    assert tidy_module._sine_or_square(3 * m * sp.sin(a) ** 2 + 3 * m * sp.cos(a) ** 2) == 3 * m
    # not the pattern: unequal coefficients, one angle, a square beside a product
    assert tidy_module._sine_or_square(3 * m * sp.sin(a) ** 2 + 2 * m * sp.cos(a) ** 2) is None
    assert tidy_module._sine_or_square(m * sp.sin(a) ** 2 + m * sp.cos(b) ** 2) is None
    assert tidy_module._sine_or_square(m * sp.sin(a) * sp.cos(b) + 2 * m * sp.cos(a) * sp.sin(b)) is None
    assert tidy_module._sine_or_square(m * sp.sin(a) ** 2 + m * sp.cos(a) * sp.sin(b)) is None


_ANGLES = (a, b, c, sp.Symbol("x"), sp.Symbol("y"), sp.Symbol("z", positive=True))
_NOT_ANGLES = (a - b, 2 * a, a + t, t**2)
_RESTS = _PLAIN + (m * a.diff(t) ** 2, sp.sqrt(k) / m, -m / k, sp.Integer(0))


@settings(max_examples=120, deadline=None)  # sympy's trigsimp of the example: 15-100 ms
@given(
    st.sampled_from(_RESTS),
    st.lists(st.tuples(st.sampled_from(_FUNCTIONS), st.sampled_from(_ANGLES)), min_size=2, max_size=4),
    st.sampled_from((None,) + _NOT_ANGLES),
    st.sampled_from((1, 2)),
)
def test_a_product_of_distinct_angles_is_what_trigsimp_leaves(rest, factors, odd_angle, power):
    """c·f₁(a₁)·f₂(a₂)··· of different coordinates is taken as trigsimp leaves it, expanded (the route before,
    sympy's own trigsimp, to the letter); the same angle twice, an angle that is a sum or a multiple, a square
    or a sum of such products go on to the TR10i route (and trigsimp)."""
    if odd_angle is not None:
        factors = [*factors[:-1], (factors[-1][0], odd_angle)]
    coefficient = rest * sp.Mul(*[f(x) for f, x in factors]) ** power
    shortcut = tidy_module._product_of_distinct_angles(coefficient)
    angles = [x for _, x in factors]
    if shortcut:
        assert sp.srepr(tidy_module._simplify_trig.__wrapped__(coefficient)) == sp.srepr(
            sp.expand(sp.trigsimp(coefficient))
        )
    taken = rest != 0 and power == 1 and odd_angle is None and len(set(angles)) == len(angles)
    assert shortcut == taken, coefficient
    if rest != 0:  # a sum of such products is no longer one
        assert not tidy_module._product_of_distinct_angles(coefficient + m * sp.sin(a) * sp.cos(c))


def test_a_product_with_another_function_is_left_to_trigsimp():
    for other in (sp.tan(a), sp.exp(b), sp.sinh(a), sp.Abs(b), sp.sqrt(sp.sin(c))):
        assert not tidy_module._product_of_distinct_angles(other * sp.sin(a) * sp.cos(b))


@pytest.mark.parametrize("name", ["rolling-disc", "chaplygin-sleigh", "heavy-top", "disc-in-circular-track"])
def test_the_rigid_problems_products_are_what_trigsimp_leaves(name, monkeypatch):
    """Every coefficient the working of a rolling or spinning body's file simplifies (T, Lagrange's and
    Maggi's equations, the rolling rows) that the shortcut takes is sympy's trigsimp of it, expanded, to the
    letter; the rolling disc has such coefficients (its rolling rows' m·r·sin ψ·cos θ)."""
    from conftest import PROBLEMS_DIR, load

    from vibcalc import answers

    seen = []
    remembered = tidy_module._simplify_trig

    def recording(coefficient):
        seen.append(coefficient)
        return remembered(coefficient)

    monkeypatch.setattr(tidy_module, "_simplify_trig", recording)
    answers.derivation(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    answers.frequencies(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    taken = [e for e in dict.fromkeys(seen) if tidy_module._product_of_distinct_angles(e)]
    for coefficient in taken:
        assert sp.srepr(remembered.__wrapped__(coefficient)) == sp.srepr(sp.expand(sp.trigsimp(coefficient)))
    if name == "rolling-disc":
        assert taken, f"{name}: no coefficient the shortcut takes"


W, x_, y_ = sp.symbols("Omega x y")
_PAIR_RESTS = (
    sp.Integer(1), sp.Integer(-1), sp.Rational(1, 2), sp.Rational(-3, 5), m, -m, W * k, -W * k, m / 2, m * k**2,
    W**2 * m * x_**2 / 2, k**2 * m / W**4, -W * m * y_, m / x_, 7 * W**3 * k * m / 3, x_ * y_,
)  # fmt: skip
_PAIR_ANGLES = (
    W * t,
    t,
    x_,
    a,
    2 * W * t,
    W * t / 3,
    -W * t,
    x_ * W * t,
    sp.Symbol("z", positive=True),
    sp.Rational(3, 5),
)
_NOT_PAIRS = (a + b, W * t + x_, sp.sqrt(t), sp.pi * t)


@settings(max_examples=150, deadline=None)  # sympy's trigsimp of the example: 30-60 ms
@given(
    st.sampled_from(_PAIR_RESTS),
    st.sampled_from(_PAIR_RESTS + (a.diff(t), sp.sqrt(k), sp.sin(x_))),
    st.sampled_from(_PAIR_ANGLES),
    st.sampled_from(_PAIR_ANGLES + _NOT_PAIRS),
    st.sampled_from(((sp.sin, sp.cos), (sp.cos, sp.sin), (sp.sin, sp.sin))),
    st.booleans(),
    st.booleans(),
)
def test_a_pythagorean_pair_is_what_trigsimp_makes_of_it(c1, c2, x1, x2, functions, same_c, same_angle):
    """c·sin²a + c·cos²a (c a product of a rational and powers of symbols, a a plain angle) is taken to c:
    sympy's trigsimp of it, to the letter; unequal or other coefficients, two angles, a sum, a root or π
    in the angle, or two sines are not taken (trigsimp's to judge)."""
    from vibcalc.analysis import support

    f1, f2 = functions
    c2, x2 = (c1 if same_c else c2), (x1 if same_angle else x2)  # the pair itself, mostly
    expr = sp.expand(c1 * f1(x1) ** 2 + c2 * f2(x2) ** 2)
    pair = tidy_module.pythagorean_pair(expr)
    angles = [(f(x) ** 2).base.args[0] for f, x in ((f1, x1), (f2, x2))]  # sin(−x)² is sin(x)²
    taken = c1 == c2 and angles[0] == angles[1] and f1 is not f2
    assert (pair is not None) == taken, expr
    if pair is not None:
        assert sp.srepr(pair) == sp.srepr(sp.trigsimp(expr))
    assert sp.srepr(support._trigsimp_expanded(expr)) == sp.srepr(sp.trigsimp(expr))


@pytest.mark.parametrize("name", ["gyroscopic-stabilised", "rotating-hoop", "shaft-stationary-dampers"])
def test_the_rotating_frames_pairs_are_what_trigsimp_makes_of_them(name, monkeypatch):
    """Every expression of a rotating frame's file that trig_time simplifies (the forms, M, C, G, K at the
    equilibrium; freq and derive) and the pair shortcut takes is sympy's trigsimp of it, to the letter."""
    from conftest import PROBLEMS_DIR, load

    from vibcalc import answers
    from vibcalc.analysis import limits, support

    seen = []
    shortcut = support._trigsimp_expanded

    def recording(expr):
        seen.append(sp.expand(expr))
        return shortcut(expr)

    monkeypatch.setattr(support, "_trigsimp_expanded", recording)
    monkeypatch.setattr(limits, "SIMPLIFIED", {})  # every one asked afresh, not remembered from another test
    answers.derivation(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    answers.frequencies(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    taken = [e for e in dict.fromkeys(seen) if tidy_module.pythagorean_pair(e) is not None]
    assert taken, f"{name}: no expression the shortcut takes"
    for expr in taken:
        assert sp.srepr(tidy_module.pythagorean_pair(expr)) == sp.srepr(sp.trigsimp(expr))


_MONOMIAL_SYMBOLS = (
    sp.Symbol("m", positive=True),
    sp.Symbol("Omega", positive=True),
    sp.Symbol("k"),
    sp.Symbol("r", real=True),
    sp.Symbol("g", nonnegative=True),
    sp.Symbol("n", nonzero=True),
    sp.Symbol("j", integer=True),
)


@settings(max_examples=200, deadline=None)  # sympy's simplify of the example: 5-20 ms
@given(
    st.fractions(min_value=-60, max_value=60, max_denominator=12),
    st.lists(st.tuples(st.sampled_from(_MONOMIAL_SYMBOLS), st.integers(-4, 5)), max_size=4),
)
def test_a_plain_monomial_is_what_simplify_and_trigsimp_leave(coefficient, powers):
    """A rational times symbols to integer powers (``plain_monomial``) is sympy's ``simplify`` of itself, to the
    letter (srepr), and so ``limits.plain_simplify`` and ``support.simplify_trig`` return it without simplify;
    a monomial with a sine, a sum or a float is not plain and still goes to simplify."""
    from vibcalc.analysis.limits import plain_simplify
    from vibcalc.analysis.support import simplify_trig

    expr = sp.Rational(coefficient.numerator, coefficient.denominator) * sp.Mul(*[s**p for s, p in powers])
    assert left_as_is.plain_monomial(expr)
    assert sp.srepr(sp.simplify(expr)) == sp.srepr(expr)
    assert sp.srepr(sp.trigsimp(expr)) == sp.srepr(expr)
    assert sp.srepr(simplify_trig(expr)) == sp.srepr(plain_simplify(expr)) == sp.srepr(sp.simplify(expr))
    if expr != 0:  # near misses: a sine, a sum
        assert not left_as_is.plain_monomial(expr * sp.sin(t))
        assert not left_as_is.plain_monomial(expr + sp.Symbol("q"))
    assert not left_as_is.plain_monomial(sp.Float(0.5) * m)


@pytest.mark.parametrize(
    "name", ["rolling-disc", "chaplygin-sleigh", "heavy-top", "point-on-circle", "spring-pendulum", "cylinder-on-wedge"]
)
def test_the_problems_monomials_are_what_simplify_leaves(name, monkeypatch):
    """Every expression ``limits.plain_simplify`` (the equilibrium tests' and ``support.simplify_trig``'s simplify)
    takes as a plain monomial in the ``freq`` and ``derive`` answers (with the working) of these files is sympy's
    simplify of itself (srepr); each file has such expressions (Routh's reduced M and K, the equilibria's
    second derivatives)."""
    from vibcalc.analysis import limits

    taken = _taken_by(monkeypatch, limits, "plain_monomial", left_as_is.plain_monomial, name)
    assert taken, f"{name}: no expression the shortcut takes"
    for expr in dict.fromkeys(taken):
        assert sp.srepr(sp.simplify(expr)) == sp.srepr(expr)


_TRIG_ANGLES = (W * t, t, x_, a, 2 * W * t, W * t / 3, -W * t, x_ * W * t, sp.Symbol("z", positive=True), b)


@settings(max_examples=200, deadline=None)  # sympy's trigsimp of the example: 15-60 ms
@given(
    st.sampled_from(_PAIR_RESTS),
    st.lists(
        st.tuples(st.sampled_from((sp.sin, sp.cos)), st.sampled_from(_TRIG_ANGLES), st.integers(1, 3)),
        min_size=1,
        max_size=3,
    ),
)
def test_one_term_trigsimp_leaves_is_found(rest, factors):
    """``left_by_trigsimp`` holds only where sympy's trigsimp of the (expanded) term is the term itself, to the
    letter: one sine or cosine (or its square) of an angle, or several of unrelated angles to the first power,
    times a plain monomial; the rest (an angle twice, 2Ωt beside Ωt, a cube, a product of squares) is left
    to trigsimp, and some of those it changes."""
    term = sp.expand(rest * sp.Mul(*[f(angle) ** p for f, angle, p in factors]))
    if left_as_is.left_by_trigsimp(term):
        assert sp.srepr(sp.trigsimp(term)) == sp.srepr(term)
        assert sp.srepr(support_module._trigsimp_expanded(term)) == sp.srepr(sp.trigsimp(term))


def test_left_by_trigsimp_refuses_what_trigsimp_changes():
    """Near misses that trigsimp rewrites are refused: a sine times a cosine of one angle (sin 2a/2), of Ωt
    and 2Ωt, a cube."""
    for term in (m * sp.sin(x_) * sp.cos(x_), m * sp.sin(W * t) * sp.cos(2 * W * t), m * sp.sin(x_) ** 3):
        assert not left_as_is.left_by_trigsimp(term)
    assert sp.srepr(sp.trigsimp(m * sp.sin(x_) * sp.cos(x_))) != sp.srepr(m * sp.sin(x_) * sp.cos(x_))


@pytest.mark.parametrize("name", ["kapitza-stable", "kapitza-unstable", "base-excited-oscillator"])
def test_the_shaken_problems_terms_are_what_trigsimp_leaves(name, monkeypatch):
    """Every expression ``trig_time`` simplifies in the ``freq`` and ``derive`` answers of the shaken and
    base-excited files that ``left_by_trigsimp`` takes is sympy's trigsimp of it (srepr); each has one."""
    taken = _taken_by(monkeypatch, support_module, "left_by_trigsimp", left_as_is.left_by_trigsimp, name)
    assert taken, f"{name}: no expression the shortcut takes"
    for expr in dict.fromkeys(taken):
        assert sp.srepr(sp.trigsimp(expr)) == sp.srepr(expr)


def _taken_by(monkeypatch, module, attribute: str, shortcut, name: str) -> list:
    """Every expression ``shortcut`` (as ``module.attribute``) takes in the derive and freq answers, with the
    working, of the bundled problem ``name``; each asked afresh, not remembered from another test."""
    from conftest import PROBLEMS_DIR, load

    from vibcalc import answers
    from vibcalc.analysis import limits

    taken = []

    def recording(expr):
        took = shortcut(expr)
        if took:
            taken.append(expr)
        return took

    monkeypatch.setattr(module, attribute, recording)
    monkeypatch.setattr(limits, "SIMPLIFIED", {})
    answers.derivation(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    answers.frequencies(load(PROBLEMS_DIR / f"{name}.txt"), show_steps=True)
    return taken
