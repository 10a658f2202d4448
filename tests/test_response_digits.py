"""A member's ``response`` prints only the digits its error bound supports: every printed digit of the
pinned beam's steady state, peaks and curves against the exact modal series written here (modes sin nπx,
modal mass ½, ωₙ = (nπ)², cₙ = 2ζωₙ, 20 000 modes: the tail is below 1e-15), as tests/test_fe_digits.py
checks freq's."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from vibcalc.lang.build import load

BEAM = """title: forced pinned beam
parameters: EI = 1, rhoA = 1, L = 1, F0 = 1, w = 5
beam b length L EI=EI rhoA=rhoA zeta=0.02 ends pinned pinned with force F0*cos(w*t) at 0.3
"""
N = np.arange(1, 20001)
OMEGA_N = (N * math.pi) ** 2


def exact(x: float, omega, zeta: float = 0.02, a: float = 0.3):
    """w(x) of the series at each Ω of ``omega`` (complex, X̂ with w = Re(X̂ e^{iΩt}))."""
    w = np.atleast_1d(np.asarray(omega, dtype=float))[:, None]
    terms = np.sin(N * math.pi * x) * np.sin(N * math.pi * a) / (0.5 * (OMEGA_N**2 - w**2 + 2j * zeta * OMEGA_N * w))
    return terms.sum(axis=1)


def right(printed: float, truth: float) -> bool:
    """Every printed digit right: the truth rounds to it, or lies within half a unit of its last digit."""
    if printed == 0.0:
        return truth == 0.0
    digits = len(f"{abs(printed):.10e}".split("e")[0].replace(".", "").rstrip("0")) or 1
    unit = 10 ** (math.floor(math.log10(abs(printed))) - digits + 1)
    return float(f"{truth:.{digits}g}") == printed or abs(printed - truth) <= 0.5 * unit * (1 + 1e-9)


def right_angle(printed: float, truth: float) -> bool:
    """A phase printed to d decimals (d ≥ 0: whole degrees at least) is the truth rounded to d decimals,
    modulo 360° (180 and −180 are one lag)."""
    text = repr(float(printed))
    decimals = 0 if text.endswith(".0") else len(text.split(".")[1])
    off = (printed - round(truth, decimals) + 180.0) % 360.0 - 180.0
    return abs(off) < 1e-9


def lag(z) -> float:
    return -math.degrees(np.angle(z))


@pytest.fixture(scope="module")
def printed():
    from vibcalc.answers.response import member_forced_response

    answer = member_forced_response(load(BEAM))
    tables = {getattr(block, "key", None): block for block in answer.blocks("rad/s")}
    return answer, tables


def test_the_steady_state_prints_only_right_digits(printed):
    answer, tables = printed
    xs = answer.forced.stations
    rows = tables["steady_state"].rows
    for x, (name, omega, amplitude, phase) in zip(xs, rows, strict=True):
        truth = exact(x, omega)[0]
        assert right(amplitude, abs(truth)), (name, amplitude, abs(truth))
        assert right_angle(phase, lag(truth)), (name, phase, lag(truth))
    # the file's issue: 0.01712124791 was printed where the series gives 0.017121249072
    assert f"{rows[0][2]:.10g}" != "0.01712124791"


def test_the_peaks_print_only_right_digits(printed):
    answer, tables = printed
    names = answer.response.coordinates
    for name, kind, omega, f, amplitude, phase, _ in tables["peaks"].rows:
        x = answer.forced.stations[names.index(name)]
        sign = 1.0 if kind in ("anti-resonance", "minimum") else -1.0  # a resonance or a peak: a maximum
        # about the printed ω, wider than its last digit (±0.5 % of a printed 250 missed the peak at 247.0)
        unit = 10.0 ** (math.floor(math.log10(omega)) - len(repr(omega).replace(".", "").strip("0")) + 1)
        reach = max(5e-3 * omega, unit)
        found = minimize_scalar(
            lambda w, x=x, sign=sign: sign * abs(exact(x, w)[0]),
            bounds=(omega - reach, omega + reach),
            method="bounded",
            options={"xatol": 1e-13 * omega},
        )
        assert right(omega, found.x), (name, kind, omega, found.x)
        assert right(f, found.x / (2 * math.pi)), (name, kind, f)
        assert right(amplitude, abs(exact(x, found.x)[0])), (name, kind, amplitude)
        assert phase is None or right_angle(phase, lag(exact(x, found.x)[0])), (name, kind, phase)


def test_the_curves_print_only_right_digits(printed):
    answer, tables = printed
    rows = tables["response"].rows
    omega = np.array([row[0] for row in rows])
    for j, x in enumerate(answer.forced.stations):
        truth = exact(x, omega)
        for row, z in zip(rows, truth, strict=True):
            amplitude, phase = row[2 + 2 * j], row[3 + 2 * j]  # None: not even a digit supported ("-")
            assert amplitude is None or right(amplitude, abs(z)), (x, row[0], amplitude, abs(z))
            assert phase is None or right_angle(phase, lag(z)), (x, row[0], phase, lag(z))
        # "-" only where the modal round-off floor (of the station's largest) exceeds a high-frequency amplitude
        assert sum(row[2 + 2 * j] is None for row in rows) < len(rows) / 4


def test_the_json_keeps_every_digit_and_the_bounds(printed):
    answer, _ = printed
    data = answer.to_dict()
    member = data["response"]["member"]
    bounds = member["error_bounds"]
    x = answer.forced.stations[0]
    truth = abs(exact(x, 5.0)[0])
    amplitude = data["response"]["at_forcing"]["amplitude"]["w(L/4)"]
    assert amplitude == answer.response.forcing.amplitude[0]  # every digit, unrounded
    assert abs(amplitude - truth) <= bounds["steady_state"][0]["amplitude"]
    assert len(bounds["amplitude"]) == len(answer.response.coordinates)
    assert len(bounds["peaks"]) == len(answer.response.peaks)


def test_the_plain_table_prints_the_rounded_numbers(tmp_path):
    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "beam.txt"
    path.write_text(BEAM, encoding="utf-8")
    out = CliRunner().invoke(app, ["response", str(path), "-f", "plain"])
    assert out.exit_code == 0, out.output
    line = next(row for row in out.stdout.splitlines() if row.startswith("w(L/4) 5 "))
    amplitude = float(line.split()[2])
    assert right(amplitude, abs(exact(0.25, 5.0)[0])) and len(line.split()[2]) < len("0.01712124791")


def test_the_shared_models_frequencies_are_the_rayleigh_quotients():
    """The model of response, simulate and verify: its ωₙ above (nπ)² (a Ritz model) and within the element
    error, not the dense eigensolver's ε·λ_max (ω₁ of 128 elements was 2.2e-8 high; the element error 2.5e-10)."""
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.analysis.continuum.discrete import discretised

    model = discretised(analyse_problem(load(BEAM)), [0.25, 0.3, 0.5, 0.75], 128)
    for n in range(1, 4):
        truth = (n * math.pi) ** 2
        assert 0 <= model.omegas[n - 1] / truth - 1 < 2e-9 * n**4, (n, model.omegas[n - 1] / truth - 1)
