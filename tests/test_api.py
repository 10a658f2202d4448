"""The Python API (``import vibcalc``): answers against closed forms and hand-built
matrices, the JSON data view shared with the CLI, errors, threads, notebook display."""

from __future__ import annotations

import doctest
import io
import json
import math
import subprocess
import sys
import threading
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import pytest
import sympy as sp

import vibcalc
from vibcalc.cli import Environment, main

ROOT = Path(__file__).resolve().parent.parent
PULLEY = ROOT / "problems" / "pulley.txt"
TWO_MASS = ROOT / "problems" / "two-mass-three-springs.txt"
SCHEMA = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))


def test_import_is_light_and_the_api_loads_on_first_use():
    code = (
        "import sys, vibcalc\n"
        "heavy = [m for m in ('sympy', 'numpy', 'scipy', 'lark') if m in sys.modules]\n"
        "names = sorted(vibcalc.__all__)\n"
        "[getattr(vibcalc, n) for n in names]\n"
        "print(repr(heavy))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


def test_all_names_exist_and_errors_are_one_hierarchy():
    for name in vibcalc.__all__:
        assert hasattr(vibcalc, name), name
    for cls in (vibcalc.ParseError, vibcalc.ModelError, vibcalc.PhysicsError, vibcalc.UsageError):
        assert issubclass(cls, vibcalc.VibcalcError)
    with pytest.raises(AttributeError):
        vibcalc.no_such_name  # noqa: B018


def test_pulley_frequency_is_the_lecture_notes_closed_form():
    problem = vibcalc.load(PULLEY)
    m, k, a, I_c = 2.0, 800.0, 0.1, 0.02  # the file's values; Tutorial 2.1: ω = sqrt(k/(m + I_c/a²))
    result = problem.freq()
    assert result.frequencies == pytest.approx((math.sqrt(k / (m + I_c / a**2)),), rel=1e-12)
    assert result.frequencies_hz[0] == pytest.approx(math.sqrt(k / (m + I_c / a**2)) / (2 * math.pi), rel=1e-12)
    again = problem.freq(set={"k": 1200})
    assert again.frequencies[0] == pytest.approx(math.sqrt(1200 / (m + I_c / a**2)), rel=1e-12)
    assert problem.freq(set={"k": "1200"}).frequencies == again.frequencies
    symbols = {s.name: s for s in result.modes[0].closed_form.free_symbols}
    expected = sp.sqrt(symbols["k"] / (symbols["m"] + symbols["I_c"] / symbols["a"] ** 2))
    assert sp.simplify(result.modes[0].closed_form - expected) == 0


def test_matrices_as_sympy_and_as_numpy_match_hand_built_ones():
    # two masses between three springs: M = diag(m1, m2), K = [[k1+k2, -k2], [-k2, k2+k3]]
    text = (
        "coordinates: x1, x2\nparameters: m1 = 1, m2 = 2, k1 = 10, k2 = 20, k3 = 30\n"
        "mass m1 at x1\nmass m2 at x2\nspring k1 stretch x1\nspring k2 stretch x2 - x1\nspring k3 stretch x2\n"
    )
    result = vibcalc.parse(text, name="chain.txt").modes()
    arrays = result.matrices.arrays()
    M, K = np.diag([1.0, 2.0]), np.array([[30.0, -20.0], [-20.0, 50.0]])
    np.testing.assert_allclose(arrays["mass"], M)
    np.testing.assert_allclose(arrays["stiffness"], K)
    assert isinstance(result.matrices.stiffness, sp.MatrixBase)
    assert result.matrices.coordinates == ("x1", "x2")
    import scipy.linalg

    omega = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True))
    assert result.frequencies == pytest.approx(tuple(omega), rel=1e-9)
    for mode, w in zip(result.modes, omega):
        shape = np.array(mode.shape)
        np.testing.assert_allclose(K @ shape, w**2 * (M @ shape), atol=1e-8)


