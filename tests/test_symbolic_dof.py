"""Issue 9, item 6b: symbolic systems of 3 and more degrees of freedom.

Truths written here by hand: the triple pendulum's M = m l² [[3, 2, 1], [2, 2, 1], [1, 1, 1]] and
K = m g l diag(3, 2, 1) (equal masses and lengths, about the hanging equilibrium), whose characteristic
polynomial l³ω⁶ − 9 g l² ω⁴ + 18 g² l ω² − 6 g³ (times m³ l³) is an irreducible cubic; the n-mass chain's
ω² = (k/m)(2 − 2 cos(jπ/(n + 1))) — for three masses (2 − √2, 2, 2 + √2) k/m, sorted."""

from __future__ import annotations

import re

import sympy as sp
from conftest import PROBLEMS_DIR, load

from vibcalc import answers as rp
from vibcalc.document import Equations, Note


def _symbolic(name: str) -> str:
    text = (PROBLEMS_DIR / f"{name}.txt").read_text(encoding="utf-8")
    return re.sub(r"^parameters:.*$", lambda line: re.sub(r"\s*=\s*[0-9.]+", "", line.group(0)), text, flags=re.M)


def _params(problem, *names):
    values = {p.name: p.symbol for p in problem.parameters}
    return [values[n] for n in names]


CHAIN4 = """title: Four masses between two walls
coordinates: x1, x2, x3, x4
parameters: m, k
mass m at x1
mass m at x2
mass m at x3
mass m at x4
spring k stretch x1
spring k stretch x2 - x1
spring k stretch x3 - x2
spring k stretch x4 - x3
spring k stretch -x4
"""


def test_a_symbolic_triple_pendulum_shows_what_is_known():
    problem = load(_symbolic("triple-pendulum"))
    m, l, g = _params(problem, "m", "l", "g")
    report = rp.frequencies(problem)
    assert report.modes == ()
    assert sp.simplify(
        report.findings.linear.matrices.mass - m * l**2 * sp.Matrix([[3, 2, 1], [2, 2, 1], [1, 1, 1]])
    ) == sp.zeros(3)
    assert sp.simplify(report.findings.linear.matrices.stiffness - m * g * l * sp.diag(3, 2, 1)) == sp.zeros(3)
    omega = sp.Symbol("omega", positive=True)
    hand = -(m**3) * l**3 * (l**3 * omega**6 - 9 * g * l**2 * omega**4 + 18 * g**2 * l * omega**2 - 6 * g**3)
    assert sp.expand(report.findings.modal.characteristic.lhs - hand) == 0
    doc = report.document()
    texts = [b.text for b in doc.of(Note)]
    assert any("no closed form" in t for t in texts), texts
    assert any(b.title == "Characteristic equation" for b in doc.of(Equations))


def test_the_cli_exits_0_for_a_symbolic_triple_pendulum(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "triple.txt"
    path.write_text(_symbolic("triple-pendulum"), encoding="utf-8")
    for fmt in ("plain", "markdown", "latex", "json", "tsv", "table"):
        result = CliRunner().invoke(app, ["freq", str(path), "-f", fmt])
        assert result.exit_code == 0, (fmt, result.output)
        assert "omega" in result.output or "ω" in result.output, fmt


def test_the_symbolic_three_mass_chain_is_sorted():
    problem = load(_symbolic("three-mass-chain"))
    k, m = _params(problem, "k", "m")
    report = rp.frequencies(problem)
    expected = [(2 - sp.sqrt(2)) * k / m, 2 * k / m, (2 + sp.sqrt(2)) * k / m]
    got = [md.omega_squared for md in report.modes]
    assert all(sp.simplify(a - b) == 0 for a, b in zip(got, expected)), got
    assert not any("order" in n for n in [note.text for note in report.notes])


def test_a_symbolic_four_mass_chain_has_closed_forms():
    problem = load(CHAIN4)
    k, m = _params(problem, "k", "m")
    report = rp.frequencies(problem)
    hand = [(k / m) * (2 - 2 * sp.cos(j * sp.pi / 5)) for j in range(1, 5)]
    got = [md.omega_squared for md in report.modes]
    assert len(got) == 4
    for a, b in zip(got, hand):
        assert abs(float((a - b).subs({k: 1, m: 1}))) < 1e-12, (a, b)


def test_an_undecidable_order_is_said():
    problem = load(
        "coordinates: x, y\nparameters: m1, m2, k1, k2\nmass m1 at x\nmass m2 at y\nspring k1 stretch x\n"
        "spring k2 stretch y\n"
    )
    report = rp.frequencies(problem)
    assert len(report.modes) == 2
    assert any("order" in n and "not decided" in n for n in [note.text for note in report.notes]), report.notes
