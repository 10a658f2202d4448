"""``--modes N``: only the N lowest modes, checked against eigenproblems built by hand in numpy.

The truth is the full eigenproblem of M and K written out here from the element list (not read from
vibcalc): ``scipy.linalg.eigh(K, M)`` for the undamped systems, the state-space matrix's eigenvalues for
the damped one, then the first N. Each solver path is exercised: a tridiagonal chain and a banded one
(LAPACK's select-by-index), a dense mass matrix of more than BANDED_FROM coordinates (``eigh`` with
``subset_by_index``), and a small system (solved whole and cut).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.linalg import eigh

from vibcalc import answers as rp
from vibcalc import api
from vibcalc.errors import UsageError
from vibcalc.lang.build import load
from vibcalc.numeric.eigen import BANDED_FROM


def _chain_text(n: int, fixed: bool = True, second_neighbours: bool = False) -> str:
    """n masses m·(1 + i/(2n)) on a line, springs k·(1 + i²/n²) between neighbours (and k/3 between
    second neighbours), to walls at both ends when ``fixed``."""
    lines = [
        f"parameters: N = {n}, m = 2, k = 300",
        "coordinates: x[1..N]",
        "for i in 1..N: mass m*(1 + i/(2*N)) at x[i]",
        "for i in 1..N-1: spring k*(1 + i^2/N^2) stretch x[i+1] - x[i]",
    ]
    if fixed:
        lines += ["spring k stretch x[1]", "spring 2*k stretch -x[N]"]
    if second_neighbours:
        lines.append("for i in 1..N-2: spring k/3 stretch x[i+2] - x[i]")
    return "\n".join(lines) + "\n"


def _chain_matrices(n: int, fixed: bool = True, second_neighbours: bool = False) -> tuple[np.ndarray, np.ndarray]:
    m, k = 2.0, 300.0
    M = np.diag([m * (1 + i / (2 * n)) for i in range(1, n + 1)])
    K = np.zeros((n, n))

    def spring(a: int, b: int | None, stiffness: float) -> None:  # between x_a and x_b (b None: a wall)
        K[a, a] += stiffness
        if b is not None:
            K[b, b] += stiffness
            K[a, b] -= stiffness
            K[b, a] -= stiffness

    for i in range(1, n):
        spring(i - 1, i, k * (1 + i**2 / n**2))
    if fixed:
        spring(0, None, k)
        spring(n - 1, None, 2 * k)
    if second_neighbours:
        for i in range(1, n - 1):
            spring(i - 1, i + 1, k / 3)
    return M, K


def _omegas(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    w2 = eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None))


@pytest.mark.parametrize(
    ("n", "second", "count"),
    [(BANDED_FROM + 6, False, 5), (BANDED_FROM + 6, True, 4), (BANDED_FROM + 6, False, 1)],
    ids=["tridiagonal", "banded", "one"],
)
def test_long_chain_lowest_modes_match_the_full_eigenproblem(n: int, second: bool, count: int) -> None:
    M, K = _chain_matrices(n, second_neighbours=second)
    truth = _omegas(M, K)[:count]
    report = rp.mode_shapes(load(_chain_text(n, second_neighbours=second)), modes=count)
    assert len(report.modes) == count
    assert [md.index for md in report.modes] == list(range(1, count + 1))
    assert all(md.kind == "oscillatory" for md in report.modes)
    np.testing.assert_allclose([md.omega for md in report.modes], truth, rtol=1e-9)
    assert report.findings.modal.selection == (count, n)
    # the mass-normalised shapes are those of the full problem (up to sign)
    _, vectors = eigh(K, M)
    for md, j in zip(report.modes, range(count)):
        phi = np.array(md.shape_mass_normalised)
        assert abs(phi @ M @ phi - 1) < 1e-9
        assert abs(abs(phi @ M @ vectors[:, j]) - 1) < 1e-8


def test_a_cut_solve_gives_the_numbers_of_the_whole_one() -> None:
    n = BANDED_FROM + 6
    problem = load(_chain_text(n))
    whole = rp.frequencies(problem)
    cut = rp.frequencies(load(_chain_text(n)), modes=7)
    assert len(whole.modes) == n and whole.findings.modal.selection is None
    np.testing.assert_allclose([md.omega for md in cut.modes], [md.omega for md in whole.modes[:7]], rtol=1e-10)
    assert cut.findings.equilibrium.stability == whole.findings.equilibrium.stability == "stable"


def _relative_chain(n: int) -> tuple[str, np.ndarray, np.ndarray]:
    """Coordinates u_i = x_i − x_{i−1} (each spring's stretch): M = Jᵀ diag(m) J is full, K diagonal."""
    text = "\n".join(
        [
            f"parameters: N = {n}, m = 1, k = 50",
            "coordinates: u[1..N]",
            "point P[0] = O",
            "for i in 1..N: point P[i] = P[i-1] + (u[i], 0)",
            "for i in 1..N: mass m*(1 + i/N) at P[i]",
            "for i in 1..N: spring k*(2 + i/N) stretch u[i]",
        ]
    )
    J = np.tril(np.ones((n, n)))  # x_i = Σ_{j ≤ i} u_j
    masses = np.array([1 + i / n for i in range(1, n + 1)])
    M = J.T @ np.diag(masses) @ J
    K = np.diag([50 * (2 + i / n) for i in range(1, n + 1)])
    return text + "\n", M, K


def test_dense_mass_matrix_uses_the_subset_of_the_full_eigh() -> None:
    n = BANDED_FROM + 2
    text, M, K = _relative_chain(n)
    report = rp.frequencies(load(text), modes=3)
    np.testing.assert_allclose([md.omega for md in report.modes], _omegas(M, K)[:3], rtol=1e-9)
    assert report.findings.modal.selection == (3, n)


def test_free_chain_keeps_its_rigid_body_mode_and_stability() -> None:
    """Free-free: ω = 0 is the lowest; the stability word (neutral) is that of every mode."""
    n = BANDED_FROM + 4
    M, K = _chain_matrices(n, fixed=False)
    truth = _omegas(M, K)
    report = rp.frequencies(load(_chain_text(n, fixed=False)), modes=3)
    assert [md.kind for md in report.modes] == ["rigid-body", "oscillatory", "oscillatory"]
    assert report.modes[0].omega == 0.0
    np.testing.assert_allclose([md.omega for md in report.modes[1:]], truth[1:3], rtol=1e-9)
    assert report.findings.equilibrium.stability == "neutral"


def test_small_system_is_solved_whole_and_cut() -> None:
    M, K = _chain_matrices(4)
    report = rp.frequencies(load(_chain_text(4)), modes=2)
    np.testing.assert_allclose([md.omega for md in report.modes], _omegas(M, K)[:2], rtol=1e-10)
    assert report.findings.modal.selection == (2, 4)


def test_more_modes_than_there_are_lists_them_all() -> None:
    M, K = _chain_matrices(3)
    report = rp.frequencies(load(_chain_text(3)), modes=10)
    np.testing.assert_allclose([md.omega for md in report.modes], _omegas(M, K), rtol=1e-10)
    assert report.findings.modal.selection == (10, 3)


DAMPED = """parameters: m1 = 1, m2 = 2, m3 = 0.5, k = 400, c1 = 3, c2 = 8
coordinates: x1, x2, x3
mass m1 at x1
mass m2 at x2
mass m3 at x3
spring k stretch x1
spring 2*k stretch x2 - x1
spring k stretch x3 - x2
damper c1 rate x1'
damper c2 rate x3' - x2'
"""


def test_damped_modes_are_the_lowest_by_the_eigenvalue_modulus() -> None:
    """Damped: the order is |s| of the state-space eigenvalues (one a complex pair), built here by hand."""
    M = np.diag([1.0, 2.0, 0.5])
    K = np.array([[400 + 800, -800, 0], [-800, 800 + 400, -400], [0, -400, 400]], dtype=float)
    C = np.array([[3, 0, 0], [0, 8, -8], [0, -8, 8]], dtype=float)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-Minv @ K, -Minv @ C]])
    s = np.linalg.eigvals(A)
    pairs = sorted(abs(x) for x in s if x.imag > 1e-9)
    assert len(pairs) == 3  # every mode underdamped: one |s| each
    whole = rp.frequencies(load(DAMPED))
    assert [md.modulus for md in whole.modes] == sorted(md.modulus for md in whole.modes)
    for count in (1, 2):
        report = rp.frequencies(load(DAMPED), modes=count)
        np.testing.assert_allclose([md.modulus for md in report.modes], pairs[:count], rtol=1e-9)
        assert [md.zeta for md in report.modes] == [md.zeta for md in whole.modes[:count]]


