"""One rule for exit codes (issue 27, point 6), run as a user runs vibcalc: a real process, real pipes.

The class of an error's code decides the exit status (vibcalc.errors.codes): a problem in the input or the
physics (E1xx-E3xx) 1, wrong usage (E4xx, and what the command line refuses itself) 2, an answer that cannot
be written (E5xx) 3.
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import PROBLEMS_DIR, ROOT

from vibcalc.errors import codes

PULLEY = str(PROBLEMS_DIR / "pulley.txt")
NO_DIRECTORY = "no-such-directory/out"


def vibcalc(*args, stdout=subprocess.PIPE):
    done = subprocess.run(
        [sys.executable, "-m", "vibcalc", *args],
        stdout=stdout,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "NO_COLOR": "1"},
        cwd=ROOT,
        timeout=300,
    )
    assert "Traceback" not in done.stderr
    return done


def _said(done, code: str) -> bool:
    return f"[{code}]" in done.stderr


# ---- problems: exit 1 ----------------------------------------------------------------------------------------


def test_a_problem_in_the_file_exits_1(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("coordinates: x\nparameters: m = 1, k = 4\nmass m at x\nspring kk stretch x\n", encoding="utf-8")
    done = vibcalc("freq", str(bad))
    assert done.returncode == 1 and _said(done, codes.NAME) and done.stdout == ""


def test_a_file_that_cannot_be_opened_exits_1():
    """Reading the problem is part of reading the input: E109 is a parse code."""
    done = vibcalc("freq", "no-such-file.txt")
    assert done.returncode == 1 and _said(done, codes.CANNOT_OPEN)


# ---- usage: exit 2 -------------------------------------------------------------------------------------------


def test_a_set_name_that_is_not_a_parameter_exits_2():
    done = vibcalc("freq", PULLEY, "--set", "kk=2")
    assert done.returncode == 2 and _said(done, codes.NOT_A_PARAMETER) and done.stdout == ""


@pytest.mark.parametrize("option, value", [("--set", "k=2x"), ("--set", "k=q"), ("--about", "x=1+")])
def test_a_set_or_about_value_that_does_not_read_exits_2_as_a_bad_name_does(option, value):
    """It exited 1 (its parse or model code) while a bad --set name exited 2."""
    done = vibcalc("freq", PULLEY, option, value)
    assert done.returncode == 2 and _said(done, codes.BAD_SETTING) and done.stdout == ""
    assert done.stderr.startswith(f"{option} {value}:1:")


def test_docs_of_an_unknown_topic_exits_2():
    done = vibcalc("docs", "nosuch")
    assert done.returncode == 2 and done.stdout == ""


def test_examples_of_an_unknown_name_exits_2_as_docs_does():
    done = vibcalc("examples", "nosuch")
    assert done.returncode == 2 and done.stdout == "" and "no bundled problem 'nosuch'" in done.stderr


def test_a_usage_error_decides_a_batch_that_also_has_a_problem():
    done = vibcalc("freq", "no-such-file.txt", PULLEY, "--set", "kk=1")
    assert done.returncode == 2 and _said(done, codes.CANNOT_OPEN) and _said(done, codes.NOT_A_PARAMETER)


# ---- I/O: exit 3 ---------------------------------------------------------------------------------------------


def test_an_export_that_cannot_be_written_exits_3_with_an_io_code():
    done = vibcalc("freq", PULLEY, "--export", NO_DIRECTORY + ".npz")
    assert done.returncode == 3 and _said(done, codes.EXPORT_UNWRITABLE) and done.stdout == ""


def test_a_plot_that_cannot_be_written_exits_3_with_the_same_class_as_an_export():
    done = vibcalc("modes", PULLEY, "--plot", NO_DIRECTORY + ".png")
    assert done.returncode == 3 and _said(done, codes.PLOT_UNWRITABLE) and done.stdout == ""


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (a device that is always full)")
def test_standard_output_that_cannot_take_the_result_exits_3():
    with open("/dev/full", "w", encoding="utf-8") as full:
        done = vibcalc("freq", PULLEY, stdout=full)
    assert done.returncode == 3 and _said(done, codes.OUTPUT_UNWRITABLE)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (a device that is always full)")
def test_an_io_error_decides_a_batch_that_also_has_a_problem():
    """(--export and a --plot file take one problem file, so standard output is the batch's I/O.)"""
    with open("/dev/full", "w", encoding="utf-8") as full:
        done = vibcalc("freq", "no-such-file.txt", PULLEY, stdout=full)
    assert done.returncode == 3 and _said(done, codes.CANNOT_OPEN) and _said(done, codes.OUTPUT_UNWRITABLE)
