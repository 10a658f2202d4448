"""The grid of a sweep: ``name=start:stop:step`` ranges, their checks, the problem at the first grid value.

:func:`parse_axis` reads one range (a step, a count of points, or log-spaced), :func:`check_grid` the
grid as a whole (one or two parameters, at most :data:`MAX_POINTS` points), :func:`load_swept` the problem
with the swept parameters at their first value (refusing a parameter whose value is computed from a swept
one), and :func:`grid_points` the order the grid is walked in (neighbouring rows are neighbouring points).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from vibcalc.errors import PhysicsError, UsageError, codes
from vibcalc.lang.numerals import read_decimal, read_whole

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from vibcalc import model as m


#: The most grid points one sweep evaluates (all axes together).
MAX_POINTS = 1_000_000


@dataclass(frozen=True)
class Axis:
    """One swept parameter and its values."""

    name: str
    values: tuple[float, ...]
    log: bool = False


def _number(text: str, what: str, spec: str) -> float:
    try:
        value = read_decimal(text)  # ASCII digits only, as in a problem file
    except ValueError:
        raise UsageError(
            f"sweep {spec}: {what} {text!r} is not a number",
            hint="write name=start:stop:step or name=start:stop:Nn (N points), e.g. k=100:1000:50 or k=1:1e3:61n",
        ) from None
    if not math.isfinite(value):
        raise UsageError(f"sweep {spec}: {what} must be finite, got {text!r}")
    return value


def parse_axis(spec: str, log: bool = False) -> Axis:
    """``name=start:stop:step``, ``name=start:stop:Nn`` (N points) or ``name=start:stop`` (101 points).

    With ``log`` the points are spaced evenly in log(value) (the count form only,
    start and stop > 0). A step form includes ``stop`` when it lands on it.

    >>> parse_axis("k=100:200:50").values
    (100.0, 150.0, 200.0)
    >>> parse_axis("w=1:100:3n", log=True).values
    (1.0, 10.0, 100.0)
    """
    import numpy as np

    name, eq, rng = spec.partition("=")
    name = name.strip()
    if not eq or not name.isidentifier():
        raise UsageError(
            f"sweep: expected name=start:stop:step, got {spec!r}",
            hint="e.g. k=100:1000:50 (a step) or k=100:1000:19n (19 points)",
        )
    parts = rng.split(":")
    if len(parts) not in (2, 3):
        raise UsageError(
            f"sweep {spec}: expected start:stop:step or start:stop:Nn after '='",
            hint="e.g. k=100:1000:50 (a step) or k=100:1000:19n (19 points)",
        )
    start = _number(parts[0], "the start", spec)
    stop = _number(parts[1], "the stop", spec)
    if stop <= start:
        raise UsageError(f"sweep {spec}: the stop must be greater than the start")
    third = parts[2].strip() if len(parts) == 3 else "101n"
    if third.endswith("n"):
        try:
            count = read_whole(third[:-1])
        except ValueError:
            raise UsageError(f"sweep {spec}: {third!r} is not a count of points (like 50n)") from None
        if count < 2:
            raise UsageError(f"sweep {spec}: at least 2 points are needed, got {count}")
        if count > MAX_POINTS:
            raise UsageError(f"sweep {spec}: {count} points is more than the cap of {MAX_POINTS}")
        if log:
            if start <= 0:
                raise UsageError(f"sweep {spec}: --log needs a start above 0")
            values = np.geomspace(start, stop, count)
        else:
            values = np.linspace(start, stop, count)
    else:
        if log:
            raise UsageError(
                f"sweep {spec}: --log needs a count of points, not a step",
                hint=f"e.g. {name}={parts[0]}:{parts[1]}:50n",
            )
        step = _number(third, "the step", spec)
        if step <= 0:
            raise UsageError(f"sweep {spec}: the step must be positive")
        steps = (stop - start) / step * (1 + 1e-12)  # inf for 0:1e308:1e-308
        if not steps < MAX_POINTS:
            raise UsageError(
                f"sweep {spec}: the step gives more points than the cap of {MAX_POINTS}",
                hint="take a larger step, or Nn points",
            )
        count = math.floor(steps) + 1
        if count > MAX_POINTS:
            raise UsageError(f"sweep {spec}: {count} points is more than the cap of {MAX_POINTS}")
        if count < 2:
            raise UsageError(f"sweep {spec}: the step is larger than the range")
        values = start + step * np.arange(count, dtype=float)
    return Axis(name, tuple(float(v) for v in values), log)


def check_grid(axes: list[Axis]) -> None:
    """One or two distinct parameters, at most :data:`MAX_POINTS` points in all."""
    if not axes:
        raise UsageError("sweep: give a parameter range, e.g. k=100:1000:50")
    if len(axes) > 2:
        raise UsageError("sweep: at most two parameters at once")
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise UsageError(f"sweep: '{names[0]}' is swept twice")
    total = math.prod(len(a.values) for a in axes)
    if total > MAX_POINTS:
        raise UsageError(
            f"sweep: {total} grid points is more than the cap of {MAX_POINTS}",
            hint="use a coarser step or fewer points",
        )


def load_swept(
    text: str, name: str, overrides: dict[str, str] | None, about: dict[str, str] | None, axes: list[Axis]
) -> m.Problem:
    """The problem with the swept parameters at their first grid value (``--set`` for the others).

    Refuses a swept parameter that another parameter's value is computed from
    (``k = 4*m`` while sweeping ``m``): the file's values are numbers once read,
    so ``k`` would stay at the file's number instead of following ``m``.
    """
    from vibcalc.lang.build import load

    overrides = dict(overrides or {})
    for axis in axes:
        if axis.name in overrides:
            raise UsageError(f"--set {axis.name}=...: '{axis.name}' is swept; give it one or the other")
    plain = load(text, name, overrides, about)
    known = {p.name for p in plain.parameters}
    for axis in axes:
        if axis.name not in known:
            import difflib

            close = difflib.get_close_matches(axis.name, sorted(known), n=1)
            raise UsageError(
                f"sweep {axis.name}=...: '{axis.name}' is not a parameter of {plain.source.name}",
                hint=f"did you mean '{close[0]}'?" if close else "its parameters are: " + (", ".join(known) or "none"),
                code=codes.NOT_A_PARAMETER,
            )
    first = load(text, name, {**overrides, **{a.name: repr(float(a.values[0])) for a in axes}}, about)
    last = load(text, name, {**overrides, **{a.name: repr(float(a.values[-1])) for a in axes}}, about)
    swept = {a.name for a in axes}
    for before, after in zip(first.parameters, last.parameters):
        if before.name not in swept and before.value != after.value:
            raise PhysicsError(
                f"the value of '{before.name}' is computed from a swept parameter in the file: "
                f"the sweep would keep '{before.name}' at one number instead of letting it follow",
                before.span,
                hint=f"write '{before.name}' without a value and its expression where it is used, "
                f"or sweep '{before.name}' too",
                source=first.source,
            )
    if len(first.coordinates) != len(last.coordinates) or len(first.elements) != len(last.elements):
        raise PhysicsError(
            "the swept parameter changes the model itself (a loop bound or a count)",
            hint="sweep a parameter that is a physical value",
            source=first.source,
        )
    return first


def grid_points(axes: list[Axis] | tuple[Axis, ...]) -> np.ndarray:
    """(points, parameters): the first axis varying fastest; on two axes the first runs back and forth
    (neighbouring rows are neighbouring points, for following the equilibrium)."""
    import numpy as np

    first = np.array(axes[0].values)
    if len(axes) == 1:
        return first.reshape(-1, 1)
    rows = []
    for j, v in enumerate(axes[1].values):
        line = first if j % 2 == 0 else first[::-1]
        rows.append(np.column_stack([line, np.full(len(line), v)]))
    return np.vstack(rows)
