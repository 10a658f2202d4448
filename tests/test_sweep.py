"""vibcalc sweep: parameter studies, checked against hand formulas and hand-built numpy matrices.

Every expected number here comes from outside vibcalc: √(k/m), numpy's eigvalsh
of M and K written out in the test, the characteristic equation of a rotating
oscillator solved by numpy's roots, the buckling load of an upright pendulum
derived by hand.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR

from vibcalc import answers as rp
from vibcalc.analysis.sweep import (
    MAX_POINTS,
    Axis,
    build_system,
    evaluate_grid,
    grid_points,
    load_swept,
    parse_axis,
    sweep_figure,
)
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.render import RenderOptions, render
from vibcalc.runtime.parallel import dask_mapper, process_mapper

SCHEMA = json.loads(resources.files("vibcalc").joinpath("schema.json").read_text(encoding="utf-8"))

ONE_DOF = "coordinates: x\nparameters: m = 2, k = 8\nmass m at x\nspring k stretch x\n"
TWO_DOF = """\
coordinates: x1, x2
parameters: m1 = 1, m2 = 3, k1 = 50, k2 = 20, k3 = 80
mass m1 at x1
mass m2 at x2
spring k1 stretch x1
spring k2 stretch x2 - x1
spring k3 stretch -x2
"""
# upright pendulum held by a torsion spring at its pivot: V = m g l cos θ + k θ²/2, so
# K = k − m g l about θ = 0: it buckles (diverges) below k = m g l
UPRIGHT = """\
coordinates: theta
parameters: m = 1.5, l = 0.5, g = 9.81, k = 20
point P = (l*sin(theta), l*cos(theta))
mass m at P
gravity g
torsion k angle theta
about theta = 0
"""


def swept(text: str, *specs: str, log: bool = False, name: str = "test.txt", **kw):
    axes = [parse_axis(s, log) for s in specs]
    problem = load_swept(text, name, {}, {}, axes)
    return rp.parameter_sweep(problem, axes, **kw)


def problem_text(name: str) -> str:
    return (PROBLEMS_DIR / f"{name}.txt").read_text(encoding="utf-8")


# ---- the grid ------------------------------------------------------------------------------------


def test_grid_forms():
    assert parse_axis("k=100:1000:50").values == tuple(100.0 + 50 * i for i in range(19))
    assert parse_axis("k=0:1:5n").values == (0.0, 0.25, 0.5, 0.75, 1.0)
    assert len(parse_axis("k=0:1").values) == 101
    logs = parse_axis("w=1:1000:4n", log=True).values
    assert logs == pytest.approx((1.0, 10.0, 100.0, 1000.0), rel=1e-14)


@pytest.mark.parametrize(
    "spec, words",
    [
        ("k", "expected name=start:stop:step"),
        ("k=1", "expected start:stop:step"),
        ("k=a:2:1", "'a' is not a number"),
        ("k=2:1:0.1", "the stop must be greater"),
        ("k=0:1:-1", "the step must be positive"),
        ("k=0:1:2", "the step is larger than the range"),
        ("k=0:1:1n", "at least 2 points"),
        ("k=0:1:xn", "is not a count"),
        ("k=0:inf:1", "'inf' is not a number"),
        (f"k=0:1:{MAX_POINTS + 1}n", "cap"),
        ("k=0:1:1e-7", "cap"),
    ],
)
def test_bad_grids_are_usage_errors(spec, words):
    with pytest.raises(UsageError, match=words):
        parse_axis(spec)


def test_log_needs_a_count_and_positive_values():
    with pytest.raises(UsageError, match="count of points"):
        parse_axis("k=1:10:1", log=True)
    with pytest.raises(UsageError, match="start above 0"):
        parse_axis("k=0:10:5n", log=True)


def test_the_cap_counts_every_axis_together():
    axes = [parse_axis("k=1:2:2000n"), parse_axis("m=1:2:1000n")]
    with pytest.raises(UsageError, match=str(MAX_POINTS)):
        rp.parameter_sweep(load_swept(TWO_DOF.replace("k1", "k").replace("m1", "m"), "t", {}, {}, axes), axes)


def test_unknown_and_doubly_given_parameters():
    with pytest.raises(UsageError, match="did you mean 'k'"):
        swept(ONE_DOF, "kk=1:2:3n")
    axes = [parse_axis("k=1:2:3n")]
    with pytest.raises(UsageError, match="swept"):
        load_swept(ONE_DOF, "t", {"k": "3"}, {}, axes)


def test_a_parameter_computed_from_the_swept_one_is_refused():
    text = "coordinates: x\nparameters: m = 2, k = 4*m\nmass m at x\nspring k stretch x\n"
    with pytest.raises(PhysicsError, match="computed from a swept parameter"):
        swept(text, "m=1:2:3n")


# ---- numbers against independent truths ------------------------------------------------------------


def test_one_dof_stiffness_sweep_is_sqrt_k_over_m_at_every_point():
    r = swept(ONE_DOF, "k=100:1000:50").sweep
    k = np.arange(100.0, 1000.0 + 1e-9, 50.0)
    assert np.array_equal(r.grid[:, 0], k)
    assert np.max(np.abs(r.omega[:, 0] - np.sqrt(k / 2.0))) < 1e-12 * np.sqrt(1000 / 2)
    assert r.stable.all() and not r.crossings and r.undamped and not r.moving_equilibrium


def test_two_dof_sweep_against_numpy_eigvalsh_of_hand_built_matrices():
    r = swept(TWO_DOF, "k2=0:200:7n").sweep
    from scipy.linalg import eigh

    for k2, omega in zip(r.grid[:, 0], r.omega):
        M = np.diag([1.0, 3.0])
        K = np.array([[50 + k2, -k2], [-k2, k2 + 80]])
        expected = np.sqrt(eigh(K, M, eigvals_only=True))
        assert omega == pytest.approx(expected, rel=1e-12)


def test_two_parameter_grid_every_point():
    r = swept(ONE_DOF, "k=1:100:10n", "m=0.5:4:8n").sweep
    assert r.grid.shape == (80, 2)
    assert np.max(np.abs(r.omega[:, 0] - np.sqrt(r.grid[:, 0] / r.grid[:, 1]))) < 1e-12 * 15


def test_upright_pendulum_buckles_at_k_equal_m_g_l_refined():
    r = swept(UPRIGHT, "k=0:12:0.7").sweep
    critical = 1.5 * 9.81 * 0.5
    (change,) = r.crossings
    assert change.kind == "stable" and change.how == "divergence"
    assert abs(change.value - critical) < 1e-9
    k = r.grid[:, 0]
    assert np.array_equal(r.stable, k > critical)
    inertia = 1.5 * 0.5**2
    hand = np.sqrt(np.abs(k - critical) / inertia)
    assert np.allclose(np.where(k > critical, r.omega[:, 0], r.growth[:, 0]), hand, rtol=1e-10)
    assert not r.moving_equilibrium and np.all(r.equilibrium == 0)


def test_equilibrium_that_moves_is_followed_and_matches_the_hand_formula():
    # pendulum under a constant moment: sin θ* = M0/(m g l), ω² = (g/l) cos θ*
    r = swept(problem_text("pendulum-constant-moment"), "M0=0:9.5:0.5", name="pcm").sweep
    M0 = r.grid[:, 0]
    theta = np.arcsin(M0 / 9.81)
    assert r.moving_equilibrium
    assert np.allclose(r.equilibrium[:, 0], theta, rtol=1e-10, atol=1e-12)
    assert np.allclose(r.omega[:, 0], np.sqrt(9.81 * np.cos(theta)), rtol=1e-9)


def test_damped_oscillator_against_its_hand_formulas_and_the_onset_of_negative_damping():
    text = "coordinates: x\nparameters: m = 2, k = 50, c = 1\nmass m at x\nspring k stretch x\ndamper c rate x'\n"
    r = swept(text, "c=-3:4:0.3").sweep
    c = r.grid[:, 0]
    assert np.allclose(r.zeta[:, 0], c / (2 * np.sqrt(50 * 2)), rtol=1e-9, atol=1e-12)
    assert np.allclose(r.omega[:, 0], 5.0, rtol=1e-12)
    assert np.allclose(r.growth[:, 0], -c / 4, atol=1e-12)  # the real part of s = −c/2m ± iω_d
    (change,) = r.crossings
    assert change.kind == "stable" and change.how == "flutter" and abs(change.value) < 1e-9


def test_rotating_oscillator_unstable_between_the_two_stiffnesses_and_its_quartic():
    # in the turning frame: ω⁴ − (a + b + 4Ω²) ω² + a b = 0, a = kx/m − Ω², b = ky/m − Ω²;
    # unstable exactly for kx < m Ω² < ky (a b < 0)
    r = swept(problem_text("gyroscopic-stabilised"), "Omega=0:3:0.05", name="gyro").sweep
    changes = [c for c in r.crossings if c.kind != "critical speed"]
    assert [(c.kind, c.how) for c in changes] == [("unstable", "divergence"), ("stable", "divergence")]
    assert abs(changes[0].value - 1.0) < 1e-9 and abs(changes[1].value - math.sqrt(2)) < 1e-9
    for W, omega, stable in zip(r.grid[:, 0], r.omega, r.stable):
        a, b = 1 - W**2, 2 - W**2
        w2 = np.roots([1, -(a + b + 4 * W**2), a * b])
        if a * b < -1e-12:
            assert not stable
            assert omega[1] == pytest.approx(math.sqrt(max(w2.real)), rel=1e-9)
        elif a * b > 1e-12:
            assert stable
            assert omega == pytest.approx(np.sqrt(np.sort(w2.real)), rel=1e-9)
    assert r.campbell == "Omega"
    # a critical speed: ω1 = Ω ⇔ 2 − 6Ω² = 0 (the quartic with ω = Ω)
    first = next(c for c in r.crossings if c.kind == "critical speed" and c.order == 1)
    assert abs(first.value - 1 / math.sqrt(3)) < 1e-9


def test_campbell_critical_speeds_of_the_turntable_oscillator():
    # equal springs in a turning frame: ω = |ω0 − Ω| and ω0 + Ω, ω0 = √(k/m) = 10; ω = nΩ at
    # Ω = ω0/2 (n = 1, the lower branch), ω0/3 (n = 2, lower) and ω0 (n = 2, upper: ω0 + Ω = 2Ω)
    r = swept(problem_text("turntable-oscillator"), "Omega=0:30:0.7", name="turntable").sweep
    W = r.grid[:, 0]
    hand = np.sort(np.column_stack([np.abs(10 - W), 10 + W]), axis=1)
    assert np.allclose(r.omega, hand, rtol=1e-9, atol=1e-9)
    assert r.campbell == "Omega" and r.orders == (1, 2)
    critical = sorted((c.order, round(c.value, 9)) for c in r.crossings if c.kind == "critical speed")
    assert critical == [(1, 5.0), (2, round(10 / 3, 9)), (2, 10.0)]
    for c in r.crossings:
        assert abs(c.omega - c.order * c.value) < 1e-9


def test_campbell_can_be_turned_off_or_chosen():
    r = swept(problem_text("turntable-oscillator"), "Omega=0:12:1", name="t", campbell=False).sweep
    assert r.campbell is None and not r.crossings
    r = swept(ONE_DOF, "k=1:100:10n", campbell="k").sweep
    assert r.campbell == "k"
    with pytest.raises(UsageError, match="not a swept parameter"):
        swept(ONE_DOF, "k=1:100:10n", campbell="m")


def test_a_stiffness_or_a_mass_is_not_a_rotation_rate():
    assert swept(TWO_DOF, "k2=0:200:7n").sweep.campbell is None
    # the turntable's G = 2mΩJ holds m too, but so does M
    assert swept(problem_text("turntable-oscillator"), "m=0.5:2:4n", name="t").sweep.campbell is None


# ---- the same numbers past one process ---------------------------------------------------------------


def _system():
    axes = [Axis("k2", tuple(np.linspace(0, 200, 50_001)))]
    problem = load_swept(TWO_DOF, "t", {}, {}, axes)
    system = build_system(problem, axes)
    ps = grid_points(axes)
    qs = np.tile(np.array(system.equilibrium), (ps.shape[0], 1))
    return system, qs, ps


def test_jobs_give_the_serial_numbers_exactly():
    system, qs, ps = _system()
    serial = evaluate_grid(system, qs, ps)
    parallel = evaluate_grid(system, qs, ps, process_mapper(2))
    for name in ("omega", "zeta", "growth"):
        assert np.array_equal(getattr(serial, name), getattr(parallel, name), equal_nan=True)


def test_dask_cluster_gives_the_serial_numbers_exactly():
    from distributed import LocalCluster

    system, qs, ps = _system()
    serial = evaluate_grid(system, qs, ps)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = evaluate_grid(system, qs, ps, dask_mapper(cluster.scheduler_address))
    for name in ("omega", "zeta", "growth"):
        assert np.array_equal(getattr(serial, name), getattr(remote, name), equal_nan=True)


def test_no_dask_scheduler_is_a_usage_error():
    system, qs, ps = _system()
    with pytest.raises(UsageError, match="no Dask scheduler"):
        evaluate_grid(system, qs[:10], ps[:10], dask_mapper("tcp://127.0.0.1:9", timeout=1))


# ---- output --------------------------------------------------------------------------------------


def test_json_validates_and_holds_the_numbers():
    report = swept(problem_text("gyroscopic-stabilised"), "Omega=0:2:0.25", name="gyro")
    data = report.to_dict()
    jsonschema.validate(data, SCHEMA)
    sweep = data["sweep"]
    assert sweep["points"]["parameters"]["Omega"] == [0.25 * i for i in range(9)]
    r = report.sweep
    for row, omega in zip(sweep["points"]["omega_rad_s"], r.omega):
        assert row == [None if math.isnan(w) else w for w in omega]
    assert [c["value"] for c in sweep["crossings"]] == [c.value for c in r.crossings]


def test_the_figure_holds_the_printed_numbers():
    report = swept(problem_text("gyroscopic-stabilised"), "Omega=0:3:0.05", name="gyro")
    r = report.sweep
    figure = sweep_figure(r)
    (panel,) = figure.panels
    modes = [s for s in panel.series if s.label.startswith("mode")]
    assert len(modes) == r.modes
    for i, s in enumerate(modes):
        assert s.x == tuple(r.grid[:, 0])
        assert np.array_equal(np.array(s.y), r.omega[:, i], equal_nan=True)
    lines = [s for s in panel.series if s.style == "dashed"]
    assert [s.label for s in lines] == ["ω = Omega", "ω = 2·Omega"]
    assert lines[1].y == tuple(2 * x for x in r.grid[:, 0])
    changes = [c.value for c in r.crossings if c.kind != "critical speed"]
    assert [(b.start, b.stop) for b in panel.bands] == [(changes[0], changes[1])]
    speeds = [c for c in r.crossings if c.kind == "critical speed"]
    assert sorted(m.x for m in panel.markers if m.y is not None) == sorted(c.value for c in speeds)
    # against the printed numbers themselves: the TSV tables, read back
    tables = _tsv_tables(render(report, "tsv", RenderOptions()))
    grid = tables["sweep"]
    assert [float(row["Omega"]) for row in grid] == pytest.approx(list(modes[0].x), rel=1e-9)
    for i, s in enumerate(modes):
        printed = [float("nan") if row[f"omega{i + 1}"] == "-" else float(row[f"omega{i + 1}"]) for row in grid]
        assert np.allclose(printed, s.y, rtol=1e-9, equal_nan=True)
    printed_changes = [float(row["value"]) for row in tables["crossings"] if row["kind"] != "critical speed"]
    assert printed_changes == pytest.approx([b for band in panel.bands for b in (band.start, band.stop)], rel=1e-11)
    printed_speeds = sorted(float(row["value"]) for row in tables["crossings"] if row["kind"] == "critical speed")
    assert printed_speeds == pytest.approx(sorted(m.x for m in panel.markers if m.y is not None), rel=1e-11)


def _tsv_tables(text: str) -> dict[str, list[dict[str, str]]]:
    tables: dict[str, list[dict[str, str]]] = {}
    for chunk in text.split("\n\n"):
        lines = [line for line in chunk.splitlines() if line]
        if lines and lines[0].startswith("["):
            header = lines[1].split("\t")
            tables[lines[0].strip("[]")] = [dict(zip(header, line.split("\t"))) for line in lines[2:]]
    return tables


def test_figure_bands_reach_the_end_when_unstable_there():
    r = swept(UPRIGHT, "k=0:12:0.7").sweep
    (band,) = sweep_figure(r).panels[0].bands
    assert band.start == 0.0 and abs(band.stop - 1.5 * 9.81 * 0.5) < 1e-9


def test_implicit_constraints_are_refused_with_the_reason():
    text = (
        "coordinates: x, y\nparameters: m = 1, R = 1, g = 9.81\nmass m at (x, y)\ngravity g\n"
        "constraint x^2 + y^2 = R^2\n"
    )
    with pytest.raises(PhysicsError, match="implicit constraints"):
        swept(text, "g=1:2:3n")


def test_two_parameter_crossings_one_per_line_of_the_other_parameter():
    r = swept(UPRIGHT, "k=0:12:0.7", "m=0.5:2:4n").sweep
    changes = [c for c in r.crossings if c.kind != "critical speed"]
    assert len(changes) == 4
    for c in changes:
        ((name, m),) = c.fixed
        assert name == "m" and c.parameter == "k"
        assert abs(c.value - m * 9.81 * 0.5) < 1e-9


def test_an_equilibrium_that_disappears_is_a_refusal_that_says_where():
    # the constant moment M0 cannot be held beyond m g l = 9.81: no equilibrium there
    with pytest.raises(PhysicsError, match="could not be followed to M0 = 1[0-9]"):
        swept(problem_text("pendulum-constant-moment"), "M0=0:12:0.5", name="pcm")


def test_ziegler_pendulum_flutters_at_the_classic_load():
    # Ziegler (1952): masses 2m and m, springs k, links l, follower force: P_cr = (7/2 − √2) k/l
    r = swept(problem_text("ziegler-follower"), "P0=0:40:1", name="ziegler").sweep
    (change,) = r.crossings
    assert change.kind == "unstable" and change.how == "flutter"
    assert abs(change.value - (3.5 - math.sqrt(2)) * 10) < 1e-9 * 20


def test_bead_on_a_turning_hoop_leaves_the_bottom_at_the_hand_speed():
    # θ = 0 at the bottom of a hoop turning at Ω: ω² = g/R − Ω², unstable beyond Ω = √(g/R)
    r = swept(problem_text("rotating-hoop"), "Omega=0:8:0.3", name="hoop").sweep
    (change,) = [c for c in r.crossings if c.kind != "critical speed"]
    assert change.kind == "unstable" and abs(change.value - math.sqrt(9.81 / 0.5)) < 1e-9
    W = r.grid[:, 0]
    below = W < math.sqrt(9.81 / 0.5)
    assert np.allclose(r.omega[below, 0], np.sqrt(9.81 / 0.5 - W[below] ** 2), rtol=1e-10)
    assert r.campbell == "Omega"


def test_sleeping_top_sweep_finds_its_stability_boundary():
    """A sweep about a steady motion of a cyclic coordinate (Routh's reduction): the sleeping top is stable
    for w3² > 4·I1·m·g·l/I3² (the classical criterion; I1 about the tip). A new user found it refused."""
    import vibcalc

    sweep = vibcalc.load(PROBLEMS_DIR / "heavy-top.txt").sweep("w3=0:100:1").sweep
    m, g, l, I1, I3 = 1.0, 9.81, 0.1, 0.02, 0.008
    boundary = [c for c in sweep.crossings if c.kind != "critical speed"]
    assert [(c.kind, c.how) for c in boundary] == [("stable", "flutter")]
    assert boundary[0].value == pytest.approx(math.sqrt(4 * I1 * m * g * l) / I3, rel=1e-10)


def test_the_sleeping_top_has_no_critical_speed_where_it_topples():
    """Below the sleeping-top boundary the quartic I1²s⁴ + (I3²w3² − 2 I1 m g l)s² + (m g l)² = 0 has
    complex s², so its four roots ±a ± ib all have |s| = √(m g l/I1) (their product is (m g l/I1)²): |s|
    meets n·w3 at w3 = √(m g l/I1)/n, inside the unstable range, where no pair oscillates at |s| (each grows
    or decays as it turns at |Im s| < |s|). Those are not critical speeds: the sweep says so in a note and
    lists none."""
    import vibcalc

    m, g, l, I1, I3 = 1.0, 9.81, 0.1, 0.02, 0.008
    result = vibcalc.load(PROBLEMS_DIR / "heavy-top.txt").sweep("w3=0:100:50n")
    sweep = result.sweep
    assert sweep.campbell == "w3"
    boundary = math.sqrt(4 * I1 * m * g * l) / I3
    for w3 in (math.sqrt(m * g * l / I1) / n for n in (1, 2)):
        roots = np.roots([I1**2, 0, I3**2 * w3**2 - 2 * I1 * m * g * l, 0, (m * g * l) ** 2])
        assert max(roots.real) > 1e-3 and w3 < boundary  # unstable where |s| = n·w3
        assert f"{w3:.6g}" in " ".join(sweep.notes)
    assert not [c for c in sweep.crossings if c.kind == "critical speed"]
    assert "grows or flutters: not critical speeds" in " ".join(sweep.notes)


def test_conical_pendulum_sweeps_what_leaves_its_rate_alone_and_refuses_the_rest():
    """The steady conical motion of a spherical pendulum at θ0 turns at Ω² = g/(l cos θ0) and oscillates
    about it at ω² = Ω²(1 + 3cos²θ0) (by hand, from the Routhian), whatever the mass. Sweeping g moves
    the rate the file leaves to be found: refused at the 'steady' line."""
    import vibcalc
    from vibcalc.errors import VibcalcError

    problem = vibcalc.load(PROBLEMS_DIR / "spherical-pendulum-steady.txt")
    sweep = problem.sweep("m=1:3:0.5").sweep
    c = math.cos(0.6)
    expected = math.sqrt(9.81 / c * (1 + 3 * c**2))
    assert sweep.omega.shape == (5, 1)
    assert np.allclose(sweep.omega[:, 0], expected, rtol=1e-9) and sweep.stable.all()
    with pytest.raises(VibcalcError) as refused:
        problem.sweep("g=5:15:1")
    assert "changes with g" in refused.value.message
    assert refused.value.span is not None and refused.value.span.line == 20