def _cli_json(*args: str) -> dict:
    out, err = io.StringIO(), io.StringIO()
    env = Environment(None, out, err, False, False, False)
    assert main(list(args), env=env) == 0, err.getvalue()
    return json.loads(out.getvalue())


@pytest.mark.parametrize("command", ["check", "freq", "modes", "derive"])
def test_to_dict_is_the_clis_json(command):
    problem = vibcalc.load(PULLEY)
    result = getattr(problem, command)()
    data = result.to_dict()
    jsonschema.validate(data, SCHEMA)
    assert data == _cli_json(command, str(PULLEY), "--json")
    assert json.loads(json.dumps(data)) == data


def test_to_dict_in_another_unit_and_derive_steps():
    result = vibcalc.load(PULLEY).derive(steps=True)
    data = result.to_dict(unit="hz")
    assert data == _cli_json("derive", str(PULLEY), "--show-steps", "--json", "--unit", "hz")
    assert data["steps"] and result.equations
    with pytest.raises(vibcalc.UsageError):
        result.to_dict(unit="furlongs")


def test_verify_passes_and_says_so():
    result = vibcalc.load(PULLEY).verify()
    assert result.passed is True
    assert result.to_dict()["verification"]["passed"] is True
    with pytest.raises(vibcalc.UsageError):
        vibcalc.load(PULLEY).verify(amplitude=-1)


def test_a_worker_thread_gets_the_same_answers():
    problem = vibcalc.load(PULLEY)
    expected = problem.freq(set={"k": 1200}).to_dict()
    results: list = []
    errors: list = []

    def work():
        try:
            results.append(problem.freq(set={"k": 1200}, timeout=60).to_dict())
        except BaseException as exc:  # noqa: BLE001 - reported by the main thread
            errors.append(exc)

    thread = threading.Thread(target=work)
    thread.start()
    thread.join(timeout=300)
    assert not thread.is_alive() and not errors, errors
    assert results == [expected]


def test_errors_name_the_file_and_carry_a_code():
    with pytest.raises(vibcalc.ModelError) as info:
        vibcalc.parse("coordinates: x\nmass m at x\n", name="bad.txt")
    assert info.value.code == "E201"
    assert info.value.format().startswith("bad.txt:2:6: error: undefined name 'm'")
    assert info.value.to_dict()["file"] == "bad.txt"
    with pytest.raises(vibcalc.ParseError) as info:
        vibcalc.parse("coordinates: x\nmass m at x +\n", name="syntax.txt")
    assert info.value.code.startswith("E1") and info.value.location.startswith("syntax.txt:2:")
    with pytest.raises(vibcalc.UsageError) as info:
        vibcalc.load(PULLEY).freq(set={"kk": 1})
    assert info.value.code == "E401"
    with pytest.raises(vibcalc.UsageError):
        vibcalc.load(PULLEY).freq(set={"k": float("nan")})
    with pytest.raises(vibcalc.UsageError):
        vibcalc.load(PULLEY).freq(set={"k": [1]})  # type: ignore[dict-item]
    with pytest.raises(vibcalc.ParseError) as info:
        vibcalc.load(ROOT / "no-such-file.txt")
    assert info.value.code == "E109" and "no-such-file.txt" in info.value.format()


def test_a_value_given_is_parsed_by_the_language_never_evaluated():
    with pytest.raises(vibcalc.VibcalcError):
        vibcalc.load(PULLEY).freq(set={"k": "__import__('os').system('true')"})


def test_notebook_display_is_html_and_latex_without_ansi():
    text = PULLEY.read_text(encoding="utf-8").replace("title: Pulley", "title: <script>alert(1)</script> Pulley")
    result = vibcalc.parse(text, name="pulley.txt").freq()
    page = result._repr_html_()
    assert "<table " in page and "<script>" not in page and "&lt;script&gt;" in page
    assert "14.1421" in page
    working = vibcalc.parse(text, name="pulley.txt").derive(steps=True)._repr_latex_()
    assert working is not None and working.startswith("$$") and working.endswith("$$")
    assert "\\ddot{x}" in working
    assert "\x1b" not in page + working


