"""Plain text and TSV for pipes: no boxes, no wrapping, one record a line.

Plain lines are whitespace-separated fields (``awk`` splits them); comment
lines start with ``#``. Expressions are written without spaces so they stay
one field. TSV has one header row and tab-separated fields.
"""

from __future__ import annotations

from vibcalc.render import RenderOptions
from vibcalc.render import text as tx
from vibcalc.steps import Labelled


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


def _mode_fields(report, mode, options):
    unit = options.unit
    return [
        str(mode.index),
        mode.kind,
        tx.number(tx.in_unit(mode.omega, unit), 10),
        tx.number(mode.frequency_hz, 10) if unit == "rad/s" else None,
        tx.number(mode.period, 10),
        tx.number(mode.zeta, 10),
        tx.number(mode.omega_d, 10),
        tx.number(mode.growth_rate, 10),
        _expr(mode.closed_form) if mode.closed_form is not None else "-",
    ] + ([tx.number(mode.omega_n, 10)] if report.damped else [])


def _mode_header(options, damped=False):
    return [
        "mode",
        "kind",
        {"rad/s": "omega_rad_s", "hz": "f_hz", "rpm": "n_rpm"}[options.unit],
        "f_hz" if options.unit == "rad/s" else None,
        "period_s",
        "zeta",
        "omega_d_rad_s",
        "growth_per_s",
        "closed_form",
    ] + (["omega_n_rad_s"] if damped else [])


def _join(fields, sep):
    return sep.join(f for f in fields if f is not None)


def render_plain(report, options: RenderOptions, tsv: bool = False) -> str:
    sep = "\t" if tsv else " "
    lines: list[str] = []

    def comment(text):
        if not tsv:
            lines.append(f"# {text}")

    comment(report.title if report.title == report.file else f"{report.title} ({report.file})")
    comment(
        f"dof {report.dof} coordinates {','.join(report.coordinates)}"
        + (f" generalized {','.join(report.generalized)}" if report.generalized else "")
    )
    if report.equilibrium is not None:
        eq = report.equilibrium
        comment("equilibrium " + " ".join(f"{k}={_expr(v)}" for k, v in eq.named().items()) + f" {eq.stability}")
        for other in tx.other_equilibria(report):
            comment(
                "other-equilibrium "
                + " ".join(f"{k}={_expr(v)}" for k, v in other.named().items())
                + f" {other.stability}"
            )
    if report.command == "check":
        lines.append(_join(["kind", "statement"], sep) if tsv else "# kind statement")
        for name, value in report.parameters:
            lines.append(_join(["parameter", f"{name}={tx.value_text(value, _expr)}"], sep))
        for kind, text in report.elements:
            lines.append(_join([kind, text], sep if tsv else " "))
        for c in report.constraints:
            lines.append(_join(["constraint", c], sep))
        lines.append(_join(["dof", str(report.dof)], sep))
    elif report.command in ("freq", "modes"):
        header = _mode_header(options, report.damped)
        lines.append(_join(header, sep) if tsv else "# " + _join(header, " "))
        for mode in report.modes:
            lines.append(_join(_mode_fields(report, mode, options), sep))
        for sentence in tx.mode_sentences(report):
            comment(sentence)
        if report.command == "modes":
            for attribute, label, cell in (
                ("shape", "shapes", lambda x: tx.number(x, 10)),
                ("shape_closed_form", "closed-form-shapes", _expr),
            ):
                shaped = [md for md in report.modes if getattr(md, attribute) is not None]
                if not shaped:
                    continue
                header = ["coordinate"] + [f"mode{md.index}" for md in shaped]
                lines.append(_join(header, sep) if tsv else f"# {label} " + " ".join(header))
                for i, name in enumerate(report.modal_coordinates):
                    lines.append(_join([name] + [cell(getattr(md, attribute)[i]) for md in shaped], sep))
    elif report.command == "verify":
        header = [
            "mode",
            "quantity",
            "predicted",
            "simulated",
            "rel_error",
            "zeta_predicted",
            "zeta_simulated",
            "verdict",
        ]
        lines.append(_join(header, sep) if tsv else "# " + " ".join(header))
        for c in report.checks:
            verdict = "pass" if c.passed else ("not-measured" if c.passed is None else "FAIL")
            lines.append(
                _join(
                    [
                        str(c.index),
                        c.quantity.replace(" ", "_"),
                        tx.number(c.predicted, 10),
                        tx.number(c.simulated, 10),
                        tx.number(c.error, 3),
                        tx.number(c.zeta_predicted, 8),
                        tx.number(c.zeta_simulated, 8),
                        verdict,
                    ],
                    sep,
                )
            )
        comment("passed" if report.passed else "FAILED")
    elif report.command == "derive":
        if report.show_steps:
            for step in report.steps:
                comment(f"{step.title}: {step.explanation}" if step.explanation else step.title)
                formulas = step.formula if isinstance(step.formula, list) else [step.formula]
                for formula in formulas:
                    if isinstance(formula, Labelled):
                        lines.append(f"{formula.label} = {tx.plain(formula.expr)}")
                    elif isinstance(formula, list):
                        lines.append(", ".join(tx.plain(f) for f in formula))
                    else:
                        lines.append(tx.plain(formula))
        else:
            for eq in report.equations:
                lines.append(tx.plain(eq))
    return "\n".join(lines) + "\n"
