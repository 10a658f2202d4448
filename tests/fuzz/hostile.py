"""The hostile families of the long run (issue 27, point 7): the kinds of input that found the faults of
issue 27, written from a generated problem (:mod:`fuzz.strategies`) by a seeded ``random.Random``, so an
input is a function of its number alone.

``unicode``   encodings (a BOM, UTF-16, Latin-1, broken UTF-8, CR and CRLF) and odd Unicode: a digit of a
              number swapped for a Unicode digit that looks like one (``৪`` is a Bengali four), fullwidth
              digits, superscripts, zero-width and no-break spaces, a Unicode minus, confusable letters.
              A digit that is not ASCII inside a number must be refused (``expect_refusal``): read, it would
              be a number other than the one the reader sees.
``names``     coordinates and parameters renamed to names that clash with sympy, numpy and Python
              (``E``, ``I``, ``S``, ``N``, ``pi``, ``oo``, ``beta``, ``lambda``, ``np``, ``__import__``...).
              ``renamed`` keeps the original text: where both give frequencies, they are the same numbers.
``numbers``   hostile numbers inside functions (``log(1e20)``, ``atan(10^30)``, ``exp(700)``, ``sinh(-800)``,
              ``sqrt(1e-320)``, 60-digit integers...) in values, coefficients, stretches, ``along`` and
              ``about``.
``limits``    the edges of the size limits (lib/reading.py, lang/bounds.py: line length, nesting, operators,
              digits, exponents, lines, bytes, loop families up to draft.MAX_EXPANDED and one past): each side
              of each edge, and indexed families big enough that only the deadline stops them.
``signals``   a SIGINT or SIGTERM at a seeded moment of an ``--export`` write (in a forked child with the
              console script's handler): the target is its old self or the whole new file, its permissions
              kept, and no temporary file is left.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass

FAMILIES = ("unicode", "names", "numbers", "limits", "signals")
HOSTILE_EVERY = 5  # one input in this many is hostile (its family by turns), the rest as generated


@dataclass
class Hostile:
    """One hostile input: the bytes (or text) read, and what must hold beyond "a result or a clean error"."""

    family: str
    data: bytes
    what: str  # the mutation, for the report
    expect_refusal: bool = False  # check must end in a clean error (a number that is not what it looks like)
    renamed: str | None = None  # the text before the names were changed: the same frequencies
    export: dict | None = None  # signals: the write to interrupt


def family_of(index: int) -> str | None:
    """The hostile family of input ``index``, or None for an input as generated."""
    if index % HOSTILE_EVERY != HOSTILE_EVERY - 1:
        return None
    return FAMILIES[(index // HOSTILE_EVERY) % len(FAMILIES)]


def hostile(index: int, text: str) -> Hostile:
    """Input ``index``'s hostile form of the generated problem ``text`` (its family: :func:`family_of`)."""
    family = family_of(index)
    assert family is not None, index
    rng = random.Random(f"vibcalc-hostile-{index}")
    return _WRITERS[family](text, rng)


# ---- unicode -----------------------------------------------------------------------------------------

# digits that look like (or are) ASCII ones but are not: Bengali, Arabic-Indic, Devanagari, fullwidth,
# mathematical bold, superscript and subscript
LOOKALIKE_DIGITS = {
    "4": ["\u09ea", "\u0664", "\u096a", "\uff14", "\U0001d7d2", "\u2074", "\u2084"],
    "8": ["\u09ee", "\u0668", "\u096e", "\uff18", "\U0001d7d6"],
    "1": ["\u0661", "\u0967", "\uff11", "\u00b9", "\u2081", "\U0001d7cf", "\u09e7"],
    "0": ["\u0660", "\u09e6", "\uff10", "\u2070", "\U0001d7ce", "\u3007"],
    "2": ["\u0662", "\uff12", "\u00b2", "\U0001d7d0"],
    "5": ["\u0665", "\uff15", "\u2075"],
    "9": ["\u0669", "\uff19", "\u2079"],
    "3": ["\u0663", "\uff13", "\u00b3"],
}
SPACES = ["\u00a0", "\u2009", "\u200b", "\u200c", "\u200d", "\u2060", "\ufeff", "\u3000", "\u202f", "\u180e"]
MARKS = ["\u0301", "\u0308", "\u200e", "\u200f", "\u061c", "\u034f", "\ufe0f"]
CONFUSABLES = {"a": "\u0430", "e": "\u0435", "o": "\u043e", "p": "\u0440", "c": "\u0441", "s": "\u0455"}
ODD_TEXT = ["θ", "ω₀", "x̄", "ǅ", "ﬁ", "𝑥", "Ω", "µ", "\u2212", "\uff08", "\u00b7", "😀", "\u0000"]
_NUMBER = re.compile(r"(?<![A-Za-z_0-9.])\d+(\.\d+)?(e-?\d+)?")


