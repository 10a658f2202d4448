"""JSON output, schema ``vibcalc/3`` (docs/json.md, vibcalc/schema.json).

Numbers are JSON numbers; closed forms are objects with an ``expr`` that reads
back exactly with the document's ``symbols`` table (render/exact.py) and a
``latex`` form; anything that has no number is ``null``, never NaN.
"""

from __future__ import annotations

import json
import math
from typing import Any

import sympy as sp

from vibcalc.render import text as tx
from vibcalc.render.options import RenderOptions
from vibcalc.steps import Labelled

SCHEMA = "vibcalc/3"


def _values(report) -> dict:
    """Parameter name → value (symbols are matched by name: their sign
    assumptions depend on their values)."""
    return {name: value for name, value in report.parameters if value is not None}


def _number(expr, values) -> float | None:
    if expr is None:
        return None
    try:
        expr = sp.Integer(expr) if isinstance(expr, int) else expr
        by_name = {s: values[s.name] for s in expr.free_symbols if s.name in values}
        number = complex(sp.N(expr.xreplace(by_name)))
    except (TypeError, ValueError):
        return None
    if abs(number.imag) > 1e-12 * max(1.0, abs(number.real)) or not math.isfinite(number.real):
        return None
    return float(number.real)


def expression(expr, values=None) -> dict | None:
    if expr is None:
        return None
    out: dict[str, Any] = {"expr": tx.sympy_string(expr), "latex": tx.latex(expr)}
    if values is not None:
        out["value"] = _number(expr, values)
    return out


