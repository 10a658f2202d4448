"""sympy's random numbers, the same in every run (:func:`seeded`).

Some of sympy's algorithms draw random numbers from its own generator (``sympy.core.random``): Wang's
multivariate factorisation picks random evaluation points, ``Expr.equals`` tests a difference at random
points. Their results do not depend on the draws, but their cost does, and a run's cost decides whether it
ends within ``--timeout``. That generator is seeded from the operating system when sympy is imported and
goes on from whatever ran before in the process, so a factorisation that takes 0.1 s in one process could
take far longer in another (a test runner's worker after thousands of tests). Each question's run therefore
starts sympy's generators from one seed, and gives the caller's state back at its end.

>>> with seeded():
...     from sympy.core.random import random
...     first = random()
>>> with seeded():
...     first == random()
True
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

SEED = 0  # the one seed of every run


@contextmanager
def seeded() -> Iterator[None]:
    """Inside the block sympy's random generators start from :data:`SEED`; after it they are as before."""
    from sympy.core import random as sympy_random

    generators = (sympy_random.rng, sympy_random._assumptions_rng)
    saved = [g.getstate() for g in generators]
    sympy_random.seed(SEED)
    try:
        yield
    finally:
        for generator, state in zip(generators, saved, strict=True):
            generator.setstate(state)
