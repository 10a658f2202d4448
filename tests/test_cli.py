"""The command line, through typer's CliRunner and through real pipes."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from conftest import PROBLEMS_DIR, ROOT

from vibcalc.cli import app

PULLEY = str(PROBLEMS_DIR / "pulley.txt")
PENDULUM = str(PROBLEMS_DIR / "spring-pendulum.txt")
BAD = "coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring kk stretch x\n"


def vibcalc(*args, input=None, env=None):
    """Run the installed console script as a user would, with pipes."""
    return subprocess.run(
        [sys.executable, "-m", "vibcalc", *args],
        input=input,
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        cwd=ROOT,
        timeout=300,
    )


# ---- CliRunner ---------------------------------------------------------------------


def test_freq_default_is_plain_when_not_a_terminal(runner):
    result = runner.invoke(app, ["freq", PULLEY])
    assert result.exit_code == 0
    rows = [line for line in result.stdout.splitlines() if not line.startswith("#")]
    assert rows[0].split()[:3] == ["1", "oscillatory", "14.14213562"]
    assert "╭" not in result.stdout and "│" not in result.stdout


def test_table_format_escapes_unit_brackets(runner):
    result = runner.invoke(app, ["freq", PULLEY, "--format", "table"])
    assert result.exit_code == 0
    assert "ω [rad/s]" in result.stdout and "f [Hz]" in result.stdout
    assert "√(k/(I_c/a² + m))" in result.stdout


def test_stdin_dash_and_json(runner):
    text = open(PULLEY, encoding="utf-8").read()
    result = runner.invoke(app, ["freq", "-", "--json"], input=text)
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["file"] == "<stdin>"
    assert data["modes"][0]["omega_rad_s"] == pytest.approx(14.142135623730951)


def test_derive_without_file_reads_stdin(runner):
    text = open(PENDULUM, encoding="utf-8").read()
    result = runner.invoke(app, ["derive", "--show-steps", "--format", "plain"], input=text)
    assert result.exit_code == 0
    assert "d/dt(∂L/∂θ̇) = m·r²·θ̈ + 2·m·r·ṙ·θ̇" in result.stdout


def test_error_goes_to_stderr_and_nothing_to_stdout(runner):
    result = runner.invoke(app, ["freq", "-"], input=BAD)
    assert result.exit_code == 1
    assert result.stdout == ""
    assert result.stderr.startswith("<stdin>:4:8: error: undefined name 'kk'")
    assert "Traceback" not in result.stderr


def test_batch_reports_bad_file_and_runs_the_rest(runner, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text(BAD, encoding="utf-8")
    result = runner.invoke(app, ["freq", str(bad), PULLEY, PENDULUM, "--json"])
    assert result.exit_code == 1
    lines = result.stdout.splitlines()
    assert [json.loads(line)["file"] for line in lines] == [PULLEY, PENDULUM]
    [error] = [json.loads(line)["error"] for line in result.stderr.splitlines() if line.startswith("{")]
    assert (error["file"], error["line"], error["col"], error["code"]) == (str(bad), 4, 8, "E201")  # docs/json.md


def test_quiet_prints_only_numbers_in_the_unit(runner):
    result = runner.invoke(app, ["freq", PULLEY, "-q", "--unit", "hz"])
    assert result.exit_code == 0
    assert [float(x) for x in result.stdout.split()] == pytest.approx([14.142135623730951 / (2 * 3.141592653589793)])


def test_quiet_with_several_files_names_each_files_numbers(runner, tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text(BAD, encoding="utf-8")
    double = str(PROBLEMS_DIR / "double-pendulum.txt")
    result = runner.invoke(app, ["freq", "-q", PULLEY, str(bad), double])
    assert result.exit_code == 1
    numbers: dict[str, list[float]] = {}
    for line in result.stdout.splitlines():  # the documented form: '# FILE', then that file's numbers
        if line.startswith("# "):
            numbers[line[2:]] = []
        else:
            numbers[list(numbers)[-1]].append(float(line))
    assert list(numbers) == [PULLEY, double]  # the bad file: no marker, its error on stderr
    assert numbers[PULLEY] == pytest.approx([(800 / (2 + 0.02 / 0.1**2)) ** 0.5])  # √(k/(m + I_c/a²))
    assert len(numbers[double]) == 2
    alone = runner.invoke(app, ["freq", "-q", PULLEY])
    assert alone.stdout == "14.1421356237\n"  # one file: the numbers alone, as before


@pytest.mark.parametrize(
    ("command", "given", "hint"),
    [
        ("freq", "--quite", "Did you mean --quiet?"),
        ("freq", "--formt", "Did you mean --format?"),
        ("freq", "--set-k", "Did you mean --set?"),
        ("modes", "--plt", "Did you mean --plot?"),
        ("examples", "--hlep", "Did you mean --help?"),
    ],
)
def test_an_unknown_option_gets_the_nearest_real_one(runner, command, given, hint):
    result = runner.invoke(app, [command, given, PULLEY])
    assert result.exit_code == 2
    assert f"No such option: {given}. {hint}" in result.stderr
    assert "Possible options" not in result.stderr


def test_an_unknown_option_far_from_every_real_one_gets_no_hint(runner):
    result = runner.invoke(app, ["freq", "--plt", PULLEY])  # freq has no --plot; --expect, --set are not near
    assert result.exit_code == 2
    assert "No such option: --plt" in result.stderr
    assert "Did you mean" not in result.stderr and "Possible options" not in result.stderr


def test_the_group_suggests_its_own_options(runner):
    result = runner.invoke(app, ["--verison"])
    assert result.exit_code == 2
    assert "Did you mean --version?" in result.stderr


def test_set_overrides_a_value(runner):
    result = runner.invoke(app, ["freq", PULLEY, "-q", "--set", "k=1800"])
    assert float(result.stdout) == pytest.approx((1800 / 4) ** 0.5)


def test_about_picks_the_equilibrium(runner):
    path = str(PROBLEMS_DIR / "simple-pendulum.txt")
    result = runner.invoke(app, ["freq", path, "--about", "theta=pi", "--json"])
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["equilibrium"]["values"]["theta"]["expr"] == "pi"
    assert data["equilibrium"]["stability"] == "unstable"
    assert data["modes"][0]["kind"] == "unstable"
    assert data["modes"][0]["growth_rate_per_s"] == pytest.approx(9.81**0.5)


@pytest.mark.parametrize(
    "args",
    [
        ["freq", PULLEY, "--unit", "furlongs"],
        ["freq", PULLEY, "--set", "k"],
        ["freq", PULLEY, "--format", "yaml"],
        ["nonsense"],
    ],
)
def test_usage_errors_exit_2(runner, args):
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert result.stdout == ""


@pytest.mark.parametrize(
    "args, said",
    [
        (["freq", PULLEY, "--modes", "abc"], "'abc' is not a whole number"),
        (["freq", PULLEY, "--modes", "2.5"], "'2.5' is not a whole number"),
        (["freq", PULLEY, "--modes", "0"], "0 is out of range: 1 or more"),
        (["response", str(PROBLEMS_DIR / "forced-oscillator.txt"), "--points", "5"], "5 is out of range: 10 to"),
        (["response", str(PROBLEMS_DIR / "forced-oscillator.txt"), "--points", "1e3"], "'1e3' is not a whole"),
    ],
)
def test_a_count_that_is_not_a_whole_number_in_range_is_said_in_words(runner, args, said):
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and result.stdout == ""
    assert said in result.stderr and "int range" not in result.stderr


def test_unknown_about_or_set_name_is_a_usage_error(runner):
    result = runner.invoke(app, ["freq", PULLEY, "--about", "q=1"])
    assert result.exit_code == 2
    assert "'q' is not a coordinate" in result.stderr
    result = runner.invoke(app, ["freq", PULLEY, "--set", "kk=1"])
    assert "did you mean 'k'?" in result.stderr


def test_missing_file(runner):
    result = runner.invoke(app, ["check", "no-such-file.txt"])
    assert result.exit_code == 1
    assert result.stderr.startswith("no-such-file.txt: error: no such file")


def test_check_summary(runner):
    result = runner.invoke(app, ["check", PULLEY, "--format", "table"])
    assert result.exit_code == 0
    assert "n − m = 3 − 2 = 1 degree of freedom" in result.stdout


def test_warnings_go_to_stderr(runner):
    text = "coordinates: x, y\nparameters: m, g\nmass m at x\nmass m at (0, y)\ngravity g\n"
    result = runner.invoke(app, ["check", "-"], input=text)
    assert result.exit_code == 0
    assert "warning: gravity cannot act" in result.stderr
    assert "warning" not in result.stdout


def test_rigid_body_mode_in_words(runner):
    result = runner.invoke(app, ["freq", str(PROBLEMS_DIR / "cylinder-on-wedge.txt"), "--format", "table"])
    assert result.exit_code == 0
    assert "rigid-body" in result.stdout


def test_modes_show_shapes(runner):
    result = runner.invoke(app, ["modes", str(PROBLEMS_DIR / "two-mass-three-springs.txt"), "--json"])
    modes = json.loads(result.stdout)["modes"]
    assert modes[0]["shape"] == pytest.approx([1.0, 1.0])
    assert modes[1]["shape"] == pytest.approx([1.0, -1.0]) or modes[1]["shape"] == pytest.approx([-1.0, 1.0])
    # mass-normalised: φᵀ M φ = 1 with M = I
    for mode in modes:
        assert sum(x * x for x in mode["shape_mass_normalised"]) == pytest.approx(1.0)


def test_examples_list_and_print(runner):
    listing = runner.invoke(app, ["examples"])
    assert listing.exit_code == 0
    assert "pulley" in listing.stdout
    one = runner.invoke(app, ["examples", "pulley"])
    assert one.stdout == open(PULLEY, encoding="utf-8").read()
    missing = runner.invoke(app, ["examples", "pully"])
    assert missing.exit_code == 2
    assert "did you mean 'pulley'?" in missing.stderr


@pytest.mark.parametrize("command", ["check", "freq", "modes", "derive", "verify", "examples", "docs"])
def test_help_has_purpose_and_examples(runner, command):
    result = runner.invoke(app, [command, "--help"])
    assert result.exit_code == 0
    assert "Examples:" in result.stdout
    assert f"vibcalc {command}" in result.stdout.split("Examples:")[1]


@pytest.mark.parametrize("topic, path", [("format", "docs/format.md"), ("json", "docs/json.md")])
def test_docs_print_the_references(runner, topic, path):
    result = runner.invoke(app, ["docs", topic])
    assert result.exit_code == 0
    assert result.stdout == (ROOT / path).read_text(encoding="utf-8")
    assert runner.invoke(app, ["docs", "yaml"]).exit_code == 2


def test_docs_open_launches_a_viewer(runner, monkeypatch):
    opened = []
    monkeypatch.setattr("typer.launch", lambda url, **kw: opened.append(url) or 0)
    result = runner.invoke(app, ["docs", "json", "--open"])
    assert result.exit_code == 0 and result.stdout == ""
    assert opened and opened[0].endswith("json.md")


def test_version(runner):
    from vibcalc import __version__

    result = runner.invoke(app, ["--version"])
    assert result.stdout.strip() == f"vibcalc {__version__}"


def test_main_help_lists_exit_codes(runner):
    result = runner.invoke(app, ["--help"])
    assert (
        "Exit codes: 0 success, 1 a problem in the input or the physics, 2 wrong usage, "
        "3 the answer could not be written." in " ".join(result.stdout.split())
    )


# ---- real processes and pipes ----------------------------------------------------------------


@pytest.mark.parametrize("flag", ["--help", "--version"])
def test_help_and_version_import_no_heavy_module(flag):
    code = (
        "import sys\n"
        f"sys.argv = ['vibcalc', '{flag}']\n"
        "from vibcalc.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('sympy', 'mpmath', 'numpy', 'scipy', 'lark', 'matplotlib', 'uniplot', 'pint',\n"
        "                     'pydantic')\n"
        "         if m in sys.modules]\n"
        "sys.stderr.write(repr(heavy))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.stderr.strip().endswith("[]")


def test_json_through_a_pipe():
    text = open(PULLEY, encoding="utf-8").read()
    done = vibcalc("freq", "-", "--json", input=text)
    assert done.returncode == 0
    assert json.loads(done.stdout)["dof"] == 1


def test_plain_output_splits_with_awk():
    done = subprocess.run(
        f"{sys.executable} -m vibcalc freq problems/two-mass-three-springs.txt | awk '!/^#/ {{print $3}}'",
        shell=True,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert [float(x) for x in done.stdout.split()] == pytest.approx([10.0, 17.320508075688775])


def test_no_color_output_has_no_escape_codes():
    done = vibcalc("freq", PULLEY, "--format", "table", env={"NO_COLOR": "1"})
    assert "\x1b[" not in done.stdout
    assert "ω [rad/s]" in done.stdout


def test_batch_exit_code_through_a_process(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text(BAD, encoding="utf-8")
    done = vibcalc("freq", str(bad), PULLEY, "-q")
    assert done.returncode == 1
    assert done.stdout.splitlines()[0] == f"# {PULLEY}"  # several files: each one's numbers under its name
    assert float(done.stdout.splitlines()[1]) == pytest.approx(14.142135623730951)
    assert "error: undefined name 'kk'" in done.stderr


def test_closed_pipe_ends_quietly():
    done = subprocess.run(
        f"{sys.executable} -m vibcalc freq problems/*.txt --json | head -1",
        shell=True,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
    )
    assert json.loads(done.stdout)["schema"] == "vibcalc/3"
    assert "Traceback" not in done.stderr
    assert "BrokenPipe" not in done.stderr


def test_shell_completion_completes_commands():
    from pathlib import Path

    script = Path(sys.executable).with_name("vibcalc")
    done = subprocess.run(
        [str(script)],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "_VIBCALC_COMPLETE": "complete_bash", "COMP_WORDS": "vibcalc fr", "COMP_CWORD": "1"},
    )
    assert "freq" in done.stdout.split()


def test_other_equilibria_are_listed_and_classified(runner):
    result = runner.invoke(app, ["freq", str(PROBLEMS_DIR / "double-pendulum.txt")])
    others = [line for line in result.stdout.splitlines() if line.startswith("# other-equilibrium")]
    assert sorted(others) == sorted(
        [
            "# other-equilibrium theta1=0 theta2=π=3.141592654 unstable",  # π's number beside it
            "# other-equilibrium theta1=π=3.141592654 theta2=0 unstable",
            "# other-equilibrium theta1=π=3.141592654 theta2=π=3.141592654 unstable",
        ]
    )


def test_closed_form_mode_shapes(runner):
    result = runner.invoke(app, ["modes", str(PROBLEMS_DIR / "double-pendulum.txt"), "--json"])
    shapes = [[x["expr"] for x in md["shape_closed_form"]] for md in json.loads(result.stdout)["modes"]]
    assert shapes == [["1", "sqrt(2)"], ["1", "-sqrt(2)"]]  # the textbook's (1, ±√2)


def test_user_text_is_never_read_as_markup(runner):
    text = (
        "title: [bold red]Alarm[/] [rad/s]\ncoordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\n"
    )
    result = runner.invoke(app, ["freq", "-", "--format", "table"], input=text)
    assert "[bold red]Alarm[/] [rad/s]" in result.stdout
    assert "ω [rad/s]" in result.stdout


def test_rigid_body_and_unstable_modes_are_said_in_words(runner):
    rigid = runner.invoke(app, ["freq", str(PROBLEMS_DIR / "cylinder-on-wedge.txt")])
    assert "# mode 1 is a rigid-body mode (ω = 0): nothing restores the motion" in rigid.stdout
    unstable = runner.invoke(app, ["freq", str(PROBLEMS_DIR / "inverted-pendulum.txt"), "--format", "table"])
    said = " ".join(unstable.stdout.split())  # the table format wraps the sentence
    assert "mode 1 is unstable (a real eigenvalue s > 0, ω² < 0 undamped): a small disturbance grows" in said


# ---- options are checked before any work ---------------------------------------------------


@pytest.mark.parametrize(
    "option, value",
    [
        ("--periods", "nan"),
        ("--periods", "inf"),
        ("--periods", "1e9"),
        ("--periods", "0"),
        ("--periods", "1"),
        ("--amplitude", "nan"),
        ("--amplitude", "-1"),
        ("--amplitude", "0"),
        ("--amplitude", "inf"),
        ("--tolerance", "nan"),
        ("--tolerance", "0"),
        ("--tolerance", "1"),
        ("--timeout", "nan"),
        ("--timeout", "0"),
        ("--timeout", "-5"),
        ("--timeout", "1e9"),
    ],
)
def test_bad_verify_options_are_usage_errors(runner, option, value):
    result = runner.invoke(app, ["verify", PULLEY, option, value])
    assert result.exit_code == 2
    assert result.stdout == ""
    assert f"Invalid value for '{option}'" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("command", ["check", "freq", "modes", "derive", "verify"])
def test_timeout_is_documented_with_its_default(runner, command):
    result = runner.invoke(app, [command, "--help"])
    text = " ".join(result.stdout.split())
    assert "--timeout SECONDS" in text and "default: 60" in text
    assert runner.invoke(app, [command, PULLEY, "--timeout", "0"]).exit_code == 2


@pytest.mark.parametrize(
    ("question", "options"), [("frequencies", ["--format", "plain"]), ("frequency_numbers", ["-q"])]
)
def test_timeout_reaches_a_core_that_takes_it(runner, monkeypatch, question, options):
    """The file's one deadline reaches the core, whichever question the command asks (-q: its own)."""
    from vibcalc import answers as core
    from vibcalc.cli.commands import modal

    seen = {}
    original = getattr(core, question)

    def asked(problem, deadline=None):  # the file's one deadline, from its parse on
        seen["seconds"] = deadline.seconds
        return original(problem, deadline=deadline)

    monkeypatch.setattr(core, question, asked)
    monkeypatch.setattr(modal, "_numeric_frequencies", lambda job, given: None)  # the pulley's -q: the core's
    result = runner.invoke(app, ["freq", PULLEY, *options, "--timeout", "7.5"])
    assert result.exit_code == 0
    assert seen == {"seconds": 7.5}
    assert "14.14213562" in result.stdout


