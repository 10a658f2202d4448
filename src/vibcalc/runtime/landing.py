"""Where the run's alarm may land without raising there (:mod:`vibcalc.runtime.deadline`'s handler asks):
in a finalizer, whose exception Python prints and drops, or in a library function that catches every
exception and returns a value instead. The alarm then raises nothing, and its repeat, a few milliseconds
later, stops the step outside it."""

from __future__ import annotations

import gc
import os
from typing import Any
from weakref import finalize as weakref_finalize


def _code_of(fn: Any) -> Any:
    """The code a callback runs: a function's, a method's, or a callable object's ``__call__``."""
    for candidate in (fn, getattr(fn, "__func__", None), vars(type(fn)).get("__call__")):
        code = getattr(candidate, "__code__", None)
        if code is not None:
            return code
    return None


def in_finalizer(frame: Any, home: Any) -> bool:
    """Whether ``frame`` runs inside a finalizer called from the step (between ``frame`` and ``home``,
    the attempt's own frame): an exception raised there would be printed and dropped, not stop the step."""
    finalizers = {_code_of(cb) for cb in gc.callbacks} | {_code_of(weakref_finalize.__call__)}
    while frame is not None and frame is not home:
        code = frame.f_code
        if code.co_name == "__del__" or code in finalizers:
            return True
        frame = frame.f_back
    return False


# Library functions that catch every exception with a bare ``except:`` around a short step and return a
# value instead: mpmath's from_float turns any exception in math.frexp into nan, and convert passes over one.
# An expiry raised in them would become a wrong value (a nan compared later: an internal error, fuzz input
# 87119 of the sixth session's run), not stop the step; the repeat alarm stops it just after.
CATCH_ALL = {("libmpf.py", "from_float"), ("ctx_mp_python.py", "convert")}


def in_catch_all(frame: Any) -> bool:
    """Whether the alarm landed in (or one call below) a function of :data:`CATCH_ALL`."""
    for _ in range(2):
        if frame is None:
            return False
        code = frame.f_code
        if (os.path.basename(code.co_filename), code.co_name) in CATCH_ALL:
            return True
        frame = frame.f_back
    return False
