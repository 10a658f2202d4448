"""vibcalc sweep of a system with coefficients periodic in t: the Floquet stability over the grid (Strutt diagram).

The references are independent of vibcalc: the characteristic values a_n(q), b_n(q) of Mathieu's equation
y'' + (a − 2q cos 2s) y = 0 (scipy.special.mathieu_a / mathieu_b), and monodromy matrices integrated here by
scipy's solve_ivp. x'' + (δ + ε cos t) x = 0 is Mathieu's equation in s = t/2 with a = 4δ, q = −2ε; the tongue
boundaries are δ = a_n(2ε)/4 and b_n(2ε)/4 (the sign of q swaps a and b of odd n only, so the set is the same).
"""

from __future__ import annotations

import json

import jsonschema
import numpy as np
import pytest
from conftest import PROBLEMS_DIR
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from vibcalc.analysis.sweep import Axis, load_swept, parse_axis, sweep_figure
from vibcalc.answers import parameter_sweep
from vibcalc.cli import app

STRUTT = PROBLEMS_DIR / "mathieu-strutt.txt"
MATHIEU = PROBLEMS_DIR / "mathieu.txt"
DAMPED = (
    "coordinates: x\nparameters: delta = 1, eps = 0.5, c = 0.1\nmass 1 at x\n"
    "potential (delta + eps*cos(t))*x^2/2\ndamper c rate x'\n"
)


def boundaries(eps: float, top: int = 4) -> list[tuple[int, float, float]]:
    """(n, lower, upper) δ of the tongue n = 0..top at ε: n = 0 is δ < a_0/4; n ≥ 1 is between b_n/4 and a_n/4."""
    q = 2 * eps
    out = [(0, -np.inf, mathieu_a(0, q) / 4)]
    for n in range(1, top + 1):
        lo, hi = sorted((mathieu_b(n, q) / 4, mathieu_a(n, q) / 4))
        out.append((n, lo, hi))
    return out


def run(text: str, axes: list[Axis], sets: dict | None = None, **kw):
    problem = load_swept(text, "test", sets or {}, None, axes)
    return parameter_sweep(problem, axes, **kw).sweep


def test_the_tongue_boundaries_are_mathieus_characteristic_values():
    axes = [parse_axis("delta=-0.6:3:145n"), parse_axis("eps=0.25:1.25:3n")]
    result = run(STRUTT.read_text(), axes)
    assert result.periodic and result.grid.shape == (145 * 3, 2)
    step = 0.025
    for eps in (0.25, 0.75, 1.25):
        found = sorted(c.value for c in result.crossings if c.fixed == (("eps", eps),))
        edges = sorted(v for _, lo, hi in boundaries(eps, 8) for v in (lo, hi) if np.isfinite(v))
        # an edge the grid cannot miss: the tongue and the stable gap on either side are wider than two steps
        expected = [
            e
            for i, e in enumerate(edges[:-1])
            if -0.6 + step < e < 3 - step
            and e - (edges[i - 1] if i else -np.inf) > 2 * step
            and edges[i + 1] - e > 2 * step
        ]
        assert len(expected) >= 3
        for value in expected:
            assert min(abs(np.array(found) - value)) < 1e-9, (eps, value, found)
        every = [v for n, lo, hi in boundaries(eps, 8) for v in (lo, hi) if np.isfinite(v)]
        for value in found:  # and nothing else: each refined point is one of the characteristic values
            assert min(abs(np.array(every) - value)) < 1e-9, (eps, value)


@pytest.mark.parametrize("eps", [0.1, 0.6, 1.5])
def test_just_inside_each_boundary_is_unstable_and_just_outside_stable(eps):
    text = STRUTT.read_text()
    for n, lo, hi in boundaries(eps, 3):
        for edge, inside in ((hi, -1), (lo, +1)):
            if not np.isfinite(edge):
                continue
            h = 1e-4 if hi - lo > 1e-3 else (hi - lo) / 20
            points = (edge + inside * h, edge - inside * h)  # inside the tongue, outside
            axis = Axis("delta", tuple(sorted(points)))
            result = run(text, [axis], {"eps": repr(eps)})
            stable = dict(zip(result.grid[:, 0], result.stable))
            assert not stable[points[0]], (n, edge, "inside")
            assert stable[points[1]], (n, edge, "outside")


def test_the_tongues_start_at_n_squared_over_four():
    # at small ε the tongue n has width O(ε^n) about δ = n²/4: the boundaries found close on n²/4
    result = run(STRUTT.read_text(), [parse_axis("delta=-0.1:1.3:141n")], {"eps": "0.02"})
    values = [c.value for c in result.crossings]
    assert min(abs(np.array(values) - 0.0)) < 0.02  # n = 0: a_0(q)/4 ≈ −q²/8
    near = [v for v in values if abs(v - 0.25) < 0.02]
    assert len(near) == 2 and abs(near[0] - 0.25) < 0.011 and abs(near[1] - 0.25) < 0.011
    assert all(abs(v) < 0.02 or abs(v - 0.25) < 0.02 or abs(v - 1) < 0.01 for v in values)
    result = run(STRUTT.read_text(), [parse_axis("delta=0.9:1.1:81n")], {"eps": "0.2"})
    assert sorted(c.value for c in result.crossings) == pytest.approx(
        sorted((mathieu_b(2, 0.4) / 4, mathieu_a(2, 0.4) / 4)), abs=1e-9
    )


