"""Units after values (``m = 2 kg``, ``--set "k=1.2 kN/m"``, ``about theta = 30 deg``), converted to SI.

Our grammar parses the unit expression (names, ``*``, ``/``, whole powers,
brackets) into :class:`~vibcalc.lang.nodes.UnitName`,
:class:`~vibcalc.lang.nodes.UnitPower` and
:class:`~vibcalc.lang.nodes.UnitProduct`; pint is used only as a table of unit
names: each name, already a validated identifier, is looked up with
``parse_unit_name`` and its root units read from a ``UnitsContainer`` built
here. No file text ever reaches pint's string or expression parser, and pint
is imported only when a file writes a unit other than the common ones (:data:`_COMMON`, pint's
own factors, checked against it by the tests).
"""

from __future__ import annotations

import difflib
import re
import sys
from fractions import Fraction
from functools import lru_cache
from typing import Protocol

import sympy as sp

from vibcalc.errors import ParseError, ProblemWarning, Source, codes
from vibcalc.lang import nodes as syn
from vibcalc.model import NONE, Dimension
from vibcalc.records import frozen_record

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
# pint's root units and the SI base dimensions of mechanics (the gram becomes the kilogram below)
_ROOTS = {"gram": "mass", "meter": "length", "second": "time", "radian": "angle"}
# names pint reads in a way a vibration problem never means
_REFUSED = {
    "Nm": "N*m is written with '*': N*m",
    "kNm": "kN*m is written with '*': kN*m",
    "Hz": "Hz counts cycles and vibcalc's rates are angular: write 2*pi*50 rad/s for 50 Hz (or 3000 rpm)",
    "kHz": "Hz counts cycles and vibcalc's rates are angular: write 2*pi*f rad/s",
    "G": "G is read as the gauss; for a shear modulus write GPa (G = 79.3 GPa)",
}
# one-letter names read as units; pint has more (c, l, d, a...), which are more often a forgotten '*'
_ONE_LETTER = frozenset("m g s t h N J W".split())
# the word for a dimensionless value: a damping ratio, a count
DIMENSIONLESS = "dimensionless"
COMMON_UNITS = (
    "kg g mg t m cm mm um km s ms min h N kN MN mN Pa kPa MPa GPa J kJ W kW rad deg rpm turn "
    "lb lbf inch ft dimensionless"
).split()

# The common units as pint reads them (lookup's own path through pint: the float factor to SI, grams made
# kilograms, the exponents of mass, length, time and angle), so that a file written in them imports no pint and
# builds no registry (≈ 0.4 s for the first file with units). tests/test_units.py checks every entry against
# pint's registry, float for float; a name not here is read from pint.
_COMMON: dict[str, tuple[float, int, int, int, int]] = {
    "kg": (1.0, 1, 0, 0, 0),
    "g": (0.001, 1, 0, 0, 0),
    "mg": (1e-06, 1, 0, 0, 0),
    "t": (1000.0, 1, 0, 0, 0),
    "m": (1.0, 0, 1, 0, 0),
    "cm": (0.01, 0, 1, 0, 0),
    "mm": (0.001, 0, 1, 0, 0),
    "um": (1e-06, 0, 1, 0, 0),
    "km": (1000.0, 0, 1, 0, 0),
    "s": (1.0, 0, 0, 1, 0),
    "ms": (0.001, 0, 0, 1, 0),
    "min": (60.0, 0, 0, 1, 0),
    "h": (3600.0, 0, 0, 1, 0),
    "N": (1.0, 1, 1, -2, 0),
    "kN": (1000.0, 1, 1, -2, 0),
    "MN": (1000000.0, 1, 1, -2, 0),
    "mN": (0.001, 1, 1, -2, 0),
    "Pa": (1.0, 1, -1, -2, 0),
    "kPa": (1000.0, 1, -1, -2, 0),
    "MPa": (1000000.0, 1, -1, -2, 0),
    "GPa": (1000000000.0, 1, -1, -2, 0),
    "J": (1.0, 1, 2, -2, 0),
    "kJ": (1000.0, 1, 2, -2, 0),
    "W": (1.0, 1, 2, -3, 0),
    "kW": (1000.0, 1, 2, -3, 0),
    "rad": (1.0, 0, 0, 0, 1),
    "deg": (0.017453292519943295, 0, 0, 0, 1),
    "rpm": (0.10471975511965977, 0, 0, -1, 1),
    "turn": (6.283185307179586, 0, 0, 0, 1),
    "lb": (0.4535923700000001, 1, 0, 0, 0),
    "lbf": (4.4482216152605005, 1, 1, -2, 0),
    "inch": (0.0254, 0, 1, 0, 0),
    "ft": (0.30479999999999996, 0, 1, 0, 0),
}


