"""The console script (and ``python -m vibcalc``).

Ctrl-C must end quietly with exit 130 at any moment, even while the first
imports run, so the handler is installed here before anything else is imported.

Four shortcuts of the process's own (bench/startup.py measures them; docs/performance.md has the numbers):
the cyclic garbage collector is off while the imports run and the import-time objects are then
frozen out of it (:func:`_collect_from_now_on`), and the process ends with ``os._exit`` once the
output is flushed and the ``atexit`` handlers have run (:func:`_end`), instead of tearing down
the interpreter object by object. Both cost a 1-DOF run about a quarter of its CPU time. The run goes
on in a frame that reserves a roomy stretch of CPython's frame stack (:func:`_on_roomy_stack`), so that
no call at the edge of a 16 KiB chunk maps and unmaps one at every call. And
``vibcalc``, ``--help``, ``-h``, ``--version`` and ``-V`` print the typer app's text stored in
:mod:`vibcalc.help_text` without importing the command line (typer's import alone is ≈ 0.1 s).
"""

import gc
import os
import signal
import sys
import types
from collections.abc import Callable


def _interrupted(signum, frame):  # pragma: no cover - exercised through a real process
    cleanup = sys.modules.get("vibcalc.runtime.cleanup")  # a write in progress leaves no temporary file
    if cleanup is not None:
        cleanup.remove_pending()
    try:
        if sys.stderr is not None and sys.stderr.isatty():
            os.write(2, b"\x1b[?25h")  # a spinner may have hidden the cursor
        os.write(2, b"\ninterrupted\n" if signum == signal.SIGINT else b"\nterminated\n")
    except OSError:
        pass
    os._exit(128 + signum)  # no traceback, wherever the signal lands (an import, a thread's join)


def _one_blas_thread() -> None:
    """One BLAS thread unless the user chose otherwise, set before numpy loads.

    vibcalc's matrices are small or banded: on a shared 2-core machine OpenBLAS's threads made a 300-mass
    chain's eigensolves cost 1.4 s of CPU instead of 0.5 s (bench/blas_threads.py), and gained nothing alone.
    """
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")


class _NotLoaded(types.ModuleType):
    """Stands in for a sympy module that sympy itself imports only to ask whether an object is one of its
    classes, in the console script's process (:data:`_STANDING_IN`).

    ``sympy.simplify`` (and ``solve``) import ``Quantity``/``Unit`` from ``sympy.physics.units`` on every
    call, only to ask whether the expression holds one; importing it loads every unit system (≈ 0.1 s of
    CPU, a sixth of a 1-DOF run). ``Add.flatten`` imports ``TensExpr``/``TensAdd`` from
    ``sympy.tensor.tensor`` to ask whether a term is a tensor, which loads ``sympy.combinatorics``
    (≈ 22 ms). vibcalc makes neither quantities nor tensors, so until something asks for anything else
    the answer is a class nothing is an instance of; any other name loads the real module, which then
    takes this one's place.
    """

    def __getattr__(self, name: str):
        real = sys.modules.get(self.__name__)
        if real is not None and real is not self:  # loaded since: this name stands for the real one
            return getattr(real, name)
        names, asking = _STANDING_IN[self.__name__]
        if name in names and sys._getframe(1).f_globals.get("__name__") in asking:
            key = (self.__name__, name)
            if key not in _STAND_INS:
                from sympy import Basic

                _STAND_INS[key] = type(f"_No{name}", (Basic,), {"__doc__": "Nothing is one: not loaded."})
            return _STAND_INS[key]
        if name.startswith("__"):
            raise AttributeError(name)
        import importlib

        _NotLoadedFinder.names.discard(self.__name__)
        del sys.modules[self.__name__]
        return getattr(importlib.import_module(self.__name__), name)


