"""``freq -q``'s own question (answers/freq.py ``frequency_numbers``) against the whole answer, byte for byte,
and its numbers against independent truths.

The reference is ``frequencies``, the whole answer (equilibria, matrices, closed forms, shapes), rendered by
the same ``-q``: the light question must print exactly what it prints, stdout, stderr and exit code, for
every bundled problem and for bench/problems.py's pendulums and chains (the numeric route, which answers some
of those without sympy, is switched off in both runs, so that the two sympy paths are what is compared).
Its numbers are checked against hand-built numpy M and K and against textbook closed forms.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import vibcalc.answers as answers
from vibcalc.answers.freq import FrequencyNumbers, frequencies, frequency_numbers
from vibcalc.cli import app
from vibcalc.cli.commands import modal
from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = sorted((ROOT / "problems").glob("*.txt"))


def _generated(name: str, n: int) -> str:
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        import problems
    finally:
        sys.path.remove(str(ROOT / "bench"))
    return getattr(problems, name)(n)


def _run(args: list[str], light: bool, monkeypatch) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of ``vibcalc ARGS`` without the numeric route; ``light`` False: ``-q`` asks
    the whole answer (as before the light question existed)."""
    from typer.testing import CliRunner

    asked: list[type] = []

    def whole(problem, about=None, timeout=60.0, deadline=None, modes=None):
        return frequencies(problem, about, timeout=timeout, deadline=deadline, modes=modes)

    def counted(*args, **kwargs):
        answer = (frequency_numbers if light else whole)(*args, **kwargs)
        asked.append(type(answer))
        return answer

    monkeypatch.setattr(modal, "_numeric_frequencies", lambda job, given: None)
    monkeypatch.setattr(answers, "frequency_numbers", counted)
    result = CliRunner().invoke(app, args)
    monkeypatch.undo()
    return result.exit_code, result.stdout, result.stderr


def _same(args: list[str], monkeypatch) -> tuple[int, str, str]:
    light = _run(args, True, monkeypatch)
    assert light == _run(args, False, monkeypatch)
    assert light[1] or "Floquet" in light[2]  # numbers, or (periodic coefficients) the Floquet note alone
    return light


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_every_bundled_problem_prints_what_the_whole_answer_prints(path, monkeypatch):
    _same(["freq", "-q", str(path)], monkeypatch)


OPTIONS = [
    ["--unit", "hz", "double-pendulum.txt"],
    ["--unit", "rpm", "heavy-top.txt"],
    ["--modes", "1", "double-pendulum.txt"],
    ["--modes", "1", "quarter-car.txt"],
    ["--set", "k=1200", "pulley.txt"],
    ["--set", "w3=80", "heavy-top.txt"],
    ["--set", "cs=3000", "quarter-car.txt"],
    ["--about", "theta1=pi", "--about", "theta2=pi", "double-pendulum.txt"],
]


@pytest.mark.parametrize("args", OPTIONS, ids=lambda a: "-".join(a[:-1]))
def test_the_options_minus_q_takes_print_the_same(args, monkeypatch):
    _same(["freq", "-q", *args[:-1], str(ROOT / "problems" / args[-1])], monkeypatch)


GENERATED = [("pendulum", 2), ("pendulum", 3), ("pendulum", 5), ("chain", 3), ("chain", 8)]


@pytest.mark.parametrize(("family", "n"), GENERATED)
def test_the_generated_pendulums_and_chains_print_the_same(family, n, tmp_path, monkeypatch):
    path = tmp_path / f"{family}{n}.txt"
    path.write_text(_generated(family, n))
    _same(["freq", "-q", str(path)], monkeypatch)


def test_the_light_question_skips_the_closed_forms_only_where_the_modes_are_numbers():
    numeric = load((ROOT / "problems" / "double-pendulum-on-cart.txt").read_text())
    answer = frequency_numbers(numeric)
    assert isinstance(answer, FrequencyNumbers)
    assert all(md.closed_form is None and md.shape_closed_form is None for md in answer.modes)
    assert all(md.closed_form is not None for md in frequencies(numeric).modes)  # the whole answer has them
    symbolic = load("coordinates: x\nparameters: m, k\nmass m at x\nspring k stretch x")
    (mode,) = frequency_numbers(symbolic).modes
    assert mode.omega is None
    assert sp.simplify(mode.closed_form - sp.sqrt(sp.Symbol("k", positive=True) / sp.Symbol("m", positive=True))) == 0
    assert frequency_numbers(symbolic).quiet("rad/s") == ["sqrt(k/m)"]


SPRING_PENDULUM = (
    "coordinates: r, theta\nparameters: {}\npoint P = (r*sin(theta), -r*cos(theta))\nmass m at P\n"
    "spring k stretch r - l0\ngravity g"
)


