"""A member's ``response`` with a modal ``zeta=`` beside lumped elements prints right digits, and as many as
its bound supports: the spring-mass cantilever (problems/cantilever-spring-mass.txt with ``zeta=0.02`` and a
tip force F0·cos(wt)) against the exact modal series written in tests/reference/modal_series.py. Per
docs/format.md, zeta= there gives each mode of the coupled model the ratio ζ; the exact system's is the
series over the exact coupled modes (the Euler–Bernoulli boundary-value problem with the spring-mass, its
frequency equation refined in mpmath), each with 2ζωₙ, plus the static correction for the modes past the
240th (what is left out is bounded by ``tail``, below 1e-12 on this grid)."""

import math
from pathlib import Path

import numpy as np
import pytest
from reference.modal_series import cantilever_spring_mass_modes, response, tail
from scipy.optimize import minimize_scalar
from test_response_digits import lag, right, right_angle

from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parents[1]
ZETA = 0.02
GURGOZE = (1.41938338, 7.44697849, 22.9991144, 62.0267776)  # the file's header (its frequency equation)


def forced_zeta() -> str:
    text = (ROOT / "problems" / "cantilever-spring-mass.txt").read_text(encoding="utf-8")
    text = text.replace("k = 10\n", "k = 10, F0 = 1, w = 3.5\n")
    beam = "beam b length L EI=EI rhoA=rhoA ends clamped free"
    assert beam + "\n" in text
    return text.replace(
        beam + "\n", "beam b length L EI=EI rhoA=rhoA zeta=0.02 ends clamped free with force F0*cos(w*t) at L\n"
    )


@pytest.fixture(scope="module")
def modes():
    return cantilever_spring_mass_modes(240)


@pytest.fixture(scope="module")
def printed():
    from vibcalc.answers.response import member_forced_response

    answer = member_forced_response(load(forced_zeta()))
    tables = {getattr(block, "key", None): block for block in answer.blocks("rad/s")}
    return answer, tables


def exact(modes, omega: float, xs) -> np.ndarray:
    return response(modes, omega, xs, 1.0, ZETA)


def test_the_truth_is_the_frequency_equations_and_converged(modes):
    """Its modes are Gürgöze's roots; half the modes with their static correction agree within ``tail``."""
    assert modes.omega[:4] == pytest.approx(GURGOZE, rel=4e-9)  # the header's 9 digits
    fewer = cantilever_spring_mass_modes(120)
    for w in (0.5, 2.634, 60.8, 1194.8, 2000.0):
        gap = np.max(np.abs(exact(modes, w, [0.25, 0.5, 0.75, 1.0]) - exact(fewer, w, [0.25, 0.5, 0.75, 1.0])))
        assert gap <= tail(fewer, w, ZETA), w
        assert tail(modes, w, ZETA) < 1e-12


def test_the_curves_print_only_right_digits_and_enough_of_them(printed, modes):
    answer, tables = printed
    rows = tables["response"].rows
    xs = answer.forced.stations
    shown = phases = 0
    for row in rows:
        truth = exact(modes, row[0], xs)
        for j, z in enumerate(truth):
            amplitude, phase = row[2 + 2 * j], row[3 + 2 * j]
            assert amplitude is None or right(amplitude, abs(z)), (j, row[0], amplitude, abs(z))
            assert phase is None or right_angle(phase, lag(z)), (j, row[0], phase, lag(z))
            shown += amplitude is not None
            phases += phase is not None
    cells = len(rows) * (len(xs) + 1)  # the stations, then z
    assert shown > 0.95 * cells and phases > 0.95 * cells, (shown, phases, cells)  # "-": below 10εN² of the largest
    # the user's row at 2.634: w(L/4) printed 0.004 (exact 0.00433164), every phase "-"
    k = min(range(len(rows)), key=lambda i: abs(rows[i][0] - 2.63431883))
    assert len(repr(rows[k][2]).replace("0.", "", 1).lstrip("0")) >= 5 and None not in rows[k][3::2]


