"""The working's names: the remembered symbol_text is sympy's pretty printing of the name, afresh."""

from __future__ import annotations

import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from vibcalc.steps import dotted, symbol_text

_NAMES = st.from_regex(r"\A(theta|omega|phi|x|I|l|m|k|alpha)(_?[0-9]{0,2}|_c|_[a-z]{1,3})\Z")


@given(_NAMES)
def test_remembered_names_are_sympys_pretty_names(name):
    fresh = sp.pretty(sp.Symbol(name), use_unicode=True)
    assert symbol_text(name) == fresh
    assert symbol_text(name) == fresh  # the second call, from the memory


def test_names_as_a_person_writes_them():
    assert [symbol_text(n) for n in ("theta", "l0", "omega_1", "I_c")] == ["θ", "l₀", "ω₁", "I_c"]
    assert dotted("theta1") == "θ̇₁"
