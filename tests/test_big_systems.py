"""Issue 26: big, well-structured systems are accepted; the caps still stop hostile values.

The node cap of a value grows with the system (``bounds.nodes_allowed``: 20 nodes a coordinate, at least
2000), so a 320-link pendulum's positions are accepted, while a ``let`` chain that doubles a value still
stops within a few lines of the cap; ``too_large`` with its memo of checked subexpressions finds what the
plain walk finds (the memo only saves walking a value's earlier parts again).
"""

from __future__ import annotations

import random

import pytest
import sympy as sp
from conftest import PROBLEMS_DIR

from vibcalc.errors import VibcalcError, codes
from vibcalc.lang import bounds
from vibcalc.lang.build import load

PENDULUM = (PROBLEMS_DIR / "n-link-pendulum.txt").read_text(encoding="utf-8")


def _nodes(expr: sp.Basic) -> int:
    """The independent count: every node of the tree, a repeated subtree as often as it appears."""
    return sum(1 for _ in sp.preorder_traversal(expr))


def test_a_320_link_pendulum_written_with_families_is_accepted():
    problem = load(PENDULUM, "n-link-pendulum.txt", overrides={"N": "320"})
    assert len(problem.coordinates) == 320
    last = next(p for p in problem.points if p.name in ("P[320]", "P320"))
    # the last point holds every link: 2 × 320 terms, more than the old fixed cap of 2000 nodes
    assert sum(_nodes(c) for c in last.position.components) > bounds.MAX_EXPRESSION_NODES


def test_the_cap_follows_the_number_of_coordinates():
    assert bounds.nodes_allowed(1) == bounds.MAX_EXPRESSION_NODES
    assert bounds.nodes_allowed(320) == 320 * bounds.NODES_PER_COORDINATE


@pytest.mark.parametrize("coordinates, cap", [(1, 2000), (300, 6000)])
def test_a_doubling_let_chain_is_still_refused_at_the_cap(coordinates, cap):
    n = coordinates
    lines = [f"coordinates: x[1..{n}]", "parameters: m = 1, k = 4", f"for i in 1..{n}: mass m at x[i]"]
    lines += [f"for i in 1..{n}: spring k stretch x[i]", "let a0 = x[1]"]
    lines += [f"let a{i + 1} = (a{i}+x[1])*(a{i}-x[1])" for i in range(30)]
    with pytest.raises(VibcalcError) as refused:
        load("\n".join(lines) + "\n")
    assert refused.value.code == codes.TOO_LARGE
    assert f"more than {cap} terms" in str(refused.value)


def _random_expr(rng: random.Random, size: int) -> sp.Expr:
    x, y, z = sp.symbols("x y z")
    parts: list[sp.Expr] = [x, y, z, sp.Integer(2)]
    for _ in range(size):
        a, b = rng.choice(parts), rng.choice(parts)
        op = rng.choice(["+", "*", "sin", "pow"])
        new = a + b if op == "+" else a * b if op == "*" else sp.sin(a) if op == "sin" else a ** rng.randint(2, 3)
        parts.append(new)
    return parts[-1]


@pytest.mark.parametrize("seed", range(12))
def test_the_memo_finds_what_the_plain_walk_finds(seed):
    rng = random.Random(seed)
    memo: dict = {}
    for _ in range(20):
        expr = _random_expr(rng, rng.randint(1, 40))
        limit = rng.choice([10, 50, 200, 2000])
        fresh = bounds.too_large([expr], limit)
        remembered = bounds.too_large([expr], limit, memo)
        assert (fresh is None) == (remembered is None)
        if fresh is not None and "terms" in fresh[0]:
            assert remembered is not None and remembered[0] == fresh[0]
        # the independent truth: no refusal for size exactly when the tree has at most `limit` nodes
        too_deep = fresh is not None and "levels deep" in fresh[0]
        if not too_deep:
            assert (fresh is None) == (_nodes(expr) <= limit)
