"""``vibcalc simulate`` of a member beside lumped elements with damping that does not keep the coupled
modes apart: a lumped damper (to the ground, or joining the carried mass to the member: a tuned-mass
damper) and the member's own Rayleigh ``alpha=``, ``beta=`` (issue 22's leftovers).

The truth is written here: a dense numpy Hermite beam (tests/reference/beams.py) with the mass, spring and
dashpot added by hand, C = αM_b + βK_b of the beam's elements alone plus the dashpot's c on its two dofs,
integrated by scipy's solve_ivp (DOP853, rtol 1e-11); the critically damped oscillator's closed form
(x₀ + (v₀ + ωx₀)t) e^{−ωt}; and the dense model's FRF (K − Ω²M + iΩC)⁻¹F̂. A prediction 0.5 % off fails.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import load
from reference.beams import hermite_beam
from scipy.linalg import eigh
from test_coupled_motion import integrate, simulate

import vibcalc
from vibcalc.errors import VibcalcError

TEXT = """coordinates: z
parameters: EI = 1, rhoA = 1, L = 1, m = 0.5, k = 20, c = {c}, F0 = 0.2, w = 3
beam b length L EI=EI rhoA=rhoA{extra} ends clamped free{force}
mass m at z
spring k stretch z - b(L)
{damper}"""


def dense(n: int, m: float, k: float, c: float, alpha: float, beta: float, grounded: bool):
    """K, M, C of n Hermite elements clamped at x = 0 with a mass m on a spring k at the tip, the dashpot c
    from the mass to the tip (``grounded``: to the ground) and αM + βK on the beam's elements; z last."""
    Kb, Mb = hermite_beam(n)
    size = Kb.shape[0] + 1
    K, M, C = (np.pad(A, ((0, 1), (0, 1))) for A in (Kb, Mb, alpha * Mb + beta * Kb))
    tip, z = 2 * n, size - 1
    joint = np.array([[1.0, -1.0], [-1.0, 1.0]])
    K[np.ix_([tip, z], [tip, z])] += k * joint
    M[z, z] += m
    if grounded:
        C[z, z] += c
    else:
        C[np.ix_([tip, z], [tip, z])] += c * joint
    return K[2:, 2:], M[2:, 2:], C[2:, 2:]


@pytest.fixture
def eight_elements(monkeypatch):
    """vibcalc's mesh made 8 elements (the model, not the method: the reference integrates it in time)."""
    from vibcalc.analysis.continuum import transient

    monkeypatch.setattr(transient, "BEAM_ELEMENTS", 8)
    return 8


TMD = "damper c rate z' - b(L)'\n"  # the dashpot across the absorber's spring
AT_MIDDLE = " with force F0*cos(w*t) at L/2"
ROWS = [2 * 2 - 2, 2 * 4 - 2, 2 * 6 - 2, 2 * 8 - 2]  # w at L/4, L/2, 3L/4, L of 8 elements (two held dofs)


def _compare(answer, truth) -> float:
    got = np.array(answer.time_response.positions)
    return float(np.max(np.abs(got - truth)) / np.max(np.abs(truth)))


