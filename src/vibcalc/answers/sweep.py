"""``vibcalc sweep``: ω, ζ and the growth rate of every mode over a grid of one or two parameters."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vibcalc import model as m
from vibcalc.answers.answer import Answer
from vibcalc.answers.blocks import UNIT_COLUMNS, finite, in_unit, plural
from vibcalc.answers.parts import ProblemSummary, Reduced
from vibcalc.answers.running import one_run, refuse_no_freedom, refuse_several_members, run_deadline
from vibcalc.document import Column, Note, Table
from vibcalc.errors import UsageError
from vibcalc.runtime.deadline import DEFAULT_SECONDS, Deadline
from vibcalc.working.answer_notes import Note as AnswerNote
from vibcalc.working.answer_notes import NoteKind


@dataclass(frozen=True)
class ParameterSweep(Answer):
    """The sweep's grid and refined crossings (:class:`vibcalc.analysis.sweep.SweepResult`)."""

    COMMAND = "sweep"

    sweep: Any  # analysis.sweep.SweepResult

    def sections(self, unit: str) -> dict:
        return {"sweep": sweep_object(self.sweep)}

    def blocks(self, unit: str) -> list:
        return sweep_tables(self.sweep, unit)


@one_run
def parameter_sweep(
    problem: m.Problem,
    axes: list,
    campbell: str | bool | None = None,
    orders: tuple[int, ...] = (1, 2),
    mapper: Any = None,
    timeout: float = DEFAULT_SECONDS,
    deadline: Deadline | None = None,
) -> ParameterSweep:
    """ω, ζ and the growth rate of every mode over a grid of one or two parameters
    (``problem``: the swept ones at their first grid value, see :func:`vibcalc.analysis.sweep.load_swept`).

    >>> from vibcalc.lang.build import load
    >>> from vibcalc.analysis.sweep import parse_axis
    >>> r = parameter_sweep(load("coordinates: x\\nparameters: m = 1, k = 4\\nmass m at x\\nspring k stretch x"),
    ...                     [parse_axis("k=4:16:3n")])
    >>> [round(float(w), 12) for w in r.sweep.omega[:, 0]]
    [2.0, 3.162277660168, 4.0]
    """
    from vibcalc.analysis.sweep import sweep
    from vibcalc.mechanics import reduce_constraints

    deadline = run_deadline(timeout, deadline)
    refuse_several_members(problem, "sweep")
    refuse_no_freedom(problem, "sweep")
    if problem.members and isinstance(campbell, str):
        raise UsageError(
            f"--campbell {campbell}: a continuous member's sweep has no rotation rate (no Campbell diagram)"
        )
    if problem.members:  # a member, alone or beside lumped elements: freq's route at every grid point
        from vibcalc.analysis.continuum.sweep import member_sweep

        summary = ProblemSummary.of(problem)
        result = member_sweep(problem, list(axes), deadline)
        notes = (*summary.unit_notes, *(AnswerNote(NoteKind.SWEEP, text) for text in result.notes))
        return ParameterSweep(summary, Reduced((), (), 0), notes, result)
    summary = ProblemSummary.of(problem)
    reduced = Reduced.of(reduce_constraints(problem, deadline))
    if problem.velocity_constraints:  # the header names the independent and dependent coordinates, as freq's
        from vibcalc.answers.running import analysis_of

        reduced = reduced.split(analysis_of(problem, None, deadline).constrained)
    result = sweep(problem, list(axes), campbell=campbell, orders=orders, mapper=mapper, deadline=deadline)
    notes = (*summary.unit_notes, *(AnswerNote(NoteKind.SWEEP, text) for text in result.notes))
    return ParameterSweep(summary, reduced, notes, result)