def test_every_error_in_a_batch_names_its_file(runner, monkeypatch, tmp_path):
    from vibcalc import answers as core
    from vibcalc.cli.commands import modal
    from vibcalc.errors import VibcalcError

    def frequencies(problem, **kw):  # the core raises some errors without knowing the file
        raise VibcalcError("numbers need values for: k", hint="give them values")

    second = tmp_path / "second.txt"
    second.write_text(open(PULLEY, encoding="utf-8").read(), encoding="utf-8")
    monkeypatch.setattr(core, "frequencies", frequencies)
    monkeypatch.setattr(core, "frequency_numbers", frequencies)  # -q's own question
    monkeypatch.setattr(modal, "_numeric_frequencies", lambda job, given: None)  # not the sympy-free route
    result = runner.invoke(app, ["freq", PULLEY, str(second), "-q"])
    assert result.exit_code == 1
    errors = [line for line in result.stderr.splitlines() if "error:" in line]
    expected = "error: numbers need values for: k [E300]"  # and its code: a plain core error is a physics error
    assert errors == [f"{PULLEY}: {expected}", f"{second}: {expected}"]


def _quiet_pulley_then(probe: str):
    """``freq -q`` of the pulley through ``cli.main`` in a fresh process, which then writes
    ``repr((exit code, <probe>))`` to stderr."""
    code = (
        "import sys\n"
        f"sys.argv = ['vibcalc', 'freq', {PULLEY!r}, '-q']\n"
        "from vibcalc.cli import main\n"
        "code = main()\n"
        f"sys.stderr.write(repr((int(code), {probe})))\n"
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)