@pytest.mark.parametrize(
    ("extra", "damper", "grounded", "alpha", "beta"),
    [
        ("", "damper c rate z' - b(L)'\n", False, 0.0, 0.0),  # the tuned-mass damper's dashpot
        ("", "damper c rate z'\n", True, 0.0, 0.0),
        (" alpha=0.3 beta=0.002", "", False, 0.3, 0.002),  # the member's own damping alone
        (" beta=0.002", "damper c rate z' - b(L)'\n", False, 0.0, 0.002),
    ],
)
def test_non_proportional_damping_is_the_dense_models_integrated_motion(
    eight_elements, extra, damper, grounded, alpha, beta
):
    n, c = eight_elements, 0.6
    text = TEXT.format(c=c, extra=extra, force="", damper=damper)
    answer = simulate(text, until=3.0, every=0.05, initial=("z=0.01", "w(L/2)'=0.3"))
    r = answer.time_response
    assert r.coordinates == ("w(L/4)", "w(L/2)", "w(3L/4)", "w(L)", "z")
    assert r.method == "state-space exponential" and not r.conservative
    K, M, C = dense(n, 0.5, 20.0, c if damper else 0.0, alpha, beta, grounded)
    u0 = np.zeros(len(K))
    u0[-1] = 0.01
    e = np.zeros(len(K))
    e[n - 2] = 1.0
    shape = np.linalg.solve(K, e)
    v0 = 0.3 * shape / shape[n - 2]  # the static shape of a point force at L/2
    t, picked = np.array(r.times), [*ROWS, len(K) - 1]
    truth = integrate(K, M, C, np.zeros(len(K)), 1.0, u0, v0, t)[:, picked]
    assert _compare(answer, truth) < 1e-8
    undamped = integrate(K, M, 0 * C, np.zeros(len(K)), 1.0, u0, v0, t)[:, picked]
    assert _compare(answer, undamped) > 1e-2  # the damping acts


def test_a_forced_tuned_mass_damper_with_beta_is_the_dense_models_motion(eight_elements):
    """A force at L/2 beside the dashpot and β: the steady state and the transient together."""
    n, c = eight_elements, 0.6
    text = TEXT.format(
        c=c, extra=" beta=0.001", force=" with force F0*cos(w*t) at L/2", damper="damper c rate z' - b(L)'\n"
    )
    answer = simulate(text, until=4.0, every=0.05, initial=("mode1=0.01",))
    K, M, C = dense(n, 0.5, 20.0, c, 0.0, 0.001, False)
    F = np.zeros(len(K))
    F[n - 2] = 0.2
    lam, Phi = eigh(K, M)
    phi = Phi[:, 0]
    shown = np.r_[np.arange(0, len(K) - 1, 2), len(K) - 1]
    u0 = 0.01 * phi / phi[shown][int(np.argmax(np.abs(phi[shown])))]  # mode 1, its largest displacement 0.01
    truth = integrate(K, M, C, F, 3.0, u0, np.zeros(len(K)), np.array(answer.time_response.times))
    truth = truth[:, [*ROWS, len(K) - 1]]
    assert _compare(answer, truth) < 1e-8
    assert answer.time_response.forced and answer.motion.forcing == pytest.approx(3.0)


def test_a_prediction_half_a_percent_off_fails_the_comparison(eight_elements):
    """The same comparison with the dashpot 0.5 % stiffer in the truth, or the truth's clock 0.5 % fast."""
    n, c = eight_elements, 0.6
    text = TEXT.format(c=c, extra=" beta=0.002", force="", damper="damper c rate z' - b(L)'\n")
    answer = simulate(text, until=3.0, every=0.05, initial=("z=0.01",))
    t = np.array(answer.time_response.times)
    u0 = np.zeros(2 * n + 1)
    u0[-1] = 0.01
    v0 = np.zeros(2 * n + 1)
    picked = [*ROWS, 2 * n]
    K, M, C = dense(n, 0.5, 20.0, c, 0.0, 0.002, False)
    assert _compare(answer, integrate(K, M, C, 0 * u0, 1.0, u0, v0, t)[:, picked]) < 1e-8
    K, M, C = dense(n, 0.5, 20.0, c * 1.005, 0.0, 0.002, False)
    assert _compare(answer, integrate(K, M, C, 0 * u0, 1.0, u0, v0, t)[:, picked]) > 1e-4
    K, M, C = dense(n, 0.5, 20.0, c, 0.0, 0.002, False)
    assert _compare(answer, integrate(K * 1.005**2, M, C, 0 * u0, 1.0, u0, v0, t)[:, picked]) > 1e-3