def _float(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _matrix(matrix, values):
    if matrix is None:
        return None
    rows = [[tx.sympy_string(matrix[i, j]) for j in range(matrix.shape[1])] for i in range(matrix.shape[0])]
    numeric = [[_number(matrix[i, j], values) for j in range(matrix.shape[1])] for i in range(matrix.shape[0])]
    if any(v is None for row in numeric for v in row):
        numeric = None
    return {"expr": rows, "latex": tx.latex(matrix), "value": numeric}


def _formula(formula):
    if isinstance(formula, Labelled):
        return {"label": formula.label, "label_latex": formula.latex, **expression(formula.expr)}
    if isinstance(formula, list):
        return [_formula(f) for f in formula]
    return expression(formula)


def _equilibrium(eq, values):
    return {
        "values": {name: expression(v, values) for name, v in eq.named().items()},
        "multipliers": {str(k): expression(v, values) for k, v in eq.multipliers.items()},
        "stability": eq.stability,
        # stable exactly when this holds (stability "conditional")
        **({"condition": expression(eq.condition)} if getattr(eq, "condition", None) is not None else {}),
        "chosen": eq.chosen,
    }


def _mode(mode, options):
    return {
        "index": mode.index,
        "kind": mode.kind,
        "omega_rad_s": _float(mode.omega),
        "f_hz": _float(mode.frequency_hz),
        "rpm": _float(tx.in_unit(mode.omega, "rpm")),
        "frequency": {"value": _float(tx.in_unit(mode.omega, options.unit)), "unit": options.unit},
        "period_s": _float(mode.period),
        "zeta": _float(mode.zeta),
        "omega_d_rad_s": _float(mode.omega_d),
        "growth_rate_per_s": _float(mode.growth_rate),
        "omega_n_rad_s": _float(mode.omega_n),
        "eigenvalue_modulus_rad_s": _float(mode.modulus),
        "closed_form": expression(mode.closed_form),
        "omega_squared": expression(mode.omega_squared),
        "zeta_closed_form": expression(mode.zeta_closed_form),
        "shape": None if mode.shape is None else [_float(x) for x in mode.shape],
        "shape_closed_form": None
        if mode.shape_closed_form is None
        else [expression(x) for x in mode.shape_closed_form],
        "shape_mass_normalised": None
        if mode.shape_mass_normalised is None
        else [_float(x) for x in mode.shape_mass_normalised],
    }


def _complex(z) -> dict:
    return {"re": _float(z.real), "im": _float(z.imag)}


def _floquet(result) -> dict:
    return {
        "period_s": _float(result.period),
        "multipliers": [_complex(mu) for mu in result.multipliers],
        "multiplier_moduli": [_float(abs(mu)) for mu in result.multipliers],
        "exponents_per_s": [_complex(e) for e in result.exponents],
        "growth_rate_per_s": _float(result.growth_rate),
        "stability": result.stability,
    }


def _response(result) -> dict:
    names = result.coordinates
    two_pi = 2 * math.pi

    def by_name(values):
        return {name: _float(v) for name, v in zip(names, values)} if values is not None else None

    at = result.forcing
    closed = None
    if result.closed_form is not None:
        magnitude, phase = result.closed_form
        closed = {"amplitude": expression(magnitude), "phase": expression(phase)}
    return {
        "frequency_symbol": result.frequency,
        "kind": result.kind,
        "excitation": list(result.lines),
        "coordinates": list(names),
        "natural_frequencies_rad_s": list(result.natural),
        "damped": result.damped,
        "omega_rad_s": list(result.omega),
        "f_hz": [w / two_pi for w in result.omega],
        "curves": {
            name: {
                "amplitude": [_float(x) for x in result.amplitude[j]],
                "phase_deg": [_float(x) for x in result.phase[j]],
                "transmissibility": [_float(x) for x in result.transmissibility[j]]
                if result.transmissibility is not None
                else None,
            }
            for j, name in enumerate(names)
        },
        "peaks": [
            {
                "coordinate": p.coordinate,
                "kind": p.kind,
                "omega_rad_s": p.omega,
                "f_hz": p.omega / two_pi,
                "amplitude": _float(p.amplitude),
                "phase_deg": _float(p.phase),
                "unbounded": p.amplitude == math.inf,
            }
            for p in result.peaks
        ],
        "at_forcing": {
            "omega_rad_s": at.omega,
            "f_hz": at.omega / two_pi,
            "amplitude": by_name(at.amplitude),
            "phase_deg": by_name(at.phase),
            "transmissibility": by_name(at.transmissibility),
        }
        if at is not None
        else None,
        "support_amplitude": result.support_amplitude,
        "closed_form": closed,
    }


def report_dict(report, options: RenderOptions) -> dict:
    from vibcalc.render.exact import exact_document

    out, symbols = exact_document(lambda: _report_dict(report, options))
    out["symbols"] = symbols
    return out


def _report_dict(report, options: RenderOptions) -> dict:
    values = _values(report)
    out = {
        "schema": SCHEMA,
        "command": report.command,
        "file": report.file,
        "title": report.title,
        "coordinates": report.coordinates,
        "generalized_coordinates": report.generalized,
        "constraints": report.constraints,
        "dof": report.dof,
        "parameters": {
            name: {
                "value": _number(value, {}) if value is not None else None,
                "expr": tx.sympy_string(value) if value is not None else None,
                **({"unit": report.units[name]} if name in report.units else {}),
            }
            for name, value in report.parameters
        },
        "elements": [{"kind": kind, "statement": text} for kind, text in report.elements],
        "notes": report.notes,
        "warnings": [w.to_dict() for w in report.warnings],
    }
    if report.equilibria:
        out["equilibrium"] = _equilibrium(report.equilibrium, values)
        out["equilibria"] = [_equilibrium(eq, values) for eq in report.equilibria]
        out["static_deflections"] = [
            {"element": text, **(expression(value, values) or {})} for text, value in report.deflections
        ]
    if report.mass_matrix is not None:
        out["matrices"] = {
            "coordinates": report.matrix_coordinates,
            "mass": _matrix(report.mass_matrix, values),
            "stiffness": _matrix(report.stiffness_matrix, values),
            "damping": _matrix(report.damping_matrix, values),
            "gyroscopic": _matrix(report.gyroscopic_matrix, values),
        }
    if report.floquet is not None:
        out["floquet"] = _floquet(report.floquet)
    if report.response is not None:
        out["response"] = _response(report.response)
    if report.steady is not None:
        steady = report.steady
        out["steady"] = {
            "cyclic": steady.cyclic,
            "momentum": expression(steady.momentum),
            "momentum_squared": expression(steady.momentum_squared, values),
            "rate": expression(steady.rate, values),
            "routhian": expression(steady.routhian),
            "effective_potential": expression(steady.effective_potential),
        }
    if report.condensation is not None:
        condensation = report.condensation
        out["condensed"] = {
            "coordinates": list(condensation.condensed),
            "kept": list(condensation.kept),
            "everywhere": condensation.everywhere,
            "relations": [expression(eq) for eq in condensation.relations],
            "mass": _matrix(condensation.reduced.mass_matrix, values),
            "stiffness": _matrix(condensation.reduced.stiffness_matrix, values),
        }
    if report.modes:
        out["mode_coordinates"] = report.modal_coordinates
        out["modes"] = [_mode(md, options) for md in report.modes]
    if getattr(report, "mode_selection", None) is not None:
        requested, total = report.mode_selection
        out["mode_selection"] = {"requested": requested, "listed": len(report.modes), "total": total}
    if report.command == "verify":
        out["verification"] = {
            "tolerance": report.tolerance,
            "passed": report.passed,
            "modes": [
                {
                    "index": c.index,
                    "kind": c.kind,
                    "quantity": c.quantity,
                    "predicted": _float(c.predicted),
                    "simulated": _float(c.simulated),
                    "relative_error": _float(c.error),
                    "zeta_predicted": _float(c.zeta_predicted),
                    "zeta_simulated": _float(c.zeta_simulated),
                    "zeta_relative_error": _float(c.zeta_error),
                    "passed": c.passed,
                    "detail": c.detail,
                }
                for c in report.checks
            ],
        }
    if report.sweep is not None:
        out["sweep"] = _sweep(report.sweep)
    if report.time_response is not None:
        out["simulation"] = _time_response(report.time_response)
    if getattr(report, "characteristic", None) is not None:
        out["characteristic"] = expression(report.characteristic)
    if getattr(report, "expectation", None) is not None:
        out["expectation"] = _expectation(report.expectation, values)
    if report.equations:
        out["equations"] = [expression(eq) for eq in report.equations]
    if report.show_steps:
        out["steps"] = [
            {"stage": st.stage, "title": st.title, "formula": _formula(st.formula), "explanation": st.explanation}
            for st in report.steps
        ]
    return out


def _column(values) -> list:
    return [_float(x) for x in values]


def _sweep(result) -> dict:
    """The grid column by column (rows of the per-mode arrays: grid points), and the refined points."""
    return {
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
            "parameters": {name: _column(result.grid[:, i]) for i, name in enumerate(result.parameters)},
            "equilibrium": {name: _column(result.equilibrium[:, i]) for i, name in enumerate(result.coordinates)},
            "omega_rad_s": [_column(row) for row in result.omega],
            "zeta": [_column(row) for row in result.zeta],
            "growth_rate_per_s": [_column(row) for row in result.growth],
            "stable": [bool(x) for x in result.stable],
        },
        "crossings": [
            {
                "kind": c.kind,
                "parameter": c.parameter,
                "value": _float(c.value),
                "how": c.how,
                "at": dict(c.fixed),
                "mode": c.mode,
                "order": c.order,
                "omega_rad_s": _float(c.omega),
            }
            for c in result.crossings
        ],
    }


