"""The terminal and the streams: the Environment seam, a real pseudo-terminal,
hostile outputs (closed, full, narrow encodings), closed pipes and Ctrl-C."""

from __future__ import annotations

import io
import os
import select
import signal
import subprocess
import sys
import time

import pytest
from conftest import PROBLEMS_DIR, ROOT

from vibcalc import cli
from vibcalc.cli import Environment, fit

PULLEY = str(PROBLEMS_DIR / "pulley.txt")
PENDULUM = str(PROBLEMS_DIR / "spring-pendulum.txt")
SPINNER_FRAMES = "⠋⠙⠹⠸⠼⠴⠦⠧⠇⠏"


class Stream(io.StringIO):
    """A text stream with a chosen encoding (what a terminal or a pipe reports)."""

    def __init__(self, text: str = "", encoding: str = "utf-8"):
        super().__init__(text)
        self._encoding = encoding

    @property
    def encoding(self):
        return self._encoding


def fake(tty: bool = False, color: bool = True, width: int = 100, stdin: str = "", encoding: str = "utf-8"):
    return Environment(
        Stream(stdin),
        Stream(encoding=encoding),
        Stream(encoding=encoding),
        stdout_isatty=tty,
        stderr_isatty=tty,
        color=color,
        stdin_isatty=False,
        width=width,
    )


def invoke(args, env):
    code = cli.main(args, env=env)
    return code, env.stdout.getvalue(), env.stderr.getvalue()


# ---- through the seam -------------------------------------------------------------------------


def test_not_a_terminal_gets_plain_text():
    code, out, err = invoke(["freq", PULLEY], fake(tty=False))
    assert code == 0
    assert out.startswith("# Pulley with a hanging mass")
    assert "14.14213562" in out and "╭" not in out and "\x1b[" not in out


def test_a_terminal_gets_a_coloured_table():
    code, out, _ = invoke(["freq", PULLEY], fake(tty=True, color=True))
    assert code == 0
    assert "ω [rad/s]" in out and "\x1b[" in out


@pytest.mark.parametrize(
    "args, env",
    [
        (["freq", PULLEY], fake(tty=True, color=False)),  # NO_COLOR / TERM=dumb
        (["freq", PULLEY, "--no-color"], fake(tty=True, color=True)),
    ],
)
def test_no_colour_table_has_no_escapes(args, env):
    code, out, _ = invoke(args, env)
    assert code == 0
    assert "ω [rad/s]" in out and "\x1b[" not in out


@pytest.mark.parametrize("width", [60, 140])
def test_table_fits_the_terminal_width(width):
    code, out, _ = invoke(["derive", PENDULUM, "--format", "table"], fake(tty=True, color=False, width=width))
    assert code == 0
    import unicodedata

    widths = [sum(not unicodedata.combining(c) for c in line) for line in out.splitlines()]  # terminal cells
    assert max(widths) <= width
    if width == 140:
        assert max(widths) > 60  # the panels use the room they are given


def test_system_environment_reads_the_variables(monkeypatch):
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("TERM", "xterm")
    assert Environment.from_system().color
    monkeypatch.setenv("NO_COLOR", "")
    assert not Environment.from_system().color  # any value, even empty (no-color.org)
    monkeypatch.delenv("NO_COLOR")
    monkeypatch.setenv("TERM", "dumb")
    assert not Environment.from_system().color
    monkeypatch.setenv("TERM", "xterm")
    assert not Environment.from_system(no_color=True).color


@pytest.mark.parametrize(
    "stderr_tty, color, spins", [(True, True, True), (False, True, False), (True, False, False), (False, False, False)]
)
def test_the_spinner_needs_a_terminal_and_colour(stderr_tty, color, spins):
    env = fake(tty=False, color=color)
    env.stderr_isatty = stderr_tty
    assert env.spinner is spins
    assert env.without_color().spinner is False  # --no-color


def test_stdin_is_read_through_the_environment():
    text = open(PULLEY, encoding="utf-8").read()
    code, out, _ = invoke(["freq", "-", "-q"], fake(stdin=text))
    assert code == 0 and float(out) == pytest.approx(14.142135623730951)


def test_examples_and_docs_write_through_the_environment():
    code, out, _ = invoke(["examples"], fake())
    assert code == 0 and out.splitlines()[0].split()[0] == "atwood-spring"
    code, out, _ = invoke(["examples", "pulley"], fake())
    assert code == 0 and out == (PROBLEMS_DIR / "pulley.txt").read_text(encoding="utf-8")
    code, out, err = invoke(["examples", "pully"], fake())
    assert code == 2 and out == "" and "did you mean 'pulley'?" in err
    code, out, _ = invoke(["docs", "json"], fake(encoding="ascii"))
    assert code == 0 and out.startswith("# JSON output")
    out.encode("ascii")


