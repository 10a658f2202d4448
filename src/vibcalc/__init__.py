"""vibcalc: a calculator for mechanical vibrations, as a command line and a Python API.

>>> import vibcalc
>>> p = vibcalc.load("problems/pulley.txt")  # doctest: +SKIP
>>> p.freq(set={"k": 1200}).frequencies      # doctest: +SKIP

``import vibcalc`` stays light: the API (and with it sympy and numpy) is
imported at the first use of one of its names. See docs/api.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from vibcalc.errors import ModelError, ParseError, PhysicsError, ProblemWarning, UsageError, VibcalcError

__version__ = "0.1.0"

__all__ = [
    "load",
    "parse",
    "Problem",
    "Result",
    "Mode",
    "Matrices",
    "VibcalcError",
    "ParseError",
    "ModelError",
    "PhysicsError",
    "UsageError",
    "ProblemWarning",
    "__version__",
]

if TYPE_CHECKING:  # the names __getattr__ gives, for type checkers
    from vibcalc.api import Matrices, Mode, Problem, Result, load, parse

_API = {"load", "parse", "Problem", "Result", "Mode", "Matrices"}


def __getattr__(name: str) -> Any:
    """The API's names, imported at first use (so ``vibcalc --help`` stays fast)."""
    if name in _API:
        from vibcalc import api

        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vibcalc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _API)