def _expectation(expectation, values) -> dict:
    """``--expect``: each answer checked, the first step that differs, and whether all are right."""
    return {
        "passed": expectation.passed,
        "summary": expectation.summary,
        "first_difference": expectation.first_difference or None,
        "unanswered_modes": list(expectation.unanswered),
        "energies": [
            {
                "quantity": c.quantity,
                "answer": c.answer.text,
                "vibcalc": expression(c.vibcalc),
                "verdict": c.verdict,
                "how": c.how,
            }
            for c in expectation.energies
        ],
        "frequencies": [
            {
                "answer": c.answer.text,
                "mode": c.mode,
                "closed_form": None if c.closed_form is None else expression(c.closed_form),
                "omega_rad_s": _float(c.omega),
                "value_rad_s": _float(c.value),
                "verdict": c.verdict,
                "how": c.how,
            }
            for c in expectation.frequencies
        ],
    }


def _time_response(r) -> dict:
    return {
        "coordinates": list(r.coordinates),
        "start": r.start,
        "initial_positions": dict(zip(r.coordinates, map(_float, r.initial_positions))),
        "initial_velocities": dict(zip(r.coordinates, map(_float, r.initial_velocities))),
        "equilibrium": dict(zip(r.coordinates, map(_float, r.equilibrium))),
        "until_s": r.until,
        "every_s": r.every,
        "forced": r.forced,
        "conservative": r.conservative,
        "method": r.method,
        "rtol": r.rtol,
        "atol": r.atol,
        "evaluations": r.steps,
        "times_s": [_float(t) for t in r.times],
        "positions": [[_float(x) for x in row] for row in r.positions],
        "velocities": [[_float(x) for x in row] for row in r.velocities],
        "energy": None if r.energy is None else [_float(h) for h in r.energy],
        "energy_drift": _float(r.energy_drift),
        "energy_relative_drift": _float(r.energy_relative_drift),
    }


def render_json(report, options: RenderOptions) -> str:
    return json.dumps(report_dict(report, options), ensure_ascii=False, allow_nan=False) + "\n"


def render_error(error) -> str:
    """An error under ``--json``: one line for stderr, ``{"schema", "error": {severity, code, message,
    file, line, col, expected, hint}}`` (the schema's ``message``). stdout gets nothing from a failed file."""
    return json.dumps({"schema": SCHEMA, "error": error.to_dict()}, ensure_ascii=False, allow_nan=False) + "\n"