@pytest.mark.parametrize("values", ["m, k, l0, g", "m = 1, k = 100, l0 = 0.5, g = 9.81"], ids=["symbols", "numbers"])
def test_the_light_question_leaves_out_the_springs_stretch_the_whole_answer_shows(values):
    from vibcalc.analysis import Analysis
    from vibcalc.mechanics import Mechanics

    problem = load(SPRING_PENDULUM.format(values))
    whole, light = Analysis(Mechanics(problem)), Analysis(Mechanics(problem))
    light.numbers_only = True  # what freq -q's question asks
    assert light.search.deflections == ()
    assert light.search.equilibria == whole.search.equilibria  # the same search, the same equilibria
    assert frequency_numbers(problem).findings.statics is None
    # hanging at rest the spring carries the weight: k·δ = m·g (the whole answer shows δ)
    ((_, stretch),) = frequencies(problem).findings.statics.deflections
    assert [value for _, value in whole.search.deflections] == [stretch]
    given = {"m": 1, "k": 100, "l0": 0.5, "g": 9.81} if problem.values else {"m": 3, "k": 70, "l0": 0.2, "g": 9.5}
    at = float(stretch.xreplace({s_: sp.Float(given[s_.name]) for s_ in stretch.free_symbols}))
    assert at == pytest.approx(given["m"] * given["g"] / given["k"], rel=1e-12)


def test_a_chain_of_three_masses_against_numpy():
    masses, springs = (1.0, 2.0, 3.0), (4.0, 5.0, 6.0, 7.0)
    values = [f"m{i + 1} = {m}" for i, m in enumerate(masses)] + [f"k{i + 1} = {k}" for i, k in enumerate(springs)]
    text = (
        "coordinates: x1, x2, x3\nparameters: "
        + ", ".join(values)
        + "\nmass m1 at x1\nmass m2 at x2\nmass m3 at x3\n"
        + "spring k1 stretch x1\nspring k2 stretch x2 - x1\nspring k3 stretch x3 - x2\nspring k4 stretch x3\n"
    )
    k1, k2, k3, k4 = springs
    K = np.array([[k1 + k2, -k2, 0], [-k2, k2 + k3, -k3], [0, -k3, k3 + k4]])
    M = np.diag(masses)
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    expected = np.sqrt(np.linalg.eigvalsh(Li @ K @ Li.T))
    answer = frequency_numbers(load(text))
    assert [md.omega for md in answer.modes] == pytest.approx(expected, rel=1e-12)
    # three coordinates: a cubic in ω², no closed-form roots; the note says so, as the whole answer's does
    assert [n.text for n in answer.notes] == [n.text for n in frequencies(load(text)).notes]
    assert any("no closed-form roots" in n.text for n in answer.notes)


def test_the_double_pendulum_against_its_textbook_frequencies():
    # equal masses and lengths: M = m l² [[2, 1], [1, 1]], K = m g l diag(2, 1), so det(K − ω²M) = 0 gives the
    # textbook ω² = (2 ∓ √2) g/l
    g, l = 9.81, 0.5
    text = (
        f"coordinates: a, b\nparameters: m = 1.5, l = {l}, g = {g}\n"
        "point P = O + (l*sin(a), -l*cos(a))\npoint Q = P + (l*sin(b), -l*cos(b))\n"
        "mass m at P\nmass m at Q\ngravity g\n"
    )
    answer = frequency_numbers(load(text))
    expected = [math.sqrt((2 - math.sqrt(2)) * g / l), math.sqrt((2 + math.sqrt(2)) * g / l)]
    assert [md.omega for md in answer.modes] == pytest.approx(expected, rel=1e-12)
    assert all(md.omega_error is not None and md.omega_error < 1e-9 for md in answer.modes)


@pytest.mark.parametrize("name", ["heavy-top.txt", "spherical-pendulum-steady.txt"])
def test_the_light_question_leaves_the_routhian_out_and_prints_the_same(name, monkeypatch):
    from vibcalc.analysis import steady

    problem = load((ROOT / "problems" / name).read_text())
    simplified: list = []
    by_motion = steady._simplified_by_motion
    monkeypatch.setattr(steady, "_simplified_by_motion", lambda *a: simplified.append(a) or by_motion(*a))
    light = frequency_numbers(problem)
    assert simplified == []  # freq -q shows no Routhian: it is not simplified
    whole = frequencies(problem)
    assert len(simplified) == 1 and whole.findings.statics is not None
    assert light.quiet("rad/s") == whole.quiet("rad/s")
    assert [n.text for n in light.notes] == [n.text for n in whole.notes]


def test_the_sleeping_top_against_its_textbook_precession_and_nutation():
    # Goldstein sec. 5.7: the sleeping top's tilts, I1² s⁴ + (I3² w3² − 2 I1 m g l) s² + (m g l)² = 0, precess
    # and nutate at ω = (I3 w3 ∓ √(I3² w3² − 4 I1 m g l))/(2 I1); the spin itself is the rigid-body mode 0
    m, g, l, I1, I3, w3 = 1.0, 9.81, 0.1, 0.02, 0.008, 50.0
    root = math.sqrt(I3**2 * w3**2 - 4 * I1 * m * g * l)
    expected = [0.0, (I3 * w3 - root) / (2 * I1), (I3 * w3 + root) / (2 * I1)]
    answer = frequency_numbers(load((ROOT / "problems" / "heavy-top.txt").read_text()))
    assert sorted(md.omega for md in answer.modes) == pytest.approx(expected, rel=1e-9, abs=1e-9)
