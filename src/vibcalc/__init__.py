"""vibcalc: a calculator for mechanical vibrations, as a command line and a Python API.

>>> import vibcalc
>>> p = vibcalc.load("problems/pulley.txt")  # doctest: +SKIP
>>> p.freq(set={"k": 1200}).frequencies      # doctest: +SKIP

``import vibcalc`` imports nothing: the API (and with it sympy and numpy) and
the errors come at the first use of one of their names, so that the console
script's Ctrl-C handler is in place before any import runs. See docs/api.md.
"""

# no import here at all (not even typing): see above
TYPE_CHECKING = False  # typing.TYPE_CHECKING's value at run time; type checkers take it as True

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
    "WriteError",
    "ProblemWarning",
    "__version__",
]

if TYPE_CHECKING:  # the names __getattr__ gives, for type checkers
    from vibcalc.api import Matrices, Mode, Problem, Result, load, parse
    from vibcalc.errors import (
        ModelError,
        ParseError,
        PhysicsError,
        ProblemWarning,
        UsageError,
        VibcalcError,
        WriteError,
    )

_API = {"load", "parse", "Problem", "Result", "Mode", "Matrices"}
_ERRORS = {"VibcalcError", "ParseError", "ModelError", "PhysicsError", "UsageError", "WriteError", "ProblemWarning"}


def __getattr__(name: str) -> object:
    """The API's names, imported at first use (so ``vibcalc --help`` stays fast)."""
    if name in _API or name in _ERRORS:
        from vibcalc import api, errors

        value = getattr(api if name in _API else errors, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vibcalc' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _API | _ERRORS)
