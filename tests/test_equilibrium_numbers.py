"""The numbers-first equilibrium search at scale (issue 13): MINPACK's Newton without importing
scipy.optimize, the equilibria that are not analysed classified from M and K in floats, and the bound on
how many equilibria are searched, against statics and matrices worked out here by hand."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys

import mpmath as mp
import numpy as np
import pytest
from conftest import load
from typer.testing import CliRunner

from vibcalc import answers
from vibcalc.analysis.equilibria import newton
from vibcalc.analysis.equilibria import search as eqm
from vibcalc.analysis.equilibria.classify import PointNumbers
from vibcalc.analysis.equilibria.problem import Equilibrium, EquilibriumContext
from vibcalc.analysis.forms import static_forms
from vibcalc.cli import app
from vibcalc.mechanics import Mechanics
from vibcalc.numeric import multistart
from vibcalc.runtime.deadline import Deadline


def pendulum(n: int) -> str:
    """An n-link pendulum of unit masses and links (as bench/problems.py writes it)."""
    names = [f"theta{i + 1}" for i in range(n)]
    lines = [f"title: {n}-link pendulum", f"coordinates: {', '.join(names)}", "parameters: m = 1, l = 1, g = 9.81"]
    previous = "O"
    for i, name in enumerate(names, start=1):
        lines += [f"point P{i} = {previous} + (l*sin({name}), -l*cos({name}))", f"mass m at P{i}"]
        previous = f"P{i}"
    return "\n".join([*lines, "gravity g"]) + "\n"


def _hand_system(f, jac, n):
    return newton.NumericStatics(ctx=None, f=f, jac=jac, angles=[], n=n)  # type: ignore[arg-type]


def test_newton_solves_a_hand_built_system_and_deflation_finds_the_other_root():
    """x² = 2, y = x: the roots ±(√2, √2). From (0.5, 0.5) Newton reaches (√2, √2); deflated away from
    it, the search from the same start reaches (−√2, −√2)."""
    f = lambda u: [u[0] ** 2 - 2.0, u[1] - u[0]]  # noqa: E731
    jac = lambda u: np.array([[2.0 * u[0], 0.0], [-1.0, 1.0]])  # noqa: E731
    system = _hand_system(f, jac, 2)
    first = newton.solve_from(system, np.array([0.5, 0.5]), [])
    assert first == pytest.approx([math.sqrt(2), math.sqrt(2)], rel=1e-14)
    second = newton.solve_from(system, np.array([0.5, 0.5]), [first])
    assert second == pytest.approx([-math.sqrt(2), -math.sqrt(2)], rel=1e-14)


def test_the_newton_is_scipys_hybr_to_the_last_bit():
    """The same MINPACK calls as scipy.optimize.root(method="hybr"): the same iterates, so the same roots
    bit for bit (every bundled problem's equilibria are unchanged)."""
    from scipy.optimize import root

    def f(u):
        return np.array([math.sin(u[0]) + 0.3 * u[1] - 0.1, u[0] * u[1] - 0.25 + u[2] ** 3, math.cos(u[2]) - u[0]])

    def jac(u):
        return np.array([[math.cos(u[0]), 0.3, 0.0], [u[1], u[0], 3 * u[2] ** 2], [-1.0, 0.0, -math.sin(u[2])]])

    for start in ([0.5, 0.5, 0.5], [1.0, -2.0, 0.3], [-0.7, 0.1, 2.0]):
        x0 = np.array(start)
        assert np.array_equal(multistart._hybr(f, x0, 1e-13, jac), root(f, x0, jac=jac, method="hybr", tol=1e-13).x)
        assert np.array_equal(multistart._hybr(f, x0, 1e-13), root(f, x0, method="hybr", tol=1e-13).x)


def test_without_scipys_private_minpack_the_public_root_gives_the_same_roots(monkeypatch):
    """A scipy whose private routines moved: the search falls back to scipy.optimize.root, the same method,
    and finds the same roots to the last bit (and the pendulum pushed sideways rests at tan θ = F/(m g))."""
    from scipy.optimize import root

    from vibcalc import api

    def f(u):
        return np.array([math.sin(u[0]) + 0.3 * u[1] - 0.1, u[0] * u[1] - 0.25])

    def jac(u):
        return np.array([[math.cos(u[0]), 0.3], [u[1], u[0]]])

    monkeypatch.setattr(multistart, "_MINPACK", [multistart._PublicRoot()])
    x0 = np.array([0.5, 0.5])
    assert np.array_equal(multistart._hybr(f, x0, 1e-13, jac), root(f, x0, jac=jac, method="hybr", tol=1e-13).x)
    assert np.array_equal(multistart._hybr(f, x0, 1e-13), root(f, x0, method="hybr", tol=1e-13).x)
    result = api.parse(
        "coordinates: theta\nparameters: m = 1, l = 1, g = 9.81, F = 5\npoint P = (l*sin(theta), -l*cos(theta))\n"
        "mass m at P\ngravity g\nforce F*l*cos(theta) on theta\n"
    ).freq()
    theta = result.to_dict()["equilibrium"]["values"]["theta"]["value"]
    assert theta == pytest.approx(math.atan2(5, 9.81), rel=1e-12)
    # K = m g l cos θ + F l sin θ = l √((m g)² + F²) at the root, M = m l²
    assert result.frequencies == pytest.approx([math.sqrt(math.hypot(9.81, 5))], rel=1e-12)


def test_a_scipy_without_the_private_routines_gets_the_public_root(monkeypatch):
    import importlib.machinery

    monkeypatch.setattr(multistart, "_MINPACK", [])
    monkeypatch.setattr(importlib.machinery, "EXTENSION_SUFFIXES", [])  # the extension's file is not found
    monkeypatch.setitem(sys.modules, "scipy.optimize._minpack", None)  # nor is the module: ImportError
    if "scipy.optimize" in sys.modules:  # loaded by an earlier test: its attribute would answer the import
        monkeypatch.delattr(sys.modules["scipy.optimize"], "_minpack", raising=False)
    assert isinstance(multistart._minpack(), multistart._PublicRoot)


def test_the_search_does_not_import_scipy_optimize():
    """scipy.optimize costs about 0.26 s of CPU on every run with values; MINPACK is loaded alone."""
    code = (
        "import sys\nfrom vibcalc.numeric.multistart import _minpack\nm = _minpack()\n"
        "print(hasattr(m, '_hybrj'), 'scipy.optimize' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["True", "False"]


def test_every_half_turn_of_a_pendulum_and_only_the_hanging_one_stable():
    """By hand: V = −m g l Σ (N − i + 1) cos θᵢ, so ∂V/∂θᵢ = 0 exactly at θᵢ ∈ {0, π}: a 4-link pendulum
    has 16 equilibria. K = diag(m g l (N − i + 1) cos θᵢ) and M is positive definite, so by Sylvester's
    law of inertia M⁻¹K has as many negative eigenvalues as links pointing up: only the hanging one is
    stable. The 15 others are classified from floats, the hanging one from its exact matrices."""
    result = answers.frequencies(load(pendulum(4)))
    combos = set()
    for eq in result.findings.statics.equilibria:
        angles = tuple(eq.numeric[f"theta{i}"] for i in range(1, 5))
        assert all(a == pytest.approx(0.0, abs=1e-12) or a == pytest.approx(math.pi) for a in angles)
        combos.add(tuple(round(a / math.pi) for a in angles))
        up = any(round(a / math.pi) for a in angles)
        assert eq.stability == ("unstable" if up else "stable")
    assert combos == set(itertools.product((0, 1), repeat=4))
    assert result.findings.statics.equilibria[0].chosen and all(
        v == 0 for v in result.findings.statics.equilibria[0].numeric.values()
    )


def _context(text: str) -> EquilibriumContext:
    mech = Mechanics(load(text))
    return EquilibriumContext(static_forms(mech, True, Deadline()), mech, {}, Deadline())


@pytest.mark.parametrize("ups", [(), (1,), (0, 4), (1, 2, 5), (0, 1, 2, 3, 4, 5)])
def test_the_float_spectrum_is_the_hand_built_one(ups):
    """A 6-link pendulum at a half-turn combination: M_ij = m l² (N − max(i, j) + 1) cos(θᵢ − θⱼ) and
    K = diag(m g l (N − i + 1) cos θᵢ), built here in numpy; the eigenvalues of M⁻¹K agree."""
    import sympy as sp

    n, g = 6, 9.81
    ctx = _context(pendulum(n))
    theta = np.array([math.pi if i in ups else 0.0 for i in range(n)])
    M = np.array([[(n - max(i, j)) * math.cos(theta[i] - theta[j]) for j in range(n)] for i in range(n)])
    K = np.diag([g * (n - i) * math.cos(theta[i]) for i in range(n)])
    hand = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    values = {q: (sp.pi if i in ups else sp.Integer(0)) for i, q in enumerate(ctx.forms.q)}
    spectrum = PointNumbers(ctx).spectrum(Equilibrium(values, {}, how="start"))
    assert spectrum is not None
    singular, lam = spectrum
    assert not singular
    assert np.sort(lam) == pytest.approx(hand, rel=1e-12, abs=1e-12)
    assert int(np.sum(lam < 0)) == len(ups)  # Sylvester: as many negative as links up


def test_the_search_stops_at_its_bound_and_says_so(monkeypatch):
    """A triple pendulum has 8 equilibria (θᵢ ∈ {0, π}); with the bound at 5 the search lists 5, the
    hanging one analysed, and a note says the search stopped there."""
    text = pendulum(3)
    full = answers.frequencies(load(text))
    assert len(full.findings.statics.equilibria) == 8
    assert not any("search for equilibria stops" in note for note in [note.text for note in full.notes])
    monkeypatch.setattr(multistart, "EQUILIBRIA_LIMIT", 5)
    monkeypatch.setattr(eqm, "EQUILIBRIA_LIMIT", 5)
    cut = answers.frequencies(load(text))
    assert len(cut.findings.statics.equilibria) == 5
    assert "the numeric search for equilibria stops at 5 of them: others may exist" in [note.text for note in cut.notes]
    assert cut.findings.statics.equilibria[0].stability == "stable" and all(
        v == 0 for v in cut.findings.statics.equilibria[0].numeric.values()
    )
    assert [m.omega for m in cut.modes] == pytest.approx([m.omega for m in full.modes], rel=1e-12)


def test_a_40_link_pendulum_lists_32_equilibria_and_states_the_bound(runner, tmp_path):
    """2^40 half-turn combinations are equilibria: the output lists the first 32 and says so, in the JSON
    notes and on stderr; the hanging one is analysed."""
    path = tmp_path / "p40.txt"
    path.write_text(pendulum(40))
    result = runner.invoke(app, ["freq", "--json", str(path)])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert len(data["equilibria"]) == 32
    assert "the numeric search for equilibria stops at 32 of them: others may exist" in data["notes"]
    assert data["equilibria"][0]["stability"] == "stable"
    plain = runner.invoke(app, ["freq", str(path)])
    assert "note: the numeric search for equilibria stops at 32 of them" in plain.stderr


def test_a_closed_form_that_sympy_gives_as_a_piecewise_is_the_branch_that_holds_here():
    """A mass m on a spring k of natural length l to the origin, in x and y under gravity: besides hanging at
    y = −(l + m g/k) it balances upright at y = l − m g/k = (k − g m)/k (l = 1), the spring compressed by
    m g/k, unstable as an inverted pendulum is (by hand). sympy's solve meets √(y²) and gives
    Piecewise(((k − g m)/k, (k − g m)/k ≥ 0), (nan, True)); with the file's values the first branch holds."""
    import sympy as sp

    from vibcalc import api

    m, k, g = 1.0, 100.0, 9.81
    doc = (
        api.parse(
            f"coordinates: x, y\nparameters: m = {m}, k = {k}, g = {g}\nmass m at (x, y)\n"
            "spring k between (x, y) and (0, 0) length 1\ngravity g\nabout y = -1\n"
        )
        .freq()
        .to_dict()
    )
    upright = [eq for eq in doc["equilibria"] if eq["values"]["y"]["value"] > 0]
    assert len(upright) == 1
    (eq,) = upright
    assert "Piecewise" not in eq["values"]["y"]["expr"] and "nan" not in eq["values"]["y"]["expr"]
    assert eq["values"]["y"]["value"] == pytest.approx((k - g * m) / k, rel=1e-12)
    assert eq["stability"] == "unstable"
    symbols = {name: sp.Symbol(name, positive=True) for name in ("g", "m", "k")}
    closed = sp.parse_expr(eq["values"]["y"]["expr"], local_dict=symbols)  # our own JSON, not user text
    assert sp.simplify(closed - (symbols["k"] - symbols["g"] * symbols["m"]) / symbols["k"]) == 0


def _unequal_pendulum(n: int) -> tuple[str, list[float], list[float]]:
    """An n-link pendulum with masses 1 + i/10 and links 1 + i/7 (as decimals in the file), and those numbers."""
    masses = [round(1 + i / 10, 6) for i in range(1, n + 1)]
    links = [round(1 + i / 7, 6) for i in range(1, n + 1)]
    names = [f"theta{i}" for i in range(1, n + 1)]
    lines = [f"title: {n}-link pendulum, unequal", f"coordinates: {', '.join(names)}", "parameters: g = 9.81"]
    previous = "O"
    for i, (name, m, l_) in enumerate(zip(names, masses, links), start=1):
        lines += [f"point P{i} = {previous} + ({l_}*sin({name}), -{l_}*cos({name}))", f"mass {m} at P{i}"]
        previous = f"P{i}"
    return "\n".join([*lines, "gravity g"]) + "\n", masses, links


@pytest.mark.parametrize("links", [2, 30])
def test_the_static_equations_in_numbers_are_the_hand_built_gradient(links):
    """Newton's system of an n-link pendulum against ∂V/∂θⱼ = g lⱼ sin θⱼ Σ_{i≥j} mᵢ and its diagonal
    Jacobian g lⱼ cos θⱼ Σ_{i≥j} mᵢ, worked out by hand; 30 links take the stacked program (it pays), 2 links
    lambdify's code, and the two give the same bits."""
    from vibcalc.analysis import support as su

    text, masses, lengths = _unequal_pendulum(links)
    mech = Mechanics(load(text))
    ctx = EquilibriumContext(static_forms(mech, False, Deadline()), mech, {}, Deadline())
    system = newton.numeric_system(ctx)
    assert (system.f.__name__ == "evaluate") == (links == 30)  # the program's closure, or lambdify's code
    below = np.cumsum(masses[::-1])[::-1]  # Σ_{i≥j} mᵢ
    weight = 9.81 * np.array(lengths) * below
    internal = newton.internal_symbols(links)
    renamed = dict(zip(ctx.forms.q, internal))
    equations = [su.numeric_ready(e.xreplace(renamed)) for e in ctx.forms.gradient]
    lambdified = su.lambdify_numeric([internal], equations, modules=su.numeric_modules())
    rng = np.random.default_rng(7)
    for u in [rng.uniform(-7, 7, links) for _ in range(20)] + [np.zeros(links), np.full(links, math.pi)]:
        f = np.asarray(system.f(u), dtype=float)
        np.testing.assert_allclose(f, weight * np.sin(u), rtol=1e-13, atol=1e-13 * weight.max())
        np.testing.assert_allclose(system.jac(u), np.diag(weight * np.cos(u)), rtol=1e-13, atol=1e-13 * weight.max())
        assert f.tobytes() == np.asarray(lambdified(u), dtype=float).tobytes()


BEAD = """coordinates: x, y
parameters: m = 1, R = 1, g = 9.81, k = 20, l0 = 0.5
mass m at (x, y)
spring k between (2, 0) and (x, y) length l0
gravity g
constraint x^2 + y^2 = R^2
"""


def test_an_equilibriums_printed_digits_are_the_truths_never_rounded_twice():
    # x = cos φ, y = sin φ: dV/dφ = 0 for V = ½ k (√((x − 2)² + y²) − l0)² + m g y, by mpmath at 30 digits
    import re

    import mpmath as mp

    from vibcalc.render import RenderOptions, render

    text = render(answers.frequencies(load(BEAD)), "plain", RenderOptions())
    printed = re.findall(r"^# (?:other-)?equilibrium x=(\S+) y=(\S+)", text, re.M)
    assert len(printed) == 2, text
    with mp.workdps(30):

        def V(phi):
            x, y = mp.cos(phi), mp.sin(phi)
            return 10 * (mp.sqrt((x - 2) ** 2 + y**2) - mp.mpf("0.5")) ** 2 + mp.mpf("9.81") * y

        for xs, ys in printed:
            phi = mp.findroot(lambda p: mp.diff(V, p), mp.atan2(mp.mpf(ys), mp.mpf(xs)))
            for shown, truth in ((xs, mp.cos(phi)), (ys, mp.sin(phi))):
                digits = len(shown.lstrip("-0.").replace(".", ""))
                assert digits >= 13, shown
                assert mp.mpf(shown) == mp.mpf(mp.nstr(truth, digits, strip_zeros=False)), (shown, truth)


# the static stretch at an equilibrium found in numbers: a number, not the search's float beside the
# parameters' symbols (1.15298958103521 - l₀), against the equilibrium solved in mpmath
def _stretch_truth() -> mp.mpf:
    """The bead at (cos φ, sin φ): V = m g sin φ + k (d − l₀)²/2, d the distance to (2, 0); the stable root of
    dV/dφ near φ = −0.41 (x ≈ 0.918, y ≈ −0.397), its stretch d − l₀."""
    mp.mp.dps = 40
    m, g, k, l0 = mp.mpf(1), mp.mpf("9.81"), mp.mpf(20), mp.mpf("0.5")

    def distance(phi):
        return mp.sqrt((mp.cos(phi) - 2) ** 2 + mp.sin(phi) ** 2)

    def potential(phi):
        return m * g * mp.sin(phi) + k * (distance(phi) - l0) ** 2 / 2

    phi = mp.findroot(lambda p: mp.diff(potential, p), mp.mpf("-0.41"))
    assert mp.diff(potential, phi, 2) > 0  # the stable one
    return distance(phi) - l0


def test_stretch_at_a_numeric_equilibrium_is_a_number(tmp_path):
    path = tmp_path / "bead.txt"
    path.write_text(BEAD, encoding="utf-8")
    truth = _stretch_truth()
    plain = CliRunner().invoke(app, ["freq", "--format", "plain", str(path)])
    assert plain.exit_code == 0, plain.output
    line = next(ln for ln in plain.stdout.splitlines() if ln.startswith("# static-stretch"))
    shown = line.split()[2].removeprefix("delta_st=")
    assert "l" not in shown, line  # no symbol left beside the number
    assert abs(mp.mpf(shown) - truth) < mp.mpf(10) ** (-(len(shown.split(".")[1]) - 1)), (shown, truth)
    data = json.loads(CliRunner().invoke(app, ["freq", "--json", str(path)]).stdout)
    (deflection,) = data["static_deflections"]
    assert abs(deflection["value"] - float(truth)) < 1e-12
    assert "l0" not in deflection["expr"]
