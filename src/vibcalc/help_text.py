"""The console script's fast path for ``vibcalc``, ``vibcalc --help``/``-h`` and ``--version``/``-V``: the
typer app's own text, stored, printed without importing typer, click, rich, sympy or numpy (typer's import
alone costs more than the whole answer should: bench/startup.py).

:data:`TEXT` is written by ``docs/make_help.py`` from the real typer app, and tests/test_help_text.py fails
when it and the app's output differ (same width, no colour, not a terminal), so it cannot go stale silently.
The fast path answers only where the app's output is that text: a terminal of 80 columns or more (click
wraps at min(columns, 80) − 2; ``COLUMNS`` counts as it does for click) and a UTF-8 stdout; anywhere else,
and for a shell's completion (``_VIBCALC_COMPLETE``), the typer app answers. The app prints no colour here
(no rich markup), so ``NO_COLOR`` changes nothing.
"""

from __future__ import annotations

import os
import shutil
import sys

VERSION_OPTIONS = ("--version", "-V")
HELP_OPTIONS = ("--help", "-h")
NO_ARGUMENTS_EXIT = 2  # the app's exit code when called with nothing (click's no_args_is_help: usage, to stderr)

# --- written by docs/make_help.py from the typer app; do not edit by hand ---
TEXT = (
    "Usage: vibcalc [OPTIONS] COMMAND [ARGS]...\n"
    "\n"
    "  A calculator for mechanical vibrations: from a text description of a system\n"
    "  to Lagrange's equations, the equilibrium and the natural frequencies, with\n"
    "  the working shown.\n"
    "\n"
    "  Exit codes: 0 success, 1 a problem in the input or the physics, 2 wrong\n"
    "  usage, 3 the answer could not be written.\n"
    "\n"
    "Options:\n"
    "  -V, --version         Show the version and exit.\n"
    "  --install-completion  Install completion for the current shell.\n"
    "  --show-completion     Show completion for the current shell, to copy it or\n"
    "                        customize the installation.\n"
    "  -h, --help            Show this message and exit.\n"
    "\n"
    "Commands:\n"
    "  check     Validate a problem file and summarise it: coordinates,...\n"
    "  freq      Natural frequencies about the equilibrium: closed form where...\n"
    "  modes     Mode shapes (largest component 1, and mass-normalised) with...\n"
    "  derive    Lagrange's equations of motion; with --show-steps the working...\n"
    "  verify    Check each predicted mode by integrating the full nonlinear...\n"
    "  response  Forced response: amplitude and phase of every coordinate...\n"
    "  sweep     ω, ζ and the growth rate of every mode over a grid of one or...\n"
    "  simulate  Simulate the motion from a start, with the file's forces.\n"
    "  backbone  Free frequency against amplitude (backbone curve); several...\n"
    "  cycle     Limit cycle of a self-excited system: amplitude, period,...\n"
    "  examples  List the bundled example problems, or print one to start from.\n"
    "  docs      Print a bundled reference: the problem-file language or the...\n"
    "\n"
    "  Start with: vibcalc examples pulley > my.txt; vibcalc freq my.txt\n"
)
# --- end of the written text ---


def _utf8(stream) -> bool:
    encoding = (getattr(stream, "encoding", None) or "").lower().replace("_", "-")
    return encoding in ("utf-8", "utf8")


def answer(args: list[str]) -> int | None:
    """Print what the app prints for ``args`` when it is the stored text or the version, and return the exit
    code; None when the typer app must answer (other arguments, a narrow terminal, another encoding)."""
    from vibcalc import __version__

    if "_VIBCALC_COMPLETE" in os.environ:  # a shell's completion asks the app
        return None
    if args and args[0] in VERSION_OPTIONS and len(args) == 1:
        text, stream, code = f"vibcalc {__version__}\n", sys.stdout, 0
    elif not args or (len(args) == 1 and args[0] in HELP_OPTIONS):
        stream, code = (sys.stdout, 0) if args else (sys.stderr, NO_ARGUMENTS_EXIT)
        if not TEXT or shutil.get_terminal_size().columns < 80:
            return None
        text = TEXT
    else:
        return None
    if stream is None or not _utf8(stream):
        return None
    try:
        stream.write(text)
        stream.flush()
    except BrokenPipeError:  # the reader left: as the app, quietly and with 0
        from vibcalc.runtime.streams import release_stdout

        release_stdout()
        return 0
    except OSError:
        return None  # the app's own handling of an output it cannot write
    return code
