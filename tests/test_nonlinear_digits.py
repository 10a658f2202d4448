"""Every digit `response --nonlinear` prints against the exact periodic response, not the truncation to H
harmonics: shooting on the period map with solve_ivp (DOP853, rtol 1e-13; tests/reference/duffing.py) at
frequencies along the curve (both branches of the overhang) and at the folds, for the hardening and the
softening forced Duffing oscillators. A printed number must be the exact one rounded to the digits it shows
(within half a unit of its last one): the 5-harmonic balance's up fold of the hardening spring printed
2.211935389, the periodic orbit's is 2.2119353170."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from reference import duffing

from vibcalc.answers import nonlinear_forced_response
from vibcalc.answers.nonlinear_response import RESIDUAL_WARNING
from vibcalc.lang.build import load
from vibcalc.render.text import cell_text

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
CASES = {  # the file, its (m, k, k3, c, F0), the softening spring's k3 with its sign
    "duffing-forced-hardening.txt": (1.0, 1.0, 1.0, 0.1, 0.5),
    "duffing-forced-softening.txt": (1.0, 1.0, -0.1, 0.05, 0.1),
}


def _printed(column, value) -> str:
    return cell_text(column, value, digits=max(column.digits, 10))  # the plain table's text, as printed


def _rounded_from(printed: str, exact: float) -> bool:
    """Whether ``printed`` is ``exact`` rounded to the digits it shows (within half a unit of its last one)."""
    mantissa, _, exponent = printed.lstrip("-").partition("e")
    decimals = (len(mantissa.split(".")[1]) if "." in mantissa else 0) - int(exponent or 0)
    return abs(float(printed) - exact) <= 0.5 * 10.0**-decimals * (1 + 1e-9)


def _significant(printed: str) -> int:
    return len(printed.lstrip("-").split("e")[0].replace(".", "").lstrip("0"))


def _tables(answer):
    blocks = {getattr(b, "key", None): b for b in answer.blocks("rad/s")}
    return blocks["folds"], blocks["nonlinear_response"]


def _column(table, key):
    return next(i for i, c in enumerate(table.columns) if c.key == key)


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_printed_digit_of_the_curve_and_its_folds_is_the_periodic_orbits(name: str) -> None:
    parameters = CASES[name]
    answer = nonlinear_forced_response(load((PROBLEMS / name).read_text(encoding="utf-8"), name))
    curve = answer.nonlinear
    folds, table = _tables(answer)
    wrong = []

    def check(what, column, value, exact, least):
        printed = _printed(column, value)
        if printed == "-" or not _rounded_from(printed, exact) or _significant(printed) < least:
            wrong.append((what, printed, f"{exact:.12g}"))

    iw, ia, ip = (_column(table, key) for key in ("omega_rad_s", "amplitude_x", "phase_x_deg"))
    fold_omegas = [f.omega for f in curve.folds]
    count = len(table.rows)
    # the points: spread along the curve (both branches of the overhang), and the two on either side of each fold
    picks = set(range(0, count, max(1, count // 9))) | {count - 1}
    for f in fold_omegas:
        k = curve.omega.index(f)
        picks |= {k - 1, k + 1}
    for k in sorted(picks):
        # the fold's own row is checked below; past the residual warning the softening spring's branches climb
        # to the separatrix, where single shooting does not converge on orbits so unstable (|μ| up to 75)
        if curve.omega[k] in fold_omegas or curve.residual[k] > RESIDUAL_WARNING:
            continue
        row = table.rows[k]
        assert float(_printed(table.columns[iw], row[iw])) == pytest.approx(curve.omega[k], rel=1e-9)
        amplitude, phase, _ = duffing.periodic_orbit(curve.omega[k], curve.coefficients[k][0], *parameters)
        check(("amplitude", curve.omega[k]), table.columns[ia], row[ia], amplitude, 4)
        check(("phase", curve.omega[k]), table.columns[ip], row[ip], phase, 3)
    fw, fa, fl = (_column(folds, key) for key in ("omega_rad_s", "amplitude_x", "lands_x"))
    assert len(folds.rows) == len(curve.folds) >= 1
    for f, row in zip(curve.folds, folds.rows, strict=True):
        omega, amplitude = duffing.periodic_fold_amplitude(f.omega, f.amplitude[0], *parameters)
        check(("fold omega", f.sweep), folds.columns[fw], row[fw], omega, 6)
        check(("fold amplitude", f.sweep), folds.columns[fa], row[fa], amplitude, 4)
        if f.lands is not None:  # the other stable branch at the fold: start from its nearest point on the curve
            k = min(
                (j for j in range(count) if curve.stable[j]),
                key=lambda j: abs(curve.omega[j] - f.omega) + abs(curve.amplitude[0][j] - f.lands[0]),
            )
            lands, _, _ = duffing.periodic_orbit(omega, curve.coefficients[k][0], *parameters)
            check(("lands", f.sweep), folds.columns[fl], row[fl], lands, 4)
        k = curve.omega.index(f.omega)  # the fold's own row of the curve
        check(("fold's row amplitude", f.sweep), table.columns[ia], table.rows[k][ia], amplitude, 4)
    assert not wrong


def test_the_bounds_hold_and_are_in_the_json() -> None:
    """The JSON keeps the 5-harmonic numbers and adds their bounds; the exact fold lies within them."""
    from vibcalc.answers.nonlinear_response import nonlinear_object

    name = "duffing-forced-hardening.txt"
    parameters = CASES[name]
    curve = nonlinear_forced_response(load((PROBLEMS / name).read_text(encoding="utf-8"), name)).nonlinear
    data = nonlinear_object(curve)
    for f, fold in zip(curve.folds, data["folds"], strict=True):
        omega, amplitude = duffing.periodic_fold_amplitude(f.omega, f.amplitude[0], *parameters)
        assert fold["omega_rad_s"] == f.omega
        assert abs(f.omega - omega) <= fold["omega_error_rad_s"] < 1e-5
        assert abs(f.amplitude[0] - amplitude) <= fold["amplitude_error"]["x"] < 1e-4
    for k in (0, len(curve.omega) // 3):
        point = data["points"][k]
        amplitude, phase, harmonics = duffing.periodic_orbit(curve.omega[k], curve.coefficients[k][0], *parameters)
        assert abs(point["amplitude"]["x"] - amplitude) <= point["amplitude_error"]["x"]
        assert abs(point["phase_deg"]["x"] - phase) <= point["phase_error_deg"]["x"]
        mine, bounds = point["harmonics"]["x"], point["harmonics_error"]["x"]
        assert len(bounds) == len(mine)
        assert all(abs(a - b) <= e for a, b, e in zip(mine, harmonics, bounds, strict=False))
        assert math.isfinite(point["largest_multiplier_error"])


@pytest.mark.parametrize(("F0", "guess"), [(0.1, (0.9155, 0.903, 0.4262)), (0.14, (0.8902, 0.9973, 0.3227))])
def test_softening_fold_against_an_exact_fold_condition_in_mpmath(F0: float, guess) -> None:
    """The softening spring's up fold (the bundled file, and at F0 = 0.14 where the fold's amplitude ≈ 0.997 is
    nearest a user's 0.9939) against a harmonic balance of the harmonics 1 … 7 at 25 digits with det ∂R/∂a = 0
    solved exactly (tests/reference/duffing.balance_fold; harmonics 1 … 9 change it by 1.2e-15): each printed
    digit of ω and of the amplitude right, at least eight of the amplitude."""
    name = "duffing-forced-softening.txt"
    m, k, k3, c, _ = CASES[name]
    text = (PROBLEMS / name).read_text(encoding="utf-8").replace("F0 = 0.1,", f"F0 = {F0!r},")
    answer = nonlinear_forced_response(load(text, name), start=0.8)
    folds, _ = _tables(answer)
    up = [(f, row) for f, row in zip(answer.nonlinear.folds, folds.rows, strict=True) if f.sweep == "up"]
    assert len(up) == 1
    _, row = up[0]
    omega, amplitude = duffing.balance_fold(*guess, m, k, k3, c, F0)
    fw, fa = (_column(folds, key) for key in ("omega_rad_s", "amplitude_x"))
    printed_omega, printed_amplitude = _printed(folds.columns[fw], row[fw]), _printed(folds.columns[fa], row[fa])
    assert _rounded_from(printed_omega, omega), (printed_omega, omega)
    assert _rounded_from(printed_amplitude, amplitude), (printed_amplitude, amplitude)
    assert _significant(printed_amplitude) >= 8