UNSTABLE = """parameters: m = 1, k = 10, g = 9.81, l = 1
coordinates: theta, x
point P = (l*sin(theta), l*cos(theta))
mass m at P
mass m at x
spring k stretch x
gravity g
about theta = 0
"""


def test_a_growing_mode_comes_first() -> None:
    """An inverted pendulum beside an oscillator: ω² = −g/l < k/m, the divergence is the lowest mode."""
    report = rp.frequencies(load(UNSTABLE), modes=1)
    assert [md.kind for md in report.modes] == ["unstable"]
    assert report.modes[0].growth_rate == pytest.approx(np.sqrt(9.81), rel=1e-10)
    assert report.findings.equilibrium.stability == "unstable"


def test_a_massless_direction_counts_as_the_highest() -> None:
    """Condensed statically, a direction without inertia has an infinite frequency: the first to go."""
    from pathlib import Path

    text = (Path(__file__).parent.parent / "problems" / "massless-slider-pendulum.txt").read_text()
    whole = rp.frequencies(load(text))
    assert [md.kind for md in whole.modes] == ["oscillatory", "massless"]
    report = rp.frequencies(load(text), modes=1)
    assert [md.kind for md in report.modes] == ["oscillatory"]
    assert report.modes[0].omega == whole.modes[0].omega
    assert report.findings.modal.selection == (1, 2)