def test_the_exponential_route_is_the_modal_route_where_the_damping_is_modal():
    """C = MΦ diag(2ζωₙ) ΦᵀM (the modal ζ of the coupled model): the state's exponential and the modal
    superposition of the present route give the same motion (the limit where the modes stay apart)."""
    from vibcalc.analysis.continuum import transient
    from vibcalc.analysis.continuum.coupled import analyse_problem
    from vibcalc.analysis.continuum.discrete import discretised
    from vibcalc.analysis.continuum.starts import parse_start, start_of
    from vibcalc.runtime.deadline import Deadline

    problem = load(TEXT.format(c=0, extra="", force=" with force F0*cos(w*t) at L/2", damper=""))
    result = analyse_problem(problem)
    model = discretised(result, [0.25, 0.5, 0.75, 1.0], 32)
    start = start_of(parse_start(("z=0.01", "w(L/4)'=0.2"), result.member, 1.0, ("z",)), model, result.member, 0.01)
    M = model.model.mass.toarray()
    C = M @ model.vectors @ np.diag(2 * 0.04 * model.omegas) @ model.vectors.T @ M
    force = np.zeros(model.size, dtype=complex)
    force[model.dof(0.5)] = 0.2
    rows = model.rows([0.25, 0.5, 0.75, 1.0])
    times = [0.05 * i for i in range(61)]
    w, v, _ = transient._motion(model, start, {"zeta": 0.04}, force, 3.0, rows, times, Deadline(60))
    w2, v2, _ = transient._damped_motion(model, start, C, force, 3.0, rows, times, Deadline(60))
    assert np.max(np.abs(w2 - w)) < 1e-10 * np.max(np.abs(w))
    assert np.max(np.abs(v2 - v)) < 1e-10 * np.max(np.abs(v))


def test_a_critically_damped_lumped_oscillator_beside_the_beam_is_its_closed_form(eight_elements):
    """A second mass y on its own spring and a critical dashpot c = 2√(k m) to the ground, not joined to the
    beam: the pencil is defective (the double root −ω); the exponential of the state needs no eigenvectors."""
    text = (
        "coordinates: z, y\nparameters: m = 0.5, k = 20, c = 2*sqrt(20*0.5)\n"
        "beam b length 1 EI=1 rhoA=1 ends clamped free\nmass m at z\nspring k stretch z - b(1)\n"
        "mass m at y\nspring k stretch y\ndamper c rate y'\n"
    )
    answer = simulate(text, until=2.0, every=0.05, initial=("y=0.01", "y'=0.3"))
    r = answer.time_response
    assert r.coordinates[-2:] == ("z", "y")
    t = np.array(r.times)
    omega = math.sqrt(20 / 0.5)
    truth = (0.01 + (0.3 + omega * 0.01) * t) * np.exp(-omega * t)
    y = np.array(r.positions)[:, -1]
    assert np.max(np.abs(y - truth)) < 1e-10 * np.max(np.abs(truth))
    assert np.max(np.abs(np.array(r.positions)[:, :-1])) < 1e-14  # nothing joins y to the rest


def test_a_resonance_the_damping_does_not_reach_is_refused_at_the_force(eight_elements):
    """The dashpot on y alone; the beam and z undamped, forced at their first coupled frequency."""
    from vibcalc.analysis.continuum.coupled import analyse_problem

    base = (
        "coordinates: z, y\nparameters: m = 0.5, k = 20, w = {w}\n"
        "beam b length 1 EI=1 rhoA=1 ends clamped free with force cos(w*t) at 1\nmass m at z\n"
        "spring k stretch z - b(1)\nmass m at y\nspring k stretch y\ndamper 1 rate y'\n"
    )
    first = analyse_problem(load(base.format(w=1))).modes[0].omega
    with pytest.raises(VibcalcError) as caught:
        simulate(base.format(w=repr(first)), until=0.5, every=0.05)
    assert "grows without bound" in caught.value.message and caught.value.span.line == 3