def test_the_bound_bounds_the_error_and_is_tight(printed, modes):
    """Every JSON number within its bound, and the bound not a thousand times the error: at each station
    the largest error is at least 5 % of its bound somewhere (the old floor ε·ωₘₐₓ²/ω₁² was 1e4–1e5 times it)."""
    answer, _ = printed
    data = answer.to_dict()["response"]
    bounds = data["member"]["error_bounds"]
    xs = answer.forced.stations
    worst = np.zeros(len(data["coordinates"]))
    for k, w in enumerate(data["omega_rad_s"]):
        for j, (name, z) in enumerate(zip(data["coordinates"], exact(modes, w, xs), strict=True)):
            a, p = data["curves"][name]["amplitude"][k], data["curves"][name]["phase_deg"][k]
            ea, ep = bounds["amplitude"][j][k], bounds["phase_deg"][j][k]
            assert abs(a - abs(z)) <= ea, (name, w, a, abs(z), ea)
            assert ep is None or abs((p - lag(z) + 180) % 360 - 180) <= ep, (name, w, p, lag(z), ep)
            worst[j] = max(worst[j], abs(a - abs(z)) / ea)
    assert np.all(worst > 0.05), worst


def test_the_peaks_print_only_right_digits(printed, modes):
    answer, tables = printed
    names = answer.response.coordinates
    xs = answer.forced.stations
    rows = tables["peaks"].rows
    assert all(r[2] is not None for r in rows)  # every row has its digits (the anti-resonance at 1194.8 had none)
    peaks, bounds = answer.response.peaks, answer.forced.bounds.peaks
    for (name, kind, omega, f, amplitude, phase, _), peak, (error, _, _) in zip(rows, peaks, bounds, strict=True):
        j = names.index(name)
        sign = 1.0 if kind in ("anti-resonance", "minimum") else -1.0
        # the truth's extremum about vibcalc's own ω, within twice its bound: a number printed to one digit
        # (2000 for 1717 ± 11) has other minima within its last digit's reach
        reach = max(1e-3 * peak.omega, 2 * error)
        found = minimize_scalar(
            lambda w, j=j, sign=sign: sign * abs(exact(modes, w, xs)[j]),
            bounds=(peak.omega - reach, peak.omega + reach),
            method="bounded",
            options={"xatol": 1e-11 * omega},
        )
        z = exact(modes, found.x, xs)[j]
        assert right(omega, found.x), (name, kind, omega, found.x)
        assert f is None or right(f, found.x / (2 * math.pi)), (name, kind, f)
        assert amplitude is None or right(amplitude, abs(z)), (name, kind, amplitude, abs(z))
        assert phase is None or right_angle(phase, lag(z)), (name, kind, phase, lag(z))


def test_the_steady_state_prints_only_right_digits(printed, modes):
    answer, tables = printed
    truth = exact(modes, 3.5, answer.forced.stations)
    for (name, omega, amplitude, phase), z in zip(tables["steady_state"].rows, truth, strict=True):
        assert omega == 3.5 and amplitude is not None
        assert right(amplitude, abs(z)), (name, amplitude, abs(z))
        assert phase is None or right_angle(phase, lag(z)), (name, phase, lag(z))


def test_a_resonance_is_the_maximum_a_mode_climbs_to(printed, modes):
    """w(L/2) near ω₄ = 62.03: the exact curve has maxima at 60.81 and 67.62 and a minimum at 63.80 between
    ω₄ and the second. The first is ω₄'s resonance; the second, past the dip, is a peak, not a resonance."""
    _, tables = printed
    grid = np.linspace(55.0, 70.0, 3001)
    curve = np.abs([exact(modes, w, [0.5])[0] for w in grid])
    inner = np.arange(1, len(grid) - 1)
    maxima = grid[inner[(curve[inner] > curve[inner - 1]) & (curve[inner] > curve[inner + 1])]]
    minima = grid[inner[(curve[inner] < curve[inner - 1]) & (curve[inner] < curve[inner + 1])]]
    assert maxima == pytest.approx([60.81, 67.62], abs=0.01) and GURGOZE[3] < minima[-1] < maxima[-1]
    rows = [r for r in tables["peaks"].rows if r[0] == "w(L/2)" and 55 < r[2] < 70]
    kinds = {round(r[2]): r[1] for r in rows if r[1] not in ("minimum", "anti-resonance")}
    assert kinds == {61: "resonance", 68: "peak"}
    # and every local minimum of the exact curve is listed (a member lists them all, as lumped systems do), each
    # within half a unit of the last digit the table prints (58.5 for 58.535)
    assert sorted(r[2] for r in rows if r[1] in ("minimum", "anti-resonance")) == pytest.approx(list(minima), abs=0.05)
