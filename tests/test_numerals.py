"""What a reader sees is what is read: numbers take the ASCII digits 0-9 only (issue 27, points 4 and 5).

Python's int() and float() take any Unicode digit, so ``k = ৪00`` (a Bengali four, which looks like 8)
was read as 400, and ``--max-memory ৪০০০`` as 4000. Numbers are read by the grammar or by
``vibcalc.lang.numerals``, and a digit of another script gets a located error that names it.
"""

from __future__ import annotations

import unicodedata

import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from vibcalc.cli import app
from vibcalc.errors import ParseError
from vibcalc.lang.build import load
from vibcalc.lang.numerals import read_decimal, read_whole

SPRING = "coordinates: x\nparameters: m = 1, k = {k}\nmass m at x\nspring k stretch x\n"
OTHER_DIGITS = st.characters(categories=["Nd"]).filter(lambda c: not c.isascii())


def _run(tmp_path, text: str, command: str, *args: str):
    path = tmp_path / "problem.txt"
    path.write_text(text, encoding="utf-8")
    return CliRunner().invoke(app, [command, str(path), *args])


def test_a_bengali_four_in_a_file_is_refused_where_it_stands(tmp_path):
    done = _run(tmp_path, SPRING.format(k="৪00"), "freq")
    assert done.exit_code == 1
    assert ":2:24: error: unexpected character '৪' (U+09EA BENGALI DIGIT FOUR) [E102]" in done.output
    assert "digits 0-9" in done.output
    assert "Traceback" not in done.output


@given(OTHER_DIGITS, st.integers(0, 2))
def test_no_digit_of_another_script_is_read_as_a_number(digit, place):
    digits = list("400")
    digits[place] = digit
    with pytest.raises(ParseError) as caught:
        load(SPRING.format(k="".join(digits)))
    assert caught.value.span.line == 2 and caught.value.span.col == 24 + place
    assert unicodedata.name(digit, "unnamed character") in caught.value.message


@given(OTHER_DIGITS)
def test_the_readers_of_option_text_take_ascii_digits_only(digit):
    for text in (digit, f"1{digit}", f"{digit}.5", f"1e{digit}"):
        with pytest.raises(ValueError):
            read_decimal(text)
        with pytest.raises(ValueError):
            read_whole(text)


@pytest.mark.parametrize("text", ["inf", "nan", "1_000", "0x10", "", "1e", "--1"])
def test_words_and_python_spellings_are_not_decimal_numbers(text):
    with pytest.raises(ValueError):
        read_decimal(text)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_every_float_python_prints_reads_back(x):
    assert read_decimal(repr(x)) == x


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--set", "k=৪"], "BENGALI DIGIT FOUR"),
        (["--timeout", "৫"], "'৫' is not a number"),
        (["--timeout", "nan"], "'nan' is not a number"),
        (["--max-memory", "৪০০০"], "'৪০০০' is not a whole number"),
        (["--max-memory", "8796093022208"], "from 512 to 8796093022207 MiB"),
    ],
)
def test_options_refuse_what_is_not_written_in_ascii_digits(tmp_path, args, words):
    done = _run(tmp_path, SPRING.format(k="4"), "freq", *args)
    assert done.exit_code in (1, 2), done.output
    assert words in done.output
    assert "Traceback" not in done.output and "internal error" not in done.output


def test_the_largest_memory_limit_is_taken(tmp_path):
    done = _run(tmp_path, SPRING.format(k="4"), "freq", "--max-memory", "8796093022207")
    assert done.exit_code == 0, done.output


@pytest.mark.parametrize(
    ("axis", "words"),
    [
        ("k=0:1e308:1e-308", "more points than the cap of 1000000"),
        ("k=1:৪:1", "'৪' is not a number"),
        ("k=1:2:৪n", "is not a count of points"),
        ("k=1:inf:1", "'inf' is not a number"),
    ],
)
def test_a_sweep_axis_out_of_reach_is_a_usage_error(tmp_path, axis, words):
    done = _run(tmp_path, SPRING.format(k="4"), "sweep", axis)
    assert done.exit_code in (1, 2), done.output
    assert words in done.output
    assert "internal error" not in done.output


def test_a_sweep_step_that_lands_within_the_cap_still_runs(tmp_path):
    done = _run(tmp_path, SPRING.format(k="4"), "sweep", "k=1:2:0.5", "--format", "tsv")
    assert done.exit_code == 0, done.output
    assert len([line for line in done.stdout.splitlines() if line and not line.startswith("#")]) == 1 + 3
