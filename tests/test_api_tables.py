"""The API for scientific Python (issue 25, point 7): every number of the JSON as a read-only numpy array,
the tables as pandas DataFrames, the linear system as a scipy StateSpace (its eigenvalues against A built
here by hand from M, C, G, K), the CLI's option names, and the notebook's HTML (parsed)."""

from __future__ import annotations

import math
import sys
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import vibcalc
from vibcalc.tables import MODE_COLUMNS

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"


def _load(name: str) -> vibcalc.Problem:
    return vibcalc.load(PROBLEMS / f"{name}.txt")


def _json_number(value):
    return math.nan if value is None else value


def _equal(array, numbers) -> None:
    """An array against the JSON's list (null: a non-finite number in the array)."""
    array = np.asarray(array)
    expected = np.asarray([_json_number(v) for v in numbers], dtype=array.dtype)
    assert array.shape == expected.shape
    finite = np.isfinite(expected)
    assert np.array_equal(array[finite], expected[finite])
    assert not np.isfinite(array[~finite]).any()


# ---- everything the JSON carries ----------------------------------------------------------------


@pytest.mark.parametrize(
    "name", ["damped-two-dof", "damped-oscillator", "gyroscopic-stabilised", "two-mass-three-springs", "pulley"]
)
def test_every_mode_number_is_the_jsons(name):
    result = _load(name).modes()
    data = result.to_dict()
    assert result.mode_coordinates == tuple(data["mode_coordinates"])
    for mode, entry in zip(result.modes, data["modes"], strict=True):
        for field in (*MODE_COLUMNS[2:],):
            got = getattr(mode, field)
            assert (got is None and entry[field] is None) or got == entry[field], field
        s = np.array([complex(z["re"], z["im"]) for z in entry["eigenvalues_per_s"]])
        assert isinstance(mode.eigenvalues, np.ndarray) and mode.eigenvalues.dtype == complex
        assert np.array_equal(mode.eigenvalues, s)
        for field in ("shape", "shape_mass_normalised"):
            if entry[field] is None:
                assert getattr(mode, field) is None
            else:
                _equal(getattr(mode, field), entry[field])
        for field in ("closed_form", "growth_rate_closed_form", "omega_squared", "zeta_closed_form"):
            assert (getattr(mode, field) is None) == (entry[field] is None), field
        assert (mode.shape_closed_form is None) == (entry["shape_closed_form"] is None)
        if mode.shape_closed_form is not None:
            assert mode.shape_closed_form.shape == (len(entry["shape_closed_form"]), 1)
    for array, field in (
        (result.frequencies, "omega_rad_s"),
        (result.frequencies_hz, "f_hz"),
        (result.frequencies_rpm, "rpm"),
        (result.omega_n, "omega_n_rad_s"),
        (result.zeta, "zeta"),
    ):
        _equal(array, [entry[field] for entry in data["modes"]])
    every = [complex(z["re"], z["im"]) for entry in data["modes"] for z in entry["eigenvalues_per_s"]]
    assert np.array_equal(result.eigenvalues, np.array(every))


def test_the_closed_forms_of_zeta_and_the_shapes_are_the_textbooks():
    m, k, c = sp.symbols("m k c", positive=True)
    mode = _load("damped-oscillator").modes().modes[0]
    names = {s.name: s for s in mode.zeta_closed_form.free_symbols}
    by_hand = c / (2 * sp.sqrt(k * m))  # ζ = c / (2√(km))
    assert sp.simplify(mode.zeta_closed_form.subs({names["c"]: c, names["k"]: k, names["m"]: m}) - by_hand) == 0
    # two equal masses between three equal springs: the shapes (1, 1) and (1, −1)
    shapes = [tuple(md.shape_closed_form) for md in _load("two-mass-three-springs").modes().modes]
    assert shapes == [(1, 1), (1, -1)]


def test_the_arrays_are_read_only_and_the_result_stays_as_built():
    result = _load("damped-two-dof").modes()
    stiffness = result.matrices.arrays()["stiffness"]
    for array in (result.frequencies, result.modes[0].shape, result.modes[0].eigenvalues, result.damp().wn, stiffness):
        with pytest.raises(ValueError):
            array[0] = 0
    response = _load("vibration-absorber").response(points=20).response
    with pytest.raises(ValueError):
        response.amplitude[0, 0] = 1.0
    sweep = _load("gyroscopic-stabilised").sweep("Omega=0:3:0.5")
    with pytest.raises(ValueError):
        sweep.sweep.omega[0, 0] = 1.0
    assert sweep.to_dict()["sweep"]["points"]["omega_rad_s"][0] == [1.0, math.sqrt(2)]