def test_the_bundled_tuned_mass_damper_is_the_dense_models_motion_and_its_header():
    """problems/cantilever-tmd.txt at vibcalc's own mesh (128 elements): its header's frequencies are the
    roots of Gürgöze's equation, and its simulated motion is the dense model's, here by the complex
    eigenvectors of its state matrix (distinct eigenvalues: the dashpot is far from critical). The state is
    taken in the dense model's own undamped modes η (eigh here), z = [ωη; η̇]: its eigenvectors' condition
    number is about 2, where those of [u; u̇] (−M⁻¹K spans ω² up to 10¹¹) have 5·10⁸ and lose 2.6·10⁻⁷."""
    from test_coupled_member import absorber_roots

    from vibcalc.analysis.continuum.coupled import analyse_problem

    text = open("problems/cantilever-tmd.txt").read()
    exact = absorber_roots(0.0125, 0.14, 4)
    assert exact == pytest.approx([3.06684875, 3.83410730, 22.0475074, 61.7017670], rel=5e-9)  # the header
    assert [md.omega for md in analyse_problem(load(text)).modes[:4]] == pytest.approx(exact, rel=2e-8)
    answer = simulate(text, until=8.0, every=0.1, initial=("mode1=0.01",))
    n = 128
    K, M, C = dense(n, 0.0125, 0.14, 0.0107, 0.0, 0.0, False)
    size = len(K)
    # the modes by the flexibility form M φ = μ (K + M) φ (λ = 1/μ − 1): eigh(K, M)'s low modes carry
    # round-off of about ε·λ_max (this truth built from them is 3.6e-7 off the one built from these, which
    # agrees to 4e-11 with one that takes its high modes from eigh(K, M))
    mu, Q = eigh(M, K + M)
    order = np.argsort(-mu)
    mu, Q = mu[order], Q[:, order]
    lam = 1.0 / mu - 1.0
    Phi = Q / np.sqrt(np.einsum("ij,ij->j", Q, M @ Q))  # ΦᵀMΦ = I
    phi = Phi[:, 0]
    shown = np.r_[np.arange(0, size - 1, 2), size - 1]
    u0 = 0.01 * phi / phi[shown][int(np.argmax(np.abs(phi[shown])))]
    w = np.sqrt(lam)
    A = np.block([[np.zeros((size, size)), np.diag(w)], [-np.diag(w), -Phi.T @ C @ Phi]])
    s, V = np.linalg.eig(A)
    assert np.linalg.cond(V) < 10
    weights = np.linalg.solve(V, np.concatenate([w * (Phi.T @ M @ u0), np.zeros(size)]))
    t = np.array(answer.time_response.times)
    picked = [2 * 32 - 2, 2 * 64 - 2, 2 * 96 - 2, 2 * 128 - 2, size - 1]
    truth = ((Phi[picked, :] / w) @ ((V[:size, :] * weights) @ np.exp(np.outer(s, t)))).real.T
    # vibcalc's ωₙ are Rayleigh quotients (right to 3e-12 here) and its low mode vectors the flexibility
    # form's refined with K as strains (continuum/discrete.py): measured 2.5e-9 of the motion with one and
    # with two BLAS threads (eigh(K, M)'s vectors gave 1.8e-7 and 2.9e-7). What is left is this truth's own:
    # its assembled K holds the spring k = 0.14 beside entries of 2.5e7 (k rounded 4e-8 relatively), and its
    # flexibility form is 8e-10 off that matrix's mode 1 (inverse iteration in mpmath at 40 digits, measured)
    assert _compare(answer, truth) < 1e-8
    z, tip = truth[:, -1], truth[:, -2]
    assert np.max(np.abs(tip[-10:])) < 0.5 * np.max(np.abs(tip[:10]))  # the absorber takes the energy out
    data = answer.to_dict()["simulation"]["member"]
    assert data["damping"] == {"lumped_dampers": ["damper c rate z' - b(L)'"]}
    assert "exponential" in data["method"] and np.max(np.abs(z)) > np.max(np.abs(tip))