# ---- encodings ----------------------------------------------------------------------------


def test_fit_keeps_what_the_encoding_takes_and_spells_out_the_rest():
    assert fit("ω = √(k/m) − 1", Stream(encoding="utf-8")) == "ω = √(k/m) − 1"
    assert fit("ω₁ = √(k/m) − 1, θ̇, θ̈", Stream(encoding="ascii")) == "omega1 = sqrt(k/m) - 1, theta', theta''"
    assert fit("x² · ω", Stream(encoding="cp1252")) == "x² · omega"  # cp1252 has ² and ·, not ω


@pytest.mark.parametrize("encoding", ["ascii", "cp1252"])
@pytest.mark.parametrize(
    "args, expected",
    [
        (["derive", PENDULUM, "--show-steps"], "omega_2 = sqrt(k/m)"),
        (["derive", PENDULUM, "--format", "markdown"], r"m r^{2} \ddot{\theta}"),
        (["freq", PULLEY, "--format", "markdown"], "| 14.1421 |"),
        (["modes", PULLEY, "--format", "table"], "| sqrt(k/(I_c/a"),
    ],
)
def test_narrow_encodings_get_ascii_forms(encoding, args, expected):
    code, out, err = invoke(args, fake(encoding=encoding, tty=args[-1] == "table"))
    assert code == 0, err
    out.encode(encoding)  # everything written can be encoded
    assert expected in out


@pytest.mark.parametrize("encoding", ["ascii", "cp1252"])
def test_json_on_a_narrow_encoding_escapes_exactly(encoding):
    import json

    text = "title: ω and 𝜔\ncoordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring k stretch x\n"
    code, out, err = invoke(["freq", "-", "--json"], fake(stdin=text, encoding=encoding))
    assert code == 0, err
    out.encode(encoding)
    assert json.loads(out)["title"] == "ω and 𝜔"


@pytest.mark.parametrize("encoding", ["ascii", "cp1252"])
def test_narrow_encodings_through_a_process(encoding):
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", "derive", PENDULUM, "--show-steps"],
        capture_output=True,
        cwd=ROOT,
        timeout=300,
        env={**os.environ, "PYTHONIOENCODING": encoding},
    )
    assert done.returncode == 0, done.stderr
    assert b"Traceback" not in done.stderr
    text = done.stdout.decode(encoding)
    assert "omega_2 = sqrt(k/m)" in text


# ---- hostile outputs ----------------------------------------------------------------------


def run_shell(command: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        command, shell=True, capture_output=True, text=True, cwd=ROOT, timeout=timeout, executable="/bin/bash"
    )


@pytest.mark.parametrize("command", ["freq", "examples", "docs", "version"])
def test_closed_stdout_is_an_error(command):
    args = {"freq": f"freq {PULLEY}", "examples": "examples pulley", "docs": "docs format", "version": "--version"}[
        command
    ]
    done = run_shell(f"{sys.executable} -m vibcalc {args} >&-")
    assert done.returncode == 3
    assert "error: cannot write the output: standard output is closed" in done.stderr
    assert done.stderr.rstrip().endswith("[E503]")
    assert "Traceback" not in done.stderr


def test_full_disk_is_an_error():
    done = run_shell(f"{sys.executable} -m vibcalc freq {PULLEY} > /dev/full")
    assert done.returncode == 3
    assert done.stderr.strip() == "error: cannot write the output: No space left on device [E503]"


@pytest.mark.parametrize("args", ["freq problems/*.txt", "freq problems/*.txt --json", "examples", "docs format"])
def test_closed_pipe_exits_0_quietly(args):
    done = run_shell(
        f"set -o pipefail; {sys.executable} -m vibcalc {args} | head -c 1 > /dev/null; echo ${{PIPESTATUS[0]}}"
    )
    assert done.stdout.strip() == "0"
    assert done.stderr == ""


# ---- Ctrl-C --------------------------------------------------------------------------------


