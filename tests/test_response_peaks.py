"""A lumped system's refined peaks (``vibcalc response``) print only the digits their error bounds support,
and the same digits whatever ``--points`` (once the grid finds the peak): every printed digit against an
independent truth — the one-DOF closed forms (peak ω_n√(1 − 2ζ²), its amplitude and lag; the base-excited
transmissibility's maximum), and for two DOF an mpmath solve of (K − ω²M + iωC)X = F at 40 digits with
findroot on d|Xⱼ|²/dω (mpmath's own numerical derivative)."""

import math
from pathlib import Path

import mpmath as mp
import pytest
from test_response import DAMPED
from test_response_digits import right, right_angle

from vibcalc.answers.response import forced_response
from vibcalc.lang.build import load

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"
TMD = """title: Tuned mass damper, Den Hartog optimum (mu = 0.05)
coordinates: x, xa
parameters: m = 1, k = 100, ma = 0.05, ka = 4.5351473922902494, ca = 0.1212069124319385, F0 = 1, w = 10
mass m at x
mass ma at xa
spring k stretch x
spring ka stretch xa - x
damper ca rate xa' - x'
force F0*cos(w*t) on x
"""


def answer(text: str, points: int | None = None):
    return forced_response(load(text), points=points)


def peak_rows(text: str, points: int | None = None) -> tuple:
    tables = {getattr(block, "key", None): block for block in answer(text, points).blocks("rad/s")}
    return tables["peaks"].rows


def check_row(row, omega: float, amplitude: float, phase: float | None, least: int = 9) -> None:
    """Every printed digit of one peak row right, and not a vacuous few of them: ω to ``least`` digits at
    least (a phase None: not checked)."""
    name, _, w, f, a, p, _ = row
    assert right(w, omega), (name, w, omega)
    assert right(f, omega / (2 * math.pi)), (name, f, omega / (2 * math.pi))
    assert right(a, amplitude), (name, a, amplitude)
    assert phase is None or right_angle(p, phase), (name, p, phase)
    assert w.digits >= least and a.digits >= least and (phase is None or p.digits >= least), row


def exact_peak(M, C, K, F, j: int, start: float) -> tuple[float, float, float]:
    """ω where d|Xⱼ|²/dω = 0 near ``start``, |Xⱼ| and its lag −arg Xⱼ (degrees) there, at 40 digits."""
    with mp.workdps(40):
        M, C, K, F = (mp.matrix(A) for A in (M, C, K, F))

        def X(w):
            return mp.lu_solve(K - w**2 * M + 1j * w * C, F)[j]

        w = mp.findroot(lambda w: mp.diff(lambda v: abs(X(v)) ** 2, w), mp.mpf(start))
        x = X(w)
        return float(w), float(abs(x)), float(-mp.degrees(mp.arg(x)))


def tmd_matrices():
    ma, ka, ca = mp.mpf("0.05"), mp.mpf("4.5351473922902494"), mp.mpf("0.1212069124319385")
    return [[1, 0], [0, ma]], [[ca, -ca], [-ca, ca]], [[100 + ka, -ka], [-ka, ka]], [1, 0]


def absorber_matrices():
    m, k, c, ma, ka = 2, 800, 4, mp.mpf("0.2"), 80
    return [[m, 0], [0, ma]], [[c, 0], [0, 0]], [[k + ka, -ka], [-ka, ka]], [10, 0]


def test_one_dof_peak_against_the_closed_forms():
    m, k, c, F0 = 2.0, 800.0, 8.0, 10.0  # the teacher's oscillator (F0 = 5 there)
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    omega = wn * math.sqrt(1 - 2 * zeta**2)
    amplitude = F0 / k / (2 * zeta * math.sqrt(1 - zeta**2))
    phase = math.degrees(math.atan2(c * omega, k - m * omega**2))
    (row,) = peak_rows(DAMPED)
    check_row(row, omega, amplitude, phase)
    # the teacher's file: 19.79898989 and 84.23181916 were printed for 19.7989898732 and 84.2318188138
    assert f"{row[2]:.10g}" != "19.79898989" and f"{row[5]:.10g}" != "84.23181916"


def test_tuned_mass_damper_peaks_against_an_mpmath_solve():
    rows = peak_rows(TMD)
    kinds = [(r[0], r[1]) for r in rows]  # x's dip between its two equal peaks is a minimum, checked too
    assert kinds == [("x", "resonance"), ("x", "minimum"), ("x", "resonance"), ("xa", "resonance")], kinds
    for row in rows:
        j = ("x", "xa").index(row[0])
        check_row(row, *exact_peak(*tmd_matrices(), j, float(row[2])))