def test_a_command_does_not_import_pydantic():
    # typer 0.29 coerces every option through pydantic (+0.3 s a run); pyproject.toml bounds it
    done = _quiet_pulley_then("'pydantic' in sys.modules")
    assert done.stderr.strip().endswith("(0, False)"), done.stderr


def test_the_command_table_names_what_each_module_registers():
    """MODULE_OF (a run imports the one module its command needs) is what the modules register, in --help's
    order, and the whole command line has every command of the table."""
    from typer.main import get_command_name

    from vibcalc import cli

    registered = {name: module for module in cli.COMMAND_MODULES for name in cli.commands_of(module)}
    assert cli.MODULE_OF == registered
    assert list(cli.MODULE_OF) == [
        info.name or get_command_name(info.callback.__name__) for info in app.registered_commands if info.callback
    ]
    assert sorted(cli.COMMAND_MODULES) == sorted(
        path.stem for path in (ROOT / "src" / "vibcalc" / "cli" / "commands").glob("*.py") if path.stem != "__init__"
    )


def test_a_command_imports_its_own_command_module_alone():
    done = _quiet_pulley_then("sorted(m for m in sys.modules if m.startswith('vibcalc.cli.commands.'))")
    assert done.stderr.strip().endswith("(0, ['vibcalc.cli.commands.modal'])"), done.stderr
    omega = (800 / (2 + 0.02 / 0.1**2)) ** 0.5  # the pulley's sqrt(k/(m + I_c/a^2)), its file's values
    assert abs(float(done.stdout) - omega) < 1e-9 * omega