def test_response_arrays_are_the_jsons():
    result = _load("vibration-absorber").response(points=30)
    data = result.to_dict()["response"]
    r = result.response
    _equal(r.omega_rad_s, data["omega_rad_s"])
    _equal(r.f_hz, data["f_hz"])
    _equal(r.natural_frequencies_rad_s, data["natural_frequencies_rad_s"])
    assert r.amplitude.shape == (2, 30) and r.coordinates == tuple(data["coordinates"])
    for j, name in enumerate(r.coordinates):
        _equal(r.amplitude[j], data["curves"][name]["amplitude"])
        _equal(r.phase_deg[j], data["curves"][name]["phase_deg"])
    at = data["at_forcing"]
    assert r.forcing.omega_rad_s == at["omega_rad_s"] and r.forcing.f_hz == at["f_hz"]
    _equal(r.forcing.amplitude, [at["amplitude"][name] for name in r.coordinates])
    _equal(r.forcing.phase_deg, [at["phase_deg"][name] for name in r.coordinates])
    assert [(p.coordinate, p.kind, p.omega) for p in r.peaks] == [
        (p["coordinate"], p["kind"], p["omega_rad_s"]) for p in data["peaks"]
    ]


def test_simulate_arrays_are_the_jsons():
    result = _load("double-pendulum").simulate(until=1, every=0.25)
    data = result.to_dict()["simulation"]
    t = result.time_response
    _equal(t.times_s, data["times_s"])
    assert t.positions.shape == (5, 2) and t.velocities.shape == (5, 2)
    for row, expected in zip(t.positions, data["positions"], strict=True):
        _equal(row, expected)
    for row, expected in zip(t.velocities, data["velocities"], strict=True):
        _equal(row, expected)
    _equal(t.energy, data["energy"])
    _equal(t.initial_positions, [data["initial_positions"][q] for q in t.coordinates])
    assert t.energy_drift == data["energy_drift"] and t.evaluations == data["evaluations"]
    for errors, name in ((t.position_errors, "positions"), (t.velocity_errors, "velocities")):
        assert errors.shape == (5, 2)
        for row, expected in zip(errors, data["error_bounds"][name], strict=True):
            _equal(row, expected)


# ---- the damp table and the state space --------------------------------------------------------


def _two_dof_by_hand():
    """damped-two-dof.txt: wall - k - m1 - k - m2, a damper c from m1 to the ground (m = 1, k = 100, c = 1)."""
    m, k, c = 1.0, 100.0, 1.0
    M = np.diag([m, m])
    K = np.array([[2 * k, -k], [-k, k]])
    C = np.array([[c, 0.0], [0.0, 0.0]])
    return M, C, np.zeros((2, 2)), K


def _rotating_by_hand():
    """gyroscopic-stabilised.txt: a mass m in a frame turning at Ω, springs kx, ky (m = 1, kx = 1, ky = 2, Ω = 3):
    M = mI, G = 2mΩ·[[0, −1], [1, 0]] (its sign does not change the eigenvalues), K = diag(kx − mΩ², ky − mΩ²)."""
    m, kx, ky, w = 1.0, 1.0, 2.0, 3.0
    return (
        np.eye(2) * m,
        np.zeros((2, 2)),
        2 * m * w * np.array([[0.0, -1.0], [1.0, 0.0]]),
        np.diag([kx - m * w**2, ky - m * w**2]),
    )


def _state_matrix(M, C, G, K):
    n = len(M)
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ (C + G)]])


def _sorted(values):
    return np.array(sorted(np.asarray(values, dtype=complex), key=lambda z: (round(z.real, 9), round(z.imag, 9))))


@pytest.mark.parametrize(
    ("name", "by_hand"), [("damped-two-dof", _two_dof_by_hand), ("gyroscopic-stabilised", _rotating_by_hand)]
)
def test_statespace_eigenvalues_are_those_of_a_built_by_hand(name, by_hand):
    from scipy import signal

    result = _load(name).freq()
    system = result.to_statespace()
    assert isinstance(system, signal.StateSpace)
    M, C, G, K = by_hand()
    expected = _sorted(np.linalg.eigvals(_state_matrix(M, C, G, K)))
    assert np.allclose(_sorted(np.linalg.eigvals(system.A)), expected, rtol=1e-10, atol=1e-12)
    assert np.allclose(_sorted(result.eigenvalues), expected, rtol=1e-9, atol=1e-12)
    # a unit force on the first coordinate accelerates it by M⁻¹: B = [[0], [M⁻¹]], outputs the whole state
    assert np.allclose(system.B, np.vstack([np.zeros((2, 2)), np.linalg.inv(M)]))
    assert np.array_equal(system.C, np.eye(4)) and np.array_equal(system.D, np.zeros((4, 2)))
    q = result.matrices.coordinates
    assert system.state_names == system.output_names == (*q, *(f"{x}'" for x in q))
    assert system.input_names == tuple(f"Q_{x}" for x in q)


