"""Under --json an error is one JSON object on stderr (the schema's message), and stdout stays empty."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from importlib import resources

import jsonschema
from conftest import PROBLEMS_DIR, ROOT

BAD_UNIT = "coordinates: x\nparameters: m = 2 kgg\nmass m at x\n"


def vibcalc(*args, input=None):
    return subprocess.run(
        [sys.executable, "-m", "vibcalc", *args],
        input=input,
        capture_output=True,
        text=True,
        env=dict(os.environ),
        cwd=ROOT,
        timeout=300,
    )


def _message_schema():
    schema = json.loads((resources.files("vibcalc") / "schema.json").read_text(encoding="utf-8"))
    return {"$defs": schema["$defs"], **schema["$defs"]["message"]}


def test_a_parse_error_under_json_is_a_json_line_on_stderr_and_nothing_on_stdout():
    done = vibcalc("check", "-", "--json", input=BAD_UNIT)
    assert done.returncode == 1 and done.stdout == ""
    [line] = done.stderr.strip().splitlines()
    record = json.loads(line)
    assert record["schema"] == "vibcalc/3"
    error = record["error"]
    jsonschema.validate(error, _message_schema())
    assert error == {
        "severity": "error",
        "code": "E110",
        "message": "unknown unit 'kgg'",
        "file": "<stdin>",
        "line": 2,
        "col": 19,
        "expected": None,
        "hint": "did you mean 'kg'?",
    }


def test_in_a_batch_each_failed_file_is_one_json_line_and_the_good_ones_are_data(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text(BAD_UNIT, encoding="utf-8")
    done = vibcalc("freq", str(PROBLEMS_DIR / "pulley.txt"), str(bad), "--json")
    assert done.returncode == 1
    [data] = done.stdout.strip().splitlines()
    assert json.loads(data)["file"].endswith("pulley.txt")
    errors = [json.loads(line) for line in done.stderr.strip().splitlines() if line.startswith("{")]
    assert [e["error"]["file"] for e in errors] == [str(bad)]


def test_without_json_an_error_stays_words():
    done = vibcalc("check", "-", input=BAD_UNIT)
    assert done.returncode == 1 and "error: unknown unit 'kgg' [E110]" in done.stderr
