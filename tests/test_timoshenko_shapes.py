"""``vibcalc modes`` of a Timoshenko beam (issue 22): the deflection w(x) and the section rotation ψ(x).

The truths are independent of vibcalc's code: the pinned–pinned closed form w = sin(kx), ψ = C cos(kx), with
C from the rotation equation EI ψ'' + κGA(w' − ψ) + ρIω²ψ = 0 (vibcalc takes it from the other one), at ω
from the published quadratic (Han, Benaroya & Wei 1999); for other ends the null vector of the 4 × 4 end
conditions built here in the complex exponentials w = e^{λx} (a basis vibcalc does not use); and a dense
numpy model of another formulation (tests/reference/beams.py) for a beam carrying a mass.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest
from conftest import PROBLEMS_DIR, load
from jsonschema import validate
from reference.beams import held, timoshenko_beam
from scipy.linalg import eigh

import vibcalc
from vibcalc.cli import app

L, EI, RHOA, KGA, RHOI = 1.5, 2.0, 3.0, 50.0, 0.05
BUNDLED = PROBLEMS_DIR / "timoshenko-beam.txt"


def line(ends: str, extra: str = "") -> str:
    return f"beam b length {L} EI={EI} rhoA={RHOA} kGA={KGA} rhoI={RHOI} ends {ends}{extra}"


def shapes_of(text: str, count: int = 8):
    from vibcalc import answers

    return answers.mode_shapes(load(text), modes=count).shapes


def gauss(f, length: float = L) -> float:
    t, w = np.polynomial.legendre.leggauss(40)
    edges = np.linspace(0, length, 41)
    x = (edges[:-1, None] + (t[None, :] + 1) / 2 * np.diff(edges)[:, None]).ravel()
    return float(np.sum((w[None, :] / 2 * np.diff(edges)[:, None]).ravel() * f(x)))


def exponential_mode(ends: tuple[str, str], omega: float):
    """w, ψ of the mode at ω: four solutions e^{λx}, ψ = a e^{λx}, the null vector of the end conditions."""
    o2 = omega * omega
    lam2 = np.roots([EI * KGA, (EI * RHOA + RHOI * KGA) * o2, RHOA * o2 * (RHOI * o2 - KGA)]).astype(complex)
    lams = np.concatenate([np.sqrt(lam2), -np.sqrt(lam2)])
    a = (KGA * lams**2 + RHOA * o2) / (KGA * lams)  # κGA(w'' − ψ') + ρAω² w = 0
    shift = np.where(lams.real > 0, L, 0.0)  # e^{λ(x − L)} for growing ones: bounded on the span

    def parts(x):
        e = np.exp(lams * (x - shift))
        return {"w": e, "psi": a * e, "M": EI * a * lams * e, "Q": KGA * (lams - a) * e}

    rows = {"clamped": ("w", "psi"), "pinned": ("w", "M"), "free": ("M", "Q"), "sliding": ("psi", "Q")}
    A = np.array([parts(at)[k] for end, at in zip(ends, (0.0, L), strict=True) for k in rows[end]])
    _, singular, vh = np.linalg.svd(A)
    assert singular[-1] < 1e-9 * singular[0] < singular[-2]  # ω is a root, and a simple one
    c = vh[-1].conj()

    def field(key):
        def f(x):
            x = np.asarray(x, dtype=float)
            return np.array([np.sum(c * parts(s)[key]) for s in x.ravel()])

        return f

    w, psi = field("w"), field("psi")
    xs = np.linspace(0, L, 301)
    phase = w(xs)[np.argmax(np.abs(w(xs)))]
    return (lambda x: (w(x) / phase).real), (lambda x: (psi(x) / phase).real), (lambda x: (w(x) / phase).imag)


def test_pinned_pinned_is_the_closed_form_with_the_amplitude_ratio_of_the_rotation_equation():
    shapes = shapes_of(line("pinned pinned"), 8)
    x = np.array(shapes.stations)
    seen = set()
    for s in shapes.shapes:
        omega = s.omega
        if s.label.startswith("second spectrum, n = 0"):
            assert s.values == (0.0,) * len(x) and s.rotation == pytest.approx([1.0] * len(x), rel=1e-13)
            assert s.scale == pytest.approx(1 / math.sqrt(RHOI * L), rel=1e-12)
            assert s.nodes == ()
            seen.add("cutoff")
            continue
        n = int(s.label.split("n = ")[1])
        k = n * math.pi / L
        C = KGA * k / (EI * k * k + KGA - RHOI * omega * omega)  # EI ψ'' + κGA(w' − ψ) + ρIω²ψ = 0
        # the quadratic's root: the other equation's ratio is the same C
        assert C == pytest.approx(k - RHOA * omega**2 / (KGA * k), rel=1e-10)
        w, psi = np.sin(k * x), C * np.cos(k * x)
        # largest |w| = 1, positive at the crest nearest x = 0 (x = L/(2n), where sin kx = +1)
        assert s.values == pytest.approx(list(w), abs=1e-12)
        assert s.rotation == pytest.approx(list(psi), abs=1e-10 * abs(C))
        assert s.scale == pytest.approx(1 / math.sqrt(RHOA * L / 2 + RHOI * C * C * L / 2), rel=1e-10)
        assert s.nodes == pytest.approx([L * j / n for j in range(1, n)], abs=1e-12)
        seen.add(s.label.split(",")[0])
    assert seen == {"bending", "second spectrum", "cutoff"}  # both branches and the cut-off are in the list


@pytest.mark.parametrize(
    "ends", [("clamped", "free"), ("clamped", "clamped"), ("free", "free"), ("clamped", "pinned"), ("pinned", "free"),
             ("sliding", "free"), ("clamped", "sliding")],
)  # fmt: skip
def test_other_ends_are_the_null_vector_of_the_exponential_end_conditions(ends):
    shapes = shapes_of(line(" ".join(ends)), 8)
    x = np.array(shapes.stations)
    assert shapes.shapes[-1].omega > math.sqrt(KGA / RHOI)  # past the cut-off: both sides of it
    for s in shapes.shapes:
        if s.kind == "rigid-body":
            continue
        w, psi, imag = exponential_mode(ends, s.omega)
        assert np.max(np.abs(imag(np.linspace(0, L, 101)))) < 1e-8  # a real mode
        truth_w, truth_psi = w(x), psi(x)
        peak = int(np.argmax(np.abs(s.values)))
        factor = s.values[peak] / truth_w[peak]
        fine = factor * w(np.linspace(0, L, 30001))  # largest |w| over the span (not only the stations) is 1
        assert np.max(np.abs(fine)) == pytest.approx(1.0, abs=1e-7)
        assert s.values == pytest.approx(list(factor * truth_w), abs=1e-8)
        assert s.rotation == pytest.approx(list(factor * truth_psi), abs=1e-8 * np.max(np.abs(truth_psi)))
        norm = factor**2 * gauss(lambda t, w=w, psi=psi: RHOA * w(t) ** 2 + RHOI * psi(t) ** 2)
        assert s.scale == pytest.approx(1 / math.sqrt(norm), rel=1e-8)
        assert s.label in ("below ω_c", "above ω_c")


def test_free_free_rigid_body_modes_carry_their_rotation():
    shapes = shapes_of(line("free free"), 3)
    translation, rotation = shapes.shapes[0], shapes.shapes[1]
    assert translation.values == pytest.approx([1.0] * 21) and translation.rotation == pytest.approx([0.0] * 21)
    assert translation.scale == pytest.approx(1 / math.sqrt(RHOA * L))
    # w = x − L/2 about the centre of mass (largest |w| = 1: w = 1 − 2x/L), ψ = w' = −2/L
    x = np.array(shapes.stations)
    assert rotation.values == pytest.approx(list(1 - 2 * x / L), abs=1e-12)
    assert rotation.rotation == pytest.approx([-2 / L] * 21, rel=1e-12)
    norm = RHOA * gauss(lambda t: (1 - 2 * t / L) ** 2) + RHOI * L * (2 / L) ** 2  # ρI ψ² joins the mass
    assert rotation.scale == pytest.approx(1 / math.sqrt(norm), rel=1e-12)


def test_a_carried_mass_by_finite_elements_against_a_dense_model_of_another_formulation():
    shapes = shapes_of(line("clamped free", " with mass 2 at 0.75"), 5)
    assert {s.method for s in shapes.shapes} == {"finite elements"}
    n = 240
    K, M = timoshenko_beam(n, L, EI, RHOA, KGA, RHOI)
    M[2 * n, 2 * n] += 2.0  # node n of 2n + 1 is x = L/2 = 0.75: the mass on its w
    keep = [i for i in range(K.shape[0]) if i not in held(("clamped", "free"), K.shape[0])]
    lam, vec = eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)])
    full = np.zeros((K.shape[0], len(keep)))
    full[keep] = vec
    at = [int(round(xs / L * 2 * n)) for xs in shapes.stations]  # the stations are nodes of the dense mesh
    for j, s in enumerate(shapes.shapes):
        assert s.omega == pytest.approx(math.sqrt(lam[j]), rel=1e-4)
        w, psi = full[0::2, j], full[1::2, j]
        peak = int(np.argmax(np.abs(w)))
        w, psi = w / w[peak], psi / w[peak]
        assert s.values == pytest.approx(list(w[at]), abs=2e-4)
        assert s.rotation == pytest.approx(list(psi[at]), abs=2e-4 * np.max(np.abs(psi)))
        mass = float(full[:, j] @ M @ full[:, j]) / float(full[2 * peak, j]) ** 2  # of the dense w-normalised mode
        assert s.scale == pytest.approx(1 / math.sqrt(mass), rel=1e-3)


def test_every_format_json_and_the_api(runner, tmp_path):
    path = str(BUNDLED)
    for fmt in ("table", "plain", "tsv", "markdown", "latex", "html"):
        shown = runner.invoke(app, ["modes", "--show-steps", "--format", fmt, path, "--modes", "4"])
        assert shown.exit_code == 0, shown.output
        assert "ψ" in shown.stdout or "\\psi" in shown.stdout
    data = json.loads(runner.invoke(app, ["modes", "--json", path]).stdout)
    validate(data, json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8")))
    modes = data["continuum"]["shapes"]["modes"]
    assert [m["branch"] for m in modes][:4] == [
        "bending, n = 1",
        "bending, n = 2",
        "bending, n = 3",
        "second spectrum, n = 0 (w = 0, ψ uniform)",
    ]
    assert modes[0]["phi"][10] == 1.0 and modes[3]["psi"] == [1.0] * 21
    assert "ρI ψ²" in data["continuum"]["shapes"]["mass_normalisation"]
    plain = runner.invoke(app, ["modes", "--show-steps", path, "--modes", "2"]).stdout
    assert "w_1(x) = sin(π·x)" in plain and "ψ_1(x) = 2.44295" in plain
    picture = tmp_path / "t.png"
    assert runner.invoke(app, ["modes", path, "--plot", str(picture)]).exit_code == 0 and picture.stat().st_size
    api = vibcalc.load(path).modes()
    assert api.frequencies[0] == pytest.approx(8.387357633, rel=1e-9)
    assert api.to_dict()["continuum"]["shapes"]["modes"][0]["psi"] == modes[0]["psi"]
