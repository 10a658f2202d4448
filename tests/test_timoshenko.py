"""Timoshenko beams (issue 22): ``beam ... kGA=... rhoI=...``, shear deformation and rotary inertia.

The truths are independent of vibcalc's code: the hinged–hinged closed form (Timoshenko 1921; Han,
Benaroya & Wei, J. Sound Vib. 225(5):935–988, 1999: for k = nπ/L,
ρAρI ω⁴ − (ρA κGA + (EI ρA + ρI κGA) k²) ω² + EI κGA k⁴ = 0), solved here by numpy; a dense numpy
Timoshenko model of another formulation (tests/reference/beams.py: quadratic w and ψ, reduced shear
integration), for every classical pair of ends and above the cut-off frequency √(κGA/ρI); the closed-form
stiffness of the interdependent-interpolation element (Friedman & Kosmatka, Comput. Struct. 47(3):473–481,
1993, eq. 16); and the Euler–Bernoulli limit κGA → ∞, ρI → 0: Blevins' (βₙL)² and the dense Hermite model.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from reference.beams import frequencies, hermite_beam, timoshenko_beam

import vibcalc
from vibcalc.cli import app

THICK = {"L": 1.5, "EI": 2.0, "rhoA": 3.0, "kGA": 50.0, "rhoI": 0.05}  # ω_c = √1000 ≈ 31.62 rad/s
BUNDLED = PROBLEMS_DIR / "timoshenko-beam.txt"


def line(ends: str, L=1.5, EI=2.0, rhoA=3.0, kGA=50.0, rhoI=0.05, extra: str = "") -> str:
    return f"beam b length {L} EI={EI} rhoA={rhoA} kGA={kGA} rhoI={rhoI} ends {ends}{extra}"


def analysed(text: str, count: int = 6):
    from vibcalc import answers

    return answers.frequencies(load(text), modes=count)


def omegas(text: str, count: int = 6) -> list[float]:
    return [md.omega for md in analysed(text, count).modes]


def hinged(count: int, L, EI, rhoA, kGA, rhoI) -> list[float]:
    """The hinged–hinged spectrum from the published quadratic: both roots for n = 1, 2, … and ω_c."""
    out = [math.sqrt(kGA / rhoI)]
    for n in range(1, 4 * count):
        k2 = (n * math.pi / L) ** 2
        roots = np.roots([rhoA * rhoI, -(rhoA * kGA + (EI * rhoA + rhoI * kGA) * k2), EI * kGA * k2 * k2])
        out += [math.sqrt(r) for r in roots.real]
    return sorted(out)[:count]


def test_pinned_pinned_is_the_published_quadratic_with_both_branches_in_order():
    got = analysed(line("pinned pinned"), 12)
    assert [md.omega for md in got.modes] == pytest.approx(hinged(12, **THICK), rel=1e-12)
    assert all(md.closed_form is not None for md in got.modes)
    values = {"kGA": 50.0, "rhoI": 0.05}
    assert float(got.modes[5].closed_form.subs(values)) == pytest.approx(got.modes[5].omega, rel=1e-12)
    labels = got.member.equation.labels
    assert "second spectrum, n = 0 (w = 0, ψ uniform)" in labels and "second spectrum, n = 1" in labels


def test_the_bundled_thick_beam_header_is_the_published_formula():
    rhoI = 0.01
    kGA = 5 / 6 * (1 / rhoI) / (2 * 1.3)
    truth = hinged(6, 1.0, 1.0, 1.0, kGA, rhoI)
    header = [8.387357633, 25.3458803, 44.12657155, 56.61385171, 63.09494194, 66.61887384]
    assert header == pytest.approx(truth, rel=2e-10)
    got = [md.omega for md in analysed(BUNDLED.read_text(encoding="utf-8")).modes]
    assert got == pytest.approx(truth, rel=1e-12)
    assert got[0] < math.pi**2 * 0.85  # shear and rotary inertia lower it well below Euler–Bernoulli's


@pytest.mark.parametrize(
    "ends",
    ["clamped free", "clamped clamped", "free free", "clamped pinned", "pinned free", "sliding free", "clamped sliding",
     "pinned sliding", "sliding sliding", "free sliding"],
)  # fmt: skip
def test_every_pair_of_ends_against_a_dense_model_of_another_formulation(ends):
    got = analysed(line(ends), 12)
    K, M = timoshenko_beam(240, *THICK.values())
    truth = frequencies(K, M, tuple(ends.split()), 12)
    rigid = got.member.rigid
    assert [md.omega for md in got.modes][:rigid] == [0.0] * rigid
    assert [md.omega for md in got.modes][rigid:] == pytest.approx(list(truth[rigid:]), rel=2e-7)
    assert got.modes[-1].omega > math.sqrt(50.0 / 0.05)  # the list runs past the cut-off frequency
    assert got.member.equation is not None and got.member.methods[-1] == "frequency equation"


@pytest.mark.parametrize(
    ("ends", "blevins"),
    [
        ("clamped free", [3.51601527, 22.0344916, 61.6972144]),
        ("free free", [0.0, 0.0, 22.3732854, 61.6728228]),
        ("pinned pinned", [math.pi**2, 4 * math.pi**2, 9 * math.pi**2]),
    ],
)
def test_the_euler_bernoulli_limit_gives_blevins_roots(ends, blevins):
    text = line(ends, L=1, EI=1, rhoA=1, kGA=1e12, rhoI=1e-12)
    got = omegas(text, len(blevins))
    assert got == pytest.approx(blevins, rel=2e-8, abs=1e-12)
    K, M = hermite_beam(100)
    dense = frequencies(K, M, tuple(ends.split()), len(blevins))
    flexible = [i for i, b in enumerate(blevins) if b > 0]  # the dense rigid-body ω are round-off (≈ 1e-3)
    assert [got[i] for i in flexible] == pytest.approx([dense[i] for i in flexible], rel=1e-7)


def test_the_element_stiffness_is_friedman_and_kosmatkas():
    from vibcalc.analysis.continuum.timoshenko import elements

    h, EI, kGA = 0.3, 2.0, 50.0
    phi = 12 * EI / (kGA * h * h)
    closed = EI / ((1 + phi) * h**3) * np.array(
        [[12, 6 * h, -12, 6 * h], [6 * h, (4 + phi) * h * h, -6 * h, (2 - phi) * h * h],
         [-12, -6 * h, 12, -6 * h], [6 * h, (2 - phi) * h * h, -6 * h, (4 + phi) * h * h]]
    )  # fmt: skip
    k, m = elements(np.array([h]), EI, 3.0, kGA, 0.05)
    assert k[0] == pytest.approx(closed, rel=1e-12, abs=1e-12)
    w = np.array([1.0, 0.0, 1.0, 0.0])  # a translation: the element's whole mass ρA h
    assert w @ m[0] @ w == pytest.approx(3.0 * h, rel=1e-13)


def test_a_carried_mass_inside_the_span_by_timoshenko_elements():
    text = line("clamped free", L=1, extra=" with mass 2 at 0.5")
    got = analysed(text, 6)
    assert set(got.member.methods) == {"finite elements"}
    table = got.member.convergence
    assert table.element.startswith("Timoshenko") and table.order == 2
    n = 200
    K, M = timoshenko_beam(n, 1.0, 2.0, 3.0, 50.0, 0.05)
    M[2 * n, 2 * n] += 2.0  # node n of 2n + 1 is x = 0.5: the mass on its w
    truth = frequencies(K, M, ("clamped", "free"), 6)
    assert [md.omega for md in got.modes] == pytest.approx(list(truth), rel=2e-5)  # 512 elements, h²
    errors = [abs(md.omega - t) for md, t in zip(got.modes, truth, strict=True)]
    assert all(e <= 3 * est + 1e-9 * t for e, est, t in zip(errors, table.error_estimates, truth, strict=True))


@pytest.mark.parametrize(
    ("text", "message", "col"),
    [
        ("beam b length 1 EI=1 rhoA=1 kGA=100 ends clamped free", "has kGA but no rhoI", 33),
        ("beam b length 1 EI=1 rhoA=1 rhoI=0.1 ends clamped free", "has rhoI but no kGA", 34),
        ("beam b length 1 EI=1 rhoA=1 kGA=0 rhoI=0.1 ends clamped free", "must be positive, not 0", 33),
        ("beam b length 1 EI=1 rhoA=1 kGA=-5 rhoI=0.1 ends clamped free", "must be positive, not -5", 33),
        ("beam b length 1 EI=1 rhoA=1 kGA=5 rhoI=-1 ends clamped free", "must be positive, not -1", 40),
        ("rod r length 1 EA=1 rhoA=1 kGA=5 rhoI=1 ends fixed free", "a rod has no property 'kGA'", 28),
    ],
)
def test_bad_shear_properties_are_refused_where_they_are_written(text, message, col):
    from vibcalc.errors import VibcalcError

    with pytest.raises(VibcalcError) as caught:
        load(text)
    assert message in str(caught.value)
    assert caught.value.span.col == col  # at the value (the binding, for a property the kind has not)


def test_every_layer(runner, tmp_path):
    path = str(BUNDLED)
    data = json.loads(runner.invoke(app, ["freq", "--json", path]).stdout)
    section = data["continuum"]
    assert section["timoshenko"]["cutoff_rad_s"] == pytest.approx(math.sqrt(5 / 6 * 100 / 2.6 / 0.01), rel=1e-12)
    assert section["timoshenko"]["roots"][3].startswith("second spectrum, n = 0")
    assert section["values"]["kGA"] == pytest.approx(5 / 6 * 100 / 2.6) and section["convergence"]["order"] == 2
    steps = runner.invoke(app, ["derive", "--show-steps", path]).stdout
    assert "Timoshenko beam" in steps and "ρAρI ω⁴" in steps and "w(0) = 0" in steps and "ψ'(L) = 0" in steps
    good = runner.invoke(app, ["freq", path, "--expect", "8.387357633", "--expect", "56.61385171"])
    assert good.exit_code == 0, good.output
    assert runner.invoke(app, ["freq", path, "--expect", "9.8696044"]).exit_code == 1  # Euler–Bernoulli's π²
    cantilever = tmp_path / "c.txt"
    cantilever.write_text(line("clamped free") + "\n", encoding="utf-8")
    shown = runner.invoke(app, ["derive", "--show-steps", str(cantilever)]).stdout
    assert "Δ(ω) = det of the end conditions (Timoshenko) = 0" in shown and "ψ(0) = 0" in shown
    problem = vibcalc.load(str(BUNDLED))
    assert problem.freq().frequencies[:4] == pytest.approx(
        (8.387357633, 25.3458803, 44.12657155, 56.61385171), rel=1e-9
    )
    stiffer = problem.freq(set={"kGA": 1e12, "rhoI": 1e-12}).frequencies  # --set toward Euler–Bernoulli: (nπ)²
    assert stiffer[:2] == pytest.approx((math.pi**2, 4 * math.pi**2), rel=1e-8)


def test_derive_gives_timoshenkos_two_equations_in_every_format(runner):
    """EI ψ'' + κGA(w' − ψ) − ρI ψ̈ = 0 and κGA(w'' − ψ') − ρA ẅ = 0 (Timoshenko 1921), written here by hand:
    derive --json stopped with "internal error: KeyError: EI" (the pair was one list-valued equation)."""
    from importlib import resources

    import jsonschema
    import sympy as sp

    x, t = sp.Symbol("x"), sp.Symbol("t")
    EI, kGA, rhoI, rhoA = sp.symbols("EI kGA rhoI rhoA")
    w, psi = sp.Function("w")(x, t), sp.Function("psi")(x, t)
    rotation = EI * psi.diff(x, 2) + kGA * (w.diff(x) - psi) - rhoI * psi.diff(t, 2)
    translation = kGA * (w.diff(x, 2) - psi.diff(x)) - rhoA * w.diff(t, 2)
    answer = vibcalc.load(str(BUNDLED)).derive()
    equations = answer.equations
    assert len(equations) == 2
    assert [sp.expand(eq.lhs - eq.rhs) for eq in equations] == [sp.expand(rotation), sp.expand(translation)]
    run = runner.invoke(app, ["derive", "--json", str(BUNDLED)])
    assert run.exit_code == 0, run.output
    data = json.loads(run.stdout)
    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))
    jsonschema.validate(data, schema)
    assert len(data["equations"]) == 2 and "rhoI" in data["equations"][0]["expr"]
    for fmt in ("plain", "markdown", "latex", "html", "table"):
        shown = runner.invoke(app, ["derive", "--format", fmt, str(BUNDLED)])
        assert shown.exit_code == 0, (fmt, shown.output)


def test_lumped_neighbours_are_refused_at_the_line(runner, tmp_path):
    path = tmp_path / "t.txt"
    path.write_text(
        "parameters: w\n" + line("clamped free", extra=" with force cos(w*t) at 1.5") + "\n", encoding="utf-8"
    )
    coupled = "coordinates: z\n" + line("clamped free") + "\nmass 1 at z\nspring 10 stretch z - b(1.5)\n"
    path.write_text(coupled, encoding="utf-8")
    beside = runner.invoke(app, ["freq", str(path)])
    assert beside.exit_code == 1 and "beside the Timoshenko beam 'b' is not supported yet" in beside.output
    assert ":3:1:" in beside.output  # at the mass, the first lumped element
