"""The finite elements' digits against independent truths: each frequency equation (the cantilever with a
tip spring-mass from its file's header, the classical beams' own) solved here by mpmath at 40 digits.
The 128-element values must lie above the exact root (a consistent-mass model is a Ritz model), within
the stated bound, converge as h⁴ down to rounding, and every printed digit must be right."""

from pathlib import Path

import mpmath as mp
import pytest

from vibcalc.analysis.continuum import analyse
from vibcalc.analysis.continuum.coupled import analyse_coupled
from vibcalc.answers.member import shown_digits
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
mp.mp.dps = 40


def _roots(f, count, step=0.01):
    """The first ``count`` positive roots of f(x) by a scan and bisection (mpmath, 40 digits)."""
    out, x = [], mp.mpf(step)
    while len(out) < count:
        if mp.sign(f(x)) != mp.sign(f(x + step)):
            out.append(mp.findroot(f, (x, x + step), solver="bisect"))
        x += step
    return out


def _spring_mass_exact(count):
    """The header's equation, EI = ρA = L = 1, m = 1, k = 10: ω = b², k − m ω² times ... = 0."""

    def f(b):
        w2 = b**4
        return (10 - w2) * (1 + mp.cos(b) * mp.cosh(b)) + 10 * b * (mp.cos(b) * mp.sinh(b) - mp.sin(b) * mp.cosh(b))

    return [float(b**2) for b in _roots(f, count)]


BEAMS = {  # file: frequency equation in βL (EI = ρA = L = 1 in these files is checked below)
    "cantilever-beam": lambda b: 1 + mp.cos(b) * mp.cosh(b),
    "free-free-beam": lambda b: 1 - mp.cos(b) * mp.cosh(b),
    "pinned-beam": lambda b: mp.sin(b),
}


def _printed_right(printed: float, exact: float, digits: int) -> bool:
    """The printed number is the exact one rounded to its digits, or within half a unit of its last one."""
    unit = 10 ** (mp.floor(mp.log10(abs(exact))) - digits + 1)
    return float(f"{exact:.{digits}g}") == printed or abs(printed - exact) <= 0.5 * float(unit) * (1 + 1e-9)


def _check_table(table, exact):
    for j, truth in enumerate(exact):
        finest = table.omegas[-1][j]
        bound = table.error_estimates[j]
        assert finest >= truth * (1 - 1e-13), (j, finest, truth)  # a Ritz model: never below the root
        assert finest - truth <= bound, (j, finest - truth, bound)
        changes = [table.changes[i][j] for i in range(1, len(table.elements))]
        assert all(c <= 1e-12 * truth for c in changes), (j, changes)  # monotone: down to the root
        # from 16 elements on, each halving shrinks the change ~16× until it reaches rounding
        for before, now in zip(changes[2:], changes[3:], strict=False):
            if abs(before) > 1e-9 * truth:
                assert abs(now) <= abs(before) / 8, (j, changes)


def test_spring_mass_digits_against_its_frequency_equation():
    result = analyse_coupled(load((PROBLEMS / "cantilever-spring-mass.txt").read_text()), 6)
    exact = _spring_mass_exact(6)
    assert abs(exact[0] - 1.41938337663819) < 1e-13  # the checker's root
    _check_table(result.convergence, exact)
    for j, (mode, truth) in enumerate(zip(result.modes, exact, strict=True)):
        digits = shown_digits(mode.omega, result.convergence.error_estimates[j])
        printed = float(f"{mode.omega:.{digits}g}")
        assert _printed_right(printed, truth, digits), (j, printed, truth, digits)
    assert f"{result.modes[0].omega:.10g}" == "1.419383377"  # it printed 1.41938337


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_member_alone_128_elements_against_exact(name):
    problem = load((PROBLEMS / f"{name}.txt").read_text())
    member = problem.members[0]
    result = analyse(member, problem.values, 6, problem.source, convergence=True)
    assert dict(result.values) == {"L": 1.0, "EI": 1.0, "rhoA": 1.0}
    exact = [float(b**2) for b in _roots(BEAMS[name], 6 - result.rigid, 0.05)]
    _check_table(result.convergence, exact)


