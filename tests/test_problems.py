"""Every bundled problem: it checks, and `freq` gives the answer in its header.

The answers come from the lecture note, a textbook closed form, or numbers
computed from such a closed form (see each file's header).
"""

from __future__ import annotations

import pytest
from conftest import PROBLEMS, agree, expected_answers, load

IDS = [p.stem for p in PROBLEMS]
HEAVY = {"whipple-bicycle"}  # over 10 s (its rolling rows load in ~5 s CPU): the slow suite checks it
ANALYSED = [pytest.param(p, marks=pytest.mark.slow) if p.stem in HEAVY else p for p in PROBLEMS]


def test_library_is_large_and_indexed():
    from conftest import PROBLEMS_DIR

    assert len(PROBLEMS) >= 25
    index = (PROBLEMS_DIR / "README.md").read_text(encoding="utf-8")
    for path in PROBLEMS:
        assert f"{path.name}" in index, f"{path.name} is missing from problems/README.md"


def test_readme_counts_the_problems():
    """The README's link to the library says how many problems it holds: the number of bundled files."""
    import re

    from conftest import PROBLEMS_DIR

    readme = (PROBLEMS_DIR.parent / "README.md").read_text(encoding="utf-8")
    counts = re.findall(r"\[problems/README\.md\]\(problems/README\.md\)\s*—\s*(\d+)\s+problems", readme)
    assert counts == [str(len(PROBLEMS))]


@pytest.mark.parametrize("path", PROBLEMS, ids=IDS)
def test_header_names_source_and_answer(path):
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# Source:"), "each problem names its source first"
    expected = expected_answers(path)
    assert expected.dof is not None or expected.continuous
    assert expected.omegas or expected.omega_numbers or expected.kind or expected.floquet or expected.eigenvalue_numbers


def member_bounds(result) -> dict[int, float]:
    """Mode index → the error bound of a member's finite-element ω (its convergence table's estimate)."""
    if result.convergence is None:
        return {}
    first = result.rigid + 1
    return {
        first + i: bound
        for i, bound in enumerate(result.convergence.error_estimates)
        if result.methods[first + i - 1] == "finite elements"
    }


@pytest.mark.parametrize("path", ANALYSED, ids=IDS)
def test_check(path):
    from vibcalc import answers

    problem = load(path)
    summary = answers.check(problem)
    assert summary.dof == expected_answers(path).dof


@pytest.mark.parametrize("path", ANALYSED, ids=IDS)
def test_freq_matches_header(path):
    from vibcalc import answers

    expected = expected_answers(path)
    problem = load(path)
    result = answers.frequencies(problem)
    values = problem.values
    if expected.floquet:  # periodic coefficients: Floquet multipliers instead of modes
        assert result.modes == () and result.findings.linear.floquet.stability == expected.floquet
        if expected.growth is not None:
            assert result.findings.linear.floquet.growth_rate == pytest.approx(expected.growth, rel=1e-6)
        return
    if expected.continuous:  # infinitely many modes: the lowest are listed, the header's must come first
        got = [md.omega for md in result.modes][: len(expected.omega_numbers)]
        # to 2e-8, or a finite-element ω within the bound its convergence table states (and freq's digits show)
        bounds = member_bounds(
            result.structure if hasattr(result, "structure") else result.member
        )  # several: a structure
        assert len(got) == len(expected.omega_numbers)
        for index, (omega, want) in enumerate(zip(got, expected.omega_numbers, strict=True), start=1):
            assert abs(omega - want) <= max(2e-8 * want, 1e-9, bounds.get(index, 0.0)), (index, omega, want)
    elif any(len(md.eigenvalues) == 1 for md in result.modes):  # a real root s is a mode of its own
        assert sum(len(md.eigenvalues) for md in result.modes) == 2 * (expected.motion_dof or expected.dof)
    else:  # under velocity constraints, a mode per independent speed
        assert len(result.modes) == (expected.motion_dof or expected.dof)

    vibrating = [md for md in result.modes if md.kind != "massless"]  # condensed statically: no ω of its own
    if expected.omegas:
        closed = [md.closed_form for md in vibrating]
        assert all(c is not None for c in closed), "a closed form was expected"
        remaining = list(closed)
        for omega in expected.omegas:
            match = next((c for c in remaining if agree(c, omega, values)), None)
            assert match is not None, f"no mode has ω = {omega}; got {closed}"
            remaining.remove(match)

    if expected.omega_numbers and not expected.continuous:
        got = sorted(md.omega for md in vibrating if md.omega is not None)
        assert got == pytest.approx(sorted(expected.omega_numbers), rel=2e-5, abs=1e-9)

    if expected.zetas:
        assert agree(result.modes[0].zeta_closed_form, expected.zetas[0], values)
    if expected.zeta_numbers:
        assert [md.zeta for md in result.modes] == pytest.approx(expected.zeta_numbers, rel=1e-6)
    if expected.omega_d_numbers:
        assert [md.omega_d for md in result.modes] == pytest.approx(expected.omega_d_numbers, rel=1e-5)

    if expected.omega_n_numbers:
        got = sorted(md.omega_n for md in result.modes if md.omega_n is not None)
        assert got == pytest.approx(sorted(expected.omega_n_numbers), rel=2e-5)

    if expected.eigenvalue_numbers:  # each once, to 1e-10
        got = [s for md in result.modes for s in md.eigenvalues]
        assert len(got) == len(expected.eigenvalue_numbers)
        for s in expected.eigenvalue_numbers:
            nearest = min(got, key=lambda g: abs(g - s))
            assert abs(nearest - s) <= 1e-10 * abs(s) + 1e-12, f"no eigenvalue {s}; got {got}"
            got.remove(nearest)

    if expected.kind:
        assert [md.kind for md in result.modes] == [expected.kind]
    if expected.growth is not None:
        assert result.modes[0].growth_rate == pytest.approx(expected.growth, rel=1e-6)

    if expected.equilibrium:
        chosen = result.findings.equilibrium.named()
        for name, value in expected.equilibrium.items():
            assert agree(chosen[name], value, values), f"{name} = {chosen[name]}, expected {value}"