def test_a_static_force_through_the_statespace_gives_the_static_deflection():
    # the DC gain −C A⁻¹ B + D from Q_x2 to x2 of the damped chain is (K⁻¹)₂₂ = 2/k, as K built by hand says
    system = _load("damped-two-dof").freq().to_statespace()
    gain = -system.C @ np.linalg.solve(system.A, system.B) + system.D
    _, _, _, K = _two_dof_by_hand()
    assert np.allclose(gain[:2], np.linalg.inv(K), rtol=1e-12) and gain[1, 1] == pytest.approx(2 / 100, rel=1e-12)
    assert np.allclose(gain[2:], 0.0, atol=1e-12)  # at rest: no velocity


def test_damp_is_the_table_of_poles():
    result = _load("damped-two-dof").freq()
    wn, zeta, poles = result.damp()
    M, C, G, K = _two_dof_by_hand()
    s = np.linalg.eigvals(_state_matrix(M, C, G, K))
    assert np.allclose(_sorted(poles), _sorted(s), rtol=1e-10)
    assert np.allclose(wn, np.abs(poles)) and np.allclose(zeta, -poles.real / np.abs(poles))
    table = result.damp()
    for mode in result.modes:  # each pair: the mode's |s| and ζ
        mine = table.mode == mode.index
        assert np.allclose(table.wn[mine], mode.eigenvalue_modulus_rad_s, rtol=1e-12)
        assert np.allclose(table.zeta[mine], mode.zeta, rtol=1e-9)


def test_statespace_refuses_what_has_no_numbers_or_no_inertia():
    with pytest.raises(vibcalc.PhysicsError, match="need a value"):
        vibcalc.parse("coordinates: x\nparameters: m, k\nmass m at x\nspring k stretch x").freq().to_statespace()
    with pytest.raises(vibcalc.PhysicsError, match="no linearized"):
        _load("pulley").check().to_statespace()


# ---- pandas --------------------------------------------------------------------------------------


def test_to_pandas_modes_has_the_documented_columns_and_the_jsons_numbers():
    result = _load("damped-two-dof").modes()
    frame = result.to_pandas()
    documented = [
        "index",
        "kind",
        "omega_rad_s",
        "f_hz",
        "rpm",
        "period_s",
        "zeta",
        "omega_d_rad_s",
        "growth_rate_per_s",
        "omega_n_rad_s",
        "eigenvalue_modulus_rad_s",
        "time_constant_s",
        "shape[x1]",
        "shape[x2]",
        "phase_deg[x1]",  # the damper makes C non-proportional: the shapes' entries are not in phase
        "phase_deg[x2]",
    ]
    assert list(frame.columns) == documented
    data = result.to_dict()["modes"]
    for column in documented[2:12]:
        _equal(frame[column].to_numpy(), [entry[column] for entry in data])
    _equal(frame["shape[x2]"].to_numpy(), [entry["shape"][1] for entry in data])
    _equal(frame["phase_deg[x2]"].to_numpy(), [entry["shape_phase_deg"][1] for entry in data])
    assert list(frame["kind"]) == [entry["kind"] for entry in data]
    damp = result.damp().to_pandas()
    assert list(damp.columns) == ["mode", "s", "wn_rad_s", "zeta"] and len(damp) == 4


def test_to_pandas_response_sweep_simulate_columns():
    response = _load("vibration-absorber").response(points=12)
    frame = response.to_pandas()
    assert list(frame.columns) == [
        "omega_rad_s",
        "f_hz",
        "amplitude[x]",
        "phase_deg[x]",
        "amplitude[xa]",
        "phase_deg[xa]",
    ]
    _equal(frame["amplitude[xa]"].to_numpy(), response.to_dict()["response"]["curves"]["xa"]["amplitude"])
    sweep = _load("gyroscopic-stabilised").sweep("Omega=0:3:0.5").to_pandas()
    assert list(sweep.columns) == [
        "Omega",
        "equilibrium[x]",
        "equilibrium[y]",
        "omega_rad_s[1]",
        "omega_rad_s[2]",
        "zeta[1]",
        "zeta[2]",
        "growth_rate_per_s[1]",
        "growth_rate_per_s[2]",
        "stable",
    ]
    assert len(sweep) == 7 and sweep["omega_rad_s[2]"].iloc[0] == math.sqrt(2)
    motion = _load("simple-pendulum").simulate(until=1, every=0.5)
    frame = motion.to_pandas()
    assert list(frame.columns) == ["time_s", "theta", "theta'", "energy"]
    _equal(frame["theta"].to_numpy(), [row[0] for row in motion.to_dict()["simulation"]["positions"]])


