"""``-q`` of members solved by finite elements prints only the digits their convergence bound supports, each
one right against a frequency equation solved here by mpmath (a newcomer found ``freq -q`` printing
558.309318196 for the pinned beam's 558.3091359711: the 7th digit wrong, though the tables were right)."""

from __future__ import annotations

import math
from pathlib import Path

import mpmath as mp
import pytest
from typer.testing import CliRunner

from vibcalc.cli import app

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
PINNED_MIDMASS = """title: Pinned-pinned beam, point mass at mid-span
parameters: EI = 2000, rhoA = 10, L = 3, M = 15
beam b length L EI=EI rhoA=rhoA ends pinned pinned with mass M at L/2
"""
SHAFT_DISC = """title: Steel shaft fixed-fixed with a disc at 0.3 L
parameters: G = 80 GPa, d = 20 mm, L = 1 m, rho = 7800 kg/m^3, Jp = pi*d^4/32, GJ = G*Jp, rhoJ = rho*Jp, J = 0.05 kg*m^2
shaft q length L GJ=GJ rhoJ=rhoJ ends fixed fixed with disc J at 0.3*L
"""


def _roots(f, count: int, step: float, start: float = 0.0) -> list:
    """The first ``count`` roots of f past ``start`` by a scan and bisection (mpmath, 30 digits)."""
    out, x = [], mp.mpf(start) + step
    while len(out) < count:
        if mp.sign(f(x)) != mp.sign(f(x + step)):
            out.append(mp.findroot(f, (x, x + step), solver="bisect"))
        x += step
    return out


def _pinned_midmass_exact() -> list[float]:
    """ω of the pinned beam with the mass M at mid-span, h = L/2, β⁴ = ρAω²/EI. Antisymmetric modes: the mass
    sits on a node, the pinned beam's own ω = (nπ/L)²√(EI/ρA), n even. Symmetric modes: the half span,
    w = A sin βx + C sinh βx (pinned at 0), w'(h) = 0, and the mass's inertia taken by the two halves'
    shear, −2EI w'''(h) = Mω² w(h), so 4 cos βh = (Mβ/ρA)(sin βh − cos βh tanh βh)."""
    with mp.workdps(30):
        ei, rho_a, length, mass = mp.mpf(2000), mp.mpf(10), mp.mpf(3), mp.mpf(15)
        h = length / 2
        root = mp.sqrt(ei / rho_a)

        def symmetric(b):
            return 4 * mp.cos(b * h) - mass * b / rho_a * (mp.sin(b * h) - mp.cos(b * h) * mp.tanh(b * h))

        odd = [b**2 * root for b in _roots(symmetric, 3, 0.01)]
        even = [(n * mp.pi / length) ** 2 * root for n in (2, 4, 6)]
        return sorted(float(w) for w in odd + even)


def _shaft_disc_exact() -> list[float]:
    """ω of the fixed–fixed shaft with a disc J at a: θ = A sin kx before it, B sin k(L − x) after, k = ω/c,
    c² = GJ/ρJ; the disc's inertia torque is the jump of GJ θ' there: cot ka + cot k(L − a) = J k/ρJ, solved
    as sin kL = (J k/ρJ) sin ka sin k(L − a) (no pole), each root checked on the cot form."""
    with mp.workdps(30):
        d, length = mp.mpf("0.02"), mp.mpf(1)
        polar = mp.pi * d**4 / 32
        gj, rho_j, disc = mp.mpf(80e9) * polar, 7800 * polar, mp.mpf("0.05")
        a = mp.mpf("0.3") * length
        c = mp.sqrt(gj / rho_j)

        def f(k):
            return mp.sin(k * length) - disc * k / rho_j * mp.sin(k * a) * mp.sin(k * (length - a))

        ks = _roots(f, 6, 0.001)
        for k in ks:
            residual = mp.cot(k * a) + mp.cot(k * (length - a)) - disc * k / rho_j
            assert abs(residual) < mp.mpf(10) ** -15 * disc * k / rho_j, k  # a root of the cot form, not a pole's
        return [float(k * c) for k in ks]


def _quiet(args: list[str], tmp_path, text: str) -> list[str]:
    path = tmp_path / "member.txt"
    path.write_text(text)
    result = CliRunner().invoke(app, [*args, str(path), "-q"])
    assert result.exit_code == 0, result.output
    return result.stdout.split()


def _digits(text: str) -> int:
    mantissa = text.partition("e")[0]
    return len(mantissa.replace(".", "").lstrip("0"))


def _right(text: str, truth: float) -> None:
    """Every printed digit is the truth's: the truth rounded to as many digits, or (a tie at a rounding
    boundary) within half a unit of the last one."""
    digits = _digits(text)
    assert digits >= 3, text  # a real number, not a refusal to say
    unit = 10.0 ** (math.floor(math.log10(abs(truth))) - digits + 1)
    printed = float(text)
    assert float(f"{truth:.{digits}g}") == printed or abs(printed - truth) <= 0.5 * unit * (1 + 1e-9), (text, truth)


CASES = {"pinned-midmass": (PINNED_MIDMASS, _pinned_midmass_exact), "shaft-disc": (SHAFT_DISC, _shaft_disc_exact)}


@pytest.mark.parametrize("command", ["freq", "modes"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_quiet_prints_only_right_digits_of_finite_element_modes(case, command, tmp_path):
    text, exact = CASES[case]
    lines = _quiet([command], tmp_path, text)
    truths = exact()
    assert len(lines) == len(truths) == 6
    for line, truth in zip(lines, truths, strict=True):
        _right(line, truth)


def test_quiet_in_hertz_prints_only_right_digits(tmp_path):
    lines = _quiet(["freq", "-u", "hz"], tmp_path, PINNED_MIDMASS)
    for line, truth in zip(lines, _pinned_midmass_exact(), strict=True):
        _right(line, truth / (2 * math.pi))


@pytest.mark.parametrize("name", ["pinned-midmass", "two-cantilevers-spring", "cantilever-tmd"])
def test_quiet_digits_are_the_tables(name, tmp_path):
    """-q and the plain table print a finite-element ω with the same digits (one rule, numeric.digits): a
    member with a mass, several members coupled by a spring (a structure), a member beside lumped masses."""
    text = PINNED_MIDMASS if name == "pinned-midmass" else (PROBLEMS / f"{name}.txt").read_text(encoding="utf-8")
    lines = _quiet(["freq"], tmp_path, text)
    table = CliRunner().invoke(app, ["freq", str(tmp_path / "member.txt"), "-f", "plain"]).stdout.splitlines()
    omegas = [row.split()[2] for row in table if row.split()[1:2] == ["oscillatory"]]
    assert lines == omegas
