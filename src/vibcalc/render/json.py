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
from vibcalc.steps import Labelled, supported_number

SCHEMA = "vibcalc/3"


def number(expr, values) -> float | None:
    """``expr`` at ``values`` (parameter name → value) as a real float, None where it is not one."""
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
    """A closed form as ``{"expr", "latex"}`` (and its ``value`` at ``values`` when given)."""
    if expr is None:
        return None
    out: dict[str, Any] = {"expr": tx.sympy_string(expr), "latex": tx.latex(expr)}
    if values is not None:
        out["value"] = number(expr, values)
    return out


def supported(value, values, error: float | None) -> dict | None:
    """:func:`expression` of a numeric root (an equilibrium's coordinate, a stretch there): ``expr`` and
    ``value`` the double, ``latex`` the digits its bound ``error`` supports, as the text prints them."""
    out = expression(value, values)
    if out is not None and error is not None:
        out["latex"] = tx.latex(supported_number(value, error))
    return out


def finite(x) -> float | None:
    """A JSON number: None for a missing or non-finite one (never NaN)."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def matrix(entries, values):
    """A matrix's entries as text, LaTeX and numbers (``value`` None where one needs a parameter)."""
    if entries is None:
        return None
    grid = entries.tolist()
    # each distinct entry is printed and evaluated once: a 1000-mass chain's M and K have 10⁶ entries
    # but three distinct ones (0, m, ±k, 2k), and printing each of them took minutes
    # (by identity: hashing a sympy number is slow, and the grid holds each object, so no id is reused)
    distinct = {id(e): e for row in grid for e in row}
    text = {key: tx.sympy_string(e) for key, e in distinct.items()}
    value = {key: number(e, values) for key, e in distinct.items()}
    rows = [[text[id(e)] for e in row] for row in grid]
    numeric: list | None = [[value[id(e)] for e in row] for row in grid]
    if any(v is None for v in value.values()):
        numeric = None
    return {"expr": rows, "latex": tx.matrix_latex(grid), "value": numeric}


def formula(item):
    """A step's formula: an expression, a labelled one, or a list of them."""
    if isinstance(item, Labelled):
        return {"label": item.label, "label_latex": item.latex, **(expression(item.expr) or {})}
    if isinstance(item, list):
        return [formula(f) for f in item]
    return expression(item)


def equilibrium(eq, values) -> dict:
    """One equilibrium: values, multipliers, stability (and its condition), whether it is the one analysed."""
    errors = getattr(eq, "errors", {})
    return {
        "values": {str(q): supported(v, values, errors.get(q)) for q, v in eq.values.items()},
        "multipliers": {str(k): supported(v, values, errors.get(k)) for k, v in eq.multipliers.items()},
        "stability": eq.stability,
        # stable exactly when this holds (stability "conditional")
        **({"condition": expression(eq.condition)} if getattr(eq, "condition", None) is not None else {}),
        "chosen": eq.chosen,
    }


def excluded_equilibrium(excluded, values) -> dict:
    """A root of the static equations outside a declared range: its values, the declaration, its line."""
    eq = excluded.equilibrium
    return {
        "values": {str(q): supported(v, values, eq.errors.get(q)) for q, v in eq.values.items()},
        "outside": excluded.range.text,
        "line": excluded.range.span.line,
    }