def test_unprovable_order_of_closed_forms_is_refused() -> None:
    text = "coordinates: x, y\nparameters: m1, m2, k1, k2\nmass m1 at x\nmass m2 at y\n"
    text += "spring k1 stretch x\nspring k2 stretch y\n"
    with pytest.raises(UsageError, match="cannot prove which closed-form frequencies are the lowest"):
        rp.frequencies(load(text), modes=1)
    assert len(rp.frequencies(load(text), modes=2).modes) == 2  # every mode: no order needed


@pytest.mark.parametrize("bad", [0, -3, 2.5, True, "3"])
def test_the_count_must_be_a_whole_number_from_one(bad: object) -> None:
    with pytest.raises(UsageError, match="whole number"):
        api.parse(_chain_text(3)).freq(modes=bad)  # type: ignore[arg-type]


def test_api_passes_the_count_and_says_so() -> None:
    M, K = _chain_matrices(5)
    result = api.parse(_chain_text(5)).modes(modes=2)
    np.testing.assert_allclose(result.frequencies, _omegas(M, K)[:2], rtol=1e-10)
    assert result.mode_selection == (2, 5)
    assert result.to_dict()["mode_selection"] == {"requested": 2, "listed": 2, "total": 5}


def _cli(runner, *args: str):
    from vibcalc.cli import app

    return runner.invoke(app, list(args))


@pytest.fixture
def chain_file(tmp_path):
    path = tmp_path / "chain.txt"
    path.write_text(_chain_text(5))
    return str(path)


def test_every_format_says_which_modes_it_lists(chain_file: str) -> None:
    from typer.testing import CliRunner

    runner = CliRunner()
    M, K = _chain_matrices(5)
    truth = _omegas(M, K)
    for fmt in ("table", "plain", "markdown", "latex"):
        result = _cli(runner, "modes", chain_file, "--modes", "2", "--format", fmt)
        assert result.exit_code == 0, result.output
        assert "lowest of 5 modes" in result.stdout, fmt
    tsv = _cli(runner, "freq", chain_file, "--modes", "2", "--format", "tsv").stdout.strip().splitlines()
    assert len(tsv) == 1 + 2  # the header and two modes
    quiet = _cli(runner, "freq", chain_file, "--modes", "2", "-q").stdout.split()
    np.testing.assert_allclose([float(x) for x in quiet], truth[:2], rtol=1e-9)
    data = json.loads(_cli(runner, "freq", chain_file, "--modes", "2", "--json").stdout)
    assert data["mode_selection"] == {"requested": 2, "listed": 2, "total": 5}
    assert len(data["modes"]) == 2
    every = json.loads(_cli(runner, "freq", chain_file, "--json").stdout)
    assert "mode_selection" not in every and len(every["modes"]) == 5


def test_json_with_modes_follows_the_schema(chain_file: str) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    from importlib.resources import files

    from typer.testing import CliRunner

    schema = json.loads(files("vibcalc").joinpath("schema.json").read_text())
    data = json.loads(_cli(CliRunner(), "freq", chain_file, "--modes", "9", "--json").stdout)
    assert data["mode_selection"] == {"requested": 9, "listed": 5, "total": 5}
    jsonschema.validate(data, schema)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--modes", "0"], "0 is out of range: 1 or more"),
        (["--modes", "x"], "'x' is not a whole number"),
        (["--modes", "2", "--expect", "3"], "leave out --modes"),
    ],
)
def test_bad_counts_are_usage_errors(chain_file: str, args: list[str], message: str) -> None:
    from typer.testing import CliRunner

    result = _cli(CliRunner(), "freq", chain_file, *args)
    assert result.exit_code == 2
    assert message in result.output
    assert result.stdout == "" or "Usage" in result.output
