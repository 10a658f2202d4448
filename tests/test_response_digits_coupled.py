"""A member's ``response`` beside lumped elements prints only right digits: every printed number of the
tuned-mass damper's tables (problems/cantilever-tmd.txt with a tip force F0·cos(wt)) against the exact
solution written here, the uniform Euler–Bernoulli beam's boundary-value problem with the absorber's
dynamic stiffness at the tip, W(x) = a cos βx + b sin βx + c cosh βx + d sinh βx, β⁴ = ρAΩ²/EI, solved as a
4×4 linear system in mpmath at each Ω (40 digits: cosh βL reaches 1e17 on the grid). Phases are angles:
rounded to a decimal place (whole degrees at least), never to significant figures."""

import math
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from test_response_digits import right, right_angle

from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parents[1]
EI = RHOA = L = 1.0
MASS, K, C = 0.0125, 0.14, 0.0107  # the file's absorber


def forced_tmd() -> str:
    text = (ROOT / "problems" / "cantilever-tmd.txt").read_text(encoding="utf-8")
    text = text.replace("c = 0.0107\n", "c = 0.0107, F0 = 1, w = 3.5\n")
    beam = "beam b length L EI=EI rhoA=rhoA ends clamped free"
    assert beam + "\n" in text
    return text.replace(beam + "\n", beam + " with force F0*cos(w*t) at L\n")


def exact(omega: float, xs) -> list[complex]:
    """X̂ at each x of ``xs``, then the absorber's Z (w = Re(X̂ e^{iΩt}) under the tip force 1·cos Ωt)."""
    mp.mp.dps = 40
    w = mp.mpf(omega)
    b = (RHOA * w**2 / EI) ** mp.mpf(0.25)
    joint = K + 1j * w * C  # the spring and dashpot in parallel
    tip = joint * MASS * w**2 / (joint - MASS * w**2)  # the absorber's pull on the tip per unit W(L)

    def row(x, n):  # the n-th derivative of (cos βx, sin βx, cosh βx, sinh βx)
        c, s, ch, sh = mp.cos(b * x), mp.sin(b * x), mp.cosh(b * x), mp.sinh(b * x)
        trig = [(c, s), (-s, c), (-c, -s), (s, -c)][n]
        hyp = [(ch, sh), (sh, ch)][n % 2]
        return [b**n * v for v in (*trig, *hyp)]

    A = mp.matrix([row(0, 0), row(0, 1), row(L, 2), [EI * d3 + tip * d0 for d3, d0 in zip(row(L, 3), row(L, 0))]])
    # clamped at 0; no moment at L; the shear: EI W'''(L) = −(F + absorber's force), F = 1
    a = mp.lu_solve(A, mp.matrix([0, 0, 0, -1]))
    out = [sum(ai * ri for ai, ri in zip(a, row(x, 0))) for x in xs]
    tip_w = sum(ai * ri for ai, ri in zip(a, row(L, 0)))
    return [complex(v) for v in out] + [complex(joint * tip_w / (joint - MASS * w**2))]


def lag(z: complex) -> float:
    return -math.degrees(np.angle(z))


@pytest.fixture(scope="module")
def printed():
    from vibcalc.answers.response import member_forced_response

    answer = member_forced_response(load(forced_tmd()))
    tables = {getattr(block, "key", None): block for block in answer.blocks("rad/s")}
    return answer, tables


def test_right_angle_checks_whole_degrees():
    assert right_angle(174.0, 174.4502) and not right_angle(200.0, 174.4502) and not right_angle(170.0, 174.4502)
    assert right_angle(-86.06, -86.0635) and not right_angle(-90.0, -86.0635) and right_angle(180.0, -179.9997)


def test_the_curves_print_only_right_digits(printed):
    answer, tables = printed
    rows = tables["response"].rows
    xs = answer.forced.stations
    shown = 0
    for row in rows:
        truth = exact(row[0], xs)
        for j, z in enumerate(truth):
            amplitude, phase = row[2 + 2 * j], row[3 + 2 * j]  # None: not even a digit supported ("-")
            assert amplitude is None or right(amplitude, abs(z)), (j, row[0], amplitude, abs(z))
            assert phase is None or right_angle(phase, lag(z)), (j, row[0], phase, lag(z))
            shown += amplitude is not None
    assert shown > 0.9 * len(rows) * len(xs)  # "-" only where not even a digit is supported
    # the user's rows: w(L) at 2.5936659687 printed 0.829906435 (exact 0.8299064468); z at 177.5 printed −90°
    k = min(range(len(rows)), key=lambda i: abs(rows[i][0] - 2.5936659687))
    assert rows[k][2 + 2 * xs.index(1.0)] != 0.829906435
    k = min(range(len(rows)), key=lambda i: abs(rows[i][0] - 177.5167926))
    assert rows[k][3 + 2 * len(xs)] != -90.0


