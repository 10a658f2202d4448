"""JSON ``expr`` strings read back exactly (docs/json.md): the recipe with the document's
``symbols`` table, for every bundled problem and for names sympy's own reader gets wrong."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import jsonschema
import pytest
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.parsing.sympy_parser import parse_expr

import vibcalc
from vibcalc.render import exact

ROOT = Path(__file__).resolve().parent.parent
PROBLEMS = sorted((ROOT / "problems").glob("*.txt"))
CONTINUOUS = [p for p in PROBLEMS if "expect dof: infinite" in p.read_text(encoding="utf-8")]
VELOCITY = {p for p in PROBLEMS if "# expect motion dof:" in p.read_text(encoding="utf-8")}  # modes refuses them
SCHEMA = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))


def read_back(text: str, table: dict):
    """docs/json.md's recipe, word for word (our own output, never user text)."""
    local = {
        key: sp.Symbol(s["name"], **s["assumptions"])
        if s["kind"] == "symbol"
        else sp.Function(s["name"], **s["assumptions"])
        for key, s in table.items()
    }
    return parse_expr(text, local_dict=local)


def evaluated(expr):
    """``expr`` as sympy builds it from the same tree with evaluation on (vibcalc keeps
    some forms unevaluated for display, such as sqrt(2*k/m))."""
    if isinstance(expr, sp.MatrixBase):
        return sp.ImmutableMatrix(expr.rows, expr.cols, [evaluated(x) for x in expr])
    if isinstance(expr, sp.Float) and type(expr) is not sp.Float:  # a number printed to its digits: the Float
        return sp.Float._new(expr._mpf_, expr._prec, zero=False)
    if not isinstance(expr, sp.Basic) or not expr.args or isinstance(expr, AppliedUndef):
        return expr
    args = [evaluated(a) for a in expr.args]
    if isinstance(expr, sp.Equality):
        return sp.Eq(*args, evaluate=False)
    if type(expr).__name__ == "OrderedSum":  # a sum kept in textbook order for display: a sum
        return sp.Add(*args)
    if type(expr).__name__ == "ConjugatePair":  # the working's s₁,₂ = a ± bi: the set of both roots
        return expr.doit()
    return expr.func(*args)


@pytest.fixture
def printed(monkeypatch):
    """Every (expression, string) the JSON renderer prints."""
    pairs: list = []
    original = exact._ExactPrinter.doprint

    def doprint(self, expr):
        text = original(self, expr)
        pairs.append((expr, text))
        return text

    monkeypatch.setattr(exact._ExactPrinter, "doprint", doprint)
    return pairs


def _round_trips(data: dict, pairs: list) -> int:
    assert pairs
    for expr, text in pairs:
        back = read_back(text, data["symbols"])
        assert back == evaluated(expr), (text, sp.srepr(expr))
        symbols = getattr(evaluated(expr), "free_symbols", set())
        assert getattr(back, "free_symbols", set()) == symbols  # names and assumptions
    return len(pairs)


HEAVY = {"whipple-bicycle"}  # over 10 s: the slow suite round-trips it


@pytest.mark.parametrize(
    "path",
    [pytest.param(p, marks=pytest.mark.slow) if p.stem in HEAVY else p for p in PROBLEMS],
    ids=[p.stem for p in PROBLEMS],
)
def test_every_bundled_problem_round_trips(path, printed):
    problem = vibcalc.load(path)
    data = problem.derive(steps=True).to_dict()
    jsonschema.validate(data, SCHEMA)
    count = _round_trips(data, printed)
    printed.clear()
    data = (problem.freq() if path in CONTINUOUS or path in VELOCITY else problem.modes()).to_dict()  # no shapes yet
    jsonschema.validate(data, SCHEMA)
    assert count + _round_trips(data, printed) > 3


NAMES = ["E", "I", "N", "S", "Q", "beta", "zeta", "gamma", "lambda", "preview", "k__2", "sqrt_", "Integer",
         "Symbol", "Function", "Eq", "Matrix", "ImmutableMatrix", "evaluate", "pi_1", "lamda", "E_"]  # fmt: skip


