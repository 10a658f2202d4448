"""``vibcalc simulate`` and ``vibcalc verify`` of a member beside lumped elements (issue 22, points 4 and 7).

The truth is a dense numpy model written here (tests/reference/beams.py's Hermite beam with the lumped mass
and spring added by hand, as tests/test_coupled_modes.py and tests/test_coupled_response.py build it)
integrated by scipy's solve_ivp; a modal damping ratio is C = MΦ diag(2ζωₙ) ΦᵀM of that model's own
mass-normalised modes, and ``response`` beside it is (K − Ω²M + iΩC)⁻¹F̂ solved here. A prediction made
wrong on purpose must fail ``verify``.
"""

from __future__ import annotations

import dataclasses
import json

import jsonschema
import numpy as np
import pytest
from conftest import load
from reference.beams import hermite_beam
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

import vibcalc
from vibcalc.errors import VibcalcError

TEXT = """coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = {m}, k = {k}, F0 = 0.2, w = 3
beam b length L EI=EI rhoA=rhoA{extra} ends {ends}
mass m at z
spring k stretch z - b(L)
"""


def dense(n: int, m: float, k: float, held: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """K and M of a beam of n Hermite elements (its first ``held`` dofs removed: 2 = clamped at x = 0) with a
    mass m on a spring k at its tip; the mass's coordinate z last."""
    K, M = hermite_beam(n)
    size = K.shape[0] + 1
    K, M = (np.pad(A, ((0, 1), (0, 1))) for A in (K, M))
    tip, z = 2 * n, size - 1
    K[np.ix_([tip, z], [tip, z])] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    M[z, z] += m
    return K[held:, held:], M[held:, held:]


def integrate(K, M, C, F, Omega, u0, v0, times) -> np.ndarray:
    """M ü + C u̇ + K u = F cos Ωt from (u0, v0), by solve_ivp (DOP853): u at the times (rows)."""
    n = len(K)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    g = np.concatenate([np.zeros(n), Minv @ F])
    sol = solve_ivp(
        lambda t, y: A @ y + g * np.cos(Omega * t),
        (0.0, times[-1]),
        np.concatenate([u0, v0]),
        method="DOP853",
        t_eval=times,
        rtol=1e-11,
        atol=1e-14,
    )
    assert sol.success
    return sol.y[:n].T


def simulate(text: str, **kw):
    from vibcalc import answers

    return answers.simulation(load(text), **kw)


def verify(text: str, **kw):
    from vibcalc import answers

    return answers.verification(load(text), **kw)


@pytest.fixture
def eight_elements(monkeypatch):
    """vibcalc's mesh made 8 elements (the model, not the method: the reference integrates it in time)."""
    from vibcalc.analysis.continuum import transient

    monkeypatch.setattr(transient, "BEAM_ELEMENTS", 8)
    return 8


def test_a_cantilever_with_a_spring_mass_released_is_the_dense_models_motion(eight_elements):
    n = eight_elements
    text = TEXT.format(m=0.5, k=20, extra="", ends="clamped free")
    answer = simulate(text, until=2.0, every=0.05, initial=("z=0.01", "w(L/2)'=0.3"))
    r = answer.time_response
    assert r.coordinates == ("w(L/4)", "w(L/2)", "w(3L/4)", "w(L)", "z")
    assert answer.motion.elements == n and answer.motion.lumped == ("z",)
    K, M = dense(n, 0.5, 20.0)
    u0 = np.zeros(len(K))
    u0[-1] = 0.01  # z alone displaced, the beam straight
    e = np.zeros(len(K))
    e[n - 2] = 1.0  # w at x = 1/2 (dof 2·4, less the two held)
    shape = np.linalg.solve(K, e)
    v0 = 0.3 * shape / shape[n - 2]  # the velocity in the static shape of a point force at L/2
    t = np.array(r.times)
    truth = integrate(K, M, np.zeros_like(K), np.zeros(len(K)), 1.0, u0, v0, t)
    rows = [2 * 2 - 2, 2 * 4 - 2, 2 * 6 - 2, 2 * 8 - 2, len(K) - 1]
    got = np.array(r.positions)
    assert np.max(np.abs(got - truth[:, rows])) < 1e-8 * np.max(np.abs(truth[:, rows]))
    assert r.conservative and r.energy_relative_drift < 1e-10


def modal_damping(K, M, zeta: float) -> np.ndarray:
    """C = MΦ diag(2ζωₙ) ΦᵀM of the model's mass-normalised modes Φ (ΦᵀMΦ = I)."""
    lam, Phi = eigh(K, M)
    return M @ Phi @ np.diag(2 * zeta * np.sqrt(lam)) @ Phi.T @ M


def test_a_modal_zeta_damps_each_coupled_mode_and_the_force_acts(eight_elements):
    n = eight_elements
    text = TEXT.format(m=0.5, k=20, extra=" zeta=0.03", ends="clamped free with force F0*cos(w*t) at L/2")
    answer = simulate(text, until=3.0, every=0.05, initial=("mode2=0.01",))
    r = answer.time_response
    K, M = dense(n, 0.5, 20.0)
    C = modal_damping(K, M, 0.03)
    F = np.zeros(len(K))
    F[n - 2] = 0.2
    lam, Phi = eigh(K, M)
    phi = Phi[:, 1]
    shown = np.r_[np.arange(0, len(K) - 1, 2), len(K) - 1]  # the displacements and z (not the slopes)
    peak = phi[shown][int(np.argmax(np.abs(phi[shown]) >= np.max(np.abs(phi[shown])) * (1 - 1e-6)))]
    u0 = 0.01 * phi / peak  # mode 2, its largest displacement (beam or z) 0.01 and positive
    t = np.array(r.times)
    truth = integrate(K, M, C, F, 3.0, u0, np.zeros(len(K)), t)
    rows = [2 * 2 - 2, 2 * 4 - 2, 2 * 6 - 2, 2 * 8 - 2, len(K) - 1]
    got = np.array(r.positions)
    assert np.max(np.abs(got - truth[:, rows])) < 1e-8 * np.max(np.abs(truth[:, rows]))
    assert not r.conservative and "each mode of the coupled model" in answer.blocks("rad/s")[-1].text


def test_the_frf_with_a_modal_zeta_beside_lumped_elements_is_the_dense_models():
    text = TEXT.format(m=0.5, k=20, extra=" zeta=0.02", ends="clamped free with force cos(w*t) at 3*L/4")
    data = vibcalc.parse(text).response().to_dict()["response"]
    assert data["coordinates"] == ["w(L/4)", "w(L/2)", "w(3L/4)", "w(L)", "z"]
    n = 128  # vibcalc's response mesh
    K, M = dense(n, 0.5, 20.0)
    C = modal_damping(K, M, 0.02)
    F = np.zeros(len(K))
    F[2 * 96 - 2] = 1.0
    rows = [2 * 32 - 2, 2 * 64 - 2, 2 * 96 - 2, 2 * 128 - 2, len(K) - 1]
    omegas = data["omega_rad_s"][::41]
    truth = np.array([np.linalg.solve(K - w * w * M + 1j * w * C, F)[rows] for w in omegas])
    for j, name in enumerate(data["coordinates"]):
        got = np.array(data["curves"][name]["amplitude"][::41])
        assert got == pytest.approx(np.abs(truth[:, j]), rel=1e-6), name


def test_zeta_with_rayleigh_damping_beside_lumped_elements_is_refused_at_the_member():
    text = TEXT.format(m=1, k=10, extra=" zeta=0.02 alpha=0.1", ends="clamped free with force cos(w*t) at L")
    with pytest.raises(VibcalcError) as caught:
        vibcalc.parse(text).response()
    assert "zeta with alpha" in caught.value.message and caught.value.span.line == 3


def test_a_free_beam_on_a_spring_mass_translates_with_it():
    """Free–free beam, its tip on a spring to a free mass: two rigid motions of the beam, both carrying z
    along (the spring unstretched). A velocity along the translation moves everything at that rate."""
    text = TEXT.format(m=0.5, k=20, extra="", ends="free free")
    answer = simulate(text, until=1.0, every=0.25, initial=("mode1'=1",))
    t = np.array(answer.time_response.times)
    w = np.array(answer.time_response.positions)
    assert answer.motion.lumped == ("z",)
    speed = w[1, 0] / t[1]
    assert speed > 0 and np.allclose(w, np.outer(t, np.full(w.shape[1], speed)), rtol=1e-9, atol=1e-12)


def test_the_cantilever_spring_mass_verifies_against_the_dense_models_frequencies():
    answer = verify(open("problems/cantilever-spring-mass.txt").read(), periods=10)
    assert answer.passed and [c.index for c in answer.checks] == [1, 2, 3, 4, 5, 6]
    lam = eigh(*dense(128, 1.0, 10.0), eigvals_only=True)
    for c in answer.checks:
        assert c.simulated == pytest.approx(np.sqrt(lam[c.index - 1]), rel=1e-6)
    assert "coupled to the lumped coordinates z" in answer.notes[-1].text


def test_a_wrong_coupled_prediction_fails(monkeypatch):
    """The second coupled mode predicted 0.5 % high: the simulated coupled model says otherwise."""
    from vibcalc.analysis.continuum import coupled

    honest = coupled.analyse_coupled

    def wrong(*args, **kwargs):
        result = honest(*args, **kwargs)
        modes = list(result.modes)
        modes[1] = dataclasses.replace(modes[1], omega=modes[1].omega * 1.005)
        return dataclasses.replace(result, modes=tuple(modes))

    monkeypatch.setattr(coupled, "analyse_coupled", wrong)
    answer = verify(open("problems/cantilever-spring-mass.txt").read(), periods=10)
    assert not answer.passed
    assert [c.passed for c in answer.checks] == [True, False, True, True, True, True]
    assert answer.checks[1].error == pytest.approx(0.005 / 1.005, rel=1e-3)


def test_the_cli_json_of_a_coupled_simulation_follows_the_schema(tmp_path):
    from importlib import resources

    from typer.testing import CliRunner

    from vibcalc.cli import app

    path = tmp_path / "p.txt"
    path.write_text(TEXT.format(m=1, k=10, extra="", ends="clamped free"))
    out = CliRunner().invoke(app, ["simulate", str(path), "--json", "--until", "0.5", "--initial", "z=0.01"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text())
    jsonschema.validate(data, schema)
    assert data["simulation"]["member"]["lumped"] == ["z"]
    assert data["simulation"]["coordinates"][-1] == "z"


LUMPED = """coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = 0.5, k = 20, c = 0.4, P = 0.3, w = 3
beam b length L EI=EI rhoA=rhoA{extra} ends clamped free
mass m at z
spring k stretch z - b(L)
{damper}force P*sin(w*t) on z
"""


def test_a_damper_and_a_force_on_the_carried_mass_give_the_dense_models_frf():
    """C has c at (z, z) and F̂ = −iP at z (P sin Ωt = Re(−iP e^{iΩt})); the beam's own β on its elements."""
    text = LUMPED.format(extra=" beta=0.001", damper="damper c rate z'\n")
    data = vibcalc.parse(text).response().to_dict()["response"]
    n = 128
    K, M = dense(n, 0.5, 20.0)
    Kb, Mb = hermite_beam(n)
    C = np.zeros_like(K)
    C[:-1, :-1] = 0.001 * Kb[2:, 2:]  # the beam's elements alone: the spring k is not the member's
    C[-1, -1] = 0.4
    F = np.zeros(len(K), dtype=complex)
    F[-1] = -0.3j
    rows = [2 * 32 - 2, 2 * 64 - 2, 2 * 96 - 2, 2 * 128 - 2, len(K) - 1]
    omegas = data["omega_rad_s"][::41]
    truth = np.array([np.linalg.solve(K - w * w * M + 1j * w * C, F)[rows] for w in omegas])
    for j, name in enumerate(data["coordinates"]):
        curve = data["curves"][name]
        assert np.array(curve["amplitude"][::41]) == pytest.approx(np.abs(truth[:, j]), rel=2e-7), name
        lag = (np.array(curve["phase_deg"][::41]) + np.degrees(np.angle(truth[:, j])) + 180.0) % 360.0 - 180.0
        assert np.max(np.abs(lag)) < 1e-5, name
    assert data["excitation"] == ["force P*sin(w*t) on z"]


def test_a_force_on_the_carried_mass_acts_in_simulate_and_a_damper_with_zeta_is_refused(eight_elements):
    n = eight_elements
    answer = simulate(LUMPED.format(extra=" zeta=0.01", damper=""), until=2.0, every=0.05, initial=("z=0.01",))
    K, M = dense(n, 0.5, 20.0)
    F = np.zeros(len(K))
    F[-1] = 0.3
    u0 = np.zeros(len(K))
    u0[-1] = 0.01
    t = np.array(answer.time_response.times)
    n_ = len(K)
    Minv = np.linalg.inv(M)
    C = modal_damping(K, M, 0.01)
    A = np.block([[np.zeros((n_, n_)), np.eye(n_)], [-Minv @ K, -Minv @ C]])
    g = np.concatenate([np.zeros(n_), Minv @ F])
    sol = solve_ivp(
        lambda s, y: A @ y + g * np.sin(3.0 * s),
        (0.0, t[-1]),
        np.concatenate([u0, np.zeros(n_)]),
        method="DOP853",
        t_eval=t,
        rtol=1e-11,
        atol=1e-14,
    )
    rows = [2 * 2 - 2, 2 * 4 - 2, 2 * 6 - 2, 2 * 8 - 2, len(K) - 1]
    truth = sol.y[:n_].T[:, rows]
    got = np.array(answer.time_response.positions)
    assert np.max(np.abs(got - truth)) < 1e-8 * np.max(np.abs(truth))
    assert answer.time_response.forced and answer.motion.forcing == pytest.approx(3.0)
    with pytest.raises(VibcalcError) as caught:  # a damper has its own C, zeta each coupled mode's
        simulate(LUMPED.format(extra=" zeta=0.01", damper="damper c rate z'\n"), until=0.1)
    assert "lumped damper" in caught.value.message and caught.value.span.line == 6


def test_freq_says_the_lumped_damper_and_force_are_left_out():
    answer = vibcalc.parse(LUMPED.format(extra="", damper="damper c rate z'\n")).freq()
    assert any("lumped dampers and forces" in note for note in answer.to_dict()["notes"])


def test_a_lumped_force_that_is_not_harmonic_is_refused_at_its_line():
    text = LUMPED.format(extra="", damper="").replace("P*sin(w*t)", "P*t")
    with pytest.raises(VibcalcError) as caught:
        vibcalc.parse(text).response()
    assert "harmonic" in caught.value.message and caught.value.span.line == 6
