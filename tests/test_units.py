"""Units after values: converted to SI against hand-written factors, errors for people, no eval path."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest
import sympy as sp
from hypothesis import given, settings

from vibcalc.errors import ParseError, VibcalcError
from vibcalc.lang.build import load

HEAD = "coordinates: x\nmass 1 at x\nspring 1 stretch x\n"


def value(text: str, name: str = "a", overrides=None):
    problem = load(HEAD + f"parameters: {text}\n", "p.txt", overrides=overrides)
    return next(p for p in problem.parameters if p.name == name)


@pytest.mark.parametrize(
    "written, si, unit",
    [
        ("1 kN/m", 1000, "N/m"),
        ("1.2 kN/m", 1200, "N/m"),
        ("30 cm", sp.Rational(3, 10), "m"),
        ("30 deg", sp.pi / 6, "rad"),
        ("0.02 kg*m^2", sp.Rational(1, 50), "kg*m^2"),
        ("2 kg", 2, "kg"),
        ("500 g", sp.Rational(1, 2), "kg"),
        ("5 mm", sp.Rational(1, 200), "m"),
        ("3 N*s/m", 3, "N*s/m"),
        ("2 N*m/rad", 2, "N*m/rad"),
        ("60 rpm", 2 * sp.pi, "rad/s"),
        ("1 ft", sp.Rational(3048, 10000), "m"),
        ("1 inch", sp.Rational(254, 10000), "m"),
        ("2 GPa", 2 * 10**9, "Pa"),
        ("9.81 m/s^2", sp.Rational(981, 100), "m/s^2"),
        ("1 kg/(m*s^2)", 1, "Pa"),
        ("1 m^-1", 1, "1/m"),
        ("4 m*(m/s)^2", 4, "m^3/s^2"),
        ("200 g*cm^2", sp.Rational(2, 10**5), "kg*m^2"),
        ("180 deg", sp.pi, "rad"),
        ("0.1 dimensionless", sp.Rational(1, 10), "1 (dimensionless)"),
        ("2*3 kN", 6000, "N"),
    ],
)
def test_a_unit_converts_to_si_by_the_hand_written_factor(written, si, unit):
    parameter = value(f"a = {written}")
    assert sp.simplify(parameter.value - si) == 0
    assert parameter.dimension.si() == unit


def test_a_value_without_a_unit_is_unchanged_and_has_no_dimension():
    parameter = value("a = 1.5")
    assert parameter.value == sp.Rational(3, 2) and parameter.dimension is None


def test_values_refer_to_earlier_values_in_si():
    problem = load(HEAD + "parameters: m = 200 g, l = 30 cm, J = m*l^2/12\n", "p.txt")
    values = {p.name: p.value for p in problem.parameters}
    assert values["J"] == sp.Rational(2, 10) * sp.Rational(3, 10) ** 2 / 12


def test_set_with_a_unit_converts():
    assert value("a = 1 kN/m", overrides={"a": "1200 N/m"}).value == 1200
    assert value("a = 1", overrides={"a": "1.2 kN/m"}).value == 1200


def test_set_without_a_unit_is_si_and_warns_when_the_file_writes_another_unit():
    problem = load(HEAD + "parameters: a = 1.2 kN/m\n", "p.txt", overrides={"a": "1500"})
    parameter = problem.parameters[0]
    assert parameter.value == 1500 and parameter.dimension.si() == "N/m"
    assert any("W204" == w.code and "SI units (N/m)" in w.message for w in problem.warnings)


def test_about_with_a_unit_converts_and_does_not_warn_about_degrees():
    problem = load(
        "coordinates: theta\nparameters: m = 1 kg, l = 1 m, g = 9.81 m/s^2\n"
        "mass m at (l*sin(theta), -l*cos(theta))\ngravity g\nabout theta = 180 deg\n",
        "p.txt",
    )
    assert problem.about["theta"] == sp.pi
    assert not any(w.code == "W202" for w in problem.warnings)


@pytest.mark.parametrize(
    "unit, hint",
    [
        ("kgg", "did you mean 'kg'?"),
        ("Kg", "did you mean 'kg'?"),
        ("Nm", "N*m"),
        ("Hz", "rad/s"),
        ("kilohertz", "rad/s"),
        ("degC", "mass, length, time and angle"),
        ("frobnitz", "units are SI"),
    ],
)
def test_an_unknown_unit_is_a_parse_error_with_line_column_caret_and_hint(unit, hint):
    with pytest.raises(ParseError) as info:
        load(HEAD + f"parameters: a = 2 {unit}\n", "p.txt")
    text = info.value.format()
    assert text.startswith("p.txt:4:19: error:") and "[E110]" in text
    assert "  4 | parameters: a = 2 " + unit in text and "^" * len(unit) in text
    assert hint in text


def test_a_power_of_a_unit_is_whole():
    with pytest.raises(ParseError, match="whole number"):
        load(HEAD + "parameters: a = 2 m^0.5\n", "p.txt")


def test_an_unknown_unit_in_set_points_into_the_option():
    with pytest.raises(VibcalcError) as info:
        value("a = 1", overrides={"a": "2 kgs2"})
    assert info.value.format().startswith("--set a=2 kgs2:1:3: error: unknown unit 'kgs2'")


PAYLOADS = [
    "__import__('os').system('echo pwned')",
    "().__class__.__bases__[0].__subclasses__()",
    "lambda: 1",
    "'echo pwned'",
    '"text"',
    "exec('1')",
    "eval('1')",
    "open('x')",
    "x.__dict__",
    "[1, 2]",
    "{1: 2}",
    "x if x else x",
    "x; import os",
    "__import__",
    "m*__class__",
    "kg*__builtins__",
    "meter * (1 + 1)",
    "m**2; import os",
]


@pytest.mark.parametrize("payload", PAYLOADS)
@pytest.mark.parametrize("where", ["file", "set", "about"])
def test_injection_in_a_unit_is_an_error_and_runs_nothing(payload, where, tmp_path, monkeypatch):
    import os

    called = []
    monkeypatch.setattr(os, "system", lambda *a: called.append(a))
    monkeypatch.chdir(tmp_path)
    with pytest.raises(VibcalcError):
        if where == "file":
            load(HEAD + f"parameters: a = 2 {payload}\n", "p.txt")
        elif where == "set":
            load(HEAD + "parameters: a = 2 kg\n", "p.txt", overrides={"a": f"2 {payload}"})
        else:
            load(HEAD + f"about x = 2 {payload}\n", "p.txt")
    assert called == []
    assert list(tmp_path.iterdir()) == []


def test_pint_never_sees_file_text(monkeypatch):
    """Only validated names reach pint: its string and expression parsers are never called."""
    from vibcalc.lang import units

    registry = units.registry()
    for method in ("parse_expression", "parse_units", "__call__", "Quantity", "Unit"):
        monkeypatch.setattr(type(registry), method, lambda *a, **k: pytest.fail("pint parsed text"), raising=False)
    assert value("a = 1.2 kN/m*s^2/(kg*m)").value == 1200


def test_a_file_without_units_imports_no_pint():
    code = (
        "import sys\n"
        "from vibcalc.lang.build import load\n"
        "load('coordinates: x\\nparameters: m = 2, k = 3\\nmass m at x\\nspring k stretch x\\n')\n"
        "sys.stderr.write(repr('pint' in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stderr.strip().endswith("False")


def test_every_common_unit_is_what_pint_reads():
    """The table of common units (read without pint) holds pint's own float factor and dimension of each name,
    float for float, and so gives lookup the same exact factor; it covers the common units and nothing else."""
    from vibcalc.lang import nodes, units

    assert set(units._COMMON) == set(units.COMMON_UNITS) - {units.DIMENSIONLESS}
    for name, (factor, *exponents) in units._COMMON.items():
        node = nodes.UnitName(id=name, span=None)
        pint_factor, pint_dimension = units._from_pint(node, None)
        assert factor == pint_factor, name
        assert units.Dimension(*exponents) == pint_dimension, name
        exact, dimension = units.lookup(node, None)
        assert sp.srepr(exact) == sp.srepr(units._exact(pint_factor, pint_dimension.angle)), name
        assert dimension == pint_dimension, name


def _unit_nodes():
    from hypothesis import strategies as st

    from vibcalc.lang import nodes, units

    names = st.sampled_from(units.COMMON_UNITS).map(lambda n: nodes.UnitName(id=n, span=None))
    return st.recursive(
        names,
        lambda inner: st.one_of(
            st.builds(lambda b, e: nodes.UnitPower(base=b, exponent=e, span=None), inner, st.integers(-3, 3)),
            st.builds(
                lambda o, a, b: nodes.UnitProduct(op=o, left=a, right=b, span=None), st.sampled_from("*/"), inner, inner
            ),
        ),
        max_leaves=6,
    )


@settings(max_examples=200, deadline=None)
@given(unit=_unit_nodes())
def test_a_unit_of_common_names_is_what_pint_reads(unit):
    """Any product, quotient and power of common units: the same exact factor (srepr) and dimension with the
    table as with every name read from pint."""
    from vibcalc.lang import units

    ours = units.evaluate(unit, None)
    original = units._COMMON
    try:
        units._COMMON = {}
        theirs = units.evaluate(unit, None)
    finally:
        units._COMMON = original
    assert sp.srepr(ours[0]) == sp.srepr(theirs[0]) and ours[1] == theirs[1]


def test_a_file_in_common_units_imports_no_pint_and_another_unit_does():
    code = (
        "import sys\n"
        "from vibcalc.lang.build import load\n"
        "load('coordinates: x\\nparameters: m = 500 g, k = 2.4 kN/m, c = 3 N*s/m\\nmass m at x\\n"
        "spring k stretch x\\nabout x = 5 mm\\n')\n"
        "sys.stderr.write(repr('pint' in sys.modules))\n"
        "load('coordinates: x\\nparameters: m = 2 slug, k = 3 N/m\\nmass m at x\\nspring k stretch x\\n')\n"
        "sys.stderr.write(repr('pint' in sys.modules))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.stderr.strip().endswith("FalseTrue"), done.stderr


# every common unit's factor and dimension as pint reads them (newton is not in the table: pint is imported)
_LOOKUPS = (
    "import sys\n"
    "{first}"
    "from vibcalc.lang import nodes, units\n"
    "from vibcalc.lang.build import load\n"
    "load('coordinates: x\\nparameters: m = 2 kg, k = 3 newton/m\\nmass m at x\\nspring k stretch x\\n')\n"
    "import pint.compat\n"
    "sys.stdout.write(repr(('dask' in sys.modules, pint.compat.HAS_DASK)) + '\\n')\n"
    "read = [units._from_pint(nodes.UnitName(id=u, span=None), None) for u in units._COMMON]\n"
    "sys.stdout.write(repr(read) + '\\n')\n"
    "import dask\n"
    "sys.stdout.write(repr(dask.__name__))\n"
)


def test_pint_is_imported_without_dask_and_reads_every_unit_as_with_it():
    """pint imports dask.base when Dask is installed (for Dask arrays, which vibcalc never gives it); reading a
    unit keeps it out, and every common unit's factor and dimension is what pint imported the usual way (Dask
    imported first) gives; Dask itself still imports afterwards (sweep --dask)."""
    pytest.importorskip("dask")

    def run(first: str) -> list[str]:
        code = _LOOKUPS.format(first=first)
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        return done.stdout.splitlines()

    ours, usual = run(""), run("import dask.base\n")
    assert ours[0] == "(False, False)" and usual[0] == "(True, True)"
    assert ours[1] == usual[1] and "1000" in ours[1]  # kN, kPa... : the table was read, not empty
    assert ours[2] == usual[2] == "'dask'"


def test_a_units_problem_frequency_is_the_si_hand_formula():
    """k = 1.2 kN/m, m = 500 g: ω = sqrt(k/m) = sqrt(1200/0.5) rad/s."""
    from vibcalc.answers import frequencies

    problem = load("coordinates: x\nparameters: m = 500 g, k = 1.2 kN/m\nmass m at x\nspring k stretch x\n", "p.txt")
    omega = frequencies(problem).modes[0].omega
    assert math.isclose(float(omega), math.sqrt(1200 / 0.5), rel_tol=1e-12)


def test_api_set_with_a_unit_against_hand_built_matrices():
    """m1 = 1.5 kg, m2 = 750 g, k = 2 kN/m (set), kc = 600 N/m: the eigenvalues of M⁻¹K, built by hand in SI."""
    import numpy as np
    from conftest import PROBLEMS_DIR

    import vibcalc

    problem = vibcalc.load(PROBLEMS_DIR / "units-two-masses.txt")
    got = sorted(md.omega_rad_s for md in problem.freq(set={"k": "2 kN/m"}).modes)
    M = np.diag([1.5, 0.75])
    K = np.array([[2600.0, -600.0], [-600.0, 2600.0]])
    want = sorted(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert got == pytest.approx(want, rel=1e-10)


@pytest.mark.parametrize(
    "written, words",
    [
        ("2*b c", "a unit follows a number"),  # c would be the speed of light: a forgotten '*'
        ("2 c", "does not read 'c' as a unit"),
        ("2 m*x", "does not read 'x' as a unit"),
        ("2x", "after a number"),
        ("2 kg m", "units are joined with '*' or '/': kg*m"),
        ("2 (kg)", "a unit after a value starts with a name"),
    ],
)
def test_a_forgotten_star_is_not_read_as_a_unit(written, words):
    with pytest.raises(VibcalcError) as info:
        load(HEAD + f"parameters: b = 1, a = {written}\n", "p.txt")
    assert words in info.value.format()


def test_a_constant_of_digits_and_pi_takes_a_unit():
    assert value("a = 2*pi*50 rad/s").value == 100 * sp.pi
    assert value("a = pi/6 rad").value == sp.pi / 6
