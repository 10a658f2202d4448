"""--export: the exported matrices, loaded back with numpy/scipy, reproduce the eigenvalues vibcalc prints.

The round trip is independent of vibcalc's own eigen-solver: the test reads the
file with numpy.load / scipy.io.loadmat / json / a hand-written CSV reader,
takes numpy's eigenvalues of the exported A (and of the exported M, C, G, K
assembled by hand into a state matrix) and compares them with the frequencies,
damping ratios and growth rates of vibcalc's JSON.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from vibcalc import answers as rp
from vibcalc.analysis import Analysis
from vibcalc.analysis.response import linear_system
from vibcalc.errors import PhysicsError, UsageError
from vibcalc.lang.build import load
from vibcalc.mechanics import Mechanics
from vibcalc.render.export import write_export

PROBLEMS = Path(__file__).resolve().parent.parent / "problems"
VALUES = {"point-on-circle": {"m": "1", "g": "9.81", "R": "2"}}  # an implicit constraint: u1 on its tangent
CASES = ["two-mass-three-springs", "damped-two-dof", "vibration-absorber", "gyroscopic-stabilised", "point-on-circle"]


def _problem(name: str, **overrides: str):
    path = PROBLEMS / f"{name}.txt"
    return load(path.read_text(encoding="utf-8"), str(path), overrides=overrides or None)


def read_csv(path: Path) -> dict:
    """The CSV layout of docs/json.md: [NAME] sections; matrices with a header row and row names."""
    sections: dict[str, list[list[str]]] = {}
    current = None
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#") or not line:
            continue
        if line.startswith("[") and line.endswith("]"):
            current = line[1:-1]
            sections[current] = []
        else:
            sections[current].append(line.split(","))
    out: dict = {"coordinates": [row[0] for row in sections["coordinates"]]}
    out["equilibrium"] = np.array([float(v) for _, v in sections["equilibrium"][1:]])
    for name in ("M", "C", "G", "K", "A", "B"):
        if name in sections:
            out[name] = np.array([[float(x) for x in row[1:]] for row in sections[name][1:]])
    return out


def read(path: Path) -> dict:
    if path.suffix == ".npz":
        with np.load(path) as data:  # no pickle: names are plain string arrays
            return {k: data[k] for k in data.files}
    if path.suffix == ".mat":
        from scipy.io import loadmat

        data = loadmat(path)
        data["coordinates"] = [str(c[0][0]) for c in data["coordinates"]]
        return data
    if path.suffix == ".json":
        data = json.loads(path.read_text(encoding="utf-8"))
        return {k: np.array(v) if k in ("M", "C", "G", "K", "A", "B", "equilibrium") else v for k, v in data.items()}
    return read_csv(path)


def printed_eigenvalues(data: dict) -> list[complex]:
    """The eigenvalues s the JSON's modes describe (both of each oscillating pair)."""
    out = []
    for mode in data["modes"]:
        if mode["growth_rate_per_s"] is not None and mode["omega_d_rad_s"] is None:
            out.append(complex(mode["growth_rate_per_s"], 0))
            continue
        if mode["zeta"] is None:  # undamped: s = ±iω
            w = mode["omega_rad_s"]
            out += [complex(0, w), complex(0, -w)]
        else:
            modulus = mode["eigenvalue_modulus_rad_s"] or mode["omega_rad_s"]
            re = -mode["zeta"] * modulus
            out += [complex(re, mode["omega_d_rad_s"]), complex(re, -mode["omega_d_rad_s"])]
    return out


def _match(found, printed) -> None:
    found = sorted(found, key=lambda s: (round(s.imag, 6), s.real))
    printed = sorted(printed, key=lambda s: (round(s.imag, 6), s.real))
    assert len(found) == len(printed)
    scale = max(abs(s) for s in printed)
    for a, b in zip(found, printed):
        assert abs(a - b) < 1e-7 * scale, (found, printed)


@pytest.mark.parametrize("suffix", [".npz", ".mat", ".csv", ".json"])
@pytest.mark.parametrize("name", CASES)
def test_exported_matrices_reproduce_the_printed_eigenvalues(name, suffix, tmp_path):
    problem = _problem(name, **VALUES.get(name, {}))
    report, analysis = rp.analysed(problem)
    data = report.to_dict()
    target = tmp_path / f"out{suffix}"
    write_export(linear_system(analysis), str(target), report.title, report.file)
    exported = read(target)
    printed = printed_eigenvalues(data)
    _match(np.linalg.eigvals(exported["A"]), printed)
    # the same from M, C, G, K assembled by hand (x = (q, q'))
    M, C, G, K = (np.asarray(exported[k], dtype=float) for k in ("M", "C", "G", "K"))
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C + G)]])
    _match(np.linalg.eigvals(A), printed)
    assert list(exported["coordinates"]) == data["matrices"]["coordinates"]