def test_api_md_examples_run(monkeypatch):
    monkeypatch.chdir(ROOT)  # the examples name problems/ from the checkout's root
    result = doctest.testfile(
        str(ROOT / "docs" / "api.md"),
        module_relative=False,
        optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS,
        globs={"__name__": "__main__"},
    )
    assert result.attempted > 5 and result.failed == 0


def test_api_module_docstring_examples_run():
    import vibcalc.api

    result = doctest.testmod(vibcalc.api, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0


def test_the_notebook_runs(tmp_path, monkeypatch):
    """docs/api.ipynb executed in a kernel of this interpreter: a kernel spec made for the
    test in a private directory (JUPYTER_PATH), so no kernel the user installed is used."""
    import nbclient
    import nbformat

    prefix = tmp_path / "jupyter"
    done = subprocess.run(
        [sys.executable, "-m", "ipykernel", "install", "--prefix", str(prefix), "--name", "vibcalc-test"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    monkeypatch.setenv("JUPYTER_PATH", str(prefix / "share" / "jupyter"))
    monkeypatch.setenv("JUPYTER_PLATFORM_DIRS", "1")
    notebook = nbformat.read(ROOT / "docs" / "api.ipynb", as_version=4)
    client = nbclient.NotebookClient(
        notebook,
        kernel_name="vibcalc-test",
        timeout=300,
        resources={"metadata": {"path": str(ROOT / "docs")}},
    )
    client.execute()
    outputs = [out for cell in notebook.cells if cell.cell_type == "code" for out in cell.outputs]
    assert not [out for out in outputs if out.output_type == "error"]
    assert not [out for out in outputs if out.output_type == "stream" and out.name == "stderr"]
    html = [out.data["text/html"] for out in outputs if "text/html" in out.get("data", {})]
    latex = [out.data["text/latex"] for out in outputs if "text/latex" in out.get("data", {})]
    assert any("<table " in page and "14.1421" in page for page in html)
    assert any("\\ddot{x}" in text for text in latex)
    assert "\x1b" not in json.dumps([out for out in outputs])


SYMBOLIC = "coordinates: x\nparameters: m, k\nmass m at x\nspring k stretch x\n"


def test_every_error_names_its_file_and_code_in_a_batch(tmp_path):
    symbolic = tmp_path / "symbolic.txt"
    symbolic.write_text(SYMBOLIC, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    env = Environment(None, out, err, False, False, False)
    code = main(["verify", str(symbolic), str(PULLEY), str(tmp_path / "missing.txt"), "--json"], env=env)
    assert code == 1
    # under --json each error is one JSON line on stderr (docs/json.md, "Errors")
    errors = [json.loads(line)["error"] for line in err.getvalue().splitlines() if line.startswith("{")]
    assert len(errors) == 2
    assert (errors[0]["file"], errors[0]["code"]) == (str(symbolic), "E300")
    assert (errors[1]["file"], errors[1]["code"], errors[1]["message"]) == (
        str(tmp_path / "missing.txt"),
        "E109",
        "no such file",
    )
    assert [json.loads(line)["file"] for line in out.getvalue().splitlines()] == [str(PULLEY)]
    with pytest.raises(vibcalc.VibcalcError) as info:
        vibcalc.parse(SYMBOLIC, name="symbolic.txt").verify()
    assert info.value.code == "E300" and info.value.to_dict()["file"] == "symbolic.txt"


@pytest.mark.parametrize("option", [["--set", "kk=1"], ["--about", "q=1"]])
def test_usage_errors_exit_2_even_in_a_batch(option):
    out, err = io.StringIO(), io.StringIO()
    env = Environment(None, out, err, False, False, False)
    assert main(["freq", str(PULLEY), str(TWO_MASS), *option], env=env) == 2
    assert "[E40" in err.getvalue() and out.getvalue() == ""