def mode(mode, unit: str) -> dict:
    """One mode: ω in every unit (``frequency`` in ``unit``), ζ, growth, its eigenvalues s, closed forms
    (``closed_form`` is ω's, never a growth rate: an unstable mode's σ is ``growth_rate_closed_form``) and shapes."""
    return {
        "index": mode.index,
        "kind": mode.kind,
        "omega_rad_s": finite(mode.omega),
        "omega_error_rad_s": finite(getattr(mode, "omega_error", None)),
        "f_hz": finite(mode.frequency_hz),
        "rpm": finite(tx.in_unit(mode.omega, "rpm")),
        "frequency": {"value": finite(tx.in_unit(mode.omega, unit)), "unit": unit},
        "period_s": finite(mode.period),
        "zeta": finite(mode.zeta),
        "omega_d_rad_s": finite(mode.omega_d),
        "growth_rate_per_s": finite(mode.growth_rate),
        "omega_n_rad_s": finite(mode.omega_n),
        "eigenvalue_modulus_rad_s": finite(mode.modulus),
        "eigenvalues_per_s": [complex_number(s) for s in mode.eigenvalues],
        "time_constant_s": finite(mode.time_constant),
        "closed_form": expression(mode.closed_form),
        "growth_rate_closed_form": expression(mode.growth_rate_closed_form),
        "omega_squared": expression(mode.omega_squared),
        "zeta_closed_form": expression(mode.zeta_closed_form),
        "shape": None if mode.shape is None else [finite(x) for x in mode.shape],
        "shape_phase_deg": None if mode.shape_phase_deg is None else [finite(x) for x in mode.shape_phase_deg],
        "shape_closed_form": None
        if mode.shape_closed_form is None
        else [expression(x) for x in mode.shape_closed_form],
        "shape_mass_normalised": None
        if mode.shape_mass_normalised is None
        else [finite(x) for x in mode.shape_mass_normalised],
    }


def complex_number(z) -> dict:
    """``{"re", "im"}``."""
    return {"re": finite(z.real), "im": finite(z.imag)}


def floquet(result) -> dict:
    """The Floquet analysis of periodic coefficients: multipliers (and their bounds), exponents, growth,
    stability."""
    return {
        "period_s": finite(result.period),
        "multipliers": [complex_number(mu) for mu in result.multipliers],
        "multiplier_moduli": [finite(abs(mu)) for mu in result.multipliers],
        "multiplier_errors": [finite(e) for e in result.multiplier_errors],
        "exponents_per_s": [  # re null where the multiplier's bound covers 0: only ln(|μ| + δμ)/T bounds it
            complex_number(complex(math.nan, e.imag) if upper is not None else e)
            for e, upper in zip(result.exponents, result.exponent_upper_bounds, strict=True)
        ],
        "exponent_errors_per_s": [finite(d) for d in result.exponent_errors],
        # null where the bounds know the largest real part only from above: then the upper bound holds it
        "growth_rate_per_s": finite(result.growth_rate) if result.growth_rate_upper_bound is None else None,
        "growth_rate_upper_bound_per_s": finite(result.growth_rate_upper_bound),
        "stability": result.stability,
    }


def steady(steady, values) -> dict:
    """A steady motion about a cyclic coordinate (Routh): momentum, rate, Routhian, effective potential."""
    return {
        "cyclic": steady.cyclic,
        "momentum": expression(steady.momentum),
        "momentum_squared": expression(steady.momentum_squared, values),
        "rate": expression(steady.rate, values),
        "routhian": expression(steady.routhian),
        "effective_potential": expression(steady.effective_potential),
    }


def condensed(condensation, values) -> dict:
    """The coordinates without inertia condensed out, and the reduced M and K."""
    return {
        "coordinates": list(condensation.condensed),
        "kept": list(condensation.kept),
        "everywhere": condensation.everywhere,
        "relations": [expression(eq) for eq in condensation.relations],
        "mass": matrix(condensation.reduced.mass_matrix, values),
        "stiffness": matrix(condensation.reduced.stiffness_matrix, values),
    }


def column(values) -> list:
    """A list of JSON numbers."""
    return [finite(x) for x in values]


def with_symbols(build) -> dict:
    """The object ``build()`` makes, with its ``symbols`` table (the keys its ``expr`` strings use)."""
    from vibcalc.render.exact import exact_document

    out, symbols = exact_document(build)
    out["symbols"] = symbols
    return out


def render_json(answer, options: RenderOptions) -> str:
    """An answer's JSON object (its ``to_dict``), one document on stdout."""
    return json.dumps(answer.to_dict(options.unit), ensure_ascii=False, allow_nan=False) + "\n"


def render_error(error) -> str:
    """An error under ``--json``: one line for stderr, ``{"schema", "error": {severity, code, message,
    file, line, col, expected, hint}}`` (the schema's ``message``). stdout gets nothing from a failed file."""
    return json.dumps({"schema": SCHEMA, "error": error.to_dict()}, ensure_ascii=False, allow_nan=False) + "\n"