def test_expect_right_answer_is_not_called_wrong(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    out = CliRunner().invoke(app, ["freq", str(PROBLEMS / "cantilever-spring-mass.txt"), "--expect", "1.41938338"])
    assert out.exit_code == 0, out.output
    assert "wrong" not in out.output


def test_timoshenko_pinned_elements_against_the_closed_form():
    # pinned-pinned: w = sin kx, ψ = cos kx, k = nπ/L make K(k) − ω² M a 2 × 2 problem for each n
    # ((EI k² + κGA − ρI ω²)(κGA k² − ρA ω²) = (κGA k)²), both branches, and n = 0: w = 0, ψ constant,
    # ω² = κGA/ρI (the cutoff); the lowest six of them all
    problem = load((PROBLEMS / "timoshenko-beam.txt").read_text())
    result = analyse(problem.members[0], problem.values, 6, problem.source)
    v = dict(result.values)
    EI, rhoA, kGA, rhoI, L = v["EI"], v["rhoA"], v["kGA"], v["rhoI"], v["L"]
    exact = [float(mp.sqrt(mp.mpf(kGA) / rhoI))]
    for n in range(1, 8):
        k = n * mp.pi / L
        a, b, c = EI * k**2 + kGA, kGA * k**2, kGA * k
        # ρI ρA x² − (a ρA + b ρI) x + (ab − c²) = 0, x = ω²
        p, q, r = rhoI * rhoA, -(a * rhoA + b * rhoI), a * b - c * c
        disc = mp.sqrt(q * q - 4 * p * r)
        exact += [float(mp.sqrt((-q - disc) / (2 * p))), float(mp.sqrt((-q + disc) / (2 * p)))]
    exact = sorted(exact)[:6]
    table = result.convergence
    for j, truth in enumerate(exact):
        finest, bound = table.omegas[-1][j], table.error_estimates[j]
        assert finest >= truth * (1 - 1e-13) and finest - truth <= bound, (j, finest, truth, bound)
        changes = [table.changes[i][j] for i in range(1, len(table.elements))]
        assert all(c <= 0 for c in changes), (j, changes)
        for before, now in zip(changes[2:], changes[3:], strict=False):  # h²: ~4× a halving
            assert abs(now) <= abs(before) / 3, (j, changes)


def _assert_modes_table_right(args: list[str], head: str = "mode\tkind\t", key: str = "omega_rad_s") -> None:
    """Run the command line on ``args`` (TSV) and check every ω its modes table (the table whose header
    starts ``head``, its column ``key``) prints against the spring-mass frequency equation (mpmath): the
    exact root rounded to the digits printed."""
    from typer.testing import CliRunner

    from vibcalc.cli import app

    out = CliRunner().invoke(app, args)
    assert out.exit_code == 0, out.output
    lines = out.stdout.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith(head))
    column = lines[header].split("\t").index(key)
    printed = [lines[header + 1 + j].split("\t")[column] for j in range(6)]
    for text, truth in zip(printed, _spring_mass_exact(6), strict=True):
        digits = len(text.replace(".", "").lstrip("0"))
        assert _printed_right(float(text), truth, digits), (args[0], text, truth)


def test_derive_steps_table_prints_only_right_digits():
    # `derive --show-steps` printed the finite elements' ω to 10 digits (22.99911438 for 22.99911435…): its
    # modes table now keeps to the digits the convergence table supports, as freq's does
    _assert_modes_table_right(
        ["derive", "--show-steps", "--format", "tsv", str(PROBLEMS / "cantilever-spring-mass.txt")]
    )


@pytest.mark.parametrize(
    "command",
    [
        ["simulate", "--until", "0.5", "--every", "0.5"],
        ["response", "--points", "20"],
        ["verify"],
    ],
    ids=["simulate", "response", "verify"],
)
def test_motion_commands_modes_tables_print_only_right_digits(command, tmp_path):
    # simulate, response and verify of a member beside lumped elements printed the same finite-element modes
    # table unrounded (62.02677824 for 62.02677762…, a new user found): now freq's digits
    text = (PROBLEMS / "cantilever-spring-mass.txt").read_text()
    if command[0] == "response":  # a tip force to respond to
        text = text.replace("parameters:", "parameters: F0 = 1, w = 5,", 1)
        text = text.replace("ends clamped free", "ends clamped free with force F0*cos(w*t) at L", 1)
        assert "with force" in text and "F0 = 1" in text
    path = tmp_path / "csm.txt"
    path.write_text(text, encoding="utf-8")
    _assert_modes_table_right([command[0], "--format", "tsv", str(path), *command[1:], "--timeout", "3600"])


def test_verify_predicted_column_prints_only_right_digits():
    # verify's own table printed the predicted ω to 10 digits (62.02677824 for 62.02677762…): freq's digits now
    args = ["verify", "--format", "tsv", str(PROBLEMS / "cantilever-spring-mass.txt"), "--timeout", "3600"]
    _assert_modes_table_right(args, head="mode\tquantity\t", key="predicted")


def test_verify_says_the_prediction_is_another_model_and_how_far(tmp_path):
    # a rod with a spring-mass at its free end (EA = ρA = L = 1, m = 0.5, k = 3): freq's ω are its 4096 linear
    # elements' and verify simulates 512; the note says so, and how far the 512 elements' own ω lie from them.
    # The truth: the exact frequency equation β cos β = k m β²/(k − m β²) sin β (ω = β; mpmath) and the
    # 512 linear elements' ω from matrices built here (numpy)
    import numpy as np
    from scipy.linalg import eigh
    from typer.testing import CliRunner

    from vibcalc.cli import app

    m, k, n = 0.5, 3.0, 512
    path = tmp_path / "rod.txt"
    path.write_text(
        f"coordinates: z\nparameters: EA = 1, rhoA = 1, L = 1, m = {m}, k = {k}\n"
        "rod r length L EA=EA rhoA=rhoA ends fixed free\nmass m at z\nspring k stretch z - r(L)\n",
        encoding="utf-8",
    )
    exact = [float(b) for b in _roots(lambda b: b * mp.cos(b) * (k - m * b * b) - k * m * b * b * mp.sin(b), 6)]
    h = 1.0 / n
    size = n + 2  # nodes 0..n, then z; node 0 held
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n):
        K[e : e + 2, e : e + 2] += np.array([[1.0, -1.0], [-1.0, 1.0]]) / h
        M[e : e + 2, e : e + 2] += np.array([[2.0, 1.0], [1.0, 2.0]]) * h / 6
    K[np.ix_([n, n + 1], [n, n + 1])] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    M[n + 1, n + 1] += m
    model = np.sqrt(eigh(K[1:, 1:], M[1:, 1:], eigvals_only=True)[:6])
    apart = max(abs(a - b) / b for a, b in zip(model, exact, strict=True))
    out = CliRunner().invoke(app, ["verify", str(path), "--timeout", "3600"])
    assert out.exit_code == 0, out.output
    said = "the predicted frequencies are the 4096-element model's, the finest of freq's convergence table"
    assert said in out.stderr
    stated = float(out.stderr.split("own lie up to ")[1].split(" ")[0])
    assert abs(stated - apart) <= 0.05 * apart, (stated, apart)  # 3.2e-05