def _unicode(text: str, rng: random.Random) -> Hostile:
    kind = rng.choice(["digit", "digit", "encoding", "encoding", "space", "mark", "confusable", "odd", "lines"])
    lines = text.splitlines()
    if kind == "digit":  # a number that is not what it looks like: refused, never read
        numbered = [
            (i, m)
            for i, line in enumerate(lines)
            if not line.startswith("title:")
            for m in _NUMBER.finditer(line)
            if any(d in LOOKALIKE_DIGITS for d in m.group())
        ]
        if numbered:
            i, m = rng.choice(numbered)
            spots = [j for j in range(m.start(), m.end()) if lines[i][j] in LOOKALIKE_DIGITS]
            j = rng.choice(spots)
            swapped = rng.choice(LOOKALIKE_DIGITS[lines[i][j]])
            lines[i] = lines[i][:j] + swapped + lines[i][j + 1 :]
            return Hostile(
                "unicode",
                _joined(lines).encode(),
                f"digit {lines[i][j]!r} -> U+{ord(swapped):04X}",
                expect_refusal=True,
            )
        kind = "space"
    if kind == "encoding":
        how = rng.choice(["bom", "utf-16", "utf-16-be", "latin-1", "bad byte", "overlong", "surrogate", "crlf", "cr"])
        body = text.replace("title: generated", "title: généré ∂")
        if how == "bom":
            data = b"\xef\xbb\xbf" + body.encode()
        elif how in ("utf-16", "utf-16-be"):
            data = body.encode(how if how == "utf-16" else "utf-16-be")
        elif how == "latin-1":
            data = body.encode("latin-1", "replace")
        elif how == "crlf":
            data = body.replace("\n", "\r\n").encode()
        elif how == "cr":
            data = body.replace("\n", "\r").encode()
        else:
            raw = body.encode()
            at = rng.randrange(len(raw) + 1)
            bad = {"bad byte": b"\xff", "overlong": b"\xc0\xaf", "surrogate": b"\xed\xa0\x80"}[how]
            data = raw[:at] + bad + raw[at:]
        return Hostile("unicode", data, f"encoding {how}")
    if kind == "lines":  # the Unicode line ends Python splits on but vibcalc does not
        i = rng.randrange(len(lines))
        sep = rng.choice(["\x0b", "\x0c", "\x1c", "\x1d", "\x1e", "\x85", "\u2028", "\u2029"])
        lines[i] = lines[i] + sep + rng.choice(lines)
        return Hostile("unicode", _joined(lines).encode(), f"line end U+{ord(sep):04X}")
    i = rng.randrange(len(lines))
    line = lines[i]
    j = rng.randrange(len(line) + 1)
    if kind == "space":
        char = rng.choice(SPACES)
        spaces = [k for k, c in enumerate(line) if c == " "]
        if spaces and rng.random() < 0.6:
            j = rng.choice(spaces)
            lines[i] = line[:j] + char + line[j + 1 :]
        else:
            lines[i] = line[:j] + char + line[j:]
        return Hostile("unicode", _joined(lines).encode(), f"space U+{ord(char):04X}")
    if kind == "mark":
        char = rng.choice(MARKS)
        lines[i] = line[:j] + char + line[j:]
        return Hostile("unicode", _joined(lines).encode(), f"mark U+{ord(char):04X}")
    if kind == "confusable":
        spots = [k for k, c in enumerate(line) if c in CONFUSABLES]
        if spots:
            k = rng.choice(spots)
            lines[i] = line[:k] + CONFUSABLES[line[k]] + line[k + 1 :]
        return Hostile("unicode", _joined(lines).encode(), "confusable letter")
    odd = rng.choice(ODD_TEXT)
    lines[i] = line[:j] + odd + line[j:]
    return Hostile("unicode", _joined(lines).encode("utf-8", "surrogatepass"), f"odd {odd!r}")


def _joined(lines: list[str]) -> str:
    return "\n".join(lines) + "\n"


# ---- names --------------------------------------------------------------------------------------------

