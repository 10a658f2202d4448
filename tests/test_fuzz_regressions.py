"""Minimal reproducers of the crash classes the generative fuzzer found
(tests/fuzz/FINDINGS.md). Each runs in the fuzzer's forked, time-limited
child and asserts the fuzz property: a result or a clean VibcalcError, within
2 s of CPU. Those that fail today are strict xfails: a fix flips them to
XPASS, which fails the run until the marker is removed.
"""

from __future__ import annotations

import pytest

from fuzz import runner


def _assert_clean(text: str, command: str) -> None:
    [outcome] = runner.run(text, (command,))
    assert outcome.kind in ("ok", "clean"), f"{outcome.kind}: {outcome.type}: {outcome.message} at {outcome.where}"
    assert outcome.cpu <= runner.CPU_LIMIT, f"{outcome.cpu:.2f} s of CPU"


def _case(text, command, reason=None):
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(text, command, marks=marks, id=f"{command}:{text.splitlines()[-1][:40]}")


SCALAR_END_ZERO = "coordinates: x\nmass 1 at x\nspring 3 between 0 and x\n"
EXP_STRETCH = "coordinates: psi\nmass 1 at psi\nspring 1 stretch exp(psi) - 4\npotential psi^2/2\n"

CASES = [
    # F1: a literal number as an end of a `between` spring on a line
    _case(SCALAR_END_ZERO, "check"),
    *[_case(SCALAR_END_ZERO, c, "F1: AttributeError 'int' object has no attribute 'xreplace' (mechanics.reference)")
      for c in ("freq", "modes", "derive", "verify")],
    # F2: a transcendental stretch whose equilibrium sympy cannot solve
    _case(EXP_STRETCH, "check"),
    _case(EXP_STRETCH, "derive"),
    *[_case(EXP_STRETCH, c, "F2: NotImplementedError 'could not solve' escapes budget.attempt")
      for c in ("freq", "modes", "verify")],
]


@pytest.mark.parametrize("text, command", CASES)
def test_fuzz_reproducer(text, command):
    _assert_clean(text, command)
