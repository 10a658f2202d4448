"""The registry of error and warning codes (vibcalc.errors.codes): every code once, the docs' table
written from it, no code spelled as a literal outside it, and each code's class deciding the exit."""

from __future__ import annotations

import ast
import importlib.util
import re
from collections import Counter
from pathlib import Path

import pytest

from vibcalc import errors
from vibcalc.errors import (
    ExitCode,
    ModelError,
    ParseError,
    PhysicsError,
    ProblemWarning,
    UsageError,
    VibcalcError,
    codes,
)
from vibcalc.errors.codes import REGISTRY, Kind
from vibcalc.lang.build import load

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src" / "vibcalc"
CLASSES = {
    Kind.PARSE: ParseError,
    Kind.MODEL: ModelError,
    Kind.PHYSICS: PhysicsError,
    Kind.USAGE: UsageError,
    Kind.IO: errors.WriteError,
    Kind.WARNING: ProblemWarning,
}


def _make_codes():
    spec = importlib.util.spec_from_file_location("make_codes", ROOT / "docs" / "make_codes.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_docs_table_is_the_registry():
    """docs/format.md's table is written from the registry: run `uv run python docs/make_codes.py`."""
    text = (ROOT / "docs" / "format.md").read_text(encoding="utf-8")
    assert _make_codes().rewritten(text) == text
    for code in REGISTRY:
        assert text.count(f"| `{code}` |") == 1, code


def test_the_served_reference_lists_every_code():
    """`vibcalc docs format` prints the file that holds the table."""
    from vibcalc.examples import reference

    text = reference("format").read_text(encoding="utf-8")
    assert all(f"| `{code}` |" in text for code in REGISTRY)


def test_each_constant_names_its_registered_code_once():
    constants = {name: value for name, value in vars(codes).items() if name.isupper() and isinstance(value, str)}
    named = Counter(value for value in constants.values() if value in REGISTRY)
    assert set(named) == set(REGISTRY) and max(named.values()) == 1
    assert all(re.fullmatch(r"[EW]\d{3}", value) for value in named)


@pytest.mark.parametrize("entry", REGISTRY.values(), ids=lambda entry: entry.code)
def test_every_code_has_a_title_an_action_and_the_class_of_its_range(entry):
    assert entry.title and entry.action and entry.code.startswith(entry.kind.prefix)
    assert entry.replaced_by is None or entry.replaced_by in REGISTRY
    error = CLASSES[entry.kind]("x", code=entry.code)
    assert error.code == entry.code and f"[{entry.code}]" in error.format()


def test_each_class_defaults_to_the_other_code_of_its_kind():
    assert [CLASSES[kind]("x").code for kind in Kind] == ["E100", "E200", "E300", "E400", "E500", "W200"]
    assert VibcalcError("x").code is None


@pytest.mark.parametrize("code", ["E999", "E1", "e101", "W999", "E4O1", "E421 ", 401])
def test_an_unknown_code_cannot_be_constructed(code):
    with pytest.raises(ValueError, match="not a registered"):
        VibcalcError("x", code=code)
    with pytest.raises(ValueError, match="not a registered"):
        codes.entry(code)


@pytest.mark.parametrize(
    "cls, code",
    [(ParseError, codes.NAME), (UsageError, codes.OUT_OF_TIME), (PhysicsError, codes.BAD_VALUE)],
)
def test_a_class_takes_the_codes_of_its_kind_only(cls, code):
    with pytest.raises(ValueError, match="codes, not"):
        cls("x", code=code)


def test_the_exit_rule_is_the_class_of_the_code():
    expected = {
        Kind.PARSE: 1,
        Kind.MODEL: 1,
        Kind.PHYSICS: 1,
        Kind.USAGE: 2,
        Kind.IO: 3,
        Kind.WARNING: None,
    }
    for entry in REGISTRY.values():
        assert entry.exit_code == expected[entry.kind], entry.code
        if entry.exit_code is not None:
            assert codes.exit_status(entry.code) == entry.exit_code
            assert CLASSES[entry.kind]("x", code=entry.code).exit_code == entry.exit_code
    assert VibcalcError("no equilibrium").exit_code == ExitCode.PROBLEM  # a plain error is a physics error
    with pytest.raises(ValueError, match="warning"):
        codes.exit_status(codes.DEGREES)


def test_a_run_of_several_files_exits_with_the_failure_to_act_on_first():
    ok, problem, usage, io = ExitCode.OK, ExitCode.PROBLEM, ExitCode.USAGE, ExitCode.IO
    assert codes.combined([]) == ok and codes.combined([ok, ok]) == ok
    assert codes.combined([ok, problem]) == problem
    assert codes.combined([problem, io, ok]) == io
    assert codes.combined([io, usage, problem]) == usage


HEAD = "coordinates: x\nparameters: m = 1, k = 4 N/m\nmass m at x\nspring k stretch x\n"


@pytest.mark.parametrize(
    "overrides, about, said",
    [
        ({"k": "2x"}, {}, "--set k=2x:1:2: error: unexpected 'x' after a number [E404]"),
        ({"k": "2 kgs2"}, {}, "--set k=2 kgs2:1:3: error: unknown unit 'kgs2' [E404]"),
        ({"k": "q"}, {}, "--set k=q:1:1: error: undefined name 'q' [E404]"),
        ({"k": "1e999"}, {}, "--set k=1e999:1:1: error: number is too large or too precise [E404]"),
        ({"k": "sqrt(-1)"}, {}, "--set k=sqrt(-1):1:1: error: the value of 'k' is not a real number (I) [E404]"),
        ({}, {"x": "1+"}, "--about x=1+:1:3: error: unexpected end of line; expected an expression [E404]"),
    ],
)
def test_a_set_or_about_value_that_does_not_read_is_wrong_usage(overrides, about, said):
    """As a --set name that is not a parameter (E401): the option is wrong, so exit 2, pointing into it."""
    with pytest.raises(UsageError) as info:
        load(HEAD, "p.txt", overrides, about)
    assert info.value.code == codes.BAD_SETTING and info.value.exit_code == ExitCode.USAGE
    assert info.value.format().startswith(said) and "[E404]" in info.value.format().splitlines()[0]


# Literal codes left outside the registry: none (a literal added anywhere in src fails the test below).
LEFT: dict[str, dict[str, int]] = {}


def _codes_in(text: str) -> Counter:
    """The string constants of Python ``text`` that are a code (``code="E403"``, ``"W202"``, in f-strings too)."""
    return Counter(
        node.value
        for node in ast.walk(ast.parse(text))
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and re.fullmatch(r"[EW]\d{3}", node.value)
    )


def _literal_codes() -> dict[str, Counter]:
    """Per source file (but the registry and the generated parser), the literal codes in it."""
    found = {}
    for path in sorted(SRC.rglob("*.py")):
        name = path.relative_to(SRC).as_posix()
        if name != "errors/codes.py" and not name.startswith("lang/_"):
            found[name] = _codes_in(path.read_text(encoding="utf-8"))
    return found


def test_no_code_is_spelled_outside_the_registry():
    """Every raise site names its code by a constant of vibcalc.errors.codes (codes.OUT_OF_TIME), never as
    "E301": a literal can name a code that means something else, and nothing would say so."""
    found = _literal_codes()
    new = {name: dict(counts - Counter(LEFT.get(name, {}))) for name, counts in found.items()}
    assert {name: counts for name, counts in new.items() if counts} == {}, "use the constants of vibcalc.errors.codes"
    gone = {name: dict(Counter(counts) - found.get(name, Counter())) for name, counts in LEFT.items()}
    assert {name: counts for name, counts in gone.items() if counts} == {}, "converted: take them out of LEFT"


def test_the_scan_finds_a_literal_code():
    """The scan above sees both forms, code="E…" and a bare literal, so its silence means something."""
    sample = 'raise UsageError("x", code="E403")\nX = "W202"\nY = "Exxx"\nZ = f"[{\'E301\'}] E302 is prose"\n'
    assert _codes_in(sample) == Counter({"E403": 1, "W202": 1, "E301": 1})


def test_the_registry_docstring_examples_hold():
    import doctest

    assert doctest.testmod(codes, optionflags=doctest.NORMALIZE_WHITESPACE).failed == 0