@lru_cache(maxsize=1)
def registry():
    """pint's registry of unit names (loaded on the first unit outside :data:`_COMMON`, ~0.3 s)."""
    _import_pint_without_dask()
    import pint

    return pint.UnitRegistry()


def _import_pint_without_dask() -> None:
    """Import pint without the Dask it would import for nothing.

    pint (0.24, 0.25) imports ``dask.base`` when ``find_spec("dask")`` finds Dask installed (``pip install
    'vibcalc[dask]'`` installs it), only so that its quantities can wrap Dask arrays; that import (yaml,
    jinja2, importlib_metadata, ...) is more than half of pint's. Here pint is a table of unit names and never
    sees an array, so while pint is imported Dask is marked as absent (``sys.modules["dask"] = None``, which
    ``find_spec`` reports as "not installed"); the mark is removed at once, so ``sweep --dask`` imports it as
    usual. With Dask already imported, or pint already imported, nothing changes."""
    if "pint" in sys.modules or "dask" in sys.modules:
        return
    sys.modules["dask"] = None  # type: ignore[assignment]  # the import system's own "not installed" mark
    try:
        import pint  # noqa: F401
    finally:
        if sys.modules.get("dask", 0) is None:
            del sys.modules["dask"]


def _exact(factor: float, angle: Fraction) -> sp.Expr:
    """pint's float factor as the exact number it stands for: 1/100, 0.3048, π/180."""
    if angle:
        ratio = sp.Rational(factor / float(sp.pi) ** float(angle)).limit_denominator(100_000)
        if abs(float(ratio) * float(sp.pi) ** float(angle) - factor) <= 1e-14 * abs(factor):
            return ratio * sp.pi ** sp.Rational(angle.numerator, angle.denominator)
    return sp.Rational(f"{factor:.15g}")


def _glued(node: syn.UnitName, source: Source | None) -> bool:
    """``2x``: a name written against a number is a forgotten '*' more often than a unit."""
    if source is None or node.span.col < 2:
        return False
    line = source.line(node.span.line)
    return len(line) >= node.span.col - 1 and line[node.span.col - 2].isdigit()


def _unknown(node: syn.UnitName, source: Source | None, hint: str | None = None) -> ParseError:
    if hint is None and _glued(node, source):
        return ParseError(
            f"unexpected '{node.id}' after a number",
            node.span,
            hint=f"write multiplication with '*': 2*{node.id}, not 2{node.id} (a unit is written after a space: 2 kg)",
            source=source,
            code=codes.UNEXPECTED,
        )
    if hint is None:
        names = list(COMMON_UNITS)
        close = [n for n in names if n.lower() == node.id.lower()] or difflib.get_close_matches(
            node.id, names, n=1, cutoff=0.6
        )
        if close:
            match = next((n for n in names if n.lower() == close[0].lower()), close[0])
            hint = f"did you mean '{match}'?"
        else:
            hint = (
                "units are SI and common ones, e.g. kg, m, cm, s, N, kN/m, N*m/rad, kg*m^2, deg, rpm; "
                "a name after a number is read as its unit: to multiply, write '*' (2*m*x)"
            )
    return ParseError(f"unknown unit '{node.id}'", node.span, hint=hint, source=source, code=codes.BAD_UNIT)