_STAND_INS: dict[tuple[str, str], type] = {}
# module -> (the names that get a stand-in, the sympy modules that only ask with them)
_STANDING_IN = {
    "sympy.physics.units": (("Quantity", "Unit"), ("sympy.simplify.simplify", "sympy.solvers.solvers")),
    "sympy.tensor.tensor": (("TensExpr", "TensAdd"), ("sympy.core.add",)),
}


class _NotLoadedFinder:
    """Gives the modules of :data:`_STANDING_IN` as :class:`_NotLoaded` (through the import system, so
    that their packages are imported as usual)."""

    names: set[str] = set()

    def find_spec(self, name: str, path=None, target=None):
        if name not in self.names:
            return None
        import importlib.machinery

        return importlib.machinery.ModuleSpec(name, self)  # type: ignore[arg-type]  # a Loader by its methods

    def create_module(self, spec) -> types.ModuleType:
        return _NotLoaded(spec.name)

    def exec_module(self, module: types.ModuleType) -> None:
        pass


def _collect_from_now_on() -> None:
    """Called once the core is imported: freeze what the imports made, collect garbage again.

    The imports make ~0.3 million objects that live as long as the process; collecting while they are
    made, and walking them again in every later full collection, cost a 1-DOF run ~45 ms of CPU."""
    gc.freeze()
    gc.enable()


def _end(code: int) -> None:
    """End the process with ``code``: flush, run the ``atexit`` handlers, then ``os._exit``.

    Tearing down an interpreter that holds sympy object by object takes ~90 ms of CPU and achieves
    nothing for a process that ends. While a non-daemon thread runs, or when a stream cannot be
    flushed, the usual ``sys.exit`` ends it (joining the thread, reporting the failure)."""
    import threading

    if any(t.is_alive() and not t.daemon for t in threading.enumerate() if t is not threading.main_thread()):
        sys.exit(code)
    try:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None:
                stream.flush()
    except (OSError, ValueError):
        sys.exit(code)
    import atexit

    atexit._run_exitfuncs()
    os._exit(code)


def _on_roomy_stack(run: Callable[[], int]) -> int:
    """``run()`` in a frame that opens a 1 MiB chunk of the frame stack, half of it left for the calls
    below (a few thousand frames deep).

    CPython (3.11 and later) keeps the frames of Python calls in 16 KiB chunks, maps a new one when a call
    does not fit in the last and unmaps it as soon as that call returns: a loop whose calls cross the
    edge of a chunk maps and unmaps 16 KiB at every call. Where the edge falls depends on how deep the
    run is, so a frame more or fewer anywhere moved a 1-DOF run's edge onto sympy's busiest calls (14 600
    maps, +0.1 s of CPU, most of it the kernel's). This frame's declared value stack (``co_stacksize``,
    set below) is what needs the big chunk; its slots are never touched, so the memory is never used.
    """
    return run()


if sys.implementation.name == "cpython":  # elsewhere frames live elsewhere: an ordinary call
    _on_roomy_stack.__code__ = _on_roomy_stack.__code__.replace(
        co_stacksize=_on_roomy_stack.__code__.co_stacksize + 65_536  # 512 KiB of slots: a 1 MiB chunk
    )


def main() -> None:
    signal.signal(signal.SIGINT, _interrupted)
    signal.signal(signal.SIGTERM, _interrupted)
    gc.disable()  # until the core is imported (_collect_from_now_on)
    if len(sys.argv) <= 2:  # vibcalc, --help, -h, --version, -V: the app's text without importing typer
        from vibcalc import help_text

        code = help_text.answer(sys.argv[1:])
        if code is not None:
            _end(code)
    _one_blas_thread()
    _NotLoadedFinder.names.update(name for name in _STANDING_IN if name not in sys.modules)
    if _NotLoadedFinder.names:
        sys.meta_path.insert(0, _NotLoadedFinder())
    from vibcalc.cli import main as run
    from vibcalc.cli import running

    running.ON_CORE_IMPORTED = _collect_from_now_on
    _end(_on_roomy_stack(run))


if __name__ == "__main__":
    main()