CLASHING = [
    "E", "I", "S", "N", "Q", "C", "pi", "oo", "zoo", "nan", "inf", "e", "i", "j", "exp", "sin", "sqrt", "log",
    "Abs", "Symbol", "Function", "Derivative", "Matrix", "Integer", "Float", "Rational", "Dummy", "lambdify",
    "np", "numpy", "sp", "sympy", "math", "array", "dtype", "float", "int", "complex", "None", "True", "False",
    "lambda", "import", "__import__", "__class__", "__builtins__", "builtins", "eval", "exec", "os", "sys",
    "beta", "gamma", "zeta", "Heaviside", "DiracDelta", "re", "im", "arg", "sign", "real", "positive", "var",
    "self", "cls", "kwargs", "args", "min", "max", "sum", "range", "print", "x_dot", "theta_dot", "t0", "dt",
    "Piecewise", "Eq", "And", "Or", "Not", "ITE", "true", "false", "nan_", "_", "__", "_0", "θ", "ω", "λ",
    "mass", "spring", "at", "stretch", "between", "and", "along", "length", "angle", "point", "O", "g",
    "x1", "x2", "y", "Ei", "li", "Si", "Ci", "LambertW", "KroneckerDelta", "MutableDenseMatrix", "ImmutableMatrix",
]  # fmt: skip
_DECLARED = re.compile(r"^(coordinates|parameters):\s*(.*)$")


def _names(text: str, rng: random.Random) -> Hostile:
    declared: list[str] = []
    for line in text.splitlines():
        m = _DECLARED.match(line)
        if m:
            declared += [part.split("=")[0].strip() for part in m.group(2).split(",") if part.strip()]
    if not declared:
        return Hostile("names", text.encode(), "nothing to rename")
    chosen = rng.sample(declared, k=min(len(declared), rng.choice([1, 1, 2, 3])))
    targets = rng.sample(CLASHING, k=len(chosen))
    mapping = {old: new for old, new in zip(chosen, targets) if new not in declared}
    if not mapping:
        return Hostile("names", text.encode(), "nothing to rename")
    pattern = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(map(re.escape, mapping)) + r")(?![A-Za-z0-9_(])")
    renamed = "\n".join(
        line if line.startswith("title:") else pattern.sub(lambda m: mapping[m.group(1)], line)
        for line in text.splitlines()
    )
    return Hostile(
        "names",
        (renamed + "\n").encode(),
        "renamed " + ", ".join(f"{a}->{b}" for a, b in mapping.items()),
        renamed=text,
    )


# ---- numbers ------------------------------------------------------------------------------------------

HOSTILE_NUMBERS = [
    "log(1e20)", "log(1e-300)", "atan(1e300)", "atan(123456789012345678901234567890)", "exp(700)", "exp(-745)",
    "exp(710)", "sqrt(1e-320)", "cosh(710)", "sinh(-800)", "tanh(1e308)", "asin(1)", "acos(-1)", "1e308*10",
    "10^308", "2^1000", "1e-400", "(1e-300)^2", "exp(log(1e300)*2)", "sqrt(2)^100", "cos(1e22)", "sin(pi)",
    "log(0)", "sqrt(-1)", "0^0", "1/3", "123456789012345678901234567890123456789012345678901234567890",
    "0.000000000000000000000000000000000000000000000000000000001", "9.999999999999999e307", "1e-323",
    "atan2(0, -1)", "log(exp(800))", "sqrt(1e308)*sqrt(1e308)", "abs(-1e300)", "exp(1e3)", "10^-308",
    "log(10^400)", "sqrt(10^50 + 1)", "atan(10^24)", "cosh(log(1e20))", "exp(-1e3)", "(-8)^(1/3)",
]  # fmt: skip


def _numbers(text: str, rng: random.Random) -> Hostile:
    lines = text.splitlines()
    number = rng.choice(HOSTILE_NUMBERS)
    kind = rng.choice(["literal", "literal", "literal", "along", "about", "stretch"])
    coordinates = next((ln.split(":", 1)[1] for ln in lines if ln.startswith("coordinates:")), " x")
    q = coordinates.split(",")[0].strip()
    if kind == "along":
        lines.append(f"damper 1 between O and ({q}, 0) along ({number}, 1)")
        return Hostile("numbers", _joined(lines).encode(), f"along ({number}, 1)")
    if kind == "about":
        lines.append(f"about {q} = {number}")
        return Hostile("numbers", _joined(lines).encode(), f"about {number}")
    if kind == "stretch":
        lines.append(f"spring {number} stretch sin({number}*{q})")
        return Hostile("numbers", _joined(lines).encode(), f"stretch with {number}")
    spots = [
        (i, m) for i, line in enumerate(lines) if not line.startswith(("title:", "coordinates:"))
        for m in _NUMBER.finditer(line)
    ]  # fmt: skip
    if not spots:
        lines.append(f"spring {number} stretch {q}")
        return Hostile("numbers", _joined(lines).encode(), f"spring {number}")
    i, m = rng.choice(spots)
    lines[i] = lines[i][: m.start()] + f"({number})" + lines[i][m.end() :]
    return Hostile("numbers", _joined(lines).encode(), f"literal -> {number}")