def test_absorber_peaks_and_its_exact_anti_resonance():
    text = (PROBLEMS / "vibration-absorber.txt").read_text()
    rows = peak_rows(text)
    kinds = [(r[0], r[1]) for r in rows]
    assert ("x", "anti-resonance") in kinds and kinds.count(("xa", "resonance")) == 2, kinds
    for row in rows:
        if row[1] == "anti-resonance":  # X₁ = F₀(ka − ma ω²)/det = 0 at ω = √(ka/ma) = 20: no phase there
            name, _, w, f, a, p, _ = row
            assert right(w, 20.0) and w.digits >= 9 and right(f, 20.0 / (2 * math.pi)), row
            assert a == 0.0 and p is None, row
        else:
            j = ("x", "xa").index(row[0])
            check_row(row, *exact_peak(*absorber_matrices(), j, float(row[2])))
    # as printed: ω = 20 to the ten digits its bound supports, f = 20/2π, the amplitude 0, no lag
    from vibcalc.render import RenderOptions, render

    lines = render(answer(text), "plain", RenderOptions()).splitlines()
    f = f"{20 / (2 * math.pi):.10g}"
    assert f"x anti-resonance 20.00000000 {f} 0 - -" in lines


def test_base_excited_peak_against_the_transmissibility_closed_form():
    text = (PROBLEMS / "base-excited-oscillator.txt").read_text()
    m, k, c, Y = 1.0, 100.0, 2.0, 0.01
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    # d/dω of T² = (k² + (cω)²)/((k − mω²)² + (cω)²) vanishes at ω_n √(√(1 + 8ζ²) − 1)/(2ζ) (Rao, sec. 3.6)
    omega = wn * math.sqrt(math.sqrt(1 + 8 * zeta**2) - 1) / (2 * zeta)
    T = math.sqrt((k**2 + (c * omega) ** 2) / ((k - m * omega**2) ** 2 + (c * omega) ** 2))
    # X = Y (k + icω)/(k − mω² + icω): its lag behind the support's cos(ωt)
    phase = math.degrees(math.atan2(c * omega, k - m * omega**2) - math.atan2(c * omega, k))
    (row,) = peak_rows(text)
    check_row(row, omega, Y * T, phase)


@pytest.mark.parametrize("text", [TMD, (PROBLEMS / "vibration-absorber.txt").read_text()], ids=["tmd", "absorber"])
def test_the_printed_peaks_do_not_depend_on_the_points(text):
    rows = peak_rows(text)
    for points in (10, 30, 50, 60, 100, 200, 1000):  # 50 lost one of the two x resonances of the tuned mass damper
        assert peak_rows(text, points) == rows, points


def test_the_json_keeps_every_digit_and_bounds_that_hold_the_truth():
    peaks = answer(TMD).sections("rad/s")["response"]["peaks"]
    for p in peaks:
        omega, amplitude, phase = exact_peak(*tmd_matrices(), ("x", "xa").index(p["coordinate"]), p["omega_rad_s"])
        assert 0 < p["omega_error_rad_s"] < 1e-9 * omega and abs(p["omega_rad_s"] - omega) <= p["omega_error_rad_s"]
        assert 0 < p["amplitude_error"] < 1e-9 * amplitude and abs(p["amplitude"] - amplitude) <= p["amplitude_error"]
        assert 0 < p["phase_error_deg"] < 1e-7 and abs(p["phase_deg"] - phase) <= p["phase_error_deg"]


NEWFOUND = """coordinates: x1, x2
parameters: m1 = 10, m2 = 1, k1 = 4000, k2 = 350, c2 = 3, F0 = 50, w = 19
mass m1 at x1
mass m2 at x2
spring k1 stretch x1
spring k2 stretch x2 - x1
damper c2 rate x2' - x1'
force F0*cos(w*t) on x1
"""


def newfound_matrices(c2):
    c2 = mp.mpf(c2)
    return [[10, 0], [0, 1]], [[c2, -c2], [-c2, c2]], [[4350, -350], [-350, 350]], [50, 0]


@pytest.mark.parametrize("c2", ["3", "0.3"])
def test_a_damped_minimum_is_listed_beside_the_maxima(c2):
    # a new user's absorber: x1's dip near √(k2/m2) and x2's between the modes were left out once damped
    rows = peak_rows(NEWFOUND.replace("c2 = 3", f"c2 = {c2}"))
    kinds = [(r[0], r[1]) for r in rows]
    assert kinds == [
        ("x1", "resonance"),
        ("x1", "minimum"),
        ("x1", "resonance"),
        ("x2", "resonance"),
        ("x2", "minimum"),
        ("x2", "resonance"),
    ], kinds
    for row in rows:  # c2 = 0.3: x1's first resonance lag to 8 digits
        check_row(row, *exact_peak(*newfound_matrices(c2), ("x1", "x2").index(row[0]), float(row[2])), least=8)