def test_to_pandas_says_how_to_get_pandas_when_it_is_missing(monkeypatch):
    result = _load("two-mass-three-springs").freq()
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    with pytest.raises(ModuleNotFoundError, match=r"vibcalc\[pandas\]"):
        result.to_pandas()


def test_to_pandas_refuses_a_result_without_a_table():
    with pytest.raises(vibcalc.UsageError, match="no table"):
        _load("pulley").check().to_pandas()


# ---- the CLI's names, the ecosystem's names -----------------------------------------------------


def test_the_clis_option_names_work_in_python():
    p = _load("pulley")
    assert p.derive(show_steps=True).to_dict() == p.derive(steps=True).to_dict()
    assert "steps" in p.derive(show_steps=True).to_dict() and "steps" not in p.derive().to_dict()
    with pytest.raises(vibcalc.UsageError, match="one option"):
        p.derive(show_steps=True, steps=False)
    absorber = _load("vibration-absorber")
    a = absorber.response(from_=5, to=50, points=20).to_dict()
    assert a == absorber.response(start=5, stop=50, points=20).to_dict()
    assert a["response"]["omega_rad_s"][0] == 5 and a["response"]["omega_rad_s"][-1] == pytest.approx(50)
    assert absorber.forced_response(from_=5, to=50, points=20).to_dict() == a
    with pytest.raises(vibcalc.UsageError):
        absorber.response(from_=5, start=6)


# ---- the notebook's HTML -----------------------------------------------------------------------

VOID = {"meta", "br", "hr", "img", "input", "link", "col", "area", "base", "source", "wbr", "mspace", "mprescripts"}


class _Balance(HTMLParser):
    """An HTML parse that fails on a tag closed that was not open, or one left open."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.open: list[str] = []
        self.seen: set[str] = set()

    def handle_starttag(self, tag, attrs):
        self.seen.add(tag)
        if tag not in VOID:
            self.open.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.seen.add(tag)

    def handle_endtag(self, tag):
        assert self.open and self.open[-1] == tag, (tag, self.open[-3:])
        self.open.pop()


def _parsed(page: str) -> set[str]:
    balance = _Balance()
    balance.feed(page)
    balance.close()
    assert not balance.open
    ET.fromstring(page)  # well-formed as XML too: every tag closed, every attribute quoted, entities escaped
    return balance.seen


def test_repr_html_is_the_html_pages_content_and_parses():
    text = (PROBLEMS / "pulley.txt").read_text(encoding="utf-8").replace("title: Pulley", "title: <b>&</b> Pulley")
    problem = vibcalc.parse(text, name="pulley.txt")
    page = problem._repr_html_()
    tags = _parsed(page)
    assert page.startswith('<div class="vibcalc">') and "<html" not in page and "<script" not in page
    assert "&lt;b&gt;&amp;&lt;/b&gt; Pulley" in page and "h1" in tags
    freq = problem.freq()._repr_html_()
    tags = _parsed(freq)
    assert {"table", "math"} <= tags and "14.1421" in freq
    for result in (_load("damped-two-dof").modes(), _load("vibration-absorber").response(points=12)):
        assert "math" in _parsed(result._repr_html_())


def test_nonlinear_response_arrays_are_the_json_numbers_and_read_only():
    result = vibcalc.load(PROBLEMS / "duffing-forced-hardening.txt").response(nonlinear=True, points=40)
    curve, points = result.nonlinear_response, result.to_dict()["nonlinear_response"]["points"]
    assert isinstance(curve.omega, np.ndarray) and curve.amplitude.shape == (1, len(points))
    assert curve.omega == pytest.approx([p["omega_rad_s"] for p in points], rel=1e-15)
    assert curve.amplitude[0] == pytest.approx([p["amplitude"]["x"] for p in points], rel=1e-15)
    assert curve.multiplier == pytest.approx([p["largest_multiplier"] for p in points], rel=1e-15)
    assert list(curve.stable) == [p["stable"] for p in points]
    assert np.array_equal(curve.coefficients[:, 0, :], np.array([p["harmonics"]["x"] for p in points]))
    with pytest.raises(ValueError):
        curve.omega[0] = 1.0
