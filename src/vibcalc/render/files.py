"""A picture file written whole or not at all, and never left half-made by a signal.

``--plot`` and ``modes --animate`` write through :func:`write_atomically`: a private temporary file
beside the target, registered for removal before it exists (:func:`vibcalc.runtime.cleanup.temporary_file`),
filled, given the mode an ordinary new file gets (the umask's), and renamed over the target.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from contextlib import ExitStack
from pathlib import Path

from vibcalc.errors import WriteError, codes
from vibcalc.runtime.cleanup import temporary_file


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomically(path: Path, option: str, write: Callable[[int, str], None], suffix: str = ".part") -> None:
    """Write ``path`` by ``write(handle, temporary)``, which fills (and closes) the temporary file; an
    ``OSError`` on the way is a :class:`~vibcalc.errors.WriteError` naming ``option`` (``--plot``).

    >>> import tempfile
    >>> target = Path(tempfile.mkdtemp()) / "a.txt"
    >>> write_atomically(target, "--plot", lambda handle, _: os.close(os.write(handle, b"x") and handle))
    >>> target.read_text()
    'x'
    """
    directory = path.parent if str(path.parent) else Path(".")
    with ExitStack() as stack:  # the temporary file is removed however the process ends (runtime.cleanup)
        try:
            handle, temporary = stack.enter_context(temporary_file(f".{path.name}.", suffix, directory))
        except OSError as exc:
            raise WriteError(
                f"{option}: cannot write {str(path)!r}: {exc.strerror or exc}",
                hint="check that the directory exists and is writable",
                code=codes.PLOT_UNWRITABLE,
            ) from None
        try:
            write(handle, temporary)
            os.chmod(temporary, 0o666 & ~_umask())  # private while made; a picture is an ordinary file
            os.replace(temporary, path)
        except BaseException as exc:
            try:
                os.unlink(temporary)
            except OSError:
                pass
            if isinstance(exc, OSError):
                raise WriteError(
                    f"{option}: cannot write {str(path)!r}: {exc.strerror or exc}", code=codes.PLOT_UNWRITABLE
                ) from None
            raise
