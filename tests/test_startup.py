"""Start-up: what the console script's process imports, and that its shortcuts change no answer."""

from __future__ import annotations

import ast
import json
import subprocess
import sys

from conftest import PROBLEMS_DIR

PULLEY = str(PROBLEMS_DIR / "pulley.txt")

# the console script ends with os._exit once its atexit handlers have run: the listing is one of them
RUN_AND_LIST = (
    "import atexit, gc, sys\n"
    "sys.argv = ['vibcalc', 'freq', {path!r}, '-q']\n"
    "from vibcalc.__main__ import main\n"
    "def listing():\n"
    "    units = sys.modules.get('sympy.physics.units')\n"
    "    tensor = sys.modules.get('sympy.tensor.tensor')\n"
    "    loaded = [m for m in ('scipy', 'rich', 'pydantic', 'sympy.physics.vector', 'sympy.physics.mechanics',\n"
    "                          'sympy.combinatorics', 'vibcalc.answers.verify', 'vibcalc.answers.sweep',\n"
    "                          'vibcalc.answers.derive', 'vibcalc.answers.response', 'vibcalc.analysis.steady',\n"
    "                          'vibcalc.analysis.nonholonomic', 'vibcalc.analysis.numeric_motion')\n"
    "              if m in sys.modules]\n"
    "    sys.stderr.write(repr((type(units).__name__, type(tensor).__name__, loaded, gc.isenabled())))\n"
    "atexit.register(listing)\n"
    "main()\n"
)