def test_the_response_with_the_dashpot_on_the_tip_is_the_dense_models_frf():
    """response of the tuned-mass damper forced at L/2: (K − Ω²M + iΩC)⁻¹F̂ of the dense model, the dashpot's
    c on the tip's and z's dofs; JSON lists the dashpot beside the member's β."""
    text = TEXT.format(
        c=0.6, extra=" beta=0.001", force=" with force F0*cos(w*t) at L/2", damper="damper c rate z' - b(L)'\n"
    )
    data = vibcalc.parse(text).response().to_dict()["response"]
    assert data["member"]["damping"] == {"beta": 0.001, "lumped_dampers": ["damper c rate z' - b(L)'"]}
    n = 128
    K, M, C = dense(n, 0.5, 20.0, 0.6, 0.0, 0.001, False)
    F = np.zeros(len(K))
    F[2 * 64 - 2] = 0.2
    rows = [2 * 32 - 2, 2 * 64 - 2, 2 * 96 - 2, 2 * 128 - 2, len(K) - 1]
    omegas = data["omega_rad_s"][::41]
    truth = np.array([np.linalg.solve(K - w * w * M + 1j * w * C, F)[rows] for w in omegas])
    for j, name in enumerate(data["coordinates"]):
        assert np.array(data["curves"][name]["amplitude"][::41]) == pytest.approx(np.abs(truth[:, j]), rel=2e-7), name
    wrong = np.array([np.linalg.solve(K - w * w * M + 1j * w * C * 1.005, F)[rows] for w in omegas])
    assert np.max(np.abs(np.abs(wrong) - np.abs(truth)) / np.abs(truth)) > 1e-4  # 0.5 % off the dashpot shows


def test_the_cli_json_of_a_damped_coupled_simulation_follows_the_schema(tmp_path):
    from importlib import resources

    import jsonschema
    from typer.testing import CliRunner

    from vibcalc.cli import app

    out = CliRunner().invoke(app, ["simulate", "problems/cantilever-tmd.txt", "--json", "--until", "0.5"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.stdout)
    schema = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text())
    jsonschema.validate(data, schema)
    assert data["simulation"]["member"]["damping"]["lumped_dampers"] == ["damper c rate z' - b(L)'"]
    assert data["simulation"]["method"] == "state-space exponential"


def test_derive_shows_the_lumped_dissipation_its_c_and_the_generalized_force(tmp_path):
    """The dashpot across z and b(L): D = c/2 (ż − ḃ(L))², C = c [[1, −1], [−1, 1]] over (z, b(L)); a force
    P sin wt on z is Q_z."""
    from typer.testing import CliRunner

    from vibcalc.cli import app

    runner = CliRunner()
    steps = runner.invoke(app, ["derive", "--show-steps", "problems/cantilever-tmd.txt"]).stdout
    assert "D = c·(-b(L)' + ż)²/2" in steps
    assert "C (z, b(L)) = [[0.0107000000000, -0.0107000000000], [-0.0107000000000, 0.0107000000000]]" in steps
    path = tmp_path / "forced.txt"
    path.write_text(TEXT.format(c=0.4, extra="", force="", damper="damper c rate z'\nforce F0*sin(w*t) on z\n"))
    steps = runner.invoke(app, ["derive", "--show-steps", str(path)]).stdout
    assert "Q_z = F₀·sin(t·w)" in steps and "C (z, b(L)) = [[0.400000000000, 0], [0, 0]]" in steps
    plain = runner.invoke(app, ["derive", "--show-steps", "problems/cantilever-spring-mass.txt"]).stdout
    assert "D =" not in plain and "Q_z" not in plain  # undamped and unforced: as before