def _interrupt_after(delay: float, close_stdin: bool) -> tuple[int, bytes, bytes]:
    """Ctrl-C a `vibcalc verify -` after ``delay`` seconds; with ``close_stdin`` it is
    busy (importing, then working), else it waits for the end of its input."""
    script = os.path.join(os.path.dirname(sys.executable), "vibcalc")
    proc = subprocess.Popen(
        [script, "verify", "-"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=ROOT
    )
    proc.stdin.write((PROBLEMS_DIR / "double-pendulum.txt").read_bytes())
    proc.stdin.flush()
    if close_stdin:
        proc.stdin.close()
        proc.stdin = None  # communicate() must not flush it again
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return proc.returncode, out, err


def _before_vibcalc_ran(code: int, err: bytes) -> bool:
    """The signal came while the interpreter was still starting, before the
    console script's first line reached vibcalc's own code: Python's doing, not ours."""
    text = err.decode(errors="replace")
    frames = [line for line in text.splitlines() if line.strip().startswith("File ")]
    # the interpreter's start-up (site, the console script's own imports) or __main__'s first line,
    # `import signal`, before the handler exists: no frame of vibcalc's own code below __main__
    ours = [f for f in frames if "vibcalc" in f and "bin/vibcalc" not in f and "__main__.py" not in f]
    if code == -signal.SIGINT and not text.strip():
        return True  # so early that Python had not yet installed its own SIGINT handler: the default one killed it
    return code != 130 and "KeyboardInterrupt" in text and not ours


@pytest.mark.parametrize("delay, busy", [(0.03, True), (0.06, True), (0.15, True), (0.4, True), (1.0, False)])
def test_ctrl_c_at_any_moment_ends_quietly_with_130(delay, busy):
    for _ in range(6):  # on a busy machine the interpreter's own start-up may outlast the delay
        code, out, err = _interrupt_after(delay, busy)
        if not _before_vibcalc_ran(code, err):
            break
        delay *= 1.5
    if code == 0:
        pytest.fail("the run finished before the signal; the test needs a slower problem")
    assert code == 130, err
    assert b"Traceback" not in err and b"KeyboardInterrupt" not in err
    assert err.strip() == b"interrupted"
    assert out == b""


# ---- a real pseudo-terminal ------------------------------------------------------------------


def run_in_pty(argv, env, timeout=300):
    import pty

    master, slave = pty.openpty()
    proc = subprocess.Popen(argv, stdin=slave, stdout=slave, stderr=slave, env=env, cwd=ROOT, close_fds=True)
    os.close(slave)
    chunks = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([master], [], [], 1.0)
        if ready:
            try:
                data = os.read(master, 65536)
            except OSError:  # the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
        elif proc.poll() is not None:
            break
    proc.wait(timeout=30)
    os.close(master)
    return proc.returncode, b"".join(chunks).decode("utf-8", "replace")


# the spinner starts at once, while sympy is still being imported (as it does when
# importing takes over 0.8 s, e.g. with no bytecode cache)
EAGER_SPINNER = (
    "import sys, vibcalc.runtime.progress as p; p.DELAY_SECONDS = 0; "
    "sys.argv = ['vibcalc'] + sys.argv[1:]; from vibcalc.cli import main; sys.exit(main())"
)


def _pty_env(**extra):
    env = {k: v for k, v in os.environ.items() if k != "NO_COLOR"}
    env.update({"PYTHONDONTWRITEBYTECODE": "1", "TERM": "xterm", "COLUMNS": "120", **extra})
    return env


def test_formulas_stay_unicode_on_a_terminal_while_the_spinner_runs():
    code, out = run_in_pty([sys.executable, "-c", EAGER_SPINNER, "derive", PENDULUM, "--format", "table"], _pty_env())
    assert code == 0, out
    assert any(frame in out for frame in SPINNER_FRAMES)  # the spinner did run
    assert "m⋅r̈ = 0" in out and "θ̇" in out
    assert "thėta" not in out and "theta" not in out.split("Equations of motion")[1]


@pytest.mark.parametrize("extra, args", [({"NO_COLOR": "1"}, []), ({"TERM": "dumb"}, []), ({}, ["--no-color"])])
def test_no_spinner_without_colour_on_a_terminal(extra, args):
    code, out = run_in_pty([sys.executable, "-c", EAGER_SPINNER, "freq", PULLEY, *args], _pty_env(**extra))
    assert code == 0, out
    assert "14.1421" in out
    assert not any(frame in out for frame in SPINNER_FRAMES)
    assert "\x1b[" not in out


def test_no_spinner_when_stderr_is_not_a_terminal():
    import pty

    master, slave = pty.openpty()
    done = subprocess.run(
        [sys.executable, "-c", EAGER_SPINNER, "freq", PULLEY],
        stdout=slave,
        stderr=subprocess.PIPE,
        env=_pty_env(),
        cwd=ROOT,
        timeout=300,
    )
    os.close(slave)
    os.close(master)
    assert done.returncode == 0
    assert done.stderr == b""


# ---- the CI profile ---------------------------------------------------------------------------


@pytest.mark.parametrize("ci, derandomized", [("true", True), ("", False)])
def test_ci_profile_derandomizes_hypothesis(ci, derandomized):
    code = "import conftest\nfrom hypothesis import settings\nprint(settings.default.derandomize)"
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    if ci:
        env["CI"] = ci
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT / "tests", env=env
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(derandomized)