def _monodromy(rhs, period: float) -> np.ndarray:
    columns = []
    for start in np.eye(2):
        solution = solve_ivp(rhs, (0, period), start, method="DOP853", rtol=1e-12, atol=1e-14)
        columns.append(solution.y[:, -1])
    return np.array(columns).T


def test_damped_and_a_swept_excitation_frequency_agree_with_solve_ivp():
    # damping: each grid point's largest multiplier against a monodromy integrated here
    result = run(DAMPED, [parse_axis("delta=0.1:1.5:8n"), parse_axis("eps=0.2:1.4:3n")])
    assert not result.undamped
    for (delta, eps), largest, stable in zip(result.grid, result.floquet.largest, result.stable):
        rhs = lambda t, y, d=delta, e=eps: [y[1], -0.1 * y[1] - (d + e * np.cos(t)) * y[0]]  # noqa: E731
        mu = max(abs(np.linalg.eigvals(_monodromy(rhs, 2 * np.pi))))
        assert largest == pytest.approx(mu, rel=1e-8)
        assert stable == (mu <= 1 + 1e-6)
    # mathieu.txt: x'' + k (1 + ε cos Wt) x = 0 with k = 1, ε = 0.1, W swept: the period changes along the grid.
    # In s = Wt/2: a = 4/W², q = −2ε/W²; the first tongue's edges are where 4/W² = b_1 or a_1 of q(W)
    result = run(MATHIEU.read_text(), [parse_axis("W=1.6:2.4:17n")])
    assert result.floquet.period == pytest.approx(2 * np.pi / result.grid[:, 0], rel=1e-14)

    def edge(fn):
        return brentq(lambda W: 4 / W**2 - fn(1, 0.2 / W**2), 1.6, 2.4, xtol=1e-14)

    assert sorted(c.value for c in result.crossings) == pytest.approx(
        sorted((edge(mathieu_a), edge(mathieu_b))), abs=1e-9
    )


def test_json_csv_and_the_chart_carry_the_grid(runner, tmp_path):
    args = ["sweep", str(STRUTT), "delta=-0.5:2:11n", "eps=0:1:3n"]
    done = runner.invoke(app, [*args, "--json"])
    assert done.exit_code == 0, done.stderr
    data = json.loads(done.stdout)
    from importlib import resources

    jsonschema.validate(data, json.loads(resources.files("vibcalc").joinpath("schema.json").read_text()))
    s = data["sweep"]
    assert len(s["points"]["parameters"]["delta"]) == len(s["points"]["stable"]) == 33
    assert len(s["floquet"]["largest_multiplier"]) == len(s["floquet"]["multipliers"]) == 33
    grows = [m > 1 + 1e-6 for m in s["floquet"]["largest_multiplier"]]
    assert grows == [not x for x in s["points"]["stable"]]
    assert all(c["how"] in ("multiplier +1", "multiplier −1", "multipliers meet") for c in s["crossings"])
    tsv = runner.invoke(app, [*args, "--format", "tsv"])
    assert tsv.exit_code == 0, tsv.stderr
    rows = [r.split("\t") for r in tsv.stdout.splitlines() if r and not r.startswith("#")]
    grid = [r for r in rows if len(r) == 6][1:]  # a header, then delta, eps, T, max |μ|, σ, stable
    assert len(grid) == 33 and [r[5] for r in grid] == ["yes" if x else "no" for x in s["points"]["stable"]]
    import vibcalc

    frame = vibcalc.load(str(STRUTT)).sweep("delta=-0.5:2:11n", "eps=0:1:3n").to_pandas()
    csv = frame.to_csv(index=False).splitlines()
    assert csv[0].split(",")[-3:] == ["period_s", "largest_multiplier", "stable"] and len(csv) == 34
    assert frame["largest_multiplier"].tolist() == pytest.approx(s["floquet"]["largest_multiplier"], rel=1e-12)
    result = run(STRUTT.read_text(), [parse_axis("delta=-0.5:2:11n"), parse_axis("eps=0:1:3n")])
    panel = sweep_figure(result).panels[0]
    unstable, edges = panel.series
    assert sorted(zip(unstable.x, unstable.y)) == sorted(map(tuple, result.grid[~result.stable].tolist()))
    assert list(edges.x) == [c.value for c in result.crossings]


def test_jobs_give_the_same_numbers(runner):
    args = ["sweep", str(STRUTT), "delta=-0.5:2:26n", "eps=0:1:3n", "--json"]
    one = runner.invoke(app, args)
    two = runner.invoke(app, [*args, "--jobs", "2"])
    assert one.exit_code == two.exit_code == 0
    assert json.loads(one.stdout)["sweep"] == json.loads(two.stdout)["sweep"]


def test_a_campbell_request_is_refused(runner):
    done = runner.invoke(app, ["sweep", str(MATHIEU), "W=1:3:5n", "--campbell", "W"])
    assert done.exit_code == 2  # a usage error
    assert "no Campbell diagram" in done.stderr