def test_undamped_the_zero_is_an_anti_resonance_and_the_dip_between_poles_a_minimum():
    rows = peak_rows(NEWFOUND.replace("c2 = 3", "c2 = 0"))
    found = [(r[0], r[1]) for r in rows if r[1] != "resonance"]
    assert found == [("x1", "anti-resonance"), ("x2", "minimum")], found
    for row in rows:
        name, kind, w, f, a, p, _ = row
        if kind == "anti-resonance":  # X1 ∝ k2 − m2 ω² = 0 at √350
            assert right(w, math.sqrt(350.0)) and w.digits >= 9 and a == 0.0 and p is None, row
        elif kind == "minimum":  # X2 real there: a lag of ±180° exactly (one lag), printed 180
            check_row(row, *exact_peak(*newfound_matrices(0), 1, float(w)))


def test_the_json_lists_the_minima_with_bounds_that_hold_the_truth():
    peaks = answer(NEWFOUND).sections("rad/s")["response"]["peaks"]
    minima = [p for p in peaks if p["kind"] == "minimum"]
    assert [p["coordinate"] for p in minima] == ["x1", "x2"]
    for p in minima:
        omega, amplitude, _ = exact_peak(*newfound_matrices(3), ("x1", "x2").index(p["coordinate"]), p["omega_rad_s"])
        assert 0 < p["omega_error_rad_s"] < 1e-9 * omega and abs(p["omega_rad_s"] - omega) <= p["omega_error_rad_s"]
        assert 0 < p["amplitude_error"] < 1e-9 * amplitude and abs(p["amplitude"] - amplitude) <= p["amplitude_error"]


SYMMETRIC = """title: Two equal masses, three equal springs, a damper between the masses
coordinates: x1, x2
parameters: m = 1, k = 100, c = 2, F0 = 1, w = 5
mass m at x1
mass m at x2
spring k stretch x1
spring k stretch x2 - x1
spring k stretch -x2
damper c rate x2' - x1'
force F0*cos(w*t) on x1
"""


def symmetric_matrices():
    m, k, c = 1, 100, 2
    return [[m, 0], [0, m]], [[c, -c], [-c, c]], [[2 * k, -k], [-k, 2 * k]], [1, 0]


def test_a_mode_the_damper_does_not_move_is_an_unbounded_resonance():
    # the in-phase mode x1 = x2 never stretches the damper: its resonance at √(k/m) = 10 has no damping, so
    # its peak is unbounded (once left out of the table because the system as a whole is damped)
    import numpy as np

    M, C, K, F = (np.array(A, dtype=float) for A in symmetric_matrices())
    omega_n = math.sqrt(100.0)  # √(k/m), the in-phase mode's closed form

    def X(w: float):
        return np.linalg.solve(K - w**2 * M + 1j * w * C, F)

    for j in (0, 1):  # the hand-built receptance grows without bound at √(k/m): |X| ∝ 1/|ω − ω_n|
        assert abs(X(omega_n * (1 + 1e-8))[j]) > 1e6 * abs(X(0.9 * omega_n)[j])
    peaks = answer(SYMMETRIC).sections("rad/s")["response"]["peaks"]
    unbounded = [(p["coordinate"], p["omega_rad_s"]) for p in peaks if p["unbounded"]]
    assert [name for name, _ in unbounded] == ["x1", "x2"], peaks
    assert all(abs(w - omega_n) <= 1e-12 * omega_n for _, w in unbounded), unbounded
    # no finite maximum stands in for the pole, and the damped mode's resonances hold the mpmath truth
    finite = [p for p in peaks if p["kind"] == "resonance" and not p["unbounded"]]
    assert finite and all(abs(p["omega_rad_s"] - omega_n) > 0.05 * omega_n for p in finite), finite
    for p in finite:
        j = ("x1", "x2").index(p["coordinate"])
        omega, amplitude, _ = exact_peak(*symmetric_matrices(), j, p["omega_rad_s"])
        assert abs(p["omega_rad_s"] - omega) <= p["omega_error_rad_s"], (p, omega)
        assert abs(p["amplitude"] - amplitude) <= p["amplitude_error"], (p, amplitude)
    rows = peak_rows(SYMMETRIC)
    assert [(r[0], r[1], r[-1]) for r in rows if r[-1]] == [("x1", "resonance", "unbounded (undamped)")] + [
        ("x2", "resonance", "unbounded (undamped)")
    ], rows
