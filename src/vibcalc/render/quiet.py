"""``--quiet``: only the numbers, one a line (no document is built for them, so this module imports little)."""

from __future__ import annotations

from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions


def _expr(expr) -> str:
    return tx.plain(expr).replace(" ", "")


def render_quiet(report, options: RenderOptions) -> str:
    """Only the numbers: one frequency a line, in the chosen unit. An unstable mode (ω² = −s²)
    prints its growth rate s negated, so every line is a number; one without a value prints nan."""
    lines = []
    for mode in report.modes:
        value = tx.in_unit(mode.omega, options.unit)
        if value is None and mode.kind == "unstable" and mode.growth_rate is not None:
            lines.append(repr(-float(f"{tx.in_unit(mode.growth_rate, options.unit) or 0.0:.12g}")))
        elif value is None and mode.closed_form is not None:
            lines.append(_expr(-mode.closed_form if mode.kind == "unstable" else mode.closed_form))
        elif value is None:
            lines.append("nan")
        else:
            lines.append(repr(float(f"{value:.12g}")))
    if report.command == "derive" and not report.modes:
        lines = [_expr(eq) for eq in report.equations]
    if report.command == "check":
        lines = [str(report.dof)]
    return "\n".join(lines) + ("\n" if lines else "")