def lookup(node: syn.UnitName, source: Source | None) -> tuple[sp.Expr, Dimension]:
    """One unit name: its factor to SI and its dimension."""
    name = node.id
    if name == DIMENSIONLESS:
        return sp.Integer(1), NONE
    if name in _REFUSED:
        raise ParseError(
            f"vibcalc does not read the unit '{name}'",
            node.span,
            hint=_REFUSED[name],
            source=source,
            code=codes.BAD_UNIT,
        )
    if not _IDENTIFIER.fullmatch(name):
        raise _unknown(node, source)
    if len(name) == 1 and name not in _ONE_LETTER:
        if _glued(node, source):
            raise _unknown(node, source)  # 2x: a forgotten '*'
        raise ParseError(
            f"vibcalc does not read '{name}' as a unit",
            node.span,
            hint=f"one-letter units are {', '.join(sorted(_ONE_LETTER))}; others ('c' is the speed of light "
            "to pint) are more likely a name with '*' forgotten",
            source=source,
            code=codes.BAD_UNIT,
        )
    known = _COMMON.get(name)
    if known is None:
        factor, dimension = _from_pint(node, source)
    else:
        factor, dimension = known[0], Dimension(*(Fraction(e) for e in known[1:]))
    return _exact(factor, dimension.angle), dimension


def _from_pint(node: syn.UnitName, source: Source | None) -> tuple[float, Dimension]:
    """A unit name outside :data:`_COMMON` read from pint's registry: its float factor to SI and its dimension."""
    name = node.id
    ureg = registry()
    from pint.util import UnitsContainer

    parses = ureg.parse_unit_name(name)
    if not parses:
        raise _unknown(node, source)
    prefix, unit, suffix = parses[0]
    if unit == "hertz":  # MHz, kilohertz...: cycles, as for Hz
        raise ParseError(
            f"vibcalc does not read the unit '{name}'",
            node.span,
            hint=_REFUSED["Hz"],
            source=source,
            code=codes.BAD_UNIT,
        )
    if len(parses) > 1 and prefix:  # 'ft': foot before femto-tonne; a prefixed reading alone is ambiguous
        raise _unknown(node, source, f"'{name}' can be read {len(parses)} ways; write the unit's full name")
    factor, root = ureg.get_root_units(UnitsContainer({prefix + unit: 1}))
    dimension = NONE
    for root_name, exponent in dict(root._units).items():
        if root_name not in _ROOTS or Fraction(exponent).denominator != 1:
            raise ParseError(
                f"the unit '{name}' ({unit.replace('_', ' ')}) is not a unit of mechanics",
                node.span,
                hint="units of mass, length, time and angle: kg, m, s, rad and their combinations",
                source=source,
                code=codes.BAD_UNIT,
            )
        dimension = dimension * Dimension(**{_ROOTS[root_name]: Fraction(1)}) ** int(exponent)
    return float(factor) / 1000.0 ** float(dimension.mass), dimension  # grams → kilograms


def evaluate(node, source: Source | None) -> tuple[sp.Expr, Dimension]:
    """A unit expression: its factor to SI and its dimension (``kN/m`` → 1000, N/m)."""
    if isinstance(node, syn.UnitName):
        return lookup(node, source)
    if isinstance(node, syn.UnitPower):
        factor, dimension = evaluate(node.base, source)
        return factor**node.exponent, dimension**node.exponent
    if isinstance(node, syn.UnitProduct):
        lf, ld = evaluate(node.left, source)
        rf, rd = evaluate(node.right, source)
        return (lf * rf, ld * rd) if node.op == "*" else (lf / rf, ld / rd)
    raise TypeError(node)  # pragma: no cover - the grammar builds no other unit node