def test_forces_give_B_at_the_files_frequency(tmp_path):
    report, analysis = rp.analysed(_problem("vibration-absorber"))
    target = tmp_path / "absorber.npz"
    assert write_export(linear_system(analysis), str(target)) == "M, C, G, K, A, B"
    with np.load(target) as data:
        B, frequency = data["B"], float(data["frequency"])
        A = data["A"]
    assert frequency == 20.0
    # x' = A x + B (cos Ωt, sin Ωt): the steady state x = Re(X e^{iΩt}), (iΩ − A) X = B (1, −i)
    X = np.linalg.solve(1j * frequency * np.eye(4) - A, B @ np.array([1.0, -1j]))
    assert abs(X[0]) < 1e-12 and abs(X[1]) == pytest.approx(10 / 80, rel=1e-12)  # Den Hartog: x stands still


def test_symbolic_matrices_are_refused_and_no_file_is_written(tmp_path):
    problem = _problem("spring-pendulum")  # m, k, l0, g without values
    analysis = Analysis(Mechanics(problem))
    with pytest.raises(PhysicsError, match="cannot export M: it is symbolic"):
        linear_system(analysis)
    assert list(tmp_path.iterdir()) == []


def test_unknown_suffix_is_a_usage_error(tmp_path):
    analysis = Analysis(Mechanics(_problem("two-mass-three-springs")))
    with pytest.raises(UsageError, match="unknown file type .txt"):
        write_export(linear_system(analysis), str(tmp_path / "out.txt"))
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_nothing_behind(tmp_path, monkeypatch):
    from vibcalc.render import export

    analysis = Analysis(Mechanics(_problem("two-mass-three-springs")))

    def broken(data, stream):
        stream.write(b"half")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(export, "_npz", broken)
    with pytest.raises(Exception, match="No space left"):
        write_export(linear_system(analysis), str(tmp_path / "out.npz"))
    assert list(tmp_path.iterdir()) == []


def test_csv_is_one_readable_file(tmp_path):
    analysis = Analysis(Mechanics(_problem("two-mass-three-springs")))
    target = tmp_path / "out.csv"
    write_export(linear_system(analysis), str(target), "Two masses", "two.txt")
    text = target.read_text(encoding="utf-8")
    assert text.startswith("# vibcalc export: Two masses (two.txt)")
    assert "[M]\n,x1,x2\nx1," in text and "[A]\n,x1,x2,x1',x2'\n" in text


# ---- the command line: vibcalc freq/modes --export -----------------------------------------------


@pytest.mark.parametrize("command", ["freq", "modes"])
@pytest.mark.parametrize("suffix", [".npz", ".mat", ".csv", ".json"])
def test_cli_export_round_trip_reproduces_the_printed_eigenvalues(runner, tmp_path, command, suffix):
    from vibcalc.cli import app

    target = tmp_path / f"quarter-car{suffix}"
    result = runner.invoke(app, [command, str(PROBLEMS / "quarter-car.txt"), "--json", "--export", str(target)])
    assert result.exit_code == 0, result.stderr
    assert f"wrote M, C, G, K, A to {target}" in result.stderr
    printed = printed_eigenvalues(json.loads(result.stdout))
    _match(np.linalg.eigvals(read(target)["A"]), printed)


def test_cli_export_refusals(runner, tmp_path):
    from vibcalc.cli import app

    symbolic = runner.invoke(app, ["freq", str(PROBLEMS / "spring-pendulum.txt"), "--export", str(tmp_path / "s.npz")])
    assert symbolic.exit_code == 1 and symbolic.stdout == ""
    assert "cannot export M: it is symbolic" in symbolic.stderr
    suffix = runner.invoke(app, ["freq", str(PROBLEMS / "pulley.txt"), "--export", str(tmp_path / "s.xlsx")])
    assert suffix.exit_code == 2
    two = runner.invoke(
        app, ["freq", str(PROBLEMS / "pulley.txt"), str(PROBLEMS / "pulley.txt"), "--export", str(tmp_path / "s.npz")]
    )
    assert two.exit_code == 2
    missing = runner.invoke(app, ["freq", str(PROBLEMS / "pulley.txt"), "--export", str(tmp_path / "no" / "s.npz")])
    assert missing.exit_code == 3 and missing.stdout == "" and "cannot write" in missing.stderr
    assert "[E501]" in missing.stderr
    assert list(tmp_path.iterdir()) == []
