"""Each question's run starts sympy's random generators from one seed and gives the caller's state back
(runtime/randomness.py): what a run draws, and so what its factorisations cost, is a function of its input,
never of what ran before in the process. The truth: the generator's own state and draws."""

from __future__ import annotations

import sympy as sp
from sympy.core import random as sympy_random

from vibcalc.answers.running import one_run
from vibcalc.runtime.deadline import Deadline
from vibcalc.runtime.randomness import seeded


@one_run
def _draws(deadline: Deadline | None = None, timeout: float = 60.0) -> list[int]:
    """A question that draws from sympy's generator as Wang's factorisation does."""
    return [sympy_random.randint(-1000, 1000) for _ in range(8)]


def test_a_run_draws_the_same_numbers_whatever_ran_before():
    runs = []
    for before in (1, 2, 12345):
        sympy_random.seed(before)
        [sympy_random.random() for _ in range(before % 7)]  # the process has drawn some already
        runs.append(_draws())
    assert runs[0] == runs[1] == runs[2]


def test_a_run_gives_the_callers_state_back():
    sympy_random.seed(7)
    expected = [sympy_random.random() for _ in range(3)]
    sympy_random.seed(7)
    _draws()
    assert [sympy_random.random() for _ in range(3)] == expected
    with seeded():
        inside = sympy_random.rng.getstate()
    assert inside != sympy_random.rng.getstate()


def test_a_multivariate_factorisation_draws_the_same_points_in_every_run(monkeypatch):
    # Wang's algorithm (sympy.polys.factortools.dmp_zz_wang) draws its evaluation points from sympy's generator
    a, b, c, d = sp.symbols("a b c d")
    poly = sp.expand((a * b + c * d + 3) * (a * c - b * d + 5) * (a + b * c * d - 2))
    drawn: list[list[int]] = []

    @one_run
    def factored(deadline: Deadline | None = None, timeout: float = 60.0):
        record: list[int] = []
        original = sympy_random.rng.randint

        def randint(lo, hi):
            value = original(lo, hi)
            record.append(value)
            return value

        monkeypatch.setattr(sympy_random, "randint", randint)
        try:
            return sp.factor(poly)
        finally:
            monkeypatch.setattr(sympy_random, "randint", original)
            drawn.append(record)

    results = []
    for before in (3, 99):
        sympy_random.seed(before)
        sp.core.cache.clear_cache()
        results.append(factored())
    assert results[0] == results[1] and sp.expand(results[0]) == poly
    assert drawn[0] and drawn[0] == drawn[1]
