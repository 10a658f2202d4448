"""The registry of error and warning codes: each code once, with its title, what to do, and its class.

A code's class decides the exit status of a run that ends with it (:func:`exit_status`):

- ``E1xx`` parse, ``E2xx`` model, ``E3xx`` physics: a problem in the input or the physics, exit 1;
- ``E4xx`` usage: wrong command-line (or API) use, exit 2;
- ``E5xx`` I/O: the answer was worked out but could not be written, exit 3;
- ``W2xx`` warnings do not change the exit status.

Every raise site names its code by a constant of this module (``codes.OUT_OF_TIME``), never by its
spelling; the constants are the codes' strings, so ``error.code == codes.OUT_OF_TIME``. A code that is
not here cannot be given to an error (:func:`entry` raises). docs/format.md's table of codes is
written from here (:func:`markdown_table`, docs/make_codes.py).

>>> entry(OUT_OF_TIME).title
"the run's deadline passed: its CPU budget (`--timeout`) or its wall-time backstop (10 × `--timeout`)"
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from enum import Enum, IntEnum
from types import MappingProxyType

from vibcalc.records import frozen_record


class ExitCode(IntEnum):
    """Process exit codes (documented in docs/format.md, "Errors", and ``--help``)."""

    OK = 0
    PROBLEM = 1  # bad input or physics: parse error, no equilibrium, singular M
    USAGE = 2  # wrong command-line usage
    IO = 3  # the answer could not be written: --export, --plot, standard output
    INTERRUPTED = 130


class Kind(Enum):
    """The class of a code: the stage that refused, and with it the exit status."""

    PARSE = ("parse", "E1", ExitCode.PROBLEM)
    MODEL = ("model", "E2", ExitCode.PROBLEM)
    PHYSICS = ("physics", "E3", ExitCode.PROBLEM)
    USAGE = ("usage", "E4", ExitCode.USAGE)
    IO = ("I/O", "E5", ExitCode.IO)
    WARNING = ("warning", "W2", None)

    def __init__(self, word: str, prefix: str, exit_code: ExitCode | None) -> None:
        self.word = word
        self.prefix = prefix
        self.exit_code = exit_code


@frozen_record
class Code:
    """One registered code."""

    code: str
    kind: Kind
    title: str  # what it means, as the docs' table says it
    action: str  # what the user should do
    replaced_by: str | None = None  # a code being retired, once its raise sites move to this one

    @property
    def exit_code(self) -> ExitCode | None:
        """The exit status of a run that ends with this code (None for a warning)."""
        return self.kind.exit_code


_REGISTRY: dict[str, Code] = {}


def _code(code: str, kind: Kind, title: str, action: str, replaced_by: str | None = None) -> str:
    if not (code.startswith(kind.prefix) and len(code) == 4 and code[1:].isdigit()) or code in _REGISTRY:
        raise ValueError(f"bad or repeated code {code!r} for {kind.word}")  # pragma: no cover - registry typo
    _REGISTRY[code] = Code(code, kind, title, action, replaced_by)
    return code


P, M, X, U, IO, W = Kind.PARSE, Kind.MODEL, Kind.PHYSICS, Kind.USAGE, Kind.IO, Kind.WARNING
_LIMITS = "see [Limits](#limits)"

# E1xx: the text is not a statement of the language (ParseError)
SYNTAX = _code("E100", P, "another syntax error", "read the message and the caret; the grammar is in this document")
UNEXPECTED = _code(
    "E101",
    P,
    "an unexpected word, symbol or end of line (the message says what was expected)",
    "write what the message expects at the caret",
)
BAD_CHARACTER = _code(
    "E102", P, "a character that has no place in the language, or in a name", "delete or replace the character"
)
LANGUAGE_LIMIT = _code(
    "E103",
    P,
    f"a limit of the language exceeded: line length, lines, operators per line, bracket nesting ({_LIMITS})",
    "split the line or the expression, or name a part of it",
)
CONTROL_CHARACTER = _code("E104", P, "a control character in the text", "delete it (the message shows it escaped)")
OPTION_TWICE = _code("E105", P, "an option (`length`, `along`) given twice", "keep one of them")
UNKNOWN_STATEMENT = _code("E106", P, "an unknown statement keyword", "use a statement of this document (the hint)")
TITLE_TWICE = _code("E107", P, "the title given twice", "keep one title")
NOT_A_PROBLEM_FILE = _code(
    "E108",
    P,
    "the file cannot be read as a problem: too large, binary, not UTF-8",
    "give a UTF-8 text file of at most 10 MB",
)
CANNOT_OPEN = _code(
    "E109",
    P,
    "the file cannot be opened: no such file, a directory, no permission, standard input closed",
    "check the path and its permissions (`vibcalc examples` lists the bundled problems)",
)
BAD_UNIT = _code(
    "E110",
    P,
    "a unit: unknown, outside mechanics (`degC`), not read (`Hz`, `Nm`), or a power that is not a whole number",
    "write a unit of [Units](#units) (the hint suggests the closest)",
)

# E2xx: well-formed statements that do not make a model (ModelError)
MODEL = _code("E200", M, "another model error", "read the message at the line")
NAME = _code(
    "E201",
    M,
    "a name: undefined, used before its definition, declared twice, predefined",
    "define the name before its use, once, and not as a predefined one (the hint suggests the closest)",
)
WRONG_KIND = _code(
    "E202",
    M,
    "the wrong kind of value: a point where a number belongs (or the reverse), mixed dimensions, a velocity, "
    "coordinate or time where none may be",
    "give the kind of value the message names",
)
FUNCTION = _code(
    "E203",
    M,
    "an unknown function or component, or the wrong number of arguments",
    "use a function of [Expressions](#expressions) with its number of arguments",
)
NOT_REAL = _code(
    "E204",
    M,
    "a value that is not a real number, or refers to something without a value; division by zero",
    "give a value that is a real number",
)
TOO_LARGE = _code(
    "E205", M, f"a number, power or expression too large ({_LIMITS})", "use smaller numbers or a simpler expression"
)
GIVEN_TWICE = _code("E206", M, "a statement or value given twice (`gravity`, `about`)", "keep one of them")
INCOMPLETE = _code(
    "E207",
    M,
    "a model incomplete or inconsistent: no coordinates, an unused coordinate, a constraint without one, "
    "a zero direction",
    "add or remove what the message names",
)
DIMENSIONS = _code(
    "E208",
    M,
    "dimensions that do not agree, in a file that writes units (see [Dimensions](#dimensions))",
    "correct the unit or the expression the message names",
)

# 3-D rigid bodies (E22x, docs/format.md "Rigid bodies in 3-D")
BODY_INERTIA = _code(
    "E220",
    M,
    "a 3-D body's inertia: missing, not three moments or a 3×3 tensor, not symmetric, not positive definite, "
    "or principal moments that break the triangle inequality (A + B ≥ C)",
    "give the principal moments `inertia (I1, I2, I3)` or the symmetric tensor of a real body (the message says "
    "which moments fail)",
)
UNKNOWN_AXIS = _code(
    "E221", M, "an unknown axis of a rotation or of a frame (the axes are x, y, z)", "write `x`, `y` or `z`"
)
SINGULAR_ROTATIONS = _code(
    "E222",
    M,
    "a frame's rotation sequence singular at the configuration studied (gimbal lock: Euler's z-x-z at θ = 0)",
    "choose a sequence regular there, e.g. Tait–Bryan `rotations x a, y b, z c` about an upright position",
)
NOT_IN_BODY = _code(
    "E223",
    M,
    "the point a body's inertia is given about is not fixed in the body",
    "give the inertia about the centre or about a point of the body (a fixed tip)",
)
# velocity (nonholonomic) constraints (E224, docs/format.md "Velocity constraints")
VELOCITY_CONSTRAINT = _code(
    "E224",
    M,
    "a velocity constraint that is not one: not linear in the velocities, with an acceleration or a term free "
    "of velocities, a rolling disc without its body, axis or ground, a knife edge off the plane",
    "write it as the message's hint shows (`constraint x' = r*phi'`, `rolling D axis y radius r on ground`, "
    "`knife at P along F.x`)",
)

# E3xx: a model vibcalc cannot analyse correctly (PhysicsError)
PHYSICS = _code(
    "E300", X, "a physics error (codes `E3xx` are given by the analysis)", "the message says why; the hint what to try"
)
OUT_OF_TIME = _code(
    "E301",
    X,
    "the run's deadline passed: its CPU budget (`--timeout`) or its wall-time backstop (10 × `--timeout`)",
    "give the parameters values, analyse fewer degrees of freedom, or raise `--timeout`",
)
NOT_SMOOTH = _code(
    "E302",
    X,
    "a kink (`abs`, a cable through its end point) where the analysis must differentiate",
    "move the equilibrium off the kink, or write a smooth expression",
)
OUT_OF_MEMORY = _code(
    "E303",
    X,
    "out of memory: the run passed its limit (`--max-memory`)",
    "give the parameters values, analyse fewer degrees of freedom, or raise `--max-memory`",
)

# E4xx: wrong command-line or API use (UsageError)
USAGE = _code("E400", U, "another usage error", "see the command's `--help`")
NOT_A_PARAMETER = _code(
    "E401",
    U,
    "`--set` (or a sweep's range) names something that is not a parameter of the file",
    "name a parameter of the file (the hint lists them)",
)
NOT_A_COORDINATE = _code(
    "E402",
    U,
    "`--about` (or `--initial`) names something that is not a coordinate of the file",
    "name a coordinate of the file (the hint lists them)",
)
BAD_VALUE = _code(
    "E403",
    U,
    "an option's value out of range or of the wrong type (`--until`, `--amplitude`; in the Python API `set=`, "
    "`amplitude=`, `timeout=`, `unit=`, `modes=`...)",
    "give a value in the range the message names",
)
BAD_SETTING = _code(
    "E404",
    U,
    "a `--set` or `--about` value that does not read: its syntax, unit, names or dimension (the message says "
    "which, pointing into the option)",
    "correct the value as the message says",
)
PLOT_TARGET = _code(
    "E420",
    U,
    "`--plot` names something that cannot be drawn to: not a `.png`, `.svg` or `.pdf` file name, nor `term`",
    "give a `.png`, `.svg` or `.pdf` file name, or `term`",
)

# E5xx: the answer was worked out but could not be written (WriteError)
WRITE = _code("E500", IO, "another I/O error", "check the disk and the permissions")
EXPORT_UNWRITABLE = _code(
    "E501",
    IO,
    "the `--export` file cannot be written (no such directory, no permission, disk full)",
    "check that the directory exists and is writable",
)
PLOT_UNWRITABLE = _code(
    "E502",
    IO,
    "the `--plot` file cannot be written (no such directory, no permission, disk full)",
    "check that the directory exists and is writable",
)
OUTPUT_UNWRITABLE = _code(
    "E503",
    IO,
    "standard output cannot take the result (closed, disk full, an I/O error; a reader that has gone ends "
    "quietly with 0)",
    "write to a place with room, or to a pipe that reads it all",
)

# W2xx: remarks that do not stop the work (ProblemWarning)
WARNING = _code("W200", W, "a warning", "read it: the answer is given, with this caveat")
GRAVITY_UNUSED = _code(
    "W201", W, "gravity that cannot act as written", "say which way is down (`gravity g along x`), as the hint shows"
)
DEGREES = _code(
    "W202",
    W,
    "a number that looks like degrees where radians are meant",
    "write `deg` after degrees (`30 deg`) or use `pi`",
)
SIGN_UNDECIDED = _code(
    "W203",
    W,
    "a mass or moment of inertia whose sign cannot be decided from the parameters (a certainly negative or "
    "complex one is an error, `E204`)",
    "give the parameters values to check it",
)
SET_IN_SI = _code(
    "W204",
    W,
    "a `--set` value without a unit for a parameter the file writes in another unit: it is taken in SI units",
    'write the unit in the value: `--set "k=2 kN/m"`',
)
PARTIAL_DIMENSIONS = _code(
    "W205",
    W,
    "the dimensional check is partial: names without a unit, or coordinates whose dimension nothing decides",
    "give every value a unit to check the whole model",
)
UNUSED_PARAMETER = _code(
    "W206",
    W,
    "a parameter given a value that nothing uses (a forgotten `gravity g`, a damper's `c` without its damper)",
    "add the line that uses it, or remove it from `parameters:`",
)
FIXED_ANGLE = _code(
    "W207",
    W,
    "a `body` or `rotor` whose angle a constraint fixes (`constraint theta = 0`): its moment of inertia adds nothing",
    "give the body an angle a coordinate keeps, or write it as a `mass`",
)
NO_FREEDOM = _code(
    "W208",
    W,
    "constraints that leave no degree of freedom: nothing can move, so there is no mode (freq and modes list "
    "none; verify, response, sweep, simulate, backbone and cycle refuse)",
    "remove a constraint, or check that each removes a freedom the system has",
)

del P, M, X, U, IO, W

REGISTRY: Mapping[str, Code] = MappingProxyType(_REGISTRY)


def entry(code: str) -> Code:
    """The registered entry of ``code``; a code that is not registered raises ValueError.

    >>> entry("E401").kind is Kind.USAGE
    True
    """
    try:
        return _REGISTRY[code]
    except (KeyError, TypeError):
        raise ValueError(f"{code!r} is not a registered error or warning code (vibcalc.errors.codes)") from None


def exit_status(code: str | None) -> ExitCode:
    """The exit status of a run that ends with an error of ``code`` (None: a plain physics error, 1).

    >>> int(exit_status(BAD_VALUE)), int(exit_status(EXPORT_UNWRITABLE))
    (2, 3)
    """
    found = ExitCode.PROBLEM if code is None else entry(code).exit_code
    if found is None:
        raise ValueError(f"{code} is a warning: it has no exit status")
    return found


# When a run has several failures (several files), the one a script must act on first decides.
_PRECEDENCE = (ExitCode.USAGE, ExitCode.IO, ExitCode.PROBLEM)


def combined(statuses: Iterable[ExitCode]) -> ExitCode:
    """The exit status of a run whose files ended with ``statuses``: usage over I/O over a problem.

    >>> int(combined([ExitCode.OK, ExitCode.PROBLEM, ExitCode.USAGE]))
    2
    """
    seen = set(statuses)
    return next((status for status in _PRECEDENCE if status in seen), ExitCode.OK)


def markdown_table() -> str:
    """The table of every code for docs/format.md: code, class (exit status), meaning, what to do."""
    rows = ["| code | class (exit) | meaning | what to do |", "|---|---|---|---|"]
    for item in _REGISTRY.values():
        kind = item.kind.word + ("" if item.exit_code is None else f" ({int(item.exit_code)})")
        title = item.title + (f"; being replaced by `{item.replaced_by}`" if item.replaced_by else "")
        rows.append(f"| `{item.code}` | {kind} | {title} | {item.action} |")
    return "\n".join(rows) + "\n"