def sweep_object(result) -> dict:
    """The grid column by column (rows of the per-mode arrays: grid points), and the refined points."""
    from vibcalc.render import json as js

    out = {
        "axes": [
            {"name": a.name, "start": a.values[0], "stop": a.values[-1], "points": len(a.values), "log": a.log}
            for a in result.axes
        ],
        "coordinates": list(result.coordinates),
        "modes": result.modes,
        "undamped": result.undamped,
        "moving_equilibrium": result.moving_equilibrium,
        "campbell": result.campbell,
        "orders": list(result.orders),
        "points": {
            "parameters": {name: js.column(result.grid[:, i]) for i, name in enumerate(result.parameters)},
            "equilibrium": {name: js.column(result.equilibrium[:, i]) for i, name in enumerate(result.coordinates)},
            "omega_rad_s": [js.column(row) for row in result.omega],
            **({} if result.errors is None else {"omega_error_rad_s": [js.column(row) for row in result.errors]}),
            "zeta": [js.column(row) for row in result.zeta],
            "growth_rate_per_s": [js.column(row) for row in result.growth],
            **({} if result.roots is None else {"real_roots_per_s": [[_pair(s) for s in row] for row in result.roots]}),
            **(
                {}
                if result.eigenvalue_errors is None
                else {"eigenvalue_error_per_s": [js.column(row) for row in result.eigenvalue_errors]}
            ),
            "stable": [bool(x) for x in result.stable],
        },
        "crossings": [
            {
                "kind": c.kind,
                "parameter": c.parameter,
                "value": js.finite(c.value),
                "how": c.how,
                "at": dict(c.fixed),
                "mode": c.mode,
                "order": c.order,
                "omega_rad_s": js.finite(c.omega),
                "hopf": c.hopf,
            }
            for c in result.crossings
        ],
    }
    if result.floquet is not None:  # periodic coefficients (a Strutt diagram): only then, other sweeps unchanged
        out["floquet"] = {
            "period_s": js.column(result.floquet.period),
            "largest_multiplier": js.column(result.floquet.largest),
            "multipliers": [
                [{"re": float(z.real), "im": float(z.imag)} for z in row] for row in result.floquet.multipliers
            ],
        }
    return out


def _pair(roots) -> list | None:
    """A column's two real roots [s_a, s_b] for the JSON, or None for a complex pair."""
    from vibcalc.render import json as js

    return None if any(x != x for x in roots) else [js.finite(float(x)) for x in roots]


def sweep_tables(result, unit: str = "rad/s") -> list:
    """A sweep's blocks: one row a grid point (parameters, then ω, ζ, σ of each mode, stable or not),
    and the refined points where the stability changes or a mode meets nΩ."""
    if result.floquet is not None:
        return _floquet_tables(result)
    _, label, unit_text = UNIT_COLUMNS[unit]
    columns = [Column(name, name, kind="number", digits=8) for name in result.parameters]
    for i in range(result.modes):
        columns.append(Column(f"omega{i + 1}", f"{label}{i + 1}", unit_text, kind="number"))
        if not result.undamped:
            columns.append(Column(f"zeta{i + 1}", f"ζ{i + 1}", kind="number", sparse=True))
        columns.append(Column(f"growth{i + 1}", f"σ{i + 1}", "1/s", kind="number", sparse=True))
        if result.roots is not None and not result.undamped:  # a column of two real roots: both, as freq lists
            columns.append(Column(f"s_a{i + 1}", f"s_a{i + 1}", "1/s", kind="number", sparse=True))
            columns.append(Column(f"s_b{i + 1}", f"s_b{i + 1}", "1/s", kind="number", sparse=True))
    columns.append(Column("stable", "stable"))
    rows = []
    for k in range(result.grid.shape[0]):
        row: list[Any] = [float(v) for v in result.grid[k]]
        for i in range(result.modes):
            error = None if result.eigenvalue_errors is None else float(result.eigenvalue_errors[k, i])
            row.append(_supported(result, k, i, unit))
            if not result.undamped:
                row.append(_bounded(result.zeta[k, i], _zeta_error(result, k, i, error)))
            growth = float(result.growth[k, i])
            row.append(_bounded(growth, error) if growth > 0 else None)
            if result.roots is not None and not result.undamped:
                row.extend(_bounded(x, error) for x in result.roots[k, i])
        row.append("yes" if result.stable[k] else "no")
        rows.append(tuple(row))
    axes = "; ".join(
        f"{a.name} from {a.values[0]:g} to {a.values[-1]:g}, {len(a.values)} points{' (log)' if a.log else ''}"
        for a in result.axes
    )
    blocks: list = [
        Note(f"swept: {axes}; {plural(result.grid.shape[0], 'grid point')}"),
        Table("sweep", "modes over the grid", tuple(columns), tuple(rows)),
    ]
    cross_columns = (
        Column("kind", "kind"),
        Column("parameter", "parameter"),
        Column("value", "value", kind="number", digits=12),
        Column("how", "how"),
        Column("onset", "onset", sparse=True),
        Column("at", "at", sparse=True),
        Column("mode", "mode", sparse=True),
        Column("omega", label, unit_text, kind="number", digits=10, sparse=True),
    )
    cross_rows = tuple(
        (
            c.kind,
            c.parameter,
            c.value,
            c.how,
            "Hopf" if c.hopf else None,
            ", ".join(f"{n} = {v:g}" for n, v in c.fixed) or None,
            str(c.mode) if c.mode is not None else None,
            in_unit(c.omega, unit),
        )
        for c in result.crossings
    )
    if cross_rows:
        blocks.append(Table("crossings", "stability changes and critical speeds (refined)", cross_columns, cross_rows))
    else:
        blocks.append(
            Note("no change of stability" + (" and no critical speed" if result.campbell else "") + " in the range")
        )
    for c in result.crossings:
        if c.hopf and c.omega is not None:
            at = "".join(f", {n} = {v:g}" for n, v in c.fixed)
            blocks.append(
                Note(
                    f"a Hopf onset at {c.parameter} = {c.value:.9g}{at}: a complex pair s = ±iω crosses the "
                    f"imaginary axis at ω = {in_unit(c.omega, unit):.9g} {unit_text}; "
                    + ("above" if c.kind == "unstable" else "below")
                    + " it the equilibrium is an unstable focus, and a limit cycle may grow there "
                    "('vibcalc cycle' for one degree of freedom)"
                )
            )
    if result.campbell:
        orders = ", ".join(str(n) for n in result.orders)
        blocks.append(
            Note(
                f"Campbell diagram: {result.campbell} is a rotation rate; "
                f"critical speeds where ω = n·{result.campbell}, n = {orders}: there a disturbance fixed in "
                "the turning body (an unbalance, a flat spot on a rolling wheel) repeats n times a turn and "
                "resonates with that mode"
            )
        )
    return blocks


