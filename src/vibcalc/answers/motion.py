"""The tables and the JSON ``simulation`` object of a time response, shared by ``simulate`` of a lumped
system (:mod:`~vibcalc.answers.simulate`) and of a continuous member (:mod:`~vibcalc.answers.member_motion`)."""

from __future__ import annotations

from vibcalc.document import Column, Note, Table
from vibcalc.steps import symbol_text


def simulation_object(r) -> dict:
    """The ``simulation`` object: the start, the table of q(t) and q̇(t), the energy and its drift (and with
    velocity constraints the largest |A(q) q̇| along the run; with the integration's bounds, ``error_bounds``
    on each position and velocity)."""
    from vibcalc.render import json as js

    drift: dict = {} if r.constraint_drift is None else {"constraint_drift": js.finite(r.constraint_drift)}
    if r.position_errors is not None and r.velocity_errors is not None:
        drift["error_bounds"] = {
            "positions": [[js.finite(e) for e in row] for row in r.position_errors],
            "velocities": [[js.finite(e) for e in row] for row in r.velocity_errors],
        }
    return {
        "coordinates": list(r.coordinates),
        "start": r.start,
        "initial_positions": dict(zip(r.coordinates, map(js.finite, r.initial_positions))),
        "initial_velocities": dict(zip(r.coordinates, map(js.finite, r.initial_velocities))),
        "equilibrium": dict(zip(r.coordinates, map(js.finite, r.equilibrium))),
        "until_s": r.until,
        "every_s": r.every,
        "forced": r.forced,
        "conservative": r.conservative,
        "method": r.method,
        "rtol": r.rtol,
        "atol": r.atol,
        "evaluations": r.steps,
        "times_s": [js.finite(t) for t in r.times],
        "positions": [[js.finite(x) for x in row] for row in r.positions],
        "velocities": [[js.finite(x) for x in row] for row in r.velocities],
        "energy": None if r.energy is None else [js.finite(h) for h in r.energy],
        "energy_drift": js.finite(r.energy_drift),
        "energy_relative_drift": js.finite(r.energy_relative_drift),
        **drift,
    }


def motion_tables(r) -> list:
    """Where the motion starts (in words and as a table of q(0), q̇(0)) and the table of t and every coordinate
    (with the integration's bounds, each number to the digits its bound supports: "-" where not one is)."""
    import sympy as sp

    start = Table(
        "start",
        "start (t = 0)",
        (
            Column("coordinate", "coordinate", kind="expr"),
            Column("q0", "q(0)", kind="number", digits=8),
            Column("v0", "q̇(0)", kind="number", digits=8),
            Column("equilibrium", "equilibrium", kind="number", digits=8),
        ),
        tuple(
            (sp.Symbol(name), q0, v0, eq)
            for name, q0, v0, eq in zip(r.coordinates, r.initial_positions, r.initial_velocities, r.equilibrium)
        ),
    )
    columns = (Column("t", "t", "s", kind="number", digits=6),) + tuple(
        Column(name, symbol_text(name), kind="number", digits=6) for name in r.coordinates
    )
    rows = tuple((t, *row) for t, row in zip(r.times, r.positions))
    if r.position_errors is not None:  # each number to the digits its bound supports
        from vibcalc.answers.blocks import rounded

        rows = tuple(
            (t, *(rounded(x, e) for x, e in zip(row, errors, strict=True)))
            for t, row, errors in zip(r.times, r.positions, r.position_errors, strict=True)
        )
    table = Table("time-response", f"time response (every {r.every:g} s up to {r.until:g} s)", columns, rows)
    return [Note(f"start: {r.start}"), start, table]