def test_a_plain_run_loads_no_units_tensors_scipy_rich_vector_or_combinatorics_package_nor_other_answers():
    # the general route's start-up: the pulley's -q takes the sympy-free route otherwise (it loads no sympy)
    general = RUN_AND_LIST.format(path=PULLEY).replace(
        "main()\n",
        "import vibcalc.cli.commands.modal as modal\nmodal._numeric_frequencies = lambda job, given: None\nmain()\n",
    )
    done = subprocess.run([sys.executable, "-c", general], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0
    # neither package is loaded for real (a stand-in where sympy asked: Add.flatten; simplify, if it ran), nothing
    # else is, and the collector runs again
    units, tensor, loaded, collecting = ast.literal_eval(done.stderr.strip().splitlines()[-1])
    assert units in ("NoneType", "_NotLoaded") and tensor == "_NotLoaded", done.stderr
    assert loaded == [] and collecting, done.stderr


def test_the_quick_exit_keeps_the_exit_code_and_every_output(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("coordinates: x\nmass m at y\n", encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "freq", "-q", PULLEY, str(bad), PULLEY],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 1
    assert done.stdout.splitlines() == [f"# {PULLEY}", "14.1421356237", f"# {PULLEY}", "14.1421356237"]
    assert "bad.txt:2:" in done.stderr


def test_the_units_stand_in_answers_as_sympy_does():
    code = (
        "import sys\n"
        "from vibcalc.__main__ import _NotLoadedFinder\n"
        "_NotLoadedFinder.names.add('sympy.physics.units')\n"
        "sys.meta_path.insert(0, _NotLoadedFinder())\n"
        "import sympy as sp\n"
        "x = sp.Symbol('x')\n"
        "print(sp.simplify(sp.sin(x)**2 + sp.cos(x)**2), sp.solve(x**2 - 4, x))\n"
        "import sympy.physics.units as u\n"  # asked for anything else: the real module, from then on
        "from sympy.physics.units import Quantity\n"
        "print(sp.simplify(3*u.meter + 2*u.meter), u.Quantity is Quantity, isinstance(u.meter, Quantity))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stdout.split("\n")[:2] == ["1 [-2, 2]", "5*meter True True"], done.stderr


def test_the_tensor_stand_in_answers_as_sympy_does():
    code = (
        "import sys\n"
        "from vibcalc.__main__ import _NotLoadedFinder\n"
        "_NotLoadedFinder.names.add('sympy.tensor.tensor')\n"
        "sys.meta_path.insert(0, _NotLoadedFinder())\n"
        "import sympy as sp\n"
        "x, y = sp.symbols('x y')\n"
        "print(sp.expand((x + y)**2 - x*y), 'sympy.combinatorics' in sys.modules)\n"
        "from sympy.tensor.tensor import TensorIndexType, tensor_indices, TensorHead\n"  # the real module now
        "L = TensorIndexType('L'); i = tensor_indices('i', L); A = TensorHead('A', [L]); B = TensorHead('B', [L])\n"
        "print(type(A(i) + B(i)).__name__, type(sys.modules['sympy.tensor.tensor']).__name__)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stdout.split("\n")[:2] == ["x**2 + x*y + y**2 False", "TensAdd module"], done.stderr


def test_the_console_script_gives_the_same_json_as_a_plain_import(runner):
    from vibcalc.cli import app

    for name in ("pulley", "double-pendulum", "rotating-hoop"):
        path = str(PROBLEMS_DIR / f"{name}.txt")
        ours = subprocess.run(
            [sys.executable, "-m", "vibcalc", "freq", "--json", path], capture_output=True, text=True, timeout=300
        )
        plain = runner.invoke(app, ["freq", "--json", path])
        assert ours.returncode == 0 and plain.exit_code == 0
        assert _numbers(json.loads(ours.stdout)) == _numbers(json.loads(plain.stdout))


def _numbers(data):
    """The results without their closed forms, numbers to 12 digits: whether a closed form is found within
    its short CPU budget depends on how warm sympy's caches are (a fresh process against the test's), and a
    matrix evaluated at a closed-form equilibrium (cos θ = g/(RΩ²)) is rounded once, at the number found for
    it in the last digit or so."""
    if isinstance(data, dict):
        return {
            k: _numbers(v)
            for k, v in data.items()
            if k not in ("expr", "latex", "notes", "symbols", "omega_squared") and "closed_form" not in k
        }
    if isinstance(data, list):
        return [_numbers(v) for v in data]
    if isinstance(data, float):
        return float(f"{data:.12g}")
    return data


def test_a_command_run_alone_answers_as_the_whole_command_line(runner):
    """main() builds a command line with the one command it runs: its help and its errors are the same."""
    from vibcalc import cli

    assert set(cli.MODULE_OF) == {c.name for c in cli.app.registered_commands if c.name} | {
        "check",
        "derive",
        "verify",
        "response",
        "sweep",
        "simulate",
        "examples",
        "docs",
    }
    for name in cli.MODULE_OF:
        for args in ([name, "--help"], [name, "--no-such-option"]):
            alone = runner.invoke(cli._app_for(args), args)
            whole = runner.invoke(cli.app, args)
            assert (alone.exit_code, alone.stdout, alone.stderr) == (whole.exit_code, whole.stdout, whole.stderr)
    assert cli._app_for(["--help"]) is cli.app and cli._app_for([]) is cli.app


# a fresh process using the API (no console-script stand-ins): which modules each closed-form attempt imported
HOOP_AFTER = (
    "import json, sys\n"
    "{before}\n"
    "from vibcalc import api\n"
    "print(json.dumps(api.load({path!r}).freq().to_dict()['equilibria']))\n"
)


def test_the_closed_forms_do_not_depend_on_importing_the_units_package():
    """sympy's simplify imports sympy.physics.units (≈ 0.13 s of CPU) on its first call: within the 0.3 s
    budget the equilibria's closed forms once had, that import alone made a slower machine miss acos(g/(RΩ²)).
    No step is timed now: the hoop's equilibria are the same whether the package was loaded before or not."""
    hoop = str(PROBLEMS_DIR / "rotating-hoop.txt")
    outputs = []
    for before in ("pass", "import sympy.physics.units"):
        code = HOOP_AFTER.format(before=before, path=hoop)
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    assert outputs[0] == outputs[1]
    assert "acos(g/(Omega**2*R))" in outputs[0]


def test_the_members_frequency_equations_load_no_scipy_optimize():
    """A cantilever with a tip mass (an elastic-end equation), a shaft (a classical one) and a Timoshenko
    beam (its determinant's scan): their roots come from vibcalc.brent, scipy.optimize is not imported."""
    files = [str(PROBLEMS_DIR / name) for name in ("cantilever-tip-mass.txt", "free-shaft.txt", "timoshenko-beam.txt")]
    code = (
        "import atexit, sys\n"
        f"sys.argv = ['vibcalc', 'freq', '-q', *{files!r}]\n"
        "from vibcalc.__main__ import main\n"
        "atexit.register(lambda: sys.stderr.write(repr('scipy.optimize' in sys.modules)))\n"
        "main()\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("# ") == 3 and done.stderr.strip().endswith("False"), done.stderr


# the faults of 500 calls 300 deep, in the console script's run and in a plain frame of the same process
FRAME_STACK = (
    "import json, resource, sys\n"
    "import vibcalc.cli\n"
    "from vibcalc.__main__ import main\n"
    "def down(n):\n"
    "    return 0 if n == 0 else down(n - 1) + 1\n"
    "def faults():\n"
    "    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt\n"
    "    for _ in range(500):\n"
    "        down(300)\n"
    "    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before\n"
    "def run():\n"
    "    sys.stdout.write(json.dumps([faults(), plain]))\n"
    "    return 0\n"
    "plain = faults()\n"
    "vibcalc.cli.main = run\n"
    "sys.argv = ['vibcalc', 'freq', '-q', 'x.txt']\n"
    "main()\n"
)


def test_the_runs_calls_do_not_map_a_frame_chunk_each():
    """300 frames fill more than CPython's 16 KiB chunk of the frame stack: in a plain frame each of the 500
    descents maps a fresh chunk (a page fault at least, ru_minflt), in the console script's run none does."""
    done = subprocess.run([sys.executable, "-c", FRAME_STACK], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    in_run, plain = json.loads(done.stdout)
    assert plain >= 500 and in_run < 50, (in_run, plain)