def text(node) -> str:
    """The unit as written, normalised: ``kg*m^2``, ``N/(m*s)``."""
    if isinstance(node, syn.UnitName):
        return node.id
    if isinstance(node, syn.UnitPower):
        base = text(node.base)
        base = base if isinstance(node.base, syn.UnitName) else f"({base})"
        return f"{base}^{node.exponent}"
    right = text(node.right)
    if isinstance(node.right, syn.UnitProduct):
        right = f"({right})"
    return f"{text(node.left)}{node.op}{right}"


@frozen_record
class Quantity:
    """What a value's unit said: its dimension, the unit as written, and the factor applied."""

    dimension: Dimension
    written: str
    factor: sp.Expr


def _numeric(node) -> bool:
    """A number written with digits and pi only (``1.2``, ``-5``, ``2*pi*50``): what a unit may follow."""
    if isinstance(node, syn.Number):
        return True
    if isinstance(node, syn.Name):
        return node.id == "pi"
    if isinstance(node, syn.Neg):
        return _numeric(node.operand)
    if isinstance(node, syn.BinOp):
        return _numeric(node.left) and _numeric(node.right)
    return False


def split(node, source: Source | None) -> tuple[object, Quantity | None]:
    """A value node and what its unit says (None without a unit)."""
    if not isinstance(node, syn.WithUnit):
        return node, None
    if not _numeric(node.value):
        first: syn.Node = node.unit
        while isinstance(first, (syn.UnitProduct, syn.UnitPower)):
            first = first.left if isinstance(first, syn.UnitProduct) else first.base
        assert isinstance(first, syn.UnitName)  # the grammar starts every unit with a name
        raise ParseError(
            f"a unit follows a number, and here '{first.id}' follows an expression of names",
            node.unit.span,
            hint=f"write '*' to multiply by '{first.id}'; a value with a unit is a number (of digits and pi) "
            "and its unit: k = 1.2 kN/m, w = 2*pi*50 rad/s",
            source=source,
            code=codes.BAD_UNIT,
        )
    factor, dimension = evaluate(node.unit, source)
    return node.value, Quantity(dimension, text(node.unit), factor)


class SetValues(Protocol):
    """What :func:`inherit` reads and writes of the problem being built (a :class:`~vibcalc.lang.draft.Draft`)."""

    @property
    def source(self) -> Source: ...
    @property
    def overrides(self) -> dict[str, str]: ...
    @property
    def quantities(self) -> dict[str, Quantity]: ...
    @property
    def warnings(self) -> list[ProblemWarning]: ...


def inherit(builder: SetValues, binding: syn.Binding) -> None:
    """``--set k=1200`` for a file's ``k = 1.2 kN/m``: a bare number is SI, of the file's dimension.

    Said on stderr when the file's unit is not SI itself, since 1.2 would otherwise be misread as 1.2 kN/m."""
    if binding.name in builder.quantities or not isinstance(binding.value, syn.WithUnit):
        return
    factor, dimension = evaluate(binding.value.unit, builder.source)
    builder.quantities[binding.name] = Quantity(dimension, dimension.si(), sp.Integer(1))
    if factor != 1:
        text_set = builder.overrides[binding.name]
        builder.warnings.append(
            ProblemWarning(
                f"--set {binding.name}={text_set}: a value without a unit is in SI units ({dimension.si()}), "
                f"not in the file's {text(binding.value.unit)}",
                binding.value.span,
                hint=f'write the unit: --set "{binding.name}={text_set} {text(binding.value.unit)}"',
                source=builder.source,
                code=codes.SET_IN_SI,
            )
        )


def as_written(quantity: Quantity | None) -> tuple[Dimension | None, str | None]:
    """A parameter's dimension and its unit as written, for the model."""
    return (quantity.dimension, quantity.written) if quantity else (None, None)