def test_the_bound_bounds_the_error_at_every_point(printed):
    """The JSON's every digit against the exact solution: within its stated bound, amplitude and phase."""
    answer, _ = printed
    data = answer.to_dict()["response"]
    bounds = data["member"]["error_bounds"]
    xs = answer.forced.stations
    for k, w in enumerate(data["omega_rad_s"]):
        for j, (name, z) in enumerate(zip(data["coordinates"], exact(w, xs), strict=True)):
            a, p = data["curves"][name]["amplitude"][k], data["curves"][name]["phase_deg"][k]
            ea, ep = bounds["amplitude"][j][k], bounds["phase_deg"][j][k]
            assert ea is None or abs(a - abs(z)) <= ea, (name, w, a, abs(z), ea)
            assert ep is None or abs((p - lag(z) + 180) % 360 - 180) <= ep, (name, w, p, lag(z), ep)


def test_the_peaks_print_only_right_digits(printed):
    answer, tables = printed
    names = answer.response.coordinates
    xs = answer.forced.stations
    rows = [r for r in tables["peaks"].rows if r[2] is not None and r[2] < 400]  # the exact search is slow
    assert len(rows) > 20
    for name, kind, omega, f, amplitude, phase, _ in rows:
        j = names.index(name)
        sign = 1.0 if kind in ("anti-resonance", "minimum") else -1.0
        unit = 10.0 ** (math.floor(math.log10(omega)) - len(repr(omega).replace(".", "").strip("0")) + 1)
        reach = max(1e-3 * omega, unit)  # about the printed ω, wider than its last digit
        found = minimize_scalar(
            lambda w, j=j, sign=sign: sign * abs(exact(w, xs)[j]),
            bounds=(omega - reach, omega + reach),
            method="bounded",
            options={"xatol": 1e-11 * omega},
        )
        z = exact(found.x, xs)[j]
        assert right(omega, found.x), (name, kind, omega, found.x)
        assert f is None or right(f, found.x / (2 * math.pi)), (name, kind, f)
        assert amplitude is None or right(amplitude, abs(z)), (name, kind, amplitude, abs(z))
        assert phase is None or right_angle(phase, lag(z)), (name, kind, phase, lag(z))
    first = next(r for r in rows if r[0] == "w(L/4)")
    assert first[2] != 3.1468  # the exact maximum of |w(L/4)| is at 3.146725


def test_the_steady_state_prints_only_right_digits(printed):
    answer, tables = printed
    xs = answer.forced.stations
    truth = exact(3.5, xs)
    for (name, omega, amplitude, phase), z in zip(tables["steady_state"].rows, truth, strict=True):
        assert omega == 3.5
        assert amplitude is None or right(amplitude, abs(z)), (name, amplitude, abs(z))
        assert phase is None or right_angle(phase, lag(z)), (name, phase, lag(z))


def test_a_phase_is_rounded_to_a_decimal_place():
    from vibcalc.answers.member import rounded_angle

    rng = np.random.default_rng(1)
    for value, error in zip(rng.uniform(-179, 179, 2000), 10 ** rng.uniform(-9, 1, 2000)):
        shown = rounded_angle(float(value), float(error))
        for truth in (value - error, value + error, value):  # any truth the bound allows
            assert shown is None or right_angle(shown, float(truth)), (value, error, shown)
    assert rounded_angle(174.4502, 0.83) is None  # was printed as 200
    assert rounded_angle(-86.0635, 0.001) == -86.06 and rounded_angle(-86.0635, 0.004) == -86.1


def test_a_maximum_far_from_every_mode_is_a_peak(printed):
    """Resonances sit near the coupled natural frequencies (Gürgöze's roots, in the file's header); a
    station's maximum between two modes is a peak (w(3L/4) at 30.198 rad/s, between 22.05 and 61.70)."""
    answer, tables = printed
    roots = (3.06684875, 3.83410730, 22.0475074, 61.7017670)
    rows = tables["peaks"].rows
    for name, kind, omega, *_ in rows:
        if kind == "resonance" and omega is not None and omega < 70:
            assert min(abs(omega - w) / w for w in roots) < 0.1, (name, omega)
    far = [r for r in rows if r[0] == "w(3L/4)" and r[2] is not None and 29 < r[2] < 31]
    assert [r[1] for r in far] == ["peak"]