@pytest.mark.parametrize("name", NAMES)
def test_names_sympy_reads_wrong_round_trip(name, printed):
    # the name as a parameter and as a coordinate, next to one that takes its renamed key
    text = (
        f"coordinates: x, {name}c\nparameters: m = 2, {name} = 3, {name}_ = 5\n"
        f"mass m at x\nmass m at {name}c\nspring {name} stretch x\nspring {name}_ stretch {name}c - x\n"
    )
    result = vibcalc.parse(text, name=f"{name}.txt").modes()
    data = result.to_dict()
    jsonschema.validate(data, SCHEMA)
    _round_trips(data, printed)
    names = {s["name"] for s in data["symbols"].values()}
    assert {name, f"{name}_", "m"} <= names
    # K = [[k + k_, -k_], [-k_, k_]]: the read-back entries have the right value
    K = [[read_back(e, data["symbols"]) for e in row] for row in data["matrices"]["stiffness"]["expr"]]
    values = {sp.Symbol(name, positive=True): 3, sp.Symbol(f"{name}_", positive=True): 5}
    assert [[float(e.subs(values)) for e in row] for row in K] == [[8.0, -5.0], [-5.0, 5.0]]
    printed.clear()
    data = vibcalc.parse(text, name=f"{name}.txt").derive(steps=True).to_dict()
    _round_trips(data, printed)
    functions = {s["name"] for s in data["symbols"].values() if s["kind"] == "function"}
    assert functions == {"x", f"{name}c"}


def test_a_coordinate_named_like_a_sympy_class_is_refused_at_its_name():
    # it read back in JSON, but sympy's printers print a function by its class's name: the working printed
    # k·(Add) for k·Add(t) (and Float(t), Integer(t) were internal errors: tests/test_fuzz_regressions.py)
    from vibcalc.errors import ModelError

    with pytest.raises(ModelError) as refused:
        vibcalc.parse("coordinates: Add\nparameters: m, k\nmass m at Add\nspring k stretch Add\n")
    assert refused.value.code == "E201" and refused.value.span.line == 1 and refused.value.span.col == 14


def test_floats_keep_every_bit():
    third = sp.Float(1 / 3)
    text = exact.exact_string(third)
    assert sp.Float(parse_expr(text)) == third and float(parse_expr(text)) == 1 / 3


def test_a_double_underscore_is_not_a_superscript():
    data = vibcalc.parse("coordinates: x\nparameters: m, k__2\nmass m at x\nspring k__2 stretch x\n").freq().to_dict()
    closed = data["modes"][0]["closed_form"]
    assert closed["latex"] == r"\sqrt{\frac{k\_\_2}{m}}"
    assert read_back(closed["expr"], data["symbols"]) == sp.sqrt(
        sp.Symbol("k__2", positive=True) / sp.Symbol("m", positive=True)
    )


def test_a_negative_product_with_a_sum_reads_back_as_the_same_tree():
    # −V of V = (δ + ε cos t) x²/2 is Mul(−1/2, x², δ + ε cos t); printed as "-(δ + ε cos t)*x**2/2" the
    # reader's unary minus meets the sum alone and distributes into it: (−δ − ε cos t)·x²/2, equal in value
    # but another tree
    d, e, t = sp.symbols("delta eps t")
    x = sp.Function("x")
    V = (d + e * sp.cos(t)) * x(t) ** 2 / 2
    table = {"delta": d, "eps": e, "t": t, "x": x}
    for expr in (-V, -3 * V, -V / (1 + d), -(d + e) * (d - e) * t):
        text = exact.exact_string(expr)
        back = parse_expr(text, local_dict=table)
        assert back == expr and sp.srepr(back) == sp.srepr(expr), text
    assert exact.exact_string(-(d + e)) == "-delta - eps"  # a lone sum is one already
