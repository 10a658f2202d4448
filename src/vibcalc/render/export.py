"""``--export FILE``: the linearized system as numbers for numpy, MATLAB/Octave, a spreadsheet or JSON.

The core builds the numbers (:class:`vibcalc.analysis.response.LinearSystem`); this writer only
writes them, chosen by the file's suffix:

* ``.npz`` (``numpy.load``) and ``.mat`` (``scipy.io.loadmat``, MATLAB/Octave ``load``): arrays
  ``M``, ``C``, ``G``, ``K`` (n×n), ``A`` (2n×2n, x = (q, q̇)) and, with a harmonic force, ``B``
  (2n×2, u = (cos Ωt, sin Ωt)) and ``frequency`` (Ω, rad/s); ``coordinates`` (the rows),
  ``states`` (the rows of A), ``equilibrium_coordinates`` and ``equilibrium`` (their values);
* ``.json``: the same keys, matrices as lists of rows;
* ``.csv``: one readable file of sections, each a line ``[NAME]`` and then its rows
  (matrices: a header row of column names, then one row per row name; see docs/json.md).

The file is written whole or not at all: into a temporary file beside it, renamed at the end (and
removed on Ctrl-C or SIGTERM). It is never the problem file being read; a file already there keeps its
permissions, and a read-only one is refused.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

from vibcalc.errors import UsageError, WriteError, codes
from vibcalc.runtime.cleanup import temporary_file

SUFFIXES = (".npz", ".mat", ".csv", ".json")


def export_suffix(path: str) -> str:
    """The export format of ``path`` from its suffix; a usage error for any other."""
    suffix = Path(path).suffix.lower()
    if suffix not in SUFFIXES:
        raise UsageError(
            f"--export {path!r}: unknown file type {suffix or '(none)'}",
            hint="give a file ending in " + ", ".join(SUFFIXES),
        )
    return suffix


def arrays(system: Any) -> dict[str, Any]:
    """The exported arrays by name (numpy arrays and lists of names)."""
    import numpy as np

    names = list(system.coordinates)
    out: dict[str, Any] = {
        "coordinates": names,
        "M": np.asarray(system.mass, dtype=float),
        "C": np.asarray(system.damping, dtype=float),
        "G": np.asarray(system.gyroscopic, dtype=float),
        "K": np.asarray(system.stiffness, dtype=float),
        "equilibrium_coordinates": [name for name, _ in system.equilibrium],
        "equilibrium": np.array([value for _, value in system.equilibrium], dtype=float),
    }
    if system.state is not None:
        out["states"] = names + [f"{name}'" for name in names]
        out["A"] = np.asarray(system.state, dtype=float)
    if system.inputs is not None:
        out["B"] = np.asarray(system.inputs, dtype=float)
        out["inputs"] = ["cos(Omega*t)", "sin(Omega*t)"]
        out["frequency"] = float(system.frequency)
    return out


def _npz(data: dict[str, Any], stream: Any) -> None:
    import numpy as np

    arrays = {k: np.asarray(v) if isinstance(v, list) else np.asarray(v) for k, v in data.items()}
    np.savez(stream, **arrays)  # type: ignore[arg-type]


def _mat(data: dict[str, Any], stream: Any) -> None:
    import numpy as np
    from scipy.io import savemat

    def cell(names: list[str]) -> Any:
        out = np.empty((len(names), 1), dtype=object)
        for i, name in enumerate(names):
            out[i, 0] = name
        return out

    savemat(stream, {k: cell(v) if isinstance(v, list) else v for k, v in data.items()})


def _json(data: dict[str, Any], title: str, file: str) -> str:
    plain: dict[str, Any] = {"format": "vibcalc-export/1", "title": title, "file": file}
    for key, value in data.items():
        plain[key] = value.tolist() if hasattr(value, "tolist") else value
    return json.dumps(plain, indent=1, ensure_ascii=False) + "\n"


def _number(x: float) -> str:
    return repr(float(x) + 0.0)  # + 0.0: no −0


def _csv(data: dict[str, Any], title: str, file: str) -> str:
    lines = [
        f"# vibcalc export: {title} ({file})",
        "# sections: a line [NAME], then its rows; a matrix has a header row of column names,",
        "# then one row per row name; A is for x = (q, q'), B for u = (cos(Omega*t), sin(Omega*t))",
        "[coordinates]",
        *data["coordinates"],
        "[equilibrium]",
        "coordinate,value",
        *(f"{name},{_number(v)}" for name, v in zip(data["equilibrium_coordinates"], data["equilibrium"])),
    ]

    def matrix(name: str, rows: list[str], columns: list[str]) -> None:
        lines.append(f"[{name}]")
        lines.append("," + ",".join(columns))
        for row, values in zip(rows, data[name]):
            lines.append(row + "," + ",".join(_number(v) for v in values))

    names = data["coordinates"]
    for name in ("M", "C", "G", "K"):
        matrix(name, names, names)
    if "A" in data:
        matrix("A", data["states"], data["states"])
    if "B" in data:
        matrix("B", data["states"], data["inputs"])
        lines += ["[frequency]", "Omega_rad_s", _number(data["frequency"])]
    return "\n".join(lines) + "\n"


def _existing_mode(target: Path, path: str, file: str) -> int | None:
    """The permission bits of a file ``target`` that may be replaced (None: there is none); refuses the
    problem file being read and a file that is not writable."""
    if not target.exists():
        return None
    if file and os.path.exists(file) and os.path.samefile(file, target):
        raise UsageError(
            f"--export {path!r} is the problem file being read", hint="give the export another name, e.g. system.npz"
        )
    if not target.is_file():
        raise UsageError(f"--export {path!r} is not a regular file")
    if not (os.access(target, os.W_OK) and target.stat().st_mode & stat.S_IWUSR):  # root passes os.access
        raise UsageError(
            f"--export {path!r} is read-only: it is not replaced",
            hint="give another name, or make it writable (chmod u+w) to replace it",
        )
    return target.stat().st_mode & 0o7777


def write_export(system: Any, path: str, title: str = "", file: str = "") -> str:
    """Write ``system`` to ``path`` (format from the suffix), whole or not at all; returns what was written.

    ``file`` is the problem file being read, which is never written over; a file that is there already
    keeps its permissions, and a read-only one is refused. The temporary file is removed however the run
    ends (:mod:`vibcalc.runtime.cleanup`).
    """
    suffix = export_suffix(path)
    target = Path(path)
    if target.is_symlink():  # replace the file the link names, and keep the link
        target = target.resolve()
    mode = _existing_mode(target, path, file)
    data = arrays(system)
    directory = target.parent if str(target.parent) else Path(".")
    try:
        with temporary_file(".vibcalc-export-", suffix, directory) as (handle, temporary):
            return _write(data, handle, temporary, target, mode, suffix, path, title, file)
    except OSError as exc:  # the temporary file could not be made (_write says its own failures)
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}", code=codes.EXPORT_UNWRITABLE) from None


def _write(
    data: dict,
    handle: int,
    temporary: str,
    target: Path,
    mode: int | None,
    suffix: str,
    path: str,
    title: str,
    file: str,
) -> str:
    try:
        with os.fdopen(handle, "wb") as stream:
            if suffix == ".npz":
                _npz(data, stream)
            elif suffix == ".mat":
                _mat(data, stream)
            elif suffix == ".json":
                stream.write(_json(data, title, file).encode("utf-8"))
            else:
                stream.write(_csv(data, title, file).encode("utf-8"))
        if mode is None:  # as an ordinary new file (mkstemp makes it private)
            mask = os.umask(0)
            os.umask(mask)
            mode = 0o666 & ~mask
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except OSError as exc:
        Path(temporary).unlink(missing_ok=True)
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}", code=codes.EXPORT_UNWRITABLE) from None
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    parts = [k for k in ("M", "C", "G", "K", "A", "B") if k in data]
    return ", ".join(parts)