# ---- limits -------------------------------------------------------------------------------------------


def _limits(text: str, rng: random.Random) -> Hostile:
    from vibcalc.lang import bounds, draft, reading

    lines = text.splitlines()
    coordinates = next((ln.split(":", 1)[1] for ln in lines if ln.startswith("coordinates:")), " x")
    q = coordinates.split(",")[0].strip()
    over = rng.choice([0, 1])  # on the edge, or one past it
    kind = rng.choice(["line", "nesting", "operators", "digits", "exponent", "lines", "bytes", "loop", "loop"])
    if kind == "line":
        filler = "# " + "x" * (reading.MAX_LINE_LENGTH - 2 + over)
        lines.insert(rng.randrange(1, len(lines) + 1), filler)
        what = f"a line of {len(filler)} characters"
    elif kind == "nesting":
        depth = reading.MAX_NESTING + over
        lines.append(f"spring {'(' * depth}1{')' * depth} stretch {q}")
        what = f"nesting {depth}"
    elif kind == "operators":
        count = reading.MAX_OPERATORS + over  # the line's own: 'spring 1 stretch' has none
        lines.append(f"spring 1 stretch {q}" + f" + 0*{q}" * (count // 2) + (f" - {q}" if count % 2 else ""))
        what = f"{count} operators"
    elif kind == "digits":
        digits = bounds.MAX_NUMBER_DIGITS + over
        lines.append(f"spring 1{'0' * (digits - 1)} stretch {q}")
        what = f"a number of {digits} digits"
    elif kind == "exponent":
        n = bounds.MAX_EXPONENT + over
        lines.append(f"potential {q}^{n}/{n}")
        what = f"exponent {n}"
    elif kind == "lines":
        count = reading.MAX_LINES + over - len(lines)
        lines += ["#"] * count
        what = f"{len(lines)} lines"
    elif kind == "bytes":
        size = reading.MAX_FILE_BYTES + over
        body = _joined(lines).encode()
        pad = b"#" + b"x" * 998 + b"\n"
        data = body + pad * ((size - len(body)) // len(pad))
        data += b"#" * (size - len(data))
        return Hostile("limits", data, f"{len(data)} bytes")
    else:  # an indexed family: as many degrees of freedom as the expansion allows, and one past
        n = rng.choice([3, 10, 30, 100, 300, 1000, 3000, draft.MAX_EXPANDED, draft.MAX_EXPANDED + 1])
        shape = rng.choice(["chain", "links"])
        if shape == "chain":
            body = [
                "title: chain",
                f"parameters: N = {n}, m = 1, k = 100",
                "coordinates: x[1..N]",
                "for i in 1..N: mass m at x[i]",
                "spring k stretch x[1]",
                "for i in 1..N-1: spring k stretch x[i+1] - x[i]",
            ]
        else:
            body = [
                "title: links",
                f"parameters: N = {n}, m = 1, l = 1, g = 9.81",
                "coordinates: theta[1..N]",
                "point P[0] = O",
                "for i in 1..N: point P[i] = P[i-1] + (l*sin(theta[i]), -l*cos(theta[i]))",
                "for i in 1..N: mass m at P[i]",
                "gravity g",
            ]
        return Hostile("limits", _joined(body).encode(), f"{shape} of {n}")
    return Hostile("limits", _joined(lines).encode(), what + (" (one past)" if over else " (on the edge)"))


# ---- signals ------------------------------------------------------------------------------------------

EXPORT_SIZES = (2, 60, 250)  # chains of this many masses: a write of ~100 B to ~2 MB
EXPORT_SUFFIXES = (".npz", ".mat", ".json", ".csv")
TARGETS = ("new", "old 0644", "old 0600", "read-only", "symlink")


def _signals(text: str, rng: random.Random) -> Hostile:
    export = {
        "masses": rng.choice(EXPORT_SIZES),
        "suffix": rng.choice(EXPORT_SUFFIXES),
        "target": rng.choice(TARGETS),
        "signal": rng.choice(["SIGINT", "SIGTERM"]),
        "delay": rng.choice([0.0, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05]),
    }
    what = f"{export['signal']} after {export['delay'] * 1000:g} ms"
    what += f" writing {export['masses']} masses to {export['suffix']}"
    return Hostile("signals", text.encode(), f"{what} over a {export['target']} target", export=export)


_WRITERS = {"unicode": _unicode, "names": _names, "numbers": _numbers, "limits": _limits, "signals": _signals}