def _supported(result, k: int, i: int, unit: str) -> float | None:
    """ω of mode i at grid point k in ``unit``, rounded to the digits its bound supports (as ``freq``'s modes
    table shows it): a member's finite-element convergence bound, a lumped system's eigenvalue bound."""
    omega = finite(result.omega[k, i])
    if omega is None:
        return None
    if result.errors is not None:
        error = float(result.errors[k, i])
        if not error:
            return in_unit(omega, unit)
    elif result.eigenvalue_errors is not None:
        error = float(result.eigenvalue_errors[k, i])
    else:
        return in_unit(omega, unit)
    return _bounded(in_unit(omega, unit), in_unit(error, unit))


def _zeta_error(result, k: int, i: int, error: float | None) -> float | None:
    """freq's bound on ζ = −Re s/|s| from the eigenvalue's e: 2e/|s|."""
    omega = finite(result.omega[k, i])
    return None if error is None or not omega else 2 * error / omega


def _bounded(value, error: float | None):
    """A number of the table, rounded to the digits ``error`` supports (``rounded``: "-" where not even the
    first is known); as it is without a bound (an exact 0 stays 0)."""
    value = finite(value)
    if value is None or error is None:
        return value
    from vibcalc.numeric.digits import rounded

    return rounded(float(value), float(error))


def _swept(result) -> Note:
    axes = "; ".join(
        f"{a.name} from {a.values[0]:g} to {a.values[-1]:g}, {len(a.values)} points{' (log)' if a.log else ''}"
        for a in result.axes
    )
    return Note(f"swept: {axes}; {plural(result.grid.shape[0], 'grid point')}")


def _floquet_tables(result) -> list:
    """A Floquet sweep's blocks: one row a grid point (parameters, the period, max |μ|, the growth rate, stable
    or not), and the tongues' boundaries refined between grid points."""
    columns = [Column(name, name, kind="number", digits=8) for name in result.parameters]
    columns += [
        Column("period", "T", "s", kind="number", digits=8),
        Column("multiplier", "max |μ|", kind="number", digits=10),
        Column("growth", "σ", "1/s", kind="number", sparse=True),
        Column("stable", "stable"),
    ]
    rows = []
    largest = result.floquet.largest
    for k in range(result.grid.shape[0]):
        growth = float(result.growth[k, 0])
        rows.append(
            (
                *(float(v) for v in result.grid[k]),
                float(result.floquet.period[k]),
                float(largest[k]),
                growth if not result.stable[k] else None,
                "yes" if result.stable[k] else "no",
            )
        )
    blocks: list = [
        _swept(result),
        Table("sweep", "Floquet stability over the grid", tuple(columns), tuple(rows)),
    ]
    cross_columns = (
        Column("kind", "kind"),
        Column("parameter", "parameter"),
        Column("value", "value", kind="number", digits=12),
        Column("how", "how"),
        Column("at", "at", sparse=True),
    )
    cross_rows = tuple(
        (c.kind, c.parameter, c.value, c.how, ", ".join(f"{n} = {v:g}" for n, v in c.fixed) or None)
        for c in result.crossings
    )
    if cross_rows:
        blocks.append(Table("crossings", "tongue boundaries (refined between grid points)", cross_columns, cross_rows))
    else:
        blocks.append(Note("no change of stability in the range"))
    blocks.append(
        Note(
            "Floquet: the multipliers μ are the eigenvalues of the monodromy matrix Φ(T) over one period T of the "
            "coefficients; unstable where some |μ| > 1 (beyond 1e-6), σ = ln(max |μ|)/T. A boundary is where a "
            "multiplier passes through +1 or −1 (det(Φ ∓ I) = 0, found by regula falsi) or where two meet off the "
            "real axis (bisection on the stability)"
        )
    )
    return blocks
